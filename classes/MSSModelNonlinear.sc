// MSSModel: nonlinear and complex behaviours. Links with nonlinear laws ("xlinks": table
// links, pmpd's control links with length gates, tLinks, hinges, mi.lib's pluck, bow and
// clipped spring, saturating springs), their life (creep, plasticity, breaking,
// active/inactive), force tables read from Buffers, mass extras (speed limit, overdamp),
// gravity and pmpd's control step order. Packed into record sections after the model
// (plugins/engine/mss_model_format.hpp); laws in plugins/engine/mss_laws.hpp.

+ MSSModel {

	// The engine's law codes (mss::LawKind).
	*lawCodes { ^MSSProtocol.lawCodes }

	// The xlink fields MSSModel.set(\x, ...) may change (xK .. xLMax, morph, xP0, xP1 can
	// follow a named parameter).
	*xLinkKeys {
		^#[\xK, \xD, \xPow, \xL0, \xLMin, \xLMax, \morph, \xP0, \xP1, \xP2, \xP3,
			\dOffset, \fMax, \creep, \plastic, \breakLength, \breakForce, \active]
	}

	numXLinks { ^xLinks.size }

	// The laws' own parameters, by name: name -> (slot: its xlink field xP<slot>, laws: the
	// laws that have it). From the engine's table (mss::LawParam).
	*lawParams { ^MSSProtocol.lawParams }

	// The xlink field (\xP0 ..) law parameter `name` of xlink `index` is kept in; an Error
	// if its law has no such parameter.
	prLawParamSlot { |index, name|
		var q = MSSProtocol.lawParams[name], x;
		if(this.prIsIndex(index, xLinks.size).not) { Error("MSSModel: no xlink at index %".format(index)).throw };
		x = xLinks[index.asInteger];
		if(q[\laws].includes(x[\law]).not) {
			Error("MSSModel: xlink % is a % link, which has no % (the % laws have it)".format(index, x[\law], name,
				q[\laws].join(" and "))).throw
		};
		^("xP" ++ q[\slot]).asSymbol
	}

	// ---- force tables ----

	// A force table for table links: a Buffer, a buffer number (read live by the UGen:
	// change it with Buffer.set/setn while it plays), or an Array of values (the model
	// puts it in a Buffer of its own when loaded or rendered). Returns the table index.
	addTable { |source|
		var entry = case
		{ source.isKindOf(Buffer) } { (buffer: source) }
		{ source.isNumber } { (bufnum: source.asInteger) }
		{ source.isArray or: { source.isKindOf(FloatArray) } } { (data: source.asArray.collect(_.asFloat)) }
		{ Error("addTable: give a Buffer, a buffer number or an Array, not %".format(source)).throw };
		if(entry[\data].notNil and: { entry[\data].isEmpty }) { Error("addTable: an empty table").throw };
		tables.add(entry);
		^tables.size - 1
	}

	// The buffer number a table reads (nil: an Array not yet given a Buffer).
	tableBufnum { |index|
		var t = tables[index];
		^t[\bufnum] ?? { t[\buffer] !? { |b| b.bufnum } }
	}

	// Messages that allocate and fill the Buffers of Array tables, numbered from
	// firstBufnum (for a Score; MSSRender uses it). Returns [messages, next free bufnum].
	tableMessages { |firstBufnum|
		var msgs = List.new, next = firstBufnum;
		tables.do { |t|
			if(t[\data].notNil) {
				t[\bufnum] = next;
				msgs.add([\b_alloc, next, t[\data].size, 1]);
				msgs.add([\b_setn, next, 0, t[\data].size] ++ t[\data]);
				next = next + 1;
			}
		};
		^[msgs.asArray, next]
	}

	// Live: gives every Array table a Buffer (load calls it, inside a Routine).
	loadTables { |server|
		tables.do { |t|
			if(t[\data].notNil and: { t[\buffer].isNil }) {
				t[\buffer] = Buffer.loadCollection(server, t[\data]);
				t[\bufnum] = nil;
			}
		};
		server.sync;
	}

	// ---- xlinks ----

	// A table link (pmpd's tabLink): F = d * Td(rate / dL) + k * Tk((L - l0) / kL), the
	// tables read as pmpd does (odd, sgn(0) = -1, linear between points, the last value
	// beyond the end; no table: the identity). kTable: a table index, or an Array of
	// indices to morph between (morph 0 .. n-1, can follow a parameter: the emergence
	// instrument). dTable: nil or a table index.
	addTabLink { |m1, m2, kTable, kL = 1, dTable, dL = 1, k = 1, d = 1, l0 = 0, morph = 0, group|
		var ks = this.prConsecutiveTables(kTable), ds = this.prConsecutiveTables(dTable);
		^this.prAddX(\table, m1, m2, nil, (xK: k, xD: d, xL0: l0, xP0: kL, xP1: dL, morph: morph,
			kTable: ks[0], kCount: ks[1], dTable: ds[0], dCount: ds[1]), group)
	}

	// pmpd/pmpd2d/pmpd3d's `link`: F = d * rate + k * P(L - l0, pow), acting only while
	// lMin <= L < lMax (and L != 0). l0 nil: the current length. With a gate it is a
	// space-limited link (contact, bouncing; see addContact).
	addPowerLink { |m1, m2, k = 0, d = 0, pow = 1, l0, lMin, lMax = 1e6, group|
		^this.prAddX(\power, m1, m2, nil, (xK: k, xD: d, xPow: pow, xL0: l0, xLMin: lMin, xLMax: lMax), group)
	}

	// A contact: repulsion only while the masses are closer than dist (2D/3D: distance;
	// 1D: x1 - x2 < dist), F = k * (L - dist)^pow + d * rate; nothing beyond.
	addContact { |m1, m2, k = 0.1, d = 0, dist = 0.1, pow = 1, group|
		^this.addPowerLink(m1, m2, k, d, pow, dist, if(dim == 1) { -1e6 } { 0 }, dist, group)
	}

	// pmpd's tLink (2D/3D): a power link whose force is scaled component-wise by the unit
	// vector dir (as pmpd does: not a projection).
	addTLink { |m1, m2, k = 0, d = 0, dir, pow = 1, lMin = 0, lMax = 1e6, group|
		var v = this.prVector(dir ? ([1] ++ (0 ! (dim - 1))), "addTLink: dir"), n;
		if(dim == 1) { Error("addTLink: tLinks exist in 2D and 3D models").throw };
		n = v.squared.sum.sqrt;
		if(n == 0) { Error("addTLink: dir must not be zero").throw };
		v = v / n;
		^this.prAddX(\tLink, m1, m2, nil, (xK: k, xD: d, xPow: pow, xLMin: lMin, xLMax: lMax,
			xP0: v[0], xP1: v[1], xP2: v[2] ? 0), group)
	}

	// pmpd2d's hinge (2D): an angular spring at m2 between the arms to m1 and m3, rest
	// angle the current one (or l0, radians), torque d * angle rate + k * P(angle - l0, pow).
	addHinge { |m1, m2, m3, k = 0, d = 0, l0, pow = 1, group|
		if(dim != 2) { Error("addHinge: hinges exist in 2D models (as in pmpd2d)").throw };
		^this.prAddX(\hinge, m1, m2, m3, (xK: k, xD: d, xPow: pow, xL0: l0, xLMin: -4, xLMax: 4), group)
	}

	// mi.lib's nlPluck: force k * e while the distance e = |x1 - x2| (1D signed) is below
	// scale/2, falling linearly to 0 at scale, nothing beyond: a plectrum.
	addPluck { |m1, m2, k = 0.1, scale = 0.1, d = 0, group|
		^this.prAddX(\pluck, m1, m2, nil, (xK: k, xD: d, xP0: scale), group)
	}

	// mi.lib's nlBow: friction on the relative velocity s, d * s below scale/3, then
	// falling (stick-slip), nothing beyond scale: a bow.
	addBow { |m1, m2, d = 0.1, scale = 0.1, group|
		^this.prAddX(\bow, m1, m2, nil, (xD: d, xP0: scale), group)
	}

	// mi.lib's nlSpringDamperClipped: F = e * min(k + kCubic * e^2, kMax) + d * rate,
	// e = L - l0: a stiffening spring whose stiffness is bounded (the pmpd paper's way to
	// keep instabilities under control).
	addClippedLink { |m1, m2, k = 0.1, kCubic = 0, kMax = 1, d = 0, l0 = 0, group|
		^this.prAddX(\clipped, m1, m2, nil, (xK: k, xD: d, xL0: l0, xP0: kCubic, xP1: kMax), group)
	}

	// A spring whose force saturates: F = fMax * tanh(k * e / fMax) + d * rate (stiffness
	// at most k, force at most fMax).
	addSaturatingLink { |m1, m2, k = 0.1, fMax = 0.01, d = 0, l0 = 0, group|
		^this.prAddX(\saturating, m1, m2, nil, (xK: k, xD: d, xL0: l0, fMax: fMax), group)
	}

	// Link life of xlink index: creep (rest length follows the length at this rate per
	// step), plastic (creep only while |F| > plastic), breakLength / breakForce (the link
	// breaks beyond them: reported with a post and /mss_broken), active.
	linkLife { |index, creep, plastic, breakLength, breakForce, active|
		[\creep, creep, \plastic, plastic, \breakLength, breakLength, \breakForce, breakForce].pairsDo { |key, v|
			if(v.notNil) { this.prSet(\x, index, key, v) }
		};
		if(active.notNil) { this.prSet(\x, index, \active, if(active == true or: { active == 1 }) { 1 } { 0 }) };
	}

	// Nonlinear damping of xlink index: D (|rate| - v0) sgn(rate) (v0 > 0: drives the
	// length rate towards v0; v0 < 0: D(v + |v0|), always opposing). fMax bounds |F|.
	xDamping { |index, dOffset, fMax|
		if(dOffset.notNil) { this.prSet(\x, index, \dOffset, dOffset) };
		if(fMax.notNil) { this.prSet(\x, index, \fMax, fMax) };
	}

	// Mass extras: |v| <= speedLimit after each step (0: none); pmpd's overdamp.
	speedLimit { |index, v| this.prSet(\mass, index, \speedLimit, v) }
	overdamp { |index, v| this.prSet(\mass, index, \overdamp, v) }
	// A mass's own bounds, per axis (Arrays of dim numbers; nil keeps them, -inf/inf: none):
	// it moves inside them and inside the model's minBounds/maxBounds.
	massBounds { |index, min, max|
		var check = { |v| v.asArray.collect { |x| if(x.isNumber.not or: { x.isNaN }) { Error("MSSModel.massBounds: % is not a bound".format(x)).throw }; x.asFloat } };
		if(this.prIsIndex(index, masses.size).not) { Error("MSSModel: no mass at index %".format(index)).throw };
		index = index.asInteger;
		if(min.notNil) { masses[index][\min] = check.(min).extend(dim, -inf) };
		if(max.notNil) { masses[index][\max] = check.(max).extend(dim, inf) };
	}

	// The length (hinge: the angle) an xlink measures between its masses now.
	xLength { |m1, m2, m3|
		var t = { |a|
			var p = masses[a][\x], c = masses[m2][\x];
			atan2(p[0] - c[0], p[1] - c[1])
		};
		^if(m3.isNil) { this.currentLength(m1, m2) } { this.class.wrapAngle(t.(m3) - t.(m1)) }
	}

	*wrapAngle { |a|
		var pi2 = 3.1415926, w = (a + pi2) % (2 * pi2);
		if(w <= 0) { w = w + (2 * pi2) };
		^w - pi2
	}

	// ---- interactors ----

	// The engine's interactor codes (mss::InterKind) and the dimensions they exist in.
	*interactorCodes { ^MSSProtocol.interactorCodes }
	*interactorDims { ^MSSProtocol.interactorDims }

	// pmpd's defaults of the optional parameters, in each kind's order (mss_commands.hpp).
	*interactorDefaults { |kind| ^MSSProtocol.interactorDefaults[kind] }

	// A persistent interactor: acts on its masses every step, with pmpd's equations; its
	// parameters can change live (MSSController: setInter index param value).
	// kind: \ambient (params: F[dim], Rnd[dim], D, box min[dim], box max[dim]: a force, a
	//   noise amplitude and a viscosity inside an open box), \circle, \line, \segment,
	//   \matrix (2D), \sphere, \plane, \cylinder (3D): params in pmpd's order (see the help).
	// masses: a group name, an Array of mass indices, or nil (every mass).
	// tables: \matrix only, [tableX, tableY] (table indices; tableY nil: a gradient of X).
	addInteractor { |kind, masses, params, tables|
		var code = this.class.interactorCodes[kind], list, p, r;
		if(code.isNil) { Error("addInteractor: unknown kind % (known: %)".format(kind, this.class.interactorCodes.keys)).throw };
		if(this.class.interactorDims[kind].includes(dim).not) {
			Error("addInteractor: % exists in % models, not %D".format(kind, this.class.interactorDims[kind], dim)).throw
		};
		list = case
		{ masses.isNil } { nil }
		{ masses.isKindOf(Symbol) } { this.group(masses) }
		{ masses.asArray };
		list.do { |m| this.prCheckMass(m, "addInteractor") };
		p = this.prInteractorParams(kind, params);
		p.do { |v| this.prCheckFinite(v, "addInteractor %".format(kind)) };
		if(kind == \matrix) {
			if(tables.isNil or: { this.prIsIndex(tables[0], this.tables.size).not }) {
				Error("addInteractor: a matrix needs [tableX, tableY] (table indices)").throw
			};
			p[7] = 0; p[8] = 0;
		};
		interactors.add((kind: kind, masses: list, p: p, tables: tables));
		^interactors.size - 1
	}

	// An interactor's parameters from pmpd's arguments (after the mass), with its defaults.
	prInteractorParams { |kind, params|
		params = (params ? []).asArray;
		^if(kind == \ambient) {
			var get = { |i, d| params[i] ? d };
			var q = 0 ! MSSProtocol.interactorParams;
			dim.do { |k|
				q[k] = get.(k, 0); q[3 + k] = get.(dim + k, 0);
				q[7 + k] = get.((2 * dim) + 1 + k, -1e6); q[10 + k] = get.((3 * dim) + 1 + k, 1e6)
			};
			(dim .. 2).do { |k| q[7 + k] = -1e6; q[10 + k] = 1e6 };
			q[6] = get.(2 * dim, 0);
			q
		} {
			var d = this.class.interactorDefaults(kind);
			MSSProtocol.interactorParams.collect { |i| params[i] ? d[i] ? 0 }
		}
	}

	numInteractors { ^interactors.size }

	// ---- private ----

	prAddX { |law, m1, m2, m3, fields, group|
		var index = xLinks.size, x, len;
		[m1, m2].do { |m| this.prCheckMass(m, "xlink") };
		if(m3.notNil) { this.prCheckMass(m3, "xlink") };
		if(m1 == m2) { Error("xlink: the two ends must be different masses").throw };
		m1 = m1.asInteger; m2 = m2.asInteger; m3 = m3 !? { m3.asInteger };
		len = this.xLength(m1, m2, m3);
		x = (law: law, m1: m1, m2: m2, m3: m3 ? -1, xK: 0, xD: 0, xPow: 1, xL0: len,
			xLMin: if(dim == 1) { -1e6 } { 0 }, xLMax: 1e6, lPrev: len,
			xP0: 1, xP1: 1, xP2: 0, xP3: 0, dOffset: 0, fMax: 0, creep: 0, plastic: 0,
			breakLength: 0, breakForce: 0, morph: 0, kTable: 0, kCount: 0, dTable: 0, dCount: 0, active: 1);
		xLinks.add(x);
		fields.keysValuesDo { |key, v|
			if(v.notNil) {
				if(#[\kTable, \kCount, \dTable, \dCount].includes(key)) { x[key] = v } { this.prSet(\x, index, key, v) }
			}
		};
		this.prAddToGroup(group, \xLinks, index);
		^index
	}

	// [first, count] of a run of table entries for one or more table indices (copies
	// entries at the end when they are not already consecutive).
	prConsecutiveTables { |t|
		var list;
		if(t.isNil) { ^[0, 0] };
		list = t.asArray;
		list.do { |i|
			if(i.isInteger.not or: { i < 0 } or: { i >= tables.size }) {
				Error("MSSModel: no table % (add it with addTable; the model has %)".format(i, tables.size)).throw
			}
		};
		if(list.size == 1 or: { list.differentiate.drop(1).every(_ == 1) }) { ^[list[0], list.size] };
		list.do { |i| tables.add(tables[i]) };
		^[tables.size - list.size, list.size]
	}

	// The record sections ([kind, records, record size]); empty for a plain pmpd model.
	prSections {
		var secs = List.new;
		var bounded = masses.any { |m| m[\min].notNil or: { m[\max].notNil } };
		var extras = bounded or: { masses.any { |m| (m[\speedLimit] ? 0) != 0 or: { (m[\overdamp] ? 0) != 0 } } };
		var kind = MSSProtocol.sections, size = { |name| MSSProtocol.recordSize(name, dim) };
		if(tables.notEmpty) {
			secs.add([kind[\tables], tables.collect { |t, i|
				this.prAddRecord(List.new, \tables, (bufnum: this.tableBufnum(i) ?? {
					Error("MSSModel: table % is an Array without a Buffer yet: load the model (or render it with MSSRender) first".format(i)).throw
				}))
			}, size.(\tables)])
		};
		if(xLinks.notEmpty) {
			secs.add([kind[\xLinks], xLinks.collect { |x| this.prAddRecord(List.new, \xLinks, x, (law: MSSProtocol.lawCodes)) },
				size.(\xLinks)])
		};
		if(extras) {
			// records of speed limit and overdamp only (2 floats) when no mass has bounds of its own
			var short = MSSProtocol.fieldNames(\massExtras, dim).indexOf(\min);
			secs.add([kind[\massExtras], masses.collect { |m|
				var r = this.prAddRecord(List.new, \massExtras, (speedLimit: m[\speedLimit] ? 0, overdamp: m[\overdamp] ? 0,
					min: (m[\min] ? []).copy.extend(3, -inf), max: (m[\max] ? []).copy.extend(3, inf)));
				if(bounded) { r } { r.keep(short) }
			}, if(bounded) { size.(\massExtras) } { short }])
		};
		if(interactors.notEmpty) {
			var pool = List.new;
			secs.add([kind[\interactors], interactors.collect { |it|
				var first = if(it[\masses].isNil) { 0 } { pool.size }, count = if(it[\masses].isNil) { -1 } { pool.addAll(it[\masses]); it[\masses].size };
				var t = it[\tables] ? [-1, -1];
				this.prAddRecord(List.new, \interactors, (kind: MSSProtocol.interactorCodes[it[\kind]], first: first,
					count: count, tableX: t[0] ? -1, tableY: t[1] ? -1, p: it[\p]))
			}, size.(\interactors)]);
			if(pool.notEmpty) {
				secs.add([kind[\interMasses], pool.collect { |m| this.prAddRecord(List.new, \interMasses, (mass: m)) },
					size.(\interMasses)])
			};
		};
		if(gravity.asArray.any(_ != 0) or: { stepOrder != \audio }) {
			secs.add([kind[\options], [this.prAddRecord(List.new, \options,
				(gravity: gravity.asArray.extend(3, 0).keep(3), stepOrder: this.prStepOrderCode))], size.(\options)])
		};
		^secs
	}

	prStepOrderCode {
		^switch(stepOrder, \audio, MSSProtocol.stepOrderCodes[\audio], \control, MSSProtocol.stepOrderCodes[\control],
			\pmpd, MSSProtocol.stepOrderCodes[\control], {
			Error("MSSModel: stepOrder must be \\audio (pmpd~) or \\control (pmpd's bang), not %".format(stepOrder)).throw
		})
	}

	prValidateNonlinear {
		masses.do { |m, i|
			var sum = (m[\speedLimit] ? 0) + (m[\overdamp] ? 0);
			if((sum - sum) != 0) { [\speedLimit, \overdamp].do { |k| this.prCheckFinite(m[k] ? 0, { "mass %: %".format(i, k) }) } }
		};
		xLinks.do { |x, i|
			if(x[\law] == \hinge and: { this.prIsIndex(x[\m3], masses.size).not }) {
				Error("MSSModel: hinge % has no third mass %".format(i, x[\m3])).throw
			};
			if(x[\kTable] + x[\kCount] > tables.size or: { x[\dTable] + x[\dCount] > tables.size }) {
				Error("MSSModel: xlink % reads tables beyond the % the model has".format(i, tables.size)).throw
			}
		};
		gravity.asArray.do { |g| this.prCheckFinite(g, "gravity") };
		this.prStepOrderCode;
	}

	// pmpd messages for the nonlinear elements (MSSModel.pmpd); true if handled.
	prPmpdNonlinear { |sel, args|
		var a = { |i, default = 0| (args[i] ? default) };
		var xset = (setXK: \xK, setXD: \xD, setXPow: \xPow, setXL: \xL0, setXLMin: \xLMin, setXLMax: \xLMax,
			setMorph: \morph, setDOffset: \dOffset, setFMax: \fMax, setCreep: \creep, setPlastic: \plastic);
		var named = (setScale: \scale, setKCubic: \kCubic, setKMax: \kMax);
		case
		{ xset[sel].notNil } { this.prSet(\x, a.(0), xset[sel], a.(1)) }
		{ named[sel].notNil } { this.set(\x, a.(0), named[sel], a.(1)) }
		{ sel == \setLKTab or: { sel == \setLDTab } } {
			// pmpd's K_L and D_L: only table links read them; elsewhere nothing changes (as the server)
			if(this.prIsIndex(a.(0), xLinks.size).not) { Error("MSSModel: no xlink at index %".format(a.(0))).throw };
			if(xLinks[a.(0).asInteger][\law] == \table) {
				this.set(\x, a.(0), if(sel == \setLKTab) { \kL } { \dL }, if(a.(1) > 0) { a.(1) } { 1 })
			}
		}
		{ sel == \pmpdLink } { this.addPowerLink(a.(0), a.(1), a.(2), a.(3), a.(4, 1), nil, a.(5, -1e6), a.(6, 1e6)) }
		{ sel == \tLink } {
			this.addTLink(a.(0), a.(1), a.(2), a.(3), args.copyRange(4, 3 + dim), a.(4 + dim, 1), a.(5 + dim, 0), a.(6 + dim, 1e6))
		}
		{ sel == \hinge } { this.addHinge(a.(0), a.(1), a.(2), a.(3), a.(4)) }
		{ sel == \tabLink } {
			var kt = if(a.(2, -1) >= 0) { (0 .. a.(6, 1) - 1).collect { |k| this.addTable(a.(2) + k) } };
			var dt = if(a.(4, -1) >= 0) { this.addTable(a.(4)) };
			this.addTabLink(a.(0), a.(1), kt, if(a.(3) > 0) { a.(3) } { 1 }, dt, if(a.(5) > 0) { a.(5) } { 1 })
		}
		{ sel == \setActive } { this.prSet(\x, a.(0), \active, 1) }
		{ sel == \setInactive } { this.prSet(\x, a.(0), \active, 0) }
		{ sel == \setBreak } { this.linkLife(a.(0), breakLength: a.(1), breakForce: a.(2)) }
		{ sel == \setSpeedLimit } { this.speedLimit(a.(0), a.(1)) }
		{ sel == \setOverdamp } { this.overdamp(a.(0), a.(1)) }
		{ sel == \massMin } { this.massBounds(a.(0), args.drop(1)) }
		{ sel == \massMax } { this.massBounds(a.(0), nil, args.drop(1)) }
		{ sel == \gravity } { gravity = dim.collect { |k| a.(k) } }
		{ ^false };
		^true
	}
}
