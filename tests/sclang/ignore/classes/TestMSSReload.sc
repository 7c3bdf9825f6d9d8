// reload in NRT (issue 19, items 5 and 7), each render compared with one that differs
// only in what is tested:
//   - after /n_set k NaN (0.05 s), k 0.05 (0.10 s) and reload (0.15 s) the model plays from
//     the reload on exactly as in a render where k never was NaN (before the fix: silent);
//   - a reload that fails (a readout naming mass 99, a network link to mass 99, a readout
//     larger than the synth was built for) leaves the previous model playing, sample for
//     sample as in a render without the reload (before the fix the new network sounded).
TestMSSReload : UnitTest {
	// a plucked chain of 6 masses, its links' K from the parameter \k, heard at mass 3;
	// stiffness: K per unit of k (another value: another model of the same size)
	*chain { |stiffness = 1|
		var m = MSSModel(1);
		m.param(\k, 0.1);
		m.addMass(0, 0);
		6.do { |i| m.addMass(1, 0.1 * sin(i + 1)) };
		m.addMass(0, 0);
		7.do { |i| m.addLink(i, i + 1, \k -> stiffness, 0.001) };
		m.outPos(0, 3);
		^m
	}

	// Renders func playing models (Buffers 0, 1, ...) with extra [time, msg] events added;
	// the first channel's samples.
	*render { |func, models, extra, controls, duration = 0.3|
		var score = MSSRender.score(func, models, duration, controls, 1);
		var path = PathName.tmp +/+ "mss-reload-%.wav".format(1000000.rand);
		var cond = Condition.new, ok = false, result;
		extra.do { |e| score.add(e) };
		score.sort;
		MSSRender.renderScore(score, path, duration, 1, 48000, { |success| ok = success; cond.unhang });
		cond.hang;
		if(ok.not) { Error("NRT render failed").throw };
		result = MSSTestUtil.read(path)[0];
		File.delete(path);
		^result
	}

	test_reload_recovers_after_a_NaN_parameter {
		// from a block after the reload's time (supernova acts on it one block later than scsynth)
		var m = this.class.chain, func = { |k = 0.1| MSS1D.ar(m, params: [k]) }, from = (0.15 * 48000).asInteger + 64;
		var cured, clean;
		cured = this.class.render(func, m, [[0.05, [\n_set, 1000, \k, 0.0 / 0.0]], [0.1, [\n_set, 1000, \k, 0.05]]], [[0.15, \reload]]);
		clean = this.class.render(func, m, [[0.1, [\n_set, 1000, \k, 0.05]]], [[0.15, \reload]]);
		this.assert(clean.drop(from).maxItem > 0.01, "the reference sounds after the reload");
		this.assert(cured.copyRange(from - 2000, from - 100).every(_ == 0), "the NaN muted the model");
		this.assertEquals(cured.drop(from).asArray, clean.drop(from).asArray,
			"NaN, k 0.05, reload: from the reload on, as if k never was NaN");
	}

	test_failed_reload_keeps_the_previous_model {
		var good = this.class.chain, other = this.class.chain(3), larger = this.class.chain(3);
		var func = { |k = 0.1| MSS1D.ar(good, params: [k]) }, reference, cases;
		var badReadout, badLink, data;
		good.readout(\x, \pos, [1, 2], out: false);
		other.readout(\x, \pos, [1, 2], out: false);
		larger.readout(\x, \pos, (1 .. 6), out: false);
		// the replacement Buffer's contents: another model with its readout's mass 2 made 99
		data = other.asFloatArray;
		data[data.size - other.readoutSection.size + 5] = 99;
		badReadout = data;
		// another model with link 0's first mass 99
		data = other.asFloatArray;
		data[MSSModel.headerSize + 6 + (8 * 6)] = 99; // header, bounds, 8 masses of 6 floats
		badLink = data;
		// another model with a larger readout than the synth was built with
		larger = larger.asFloatArray;
		reference = this.class.render(func, good, []);
		this.assert(reference.drop(4800).maxItem > 0.01, "the reference sounds");
		cases = [["a readout naming mass 99", badReadout], ["a link to mass 99", badLink],
			["a readout larger than the synth's", larger]];
		cases.do { |c|
			var got = this.class.render(func, good, [
				[0.1, [\b_alloc, 0, c[1].size, 1]], [0.1001, [\b_setn, 0, 0, c[1].size] ++ c[1].asArray]],
				[[0.1002, \reload]]);
			this.assertEquals(got.asArray, reference.asArray, c[0] ++ ": the previous model plays on unchanged");
		};
	}
}
