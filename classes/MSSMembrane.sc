// MSSMembrane: a fast membrane of width x height masses moving in one direction, tuned
// in Hz and seconds (or driven by per-step link coefficients), excited and heard at
// continuous (x, y) positions. The server side is plugins/MSSString/MSSString.cpp; the
// physics, the equivalent MSS1D model and the meaning of positions are in
// plugins/engine/mss_membrane.hpp. The argument handling and the input layout are MSSRegular's
// (MSSRegular.sc), shared with MSSString.

MSSMembrane : MSSRegular {
	*ar { |width = 16, height = 16, freq, t60, excite = 0, excitePos = #[0.3, 0.4], pickupPos = #[0.7, 0.6],
		inharm, hfLoss, border = \fixed, exciteType = \force, exciteGate = 1, pickupType = \pos, loops = 1,
		k, d, k2, dg, stateBuf = -1, accuracy|
		// accuracy: an Event as *plan takes: loops from the cheapest plan that meets it
		accuracy !? { loops = this.prPlanLoops([width, height], ["width", "height"], freq, t60, accuracy, hfLoss, inharm, border) };
		^this.prNew([width, height], ["width", "height"], freq, t60, excite, excitePos, pickupPos, inharm, hfLoss,
			border, exciteType, exciteGate, pickupType, loops, k, d, k2, dg, stateBuf)
	}

	// The highest fundamental (Hz) this membrane plays with decay t60 (s): any freq above it
	// plays this (and the server posts it). hfLoss does not lower it (the loss the link
	// dampers cannot carry moves to ground damping). Arguments as in *ar; sampleRate in Hz.
	*maxFreq { |width = 16, height = 16, t60 = 2, hfLoss = 0.5, inharm = 0, border = \fixed, loops = 1, sampleRate = 48000|
		^this.prMaxFreq([width, height], ["width", "height"], t60, hfLoss, inharm, border, loops, sampleRate)
	}

	*initTimeInputs { |inputs| ^this.prInitTimeIndices(inputs, 11, 8, 9, 5, 3) }
	*prSizeNames { ^["width", "height"] }
	*prCountsIndex { ^8 } // the input holding the number of exciters (then of pickups)

	// Renders offline (NRT) the synth func makes and returns the state it left in a
	// stateBuf after `duration` seconds: func receives the buffer number (give it to
	// MSSMembrane.ar's stateBuf) and returns the signal (ignored); action receives the
	// positions and the smoothed RMS amplitudes of the width * height masses, row by row
	// (nil, nil if the render failed), on the AppClock. Works without a booted server.
	*renderState { |width, height, duration = 2, func, action, sampleRate = 48000|
		var def, score, tmp = PathName.tmp +/+ "mss-state-%".format(1000000.rand), options;
		var statePath = tmp ++ "-state.wav", osc = tmp ++ ".osc", out = tmp ++ "-out.wav";
		def = SynthDef(\mssMembraneState, { Out.ar(0, func.value(0).asArray.sum) });
		score = Score([
			[0.0, [\b_alloc, 0, width * height, 2]],
			[0.0, [\d_recv, def.asBytes]],
			[0.0, [\s_new, \mssMembraneState, 1000, 0, 0]],
			[duration, [\b_write, 0, statePath, "wav", "float"]],
			[duration + 0.01, [\n_free, 1000]]
		]);
		options = ServerOptions.new.numOutputBusChannels_(1).numInputBusChannels_(0).sampleRate_(sampleRate)
			.memSize_(MSSRender.memSize).loadDefs_(false).verbosity_(-1);
		options.ugenPluginsPath = MSSRender.pluginPaths ?? { MSSRender.defaultPluginPaths };
		score.recordNRT(osc, out, nil, sampleRate, "WAV", "float", options, duration: duration + 0.02,
			action: {
				var file = SoundFile.openRead(statePath), data;
				if(file.isNil) { { action.value(nil, nil) }.defer } {
					data = FloatArray.newClear(file.numFrames * file.numChannels);
					file.readData(data);
					file.close;
					[statePath, osc, out].do { |p| if(File.exists(p)) { File.delete(p) } };
					data = data.unlace(2);
					// on the AppClock, where Qt (writePNG, views) may be used
					{ action.value(data[0], data[1]) }.defer
				}
			});
	}

	// Writes a picture of one value per mass (row by row, width * height values, e.g. the
	// amplitude channel of a stateBuf) as a PNG: each mass a square of `scale` pixels,
	// its colour from black through blue and orange to white with the value relative to
	// the largest (to the power gamma). Works headless (offscreen Qt); call it on the
	// AppClock (Qt's thread: in a { }.defer, or a renderState action). Returns the path.
	*writePNG { |values, width, height, path, scale = 8, gamma = 0.5|
		var image, top, size;
		values = values.asArray;
		if(values.size < (width * height)) {
			Error("MSSMembrane.writePNG: % values for % x % masses".format(values.size, width, height)).throw
		};
		top = values.keep(width * height).abs.maxItem.max(1e-30);
		size = scale.asInteger.max(1);
		image = Image.new(width * size, height * size);
		image.draw {
			height.do { |j|
				width.do { |i|
					Pen.fillColor = this.colorFor((values[(j * width) + i].abs / top) ** gamma);
					Pen.fillRect(Rect(i * size, j * size, size, size));
				}
			}
		};
		image.write(path.standardizePath, "png");
		image.free;
		^path
	}

	// The colour of a level from 0 (black) to 1 (white), through blue and orange.
	*colorFor { |level|
		var stops = [[0, 0, 0], [0.05, 0.1, 0.6], [0.9, 0.45, 0.05], [1, 1, 1]];
		var x = level.clip(0, 1) * (stops.size - 1), i = x.floor.asInteger.min(stops.size - 2), f = x - i;
		var c = (stops[i] * (1 - f)) + (stops[i + 1] * f);
		^Color(c[0], c[1], c[2])
	}
}
