// End-to-end NRT renders through scsynth: analytic references, parameters, unit
// commands in a Score, control rate, live creation, bad input and divergence.
TestMSSRender : UnitTest {
	test_oscillator_matches_analytic {
		var m = MSSTestUtil.oscillatorModel(0.1);
		var y = MSSTestUtil.render({ MSS1D.ar(m) }, m, 0.05)[0];
		var err = (0..511).collect { |n| (y[n] - MSSTestUtil.oscillator(n, 0.1)).abs }.maxItem;
		this.assert(err < 2e-6, "S1 oscillator within 2e-6 of the analytic solution (max error %)".format(err));
	}

	test_kr_steps_once_per_block {
		var m = MSSTestUtil.oscillatorModel(0.1);
		var y = MSSTestUtil.render({ K2A.ar(MSS1D.kr(m)) }, m, 0.2)[0];
		// K2A ramps from the previous control value: block b + 1 starts on the b-th step's output
		var err = (0..100).collect { |b| (y[(b + 1) * 64] - MSSTestUtil.oscillator(b, 0.1)).abs }.maxItem;
		this.assert(err < 2e-6, ".kr: one step per control block (max error %)".format(err));
	}

	test_named_parameter_equals_fixed_stiffness {
		var fixed = MSSTestUtil.oscillatorModel(0.05);
		var param = MSSModel(1), a, b, c;
		param.param(\stiff, 0.2);
		param.addMass(0, 0); param.addMass(1, 1); param.addLink(0, 1, \stiff -> 0.5, 0, 0); param.outPos(0, 1);
		a = MSSTestUtil.render({ MSS1D.ar(fixed) }, fixed, 0.05)[0];
		b = MSSTestUtil.render({ MSS1D.ar(param, params: [0.1]) }, param, 0.05)[0];
		this.assertEquals(a, b, "K = 0.5 * stiff(0.1) renders exactly like K = 0.05");
		// an audio-rate parameter changes the sound: a slower oscillation with a lower K
		c = MSSTestUtil.render({ MSS1D.ar(param, params: (stiff: DC.ar(0.025))) }, param, 0.5)[0];
		this.assert(MSSTestUtil.risingCrossings(c, 0, 2399) < MSSTestUtil.risingCrossings(b, 0, 2399),
			"lower stiffness, lower frequency");
	}

	test_unit_commands_in_a_score {
		var m = MSSTestUtil.oscillatorModel(0.01), y, before, after, expected;
		// setK at 0.5 s quadruples the stiffness: the frequency doubles (S1: cos w = 1 - K/2)
		y = MSSTestUtil.render({ MSS1D.ar(m) }, m, 1.0, [[0.5, \setK, 0, 0.04]])[0];
		before = MSSTestUtil.risingCrossings(y, 0, 23999);
		after = MSSTestUtil.risingCrossings(y, 24064, 48063);
		expected = acos(1 - 0.02) / acos(1 - 0.005);
		this.assertFloatEquals(after / before, expected, "setK through MSSController in a Score", 0.1);
	}

	test_group_commands_and_live_creation {
		var m = MSSModel(1), y;
		m.addMass(0, 0, group: \anchor);
		m.outPos(0, 0);
		// grow the model while it plays: a mass, a link and a new output binding
		y = MSSTestUtil.render({ MSS1D.ar(m, capacity: 4) }, m, 0.2, [
			[0.05, \mass, 1, 1],
			[0.05, \link, 0, 1, 0.1, 0],
			[0.05, \outPos, 0, 1, 1],
			[0.1, \posX, \anchor, 0.5]
		])[0];
		this.assertEquals(y[100], 0.0, "before creation: the fixed mass at 0");
		this.assert(y.copyRange(2500, 4700).abs.maxItem > 0.5, "the created mass oscillates on the output");
		this.assert(y.copyRange(4900, 9000).maxItem > 1.4, "posX by group name moved the anchor (sum of both)");
	}

	test_bad_buffer_gives_silence_and_spares_others {
		var m = MSSTestUtil.oscillatorModel(0.1), y;
		m.asFloatArray; // valid model, but the UGen reads buffer 1, which holds a sine table
		y = MSSTestUtil.render({ [MSS1D.ar(5, numOutputs: 1), SinOsc.ar(440)] }, m, 0.05, numChannels: 2);
		this.assertEquals(y[0].maxItem - y[0].minItem, 0.0, "a missing model buffer plays silence");
		this.assert(y[1].abs.maxItem > 0.99, "the sine in the same synth still plays");
	}

	test_corrupt_model_is_refused {
		var good = MSSTestUtil.oscillatorModel(0.1), bad, y;
		bad = MSSModel(1); bad.addMass(1, 0); bad.outPos(0, 0);
		// a link to mass 9 can only come from a corrupt buffer: write one by hand
		bad.links.add((m1: 0, m2: 9, k: 0.1, d: 0, l0: 0, lPrev: 0));
		// MSSModel validates what it packs: let this one through to test the server
		MSSModel.validateOnPack = false;
		y = protect { MSSTestUtil.render({ [MSS1D.ar(bad), MSS1D.ar(good)] }, [good, bad], 0.05, numChannels: 2) } {
			MSSModel.validateOnPack = true };
		this.assertEquals(y[0].abs.maxItem, 0.0, "the corrupt model is silent");
		this.assert((y[1][10] - MSSTestUtil.oscillator(10)).abs < 1e-6, "the valid model next to it plays");
	}

	test_divergence_is_muted_not_nan {
		// K/M = 5 > 4: the oscillator is unstable and overflows to Inf within a few hundred samples
		var m = MSSTestUtil.oscillatorModel(5), y;
		m.pmpd(\min, -1e38); m.pmpd(\max, 1e38); // pmpd's default bounds (±1e6) would keep it finite
		y = MSSTestUtil.render({ MSS1D.ar(m) * 1e-30 }, m, 0.2)[0];
		this.assert(y.every { |v| v.isNaN.not and: { v.abs < inf } }, "no NaN or Inf reaches the output");
		this.assertEquals(y.keep(-100).abs.maxItem, 0.0, "the diverged model is muted");
		this.assert(y.keep(50).abs.maxItem > 0, "it played before diverging");
	}

	test_model_too_big_for_rt_memory_is_silent {
		var big = MSSModel(1), small = MSSTestUtil.oscillatorModel(0.1), y, previous = MSSRender.memSize;
		// not on supernova: 3.13 neither refuses an RTAlloc beyond its pool nor survives a
		// pool too small for the score's own bundles (tests/faults/check_faults.py)
		if(MSSRender.serverProgram == "supernova") { ^this };
		20000.do { |i| big.addMass(1, 0) };
		big.outPos(0, 0);
		MSSRender.memSize = 512; // KB: far too little for 20000 masses
		protect {
			y = MSSTestUtil.render({ [MSS1D.ar(big), MSS1D.ar(small), SinOsc.ar(440)] }, [small, big], 0.05, numChannels: 3);
		} { MSSRender.memSize = previous };
		this.assertEquals(y[0].abs.maxItem, 0.0, "the model that does not fit is silent");
		this.assert((y[1][10] - MSSTestUtil.oscillator(10)).abs < 1e-6, "a small model beside it plays");
		this.assert(y[2].abs.maxItem > 0.99, "a sine beside it plays");
	}
}
