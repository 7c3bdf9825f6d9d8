// A struck membrane: the pmpd~-style 1D membrane (a 12 x 12 grid of masses, all at 0,
// each linked to its 4 neighbours) with fixed edges, built in one line with
// MSSModel:membrane. A felt mallet (a short force pulse) strikes it off-centre, harder
// and softer; two listening points left and right. A second, smaller membrane with
// damped (non-reflecting) edges answers it, merged into the same model.
// Run it live (select all, evaluate) or offline: scripts/render-example.
(
var model = MSSModel(1), drum, small;
model.membrane(12, 12, mass: 1, k: 0.06, d: 0.0004, borders: \fixed, group: \drum);
drum = model.structures.last;
// a second membrane, damped on two edges, merged in: indices shift, groups stay
model.merge(MSSModel(1).membrane(7, 5, k: 0.09, d: 0.0008, borders: [\fixed, \damped, \fixed, \damped], group: \small));
small = model.structures.last;
// the mallets: force on an off-centre mass of each membrane (mobile masses in raster order)
model.inForce(0, drum[\mobile][3 + (12 * 4)], 1);
model.inForce(1, small[\mobile][2 + (7 * 2)], 1);
// listening points: left and right
model.outPos(0, drum[\mobile][8 + (12 * 3)], 4);
model.outPos(1, drum[\mobile][2 + (12 * 9)], 4);
model.outPos(0, small[\mobile][5 + (7 * 3)], 3);
model.outPos(1, small[\mobile][5 + (7 * 3)], 3);

MSSRender.play({
	var mallet = { |rate, phase, amp| Decay2.ar(Impulse.ar(rate, phase), 0.0003, 0.0015) * amp };
	var sig = MSS1D.ar(model, [
		mallet.(1.25, 0, 0.02) * LFNoise1.kr(2).range(0.4, 1),
		mallet.(2.5, 0.3, 0.015)
	]);
	(LeakDC.ar(sig) * 5).tanh * 0.8
}, model, duration: 4);
)
