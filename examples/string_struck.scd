// MSSString: struck strings, as hammers strike piano strings.
// Each strike is a short burst of force (2 ms) at a point near the end; the loss sits in
// the link dampers (hfLoss 0.9), so a strike starts bright and mellows as its high
// partials die first, and a little bending stiffness (inharm) stretches the partials as
// in a piano. Two strings a few cents apart per note, one per channel, beat slowly.
// Run it live (select all, evaluate) or offline (the tests render it).
(
MSSRender.play({
	var trig = Impulse.ar(1.6);
	var note = Demand.ar(trig, 0, Dseq([43, 50, 55, 58, 62, 58, 55, 50], inf)).midicps;
	var hammer = Decay2.ar(trig, 0.0003, 0.002) * LPF.ar(WhiteNoise.ar, 6000) * 6;
	[-1.5, 1.5].collect { |cents|
		MSSString.ar(64, note * (cents / 1200).midiratio, 7, hammer, 0.12, [0.31, 0.9],
			inharm: 0.0006, hfLoss: 0.9).sum * 0.03
	}
}, nil, duration: 5);
)
