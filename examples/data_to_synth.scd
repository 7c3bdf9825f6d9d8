// Using the data: a 2D model as a controller. A mass hangs in the middle of four springs
// (a trampoline) and is kicked now and then; its X and Y positions and its speed set the
// pan, pitch and brightness of an ordinary synth. Any output of a model is a signal:
// here it stays inside one SynthDef; Out.kr to a bus, or an Ndef, shares it with others.
// Run it live (select all, evaluate) or offline (the tests render it).
(
var m = MSSModel(2);
[[-1, -1], [1, -1], [1, 1], [-1, 1]].do { |p| m.addMass(0, p) };   // four fixed corners
m.addMass(1, [0, 0]);
4.do { |i| m.addLink(i, 4, 0.0008, 0.004, 0.5) };                 // under tension
m.inForce(0, 4, 1, 0); m.inForce(1, 4, 1, 1);
m.outPos(0, 4, 1, 0); m.outPos(1, 4, 1, 1); m.outSpeedNorm(2, 4, 30);
MSSRender.play({
	var kick = Dust.kr(0.8), angle = TRand.kr(0, 2pi, kick);
	var data = MSS2D.kr(m, [kick * cos(angle) * 0.15, kick * sin(angle) * 0.15]);
	var x = data[0].clip(-1, 1), y = data[1].clip(-1, 1), speed = data[2].clip(0, 1);
	var sig = Pulse.ar(y.linexp(-1, 1, 110, 440) * [1, 1.005], 0.3).sum;
	Pan2.ar(RLPF.ar(sig, speed.linexp(0, 1, 300, 6000), 0.25), x) * 0.15
}, m, 8);
)
