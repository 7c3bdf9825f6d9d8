// A model per event: a Pbind plays short mass-spring "bells", each event starting its own
// network from one of three models of the same shape (same outputs, inputs and
// parameters) with different stiffness. The models are loaded once; an event names the
// model it plays (\buf: a model stands for its buffer number), and every Synth gets a
// fresh copy of that model's state. Run it live (select all, evaluate) or offline (the
// tests render it).
(
var bell = { |k|
	// a fixed mass holding three masses in a row, the last one struck through input 0
	MSSModel.fromPmpd(1, [[\mass, 0, 0], [\mass, 1, 0], [\mass, 1.5, 0], [\mass, 2, 0],
		[\link, 0, 1, k, 0.0004], [\link, 1, 2, k * 0.7, 0.0004], [\link, 2, 3, k * 0.45, 0.0004],
		[\inForce, 0, 3, 1], [\outPos, 0, 1, 1], [\outPos, 1, 3, 1]])
};
var models = [0.004, 0.009, 0.02].collect(bell);
var def = SynthDef(\mssBell, { |buf, amp = 0.1, pan = 0, sustain = 1|
	var strike = Impulse.ar(0) * 0.07;
	var sig = MSS1D.ar(models[0], [strike], buffer: buf); // models[0] only gives the shape
	var env = EnvGen.kr(Env.linen(0.001, sustain, 0.05), doneAction: 2);
	Out.ar(0, Pan2.ar(LeakDC.ar(sig.sum) * amp * env, pan));
});
MSSRender.playPattern(
	Pbind(
		\instrument, \mssBell,
		\buf, Pseq([0, 1, 2, 1, 0, 2, 2, 1], inf).collect { |i| models[i] },
		\dur, Pseq([0.25, 0.25, 0.5], inf),
		\amp, Pwhite(0.15, 0.25),
		\pan, Pwhite(-0.7, 0.7),
		\legato, 3
	),
	models, duration: 4, defs: [def]);
)
