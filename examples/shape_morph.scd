// Shape morphing (after chdh's egregore): 24 free masses in 2D, each pulled by its own
// springs towards a point of three shapes (a circle, a line and a spiral of points).
// MSSModel:morph gives every shape its own link group and named parameter (\morph0,
// \morph1, \morph2: the stiffness of that shape's springs), so three slow LFOs blend the
// shapes while the network runs at control rate. Each mass plays a sine: its X position
// sets the pitch, its speed the loudness.
// Run it live (select all, evaluate) or offline: scripts/render-example.
(
var n = 24, k = 0.0004;
var spiral = n.collect { |i| var a = i * 0.5; (0.2 + (i / n)) * [cos(a), sin(a)] };
var model = MSSModel(2).morph(n, [\circle, \line, spiral], mass: 1, k: k, d: 0.004,
	weights: [1, 0, 0], dEnv: 0.002);
var free = model.structures.last[\mobile];
// X then Y of every free mass, outlets 0 .. 2n - 1
free.do { |m, i| model.outPos(i, m, 1, 0); model.outPos(n + i, m, 1, 1) };

MSSRender.play({
	var w = [LFTri.kr(0.3, 0), LFTri.kr(0.41, 1), LFTri.kr(0.23, 2)].range(0, 1).squared;
	var pos = MSS2D.kr(model, params: (morph0: k * w[0], morph1: k * w[1], morph2: k * w[2]));
	var x = pos.keep(n), y = pos.drop(n);
	var speed = (HPZ1.kr(x).abs + HPZ1.kr(y).abs * 400).clip(0, 1).lag(0.05);
	var voices = n.collect { |i|
		var freq = (x[i].clip(-1.5, 1.5) * 12 + 72 + (i % 5 * 0.07)).midicps;
		Pan2.ar(SinOsc.ar(freq.lag(0.02)), y[i].clip(-1, 1), 0.3 + speed[i])
	};
	(Mix(voices) * 0.05).tanh
}, model, duration: 4);
)
