// Errors that say what to do (issue 15, item 5, outside MSSController): a freed or
// never-loaded Buffer, init-time arguments named by their argument, a model without
// outputs, MSSView polling a freed Buffer, MSS.pluginsFrom.
TestMSSErrors : UnitTest {
	// The message of the Error func throws (nil if none).
	*errorOf { |func| ^try { func.value; nil } { |e| e.errorString } }

	// A Buffer object (no server needed: Buffer.new only takes a number), then freed.
	*freedBuffer {
		var b = Buffer.new(Server.default, 8, 1);
		b.free;
		^b
	}

	test_freed_buffer_on_play_and_update {
		var m = MSSTestUtil.oscillatorModel, e;
		e = this.class.errorOf({ SynthDef(\mssErrors, { Out.ar(0, MSS1D.ar(m)) }) });
		this.assert(e.notNil and: { e.contains("has no Buffer") and: { e.contains("m.load(s)") } },
			"never loaded: say to load it (%)".format(e));
		m.buffer = this.class.freedBuffer;
		e = this.class.errorOf({ SynthDef(\mssErrors, { Out.ar(0, MSS1D.ar(m)) }) });
		this.assert(e.notNil and: { e.contains("MSS1D: the model's Buffer was freed: load it again with m.load(s), or use MSSDef") },
			"play with a freed Buffer (%)".format(e));
		e = this.class.errorOf({ m.update });
		this.assert(e.notNil and: { e.contains("MSSModel.update: the model's Buffer was freed") }, "update (%)".format(e));
		e = this.class.errorOf({ SynthDef(\mssErrors, { Out.ar(0, MSSScan.ar(m)) }) });
		this.assert(e.notNil and: { e.contains("MSSScan: the model's Buffer was freed") }, "MSSScan (%)".format(e));
		e = this.class.errorOf({ SynthDef(\mssErrors, { Out.ar(0, MSS1D.ar(m, buffer: this.class.freedBuffer)) }) });
		this.assert(e.notNil and: { e.contains("was freed") }, "a freed Buffer given as buffer (%)".format(e));
		e = this.class.errorOf({ [\buf, m].asControlInput });
		this.assert(e.notNil and: { e.contains("was freed") }, "as a Synth argument (%)".format(e));
		m.buffer = 3;
		this.assertEquals(m.asControlInput, 3, "a Synth argument: the buffer number");
		this.assert(this.class.errorOf({ SynthDef(\mssErrors, { Out.ar(0, MSS1D.ar(m)) }) }).isNil,
			"a buffer number still plays");
	}

	// One rule for loops in every UGen that has it: an Integer from 1 to 1024, refused the
	// same way (the server refuses it the same way too: tests/rtsafety/test_rt_limits.cpp)
	test_loops_refused_the_same_way {
		var m = MSSTestUtil.oscillatorModel, e1, e2, e3;
		m.buffer = 0;
		[2.5, 0, 1025, 2.0].do { |loops|
			e1 = this.class.errorOf({ SynthDef(\mssErrors, { Out.ar(0, MSS1D.ar(m, loops: loops)) }) });
			e2 = this.class.errorOf({ SynthDef(\mssErrors, { Out.ar(0, MSSString.ar(16, 220, loops: loops)) }) });
			e3 = this.class.errorOf({ SynthDef(\mssErrors, { Out.ar(0, MSSMembrane.ar(8, 8, 220, loops: loops)) }) });
			this.assert(e1.notNil and: { e1.contains("MSS1D: loops must be an Integer from 1 to 1024 (init-time), not %".format(loops)) },
				"MSS1D refuses loops % (%)".format(loops, e1));
			this.assert(e2.notNil and: { e2.contains("MSSString: loops must be an Integer from 1 to 1024 (init-time), not %".format(loops)) },
				"MSSString refuses loops % (%)".format(loops, e2));
			this.assert(e3.notNil and: { e3.contains("MSSMembrane: loops must be an Integer from 1 to 1024 (init-time), not %".format(loops)) },
				"MSSMembrane refuses loops % (%)".format(loops, e3));
		};
		e1 = this.class.errorOf({ SynthDef(\mssErrors, { Out.ar(0, MSS1D.ar(m, loops: 3)) }) });
		this.assert(e1.isNil, "MSS1D takes loops 3 (%)".format(e1));
	}

	// (MSSScan, MSSShapeWriter, MSSString and MSSMembrane check most of theirs before the
	// UGen is made; their checkInputs names the argument too)
	test_init_time_arguments_by_name {
		var m = MSSTestUtil.oscillatorModel, e;
		m.buffer = 0;
		e = this.class.errorOf({ SynthDef(\mssErrors, { Out.ar(0, MSS1D.ar(m, loops: SinOsc.kr(1).range(1, 2))) }) });
		this.assert(e.notNil and: { e.contains("MSS1D: loops must be a number (init-time)") }, "loops (%)".format(e));
		e = this.class.errorOf({ SynthDef(\mssErrors, { Out.ar(0, MSS1D.ar(m, stateEvery: LFNoise0.kr(1))) }) });
		this.assert(e.notNil and: { e.contains("stateEvery must be a number (init-time)") }, "stateEvery (%)".format(e));
		e = this.class.errorOf({ SynthDef(\mssErrors, { Out.ar(0, MSS1D.ar(m, buffer: DC.ar(0))) }) });
		this.assert(e.notNil and: { e.contains("model (its buffer) must be a number or a control") }, "an audio buffer (%)".format(e));
		e = this.class.errorOf({ SynthDef(\mssErrors, { Out.ar(0, MSSModal.ar(\modes.kr(0), numOutputs: 1)) }) });
		this.assert(e.notNil and: { e.contains("MSSModal: modes (its buffer) must be a number (init-time)") }, "MSSModal (%)".format(e));
		e = this.class.errorOf({ SynthDef(\mssErrors, { Out.ar(0, MSSScan.ar(0, trajectory: \traj.ir(0) + DC.kr(0))) }) });
		this.assert(e.notNil and: { e.contains("MSSScan: trajectory must be") }, "MSSScan (%)".format(e));
		e = this.class.errorOf({ SynthDef(\mssErrors, { Out.ar(0, MSSShapeWriter.kr(0, 1, exciteBuf: \e.ir(0) + DC.kr(0))) }) });
		this.assert(e.notNil and: { e.contains("exciteBuf must be") }, "MSSShapeWriter (%)".format(e));
		e = this.class.errorOf({ SynthDef(\mssErrors, { Out.ar(0, MSSString.ar(16, 220, stateBuf: \s.ir(0) + DC.kr(0))) }) });
		this.assert(e.notNil and: { e.contains("MSSString: stateBuf must be") }, "MSSString (%)".format(e));
		e = this.class.errorOf({ SynthDef(\mssErrors, { Out.ar(0, MSSMembrane.ar(8, 8, 220, stateBuf: \s.ir(0) + DC.kr(0))) }) });
		this.assert(e.notNil and: { e.contains("MSSMembrane: stateBuf must be") }, "MSSMembrane (%)".format(e));
	}

	test_model_without_outputs_warns_at_build {
		var m = MSSModel.fromPmpd(1, [[\mass, 0, 0], [\mass, 1, 1], [\link, 0, 1, 0.1, 0]]);
		m.buffer = 0;
		MSSNetwork.lastWarning = nil;
		SynthDef(\mssErrors, { Out.ar(0, MSS1D.ar(m)) });
		this.assert(MSSNetwork.lastWarning.notNil and: { MSSNetwork.lastWarning.contains("no output binding") },
			"no outPos: a warning (%)".format(MSSNetwork.lastWarning));
		m.readout(\x, \pos, \all, out: false, slots: true);
		MSSNetwork.lastWarning = nil;
		SynthDef(\mssErrors, { Out.ar(0, MSS1D.ar(m, numOutputs: 1)) });
		this.assert(MSSNetwork.lastWarning.isNil, "with a readout in the state Buffer (a view): none (%)".format(MSSNetwork.lastWarning));
		m.removeReadout(\x);
		m.outPos(0, 1);
		MSSNetwork.lastWarning = nil;
		SynthDef(\mssErrors, { Out.ar(0, MSS1D.ar(m)) });
		this.assert(MSSNetwork.lastWarning.isNil, "with an output: none (%)".format(MSSNetwork.lastWarning));
	}

	// Polling a freed Buffer stops with one message (before: a stack dump every tick).
	test_view_stops_polling_a_freed_buffer {
		var m = MSSModel(2).membrane(3, 3), view, b = Buffer.new(Server.default, 8, 1);
		m.viewReadout;
		view = MSSView(m).poll(b, 50);
		0.1.wait;
		this.assert(view.isPolling, "it polls a live Buffer");
		b.free;
		0.2.wait;
		this.assert(view.isPolling.not, "it stopped once the Buffer was freed");
		this.assert(view.stopMessage.notNil and: { view.stopMessage.contains("freed") }, "and said why (%)".format(view.stopMessage));
	}

	test_plugins_from_a_build_tree {
		var dir = PathName.tmp +/+ "mss-plugins-%".format(1000000.rand), server, e;
		var plugin = "MSS" ++ Platform.case(\osx, { ".scx" }, \windows, { ".scx" }, { ".so" });
		server = Server(\mssPluginsTest, NetAddr("127.0.0.1", 57998));
		e = this.class.errorOf({ MSS.pluginsFrom(server, dir) });
		this.assert(e.notNil and: { e.contains("build the plugins first") }, "no plugins there: say so (%)".format(e));
		File.mkdir(dir +/+ "plugins");
		File.use(dir +/+ "plugins" +/+ plugin, "w", { |f| f.write("") });
		MSS.pluginsFrom(server, dir);
		this.assertEquals(server.options.ugenPluginsPath.first, dir +/+ "plugins", "the build folder's plugins first");
		this.assert(server.options.ugenPluginsPath.drop(1).any { |d| File.exists(d +/+ "BinaryOpUGens" ++ plugin.drop(3)) },
			"then SuperCollider's own (%)".format(server.options.ugenPluginsPath));
		MSS.pluginsFrom(server, dir +/+ "plugins");
		this.assertEquals(server.options.ugenPluginsPath.first, dir +/+ "plugins", "or the plugins folder itself");
		File.delete(dir +/+ "plugins" +/+ plugin); File.delete(dir +/+ "plugins"); File.delete(dir);
		Server.all.remove(server); Server.named.removeAt(\mssPluginsTest);
	}
}
