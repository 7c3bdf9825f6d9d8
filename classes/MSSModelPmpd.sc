// MSSModel: pmpd's messages as pmpd users write them (MSSModel.pmpd, fromPmpd, bin/mss-pmpd).
// - strict arguments: a symbol (or anything else) where a number belongs is an error that
//   names the message, the argument and the value (pmpd would read 0);
// - symbol Ids as pmpd's control objects (pmpd, pmpd2d, pmpd3d) write them: `mass Id mobile M
//   X..`, `link Id m1 m2 K D Pow Lmin Lmax` (ends may be Ids), `tLink Id ..`, `tabLink Id ..`,
//   `hinge Id ..`; an Id is a group name of the model (docs/pmpd-behaviour.md §control-forms);
// - group names where a message addresses elements (setK corde 0.1: every link of the group),
//   as MSSController expands them;
// - the messages MSSController sends to a playing model, applied to the model before it plays:
//   the one-shot interactors (iAmbient ... iMatrix: the force goes into the force
//   accumulator, consumed by the first step), setEnd1 / setEnd2 / setEnd, setXLCurrent,
//   setInter.

+ MSSModel {

	// The names of a pmpd message's arguments (for error messages).
	*prPmpdArgNames { |sel, dim = 1|
		var axes = ["X", "Y", "Z"].keep(dim), s = sel.asString, target;
		^switch(sel,
			\mass, { ["M"] ++ axes ++ (if(dim > 1) { ["DEnv"] } { [] }) },
			\link, { ["m1", "m2", "K", "D", "L0"] },
			\NLlink, { ["m1", "m2", "K", "D", "Pow", "L0", "Lmin", "Lmax"] },
			\pmpdLink, { ["m1", "m2", "K", "D", "Pow", "Lmin", "Lmax"] },
			\tLink, { ["m1", "m2", "K", "D"] ++ axes.collect("V" ++ _) ++ ["Pow", "Lmin", "Lmax"] },
			\tabLink, { ["m1", "m2", "tableK", "K_L", "tableD", "D_L", "nK"] },
			\hinge, { ["m1", "m2", "m3", "K", "D"] },
			\min, { axes }, \max, { axes }, \gravity, { axes }, \float, { ["value"] },
			\setEnd1, { ["xlink", "mass"] }, \setEnd2, { ["xlink", "mass"] },
			\setEnd, { ["xlink", "mass1", "mass2"] },
			\setInter, { ["interactor", "param", "value"] },
			\setLCurrent, { ["link", "p"] }, \setNLLCurrent, { ["NLlink", "p"] }, \setXLCurrent, { ["xlink", "p"] },
			\setPos, { ["mass"] ++ axes }, \addPos, { ["mass"] ++ axes }, \setSpeed, { ["mass"] ++ axes },
			\setForce, { ["mass"] ++ axes }, \setFixed, { ["mass"] }, \setMobile, { ["mass"] },
			\setPow, { ["xlink", "Pow"] },
			{
				case
				{ s.beginsWith("inPos") or: { s.beginsWith("inForce") } } { ["inlet", "mass", "gain"] }
				{ s.beginsWith("out") } { ["outlet", "mass", "gain"] }
				{ s.size > 1 and: { s[0] == $i } and: { s[1].isUpper } } { ["mass"] }
				{
					target = MSSProtocol.commands[sel] !? { |c| c[\target] };
					if(target.isNil) { ["value"] } {
						[(masses: "mass", links: "link", nlLinks: "NLlink", xLinks: "xlink", interactors: "interactor")[target] ? "index", "value"]
					}
				}
			})
	}

	// The pmpd control objects' messages that take a symbol Id first.
	*prPmpdControlForms { ^#[\mass, \link, \tLink, \tabLink, \hinge] }

	// One pmpd message before the model plays: the checks and forms above, then pmpd~'s
	// message set (prPmpd, MSSModel.sc). A refused message changes nothing it has not made.
	pmpd { |selector ... args|
		var sel = selector.asSymbol, target;
		args = args.asArray;
		// what MSSController takes that has no effect on a model before it plays: the queries
		// (nobody to answer yet; their tags and keywords may be symbols), the table outputs
		// (no step has run to write), pmpd's get and infosL, and reload
		if((MSSProtocol.commands[sel] !? { |c| c[\role] }) == \query or: { sel == \reload }
			or: { (MSSProtocol.commands[sel] !? { |c| c[\output] }).notNil } or: { #[\get, \infosL].includes(sel) }) { ^this };
		if(sel == \integrator) { ^this.prPmpdIntegrator(args) };
		// pmpd's structure messages (delMass, delLink by index or Id; setMassId, setLinkId)
		if(this.class.prPmpdStructureForms.includes(sel)) { ^this.prPmpdStructure(sel, args) };
		// pmpd's table form of addL (an Array where pmpd names an array)
		if(sel == \addL and: { this.class.pmpdIsAddLTable(args) }) {
			if(args[0].isKindOf(Symbol)) { target = this.prPmpdGroupOf(sel, args[0], \xLinks) };
			^this.prPmpdAddLTable(this.class.pmpdAddLPairs(args, target, xLinks.size))
		};
		if(args.notEmpty and: { args[0].isKindOf(Symbol) } and: { this.paramIndex(args[0]).isNil }) {
			if(this.class.prPmpdControlForms.includes(sel)) { ^this.prPmpdControl(sel, args) };
			target = MSSProtocol.commands[sel] !? { |c| c[\target] };
			if(target.notNil) {
				this.prPmpdGroupOf(sel, args[0], target).do { |i| this.pmpd(sel, i, *args.drop(1)) };
				^this
			}
		};
		this.prPmpdNumbers(sel, args);
		if(sel == \addL) { ^this.prPmpdAddL(*args) };
		if(sel == \setPosSpherical) { ^this.prPmpdSpherical(*args) };
		^this.prPmpd(sel, *args)
	}

	// The server commands of one pmpd message, numbers only, as a playing UGen takes them:
	// a control form becomes pmpd~'s mass or a pmpdLink / tLink / tabLink / hinge per pair
	// of ends (MSSController sends these); anything else is returned as it is.
	pmpdServerMessages { |selector ... args|
		var sel = selector.asSymbol, id, rest, names, num;
		args = args.asArray;
		if(args.isEmpty or: { args[0].isKindOf(Symbol).not } or: { this.class.prPmpdControlForms.includes(sel).not }) {
			^[[sel] ++ args]
		};
		id = args[0]; rest = args.drop(1);
		names = this.prPmpdControlNames(sel);
		num = { |i, default| var v = rest[i]; if(v.isNil) { default } { v } };
		// ends may be Ids (groups) in link, tLink and tabLink; everything else is a number
		rest.do { |a, i|
			var end = i < 2 and: { #[\link, \tLink, \tabLink].includes(sel) };
			if(a.isNumber.not and: { end.not or: { a.isKindOf(Symbol).not } }) {
				this.prPmpdNotNumber(sel, i + 2, names[i], a)
			}
		};
		^switch(sel,
			\mass, {
				// Id mobile M X [Y [Z]]: pmpd's M <= 0 is 1; mobile truncated to an integer,
				// > 0 mobile; a fixed mass is MSS's M <= 0: -M (setMobile gives M back)
				var mobile = num.(0, 1).asFloat.trunc > 0, m = num.(1, 1);
				var pos = dim.collect { |k| num.(2 + k, 0) };
				if(m <= 0) { m = 1 };
				[[\mass, if(mobile) { m } { m.neg }] ++ pos ++ (if(dim > 1) { [0] } { [] })]
			},
			\link, {
				// Id m1 m2 [K=0 D=0 Pow=1 Lmin=-1e6 Lmax=1e6]
				var p = [num.(2, 0), num.(3, 0), num.(4, 1), num.(5, -1e6), num.(6, 1e6)];
				this.prPmpdEnds(sel, rest[0], rest[1]).collect { |e| [\pmpdLink] ++ e ++ p }
			},
			\tLink, {
				// Id m1 m2 K D V.. [Pow=1 Lmin=0 Lmax=1e6]
				var p = [num.(2, 0), num.(3, 0)] ++ dim.collect { |k| num.(4 + k, 0) }
					++ [num.(4 + dim, 1), num.(5 + dim, 0), num.(6 + dim, 1e6)];
				this.prPmpdEnds(sel, rest[0], rest[1]).collect { |e| [\tLink] ++ e ++ p }
			},
			\tabLink, {
				// Id m1 m2 tableK K_L tableD D_L (tables: buffer numbers)
				this.prPmpdEnds(sel, rest[0], rest[1]).collect { |e| [\tabLink] ++ e ++ rest.drop(2) }
			},
			\hinge, { [[\hinge] ++ rest] }
		)
	}

	// ---- pmpd's structure: delMass, delLink, setMassId, setLinkId, addL, setPosSpherical ----
	// (pmpd*_core.c, pmpd*_set.c; the engine's rule, mss_network.hpp removeMass/removeXLink.)

	// The messages MSSModel takes itself, with an index or an Id first.
	*prPmpdStructureForms { ^#[\delMass, \delLink, \setMassId, \setLinkId] }

	// delMass mass|Id, delLink xlink|Id: an Id deletes every element of that group, the last
	// first (what pmpd's one pass leaves). setMassId / setLinkId index|Id newId: the elements
	// leave every group of their kind and join newId (pmpd's Id is one name per element).
	prPmpdStructure { |sel, args|
		var kind = if(#[\delMass, \setMassId].includes(sel)) { \masses } { \xLinks };
		var size = if(kind == \masses) { masses.size } { xLinks.size };
		var which = args[0], list;
		list = case
		{ which.isKindOf(Symbol) } { this.prPmpdGroupOf(sel, which, kind).asArray.asSet.asArray.sort }
		{ this.prIsIndex(which, size) } { [which.asInteger] }
		{ Error("MSSModel: %: no % at index % (the model has %)".format(sel, if(kind == \masses) { "mass" } { "xlink" },
			which, size)).throw };
		if(#[\setMassId, \setLinkId].includes(sel)) {
			if(args[1].isKindOf(Symbol).not) {
				Error("MSSModel: %: argument 2 (newId) must be a symbol, not %".format(sel, args[1].asCompileString)).throw
			};
			list.do { |i| this.prPmpdSetId(kind, i, args[1]) };
			^this
		};
		// every element checked before any goes: a refused message changes nothing
		list.do { |i| this.prPmpdDeletable(sel, kind, i) };
		list.reverseDo { |i| if(kind == \masses) { this.prDeleteMass(i) } { this.prDeleteXLink(i) } };
	}

	// The server deleted element i (a done reply of delMass or delLink, MSSController): the
	// same rule, without the checks the server made.
	prApplyRemoved { |sel, i|
		var mass = sel == \delMass, size = if(mass) { masses.size } { xLinks.size };
		if(this.prIsIndex(i, size).not) {
			^"MSSModel: the server deleted % % but the model has % (out of step): load the model again".format(
				if(mass) { "mass" } { "xlink" }, i, size).warn
		};
		if(mass) { this.prDeleteMass(i) } { this.prDeleteXLink(i) }
	}

	prPmpdSetId { |kind, i, id|
		groups.do { |g| g[kind] !? { |l| l.remove(i) } };
		this.prGroupList(id, kind).add(i);
	}

	// Refuses (an error) the deletion of an element a binding, a parameter or an interactor
	// names, as the server does.
	prPmpdDeletable { |sel, kind, i|
		var touches = { |e| e[\m1] == i or: { e[\m2] == i } or: { (e[\m3] ? -1) == i } };
		var why;
		paramBindings.do { |b|
			var f = b[\field];
			if(kind == \masses) {
				case
				{ #[\mass, \dEnv, \dEnvOffset].includes(f) } { if(b[\index] == i) { why = "a parameter binding drives it" } }
				{ #[\k, \d, \l0].includes(f) } { if(touches.(links[b[\index]])) { why = "a parameter binding drives one of its links" } }
				{ f.asString.beginsWith("nl") } { if(touches.(nlLinks[b[\index]])) { why = "a parameter binding drives one of its links" } }
				{ if(touches.(xLinks[b[\index]])) { why = "a parameter binding drives one of its links" } }
			} {
				if(this.class.prIsXField(f) and: { b[\index] == i }) { why = "a parameter binding drives it" }
			}
		};
		if(kind == \masses) {
			if(inBindings.any { |b| b[\mass] == i }) { why = "an input binding (inPos/inForce) reads it" };
			if(outBindings.any { |b| b[\mass] == i }) { why = "an output binding (outPos/outSpeed) reads it" };
			if(interactors.any { |it| it[\masses].notNil and: { it[\masses].includes(i) } }) { why = "a persistent interactor acts on it" };
		};
		why !? { Error("MSSModel: %: % % is in use: % (nothing deleted)".format(sel, if(kind == \masses) { "mass" } { "xlink" }, i, why)).throw }
	}

	*prIsXField { |f| ^#[\xK, \xD, \xPow, \xL0, \xLMin, \xLMax, \morph, \xP0, \xP1].includes(f) }

	// pmpd's delLink (the server's removeXLink): the later xlinks move down one place.
	prDeleteXLink { |i|
		xLinks.removeAt(i);
		paramBindings = paramBindings.reject { |b| this.class.prIsXField(b[\field]) and: { b[\index] == i } };
		paramBindings.do { |b| if(this.class.prIsXField(b[\field]) and: { b[\index] > i }) { b[\index] = b[\index] - 1 } };
		this.prRenumberGroups(\xLinks, [i]);
	}

	// pmpd's delMass (the server's removeMass): the mass and every link, NLlink and xlink
	// with an end at it go; the later masses move down, and everything naming them follows.
	prDeleteMass { |i|
		var down = { |q| if(q > i) { q - 1 } { q } };
		var touches = { |e| e[\m1] == i or: { e[\m2] == i } or: { (e[\m3] ? -1) == i } };
		[[\links, #[\k, \d, \l0]], [\nlLinks, #[\nlK, \nlD, \nlPow, \nlL0, \nlLMin, \nlLMax]]].do { |pair|
			var list = this.perform(pair[0]), gone = list.selectIndices(touches), map = Array.newClear(list.size), n = 0;
			list.size.do { |k| if(gone.includes(k).not) { map[k] = n; n = n + 1 } };
			paramBindings.do { |b| if(pair[1].includes(b[\field])) { b[\index] = map[b[\index]] } };
			gone.reverseDo { |k| list.removeAt(k) };
			this.prRenumberGroups(pair[0], gone);
		};
		xLinks.selectIndices(touches).reverseDo { |k| this.prDeleteXLink(k) };
		(links ++ nlLinks).do { |e| e[\m1] = down.(e[\m1]); e[\m2] = down.(e[\m2]) };
		xLinks.do { |e| e[\m1] = down.(e[\m1]); e[\m2] = down.(e[\m2]); if(e[\m3] >= 0) { e[\m3] = down.(e[\m3]) } };
		(inBindings ++ outBindings).do { |b| b[\mass] = down.(b[\mass]) };
		interactors.do { |it| it[\masses] !? { |l| it[\masses] = l.collect(down) } };
		paramBindings.do { |b| if(#[\mass, \dEnv, \dEnvOffset].includes(b[\field])) { b[\index] = down.(b[\index]) } };
		masses.removeAt(i);
		this.prRenumberGroups(\masses, [i]);
	}

	// Groups of kind lose the elements gone (indices before the deletion) and follow the rest.
	prRenumberGroups { |kind, gone|
		groups.do { |g|
			g[kind] !? { |l|
				var kept = l.reject { |k| gone.includes(k) }.collect { |k| k - gone.count { |q| q < k } };
				g[kind] = List.newFrom(kept)
			}
		}
	}

	// addL xlink [v]: L0 += v, or (no v) the length: 2D/3D the one the last step measured
	// (lPrev), 1D x2 - x1 now (pmpd_addL's sign, the opposite of the link's own: Q-C2).
	prPmpdAddL { |index, v|
		var x = this.prXLinkAt(index, \addL);
		if(x[\law] == \hinge) { Error("MSSModel: addL: hinges have a rest angle, not a length").throw };
		v = v ?? { if(dim == 1) { masses[x[\m2]][\x][0] - masses[x[\m1]][\x][0] } { x[\lPrev] } };
		this.prCheckFinite(v, "addL");
		x[\xL0] = x[\xL0] + v;
	}

	// pmpd's table form of addL, with an Array (or FloatArray, Signal) for pmpd's array:
	//   addL Id array [K]: the xlinks of the Id in index order, the n-th L0 += K * array[n],
	//     as far as the array goes (pmpd*_addL: n stops at the array's size);
	//   addL offset array [K] (pmpd2d's; MSS takes it in 1D and 3D too): xlinks offset,
	//     offset + 1 ... L0 += K * array[i], as far as the array and the xlinks go (pmpd2d
	//     stops at the array or at nb_link more links, past its last one; MSS at the last).
	// K defaults to 1. Whether args are that form (an Array second), and its [xlink, value]
	// pairs: groupIndices the Id's xlinks (a Symbol first), numXLinks the model's.
	*pmpdIsAddLTable { |args|
		^args.size >= 2 and: { args[1].isKindOf(SequenceableCollection) } and: { args[1].isString.not }
	}
	*pmpdAddLPairs { |args, groupIndices, numXLinks|
		var which = args[0], array = args[1], k = args[2] ? 1, indices, bad;
		// (errors thrown from this method's body, not from inside a closure)
		if(args.size > 3) { Error("MSSModel: addL: the table form is addL Id array [K] or addL offset array [K], not % arguments".format(args.size)).throw };
		if(k.isNumber.not) { Error("MSSModel: addL: argument K must be a number, not %".format(k.cs)).throw };
		bad = array.detectIndex { |v| v.isNumber.not };
		if(bad.notNil) { Error("MSSModel: addL: the array's value % must be a number, not %".format(bad, array[bad].cs)).throw };
		if(which.isKindOf(Symbol)) {
			indices = groupIndices.asArray.sort
		} {
			if(which.isNumber.not or: { which.isNaN } or: { which < 0 } or: { which != which.round }) {
				Error("MSSModel: addL: the first argument is an Id or an xlink index (the offset), not %".format(which.cs)).throw
			};
			indices = Array.series(max(0, numXLinks - which.asInteger), which.asInteger)
		};
		^min(indices.size, array.size).collect { |n| [indices[n], k * array[n]] }
	}

	// addL's table form: every pair's xlink checked, then each L0 += value (prPmpdAddL).
	prPmpdAddLTable { |pairs|
		var hinge = pairs.detect { |p| this.prXLinkAt(p[0], \addL)[\law] == \hinge };
		var infinite = pairs.detect { |p| p[1].isNaN or: { p[1].abs == inf } };
		if(hinge.notNil) { Error("MSSModel: addL: xlink % is a hinge: hinges have a rest angle, not a length".format(hinge[0])).throw };
		if(infinite.notNil) { Error("MSSModel: addL: % is not a finite number".format(infinite[1])).throw };
		pairs.do { |p| this.prPmpdAddL(*p) }
	}

	// setPosSpherical mass r theta phi (3D): x = r cos(theta), y = r sin(theta) cos(phi),
	// z = r sin(theta) sin(phi); velocity and force 0.
	prPmpdSpherical { |index, r, theta, phi|
		var e;
		if(dim != 3) { Error("MSSModel: setPosSpherical: only 3D models (pmpd3d) have it").throw };
		this.prCheckMass(index, \setPosSpherical);
		if(phi.isNil) { Error("MSSModel: setPosSpherical: needs the mass, r, theta and phi").throw };
		[r, theta, phi].do { |v| this.prCheckFinite(v, "setPosSpherical") };
		e = masses[index.asInteger];
		e[\x] = [r * cos(theta), r * sin(theta) * cos(phi), r * sin(theta) * sin(phi)].collect(_.asFloat);
		e[\v] = [0.0, 0.0, 0.0]; e[\f] = [0.0, 0.0, 0.0];
	}

	// ---- private ----

	prPmpdControlNames { |sel|
		var axes = ["X", "Y", "Z"].keep(dim);
		^switch(sel,
			\mass, { ["mobile", "M"] ++ axes },
			\link, { ["m1", "m2", "K", "D", "Pow", "Lmin", "Lmax"] },
			\tLink, { ["m1", "m2", "K", "D"] ++ axes.collect("V" ++ _) ++ ["Pow", "Lmin", "Lmax"] },
			\tabLink, { ["m1", "m2", "tableK", "K_L", "tableD", "D_L"] },
			\hinge, { ["m1", "m2", "m3", "K", "D"] })
	}

	// A control form: the elements it makes join the group Id.
	prPmpdControl { |sel, args|
		var msgs = this.pmpdServerMessages(sel, *args);
		this.inGroup(args[0], { msgs.do { |m| this.prPmpd(*m) } });
	}

	// pmpd's link ends: indices, or Ids (every mass of the group, in index order). Two Ids:
	// every pair, each pair once when both are the same Id; a mass is never linked to itself
	// (pmpd makes no such link).
	prPmpdEnds { |sel, a, b|
		var list = { |e| if(e.isKindOf(Symbol)) { this.prPmpdGroupOf(sel, e, \masses).asArray.sort } { [e] } };
		var pairs = List.new;
		if(a.isKindOf(Symbol).not and: { b.isKindOf(Symbol).not }) { ^[[a, b]] };
		list.(a).do { |i|
			list.(b).do { |j|
				if(i != j and: { a != b or: { i < j } }) { pairs.add([i, j]) }
			}
		};
		^pairs.asArray
	}

	// The indices of group name's elements of kind; an unknown group is an error.
	prPmpdGroupOf { |sel, name, kind|
		var known;
		if(groups[name].notNil) { ^this.group(name, kind) };
		known = groups.keys.asArray.sort.select { |g| this.group(g, kind).notEmpty };
		Error("MSSModel: %: no group '%' in the model (its groups of %: %)".format(sel, name, kind, known)).throw
	}

	prPmpdNumbers { |sel, args|
		var names;
		args.do { |a, i|
			if(a.isNumber.not and: {
				// a parameter reference where a value may follow one (MSSModel.set)
				(a.isKindOf(Association) or: { a.isKindOf(Symbol) and: { this.paramIndex(a).notNil } }).not
			}) {
				names = names ?? { this.class.prPmpdArgNames(sel, dim) };
				this.prPmpdNotNumber(sel, i + 1, names[i], a)
			}
		}
	}

	prPmpdNotNumber { |sel, position, name, value|
		Error("MSSModel: %: argument % (%) must be a number, not %".format(sel, position,
			name ? "extra", value.asCompileString)).throw
	}

	// MSSController's integrator name-or-code [substeps], on the model.
	prPmpdIntegrator { |args|
		var name = args[0];
		if(name.isNumber) {
			name = this.class.integratorCodes.findKeyForValue(name) ?? {
				Error("MSSModel: integrator: no integrator code % (codes: %)".format(name, this.class.integratorCodes)).throw }
		};
		this.integrator_(name);
		if(args.size > 1) { this.substeps_(args[1]) };
	}

	// ---- pmpd's control objects' state setters ----

	// setPos / setPosX.. (the position; the velocity and force of those axes become 0),
	// addPos.. (adds to the position), setSpeed.., setForce.. (replace): one axis, or one
	// value per axis for the forms without one (pmpd_set.c, pmpd_various.c).
	prPmpdState { |sel, index, values|
		var s = sel.asString, axis = "XYZ".indexOf(s.last), kind, axes, e;
		kind = case { s.beginsWith("setPos") } { \setPos } { s.beginsWith("addPos") } { \addPos }
			{ s.beginsWith("setSpeed") } { \setSpeed } { \setForce };
		axes = if(axis.isNil) { (0 .. dim - 1) } { [this.prAxis(axis)] };
		this.prCheckMass(index, sel);
		if(values.size < axes.size) { Error("MSSModel: %: needs the mass and % value(s)".format(sel, axes.size)).throw };
		values.keep(axes.size).do { |v| this.prCheckFinite(v, sel) };
		e = masses[index.asInteger];
		axes.do { |k, j|
			var v = values[j].asFloat;
			switch(kind,
				\setPos, { e[\x][k] = v; e[\v][k] = 0.0; e[\f][k] = 0.0 },
				\addPos, { e[\x][k] = e[\x][k] + v },
				\setSpeed, { e[\v][k] = v },
				\setForce, { e[\f][k] = v })
		}
	}

	// setFixed: the mass stops and keeps its M, as -M (MSS's fixed masses have M <= 0);
	// setMobile: it moves again with that M (M 0: 1, as pmpd's control masses).
	prPmpdMobile { |index, mobile|
		var e, m;
		this.prCheckMass(index, if(mobile) { \setMobile } { \setFixed });
		e = masses[index.asInteger];
		m = e[\m];
		if(m.isNumber.not) { Error("MSSModel: setFixed / setMobile: mass % follows a parameter".format(index)).throw };
		e[\m] = if(mobile) { if(m < 0) { m.neg } { if(m > 0) { m } { 1.0 } } } { if(m > 0) { m.neg } { m } };
	}

	// ---- the messages of a playing model, before it plays ----

	// pmpd's setLCurrent on an xlink: L0 += p (Lprev - L0).
	prPmpdXLCurrent { |index, p|
		var x = this.prXLinkAt(index, \setXLCurrent);
		x[\xL0] = x[\xL0] + (p * (x[\lPrev] - x[\xL0]));
	}

	// setEnd1 / setEnd2 / setEnd: reconnects an xlink (not a hinge); its damper restarts
	// from the new length.
	prPmpdSetEnds { |sel, index, m1, m2|
		var x = this.prXLinkAt(index, sel), a = x[\m1], b = x[\m2];
		if(x[\law] == \hinge) { Error("MSSModel: %: hinges cannot be reconnected".format(sel)).throw };
		switch(sel, \setEnd1, { a = m1 }, \setEnd2, { b = m1 }, \setEnd, { a = m1; b = m2 });
		if(this.prIsIndex(a, masses.size).not or: { this.prIsIndex(b, masses.size).not } or: { a == b }) {
			Error("MSSModel: %: masses % and % must exist and differ (the model has %)".format(sel, a, b, masses.size)).throw
		};
		x[\m1] = a.asInteger; x[\m2] = b.asInteger;
		x[\lPrev] = this.xLength(x[\m1], x[\m2]);
	}

	prPmpdSetInter { |index, param, value|
		if(this.prIsIndex(index, interactors.size).not) {
			Error("MSSModel: setInter: no interactor % (the model has %)".format(index, interactors.size)).throw
		};
		if(this.prIsIndex(param, MSSProtocol.interactorParams).not) {
			Error("MSSModel: setInter: parameter % out of range (0..%)".format(param, MSSProtocol.interactorParams - 1)).throw
		};
		this.prCheckFinite(value, "setInter");
		interactors[index.asInteger][\p][param.asInteger] = value.asFloat;
	}

	prXLinkAt { |index, sel|
		if(this.prIsIndex(index, xLinks.size).not) {
			Error("MSSModel: %: no xlink at index % (the model has %)".format(sel, index, xLinks.size)).throw
		};
		^xLinks[index.asInteger]
	}

	// pmpd's one-shot interactors: the force on mass `target` (-1: every mass) from the
	// model's positions and velocities now, added to its force accumulator (the first step
	// consumes it), with the equations of mss_interactors.hpp (docs/pmpd-behaviour.md
	// §interactors). iAmbient's noise comes from sclang's random generator (seed it with
	// thisThread.randSeed for a repeatable model). iMatrix reads Buffers, whose values the
	// model does not know before it plays: send it with MSSController.
	prPmpdInteract { |sel, target, params|
		var kind = (iAmbient: \ambient, iCircle: \circle, iLine: \line, iSeg: \segment, iSphere: \sphere,
			iPlane: \plane, iCylinder: \cylinder, iMatrix: \matrix)[sel];
		var p, which;
		if(this.class.interactorDims[kind].includes(dim).not) {
			Error("MSSModel: %: not available in %D models".format(sel, dim)).throw
		};
		if(kind == \matrix) {
			Error("MSSModel: iMatrix: a one-shot matrix reads Buffers, whose values the model does not know before it plays; send it with MSSController, or add a persistent one with addInteractor(\\matrix, ...)").throw
		};
		if(target != -1) { this.prCheckMass(target, sel) };
		p = this.prInteractorParams(kind, params);
		p.do { |v| this.prCheckFinite(v, sel) };
		which = if(target == -1) { (0 .. masses.size - 1) } { [target.asInteger] };
		which.do { |i|
			var m = masses[i], f = this.class.prInteractorForce(kind, p, m[\x] ++ (0 ! (3 - dim)), m[\v] ++ (0 ! (3 - dim)), dim);
			dim.do { |k| m[\f][k] = m[\f][k] + f[k] }
		}
	}

	// The force (3 components) of an interactor of kind with parameters q on a mass at x
	// with velocity v (3 components each), as mss_interactors.hpp computes it.
	*prInteractorForce { |kind, q, x, v, dim|
		var f = [0, 0, 0], dot = { |a, b| (a * b).sum };
		var pw = { |z, p| if(z > 0) { z ** p } { ((z.neg) ** p).neg } };
		var orOne = { |p| if(p == 0) { 1 } { p } };
		switch(kind,
			\ambient, {
				if((0 .. dim - 1).every { |k| x[k] > q[7 + k] and: { x[k] < q[10 + k] } }) {
					dim.do { |k| f[k] = q[k] + (1.0.rand2 * q[3 + k]) - (q[6] * v[k]) }
				}
			},
			\circle, {
				var dx = x[0] - q[0], dy = x[1] - q[1], r = (dx.squared + dy.squared).sqrt, d = r - q[2], nx, ny, pd;
				if(q[7] < d and: { d <= q[8] }) {
					nx = if(r != 0) { dx / r } { 0 }; ny = if(r != 0) { dy / r } { 0 };
					pd = pw.(d, q[4]);
					f[0] = (pd.neg * q[3] * nx) + (pd.neg * q[5] * ny.neg);
					f[1] = (pd.neg * q[3] * ny) + (pd.neg * q[5] * nx);
				}
			},
			\line, {
				var nx = q[3] - q[1], ny = q[0] - q[2], l = (nx.squared + ny.squared).sqrt, d, force;
				if(l == 0) { nx = 1; ny = 0 } { nx = nx / l; ny = ny / l };
				d = (nx * x[0]) + (ny * x[1]) - ((nx * q[0]) + (ny * q[1]));
				if(q[6] < d and: { d <= q[7] }) {
					force = pw.(d, orOne.(q[5])).neg * q[4];
					f[0] = force * nx; f[1] = force * ny;
				}
			},
			\segment, {
				var ex = q[2] - q[0], ey = q[3] - q[1], l2 = ex.squared + ey.squared, l, nx, ny, tx, ty, rx, ry, depth, along, fn, ft;
				if(l2 != 0) {
					l = l2.sqrt; nx = ey.neg / l; ny = ex / l; tx = ny.neg; ty = nx;
					rx = x[0] - q[0]; ry = x[1] - q[1];
					depth = (nx * rx) + (ny * ry);
					along = ((rx * ex) + (ry * ey)) / l2;
					if(q[4].neg < depth and: { depth < 0 } and: { along >= 0 } and: { along <= 1 }) {
						fn = q[5] - (q[6] * depth) - (q[7] * ((nx * v[0]) + (ny * v[1])));
						ft = q[8].neg * ((tx * v[0]) + (ty * v[1]));
						f[0] = (fn * nx) + (ft * tx); f[1] = (fn * ny) + (ft * ty);
					}
				}
			},
			\sphere, {
				var d = x.keep(3) - q.copyRange(0, 2), r = dot.(d, d).sqrt, force;
				if(q[6] < r and: { r <= q[7] } and: { r != 0 }) {
					force = pw.(q[4] * (q[3] - r), orOne.(q[5]));
					f = force * d / r
				}
			},
			\plane, {
				var n = q.copyRange(0, 2), l = dot.(n, n).sqrt, depth;
				n = if(l == 0) { [1, 0, 0] } { n / l };
				depth = dot.(n, x.keep(3)) - dot.(n, q.copyRange(3, 5));
				if(q[8] < depth and: { depth <= q[9] }) { f = q[6] * pw.(depth.neg, orOne.(q[7])) * n }
			},
			\cylinder, {
				var a = q.copyRange(0, 2), la = dot.(a, a).sqrt, rel, along, b, r, n, t;
				if(la != 0) {
					a = a / la;
					rel = x.keep(3) - q.copyRange(3, 5);
					along = dot.(a, rel);
					b = rel - (along * a);
					r = dot.(b, b).sqrt;
					if(q[11] < r and: { r <= q[12] } and: { r != 0 }) {
						n = b / r;
						t = [(a[1] * n[2]) - (a[2] * n[1]), (a[2] * n[0]) - (a[0] * n[2]), (a[0] * n[1]) - (a[1] * n[0])];
						f = (pw.(q[7] * (q[6] - r), orOne.(q[8])) * n) + (pw.(q[9] * (q[6] - r), orOne.(q[10])) * t)
					}
				}
			}
		);
		^f
	}
}
