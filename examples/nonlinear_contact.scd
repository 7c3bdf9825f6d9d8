// Nonlinearity (the MSS Guide's "Nonlinearity"): two behaviours no linear model has.
// Left: a mass on a stiffening spring (an NLlink with pow 3 beside a soft linear link):
// the harder it is struck, the higher it sounds, and the pitch falls as it rings out
// (struck harder and harder, then softer). Right: a contact. A small mass rattles
// between two walls: NLlinks that push only while it is closer than 0.2 to them (lMax),
// so it flies freely in between and bounces, a buzz whose rate follows its speed.
// Run it live (select all, evaluate) or offline (the tests render it).
(
var stiff = MSSModel(1), rattle = MSSModel(1);
stiff.addMass(0, 0); stiff.addMass(1, 0);
stiff.addNLLink(0, 1, 0.002, 0.00005, 3);       // F grows as the cube of the elongation
stiff.addLink(0, 1, 0.0005, 0);
stiff.inForce(0, 1); stiff.outPos(0, 1, 0.3);
rattle.addMass(0, -1); rattle.addMass(1, 0); rattle.addMass(0, 1);
// walls: a 1D NLlink's deformation is x1 - x2 - L0; with L0 = -0.2 it is at rest 0.2 from
// the wall, and with Lmin 0 it pushes only when the mass comes closer (no force beyond)
rattle.addNLLink(0, 1, 0.05, 0.002, 1, -0.2, 0, 1e6);
rattle.addNLLink(1, 2, 0.05, 0.002, 1, -0.2, 0, 1e6);
rattle.inForce(0, 1); rattle.outPos(0, 1, 0.5);
MSSRender.play({
	var hit = Impulse.ar(1.25) * Demand.ar(Impulse.ar(1.25), 0, Dseq([0.05, 0.15, 0.35, 0.6, 0.2], inf));
	var kick = Dust.ar(1.5), push = Decay2.ar(kick, 0.001, 0.02) * 2e-5 * TRand.ar(-1, 1, kick);
	[LeakDC.ar(MSS1D.ar(stiff, [hit])).tanh, LeakDC.ar(MSS1D.ar(rattle, [push])).tanh]
}, [stiff, rattle], duration: 4);
)
