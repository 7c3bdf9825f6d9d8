// MSSController: sends pmpd~'s messages to a playing MSS1D / MSS2D / MSS3D as unit
// commands, live or into a Score. Element arguments may be indices or group names
// of the model; a group name expands into one command per element, in one bundle.

MSSController {
	classvar <commandNames, <indexKinds, <structureCommands, <queryNames, <massTestCodes, <linkTestCodes, <testKinds;

	var <node, fixedIndex, defName, which, <>model, <server;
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
			setNLLMin: \nlLinks, setNLLMax: \nlLinks, setNLLCurrent: \nlLinks,
			// xlinks and mass extras (MSSModelNonlinear.sc)
			setXK: \xLinks, setXD: \xLinks, setXPow: \xLinks, setXL: \xLinks, setXLMin: \xLinks,
			setXLMax: \xLinks, setMorph: \xLinks, setLKTab: \xLinks, setLDTab: \xLinks,
			setDOffset: \xLinks, setFMax: \xLinks, setCreep: \xLinks, setPlastic: \xLinks,
			setXLCurrent: \xLinks, setActive: \xLinks, setInactive: \xLinks, setEnd1: \xLinks,
			setEnd2: \xLinks, setEnd: \xLinks, setBreak: \xLinks,
			setSpeedLimit: \masses, setOverdamp: \masses, massMin: \masses, massMax: \masses,
			// one-shot interactors: mass index, group name, or -1 (every mass)
			iAmbient: \masses, iCircle: \masses, iLine: \masses, iSeg: \masses,
			iSphere: \masses, iPlane: \masses, iCylinder: \masses, iMatrix: \masses
		);
		// commands that change the structure: send applies them to the model as well
		structureCommands = #[
			\mass, \link, \NLlink, \tabLink, \pmpdLink, \tLink, \hinge,
			\inPos, \inPosX, \inPosY, \inPosZ, \inForce, \inForceX, \inForceY, \inForceZ,
			\outPos, \outPosX, \outPosY, \outPosZ, \outSpeed, \outSpeedX, \outSpeedY, \outSpeedZ,
			\reset
		];
		// queries: answered by the UGen with a node reply /mss_<name> (see query)
		queryNames = #[\closestMass, \grabMass, \testMass, \testLink, \massPosMean, \massPosStd,
			\massSpeedMean, \massSpeedStd, \massForceMean, \massForceStd, \linkLengthMean, \linkLengthStd,
			\testMassL, \testMassN, \testMassNumber, \testLinkL, \testLinkN, \testLinkNumber,
			\closestMassN, \massInfo, \linkInfo];
		// pmpd's tests (their forms: indices, L flags, N one element, Number) and what they test
		testKinds = (testMass: \masses, testMassL: \masses, testMassN: \masses, testMassNumber: \masses,
			testLink: \xLinks, testLinkL: \xLinks, testLinkN: \xLinks, testLinkNumber: \xLinks);
		// pmpd's test keywords as the engine's codes (mss::MassTest, mss::LinkTest)
		massTestCodes = (mobile: 0, posXSup: 1, posXInf: 2, posYSup: 3, posYInf: 4, posZSup: 5, posZInf: 6,
			speedXSup: 7, speedXInf: 8, speedYSup: 9, speedYInf: 10, speedZSup: 11, speedZInf: 12,
			speedSup: 13, speedInf: 14, forceXSup: 15, forceXInf: 16, forceYSup: 17, forceYInf: 18,
			forceZSup: 19, forceZInf: 20, forceSup: 21, forceInf: 22, massSup: 23, massInf: 24,
			distanceSup: 25, distanceInf: 26, distanceCircleSup: 25, distanceCircleInf: 26,
			nbLinkSup: 27, nbLinkInf: 28, nbLinkEqual: 29, numSup: 30, numInf: 31);
		linkTestCodes = (active: 0, lengthSup: 1, lengthInf: 2, forceSup: 3, forceInf: 4, connectedTo: 5,
			numSup: 6, numInf: 7);
		commandNames = indexKinds.keys.asArray ++ structureCommands ++ queryNames
			++ #[\float, \min, \max, \minX, \maxX, \minY, \maxY, \minZ, \maxZ, \reload, \gravity, \setInter, \integrator];
	}

	// node: a Synth, a node ID, or a NodeProxy / Ndef (followed through re-definitions:
	// every command goes to the synth of its current source). ugenIndex: the network
	// UGen's index in the SynthDef; nil finds it (give defName with a plain node ID;
	// which: the n-th network in the def). model: the MSSModel it plays, for group names
	// (and kept in step by creation messages).
	*new { |node, model, ugenIndex, defName, which = 0, server|
		^super.new.init(node, model, ugenIndex, defName, which, server)
	}

	init { |argNode, argModel, argIndex, argDefName, argWhich, argServer|
		node = argNode;
		model = argModel;
		which = argWhich;
		server = argServer ?? { if(node.isKindOf(Node) or: { node.isKindOf(NodeProxy) }) { node.server } { Server.default } };
		fixedIndex = argIndex;
		defName = argDefName ?? { if(node.isKindOf(Synth)) { node.defName } };
		// a Synth or node ID plays one SynthDef: find the UGen now, so a mistake shows at once
		if(node.isKindOf(NodeProxy).not) { fixedIndex = this.ugenIndex };
	}

	// The network UGen's index in the SynthDef now playing.
	ugenIndex {
		var name, ugens;
		if(fixedIndex.notNil) { ^fixedIndex };
		name = if(node.isKindOf(NodeProxy)) { this.prProxySource.synthDef.name } { defName };
		ugens = if(name.notNil) { MSSNetwork.instancesIn(name) } { [] };
		if(ugens.size <= which) {
			Error("MSSController: no MSS network UGen found in SynthDef '%'; give ugenIndex".format(name)).throw
		};
		^ugens[which].synthIndex
	}

	nodeID {
		^case
		{ node.isNumber } { node }
		{ node.isKindOf(NodeProxy) } { this.prProxySource.nodeID ?? {
			Error("MSSController: the NodeProxy's source is not playing").throw } }
		{ node.nodeID }
	}

	// The source (SynthDefControl) a NodeProxy plays now.
	prProxySource {
		var source = node.objects.first;
		if(source.isNil or: { source.respondsTo(\synthDef).not }) {
			Error("MSSController: the NodeProxy plays no SynthDef source (give it a function with a network UGen)").throw
		};
		^source
	}

	// The OSC messages for one pmpd message (a group name expands into several).
	msgs { |selector ... args|
		var sel = selector.asSymbol;
		var kind = indexKinds[sel];
		var targets;
		if(commandNames.includes(sel).not) {
			Error("MSSController: unknown command '%'".format(sel)).throw
		};
		if(testKinds[sel].notNil) {
			if(args.includes(\Id)) { Error("MSSController: the Id condition works with query (it filters the reply)").throw };
			args = this.prTestCodes(sel, args)
		};
		// integrator: this UGen's own scheme (a name of MSSModel.integratorCodes) and sub-steps
		if(sel == \integrator and: { args.size > 0 } and: { args[0].isKindOf(Symbol) }) {
			args = [MSSModel.integratorCodes[args[0]] ?? {
				Error("MSSController: integrator must be one of %, not %".format(
					MSSModel.integratorCodes.keys.asArray.sort, args[0])).throw
			}] ++ args.drop(1)
		};
		if(kind.notNil and: { args.size > 0 } and: { args[0].isKindOf(Symbol) }) {
			if(model.isNil) { Error("MSSController: group names need the model").throw };
			targets = model.group(args[0], kind);
			if(targets.isEmpty) { "MSSController: group '%' has no %".format(args[0], kind).warn };
			^targets.collect { |i| this.prMsg(sel, [i] ++ args.drop(1)) }
		};
		^[this.prMsg(sel, args)]
	}

	// Asks a query (closestMass, grabMass, testMass and its forms, testLink..., closestMassN,
	// massInfo, massPosMean ...) on a realtime server; action receives the reply's values
	// (after nodeID and ugenIndex). The tests take pmpd's keywords:
	// ctl.query(\testMass, [tag, \posXSup, 1, \mobile, 1], { |v| ... }) answers [tag, count, index, ...].
	// pmpd's Id condition (\Id, groupName) keeps the elements of a group of the model: the
	// language filters the reply (indices and count, flags). massInfo answers one reply per
	// mass, pmpd's [idx, Id, mobile, M, D2, x.., v.., f..]: Id is the mass's group names;
	// linkInfo one per xlink, [type, idx, Id, active, m1, m2, K, D, Pow, L0, Lmin, Lmax, V..].
	query { |selector, args, action|
		var sel = selector.asSymbol, path, keep, split, ask, tagged, filter, replies = 0, responder, at;
		if(queryNames.includes(sel).not) {
			Error("MSSController: % is not a query (queries: %)".format(selector, queryNames)).throw
		};
		args = args ? [];
		split = this.prSplitId(sel, args);
		args = split[0]; keep = split[1];
		ask = sel;
		// the count of a group's passing elements: the language counts the flags of the L form
		if(keep.notNil and: { #[\testMassNumber, \testLinkNumber].includes(sel) }) {
			ask = (sel.asString.drop(-6) ++ "L").asSymbol
		};
		path = ("/mss_" ++ ask).asSymbol;
		filter = if(keep.isNil) { { |v| v } } { this.prIdFilter(sel, keep) };
		// where an answer holds the element's index (massInfo, linkInfo: then the number of
		// elements), or the test's tag: several queries may be asked at once
		at = if(sel == \linkInfo) { 1 } { 0 };
		tagged = (testKinds[sel].notNil or: { #[\massInfo, \linkInfo].includes(sel) }) and: { args.notEmpty };
		responder = OSCFunc({ |msg|
			var v = filter.value(msg.drop(3));
			case
			{ #[\massInfo, \linkInfo].includes(sel).not } { responder.free; action.value(v) }
			{ args.notEmpty } { responder.free; action.value(this.prInfo(sel, v)) }
			// every element: the replies come in index order (others, e.g. a massInfo idx
			// asked meanwhile, are not ours); the Id slot holds the number of elements
			{ v[at] == replies } {
				replies = replies + 1;
				if(replies >= v[at + 1]) { responder.free };
				action.value(this.prInfo(sel, v))
			}
		}, path, server.addr, argTemplate: [this.nodeID, this.ugenIndex] ++ (if(tagged) { (nil ! at) ++ [{ |t| t == args[0] }] } { [] }));
		this.send(ask, *args);
	}

	// The function that keeps, in a test's answer, only the elements of the Id group(s).
	prIdFilter { |sel, keep|
		var member = { |i| keep.includes(i.asInteger) };
		// the form: what follows "testMass" / "testLink"
		^switch(sel.asString.drop(8).asSymbol,
			\L, { { |v| [v[0]] ++ v.drop(1).collect { |f, i| if(member.(i)) { f } { 0 } } } },
			\N, { { |v| [v[0], v[1], if(member.(v[1])) { v[2] } { 0 }] } },
			// asked as the L form (see query)
			\Number, { { |v| [v[0], v.drop(1).select { |f, i| f > 0 and: { member.(i) } }.size] } },
			{ { |v| var ids = v.drop(2).select(member); [v[0], ids.size] ++ ids } }
		)
	}

	// A massInfo / linkInfo reply with pmpd's Id: the element's group names in the slot the
	// engine fills with the number of elements (it knows no groups); linkInfo's type as the
	// law's name (MSSModel.lawCodes).
	prInfo { |sel, v|
		if(sel == \massInfo) { ^v.copy.put(1, this.prGroupsOf(v[0].asInteger)) };
		^v.copy.put(0, MSSModel.lawCodes.findKeyForValue(v[0].asInteger) ? v[0])
			.put(2, this.prGroupsOf(v[1].asInteger, \xLinks))
	}

	// The names of the model's groups that hold element i of a kind (the Id of massInfo,
	// linkInfo); [] without a model.
	prGroupsOf { |i, kind = \masses|
		if(model.isNil) { ^[] };
		^model.groups.keys.asArray.sort.select { |g| model.group(g, kind).includes(i) }
	}

	// testMass / testLink (and their forms) args without their Id conditions, and the
	// indices these allow (nil: every element).
	prSplitId { |sel, args|
		var rest = List.new, keep, k = 0;
		if(testKinds[sel].isNil) { ^[args, nil] };
		while { k < args.size } {
			if(args[k] == \Id) {
				var ids;
				if(model.isNil) { Error("MSSController: the Id condition needs the model (its groups)").throw };
				ids = model.group(args[k + 1], testKinds[sel]).asSet;
				keep = if(keep.isNil) { ids } { keep & ids };
				k = k + 2;
			} {
				rest.add(args[k]);
				k = k + 1;
			}
		};
		^[rest.asArray, keep]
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

	// pmpd's test keywords into the engine's codes.
	prTestCodes { |sel, args|
		var codes = if(testKinds[sel] == \masses) { massTestCodes } { linkTestCodes };
		^args.collect { |a|
			if(a.isKindOf(Symbol)) {
				codes[a] ?? { Error("MSSController: % has no condition '%' (it has %)".format(sel, a, codes.keys)).throw }
			} { a }
		}
	}

	prMsg { |sel, args|
		args.do { |a|
			if(a.isNumber.not) { Error("MSSController: % arguments must be numbers, not %".format(sel, a)).throw }
		};
		^[\u_cmd, this.nodeID, this.ugenIndex, sel] ++ args
	}
}
