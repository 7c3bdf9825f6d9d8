// A fluid-like cloud: 40 free masses that repel each other at short range (contacts,
// MSSModel:addContact) are kept inside a circle by a persistent circle interactor and
// stirred by ambient noise with a little viscosity (MSSModel:addInteractor, pmpd's
// iCircle and iAmbient equations). A one-shot iCircle sent live throws the cloud
// outwards now and then. Each of eight masses plays a filtered noise band: its speed
// opens the filter.
// Run it live (select all, evaluate) or offline: scripts/render-example.
(
var model = MSSModel(2), n = 40, voices = 8;
thisThread.randSeed = 7;
n.do { model.addMass(1, [rrand(-0.5, 0.5), rrand(-0.5, 0.5)], group: \cloud) };
n.do { |i| n.do { |j| if(j > i) { model.addContact(i, j, k: 0.01, d: 0.0005, dist: 0.18, group: \repulsion) } } };
// the container: pulled back towards the circle of radius 0.8 when beyond it (d > 0)
model.addInteractor(\circle, \cloud, [0, 0, 0.8, 0.002, 1, 0, 0, 0, 1e6]);
// ambient: no constant force, noise 0.0003 on each axis, viscosity 0.01, everywhere
model.addInteractor(\ambient, \cloud, [0, 0, 0.0003, 0.0003, 0.01]);
voices.do { |i| model.outSpeedNorm(i, i * 5, 1) };

MSSRender.play({
	var speed = MSS2D.kr(model);
	var bands = voices.collect { |i|
		var s = (speed[i] * 150).clip(0, 1).lag(0.05);
		BPF.ar(PinkNoise.ar, 300 * (1.5 ** i) * (1 + s), 0.2, s * 2)
	};
	(Splay.ar(bands) * 1.5).tanh
}, model, duration: 4, controls: [[1.5, \iCircle, -1, 0, 0, 0, -0.01, 0], [3, \iCircle, -1, 0, 0, 0, -0.01, 0]]);
)
