// A plastic structure: a beam of two rows of masses, fixed at its left end, whose links
// deform permanently when the force in them goes beyond a threshold (plasticity:
// MSSModel:linkLife with creep and plastic). A hammer strikes the free end again and
// again; each hard stroke bends the beam a little more for good, so its pitch and
// colour drift while the soft strokes leave it as it is.
// Run it live (select all, evaluate) or offline: scripts/render-example.
(
var model = MSSModel(2), n = 14, dx = 0.2, top, bottom;
top = n.collect { |i| model.addMass(if(i == 0) { 0 } { 1 }, [i * dx, 0.2], group: \beam) };
bottom = n.collect { |i| model.addMass(if(i == 0) { 0 } { 1 }, [i * dx, 0], group: \beam) };
(n - 1).do { |i|
	[[top[i], top[i + 1]], [bottom[i], bottom[i + 1]], [top[i], bottom[i + 1]], [bottom[i], top[i + 1]]].do { |e|
		var l = model.addPowerLink(e[0], e[1], k: 0.03, d: 0.0003, group: \struts);
		model.linkLife(l, creep: 0.0002, plastic: 0.0006);
	};
	model.addPowerLink(top[i + 1], bottom[i + 1], k: 0.03, d: 0.0003, group: \struts);
};
model.inForce(0, top.last, 1, 1);
model.outPos(0, top.last, 3, 1);
model.outPos(1, bottom[n div: 2], 3, 1);

MSSRender.play({
	var hits = Decay2.ar(Impulse.ar(2.5), 0.0005, 0.003) * Demand.ar(Impulse.ar(2.5), 0, Dseq([0.0004, 0.0001, 0.0001, 0.0006], inf));
	var sig = MSS2D.ar(model, [hits.neg]);
	(LeakDC.ar(sig) * 0.25).tanh * 0.8
}, model, duration: 4);
)
