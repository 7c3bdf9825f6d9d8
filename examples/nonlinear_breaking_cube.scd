// A cube with distorted and breaking links (after pmpd's example 64): a 3 x 3 x 3 cube of
// masses joined to its neighbours along the edges and the face diagonals by springs
// that break when stretched beyond 25 % (MSSModel:linkLife), its bottom layer fixed. A
// growing pull on a top corner, with a little noise, distorts it until links break one
// by one: each break changes the modes, and the sound. The server posts each break
// (and sends /mss_broken to the language on a realtime server).
// Run it live (select all, evaluate) or offline: scripts/render-example.
(
var model = MSSModel(3), n = 3, step = 0.5, index = { |i, j, k| i + (n * j) + (n * n * k) };
n.do { |k| n.do { |j| n.do { |i|
	model.addMass(if(k == 0) { 0 } { 1 }, [i, j, k] * step, group: if(k == 0) { \base } { \cube })
} } };
// neighbours along the axes and the face diagonals
n.do { |k| n.do { |j| n.do { |i|
	[[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [1, 0, 1], [0, 1, 1], [1, -1, 0], [1, 0, -1], [0, 1, -1]].do { |o|
		var c = [i, j, k] + o;
		if(c.every { |x| x >= 0 and: { x < n } }) {
			var l = model.addPowerLink(index.(i, j, k), index.(*c), k: 0.04, d: 0.0004, group: \struts);
			model.linkLife(l, breakLength: model.xLinks[l][\xL0] * 1.25);
		}
	}
} } };
model.inForce(0, index.(2, 2, 2), 1, 0);
model.inForce(1, index.(2, 2, 2), 1, 2);
model.outPos(0, index.(1, 2, 2), 4, 0);
model.outPos(1, index.(2, 1, 1), 4, 2);

MSSRender.play({
	var pull = Line.ar(0, 0.02, 3.5);
	var sig = MSS3D.ar(model, [pull + (PinkNoise.ar * 0.0004), pull * 0.5 + (PinkNoise.ar * 0.0004)]);
	(LeakDC.ar(sig) * 4).tanh * 0.8
}, model, duration: 4);
)
