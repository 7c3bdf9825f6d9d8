// MSSController: sends pmpd~'s messages to a playing MSS1D / MSS2D / MSS3D as unit
// commands, live or into a Score. Element arguments may be indices or group names
// of the model; a group name expands into one command per element, in one bundle.

MSSController {
	classvar <commandNames, <indexKinds, <structureCommands;

	var <node, <ugenIndex, <>model, <server;
	// Seconds ahead that send time-stamps its bundles (nil: now). Server.latency keeps
	// timing tight against Patterns and other timed messages.
	var <>latency;

	*initClass {
		// the command's first argument: which kind of element it addresses
		indexKinds = (
			posX: \masses, posY: \masses, posZ: \masses, pos: \masses,
			forceX: \masses, forceY: \masses, forceZ: \masses, force: \masses,
			setM: \masses, setDEnv: \masses, setDEnvOffset: \masses,
			setK: \links, setD: \links, setL: \links, setLCurrent: \links,
			setNLK: \nlLinks, setNLKPow: \nlLinks, setNLD: \nlLinks, setNLL: \nlLinks,
			setNLLMin: \nlLinks, setNLLMax: \nlLinks, setNLLCurrent: \nlLinks
		);
		// commands that change the structure: send applies them to the model as well
		structureCommands = #[
			\mass, \link, \NLlink,
			\inPos, \inPosX, \inPosY, \inPosZ, \inForce, \inForceX, \inForceY, \inForceZ,
			\outPos, \outPosX, \outPosY, \outPosZ, \outSpeed, \outSpeedX, \outSpeedY, \outSpeedZ,
			\reset
		];
		commandNames = indexKinds.keys.asArray ++ structureCommands
			++ #[\float, \min, \max, \minX, \maxX, \minY, \maxY, \minZ, \maxZ, \reload];
	}

	// node: a Synth or node ID. ugenIndex: the network UGen's index in the SynthDef;
	// nil finds it (give defName with a plain node ID; which: the n-th network in the def).
	// model: the MSSModel it plays, for group names (and kept in step by creation messages).
	*new { |node, model, ugenIndex, defName, which = 0, server|
		^super.new.init(node, model, ugenIndex, defName, which, server)
	}

	init { |argNode, argModel, argIndex, defName, which, argServer|
		var ugens;
		node = argNode;
		model = argModel;
		server = argServer ?? { if(node.isKindOf(Node)) { node.server } { Server.default } };
		ugenIndex = argIndex ?? {
			defName = defName ?? { if(node.isKindOf(Synth)) { node.defName } };
			ugens = if(defName.notNil) { MSSNetwork.instancesIn(defName) } { [] };
			if(ugens.size <= which) {
				Error("MSSController: no MSS network UGen found in SynthDef '%'; give ugenIndex".format(defName)).throw
			};
			ugens[which].synthIndex
		};
	}

	nodeID { ^if(node.isNumber) { node } { node.nodeID } }

	// The OSC messages for one pmpd message (a group name expands into several).
	msgs { |selector ... args|
		var sel = selector.asSymbol;
		var kind = indexKinds[sel];
		var targets;
		if(commandNames.includes(sel).not) {
			Error("MSSController: unknown command '%'".format(sel)).throw
		};
		if(kind.notNil and: { args.size > 0 } and: { args[0].isKindOf(Symbol) }) {
			if(model.isNil) { Error("MSSController: group names need the model").throw };
			targets = model.group(args[0], kind);
			if(targets.isEmpty) { "MSSController: group '%' has no %".format(args[0], kind).warn };
			^targets.collect { |i| this.prMsg(sel, [i] ++ args.drop(1)) }
		};
		^[this.prMsg(sel, args)]
	}

	// Sends a pmpd message, now (or latency seconds ahead, time-stamped).
	send { |selector ... args|
		var messages = this.msgs(selector, *args);
		if(model.notNil and: { structureCommands.includes(selector.asSymbol) }) {
			model.pmpd(selector, *args) // keep the language's mirror of the model in step
		};
		server.listSendBundle(latency, messages);
	}

	// Explicit, because Object's own reset would hide pmpd's.
	reset { ^this.send(\reset) }

	// A Score event: [time, msg, msg, ...].
	scoreEvent { |time, selector ... args| ^[time] ++ this.msgs(selector, *args) }

	// pmpd message names as methods: ctl.setK(0, 0.2), ctl.posX(\hammer, 1).
	doesNotUnderstand { |selector ... args|
		if(commandNames.includes(selector)) { ^this.send(selector, *args) };
		^super.doesNotUnderstand(selector, *args)
	}

	prMsg { |sel, args|
		args.do { |a|
			if(a.isNumber.not) { Error("MSSController: % arguments must be numbers, not %".format(sel, a)).throw }
		};
		^[\u_cmd, this.nodeID, ugenIndex, sel] ++ args
	}
}
