// The implicit integrator (the guide MSS Speed and Accuracy): a string of 24 masses tuned
// to 220 Hz, with one mass pinned to the ground by a near-rigid spring (K/M = 300 per
// step, 75 times what the explicit schemes can take at one sub-step). Left: the implicit
// scheme at one sub-step: the trapezoidal rule for the links is stable at any stiffness
// (its factor is made on the server by the mssImplicit BufGen, which the model's buffer
// messages send). Right: pmpd's step needs 12 sub-steps to stay stable, for more than
// twice the cost; the two sound alike (the implicit one's high overtones a little flat,
// pmpd's a little sharp).
// Run it live (select all, evaluate) or offline (the tests render it).
(
var make = { |integrator, substeps|
	var m = MSSModel(1).string(24), anchor;
	m.tune(220, 1.5);
	anchor = m.addMass(0, 0);
	m.addLink(anchor, 6, 300, 0, 0); // the pin
	m.integrator = integrator; m.substeps = substeps;
	m.inForce(0, 3, 1); m.outPos(0, 19, 1);
	m
};
var implicit = make.(\implicit, 1), pmpd = make.(\pmpd, 12);
MSSRender.play({
	var hit = Decay2.ar(Impulse.ar(1), 0.0001, 0.0005) * 0.02;
	[MSS1D.ar(implicit, [hit]), MSS1D.ar(pmpd, [hit])] * 20000
}, [implicit, pmpd], duration: 3);
)
