// Visual synthesis (the MSS Guide's "Visual synthesis"): a model makes a film. A 2D ring
// of 24 masses, pushed at one mass, wobbles and twists, stepped once per control block;
// MSSRender records its state (MSSModel:viewReadout's positions and a speed readout)
// while it renders, and MSSView draws frames from it: the masses coloured by their
// speed, with trails of their last positions. Then the same ring, at audio rate, is
// heard: the positions of two opposite masses, left and right, kicked now and then.
// The frames go into a folder next to the rendered sound (offline) or into the temp
// folder (live); ffmpeg -i DIR/frame_%05d.png makes a video of them.
(
var base = (MSSRender.outputPath !? { |p| p.splitext[0] }) ?? { PathName.tmp +/+ "view_ring_frames" };
var dir = base ++ "-frames", state = base ++ "-state.wav";
var seen = MSSModel(2).ring(24, mass: 1, k: 0.02, d: 0.0001);
var heard = MSSModel(2).ring(24, mass: 1, k: 0.02, d: 0.00002);
seen.masses[0][\v] = [0.02, 0.006];
seen.viewReadout;                                // \viewX, \viewY: positions, in the state only
seen.readout(\speed, \vel, out: false);          // speeds, for the colours
heard.inForce(0, 0, 1);
heard.outPos(0, 0, 3); heard.outPos(1, 12, 3);
MSSRender.nrt(PathName.tmp +/+ "view_ring_frames-control.wav", { K2A.ar(MSS2D.kr(seen, numOutputs: 1)) }, seen, 2,
	state: (path: state, every: 50),
	action: { |ok|
		{
			// frames the render did not reach (the Buffer is a little longer) hold zeros
			var frames = if(ok) { MSSView.readFrames(state).reject { |f| f.every(_ == 0) } } { [] };
			if(frames.isEmpty) { "view_ring_frames: no state was recorded".postln } {
				"view_ring_frames: % frames, the last: %".format(frames.size,
					MSSView(seen).colorBy_(\speed).trail_(8).writeFrames(dir, frames, 320, 240).last).postln;
			};
			File.delete(state);
			MSSRender.play({
				LeakDC.ar(MSS2D.ar(heard, [Decay2.ar(Dust.ar(2), 0.001, 0.005) * 0.01])).tanh
			}, heard, duration: 3);
		}.defer
	});
)
