// MSSController: sends pmpd~'s messages to a playing MSS1D / MSS2D / MSS3D as unit
// commands, live or into a Score. Element arguments may be indices or group names
// of the model; a group name expands into one command per element, in as few bundles as
// hold them. The model follows the UGen's word: its /mss_done replies (live), or the
// server's rule applied here (in a Score). The protocol's facts come from MSSProtocol.
// Done replies carry the element's index and record, and the model applies them by that
// index, not by matching them to the commands in order; so a command the server did not
// run (its reply queue had no room for the replies: a flood of thousands at once) needs no
// reply of its own: it changed nothing there and changes nothing here. The UGen counts
// such commands in its /mss_dropped report (at most once a second), and the controller
// warns once per report (prDropped). A query the server did not run never answers: its
// action is not called.

MSSController {
	// From the engine's command table (MSSProtocol): what each command's first argument
	// addresses (group names expand), the commands that create or restructure (the UGen
	// answers them with done replies, which the model follows), the queries, the tests.
	classvar <commandNames, <indexKinds, <structureCommands, <queryNames, <massTestCodes, <linkTestCodes, <testKinds;
	// The largest bundle send makes, in bytes (beyond its 16-byte head): a group command of
	// any size goes out in as many bundles as it needs (sclang's OSC buffer holds 8192).
	classvar <>maxBundleBytes = 8000;

	var <node, fixedIndex, defName, which, <>model, <server;
	// Seconds ahead that send time-stamps its bundles (nil: now). Server.latency keeps
	// timing tight against Patterns and other timed messages.
	var <>latency;
	var responders; // the done and refused replies of a live server
	// Live: the creation commands sent and not yet answered, in order, each with the Id
	// (group) a control form gave it (nil: none), so that the element the done reply
	// reports joins that group (see send).
	var pendingCreations;

	*initClass {
		Class.initClassTree(MSSProtocol);
		indexKinds = IdentityDictionary.new;
		testKinds = IdentityDictionary.new;
		MSSProtocol.commands.keysValuesDo { |name, c|
			c[\target] !? { |kind| indexKinds[name] = kind };
			c[\tests] !? { |kind| testKinds[name] = kind };
		};
		structureCommands = this.prCommandsWhere { |c| #[\create, \restructure].includes(c[\role]) };
		queryNames = this.prCommandsWhere { |c| c[\role] == \query };
		massTestCodes = MSSProtocol.massTestCodes;
		linkTestCodes = MSSProtocol.linkTestCodes;
		// setMassId, setLinkId: the language's own (the server knows no Ids): they change the model
		commandNames = MSSProtocol.commandNames ++ #[\reload, \integrator, \setMassId, \setLinkId];
	}

	// The command names whose table entry passes, in table order.
	*prCommandsWhere { |test| ^MSSProtocol.commandNames.select { |n| test.(MSSProtocol.commands[n]) } }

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
		// pmpd's table form of addL (addL Id array [K], addL offset array [K]): one addL per xlink
		if(sel == \addL and: { MSSModel.pmpdIsAddLTable(args) }) {
			if(model.isNil) { Error("MSSController: addL's table form needs the model (its Ids and xlinks)").throw };
			targets = if(args[0].isKindOf(Symbol)) { this.prGroup(args[0], \xLinks) };
			^MSSModel.pmpdAddLPairs(args, targets, model.xLinks.size).collect { |p| this.prMsg(\addL, p) }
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
		// pmpd's control forms with a symbol Id first (mass Id mobile M X.., link Id m1 m2 ...):
		// the model translates them into unit commands (MSSModel.pmpdServerMessages)
		if(args.size > 0 and: { args[0].isKindOf(Symbol) } and: { MSSModel.prPmpdControlForms.includes(sel) }) {
			if(model.isNil) { Error("MSSController: % with an Id needs the model".format(sel)).throw };
			^model.pmpdServerMessages(sel, *args).collect { |m| this.prMsg(m[0], m.drop(1)) }
		};
		if(#[\setMassId, \setLinkId].includes(sel)) { ^[] }; // no server message: see send
		// pmpd's control outputs: a Buffer, an Id as ranges (MSSControllerOutputs.sc)
		if(this.class.outputSpec(sel).notNil) { ^[this.prMsg(sel, this.prOutputArgs(sel, args))] };
		if(kind.notNil and: { args.size > 0 } and: { args[0].isKindOf(Symbol) }) {
			targets = this.prGroup(args[0], kind);
			if(targets.isEmpty) { "MSSController: group '%' has no %".format(args[0], kind).warn };
			// a deletion per element, the last first: each moves only the elements after it
			if(#[\delMass, \delLink].includes(sel)) { targets = targets.asSet.asArray.sort.reverse };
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
	// Answers of any length: testMass's indices, the L forms' flags and closestMassN's pairs
	// come in node replies of 256 values (each [tag, (count,) first, total, values...];
	// closestMassN [first, total, values...]) and are put together here
	// by first; massInfo's and linkInfo's records come packed ([size, record, record ...])
	// and go to action one by one, in index order. A query the UGen refuses because a long
	// answer is still going out (busy) is asked again, up to 10 seconds.
	query { |selector, args, action|
		var sel = selector.asSymbol, path, keep, split, ask, tagged, filter, replies = 0, responder, refusal, finish, at;
		var lead, parts, got = 0, retries = 200, table;
		// pmpd's control outputs (MSSControllerOutputs.sc)
		if(this.class.outputSpec(sel).notNil) { ^this.prOutputQuery(sel, (args ? []).asArray, action) };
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
		// the split answers: the values at the head of each of their replies (tag, count)
		lead = this.class.prSplitLead(ask);
		// where an answer holds the element's index (massInfo, linkInfo: then the number of
		// elements), or the test's tag: several queries may be asked at once
		at = if(sel == \linkInfo) { 1 } { 0 };
		tagged = (testKinds[sel].notNil or: { #[\massInfo, \linkInfo].includes(sel) }) and: { args.notEmpty };
		finish = { responder.free; refusal.free };
		responder = OSCFunc({ |msg|
			var v = msg.drop(3);
			case
			{ lead.notNil } {
				// [lead..., first, total, values...]: put together by first, each part once
				var first = v[lead].asInteger, total = v[lead + 1].asInteger;
				parts = parts ?? { IdentityDictionary.new };
				if(parts[first].isNil and: { first >= 0 } and: { first <= total }) {
					parts[first] = v.drop(lead + 2).keep(total - first);
					got = got + parts[first].size
				};
				this.prAck;
				if(got >= total) {
					finish.value;
					action.value(filter.value(v.keep(lead) ++ parts.keys.asArray.sort.collect { |k| parts[k] }.flatten))
				}
			}
			{ #[\massInfo, \linkInfo].includes(sel).not } { finish.value; action.value(filter.value(v)) }
			{ args.notEmpty } { finish.value; action.value(this.prInfo(sel, v.drop(1))) }
			{
				// every element: packed records ([size, records...]) in index order (others,
				// e.g. a massInfo idx asked meanwhile, are not ours); the Id slot holds the
				// number of elements
				var size = v[0].asInteger;
				if(size > 0 and: { v[1 + at] == replies }) {
					table = table ?? { this.prGroupTable(if(sel == \massInfo) { \masses } { \xLinks }) };
					v.drop(1).clump(size).do { |r|
						replies = replies + 1;
						if(replies >= r[at + 1]) { finish.value };
						action.value(this.prInfo(sel, r, table))
					};
					this.prAck
				}
			}
		}, path, server.addr, argTemplate: [this.nodeID, this.ugenIndex] ++ (if(tagged) {
			// the tag (or index) asked: a test's first value, a record's after the pack's size
			(nil ! (at + if(testKinds[sel].notNil) { 0 } { 1 })) ++ [{ |t| t == args[0] }] } { [] }));
		// a refused query answers refused instead (and the post says why): no responder
		// stays; busy (a long answer still going out): asked again a little later
		refusal = OSCFunc({ |msg|
			if(MSSProtocol.refusalNames[msg[4].asInteger] == \busy and: { retries > 0 }) {
				retries = retries - 1;
				SystemClock.sched(0.05, { this.send(ask, *args); nil })
			} { finish.value }
		}, MSSProtocol.refusedReply.asSymbol, server.addr,
			argTemplate: [this.nodeID, this.ugenIndex, { |row| row == MSSProtocol.commands[ask][\row] }]);
		this.send(ask, *args);
	}

	// How many values head each reply of a split answer (testMass: tag, count; the L forms:
	// tag), or nil (an answer in one reply, or records).
	*prSplitLead { |sel|
		^switch(sel, \testMass, 2, \testLink, 2, \testMassL, 1, \testLinkL, 1, \closestMassN, 0)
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
	// (table: prGroupTable's, for the answers of every element)
	prInfo { |sel, v, table|
		if(sel == \massInfo) { ^v.copy.put(1, this.prGroupsOf(v[0].asInteger, \masses, table)) };
		^v.copy.put(0, MSSModel.lawCodes.findKeyForValue(v[0].asInteger) ? v[0])
			.put(2, this.prGroupsOf(v[1].asInteger, \xLinks, table))
	}

	// The names of the model's groups that hold element i of a kind (the Id of massInfo,
	// linkInfo); [] without a model. table: prGroupTable's (the same, for every element
	// at once: an answer of 10,000 records looks each up in it).
	prGroupsOf { |i, kind = \masses, table|
		if(table.notNil) { ^table[i] ? [] };
		if(model.isNil) { ^[] };
		^model.groups.keys.asArray.sort.select { |g| model.group(g, kind).includes(i) }
	}

	// Every element's group names (prGroupsOf), by index; nil without a model.
	prGroupTable { |kind = \masses|
		var names, size = 0, table;
		if(model.isNil) { ^nil };
		names = model.groups.keys.asArray.sort;
		names.do { |g| model.group(g, kind).do { |i| size = max(size, i + 1) } };
		table = Array.fill(size, { [] });
		names.do { |g| model.group(g, kind).do { |i| if(table[i].includes(g).not) { table[i] = table[i].add(g) } } };
		^table
	}

	// Tells the UGen that one more reply of a long answer was handled: it sends the next
	// ones as the language takes them (mss_message_budget.hpp's window).
	prAck { server.sendMsg(\u_cmd, this.nodeID, this.ugenIndex, \answerAck, 1) }

	// testMass / testLink (and their forms) args without their Id conditions, and the
	// indices these allow (nil: every element).
	prSplitId { |sel, args|
		var rest = List.new, keep, k = 0;
		if(testKinds[sel].isNil) { ^[args, nil] };
		while { k < args.size } {
			if(args[k] == \Id) {
				var ids;
				if(args[k + 1].isKindOf(Symbol).not) {
					Error("MSSController: the Id condition needs a group name after \\Id, not %".format(args[k + 1])).throw
				};
				ids = this.prGroup(args[k + 1], testKinds[sel]).asSet;
				keep = if(keep.isNil) { ids } { keep & ids };
				k = k + 2;
			} {
				rest.add(args[k]);
				k = k + 1;
			}
		};
		^[rest.asArray, keep]
	}

	// Sends a pmpd message, now (or latency seconds ahead, time-stamped), in as many
	// bundles as it needs. The model changes only when the UGen replies (prDone): what it
	// made, with the values it computed; a refused command changes nothing (prRefused).
	send { |selector ... args|
		var bundles = this.bundles(selector, *args), sel = selector.asSymbol, id;
		// pmpd's Ids are the model's groups: the language's alone
		if(#[\setMassId, \setLinkId].includes(sel)) {
			if(model.isNil) { Error("MSSController: % needs the model".format(sel)).throw };
			^model.pmpd(sel, *args)
		};
		if(server.serverRunning) {
			this.prListen;
			// creations: their done replies say which elements were made, in order; a control
			// form's Id makes those elements a group of the model
			if(args.size > 0 and: { args[0].isKindOf(Symbol) } and: { MSSModel.prPmpdControlForms.includes(sel) }) { id = args[0] };
			bundles.do { |b| b.do { |msg|
				var row = MSSProtocol.commands[msg[3]] !? { |c| if(c[\role] == \create) { c[\row] } };
				if(row.notNil) {
					pendingCreations = (pendingCreations ?? { List.new }).add((row: row, id: id, time: Main.elapsedTime))
				}
			} };
		};
		bundles.do { |b| server.listSendBundle(latency, b) };
	}

	// The pending creation a done or refused reply of command row answers (removed), or
	// nil. Entries older than 5 seconds never got a reply (not applied in a flood): dropped.
	prTakePending { |row|
		var now = Main.elapsedTime, at;
		if(pendingCreations.isNil) { ^nil };
		pendingCreations = pendingCreations.reject { |p| now - p[\time] > 5 };
		at = pendingCreations.detectIndex { |p| p[\row] == row };
		^at !? { pendingCreations.removeAt(at) }
	}

	// The messages of one pmpd message (msgs) in bundles of at most maxBundleBytes each.
	bundles { |selector ... args|
		var all = List.new, bundle = List.new, bytes = 0;
		this.msgs(selector, *args).do { |msg|
			var size = this.class.prMsgBytes(msg);
			if(bytes + size > maxBundleBytes and: { bundle.notEmpty }) {
				all.add(bundle.asArray);
				bundle = List.new; bytes = 0;
			};
			bundle.add(msg); bytes = bytes + size;
		};
		if(bundle.notEmpty) { all.add(bundle.asArray) };
		^all.asArray
	}

	// An OSC message's size in a bundle, in bytes (with its size prefix).
	*prMsgBytes { |msg| ^msg.asRawOSC.size + 4 }

	// Stops following the UGen's replies (the model no longer changes with them).
	free { responders.do(_.free); responders = nil }

	// The done and refused replies of this controller's UGen (made on the first send to a
	// running server, again after Cmd-period).
	prListen {
		if(responders.notNil and: { responders.every(_.enabled) }) { ^this };
		responders.do(_.free);
		responders = [
			OSCFunc({ |msg| if(this.prIsOurs(msg)) { this.prDone(msg.drop(3)) } }, MSSProtocol.doneReply.asSymbol, server.addr),
			OSCFunc({ |msg| if(this.prIsOurs(msg)) { this.prRefused(msg.drop(3)) } }, MSSProtocol.refusedReply.asSymbol, server.addr),
			OSCFunc({ |msg| if(this.prIsOurs(msg)) { this.prDropped(msg.drop(3)) } }, MSSProtocol.droppedReply.asSymbol, server.addr)
		];
	}

	// A reply from this controller's UGen? (A NodeProxy that plays nothing now has none.)
	// (No try here: an error caught inside an OSC responder upsets sclang's dispatch.)
	prIsOurs { |msg|
		var id = case
		{ node.isNumber } { node }
		{ node.isKindOf(NodeProxy) } { node.objects.first !? { |o| if(o.respondsTo(\synthDef)) { o.nodeID } } }
		{ node.nodeID };
		^id.notNil and: { msg[1] == id } and: { msg[2] == this.ugenIndex }
	}

	// /mss_done: command, record kind, index, the record: the model takes the server's word.
	prDone { |v|
		var kind = v[1].asInteger, name, pending;
		if(model.isNil) { ^this };
		if(kind == MSSProtocol.recordAll) { ^model.clear };
		// delMass / delLink: the server deleted element index; the model applies the same rule
		if(kind == MSSProtocol.recordRemoved) { ^model.prApplyRemoved(MSSProtocol.commandAt(v[0].asInteger), v[2].asInteger) };
		name = MSSProtocol.recordName(kind);
		model.applyRecord(name, v[2].asInteger, v.drop(3));
		// the element a creation made (not the tables a tabLink adds first)
		if(name != \tables) {
			pending = this.prTakePending(v[0].asInteger);
			pending !? { |p| p[\id] !? { |id| model.prAddToGroup(id, name, v[2].asInteger) } };
		}
	}

	// /mss_refused: command, reason. Posted once; the model is unchanged.
	prRefused { |v|
		this.prTakePending(v[0].asInteger);
		"MSSController: the UGen refused % (%; the server's post says more): the model is unchanged".format(
			MSSProtocol.commandAt(v[0].asInteger), MSSProtocol.refusalNames[v[1].asInteger]).warn
	}

	// /mss_dropped: replies, posts dropped and commands not applied since the UGen's last
	// report. Commands not applied changed nothing on the server, so the model is right as
	// it is; said once per report.
	prDropped { |v|
		var notApplied = (v[2] ? 0).asInteger;
		if(notApplied > 0) {
			"MSSController: the UGen did not apply % commands (its reply queue was full): they changed nothing, on the server or in the model; send fewer at once".format(notApplied).warn
		}
	}

	// The room the UGen has for elements made by commands (its capacity inputs, the
	// model's counts when the SynthDef was built, and the spare xlinks and tables).
	capacity {
		var name = if(node.isKindOf(NodeProxy)) { this.prProxySource.synthDef.name } { defName };
		var ugens = if(name.notNil) { MSSNetwork.instancesIn(name) } { [] };
		^ugens[which] !? { |u| u.capacity }
	}

	// A Score has no replies: the controller applies the server's rule itself (the
	// capacities it knows from the SynthDef, the model's indices), so the model comes out
	// as a live server would make it. Returns false (and posts) when the server would refuse.
	prApplyAsServer { |sel, args|
		var msgs;
		if(#[\setMassId, \setLinkId].includes(sel)) {
			try { model.pmpd(sel, *args) } { |err| err.errorString.warn; ^false };
			^true
		};
		// a control form (symbol Id first): the server refuses it if it refuses any of its
		// commands; the model applies the message itself (with its Id as a group)
		if(model.notNil and: { args.size > 0 } and: { args[0].isKindOf(Symbol) } and: { MSSModel.prPmpdControlForms.includes(sel) }) {
			msgs = model.pmpdServerMessages(sel, *args);
			msgs.do { |m, k| if(this.prServerRefuses(m[0], m.drop(1), k).notNil) { ^false } };
			try { model.pmpd(sel, *args) } { |err|
				"MSSController: % would be refused (%): the model is unchanged".format(sel, err.errorString).warn; ^false };
			^true
		};
		if(this.prServerRefuses(sel, args).notNil) { ^false };
		if(model.isNil or: { (MSSProtocol.commands[sel] !? { |c| c[\role] }) != \create and: {
			(MSSProtocol.commands[sel] !? { |c| c[\role] }) != \restructure } }) { ^true };
		try { model.pmpd(sel, *args) } { |err|
			"MSSController: % would be refused (%): the model is unchanged".format(sel, err.errorString).warn; ^false };
		^true
	}

	// Why the server would refuse a create or restructure command (posted), or nil; ahead:
	// elements of the same message made before this one (a control form's commands).
	prServerRefuses { |sel, args, ahead = 0|
		var cap = this.capacity, role = MSSProtocol.commands[sel] !? { |c| c[\role] };
		var full = { |list, key| cap.notNil and: { list.size + ahead >= cap[key] } };
		var refuse = { |why| "MSSController: % would be refused (%): the model is unchanged".format(sel, why).warn; ^why };
		var masses = { |...at| at.every { |k| model.prIsIndex(args[k], model.numMasses) } };
		var links = #[\link, \NLlink, \tabLink, \pmpdLink, \tLink, \hinge];
		if(model.isNil or: { role != \create and: { role != \restructure } }) { ^nil };
		// in the server's order: the elements named, then the room
		if(links.includes(sel) and: { masses.(*if(sel == \hinge) { [0, 1, 2] } { [0, 1] }).not }) { refuse.("noElement") };
		if((sel.asString.beginsWith("in") or: { sel.asString.beginsWith("out") }) and: { masses.(1).not }) { refuse.("noElement") };
		case
		{ sel == \mass } { if(full.(model.masses, \masses)) { refuse.("capacity") } }
		{ sel == \link } { if(full.(model.links, \links)) { refuse.("capacity") } }
		{ sel == \NLlink } { if(full.(model.nlLinks, \nlLinks)) { refuse.("capacity") } }
		{ sel.asString.beginsWith("in") } { if(full.(model.inBindings, \inBindings)) { refuse.("capacity") } }
		{ sel.asString.beginsWith("out") } { if(full.(model.outBindings, \outBindings)) { refuse.("capacity") } }
		{ links.includes(sel) } { if(full.(model.xLinks, \xLinks)) { refuse.("capacity") } };
		^nil
	}

	// Explicit, because Object's own reset would hide pmpd's.
	reset { ^this.send(\reset) }

	// A Score event: [time, msg, msg, ...]. Structure commands change the model as the
	// server would (prApplyAsServer).
	scoreEvent { |time, selector ... args|
		var event = [time] ++ this.msgs(selector, *args);
		this.prApplyAsServer(selector.asSymbol, args);
		^event
	}

	// Score events at one time, as many as a group command of any size needs (see bundles).
	scoreEvents { |time, selector ... args|
		var events = this.bundles(selector, *args).collect { |b| [time] ++ b };
		this.prApplyAsServer(selector.asSymbol, args);
		^events
	}

	// pmpd message names as methods: ctl.setK(0, 0.2), ctl.posX(\hammer, 1).
	doesNotUnderstand { |selector ... args|
		if(commandNames.includes(selector)) { ^this.send(selector, *args) };
		^super.doesNotUnderstand(selector, *args)
	}

	// A group's indices of a kind; an unknown group is an error that lists the model's
	// groups of that kind.
	prGroup { |name, kind|
		var known;
		if(model.isNil) { Error("MSSController: group names need the model").throw };
		if(model.groups[name.asSymbol].notNil) { ^model.group(name, kind) };
		known = model.groups.keys.asArray.sort.select { |g| model.group(g, kind).notEmpty };
		Error("MSSController: no group '%' in the model (its groups of %: %)".format(name, kind, known)).throw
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
