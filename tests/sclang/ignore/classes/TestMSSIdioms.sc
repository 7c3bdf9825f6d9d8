// SuperCollider idioms: a model per event (Pbind), multichannel expansion, buses.
TestMSSIdioms : UnitTest {
	// the oscillator's period in samples (docs/pmpd-scenarios.md §S1: cos w = 1 - K/2M)
	period { |k| ^2pi / acos(1 - (k / 2)) }

	measuredPeriod { |signal, from, to|
		var crossings = (from + 1 .. to).select { |i| signal[i - 1] < 0 and: { signal[i] >= 0 } };
		^(crossings.last - crossings.first) / (crossings.size - 1)
	}

	test_pbind_plays_a_model_per_event {
		var ks = [0.05, 0.1, 0.2], models = ks.collect { |k| MSSTestUtil.oscillatorModel(k) };
		var def = SynthDef(\mssTestVoice, { |buf, sustain = 0.2|
			Line.kr(dur: sustain, doneAction: 2); // ends the event
			Out.ar(0, MSS1D.ar(models[0], buffer: buf))
		});
		var pattern = Pbind(\instrument, \mssTestVoice, \buf, Pseq(models), \dur, 0.25, \legato, 0.8);
		var path = PathName.tmp +/+ "mss-test-pbind-%.wav".format(1000000.rand), cond = Condition.new, ok, y;
		MSSRender.nrtPattern(path, pattern, models, 1, [def], 1, action: { |success| ok = success; cond.unhang });
		cond.hang;
		this.assert(ok, "the pattern renders");
		y = MSSTestUtil.read(path)[0];
		File.delete(path);
		ks.do { |k, i|
			var start = i * 12000, p = this.measuredPeriod(y, start, start + 9000), first, err;
			this.assert((p / this.period(k) - 1).abs < 1e-3,
				"event % plays model % (K = %): period % samples, analytic %".format(i, i, k, p, this.period(k)));
			// each event's synth starts in the block its time falls in (silence before it),
			// from its model's initial state
			first = ((start - 64).max(0) .. start + 64).detect { |n| y[n] != 0 };
			err = (0..300).collect { |n| (y[first + n] - MSSTestUtil.oscillator(n, k)).abs }.maxItem;
			this.assert(err < 1e-5, "event % starts from model %'s initial state (max error %)".format(i, i, err));
		};
		this.assert(models.every { |m| m.buffer.isNil }, "the models keep no score buffer numbers afterwards");
	}

	test_an_array_of_models_makes_one_network_each {
		var ks = [0.1, 0.2], models = ks.collect { |k| MSSTestUtil.oscillatorModel(k) };
		var y = MSSTestUtil.render({ MSS1D.ar(models) }, models, 0.02, numChannels: 2);
		ks.do { |k, c|
			var err = (0..511).collect { |n| (y[c][n] - MSSTestUtil.oscillator(n, k)).abs }.maxItem;
			this.assert(err < 1e-5, "channel % is the model with K = % (max error %)".format(c, k, err));
		};
	}

	test_buffer_argument_is_init_time {
		var m = MSSTestUtil.oscillatorModel(0.1);
		this.assert(try { SynthDef(\mssTestKrBuf, { |buf| Out.ar(0, MSS1D.ar(m, buffer: buf)) }); true } { false },
			"a control (SynthDef argument) may give the buffer");
		this.assert(try { SynthDef(\mssTestArBuf, { Out.ar(0, MSS1D.ar(m, buffer: DC.ar(0))) }); false } { true },
			"an audio-rate buffer input is refused");
	}

	test_string_frequencies_expand {
		var freqs = [200, 300];
		var y = MSSTestUtil.render({ MSSString.ar(16, freqs, 2, Impulse.ar(0), 0.3, 0.3) }, [], 0.5, numChannels: 2);
		freqs.do { |f, c|
			var p = this.measuredPeriod(y[c], 2000, 23000);
			this.assert((48000 / p / f - 1).abs < 0.01, "channel % sounds % Hz (measured %)".format(c, f, 48000 / p));
		};
	}

	test_a_control_bus_carries_a_model_to_another_synth {
		// the model writes its position into a control bus; a second synth reads it
		var m = MSSTestUtil.oscillatorModel(0.1);
		var y = MSSTestUtil.render({
			var bus = 0; // control bus 0 of the NRT server
			Out.kr(bus, MSS1D.kr(m));
			K2A.ar(In.kr(bus))
		}, m, 0.2, numChannels: 1)[0];
		// In.kr reads this block's value: block b holds the b-th step
		var err = (1..100).collect { |b| (y[b * 64] - MSSTestUtil.oscillator(b - 1, 0.1)).abs }.maxItem;
		this.assert(err < 2e-6, "the bus carries the model's steps (max error %)".format(err));
	}
}
