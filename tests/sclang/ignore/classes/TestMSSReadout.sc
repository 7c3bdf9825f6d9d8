// Readout through the real server (NRT): probes equal the output bindings' view of the
// same state, link lengths equal what the test computes from the probed positions,
// statistics equal their computation here over the probed values, and the state
// recorded during a render (MSSRender state:) holds the same values as the outputs.
TestMSSReadout : UnitTest {
	// a 2D chain of 6 masses between two fixed ends, plucked: moves in x and y
	*chain {
		var m = MSSModel(2);
		m.addMass(0, [0, 0]);
		6.do { |i| m.addMass(1 + (0.1 * i), [i + 1, 0.3 * sin(i + 1)], group: \string) };
		m.addMass(0, [7, 0]);
		7.do { |i| m.addLink(i, i + 1, 0.05, 0.002, 0.9, group: \springs) };
		m.masses[3][\v] = [0.02, 0.05];
		^m
	}

	test_layout_outlets_and_slots {
		var m = this.class.chain;
		m.outPos(0, 2);
		this.assertEquals(m.readout(\x, \pos, \string, \x), (1 .. 6), "probes take the next free outlets");
		this.assertEquals(m.stat(\vmean, \mean, \vel, \string), 7, "a stat: one outlet");
		m.test(\fast, \string, [[\vel, \ge, 0.01]]);
		this.assertEquals(m.count(\nfast, \fast), 8, "a count");
		m.readout(\len, \length, \springs, out: false);
		this.assertEquals(m.outlets, 9, "outlets of the UGen");
		this.assertEquals(m.readoutSlots(\x), (0 .. 5));
		this.assertEquals(m.readoutSlots(\vmean), [6]);
		this.assertEquals(m.readoutSlots(\fast), (7 .. 12), "the mask");
		this.assertEquals(m.readoutSlots(\len), (14 .. 20));
		this.assertEquals(m.numSlots, 21);
		this.assertEquals(m.asFloatArray.keep(-2 - m.readoutSection.size).keep(2), FloatArray[MSSModel.sectionMarker, m.readoutSection.size],
			"the readout section follows the model: marker and size");
		// pmpd keywords: posXSup 1 speedInf 3 -> two conditions
		m.test(\pm, \string, [\posXSup, 1, \speedInf, 3]);
		this.assertEquals(m.readouts.last[\conds].collect { |c| c.keep(4) }, [[\pos, 0, \ge, 1], [\vel, nil, \lt, 3]]);
		this.assert(try { m.readout(\bad, \length, \string); false } { true }, "a group without links has no link quantity");
		this.assert(try { m.readout(\x, \pos); false } { true }, "names are unique");
	}

	test_outputs_equal_engine_state_and_stats_their_computation {
		var m = this.class.chain, out, n = 6, check, maxErr = 0, statErr = 0, lenErr = 0;
		// the output bindings (an independent path in the engine) for x and y of each mass
		n.do { |i| m.outPos(i, i + 1, 1, 0); m.outPos(n + i, i + 1, 1, 1) };
		m.readout(\x, \pos, \string, \x);          // 12..17
		m.readout(\y, \pos, \string, \y);          // 18..23
		m.readout(\speed, \vel, \string);          // 24..29 (norm)
		m.readout(\len, \length, \springs);        // 30..36
		[\mean, \std, \min, \max].do { |st| m.stat(("s" ++ st).asSymbol, st, \vel, \string) }; // 37..40
		m.stat(\xmean, \mean, \pos, \string, \x);  // 41
		m.energy(\ek, \kinetic);                   // 42
		m.test(\right, \string, [[\pos, \x, \ge, 3.5]]);
		m.count(\nright, \right);                  // 43
		this.assertEquals(m.outlets, 44);
		out = MSSTestUtil.render({ MSS2D.ar(m) }, m, 0.05, numChannels: 44);
		(0, 7 .. 2300).do { |s| // (the synth is freed at 0.05 s = 2400 samples)
			var col = { |from, k| (from .. from + k - 1).collect { |c| out[c][s] } };
			var x = col.(12, n), y = col.(18, n), sp = col.(24, n), mean, std;
			maxErr = max(maxErr, (x - col.(0, n)).abs.maxItem.max((y - col.(n, n)).abs.maxItem));
			// link lengths from the probed positions (with the fixed ends at (0, 0) and (7, 0))
			7.do { |l|
				var p = { |i| if(i == 0) { [0, 0] } { if(i == 7) { [7, 0] } { [x[i - 1], y[i - 1]] } } };
				lenErr = max(lenErr, (out[30 + l][s] - (p.(l + 1) - p.(l)).squared.sum.sqrt).abs);
			};
			mean = sp.sum / n;
			std = ((sp - mean).squared.sum / n).sqrt;
			statErr = [statErr, (out[37][s] - mean).abs, (out[38][s] - std).abs, (out[39][s] - sp.minItem).abs,
				(out[40][s] - sp.maxItem).abs, (out[41][s] - (x.sum / n)).abs,
				(out[42][s] - n.collect { |i| 0.5 * m.masses[i + 1][\m] * sp[i].squared }.sum).abs].maxItem;
			this.assertEquals(out[43][s], x.count { |v| v >= 3.5 }.asFloat, "count of masses right of 3.5", false);
		};
		this.assertEquals(maxErr, 0.0, "probed positions equal the output bindings, sample for sample");
		this.assert(lenErr < 1e-5, "link lengths as computed from the positions (max error %)".format(lenErr));
		this.assert(statErr < 1e-6, "statistics as computed here (max error %)".format(statErr));
		this.assert(out[24].maxItem > 0.001, "it moves");
	}

	test_state_recorded_during_a_render {
		var m = this.class.chain, path = PathName.tmp +/+ "mss-state-%.wav".format(1000000.rand);
		var wav = PathName.tmp +/+ "mss-state-out-%.wav".format(1000000.rand);
		var cond = Condition.new, ok, frames, out;
		m.readout(\x, \pos, \string, \x);
		m.readout(\y, \pos, \string, \y);
		MSSRender.nrt(wav, { MSS2D.ar(m) }, m, 0.2, numChannels: 12,
			action: { |success| ok = success; cond.unhang }, state: (path: path, every: 2));
		cond.hang;
		this.assert(ok and: { File.exists(path) }, "the state file is written");
		frames = MSSTestUtil.read(path);
		out = MSSTestUtil.read(wav);
		this.assertEquals(frames.size, m.numSlots, "one channel per slot");
		// block b (every 2nd) is frame b/2: the state after the block's last sample
		[0, 10, 40].do { |f|
			var block = f * 2;
			12.do { |c| this.assertEquals(frames[c][f], out[c][(block * 64) + 63], "frame % slot %".format(f, c), false) };
		};
		File.delete(path); File.delete(wav);
	}
}
