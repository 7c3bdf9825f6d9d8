// MSSScan: the pmpd paper's odd-harmonics recipe. A string with fixed ends, plucked in
// its middle, keeps a symmetric shape; read back and forth at F it gives only even
// harmonics (2F, 4F, 6F...). Shifted down by F (FreqShift), they land on F, 3F, 5F...:
// odd harmonics only, the spectrum of a closed tube. Left: the even signal; right: the
// shifted one, a melody. Run it live (select all, evaluate) or offline (the tests render it).
(
m = MSSModel(1).string(48, k: 0.2, d: 0.002);
MSSRender.play({
	var trig = Impulse.kr(2);
	var f = Demand.kr(trig, 0, Dseq([110, 130.8, 146.8, 164.8, 146.8, 130.8], inf));
	var even = MSSScan.ar(m, f, 400, read: \backForth, trig: trig, exciteType: \pluck, excitePos: 0.5,
		exciteWidth: 1, exciteAmp: 0.8, damp: 0.003);
	var odd = FreqShift.ar(LeakDC.ar(even), f.neg);
	[LeakDC.ar(even), odd] * 0.8
}, m, duration: 3);
)
