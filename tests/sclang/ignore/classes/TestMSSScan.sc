// MSSScan and MSSShapeWriter through scsynth (NRT): the scan frequency (1 cent) at two
// update rates and for a chord, back-and-forth reading of a symmetric shape (even
// harmonics only) and the odd-harmonics recipe (FreqShift), the Buffer written by the
// shape writer against the discrete solution of a ring mode, SynthDef building, bad input.
TestMSSScan : UnitTest {

	// A ring of n masses whose rest shape (links at rest there) is a smooth curve.
	*restRing { |n = 32, k = 0.05, d = 0.001|
		var m = MSSModel(1).ring(n, k: k, d: d);
		n.do { |i| m.masses[i][\x][0] = cos(2pi * i / n) + (0.3 * cos((4pi * i / n) + 1)) };
		m.links.do { |l| var len = m.currentLength(l[\m1], l[\m2]); l[\l0] = len; l[\lPrev] = len };
		^m
	}

	*cents { |f, ref| ^1200 * log2(f / ref) }

	*finite { |x| ^x.isNaN.not and: { x.abs != inf } }

	test_build_and_errors {
		var m = this.class.restRing, def, u;
		m.buffer = 0;
		def = SynthDef(\testMSSScanBuild, { Out.ar(0, MSSScan.ar(m, [220, 330, 440], 200, [\pos, \vel],
			read: [\forward, \backForth], shapeBuf: 5, shapeFormat: \wavetable)) });
		u = def.children.detect { |x| x.isKindOf(MSSScan) };
		this.assertEquals(u.channels.size, 3, "one output per scanner");
		this.assertEquals(u.inputs.keep(10), [0, 3, 1, -1, 0, -1, 5, 1, 0, 0], "init-time settings");
		this.assertEquals(u.inputs.copyRange(22, 33), [0, 0, 0, 220, 1, 0, 1, 330, 0, 0, 0, 440],
			"per scanner: quantity, table, read, frequency (quantity and read wrap)");
		def = SynthDef(\testMSSScanPhase, { Out.ar(0, MSSScan.ar(m, phase: LFSaw.ar(100), table: \ordered)) });
		u = def.children.detect { |x| x.isKindOf(MSSScan) };
		this.assertEquals(u.inputs.copyRange(22, 24), [0, 1, 2], "a phase signal: waveshaper mode");
		def = SynthDef(\testMSSShapeWriterBuild, { MSSShapeWriter.kr(m, 3, 50, \acc, format: \shaper) });
		u = def.children.detect { |x| x.isKindOf(MSSShapeWriter) };
		this.assertEquals(u.inputs.keep(10), [0, 0, 1, -1, 0, -1, 3, 2, 2, 0], "the writer: no scanner");
		[\shapeBuf, \buf].do { |key| // shapeBuf, as MSSScan's; buf, its former name
			def = SynthDef(\testMSSShapeWriterKey, {
				MSSShapeWriter.performKeyValuePairs(\kr, [\model, m, key, 3, \updateRate, 50, \quantity, \acc, \format, \shaper]) });
			this.assertEquals(def.children.detect { |x| x.isKindOf(MSSShapeWriter) }.inputs.keep(10),
				[0, 0, 1, -1, 0, -1, 3, 2, 2, 0], "the writer's Buffer given as %:".format(key));
		};
		this.assertException({ SynthDef(\x, { MSSScan.ar(MSSModel(2).ring(8).buffer_(0)) }) }, Error, "a 2D model");
		this.assertException({ SynthDef(\x, { MSSScan.ar(m, read: \sideways) }) }, Error, "an unknown reading");
		this.assertException({ SynthDef(\x, { MSSScan.ar(m, interp: LFNoise0.kr) }) }, Error, "init-time input");
		this.assertException({ SynthDef(\x, { MSSShapeWriter.kr(m) }) }, Error, "the writer needs a Buffer");
		this.assertException({ SynthDef(\x, { MSSScan.ar(MSSModel(1).ring(8)) }) }, Error, "a model not loaded");
	}

	test_nrt_fundamental_at_two_update_rates_and_a_chord {
		var m = this.class.restRing, chord = [220, 277.18, 329.63], sr = 48000;
		[100, 1000].do { |rate|
			var out = MSSTestUtil.render({
				MSSScan.ar(m, chord, rate, trig: Impulse.kr(0), exciteAmp: 0.03, centre: 0.002) * 0.3
			}, m, 0.5, nil, 3);
			chord.do { |f, i|
				var peak = TestMSSString.peakFrequency(out[i], sr, f - 20, f + 20, 0, 24000);
				this.assert(this.class.cents(peak, f).abs < 1,
					"update rate % Hz: channel % peaks at % Hz (scan %)".format(rate, i, peak, f));
				this.assert(out[i].every { |x| this.class.finite(x) }, "finite");
			};
		};
	}

	test_nrt_back_and_forth_and_odd_harmonics_recipe {
		var n = 33, m = MSSModel(1).ring(n, k: 0, d: 0), f = 250, sr = 48000, out, mag;
		// a symmetric shape that does not move (no stiffness)
		n.do { |i| m.masses[i][\x][0] = exp(((i - 16) / 5).squared.neg) + (0.3 * cos(2pi * (i - 16) / 32)) };
		out = MSSTestUtil.render({
			var back = MSSScan.ar(m, f, read: \backForth);
			[back * 0.5, FreqShift.ar(back, f.neg) * 0.5]
		}, m, 0.5, nil, 2);
		mag = { |x, h| TestMSSString.dftMag(x, 4800, 19200, sr, h * f) };
		[2, 4].do { |h| this.assert(mag.(out[0], h) > (1000 * mag.(out[0], h - 1)),
			"back and forth: harmonic % (%) far above harmonic % (%)".format(h, mag.(out[0], h), h - 1, mag.(out[0], h - 1))) };
		// shifted down by f: the partials 2f, 4f, 6f land on f, 3f, 5f (odd harmonics of f)
		[1, 3].do { |h| this.assert(mag.(out[1], h) > (30 * mag.(out[1], h + 1)),
			"shifted: odd harmonic % (%) far above even harmonic % (%)".format(h, mag.(out[1], h), h + 1, mag.(out[1], h + 1))) };
	}

	test_nrt_shape_writer_buffer_is_the_model_state {
		var n = 32, k = 3, a = 0.5, kk = 0.05, m = MSSModel(1).ring(n, k: kk, d: 0), score, path, osc, wav;
		var cond = Condition.new, data, lambda, theta, c, best = inf, bestN, options;
		n.do { |i| m.masses[i][\x][0] = a * sin(2pi * k * i / n) };
		m.links.do { |l| l[\lPrev] = m.currentLength(l[\m1], l[\m2]) }; // rest length 0: the shape is a mode
		path = PathName.tmp +/+ "mss-shape-%.wav".format(1000000.rand);
		wav = PathName.tmp +/+ "mss-shape-out-%.wav".format(1000000.rand);
		osc = PathName.tmp +/+ "mss-shape-%.osc".format(1000000.rand);
		m.buffer = 0;
		score = Score(m.bufferMessages(0).collect { |msg| [0.0, msg] } ++ [
			[0.0, [\b_alloc, 1, n, 1]],
			[0.0, [\d_recv, SynthDef(\testMSSShapeWriter, {
				Out.ar(0, K2A.ar(MSSShapeWriter.ar(m, 1, 3000)) * 0) }).asBytes]],
			[0.0, [\s_new, \testMSSShapeWriter, 1000, 0, 0]],
			[0.05, [\b_write, 1, path, "wav", "float"]],
			[0.1, [\n_free, 1000]]
		]);
		options = ServerOptions.new.numOutputBusChannels_(1).numInputBusChannels_(0).sampleRate_(48000)
			.loadDefs_(false).verbosity_(-1);
		options.ugenPluginsPath = MSSRender.defaultPluginPaths;
		score.recordNRT(osc, wav, nil, 48000, "WAV", "float", options, duration: 0.1, action: { cond.unhang });
		cond.hang;
		data = MSSTestUtil.read(path)[0];
		[osc, wav, path].do { |p| File.delete(p) };
		this.assertEquals(data.size, n, "the Buffer holds the state");
		// x_i(t) = a (cos(theta t) + c sin(theta t)) sin(2 pi k i / n) after t updates (pmpd's integrator)
		lambda = 4 * kk * sin(pi * k / n).squared;
		theta = acos(1 - (lambda / 2)); c = lambda.neg / (2 * sin(theta));
		(100 .. 200).do { |t|
			var amp = a * (cos(theta * t) + (c * sin(theta * t)));
			var err = n.collect { |i| (data[i] - (amp * sin(2pi * k * i / n))).abs }.maxItem;
			if(err < best) { best = err; bestN = t };
		};
		this.assert(best < 1e-4, "the written shape is the ring mode after % updates (error %)".format(bestN, best));
		this.assert((bestN - 150).abs <= 4, "about 0.05 s * 3000 updates (%)".format(bestN));
	}

	test_nrt_bad_input_gives_silence_or_finite_output {
		var m2 = MSSModel(2).ring(8), m = this.class.restRing(16), out;
		m.minBounds = -3e38 ! 3; m.maxBounds = 3e38 ! 3; // no bounds: a stiff model overflows
		out = MSSTestUtil.render({ MSSScan.ar(0, 220) }, [m2], 0.05, nil, 1); // buffer 0: the 2D model
		this.assert(out[0].every { |x| x == 0 }, "a 2D model: silence");
		out = MSSTestUtil.render({
			[MSSScan.ar(m, DC.ar(0) / 0, DC.kr(0) / 0, stiff: DC.kr(inf), centre: DC.kr(0) / 0),
				MSSScan.ar(m, 220, 48000, stiff: 1e6)] // diverges: muted
		}, m, 0.1, nil, 2);
		this.assert(out.flat.every { |x| this.class.finite(x) }, "NaN and Inf inputs, divergence: finite output");
		this.assert(out[1].keep(-100).every { |x| x == 0 }, "a diverged model is muted");
	}
}
