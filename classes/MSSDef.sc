// MSSDef: a named model on a server, for live coding (as Ndef and Pdef are for synths and
// patterns). MSSDef(\name, model) defines or replaces it; every MSS UGen takes the MSSDef
// wherever it takes a model, and every synth playing it follows each redefinition:
//
// - the name keeps one Buffer. A new definition is written into a scratch Buffer, then the
//   mssDefine BufGen copies it into the name's Buffer in new memory (as large as needed,
//   never smaller than before), swapped in between two blocks; the scratch Buffer is freed
//   at once (so at most two Buffers exist per name, and only while a definition loads).
// - the swap counts as a whole write of the Buffer: MSS1D/2D/3D see it at their next
//   control block and reload in place when the new model fits the memory they hold.
// - a synth whose memory it does not fit replies /mss_outgrown (plugins/common/mss_model_follower.hpp);
//   MSSDef then makes that synth again in place: the same node ID, SynthDef, position and
//   control values (read with /n_query and /g_queryTree), in one bundle.
//
// An MSSDef answers every MSSModel method by forwarding it to its current model
// (numMasses, group, bufferMessages ...), so MSSController, MSSView and MSSRender take it too.

MSSDef {
	classvar <all, responders;

	var <key, <server, <model, <buffer, queue, busy = false, remaking;

	*initClass {
		all = IdentityDictionary.new;
		responders = IdentityDictionary.new;
	}

	// MSSDef(\name): the definition; MSSDef(\name, model[, server]): defines or replaces it
	// (on server, default: the one it has, or Server.default).
	*new { |key, model, server|
		var def;
		key = key.asSymbol;
		def = all[key];
		if(model.isNil) {
			^def ?? {
				Error("MSSDef: nothing is defined as '%' (defined: %); define it with MSSDef(\\%, model)".format(
					key, all.keys.asArray.sort, key)).throw
			}
		};
		server = server ?? { def !? { def.server } } ?? { Server.default };
		if(def.notNil and: { def.server !== server }) { def.free; def = nil };
		def = def ?? { super.newCopyArgs(key, server).prInit };
		^def.define(model)
	}

	// Frees every definition (their Buffers).
	*clear { all.copy.do(_.free) }

	// The OSC messages of a redefinition, for a Score: the model into Buffer scratchBufnum,
	// copied into Buffer bufnum (mssDefine: the synths reading bufnum follow), scratch freed.
	*messages { |model, bufnum, scratchBufnum|
		^model.bufferMessages(scratchBufnum) ++ [[\b_gen, bufnum, "mssDefine", scratchBufnum], [\b_free, scratchBufnum]]
	}

	prInit {
		buffer = Buffer(server, 0, 1); // the name's Buffer number; mssDefine gives it memory
		queue = List.new;
		remaking = IdentitySet.new;
		all[key] = this;
		this.class.prListen(server);
	}

	// Replaces the model (an MSSModel, or another MSSDef's). Its data reach the server in
	// the background, definitions in order; inside a Routine this waits until the server
	// has it. Checks the model at once (asFloatArray throws on a malformed one).
	define { |newModel|
		var done = Condition(false);
		if(buffer.isNil) { Error("MSSDef(%): it was freed; define it again with MSSDef(\\%, model)".format(key.asCompileString, key)).throw };
		newModel = newModel.asMSSModel;
		if(newModel.isKindOf(MSSModel).not) {
			Error("MSSDef(%): % is not an MSSModel".format(key.asCompileString, newModel)).throw
		};
		newModel.asFloatArray; // validates
		if(model.notNil and: { model !== newModel }) {
			if(model.dim != newModel.dim) {
				"MSSDef(%): the model was %D and is now %D; synths of MSS%D cannot play it".format(
					key.asCompileString, model.dim, newModel.dim, model.dim).warn
			};
			model.buffer = nil // its data are gone from the server
		};
		model = newModel;
		model.buffer = buffer;
		// without a server the definition stays in the language (e.g. for MSSRender's Scores)
		if(server.serverRunning.not) {
			"MSSDef(%): server '%' is not running: the model is not sent (evaluate the definition again once it runs)".format(
				key.asCompileString, server.name).postln;
			^this
		};
		queue.add([newModel, done]);
		if(busy.not) {
			busy = true;
			fork {
				while { queue.notEmpty } {
					var job = queue.removeAt(0);
					this.prSend(job[0]);
					job[1].test = true;
					job[1].signal;
				};
				busy = false;
			}
		};
		if(thisThread.isKindOf(Routine) and: { thisThread !== thisProcess.mainThread }) { done.wait };
	}

	prSend { |newModel|
		var scratch, msgs;
		if(buffer.isNil) { ^this }; // freed meanwhile
		scratch = Buffer(server, 0, 1);
		newModel.loadTables(server); // Array tables get their Buffers first: the model names them
		msgs = this.class.messages(newModel, buffer.bufnum, scratch.bufnum);
		server.listSendMsg(msgs[0]); // b_alloc is asynchronous: fill the scratch Buffer once it exists
		server.sync;
		msgs.drop(1).do { |msg| server.listSendMsg(msg) };
		server.sync;
		server.bufferAllocator.free(scratch.bufnum); // b_free was sent with the messages
		buffer.numFrames = max(buffer.numFrames ? 0, msgs[0][2]);
	}

	// Frees the name and its Buffer. Synths playing it keep the model they hold; a new
	// synth needs a new definition.
	free {
		if(buffer.notNil) { buffer.free };
		if(model.notNil and: { model.buffer === buffer }) { model.buffer = nil };
		buffer = nil;
		all.removeAt(key);
	}

	// Sends the current model again (after changing it in place, e.g. through the name);
	// what MSSRender.play calls for its models. server: the name's (another is an error).
	load { |argServer, action|
		if(argServer.notNil and: { argServer !== server }) {
			Error("MSSDef(%) lives on server '%', not '%'".format(key.asCompileString, server.name, argServer.name)).throw
		};
		this.define(model);
		action.value(buffer);
		^buffer
	}

	isFreed { ^buffer.isNil }

	asMSSModel { ^model }

	// In a Synth's arguments or an event, the name stands for its Buffer number.
	asControlInput { ^buffer.asControlInput }

	printOn { |stream| stream << this.class.name << "(" <<< key << ")" }

	// Everything else is the current model's (numMasses, outlets, group, bufferMessages...).
	doesNotUnderstand { |selector ... args|
		if(model.isNil) { Error("MSSDef(%): no model (freed)".format(key.asCompileString)).throw };
		if(model.respondsTo(selector).not) { ^super.doesNotUnderstand(selector, *args) };
		^model.performList(selector, args)
	}

	// ---- synths the new model does not fit ----

	*prListen { |server|
		if(responders[server].isNil) {
			responders[server] = OSCFunc({ |msg|
				var bufnum = msg[3];
				all.do { |def|
					if(def.server === server and: { def.buffer.notNil } and: { def.buffer.bufnum == bufnum }) {
						def.prRemake(msg[1])
					}
				}
			}, '/mss_outgrown', server.addr).permanent_(true);
		}
	}

	// Makes synth nodeID again, where it is, with its SynthDef and current control values
	// (mapped ones stay mapped), under the same node ID: its new UGens read the new model.
	prRemake { |nodeID|
		if(remaking.includes(nodeID)) { ^this }; // one synth, several networks: once
		remaking.add(nodeID);
		fork {
			var info = this.prAsk([\n_query, nodeID], '/n_info', [nodeID]);
			var tree, found, where, def;
			if(info.notNil) {
				tree = this.prAsk([\g_queryTree, info[2], 1], '/g_queryTree.reply', [1, info[2]]);
				found = tree !? { this.class.prFindSynth(tree, nodeID) };
			};
			if(found.isNil) {
				"MSSDef(%): could not read synth % to make it again".format(key.asCompileString, nodeID).warn
			} {
				// the SynthDef again, if it was built here: Function.play frees its own when
				// its synth ends (d_free on /n_end), which the n_free below makes happen
				def = MSSNetwork.instancesIn(found[0]).first !? { |u| u.synthDef };
				if(def.notNil) { server.listSendMsg(MSSRender.defMessage(def)); server.sync };
				// after the previous node, or at the head of the group
				where = if(info[3] >= 0) { [3, info[3]] } { [0, info[2]] };
				server.sendBundle(nil, [\n_free, nodeID], [\s_new, found[0], nodeID] ++ where ++ found[1]);
				server.sync;
			};
			remaking.remove(nodeID);
		}
	}

	// Sends msg and waits (at most a second) for the reply matching argTemplate.
	prAsk { |msg, replyPath, argTemplate|
		var reply, cond = Condition(false);
		var osc = OSCFunc({ |m| reply = m; cond.test = true; cond.signal }, replyPath, server.addr,
			argTemplate: argTemplate).oneShot;
		server.listSendMsg(msg);
		fork { 1.wait; cond.test = true; cond.signal };
		cond.wait;
		osc.free;
		^reply
	}

	// In a /g_queryTree.reply with controls: [defName, [name, value, ...]] of synth nodeID.
	*prFindSynth { |msg, nodeID|
		var found, walk;
		// at i: a node's ID and child count (-1: a synth: defName, numControls, pairs)
		walk = { |i|
			var id = msg[i], n = msg[i + 1];
			i = i + 2;
			if(n >= 0) {
				n.do { i = walk.(i) }
			} {
				var numControls = msg[i + 1];
				if(id == nodeID) { found = [msg[i], msg.copyRange(i + 2, i + 1 + (2 * numControls))] };
				i = i + 2 + (2 * numControls);
			};
			i
		};
		walk.(2);
		^found
	}
}

+ MSSModel {
	asMSSModel { ^this }

	// Frees the model's Buffer (and the state Buffer allocState made), for a model used
	// without a name; an MSSDef frees its own (MSSDef(\name).free).
	free {
		if(buffer.isKindOf(Buffer)) { buffer.free };
		if(stateBuffer.isKindOf(Buffer)) { stateBuffer.free };
		buffer = nil;
		stateBuffer = nil;
	}
}

+ Object {
	asMSSModel { ^this }
}
