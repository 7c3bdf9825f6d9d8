// Instabilities and how to control them: a bright, stiff string tuned to 1760 Hz with
// 40 masses is beyond stability at one step per sample (its highest mode would turn more
// than half a step): tune says so, plays the highest stable fundamental instead
// (limited: true), and with enough sub-steps (loops) gives the pitch asked, stably.
// Left: that string; right: the same 40 masses tuned to 220 Hz at one step per sample.
// Run it live (select all, evaluate) or offline (the tests render it).
(
var bright = MSSModel(1).string(40), soft = MSSModel(1).string(40), loops, r;
r = bright.tune(1760, 1.2);                           // at 1 step per sample: limited
"at one step per sample: % Hz (limited: %)".format(r[\freq].round(0.1), r[\limited]).postln;
// the fewest sub-steps that play 1760 Hz (the highest stable freq grows with loops)
loops = (2 .. 16).detect { |n| bright.tune(1760, 1.2, loops: n)[\limited].not };
"with % loops: %".format(loops, bright.stability(loops: loops)[\message]).postln;
soft.tune(220, 1.2);
[bright, soft].do { |m| m.inForce(0, 5); m.outPos(0, 31, 3) };
MSSRender.play({
	var trig = Impulse.ar(1.5), hit = Decay2.ar(trig, 0.0001, 0.0008) * 0.02;
	LeakDC.ar([MSS1D.ar(bright, [hit], loops: loops), MSS1D.ar(soft, [hit])]).tanh
}, [bright, soft], 4);
)
