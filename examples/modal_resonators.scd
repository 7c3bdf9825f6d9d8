// Modal synthesis (the MSS Guide's "Modal synthesis"): a linear mass-spring model is a sum
// of damped modes. Left: a 16-mass string simulated directly (MSS1D), struck near one end
// and heard near the other. Right: the same string's modes (MSSModel:modes, frequencies
// and decay times, computed in the language from the model) played by a bank of
// resonators (Klank), weighted by how much each mode moves at the strike and pickup
// points: the same partials for a fraction of the cost, and modes nobody hears dropped
// (here those above 6 kHz).
// Run it live (select all, evaluate) or offline (the tests render it).
(
var n = 16, strike = 2, pick = 12;
var m = MSSModel(1).string(n, k: 0.05, d: 0.0002);
var modes = m.modes.select { |x| x[\freq] < 6000 };
// mode j of a fixed string has the shape sin(j pi i / (n + 1)) over the masses i = 1..n
var weights = modes.collect { |x, j|
	sin((j + 1) * pi * strike / (n + 1)) * sin((j + 1) * pi * pick / (n + 1)) / x[\freq]
};
m.inForce(0, strike, 1); m.outPos(0, pick, 1);
"% modes of % kept".format(modes.size, n).postln;
MSSRender.play({
	var hit = Impulse.ar(1.5) * 0.05;
	var direct = MSS1D.ar(m, [hit]);
	var modal = Klank.ar(`[modes.collect(_[\freq]), weights, modes.collect(_[\t60])], hit);
	[direct, modal * 1800] * 2 // the two levels matched by hand
}, m, duration: 4);
)
