// Motivations: real movement versus interpolation (the MSS Guide's first section).
// The same gesture, a target that jumps between random values, moves two filters: on the
// left through a linear ramp (constant speed, abrupt starts and stops), on the right
// through a mass on a spring following the target (it accelerates, overshoots, settles).
// A model stepped once per control block (.kr) is a control signal like any other.
// Run it live (select all, evaluate) or offline (the tests render it).
(
var m = MSSModel.fromPmpd(1, [
	[\mass, 0, 0],                     // the target: a fixed mass moved by input 0
	[\mass, 1, 0],                     // the follower
	[\link, 0, 1, 0.0012, 0.018],      // per control block: about 4 Hz, damping ratio 0.26
	[\inPos, 0, 0, 1], [\outPos, 0, 1, 1]]);
MSSRender.play({
	var target = Latch.kr(LFNoise0.kr(20).range(0, 1), Impulse.kr(1.5));
	var ramp = VarLag.kr(target, 0.25, warp: \lin);
	var spring = MSS1D.kr(m, [target]).clip(-0.2, 1.4);
	var source = Saw.ar([98, 98.3]) + Saw.ar([147.2, 146.8], 0.5);
	var freqs = [ramp, spring].collect { |x| x.linexp(-0.2, 1.4, 150, 5000) };
	RLPF.ar(source, freqs, 0.15) * 0.08
}, m, 6);
)
