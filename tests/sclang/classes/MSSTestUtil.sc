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
}
