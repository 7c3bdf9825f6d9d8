// MSSRender: plays a scene (models + a synth function + timed pmpd messages) live,
// or renders the very same scene offline (NRT) into a sound file. The examples use it,
// so each one both plays and renders in the tests.

MSSRender {
	// When set, play renders offline into this path instead of playing live.
	classvar <>outputPath, <>onDone, <>pluginPaths;
	// Real-time memory of the NRT server, in KB (ServerOptions.memSize).
	classvar <>memSize = 262144;

	// The NRT score of a scene. models: the MSSModels the function plays; they get
	// buffer numbers 0, 1, ... controls: [[time, selector, args...], ...] pmpd messages
	// sent to the (first) network UGen of the synth, group names allowed.
	*score { |func, models, duration = 2, controls, numChannels = 2, defName = \mssScene|
		var def, msgs, ctl, nodeID = 1000, previous;
		models = models.asArray;
		previous = models.collect(_.buffer); // a live model keeps its Buffer afterwards
		models.do { |m, i| m.buffer = i };
		def = SynthDef(defName, { Out.ar(0, SynthDef.wrap(func)) });
		msgs = List.new;
		models.do { |m, i| m.bufferMessages(i).do { |msg| msgs.add([0.0, msg]) } };
		msgs.add([0.0, [\d_recv, def.asBytes]]);
		msgs.add([0.0, [\s_new, defName, nodeID, 0, 0]]);
		if(controls.notNil) {
			ctl = MSSController(nodeID, models.first, defName: defName);
			controls.do { |c| msgs.add([c[0]] ++ ctl.msgs(*c.drop(1))) };
		};
		msgs.add([duration, [\n_free, nodeID]]);
		models.do { |m, i| m.buffer = previous[i] };
		^Score(msgs.sort { |a, b| a[0] <= b[0] })
	}

	// Renders the scene to a float WAV at path; action receives true on success.
	*nrt { |path, func, models, duration = 2, controls, numChannels = 2, sampleRate = 48000, action, defName = \mssScene|
		var score = this.score(func, models, duration, controls, numChannels, defName);
		var osc = PathName.tmp +/+ "mss-render-%.osc".format(1000000.rand);
		var options = ServerOptions.new
			.numOutputBusChannels_(numChannels).numInputBusChannels_(0)
			.sampleRate_(sampleRate).memSize_(memSize).loadDefs_(false).verbosity_(-1);
		options.ugenPluginsPath = pluginPaths ?? { this.defaultPluginPaths };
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

	// Build folder plugins (MSS_BUILD_DIR) if set, plus the system's; nil: the server's default.
	*defaultPluginPaths {
		var build = "MSS_BUILD_DIR".getenv;
		^if(build.notNil) { [build +/+ "plugins", "/usr/lib/SuperCollider/plugins"] } { nil }
	}
}
