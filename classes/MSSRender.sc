// MSSRender: plays a scene (models + a synth function + timed pmpd messages) live,
// or renders the very same scene offline (NRT) into a sound file. The examples use it,
// so each one both plays and renders in the tests.

MSSRender {
	// When set, play renders offline into this path instead of playing live.
	classvar <>outputPath, <>onDone, <>pluginPaths;
	// Real-time memory of the NRT server, in KB (ServerOptions.memSize).
	classvar <>memSize = 262144;
	// Wire buffers of the NRT server (ServerOptions.numWireBufs): many-element synthesis
	// (one voice per mass, MSSVoices) needs far more than the default 64.
	classvar <>wireBufs = 4096;

	// The NRT score of a scene. models: the MSSModels the function plays; they get
	// buffer numbers 0, 1, ... controls: [[time, selector, args...], ...] pmpd messages
	// sent to the (first) network UGen of the synth, group names allowed.
	// state: record the first model's readout slots during the render, an Event
	// (path: a float WAV written at the end, one channel per slot, one frame per
	// `every` blocks, only frames the render filled; every: default 1; sampleRate, blockSize: the render's, for sizing).
	*score { |func, models, duration = 2, controls, numChannels = 2, defName = \mssScene, state|
		^this.prScore(models, { |msgs|
			var def = SynthDef(defName, { Out.ar(0, SynthDef.wrap(func)) }), nodeID = 1000, ctl;
			msgs.add([0.0, this.defMessage(def)]);
			msgs.add([0.0, [\s_new, defName, nodeID, 0, 0]]);
			if(controls.notNil) {
				ctl = MSSController(nodeID, models.asArray.first, defName: defName);
				controls.do { |c| msgs.add([c[0]] ++ ctl.msgs(*c.drop(1))) };
			};
			msgs.add([duration, [\n_free, nodeID]]);
		}, state, duration)
	}

	// The NRT score of a pattern (e.g. a Pbind) playing the SynthDefs defs, for duration
	// seconds; models get buffer numbers 0, 1, ..., also while the pattern is read, so
	// events can name them (\buf, Pseq([modelA, modelB]): a model is its buffer number).
	*patternScore { |pattern, models, duration = 2, defs|
		^this.prScore(models, { |msgs|
			defs.asArray.do { |def|
				def.asSynthDesc; // into SynthDescLib (not sent): events then send the def's own arguments
				msgs.add([0.0, this.defMessage(def)])
			};
			pattern.asScore(duration).score.do { |event| msgs.add(event) };
		})
	}

	// The message that gives the server a SynthDef: d_recv, or for a def too big for one
	// OSC message (hundreds of voices) d_load of a file written into the temp folder.
	*defMessage { |def|
		var bytes = def.asBytes, dir;
		if(bytes.size < 60000) { ^[\d_recv, bytes] };
		dir = PathName.tmp +/+ "mss-defs-%".format(1000000.rand);
		File.mkdir(dir);
		def.writeDefFile(dir);
		^[\d_load, dir +/+ def.name ++ ".scsyndef"]
	}

	// models' buffer messages (and the state recording Buffer, number models.size),
	// then what addEvents adds, as a time-sorted Score
	*prScore { |models, addEvents, state, duration = 2|
		var msgs = List.new, previous, stateBuf, frames, written, events;
		models = models.asArray;
		// a live model keeps its Buffers afterwards
		previous = models.collect { |m| [m.buffer, m.stateBuffer, m.stateEvery] };
		protect {
			models.do { |m, i| m.buffer = i; m.stateBuffer = nil; m.stateEvery = nil };
			if(state.notNil) {
				stateBuf = models.size;
				// the render runs at least duration * sampleRate / blockSize blocks and the UGen
				// writes a frame at blocks 0, every, 2 * every, ...: the first `written` frames
				// are surely filled; the file holds only those (the Buffer has room for more)
				frames = duration * (state[\sampleRate] ? 48000) / (state[\blockSize] ? 64) / (state[\every] ? 1);
				written = frames.floor.max(1).asInteger;
				models.first.stateBuffer = stateBuf;
				models.first.stateEvery = state[\every] ? 1;
				msgs.add([0.0, [\b_alloc, stateBuf, frames.ceil.asInteger + 2, models.first.numSlots.max(1)]]);
				msgs.add([duration, [\b_write, stateBuf, state[\path].standardizePath, "wav", "float", written, 0]]);
			};
			// Array force tables get buffers after the models' and the state's (their numbers go into the models)
			models.inject(models.size + (if(state.notNil) { 1 } { 0 })) { |next, m|
				var t = m.tableMessages(next);
				t[0].do { |msg| msgs.add([0.0, msg]) };
				t[1]
			};
			// the synth function first (an accuracy: plan sets the models' integrator, sub-steps
			// and precision when its SynthDef is built), the models' buffer messages before its
			// messages in the Score
			events = List.new;
			addEvents.(events);
			models.do { |m, i| m.bufferMessages(i).do { |msg| msgs.add([0.0, msg]) } };
			msgs.addAll(events);
		} {
			models.do { |m, i| m.buffer = previous[i][0]; m.stateBuffer = previous[i][1]; m.stateEvery = previous[i][2] };
		};
		^Score(msgs.sort { |a, b| a[0] <= b[0] })
	}

	// Renders the scene to a float WAV at path; action receives true on success.
	*nrt { |path, func, models, duration = 2, controls, numChannels = 2, sampleRate = 48000, action, defName = \mssScene, state|
		if(state.notNil) { state = state.copy; state[\sampleRate] = sampleRate };
		this.renderScore(this.score(func, models, duration, controls, numChannels, defName, state),
			path, duration, numChannels, sampleRate, action)
	}

	// Renders a pattern (see patternScore) to a float WAV at path.
	*nrtPattern { |path, pattern, models, duration = 2, defs, numChannels = 2, sampleRate = 48000, action|
		this.renderScore(this.patternScore(pattern, models, duration, defs),
			path, duration, numChannels, sampleRate, action)
	}

	// Renders any Score with MSS's plugins to a float WAV at path; action receives true on success.
	*renderScore { |score, path, duration = 2, numChannels = 2, sampleRate = 48000, action|
		var osc = PathName.tmp +/+ "mss-render-%.osc".format(1000000.rand);
		var options = ServerOptions.new
			.numOutputBusChannels_(numChannels).numInputBusChannels_(0).numWireBufs_(wireBufs)
			.sampleRate_(sampleRate).memSize_(memSize).loadDefs_(false).verbosity_(-1);
		options.ugenPluginsPath = pluginPaths ?? { this.defaultPluginPaths };
		Score.program = this.serverProgram;
		// supernova 3.13 stops at the last bundle, scsynth one block later: one block more
		// for supernova gives the same length from both
		if(this.serverProgram == "supernova") { duration = duration + (64 / sampleRate) };
		score.recordNRT(osc, path, nil, sampleRate, "WAV", "float", options,
			duration: duration, action: { |code|
				File.delete(osc);
				action.value(File.exists(path))
			});
	}

	// Plays the scene on a server (booted if needed) for duration seconds (nil: until
	// stopped), or renders it when outputPath is set.
	*play { |func, models, duration = 2, controls, numChannels = 2, server|
		server = server ? Server.default;
		if(outputPath.notNil) {
			^this.nrt(outputPath, func, models, duration, controls, numChannels, action: onDone)
		};
		server.waitForBoot {
			var synth, ctl;
			models.asArray.do { |m| m.load(server) }; // waits: we are in a Routine
			synth = func.play(server, outbus: 0);
			if(duration.notNil) { SystemClock.sched(duration, { synth.free; nil }) };
			if(controls.notNil) {
				server.sync;
				ctl = MSSController(synth, models.asArray.first);
				controls.do { |c, i|
					(c[0] - (controls[i - 1] ? [0])[0]).max(0).wait;
					ctl.send(*c.drop(1));
				};
			};
		};
	}

	// Plays a pattern with the SynthDefs defs on a server (booted if needed), after
	// loading the models, for duration seconds (nil: until it ends), or renders it when
	// outputPath is set.
	*playPattern { |pattern, models, duration = 2, defs, numChannels = 2, server|
		server = server ? Server.default;
		if(outputPath.notNil) {
			^this.nrtPattern(outputPath, pattern, models, duration, defs, numChannels, action: onDone)
		};
		server.waitForBoot {
			models.asArray.do { |m| m.load(server) };
			defs.asArray.do { |def| def.add };
			server.sync;
			(if(duration.notNil) { Pfindur(duration, pattern) } { pattern }).play;
		};
	}

	// The NRT server program: MSS_SERVER=supernova renders with supernova (the tests run
	// the same renders on both servers), otherwise scsynth.
	*serverProgram { ^if("MSS_SERVER".getenv == "supernova") { "supernova" } { "scsynth" } }

	// Build folder plugins (MSS_BUILD_DIR) if set, plus the system's; nil: the server's default.
	*defaultPluginPaths {
		var build = "MSS_BUILD_DIR".getenv;
		^if(build.notNil) { MSS.pluginPaths(build +/+ "plugins") } { nil }
	}
}
