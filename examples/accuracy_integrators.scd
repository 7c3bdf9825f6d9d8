// Speed and accuracy (the MSS Guide's "Speed and accuracy"): the same string, 24 masses
// tuned to 660 Hz, with two stepping schemes. Left: pmpd's symplectic Euler (the default,
// exactly what pmpd~ computes), whose overtones come out sharp, the more the higher they
// are (the highest, near 10 kHz, by about 10 %; the tuning makes the fundamental exact).
// Right: Forest and Ruth's fourth-order scheme with 2 sub-steps in double precision,
// whose overtones stay much closer to the continuous model's, for many times the cost
// (the guide MSS Speed and Accuracy has the measured table). Listen to the brightness
// and the "ring" of the strikes.
// Run it live (select all, evaluate) or offline (the tests render it).
(
var make = { |integrator, substeps, precision|
	var m = MSSModel(1).string(24);
	m.tune(660, 1.2);
	m.integrator = integrator; m.substeps = substeps; m.precision = precision;
	m.inForce(0, 2, 1); m.outPos(0, 21, 1);
	m
};
var pmpd = make.(\pmpd, 1, 32), fr = make.(\forestRuth, 2, 64);
MSSRender.play({
	var hit = Decay2.ar(Impulse.ar(1.25), 0.0001, 0.0004) * 0.02;
	[MSS1D.ar(pmpd, [hit]), MSS1D.ar(fr, [hit])] * 10
}, [pmpd, fr], duration: 4);
)
