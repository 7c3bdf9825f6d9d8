// Readout declarations on a model: per-element quantities (readout), statistics (stat,
// count, energy) and pmpd-style tests (test), each with a name. They become UGen
// outputs (after the output bindings' outlets) and slots of a state Buffer written every
// block. Packed into the model buffer's readout section (plugins/engine/mss_readout.hpp).

+ MSSModel {
	*readoutQuantities {
		^(pos: 0, vel: 1, speed: 1, force: 2, accel: 3, dist: 4, kinetic: 5, mass: 6, numLinks: 7, mobile: 8,
			length: 16, elong: 17, elongSpeed: 18, linkForce: 19, potential: 20, centre: 21, center: 21)
	}
	*readoutStats { ^(mean: 0, std: 1, sum: 2, count: 3, min: 4, max: 5) }
	*readoutOps {
		^('>=': 0, ge: 0, '<': 1, lt: 1, '==': 2, eq: 2, '>': 3, gt: 3, '<=': 4, le: 4, '!=': 5, ne: 5)
	}

	// One value per element: quantity (see readoutQuantities) of the elements (a group
	// name, an Array of indices, or \all), along axis (0, 1, 2 or \x, \y, \z; nil or \norm:
	// the norm in 2D and 3D, the signed value in 1D). point: for \dist. out: give them
	// UGen outputs (the next free outlets); slots: write them into the state Buffer.
	// kind: \links, \nlLinks or \xLinks for link quantities (default: the first kind the
	// group, or the model, has). Returns the outlets (an Array, empty when out is false).
	readout { |name, quantity = \pos, elements = \all, axis, point, out = true, slots = true, gain = 1, kind|
		var entry = this.prReadoutEntry(\probe, name, quantity, elements, axis, point, out, slots, gain, kind);
		^this.readoutOutlets(entry[\name])
	}

	// A statistic of a quantity over elements: \mean, \std (population), \sum, \min,
	// \max or \count; test: the name of a test declared before, to use only the elements
	// passing it (then elements are the test's). Returns the outlet (nil when out is false).
	stat { |name, stat = \mean, quantity = \pos, elements = \all, axis, point, test, out = true, slots = true, gain = 1, kind|
		var entry, t;
		if(MSSModel.readoutStats[stat].isNil) {
			Error("MSSModel.stat: unknown statistic '%' (one of %)".format(stat, MSSModel.readoutStats.keys.asArray.sort)).throw
		};
		if(test.notNil) {
			t = this.prReadout(test);
			if(t[\type] != \test) { Error("MSSModel.stat: '%' is not a test".format(test)).throw };
			elements = t[\indices]; kind = t[\kind];
		};
		if(quantity == \force and: { [\links, \nlLinks, \xLinks].includes(kind) }) { quantity = \linkForce };
		// a count needs no quantity: any of the elements' kind
		quantity = quantity ?? { if(kind.isNil or: { kind == \masses }) { \pos } { \length } };
		entry = this.prReadoutEntry(\stat, name, quantity, elements, axis, point, out, slots, gain, kind);
		entry[\stat] = stat; entry[\test] = test;
		^this.readoutOutlets(name).first
	}

	// How many elements pass a test (pmpd's testMassNumber / testLinkNumber).
	count { |name, test, out = true, slots = true|
		^this.stat(name, \count, nil, test: test, out: out, slots: slots)
	}

	// Kinetic (sum of M |v|^2 / 2 over mobile masses) or potential energy (sum over
	// links and NLlinks), in the engine's units (a velocity is a displacement per step).
	energy { |name, which = \kinetic, out = true, slots = true|
		var parts, entry;
		if(which == \kinetic) { ^this.stat(name, \sum, \kinetic, \all, out: out, slots: slots) };
		if(which != \potential) { Error("MSSModel.energy: \\kinetic or \\potential, not %".format(which)).throw };
		parts = [\links, \nlLinks, \xLinks].select { |k| this.perform(k).size > 0 };
		if(parts.isEmpty) { parts = [\links] };
		// one stat per kind of link, all adding into one outlet
		entry = this.prReadoutEntry(\stat, name, \potential, \all, nil, nil, out, slots, 1, parts[0]);
		entry[\stat] = \sum;
		entry[\parts] = parts.drop(1).collect { |k| (kind: k, indices: (0 .. this.perform(k).size - 1)) };
		^this.readoutOutlets(name).first
	}

	// A test: elements pass when every condition holds. conditions: an Array of
	// [quantity, op, value] or [quantity, axis or point, op, value] (op: \ge \lt \eq \gt
	// \le \ne or '>=' ...), or pmpd's keyword list ([\posXSup, 1, \speedInf, 3, \mobile, 1,
	// \nbLinkSup, 2, \distanceInf, x, y, r ...]). mask: write 0/1 per element into the slots.
	test { |name, elements = \all, conditions, mask = true, kind|
		var conds = this.prConditions(conditions.asArray);
		var first = conds.first, entry;
		kind = kind ?? { this.prQuantityKind(if(first.notNil) { first[0] } { \pos }, nil, elements) };
		if(kind != \masses) { conds.do { |c| if(c[0] == \force) { c[0] = \linkForce } } };
		entry = this.prReadoutEntry(\test, name, nil, elements, nil, nil, false, mask, 1, kind);
		entry[\conds] = conds;
		conds.do { |c|
			if(this.prQuantityKind(c[0], kind) != kind) {
				Error("MSSModel.test '%': % is not a quantity of %".format(name, c[0], kind)).throw
			}
		};
		^this.readoutSlots(name)
	}

	// Outlets and slots of a readout, by name.
	readoutOutlets { |name| ^this.prReadoutLayout[name.asSymbol] !? { |l| l[\outlets] } ?? { [] } }
	readoutSlots { |name| ^this.prReadoutLayout[name.asSymbol] !? { |l| l[\slots] } ?? { [] } }
	numSlots { ^this.prReadoutLayout[\numSlots] }
	readoutNames { ^readouts.collect { |r| r[\name] } }

	// The readout's channels out of a network UGen's outputs (one channel for a stat).
	readoutChannels { |ugenOutputs, name|
		var o = this.readoutOutlets(name), outs = ugenOutputs.asArray;
		if(o.isEmpty) { Error("MSSModel: readout '%' has no outputs".format(name)).throw };
		^if(this.prReadout(name)[\type] == \stat) { outs[o.first] } { outs[o] }
	}

	// A Buffer for the slots on a live server (kept as stateBuffer, which the network
	// UGens use by default): frames 1 for the live state; frames > 1 with numChannels =
	// numSlots to record (see MSSNetwork's stateEvery).
	allocState { |server, frames = 1|
		server = server ? Server.default;
		stateBuffer = if(frames == 1) { Buffer.alloc(server, this.numSlots.max(1), 1) } {
			Buffer.alloc(server, frames, this.numSlots.max(1)) };
		^stateBuffer
	}

	removeReadout { |name| readouts.removeAllSuchThat { |r| r[\name] == name.asSymbol } }

	// The readout section as floats (empty: none).
	readoutSection {
		var data = List.new, sels = List.new, selIndex, tests = 0, testIndex = IdentityDictionary.new;
		if(readouts.isEmpty) { ^[] };
		selIndex = { |kind, indices|
			var key = [kind, indices.asArray], i = sels.detectIndex { |s| s == key };
			if(i.isNil) { sels.add(key); i = sels.size - 1 };
			i
		};
		// selections first (deduplicated), then the records in declaration order
		readouts.do { |r| selIndex.(r[\kind], r[\indices]); (r[\parts] ? []).do { |p| selIndex.(p[\kind], p[\indices]) } };
		sels.do { |s|
			var code = (masses: 0, links: 1, nlLinks: 2, xLinks: 3)[s[0]];
			data.addAll([1, 4 + s[1].size, code, s[1].size] ++ s[1]);
		};
		readouts.do { |r|
			var layout = this.prReadoutLayout[r[\name]];
			var q = MSSModel.readoutQuantities[r[\quantity]], axis = this.prAxisCode(r[\axis]);
			var pt = (r[\point] ? [0, 0, 0]).asArray.extend(3, 0);
			var outlet = if(r[\out]) { layout[\outlets].first } { -1 };
			var slotFlag = if(r[\slots]) { 1 } { 0 };
			switch(r[\type],
				\probe, {
					data.addAll([2, 11, selIndex.(r[\kind], r[\indices]), q, axis, outlet, r[\gain]] ++ pt ++ [slotFlag])
				},
				\stat, {
					var st = MSSModel.readoutStats[r[\stat]], t = r[\test] !? { |n| testIndex[n] } ? -1;
					data.addAll([3, 13, selIndex.(r[\kind], r[\indices]), q, axis, outlet, r[\gain]] ++ pt ++ [st, t, slotFlag]);
					(r[\parts] ? []).do { |p|
						data.addAll([3, 13, selIndex.(p[\kind], p[\indices]), q, axis, outlet, r[\gain]] ++ pt ++ [st, -1, slotFlag])
					}
				},
				\test, {
					testIndex[r[\name]] = tests; tests = tests + 1;
					data.addAll([4, 5 + (7 * r[\conds].size), selIndex.(r[\kind], r[\indices]), slotFlag, r[\conds].size]);
					r[\conds].do { |c|
						data.addAll([MSSModel.readoutQuantities[c[0]], this.prAxisCode(c[1]), MSSModel.readoutOps[c[2]], c[3]]
							++ (c[4] ? [0, 0, 0]).asArray.extend(3, 0))
					}
				});
		};
		^data.asArray
	}

	// ---- private ----

	prReadout { |name|
		^readouts.detect { |r| r[\name] == name.asSymbol } ?? {
			Error("MSSModel: no readout named '%' (there are %)".format(name, this.readoutNames)).throw
		}
	}

	// Outlets and slots of every readout, in the engine's order (mss_readout.hpp).
	prReadoutLayout {
		var layout = IdentityDictionary.new, slot = 0;
		readouts.do { |r|
			var n = if(r[\type] == \stat) { 1 + (r[\parts] ? []).size } { r[\indices].size };
			var nOut = if(r[\type] == \stat) { 1 } { n };
			var slots = [];
			if(r[\slots]) { slots = (slot .. slot + n - 1); slot = slot + n };
			layout[r[\name]] = (outlets: if(r[\out]) { (r[\outlet] .. r[\outlet] + nOut - 1) } { [] }, slots: slots);
		};
		layout[\numSlots] = slot;
		^layout
	}

	prReadoutOutletEnd {
		^(readouts ? []).collect { |r|
			if(r[\out]) { r[\outlet] + if(r[\type] == \stat) { 1 } { r[\indices].size } } { 0 }
		}.maxItem ? 0
	}

	prReadoutEntry { |type, name, quantity, elements, axis, point, out, slots, gain, kind|
		var indices, entry;
		name = name.asSymbol;
		if(readouts.any { |r| r[\name] == name }) { Error("MSSModel: a readout named '%' exists already".format(name)).throw };
		if(quantity.notNil and: { MSSModel.readoutQuantities[quantity].isNil }) {
			Error("MSSModel: unknown readout quantity '%' (one of %)".format(quantity, MSSModel.readoutQuantities.keys.asArray.sort)).throw
		};
		// \force on links means the link force
		if(quantity == \force and: { [\links, \nlLinks, \xLinks].includes(kind) }) { quantity = \linkForce };
		kind = if(quantity.isNil) { kind } { this.prQuantityKind(quantity, kind, elements) };
		indices = this.prElements(elements, kind);
		if(indices.isEmpty) { Error("MSSModel: readout '%' selects no %".format(name, kind)).throw };
		if(quantity == \dist and: { point.isNil }) { point = 0 ! dim };
		this.prReadoutAxis(axis);
		entry = (type: type, name: name, quantity: quantity, kind: kind, indices: indices, axis: axis,
			point: point, out: out, slots: slots, gain: gain, outlet: if(out) { this.prNextOutlet });
		readouts.add(entry);
		^entry
	}

	// Which elements a quantity reads: \masses, or the links / NLlinks of a group.
	prQuantityKind { |quantity, kind, elements|
		var q = MSSModel.readoutQuantities[quantity];
		if(q.isNil) { Error("MSSModel: unknown readout quantity '%'".format(quantity)).throw };
		if(q < 16) { ^\masses };
		if([\links, \nlLinks, \xLinks].includes(kind)) { ^kind };
		// else the first kind the group (or the model) has: links, NLlinks, xlinks
		^[\links, \nlLinks, \xLinks].detect { |k|
			if(elements.isKindOf(Symbol) and: { elements != \all }) { this.group(elements, k).notEmpty } { this.perform(k).notEmpty }
		} ? \links
	}

	prElements { |elements, kind|
		var size = this.perform(kind).size;
		if(elements.isNil or: { elements == \all }) { ^if(size == 0) { [] } { (0 .. size - 1) } };
		if(elements.isKindOf(Symbol)) {
			if(groups[elements].isNil) { Error("MSSModel: no group named '%'".format(elements)).throw };
			^this.group(elements, kind)
		};
		elements = elements.asArray;
		elements.do { |i|
			if(this.prIsIndex(i, size).not) { Error("MSSModel: readout: no % at index %".format(kind, i)).throw }
		};
		^elements.collect(_.asInteger)
	}

	prReadoutAxis { |axis|
		if(axis.isNil or: { axis == \norm }) { ^this };
		if(axis.isKindOf(Symbol)) { axis = "xyz".indexOf(axis.asString[0]) ? 9 };
		if(axis.isInteger.not or: { axis < 0 } or: { axis >= dim }) {
			Error("MSSModel: readout axis % does not exist in a %D model".format(axis, dim)).throw
		}
	}

	// 0..2 a component, 3 the norm (1D: nil means the signed value, axis 0).
	prAxisCode { |axis|
		if(axis == \norm) { ^3 };
		if(axis.isNil) { ^if(dim == 1) { 0 } { 3 } };
		if(axis.isKindOf(Symbol)) { ^"xyz".indexOf(axis.asString[0]) };
		^axis
	}

	// Conditions as [quantity, axis, op, value, point], from either form.
	prConditions { |list|
		var out = List.new, i = 0, axisOf, kw;
		if(list.isEmpty) { ^[] };
		if(list[0].isArray.not) { ^this.prPmpdConditions(list) };
		list.do { |c|
			var q = c[0], axis, pt, op, v;
			if(c.size == 3) { #op, v = c.drop(1) } { #axis, op, v = c.drop(1) };
			if(axis.isArray) { pt = axis; axis = nil };
			if(MSSModel.readoutOps[op].isNil) { Error("MSSModel.test: unknown comparison '%'".format(op)).throw };
			if(MSSModel.readoutQuantities[q].isNil) { Error("MSSModel.test: unknown quantity '%'".format(q)).throw };
			this.prReadoutAxis(axis);
			out.add([q, axis, op, v, pt]);
		};
		^out.asArray
	}

	// pmpd's testMass / testLink keywords (docs/pmpd-behaviour.md §queries): Sup is >=,
	// Inf is <; nbLinkSup is >.
	prPmpdConditions { |list|
		var out = List.new, i = 0;
		while { i < list.size } {
			var kw = list[i].asString, rest, q, axis, op, n = 1, pt;
			var split = { |s| if(s.endsWith("Sup")) { [s.drop(-3), \ge] } { if(s.endsWith("Inf")) { [s.drop(-3), \lt] } {
				if(s.endsWith("Equal")) { [s.drop(-5), \eq] } { [s, \eq] } } } };
			#rest, op = split.(kw);
			axis = if(rest.size > 1 and: { "XYZ".includes(rest.last) }) { "XYZ".indexOf(rest.last) };
			if(axis.notNil) { rest = rest.drop(-1) };
			q = (pos: \pos, speed: \vel, force: \force, mass: \mass, mobile: \mobile, nbLink: \numLinks,
				distance: \dist, distanceCircle: \dist, length: \length, linkForce: \linkForce)[rest.asSymbol];
			if(q.isNil) { Error("MSSModel.test: unknown pmpd test keyword '%'".format(kw)).throw };
			if(q == \numLinks and: { op == \ge }) { op = \gt }; // nbLinkSup is strict in pmpd
			if(q == \dist) {
				pt = list.copyRange(i + 1, i + dim); n = dim + 1;
				out.add([q, nil, op, list[i + n], pt]);
			} {
				out.add([q, if(axis.isNil and: { dim == 1 }) { 0 } { axis }, op, list[i + 1], nil]);
			};
			if(q == \vel and: { dim == 1 } and: { axis.isNil }) { out.last[1] = 0 };
			i = i + n + 1;
		};
		^out.asArray
	}
}
