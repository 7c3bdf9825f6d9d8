// The physical model and its units (the MSS Guide's "The physical model"): one mass held
// by springs to fixed points (a string of one mass), the simplest model, a damped sine.
// Its K and D are per step;
// MSSModel:tune sets them from a frequency in Hz and a decay time (T60) in seconds at the
// step rate, inverting the discrete step exactly. Three such oscillators, a chord, each
// struck in turn: left the tuned ones, again and again; right the same K with D = 0, struck
// once each: no decay at all.
// Run it live (select all, evaluate) or offline (the tests render it).
(
var notes = [220, 277.18, 329.63], t60s = [0.6, 1.2, 2.4];
var tuned = notes.collect { |f, i|
	var m = MSSModel(1).string(1);   // a fixed mass, one mobile mass (M = 1, index 1), a fixed mass
	m.tune(f, t60s[i]);
	m.inForce(0, 1); m.outPos(0, 1, 1);
	m
};
var undamped = tuned.collect { |t|
	var m = MSSModel(1).string(1, k: t.links[0][\k], d: 0);
	m.inForce(0, 1); m.outPos(0, 1, 1);
	m
};
tuned.do { |m, i| "% Hz, T60 % s: K % D % per step".format(notes[i], t60s[i], m.links[0][\k].round(1e-6), m.links[0][\d].round(1e-9)).postln };
MSSRender.play({
	var strikes = 3.collect { |i| Impulse.ar(0.75, i / 3) * 0.02 };
	var left = tuned.collect { |m, i| MSS1D.ar(m, [strikes[i]]) }.sum;
	var once = 3.collect { |i| DelayN.ar(Impulse.ar(0), 1, i * 0.4) * 0.02 };
	var right = undamped.collect { |m, i| MSS1D.ar(m, [once[i]]) }.sum;
	[left, right] * 0.4
}, tuned ++ undamped, duration: 4);
)
