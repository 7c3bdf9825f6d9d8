// Real-time interaction, three ways at once (the MSS Guide's "Real-time interaction"):
// - moving a fixed mass: a "hand" (a fixed mass bound to input 0) drags the string
//   through a soft link, following a wandering signal;
// - sending forces: input 1 strikes another mass of the string;
// - changing physical parameters: the named parameter \tension sets every link's K from
//   a slow LFO, and timed pmpd messages (controls) change the damping and a mass.
// Run it live (select all, evaluate) or offline (the tests render it).
(
var m = MSSModel(1);
m.param(\tension, 0.15);
m.string(24, k: \tension, d: 0.0004, group: \string);
m.addMass(0, 0, group: \hand);
m.addLink(m.numMasses - 1, 7, 0.01, 0.002, group: \grip);
m.inPos(0, m.numMasses - 1);           // the hand follows input 0
m.inForce(1, 18);                      // strikes on mass 18
m.outPos(0, 5, 2); m.outPos(1, 20, 2);
MSSRender.play({
	var hand = LFNoise2.ar(1.5) * 0.6;
	var strikes = Decay2.ar(Dust.ar(2), 0.0003, 0.003) * 0.02;
	var sig = MSS1D.ar(m, [hand, strikes], (tension: LFTri.kr(0.1, 1).range(0.08, 0.3)));
	LeakDC.ar(sig).tanh * 0.7
}, m, 8, [
	[2, \setD, \string, 0.002],       // damp the string (by group name)...
	[4, \setD, \string, 0.0002],      // ...and let it ring
	[6, \setM, 12, 6]                 // a heavy mass in the middle
]);
)
