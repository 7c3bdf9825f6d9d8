// MSSView: PNGs of a state are not blank (pixel variance), masses are drawn where the
// state puts them, colours follow a readout, and frames drawn from a state recorded
// during an NRT render show the motion (successive frames differ). MSSVoices: builds
// voices of every kind into a SynthDef that renders finite and not silent.
TestMSSView : UnitTest {
	// luminance variance over a grid of pixels, and the image
	*variance { |path|
		var image = Image.open(path), lum = List.new, mean;
		(0, 3 .. image.width - 1).do { |x| (0, 3 .. image.height - 1).do { |y|
			var c = image.getColor(x, y);
			lum.add((0.3 * c.red) + (0.59 * c.green) + (0.11 * c.blue))
		} };
		mean = lum.sum / lum.size;
		^[(lum.collect { |x| (x - mean).squared }.sum / lum.size), image]
	}

	*ring { |n = 12|
		var m = MSSModel(2);
		n.do { |i| m.addMass(1, [cos(2pi * i / n), sin(2pi * i / n)]) };
		n.do { |i| m.addLink(i, (i + 1) % n, 0.01, 0.001) };
		m.masses[0][\v] = [0.01, 0.02];
		^m
	}

	test_png_of_a_state_is_not_blank_and_puts_masses_where_the_state_says {
		var m = this.class.ring, view, slots, path = PathName.tmp +/+ "mss-view-%.png".format(1000000.rand);
		var var0, image, pts;
		m.viewReadout;
		m.readout(\speed, \vel, out: false);
		view = MSSView(m);
		// a state: the ring squashed into an ellipse, speeds rising with the index
		slots = FloatArray.newClear(m.numSlots);
		m.readoutSlots(\viewX).do { |s, i| slots[s] = 2 * cos(2pi * i / 12) };
		m.readoutSlots(\viewY).do { |s, i| slots[s] = 0.5 * sin(2pi * i / 12) };
		m.readoutSlots(\speed).do { |s, i| slots[s] = i };
		view.colorBy = \speed;
		view.sizeBy = \speed;
		view.state = slots;
		this.assertArrayFloatEquals(view.positions[3], [2 * cos(2pi * 3 / 12), 0.5 * sin(2pi * 3 / 12)], "positions from the slots", 1e-6);
		view.writePNG(path, 240, 160);
		#var0, image = this.class.variance(path);
		this.assert(var0 > 1e-4, "the PNG is not blank (luminance variance %)".format(var0));
		pts = m.plotPoints(240, 160, view.positions);
		this.assert(pts.collect(_[0]).maxItem - pts.collect(_[0]).minItem > (2.5 * (pts.collect(_[1]).maxItem - pts.collect(_[1]).minItem)),
			"drawn as the wide ellipse of the state, not the ring of the model");
		// the fastest mass is red, the slowest blue
		this.assert(image.getColor(*pts[11].round.asInteger).red > 0.6, "fast: red");
		this.assert(image.getColor(*pts[0].round.asInteger).blue > 0.6, "slow: blue");
		image.free;
		File.delete(path);
	}

	test_frames_from_a_state_recorded_in_nrt {
		var m = this.class.ring, dir = PathName.tmp +/+ "mss-frames-%".format(1000000.rand);
		var state = dir ++ ".wav", cond = Condition.new, frames, paths, v0, v1, img, diff = 0;
		m.viewReadout;
		m.outPos(0, 0);
		MSSRender.nrt(dir ++ "-out.wav", { K2A.ar(MSS2D.kr(m).asArray.first) * 0.1 }, m, 1,
			numChannels: 1, action: { cond.unhang }, state: (path: state, every: 100));
		cond.hang;
		frames = MSSView.readFrames(state);
		this.assert(frames.size >= 7, "a frame every 100 blocks for 1 s (%)".format(frames.size));
		paths = MSSView(m).trail_(3).writeFrames(dir, frames.keep(5), 160, 120);
		this.assertEquals(paths.collect { |p| PathName(p).fileName }, ["frame_00000.png", "frame_00001.png", "frame_00002.png", "frame_00003.png", "frame_00004.png"]);
		paths.do { |p| this.assert(this.class.variance(p)[0] > 1e-4, "% not blank".format(PathName(p).fileName)) };
		v0 = Image.open(paths[0]); v1 = Image.open(paths[4]);
		(0, 4 .. 159).do { |x| (0, 4 .. 119).do { |y| if(v0.getColor(x, y) != v1.getColor(x, y)) { diff = diff + 1 } } };
		this.assert(diff > 10, "the frames show motion (% pixels differ)".format(diff));
		v0.free; v1.free;
		paths.do(File.delete(_));
		File.delete(state); File.delete(dir ++ "-out.wav");
	}

	// 200 voices: a SynthDef too big for one OSC message goes to the NRT server as a file
	test_two_hundred_voices_render {
		var m = this.class.ring(200), out, def, func;
		m.readout(\speed, \vel);
		func = {
			var sp = m.readoutChannels(MSS2D.kr(m), \speed).lag(0.01);
			MSSVoices.splay(MSSVoices.filterBank(sp, { |i| Saw.ar(100 + i) }, { |x| 200 + (x * 1e5) },
				{ |x| 0.3 + x }, { |x| (x * 10).clip(0, 0.05) }, RLPF))
		};
		m.buffer = 0;
		def = SynthDef(\mssBigVoices, { Out.ar(0, func.value) });
		m.buffer = nil;
		this.assertEquals(MSSRender.defMessage(def)[0], \d_load, "a def of % bytes is loaded from a file".format(def.asBytes.size));
		out = MSSTestUtil.render(func, m, 0.2, numChannels: 2);
		this.assert(out[0].every { |x| x.isNaN.not and: { x.abs < inf } } and: { out[0].abs.maxItem > 1e-4 },
			"200 voices render (peak %)".format(out[0].abs.maxItem));
	}

	test_voices_render {
		var m = this.class.ring(8), out;
		m.readout(\speed, \vel);
		out = MSSTestUtil.render({
			var sp = m.readoutChannels(MSS2D.ar(m), \speed);
			var add = MSSVoices.additive(sp, { |x, i| 200 * (i + 1) }, { |x| x * 20 });
			var sub = MSSVoices.filterBank(sp, PinkNoise.ar, (1 .. 8) * 300, 0.1, { |x| x * 20 });
			var gran = MSSVoices.granular(sp, { |x| 5 + (x * 1e3) }, 0.02, freq: (1 .. 8) * 150, amp: 0.1);
			var mapped = MSSVoices.map(sp, { |x, i| x * i });
			MSSVoices.splay(add ++ sub ++ gran) ++ MSSVoices.panAz(4, mapped)
		}, m, 0.3, numChannels: 6);
		out.do { |c, i|
			this.assert(c.every { |x| x.isNaN.not and: { x.abs < inf } }, "channel % finite".format(i));
		};
		this.assert(out[0].abs.maxItem > 1e-4 and: { out[1].abs.maxItem > 1e-4 }, "stereo voices sound");
		this.assert(out.drop(2).collect { |c| c.abs.maxItem }.sum > 1e-6, "panAz channels carry the mapped data");
	}
}
