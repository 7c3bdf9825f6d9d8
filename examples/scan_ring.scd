// MSSScan: a ring of 64 masses, struck now and then by a hammer, scanned as a melody
// (left) and as a three-note chord (right, three scanners on the same ring). The ring
// moves at its own update rate (200 Hz), far below the pitches: the pitch comes from the
// scan, the timbre from the ring's motion. Run it live (select all, evaluate) or
// offline (the tests render it).
(
m = MSSModel(1).ring(64, k: 0.1, d: 0.0005);
MSSRender.play({
	var trig = Impulse.kr(1.5);
	var notes = Demand.kr(trig, 0, Dseq([48, 55, 60, 63, 67, 63, 60, 55].midicps, inf));
	var melody = MSSScan.ar(m, notes, 200, trig: trig, excitePos: TRand.kr(0.1, 0.9, trig),
		exciteWidth: 0.15, exciteAmp: 0.6, centre: 0.002, damp: 0.01);
	var chord = MSSScan.ar(m, [130.81, 164.81, 196.0], 200, trig: Impulse.kr(0.5), exciteWidth: 0.3,
		exciteAmp: 0.5, centre: 0.003, damp: 0.005).sum;
	[LeakDC.ar(melody), LeakDC.ar(chord) * 0.5] * 0.15
}, m, duration: 4);
)
