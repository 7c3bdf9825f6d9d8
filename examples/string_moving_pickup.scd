// MSSString: moving pickups. A low string driven by band-limited noise (a bowed-like
// drone) is heard through two pickups that sweep along it at audio-rate precision: each
// position emphasises the partials with no node there, so the sweep is a slowly moving
// comb filter, different in each ear. The excitation point moves too, slower.
// Run it live (select all, evaluate) or offline (the tests render it).
(
MSSRender.play({
	var exc = LPF.ar(PinkNoise.ar, 1500) * 0.03;
	var where = SinOsc.kr(0.07).range(0.08, 0.2);
	var sweep = [SinOsc.ar(0.23).range(0.05, 0.95), SinOsc.ar(0.17, 1).range(0.05, 0.95)];
	var sig = MSSString.ar(40, 65.4, 1.2, exc, where, sweep, hfLoss: 0.6);
	LeakDC.ar(sig) * 0.06
}, nil, duration: 6);
)
