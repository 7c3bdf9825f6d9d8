// pmpd's control-rate outputs through MSSController (the engine's side: mss_outputs.hpp;
// MSSProtocol.commands[sel] says each one's form (\output), elements (\of) and values per
// element (\width, in 1D, 2D, 3D)). The answers come back as Arrays and numbers:
//   list (massPosXL, linksLengthL ...): one Array, whatever its size (the UGen splits it
//     into replies of 254 values, [first, total, values...], and sends them over as many
//     control periods as it takes; they are put together here, in order);
//   record (massPos, massSpeed, massForce, linkPos, linkEnd, linkLength): one answer per
//     element, pmpd's [Id, index, values...] (the UGen packs as many records as fit in one
//     reply of 256 values, [size, record, record ...], paced; they are unpacked here);
//   mean / std: an Array (per axis, then the norm; 1D: a number); number: a number;
//   distance (massDistance i j): [i, j, xi - xj.., |xi - xj|].
// The table forms (massPosXT ...) are sent, not asked: c.send(\massPosXT, buffer [, Id]).
// pmpd's Id (a group name of the model) goes to the server as index ranges.

+ MSSController {

	// The protocol entry of an output command, or nil.
	*outputSpec { |selector| ^MSSProtocol.commands[selector.asSymbol] !? { |c| if(c[\output].notNil) { c } } }

	// An output command's arguments for the server: the Buffer of a table form as its
	// number, an Id as index ranges (first last ...), a test's keywords as codes.
	prOutputArgs { |sel, args|
		var c = MSSProtocol.commands[sel], form = c[\output], head = [], rest = args;
		if(#[\table, \testTable].includes(form)) {
			if(args.isEmpty) { Error("MSSController: % needs the Buffer to write (pmpd's array)".format(sel)).throw };
			head = [if(args[0].isKindOf(Buffer)) { args[0].bufnum } { args[0] }];
			rest = args.drop(1);
		};
		if(form == \testTable) { ^head ++ this.prTestCodes(sel, rest) };
		if(rest.notEmpty and: { rest[0].isKindOf(Symbol) }) {
			rest = this.prRanges(sel, this.prGroup(rest[0], c[\of]), 32 - head.size) ++ rest.drop(1)
		};
		^head ++ rest
	}

	// Sorted indices as ranges: first last, first last ... (the empty group: 0 -1).
	prRanges { |sel, indices, room|
		var runs = List.new, sorted = indices.asArray.sort;
		if(sorted.isEmpty) { ^[0, -1] };
		sorted.do { |i|
			if(runs.notEmpty and: { runs.last[1] + 1 == i }) { runs.last[1] = i } { runs.add([i, i]) }
		};
		if(runs.size * 2 > room) {
			Error("MSSController: %: the Id's elements lie in % separate runs of indices; one command holds % (make the group's elements contiguous, or ask by index)".format(sel, runs.size, room div: 2)).throw
		};
		^runs.asArray.flatten
	}

	// massDistance's pairs for pmpd's forms: i j; i Id and Id i (i with every mass of the
	// Id); Id1 Id2 (every mass i of Id1 with every mass j > i of Id2).
	prDistancePairs { |args|
		var a = args[0] ? 0, b = args[1] ? 0, group = { |g| this.prGroup(g, \masses).asArray.sort };
		^case
		{ a.isKindOf(Symbol) and: { b.isKindOf(Symbol) } } {
			group.(a).collect { |i| group.(b).select { |j| j > i }.collect { |j| [i, j] } }.flatten(1)
		}
		{ b.isKindOf(Symbol) } { group.(b).collect { |j| [a, j] } }
		{ a.isKindOf(Symbol) } { group.(a).collect { |i| [b, i] } }
		{ [[a, b]] }
	}

	// pmpd's Id of element i (its first group), or pmpd's default Id.
	prIdOf { |i, kind, table|
		^this.prGroupsOf(i, kind, table).first ?? { if(kind == \masses) { \mass } { \link } }
	}

	// Asks an output (query calls this for them); action as the module comment says.
	prOutputQuery { |sel, args, action|
		var c = MSSProtocol.commands[sel], form = c[\output], path = ("/mss_" ++ sel).asSymbol;
		var id = if(args.notEmpty and: { args[0].isKindOf(Symbol) }) { args[0] };
		var values = List.new, replies = 0, responder, refusal, finish;
		if(#[\table, \testTable].includes(form)) {
			Error("MSSController: % writes a Buffer: send it, with the Buffer first (c.send('%', buffer))".format(sel, sel)).throw
		};
		// massDistance with Ids: one command (and answer) per pair
		if(form == \distance and: { args.any(_.isKindOf(Symbol)) }) {
			var pairs = this.prDistancePairs(args);
			if(pairs.isEmpty) { ^this };
			finish = { responder.free; refusal.free };
			responder = OSCFunc({ |msg|
				var v = msg.drop(3);
				// the answers to these pairs (another massDistance asked meanwhile is not ours)
				if(pairs.any { |p| p == [v[0].asInteger, v[1].asInteger] }) {
					replies = replies + 1;
					if(replies >= pairs.size) { finish.value };
					action.value(v)
				}
			}, path, server.addr, argTemplate: [this.nodeID, this.ugenIndex]);
			refusal = OSCFunc(finish, MSSProtocol.refusedReply.asSymbol, server.addr,
				argTemplate: [this.nodeID, this.ugenIndex, { |row| row == c[\row] }]).oneShot;
			pairs.do { |p| this.send(sel, *p) };
			^this
		};
		// an Id no element has: pmpd answers an empty list (records: nothing)
		if(id.notNil and: { this.prGroup(id, c[\of]).isEmpty }) {
			case
			{ form == \list } { action.value([]) }
			{ form == \number } { action.value(0) };
			if(#[\list, \number, \record].includes(form)) { ^this }
		};
		// one answer of a selector at a time: the answers carry no tag, so a second one asked
		// before the first came would take the first's; it waits (Library: per controller and path)
		if(Library.at(\mssOutputQueues, this, path).notNil) {
			Library.at(\mssOutputQueues, this, path).add([sel, args, action]);
			^this
		};
		Library.put(\mssOutputQueues, this, path, List.new);
		this.prOutputAsk(sel, args, action, id, path, c)
	}

	// Asks one output; when its answer is whole (or refused, or lost: 3 seconds), the next
	// one of the same selector waiting goes.
	prOutputAsk { |sel, args, action, id, path, c|
		var form = c[\output], parts = IdentityDictionary.new, count = 0, replies = 0, responder, refusal, finish, done = false, table;
		finish = {
			if(done.not) {
				var queue = Library.at(\mssOutputQueues, this, path), next;
				done = true;
				responder.free; refusal.free;
				if(queue.isNil or: { queue.isEmpty }) { Library.put(\mssOutputQueues, this, path, nil) } {
					next = queue.removeAt(0);
					this.prOutputAsk(next[0], next[1], next[2],
						if(next[1].notEmpty and: { next[1][0].isKindOf(Symbol) }) { next[1][0] }, path, c)
				}
			}
		};
		SystemClock.sched(3, { finish.value; nil });
		responder = OSCFunc({ |msg|
			var v = msg.drop(3);
			switch(form,
				\list, {
					// [first, total, values...]: the answer's replies (254 values each, over as
					// many control periods as it takes), put in order by first, each once
					var first = v[0].asInteger, total = v[1].asInteger;
					if(parts[first].isNil and: { first >= 0 } and: { first <= total }) {
						parts[first] = v.drop(2).keep(min(v.size - 2, total - first));
						count = count + parts[first].size
					};
					this.prAck;
					if(count >= total) {
						finish.value;
						action.value(parts.keys.asArray.sort.collect { |k| parts[k] }.flatten)
					}
				},
				\record, {
					// packed: [size, record, record ...]; each [count, index, values...], one
					// per element, in order: pmpd's [Id, index, values...] to action one by one
					var size = v[0].asInteger;
					if(size > 0) {
						table = table ?? { if(id.isNil) { this.prGroupTable(c[\of]) } };
						v.drop(1).clump(size).do { |r|
							replies = replies + 1;
							if(replies >= r[0]) { finish.value };
							action.value([id ?? { this.prIdOf(r[1].asInteger, c[\of], table) }] ++ r.drop(1))
						};
						this.prAck
					}
				},
				\number, { finish.value; action.value(v[0]) },
				{ finish.value; action.value(if(v.size == 1) { v[0] } { v }) }
			)
		}, path, server.addr, argTemplate: [this.nodeID, this.ugenIndex]
			// massDistance i j: the answer for that pair
			++ (if(form == \distance) { [{ |i| i == (args[0] ? 0) }, { |j| j == (args[1] ? 0) }] } { [] }));
		// refused: finished; busy (another long answer still going out): asked again a
		// little later, until the answer came or the 3 seconds are over
		refusal = OSCFunc({ |msg|
			if(MSSProtocol.refusalNames[msg[4].asInteger] == \busy) {
				SystemClock.sched(0.05, { if(done.not) { this.send(sel, *args) }; nil })
			} { finish.value }
		}, MSSProtocol.refusedReply.asSymbol, server.addr,
			argTemplate: [this.nodeID, this.ugenIndex, { |row| row == c[\row] }]);
		this.send(sel, *args);
	}

	// pmpd's get: get attribute [index | Id], attribute massesPos, massesSpeeds,
	// massesForces (action: [index, values...] and pmpd's selector: massesPos, massesPosNo
	// with an index, massesPosId with an Id), their Name forms ([Id, values...]; selectors
	// ...Name, ...NameNo, ...NameId), linksPos / linksPosName ([index, x1.., x2..], selector
	// linksPosNo). Any other query: as query (c.get(\massPosXL, nil, { |a| ... })).
	get { |attribute, args, action|
		var attr = attribute.asSymbol, named = attr.asString.endsWith("Name");
		var base = if(named) { attr.asString.drop(-4).asSymbol } { attr };
		var ask = (massesPos: \massPos, massesSpeeds: \massSpeed, massesForces: \massForce, linksPos: \linkEnd)[base];
		var suffix;
		args = args.asArray;
		if(ask.isNil) {
			if(queryNames.includes(attr)) { ^this.query(attr, args, action) };
			Error("MSSController: get: no attribute % (pmpd's: massesPos, massesSpeeds, massesForces, linksPos and their Name forms; or a query)".format(attr)).throw
		};
		suffix = case { args.isEmpty } { "" } { args[0].isKindOf(Symbol) } { "Id" } { "No" };
		^this.query(ask, args, { |r|
			var sel = if(base == \linksPos) { \linksPosNo } { (attr ++ suffix).asSymbol };
			action.value(if(named) { [r[0]] ++ r.drop(2) } { r.drop(1) }, sel)
		})
	}

	// pmpd's infosL (and print): every mass and xlink posted, as pmpd's console lines.
	infosL {
		this.query(\massInfo, nil, { |v|
			"masse %: %, %, %, %, %".format(v[0], v[1].first ? \mass, v[2], v[3], v[4], v.drop(5).join(", ")).postln
		});
		this.query(\linkInfo, nil, { |v|
			"% %: %, %, %, %, %".format(v[0], v[1], v[2].first ? \link, v[3], v[4], v[5], v.drop(6).join(", ")).postln
		});
	}

	// pmpd's print: what infosL posts (the masses and xlinks as the server holds them now).
	print { ^this.infosL }
}
