// MSSString: plucked strings.
// Left: a 48-mass string tuned to a melody, plucked by a force doublet (a push and an
// equal pull, the shortest pluck: it puts no net momentum in) near one end, heard near
// the other. Right: a pluck by position, as a plectrum does it: the point is pushed to a
// displacement and held, then let go (the gate drops), so the string starts from a
// triangle shape. Run it live (select all, evaluate) or offline (the tests render it).
(
MSSRender.play({
	var notes = Dseq([55, 62, 67, 71, 74, 67, 62, 59].midicps, inf);
	var trig = Impulse.ar(3);
	var freq = Demand.ar(trig, 0, notes);
	var doublet = trig - Delay1.ar(trig);
	var left = MSSString.ar(48, freq, 2.5, doublet * 1.5, 0.11, [0.77, 0.83], hfLoss: 0.7).sum;
	// the plectrum: rises to 0.6 in 15 ms, holds, releases after 40 ms, once a second
	var ptrig = Impulse.ar(1, 0.5);
	var shape = EnvGen.ar(Env([0, 0.6, 0.6], [0.015, 1]), ptrig);
	var gate = 1 - EnvGen.ar(Env([0, 0, 1, 1], [0.04, 0, 1]), ptrig);
	var right = MSSString.ar(32, 146.8, 3, shape, 0.21, 0.64, exciteType: \pos, exciteGate: gate, hfLoss: 0.5);
	[left * 0.08, right * 0.6]
}, nil, duration: 4);
)
