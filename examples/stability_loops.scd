// Instabilities and how to control them: a bright, stiff string tuned to 1760 Hz with
// 40 masses is unstable at one step per sample (its highest mode turns more than half a
// step); MSSModel.stability says so and how many sub-steps it needs, and tune with that
// many loops gives the same pitch stably. Left: that string; right: the same 40 masses
// tuned to 220 Hz, stable at one step per sample.
// Run it live (select all, evaluate) or offline (the tests render it).
(
var bright = MSSModel(1).string(40), soft = MSSModel(1).string(40), loops;
bright.tune(1760, 1.2);                               // at 1 step per sample: unstable
loops = bright.stability[\loopsNeeded];
"at one step per sample: %".format(bright.stability[\message]).postln;
bright.tune(1760, 1.2, loops: loops);                 // the same string with sub-steps
"with % loops: %".format(loops, bright.stability(loops: loops)[\message]).postln;
soft.tune(220, 1.2);
[bright, soft].do { |m| m.inForce(0, 5); m.outPos(0, 31, 3) };
MSSRender.play({
	var trig = Impulse.ar(1.5), hit = Decay2.ar(trig, 0.0001, 0.0008) * 0.02;
	LeakDC.ar([MSS1D.ar(bright, [hit], loops: loops), MSS1D.ar(soft, [hit])]).tanh
}, [bright, soft], 4);
)
