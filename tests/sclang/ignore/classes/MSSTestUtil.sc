// Helpers for the MSS sclang tests: blocking NRT renders read back as channel arrays.
MSSTestUtil {
	// Renders a scene with MSSRender.nrt (call inside a Routine); returns channels.
	*render { |func, models, duration = 0.1, controls, numChannels = 1|
		var path = PathName.tmp +/+ "mss-test-%.wav".format(1000000.rand);
		var cond = Condition.new, ok = false, result;
		MSSRender.nrt(path, func, models, duration, controls, numChannels,
			action: { |success| ok = success; cond.unhang });
		cond.hang;
		if(ok.not) { Error("NRT render failed").throw };
		result = this.read(path);
		File.delete(path);
		^result
	}

	*read { |path|
		var file = SoundFile.openRead(path), data;
		data = FloatArray.newClear(file.numFrames * file.numChannels);
		file.readData(data);
		file.close;
		^data.unlace(file.numChannels)
	}

	// The harmonic oscillator's n-th output sample for cos w = 1 - K/(2M)
	// (docs/pmpd-scenarios.md §S1).
	*oscillator { |n, k = 0.1, m = 1|
		var w = acos(1 - (k / (2 * m)));
		^cos((w * (n + 1)) + (w / 2)) / cos(w / 2)
	}

	// Zero crossings (rising) in a range of samples: a frequency estimate.
	*risingCrossings { |signal, from = 0, to|
		var count = 0;
		to = to ?? { signal.size - 1 };
		(from + 1 .. to).do { |i| if(signal[i - 1] < 0 and: { signal[i] >= 0 }) { count = count + 1 } };
		^count
	}

	*oscillatorModel { |k = 0.1|
		^MSSModel.fromPmpd(1, [[\mass, 0, 0], [\mass, 1, 1], [\link, 0, 1, k, 0], [\outPos, 0, 1, 1]])
	}

	// Stability at the extremes (issue 18, item 4): for every mass (M), stiffness (K) and
	// power (pow: 1 a link, else an NLlink of that power) an oscillator (a mass at x = 1
	// linked to a fixed mass at 0, heard at its position), each integrator in float and
	// double rendered offline for `duration` s (inside a Routine). Returns one Event per
	// cell and scheme: mass, k, pow, integrator, precision, stable (the estimate's verdict,
	// MSSModel.stability), plan (MSSModel.plan((cents: 50)) of the cell: its message, once
	// per mass, k and pow), finite (every rendered sample finite), late (the largest |x| of
	// the last 600 samples), render (\bounded, \muted: silent at the end after the server
	// muted it, \atBounds: held at the 1e6 bounds).
	*stabilityGrid { |masses, ks, pows, schemes, bits, duration = 0.05|
		var rows = List.new;
		schemes = schemes ? #[\pmpd, \verlet, \forestRuth, \implicit];
		bits = bits ? #[32, 64];
		masses.do { |mass| ks.do { |k| pows.do { |pow|
			var models = List.new, keys = List.new, x, plan;
			var make = {
				var m = MSSModel.fromPmpd(1, [[\mass, 0, 0], [\mass, mass, 1], [\outPos, 0, 1, 1]]);
				if(pow == 1) { m.addLink(0, 1, k, 0, 0) } { m.addNLLink(0, 1, k, 0, pow) };
				m
			};
			plan = try { make.value.plan((cents: 50)) } { |e| (message: "plan error: " ++ e.errorString, met: false) };
			schemes.do { |s| bits.do { |b|
				var m = make.value;
				m.integrator = s; m.precision = b;
				models.add(m); keys.add([s, b]);
			} };
			x = this.render({ models.collect { |m| MSS1D.ar(m) } }, models.asArray, duration, numChannels: models.size);
			models.do { |m, i|
				var y = x[i], late = y.copyRange(y.size - 600, y.size - 1).abs.maxItem;
				var finite = y.every { |v| v.isNaN.not and: { v.abs < inf } };
				rows.add((mass: mass, k: k, pow: pow, integrator: keys[i][0], precision: keys[i][1],
					stable: m.stability[\stable], plan: plan, finite: finite, late: late,
					outcome: case { late == 0 } { \muted } { late >= 1e5 } { \atBounds } { \bounded }));
			};
		} } };
		^rows
	}
}
