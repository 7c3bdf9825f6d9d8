// MSSModal: modal synthesis of a linear MSSModel (plugins/MSSModal/MSSModal.cpp), and
// MSSModes: the modes of a model on the server, made off the real-time thread by the
// mssModes BufGen (an Eigen eigen-decomposition, plugins/engine/mss_modal.hpp).

MSSModal : MultiOutUGen {
	// modes: an MSSModes (its Buffer and outlets), or a Buffer / buffer number (then
	//   give numOutputs). inputs: signals for the model's force inlets, in inlet order.
	*ar { |modes, inputs, numOutputs|
		var bufnum, outs, ins = inputs.asArray.flat;
		if(modes.isKindOf(MSSModes)) {
			bufnum = modes.buffer.bufnum;
			outs = numOutputs ? modes.outlets;
			if(ins.size < modes.inlets) {
				Error("MSSModal: the model reads % input(s) but % given".format(modes.inlets, ins.size)).throw
			};
		} {
			bufnum = if(modes.isKindOf(Buffer)) { modes.bufnum } { modes };
			outs = numOutputs ?? { Error("MSSModal: give numOutputs when modes is a buffer").throw };
		};
		if(outs.isInteger.not or: { outs < 1 }) {
			Error("MSSModal: numOutputs must be an Integer >= 1, not %".format(outs)).throw
		};
		^this.multiNewList([\audio, outs, bufnum, ins.size] ++ ins)
	}

	init { |numOuts ... theInputs|
		inputs = theInputs;
		^this.initOutputs(numOuts, rate)
	}

	checkInputs {
		inputs.keep(2).do { |in, i|
			if(in.rate != \scalar) { ^"MSSModal: % must be a number (init-time), not a signal".format(["modes (its buffer)", "the number of inputs"][i]) }
		};
		^this.checkValidInputs
	}
}

MSSModes {
	var <model, <buffer, <maxHz, <minDb, <loops, <numModes, <totalModes, <maxError, <predictedError;

	// Makes the modes of model (loaded: model.buffer) into a new Buffer on server: modes
	// above maxHz (0: none) or coupled more than -minDb dB below the strongest mode (to the
	// inputs, the initial state and the outputs) are dropped. loops: steps per sample (as
	// MSS1D's loops: the model's time scale). Inside a Routine it waits for the server;
	// action is called with this MSSModes once numModes is known. maxDofs: the size cap
	// (mobile masses x axes; 0: the server's defaults, 1200 with classical damping, 300
	// otherwise; a number: the cap for both), as the decomposition's time grows as its
	// cube and holds up the server's non-real-time thread.
	// maxError (> 0): the reduction by the scene (issue 18): the modes that the model's
	// inlets excite and its outlets hear least (their energy in the outputs for an impulse
	// on every inlet and the initial state, weighted by their decay over `seconds`) are
	// dropped while the outputs' relative RMS error they leave out stays <= maxError;
	// predictedError is that error (read back with numModes). MSSModes.maxErrorFor gives
	// maxError from an accuracy Event.
	*new { |model, server, maxHz = 0, minDb = -200, loops = 1, action, maxDofs = 0, maxError = 0, seconds = 10|
		^super.newCopyArgs(model.asMSSModel).prMake(server ? Server.default, maxHz, minDb, loops, action, maxDofs,
			maxError, seconds)
	}

	// The OSC messages that make modes of the model in buffer modelBufnum into buffer
	// modesBufnum (for a Score: after the model's bufferMessages).
	*messages { |modelBufnum, modesBufnum, maxHz = 0, minDb = -200, loops = 1, maxDofs = 0, maxError = 0, seconds = 10|
		var gen = [\b_gen, modesBufnum, "mssModes", modelBufnum, maxHz, minDb, loops, maxDofs];
		if(maxError > 0) { gen = gen ++ [maxError, seconds] };
		^[[\b_alloc, modesBufnum, 8, 1], gen]
	}

	// The scene reduction's maxError for an accuracy Event (MSSModel.plan's): its
	// sceneError (the outputs' relative RMS error allowed), else 1e-3 (-60 dB).
	*maxErrorFor { |accuracy|
		^(accuracy !? { accuracy[\sceneError] }) ? 1e-3
	}

	inlets { ^model.inlets }
	outlets { ^model.outlets }

	free { buffer !? { buffer.free }; buffer = nil }

	prMake { |server, argMaxHz, argMinDb, argLoops, action, maxDofs, argMaxError = 0, seconds = 10|
		var read, modelBufnum = model.loadedBufnum("MSSModes");
		maxHz = argMaxHz; minDb = argMinDb; loops = argLoops; maxError = argMaxError;
		buffer = Buffer(server, 8, 1);
		this.class.messages(modelBufnum, buffer.bufnum, maxHz, minDb, loops, maxDofs, maxError, seconds).do { |m| server.listSendMsg(m) };
		// b_getn runs at once, the BufGen later on the non-real-time thread: read the header
		// after a sync (a getn sent with the BufGen found the Buffer still empty)
		read = {
			server.sync;
			buffer.getn(0, 8, { |v|
				numModes = v[2].asInteger;
				totalModes = v[5].asInteger;
				predictedError = v[7];
				action.value(this)
			});
			server.sync;
		};
		if(thisThread.isKindOf(Routine) and: { thisThread !== thisProcess.mainThread }) { read.value } { fork(read) };
	}
}
