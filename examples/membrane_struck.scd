// MSSMembrane: a struck membrane (a drum). A 24 x 24 membrane with fixed edges, tuned to
// 90 Hz, struck by short force bursts at points that change with each stroke, heard at
// two points (left and right). Its partials are those of a square membrane (1, 1.58, 2,
// 2.24, ... times the fundamental); the loss on the link dampers makes the strokes
// darken as they ring. Every other stroke also slackens the tension (a pitch bend).
// Run it live (select all, evaluate) or offline (the tests render it).
(
MSSRender.play({
	var trig = Impulse.ar(2.5);
	var hit = Decay2.ar(trig, 0.0003, 0.0025) * 12;
	var where = [TRand.ar(0.12, 0.45, trig), TRand.ar(0.12, 0.45, trig)];
	var bend = EnvGen.kr(Env([1, 1.25, 1], [0.01, 0.3]), Impulse.kr(1.25));
	MSSMembrane.ar(24, 24, 90 * bend, 1.6, hit, where, [[0.63, 0.71], [0.77, 0.52]], hfLoss: 0.8) * 0.004
}, nil, duration: 4);
)
