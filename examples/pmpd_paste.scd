// A pmpd~ patch pasted as a message list, with a named parameter modulated by an LFO.
// The messages are exactly those of a pmpd~ patch ([pmpd~ 1 2]): a 1D chain of 6
// masses between fixed ends, excited by a noise force; MSS adds a parameter \stiff
// that scales every link's stiffness, swept slowly by a sine.
(
var messages = [[\mass, 0, 0]] ++ (1..6).collect { [\mass, 1, 0] } ++ [[\mass, 0, 0]]
	++ (0..6).collect { |i| [\link, i, i + 1, 0.05, 0.0008] }
	++ [[\inForce, 0, 2, 0.02], [\outPos, 0, 3, 1], [\outPos, 1, 5, 1]];
var model = MSSModel.fromPmpd(1, messages);
// bind every link's K to a parameter: K = stiff * 1 (the pmpd value becomes the default)
model.param(\stiff, 0.05);
model.links.size.do { |i| model.set(\link, i, \k, \stiff) };

MSSRender.play({
	var stiff = SinOsc.kr(0.5).exprange(0.01, 0.2);
	var sig = MSS1D.ar(model, [WhiteNoise.ar], (stiff: stiff));
	(LeakDC.ar(sig) * 0.05).tanh * 0.5
}, model, duration: 4);
)
