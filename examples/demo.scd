// MSS demo: a plucked 2D string.
// 32 masses in a line between two fixed ends, held under tension (rest length shorter
// than the spacing), plucked by an initial sideways displacement and again by force
// impulses. The sound is the sideways (Y) motion of two masses, left and right.
// Run it live (select all, evaluate) or offline: make demo.
(
var n = 32, pluck = 7;
var model = MSSModel(2);
// ends fixed (mass <= 0), mobile masses 1 .. n with a triangular sideways shape
model.addMass(0, [0, 0]);
(1..n).do { |i|
	var y = 0.2 * if(i <= pluck) { i / pluck } { (n + 1 - i) / (n + 1 - pluck) };
	model.addMass(1, [i, y], dEnv: 0.00015, group: \string);
};
model.addMass(0, [n + 1, 0]);
// tension: rest length 0.6 for a spacing of 1; light length-rate damping
(n + 1).do { |i| model.addLink(i, i + 1, 0.25, 0.002, 0.6, group: \springs) };
model.outPos(0, 4, 3, axis: 1);
model.outPos(1, n - 3, 3, axis: 1);

MSSRender.play({ MSS2D.ar(model) * 0.5 }, model, duration: 4, controls: [
	// pmpd messages at a time: pluck again near the other end, then damp it harder
	[1.5, \forceY, n - 5, 0.3],
	[2.5, \forceY, 10, -0.25],
	[3.2, \setDEnv, \string, 0.01],
]);
)
