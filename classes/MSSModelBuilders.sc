// MSSModel builders and composition: the usual topologies (string, ring, membrane,
// lattice, random, all-to-all, collections, shape morphing) as plain sclang over the
// same model, plus merge / connect / select and per-element value distributions.
//
// Conventions (documented in MSSModel.schelp, "Builders"):
// - every builder returns the model (for chaining); what it made is the Event
//   model.structures.last (kind, dim, masses, mobile, links, flexLinks, size, borders,
//   mass, k, d, kFlex, group, ...);
// - wherever a builder takes a value (mass, k, d, l0, ...) it also takes a parameter
//   reference (\name or (\name -> factor)), an Array (element i takes value.wrapAt(i))
//   or a Function { |i, pos, n, coords| ... } (a distribution: see *linear, *random);
// - positions: 1D models keep every mass at 0 (a structure is a graph, links rest at
//   length 0); 2D/3D strings lie along X with spacing 1, membranes on the XY plane,
//   lattices on the XYZ grid.

+ MSSModel {

	// ---- distributions ----

	// A linear ramp from `from` (first element) to `to` (last element).
	*linear { |from = 0, to = 1|
		^{ |i, pos, n| from + ((to - from) * i / max(n - 1, 1)) }
	}

	// Uniform (warp \lin) or exponential (warp \exp) random values in [lo, hi]. With a
	// seed, element i's value depends only on (seed, i); with seed nil it draws from the
	// current random stream (the builder's seed, inside a builder).
	*random { |lo = 0, hi = 1, seed, warp = \lin|
		^{ |i|
			var draw = { if(warp == \exp) { exprand(lo.asFloat, hi.asFloat) } { rrand(lo.asFloat, hi.asFloat) } };
			if(seed.isNil) { draw.value } { this.seeded((seed * 100003) + i, draw) }
		}
	}

	// Runs func with the thread's random generator seeded, then restores the generator.
	*seeded { |seed, func|
		var saved = thisThread.randData;
		if(seed.isNil) { ^func.value };
		thisThread.randSeed = seed.asInteger.hash; // hashed: neighbouring seeds give unrelated streams
		^protect(func, { thisThread.randData = saved })
	}

	// The value of a builder argument for element i (of n) at pos: a Function is called
	// with (i, pos, n, coords), an Array gives its i-th item (wrapping), anything else
	// (a number, \param, (\param -> factor)) is the value itself.
	*valueAt { |value, i = 0, pos = 0, n = 1, coords|
		if(value.isNumber) { ^value }; // the common case first
		^case
		{ value.isKindOf(Function) } { value.value(i, pos, n, coords) }
		{ value.isKindOf(SequenceableCollection) and: { value.isString.not } } { value.wrapAt(i) }
		{ value }
	}

	// The points of a shape, for morph: \circle (radius size, on XY), \line (from -size
	// to size along X), \point (the centre, one point). 1D: \circle gives size * sin,
	// \line a ramp, \point 0. Returns n points (1 for \point), each a number (1D) or an
	// Array of dim coordinates, offset by center.
	*shape { |kind = \circle, n = 16, dim = 2, size = 1, center|
		var points = switch(kind,
			\circle, { n.collect { |i| var a = 2pi * i / n; [size * cos(a), size * sin(a)] } },
			\line, { n.collect { |i| [size * ((2 * i / max(n - 1, 1)) - 1), 0] } },
			\point, { [[0, 0]] },
			{ Error("MSSModel.shape: kind must be \\circle, \\line or \\point, not %".format(kind)).throw });
		center = center ?? { 0 ! dim };
		^points.collect { |p|
			if(dim == 1) {
				(if(kind == \circle) { p[1] } { p[0] }) + center.asArray[0]
			} {
				(p ++ (0 ! dim)).keep(dim) + (center.asArray ++ (0 ! dim)).keep(dim)
			}
		}
	}

	// ---- builders ----

	// A string (chain) of n mobile masses with neighbour links. borders: one Symbol for
	// both ends or [first, last], each \fixed (a fixed mass linked like a neighbour),
	// \open (nothing), \damped (a damper dBorder to a fixed point; default sqrt(k * mass),
	// the string's impedance: no reflection) or \looped (both ends: last linked to
	// first). kFlex/dFlex: second-neighbour (flexural) links; kCentre/dCentre: a link from
	// every mobile mass to a fixed point at its rest position. l0: rest length of the
	// neighbour links (nil: at rest; 2D/3D: less than the spacing 1 puts it under tension).
	string { |n = 16, mass = 1, k = 0.1, d = 0.001, borders = \fixed, kFlex = 0, dFlex = 0,
		kCentre = 0, dCentre = 0, l0, dBorder, dEnv = 0, origin, group = \string|
		var o = this.prOrigin(origin);
		^this.prGrid(\string, [n], mass, k, d, borders, kFlex, dFlex, kCentre, dCentre, l0, dBorder, dEnv,
			group, \square, { |c| this.prPlace(o, [c[0]]) })
	}

	// A ring: a string looped on itself; 2D/3D: on a circle (XY plane) of circumference n.
	ring { |n = 16, mass = 1, k = 0.1, d = 0.001, kFlex = 0, dFlex = 0, kCentre = 0, dCentre = 0,
		l0, dEnv = 0, origin, group = \ring|
		var o = this.prOrigin(origin), r = n / 2pi;
		^this.prGrid(\ring, [n], mass, k, d, \looped, kFlex, dFlex, kCentre, dCentre, l0, nil, dEnv,
			group, \square, { |c| this.prPlace(o, [r * cos(2pi * c[0] / n), r * sin(2pi * c[0] / n)]) })
	}

	// A w x h membrane (net). borders: a Symbol (every edge), [xBorders, yBorders] or
	// [left, right, bottom, top] (x = 0, x = w - 1, y = 0, y = h - 1). layout: \square
	// (4 neighbours), \triangle (plus the diagonal (x, y)-(x + 1, y + 1): 6 neighbours;
	// 2D/3D rows sheared by half a spacing, every link of length 1) or \hex (honeycomb:
	// 3 neighbours, a vertical link only where x + y is even; brick-wall layout).
	// 1D: the pmpd~ membrane, a graph of 1D masses all at 0. 2D/3D: on the XY plane.
	membrane { |w = 8, h = 8, mass = 1, k = 0.1, d = 0.001, borders = \fixed, layout = \square,
		kFlex = 0, dFlex = 0, kCentre = 0, dCentre = 0, l0, dBorder, dEnv = 0, origin, group = \membrane|
		var o = this.prOrigin(origin), c3 = 3.sqrt / 2;
		if(#[\square, \triangle, \hex].includes(layout).not) {
			Error("MSSModel.membrane: layout must be \\square, \\triangle or \\hex, not %".format(layout)).throw
		};
		^this.prGrid(\membrane, [w, h], mass, k, d, borders, kFlex, dFlex, kCentre, dCentre, l0, dBorder, dEnv,
			group, layout, { |c|
				if(layout == \triangle) { this.prPlace(o, [c[0] - (0.5 * c[1]), c3 * c[1]]) } { this.prPlace(o, c) }
			})
	}

	// A w x h x d cubic lattice (6 neighbours). borders: a Symbol, one per axis
	// [x, y, z], or one per face [x0, x1, y0, y1, z0, z1]. 3D: on the XYZ grid;
	// 1D: a graph of masses at 0; 2D: not available (use membrane).
	lattice { |w = 4, h = 4, depth = 4, mass = 1, k = 0.1, d = 0.001, borders = \fixed,
		kFlex = 0, dFlex = 0, kCentre = 0, dCentre = 0, l0, dBorder, dEnv = 0, origin, group = \lattice|
		var o = this.prOrigin(origin);
		if(dim == 2) { Error("MSSModel.lattice: a 3D lattice needs a 1D or 3D model (2D: use membrane)").throw };
		^this.prGrid(\lattice, [w, h, depth], mass, k, d, borders, kFlex, dFlex, kCentre, dCentre, l0, dBorder, dEnv,
			group, \square, { |c| this.prPlace(o, c) })
	}

	// n masses at random positions in [0, extent] per axis (1D: extent 0 by default,
	// all at 0), linked by distance (connect \distance: pairs closer than amount, default
	// 1.5 mean spacings) or probability (connect \probability: each pair with probability
	// amount, default 3 / n). The first numFixed masses are fixed. seed makes it
	// reproducible: positions, links and any random distribution without its own seed.
	random { |n = 32, mass = 1, k = 0.05, d = 0.001, connect, amount, l0, numFixed = 0, extent,
		kCentre = 0, dCentre = 0, dEnv = 0, seed = 0, group = \random|
		var g = group.asSymbol, all = List.new, mobile = List.new, fixed = List.new, ls = List.new;
		var centres, centreLinks = List.new, spacing;
		connect = connect ?? { if(dim == 1) { \probability } { \distance } };
		if(#[\distance, \probability].includes(connect).not) {
			Error("MSSModel.random: connect must be \\distance or \\probability, not %".format(connect)).throw
		};
		extent = extent ?? { if(dim == 1) { 0 } { n ** (1 / dim) } };
		spacing = if(dim == 1) { extent / max(n, 1) } { extent / (n ** (1 / dim)) };
		amount = amount ?? { if(connect == \distance) { 1.5 * spacing } { 3 / max(n - 1, 1) } };
		MSSModel.seeded(seed) {
			n.do { |i|
				var pos = { extent.asFloat.rand } ! dim;
				var isFixed = i < numFixed;
				var m = this.addMass(if(isFixed) { 0 } { MSSModel.valueAt(mass, i, pos, n) },
					if(dim == 1) { pos[0] } { pos }, if(dim == 1) { 0 } { MSSModel.valueAt(dEnv, i, pos, n) },
					group: if(isFixed) { (g ++ "Fixed").asSymbol } { g });
				all.add(m);
				if(isFixed) { fixed.add(m) } { mobile.add(m) };
			};
			all.do { |a, i|
				all.do { |b, j|
					var near;
					if(j > i and: { (i >= numFixed) or: { j >= numFixed } }) {
						near = if(connect == \distance) {
							(masses[a][\x] - masses[b][\x]).squared.sum.sqrt <= amount
						} { amount.coin };
						if(near) { ls.add(this.prLink(a, b, k, d, l0, ls.size, nil, g)) }
					}
				}
			};
			ls = ls.asArray;
			ls.do { |li, i| this.prResolveLink(li, k, d, l0, i, ls.size) };
			centres = this.prCentres(mobile, kCentre, dCentre, g, centreLinks);
		};
		structures.add((kind: \random, dim: dim, masses: all.asArray ++ centres, mobile: mobile.asArray,
			links: ls, flexLinks: [], centreLinks: centreLinks.asArray, fixed: fixed.asArray ++ centres,
			size: n, borders: nil, mass: mass, k: k, d: d, kFlex: 0, kCentre: kCentre, dCentre: dCentre, l0: l0,
			connect: connect, amount: amount, extent: extent, seed: seed, group: g));
		^this
	}

	// Links every pair of a set of masses: masses is an Integer n (n new masses of
	// `mass` at random positions within extent of the origin, from seed), an Array of
	// indices, a group name, a structure Event (its mobile masses) or nil (every mass).
	// nl: NLlinks (addNLLink with pow, l0 (default 0), lMin, lMax) instead of links.
	allToAll { |masses, k = 0.01, d = 0, l0, nl = false, pow = 1, lMin = -1e6, lMax = 1e6,
		mass = 1, extent = 1, dEnv = 0, seed = 0, group = \allToAll|
		var g = group.asSymbol, set, made = List.new, ls = List.new, count;
		MSSModel.seeded(seed) {
			set = if(masses.isInteger) {
				masses.do { |i|
					var pos = { extent.asFloat.rand2 } ! dim;
					made.add(this.addMass(MSSModel.valueAt(mass, i, pos, masses), if(dim == 1) { pos[0] } { pos },
						if(dim == 1) { 0 } { MSSModel.valueAt(dEnv, i, pos, masses) }, group: g))
				};
				made.asArray
			} { this.prIndices(masses, \masses) };
			count = (set.size * (set.size - 1) / 2).asInteger;
			set.do { |a, i|
				set.do { |b, j|
					var c = ls.size, mid = this.prMid(a, b);
					if(j > i) {
						ls.add(if(nl) {
							this.addNLLink(a, b, MSSModel.valueAt(k, c, mid, count), MSSModel.valueAt(d, c, mid, count),
								MSSModel.valueAt(pow, c, mid, count), MSSModel.valueAt(l0 ? 0, c, mid, count),
								MSSModel.valueAt(lMin, c, mid, count), MSSModel.valueAt(lMax, c, mid, count), group: g)
						} {
							this.addLink(a, b, MSSModel.valueAt(k, c, mid, count), MSSModel.valueAt(d, c, mid, count),
								MSSModel.valueAt(l0, c, mid, count), group: g)
						})
					}
				}
			};
		};
		structures.add((kind: \allToAll, dim: dim, masses: set.asArray,
			mobile: set.select { |i| this.masses[i][\m] > 0 }.asArray,
			links: if(nl) { [] } { ls.asArray }, nlLinks: if(nl) { ls.asArray } { [] }, flexLinks: [],
			size: set.size, borders: nil, mass: mass, k: k, d: d, kFlex: 0, l0: l0, nl: nl, pow: pow,
			lMin: lMin, lMax: lMax, group: g));
		^this
	}

	// count independent structures. builder: a Function { |model, i| ... } that builds
	// part i, or a builder name (\string, \ring, \membrane, ...) called with args, an
	// Event of its arguments where a Function value is evaluated per part as
	// func.(i, count) (so parts can differ; it may return a distribution). Parts built by
	// name get the group (group ++ i) unless args give one; every element of every part
	// also goes into group.
	collection { |count = 8, builder = \string, args, group = \collection, seed = 0|
		var g = group.asSymbol, before = structures.size, parts, counts;
		counts = [masses.size, links.size, nlLinks.size];
		MSSModel.seeded(seed) {
			count.do { |i|
				var env;
				if(builder.isKindOf(Function)) { builder.value(this, i) } {
					env = ();
					(args ? ()).keysValuesDo { |key, v| env[key] = if(v.isKindOf(Function)) { v.value(i, count) } { v } };
					if(env[\group].isNil) { env[\group] = (g ++ i).asSymbol };
					if(this.respondsTo(builder.asSymbol).not) {
						Error("MSSModel.collection: no builder named '%'".format(builder)).throw
					};
					this.performWithEnvir(builder.asSymbol, env)
				}
			}
		};
		parts = structures.copyToEnd(before).asArray;
		Array.series(masses.size - counts[0], counts[0]).do { |i| this.prAddToGroup(g, \masses, i) };
		Array.series(links.size - counts[1], counts[1]).do { |i| this.prAddToGroup(g, \links, i) };
		Array.series(nlLinks.size - counts[2], counts[2]).do { |i| this.prAddToGroup(g, \nlLinks, i) };
		structures = structures.keep(before);
		structures.add((kind: \collection, dim: dim, parts: parts,
			masses: Array.series(masses.size - counts[0], counts[0]), mobile: parts.collect { |p| p[\mobile] }.flatten,
			links: parts.collect { |p| p[\links] }.flatten, flexLinks: parts.collect { |p| p[\flexLinks] ? [] }.flatten,
			size: count, borders: nil, builder: builder, args: args, group: g));
		^this
	}

	// Shape morphing: n free masses, each linked (zero rest length, so the spring pulls it
	// onto the point) to one point of every shape; shape s's links form group
	// (group ++ s) and reference the parameter (group ++ s) (\morph0, \morph1, ...), whose
	// default is k * weights[s]: the stiffness of each shape, a UGen input, blends the
	// shapes. shapes: an Array of shapes, each a Symbol (\circle, \line, \point: see
	// *shape, scaled by size) or an Array of points (point i for mass i, wrapping).
	// The free masses start at the weighted mean of the shapes (the equilibrium).
	morph { |n = 16, shapes, mass = 1, k = 0.01, d = 0.001, weights, size = 1, dEnv = 0, group = \morph|
		var g = group.asSymbol, free = List.new, points, fixedPts = List.new, shapeLinks, names, w, all;
		shapes = shapes ? [\circle, \line];
		points = shapes.collect { |s| if(s.isKindOf(Symbol)) { MSSModel.shape(s, n, dim, size) } { s.asArray } };
		w = shapes.collect { |s, i| (weights ? [1]).asArray[i] ? 0 };
		names = shapes.collect { |s, i| (g ++ i).asSymbol };
		names.do { |name, i| this.param(name, MSSModel.valueAt(k, i, 0, shapes.size) * w[i]) };
		n.do { |i|
			var sum = w.sum, pos;
			pos = if(sum == 0) { points[0].wrapAt(i) } {
				points.collect { |p, s| p.wrapAt(i) * w[s] }.sum / sum
			};
			free.add(this.addMass(MSSModel.valueAt(mass, i, pos, n), pos,
				if(dim == 1) { 0 } { MSSModel.valueAt(dEnv, i, pos, n) }, group: g));
		};
		shapeLinks = points.collect { |pts, s|
			var fixedHere = pts.collect { |p| this.addMass(0, p, group: (g ++ "Points").asSymbol) };
			fixedPts.addAll(fixedHere);
			free.collect { |m, i|
				this.addLink(m, fixedHere.wrapAt(i), names[s], MSSModel.valueAt(d, i, this.masses[m][\x], n), 0,
					group: names[s])
			}
		};
		all = free.asArray ++ fixedPts.asArray;
		structures.add((kind: \morph, dim: dim, masses: all, mobile: free.asArray, fixed: fixedPts.asArray,
			links: shapeLinks.flatten, shapeLinks: shapeLinks, flexLinks: [], shapes: points, params: names,
			weights: w, size: n, borders: nil, mass: mass, k: k, d: d, kFlex: 0, group: g));
		^this
	}

	// ---- composition ----

	// Appends another model of the same dim: its masses (translated by offset, if
	// given), links, NLlinks, bindings, parameters (one of the same name is shared; this
	// model's default wins), groups (same names merge) and structures, with every index
	// shifted by this model's counts before the merge. Returns this model.
	merge { |other, offset|
		var off = (masses: masses.size, links: links.size, nlLinks: nlLinks.size);
		var shift, pMap, fieldKind = { |field|
			if(#[\mass, \dEnv, \dEnvOffset].includes(field)) { \masses } {
				if(#[\k, \d, \l0].includes(field)) { \links } { \nlLinks } }
		};
		if(other.isKindOf(MSSModel).not) { Error("MSSModel.merge: % is not an MSSModel".format(other)).throw };
		if(other.dim != dim) { Error("MSSModel.merge: a %D model cannot merge a %D one".format(dim, other.dim)).throw };
		if(other === this) { other = other.deepCopy };
		shift = if(offset.notNil) { this.prVector(offset, "merge: offset") } { 0 ! dim };
		other.masses.do { |m| var c = m.deepCopy; c[\x] = c[\x] + shift; masses.add(c) };
		other.links.do { |l| var c = l.copy; c[\m1] = c[\m1] + off[\masses]; c[\m2] = c[\m2] + off[\masses]; links.add(c) };
		other.nlLinks.do { |l| var c = l.copy; c[\m1] = c[\m1] + off[\masses]; c[\m2] = c[\m2] + off[\masses]; nlLinks.add(c) };
		other.inBindings.do { |b| var c = b.copy; c[\mass] = c[\mass] + off[\masses]; inBindings.add(c) };
		other.outBindings.do { |b| var c = b.copy; c[\mass] = c[\mass] + off[\masses]; outBindings.add(c) };
		pMap = other.params.collect { |p| this.paramIndex(p[0]) ?? { this.param(p[0], p[1]) } };
		other.paramBindings.do { |b|
			var c = b.copy;
			c[\param] = pMap[b[\param]];
			c[\index] = b[\index] + off[fieldKind.(b[\field])];
			paramBindings.add(c)
		};
		other.groups.keysValuesDo { |name, e|
			e.keysValuesDo { |kind, list| list.do { |i| this.prAddToGroup(name, kind, i + off[kind]) } }
		};
		other.structures.do { |s| structures.add(this.prShiftStructure(s, off)) };
		if(other.numInlets.notNil) { numInlets = max(numInlets ? 0, other.numInlets) };
		if(other.numOutlets.notNil) { numOutlets = max(numOutlets ? 0, other.numOutlets) };
		^this
	}

	// Links masses of set a to masses of set b (indices, a group name, a structure Event
	// (its mobile masses), or a Function predicate, as in select). mode: \pairs (a[i] to
	// b[i], the shorter set wrapping), \all (every a to every b), \nearest (each a to the
	// nearest b). k, d, l0: values or distributions over the new links. Records a
	// structure of kind \connect. Returns this model.
	connect { |a, b, k = 0.1, d = 0, l0, mode = \pairs, group = \connect|
		var g = group.asSymbol, pairs, ls;
		a = this.prIndices(a, \masses); b = this.prIndices(b, \masses);
		if(a.isEmpty or: { b.isEmpty }) { Error("MSSModel.connect: a set of masses is empty").throw };
		pairs = switch(mode,
			\pairs, { max(a.size, b.size).collect { |i| [a.wrapAt(i), b.wrapAt(i)] } },
			\all, { a.collect { |x| b.collect { |y| [x, y] } }.flatten(1) },
			\nearest, { a.collect { |x| [x, b.minItem { |y| (masses[x][\x] - masses[y][\x]).squared.sum }] } },
			{ Error("MSSModel.connect: mode must be \\pairs, \\all or \\nearest, not %".format(mode)).throw });
		pairs = pairs.reject { |p| p[0] == p[1] };
		ls = pairs.collect { |p, i|
			var mid = this.prMid(p[0], p[1]);
			this.addLink(p[0], p[1], MSSModel.valueAt(k, i, mid, pairs.size), MSSModel.valueAt(d, i, mid, pairs.size),
				MSSModel.valueAt(l0, i, mid, pairs.size), group: g)
		};
		structures.add((kind: \connect, dim: dim, masses: (a ++ b).asSet.asArray.sort, mobile: [], links: ls,
			flexLinks: [], size: ls.size, mode: mode, k: k, d: d, l0: l0, group: g));
		^this
	}

	// Indices of elements of kind \masses, \links or \nlLinks: what is a group name, an
	// Array of group names (their union) or of indices, a structure Event (its mobile
	// masses, or its links / nlLinks), nil (every element) or a Function
	// { |element, index| Boolean } (element: the Event of mass or link fields, e.g. \m,
	// \x, \m1, \m2, \k). Sorted, without repeats.
	select { |what, kind = \masses|
		var list = switch(kind, \masses, { masses }, \links, { links }, \nlLinks, { nlLinks },
			{ Error("MSSModel.select: kind must be \\masses, \\links or \\nlLinks, not %".format(kind)).throw });
		var result = case
		{ what.isNil } { Array.series(list.size) }
		{ what.isKindOf(Function) } { list.selectIndices { |e, i| what.value(e, i) } }
		{ what.isKindOf(Symbol) or: { what.isString } } { this.group(what, kind) }
		{ what.isKindOf(Event) } { what[if(kind == \masses) { \mobile } { kind }] ? [] }
		{ what.isNumber } { [what] }
		{ what.asArray.collect { |x| if(x.isNumber) { [x] } { this.group(x, kind) } }.flatten };
		^result.asArray.collect(_.asInteger).asSet.asArray.sort
	}

	// Adds elements (indices, or anything select takes) to group name.
	addToGroup { |name, what, kind = \masses|
		this.select(what, kind).do { |i| this.prAddToGroup(name, kind, i) };
		^this
	}

	// Sets field key of many elements (anything select takes; kind \mass, \link or \nl)
	// to a value or distribution over them (i: the position in the selection, pos: the
	// mass's position or the link's midpoint). Returns this model.
	setAll { |kind, what, key, value|
		var sel = this.select(what, (mass: \masses, link: \links, nl: \nlLinks)[kind] ?? {
			Error("MSSModel.setAll: kind must be \\mass, \\link or \\nl, not %".format(kind)).throw });
		sel.do { |idx, i|
			var pos = if(kind == \mass) { masses[idx][\x] } {
				var l = if(kind == \link) { links[idx] } { nlLinks[idx] };
				this.prMid(l[\m1], l[\m2])
			};
			this.set(kind, idx, key, MSSModel.valueAt(value, i, this.prPosArg(pos), sel.size))
		};
		^this
	}

	// ---- private ----

	prOrigin { |origin| ^if(origin.isNil) { 0 ! dim } { this.prVector(origin, "builder: origin") } }

	// A grid coordinate list (any length) placed in this model's space: 1D: 0 (graphs).
	prPlace { |origin, coords|
		var out, i = 0;
		if(dim == 1) { ^0 };
		coords = coords.asArray; out = Array.newClear(dim);
		while { i < dim } { out[i] = (coords[i] ? 0) + origin[i]; i = i + 1 };
		^out
	}

	prPosArg { |x| ^if(dim == 1) { x[0] } { x } }

	prMid { |a, b|
		var x = masses[a][\x], y = masses[b][\x], mid, i = 0;
		if(dim == 1) { ^(x[0] + y[0]) / 2 };
		mid = Array.newClear(dim);
		while { i < dim } { mid[i] = (x[i] + y[i]) / 2; i = i + 1 };
		^mid
	}

	prIndices { |what, kind| ^this.select(what, kind) }

	// A link created with placeholder values, resolved later by prResolveLink (so
	// distributions see the final count).
	prLink { |a, b, k, d, l0, i, n, group|
		^this.addLink(a, b, 0, 0, nil, group: group)
	}

	prResolveLink { |index, k, d, l0, i, n|
		var l = links[index], mid = this.prMid(l[\m1], l[\m2]), v;
		this.prSet(\link, index, \k, MSSModel.valueAt(k, i, mid, n));
		this.prSet(\link, index, \d, MSSModel.valueAt(d, i, mid, n));
		v = MSSModel.valueAt(l0, i, mid, n);
		if(v.notNil) { this.prSet(\link, index, \l0, v) };
	}

	// Centre links: every mobile mass to a fixed point at its position (1D: one shared
	// fixed mass at 0). Returns the fixed points.
	prCentres { |mobile, kCentre, dCentre, group, centreLinks|
		var gc = (group ++ "Centre").asSymbol, points = List.new, shared;
		if(kCentre == 0 and: { dCentre == 0 }) { ^[] };
		mobile.do { |m, i|
			var p = if(dim == 1) {
				shared = shared ?? { points.add(this.addMass(0, 0, group: gc)).last }
			} { points.add(this.addMass(0, masses[m][\x], group: gc)).last };
			centreLinks.add(this.addLink(m, p, MSSModel.valueAt(kCentre, i, this.prPosArg(masses[m][\x]), mobile.size),
				MSSModel.valueAt(dCentre, i, this.prPosArg(masses[m][\x]), mobile.size), 0, group: gc))
		};
		^points.asArray
	}

	prBorders { |borders, axes, what|
		var faces, allowed = #[\fixed, \open, \damped, \looped];
		borders = borders ? \fixed;
		faces = case
		{ borders.isKindOf(Symbol) } { borders ! (2 * axes) }
		{ borders.size == (2 * axes) } { borders.asArray }
		{ borders.size == axes } { borders.collect { |b| if(b.isKindOf(Symbol)) { [b, b] } { b.asArray } }.flatten }
		{ Error("%: borders must be a Symbol, % (one per axis) or % (one per end) values, not %".format(
			what, axes, 2 * axes, borders)).throw };
		faces.do { |f|
			if(allowed.includes(f).not) { Error("%: a border must be one of %, not %".format(what, allowed, f)).throw }
		};
		axes.do { |a|
			if((faces[2 * a] == \looped) != (faces[(2 * a) + 1] == \looped)) {
				Error("%: \\looped joins both ends of an axis: give it to both (axis %: %)".format(
					what, a, faces[[2 * a, (2 * a) + 1]])).throw
			}
		};
		^faces
	}

	// The regular-grid builder behind string, ring, membrane and lattice. The grid (plus a
	// layer of fixed border masses on each fixed face) is held in flat Arrays indexed in
	// raster order (x fastest), so that every lookup is an index (linear in the size).
	prGrid { |kind, size, mass, k, d, borders, kFlex, dFlex, kCentre, dCentre, l0, dBorder, dEnv,
		group, layout, positionOf|
		var axes = size.size, faces, looped, all = List.new, mobile = List.new;
		var fixed = List.new, ls = List.new, flex = List.new, borderLinks = List.new, centreLinks = List.new;
		var g = group.asSymbol, gFlex = (group ++ "Flex").asSymbol, gBorder = (group ++ "Border").asSymbol;
		var count = size.product, hasLink, link, dirs, first, centres;
		var lo, ext, strides, total, lookup, coordsOf, inside, c, c2 = Array.newClear(axes);
		var what = "MSSModel.%".format(kind);
		size.do { |s| if(s.isInteger.not or: { s < 1 }) { Error("%: sizes must be Integers >= 1, not %".format(what, size)).throw } };
		faces = this.prBorders(borders, axes, what);
		looped = axes.collect { |a| faces[2 * a] == \looped };
		axes.do { |a| if(looped[a] and: { size[a] < 3 }) { Error("%: a looped axis needs at least 3 masses".format(what)).throw } };
		// hex layout: along y, only where x + y (of the lower end) is even
		hasLink = { |c, dir| (layout != \hex) or: { dir[1] == 0 } or: { (c[0] + c[1]).even } };
		// the grid's extent per axis: from lo (-1 on a fixed first face) over ext points
		lo = axes.collect { |a| if(faces[2 * a] == \fixed) { -1 } { 0 } };
		ext = axes.collect { |a| size[a] - lo[a] + (if(faces[(2 * a) + 1] == \fixed) { 1 } { 0 }) };
		strides = axes.collect { |a| ext.keep(a).product };
		total = ext.product;
		lookup = Array.newClear(total); coordsOf = Array.newClear(total); inside = Array.newClear(total);
		// masses: the grid plus fixed border masses, raster order
		c = lo.copy;
		total.do { |idx|
			var out = 0, m, i, pos, inward, a = 0;
			while { a < axes } { if(c[a] < 0 or: { c[a] >= size[a] }) { out = out + 1 }; a = a + 1 };
			coordsOf[idx] = c.copy; inside[idx] = out == 0;
			case
			{ out == 0 } {
				i = mobile.size; pos = positionOf.(coordsOf[idx]);
				m = this.addMass(MSSModel.valueAt(mass, i, pos, count, coordsOf[idx]), pos,
					if(dim == 1) { 0 } { MSSModel.valueAt(dEnv, i, pos, count, coordsOf[idx]) }, group: g);
				mobile.add(m); lookup[idx] = m; all.add(m);
			}
			{ out == 1 } {
				// a fixed border mass: only where it gets a link
				inward = c.collect { |x, a| x.clip(0, size[a] - 1) };
				if(hasLink.(c.collect { |x, a| min(x, inward[a]) }, (c - inward).abs)) {
					m = this.addMass(0, positionOf.(coordsOf[idx]), group: gBorder);
					fixed.add(m); lookup[idx] = m; all.add(m);
				}
			};
			// next point: x fastest
			a = 0;
			while { a < axes and: { c[a] = c[a] + 1; c[a] >= (lo[a] + ext[a]) } } { c[a] = lo[a]; a = a + 1 };
		};
		// the link from the point at idx along dir, if both ends have masses (looped axes wrap)
		link = { |idx, dir, list|
			var cc = coordsOf[idx], idx2 = 0, a = 0, valid = true, same = true, other;
			while { valid and: { a < axes } } {
				c2[a] = cc[a] + dir[a];
				if(looped[a] and: { dir[a] != 0 } and: { c2[a] >= size[a] } and: { cc[a] < size[a] }) { c2[a] = c2[a] - size[a] };
				if(c2[a] < lo[a] or: { c2[a] >= (lo[a] + ext[a]) }) { valid = false } {
					if(c2[a] != cc[a]) { same = false };
					idx2 = idx2 + ((c2[a] - lo[a]) * strides[a])
				};
				a = a + 1
			};
			if(valid and: { same.not }) {
				other = lookup[idx2];
				if(other.notNil and: { inside[idx] or: { inside[idx2] } } and: { hasLink.(cc, dir) }) {
					list.add([lookup[idx], other, cc])
				}
			}
		};
		dirs = axes.collect { |a| Array.fill(axes, { |b| if(a == b) { 1 } { 0 } }) };
		if(layout == \triangle) { dirs = dirs.add([1, 1]) };
		total.do { |idx| if(lookup[idx].notNil) { dirs.do { |dir| link.(idx, dir, ls) } } };
		ls = this.prMakeLinks(ls, k, d, l0, g);
		if(kFlex != 0 or: { dFlex != 0 }) {
			total.do { |idx|
				if(lookup[idx].notNil) {
					axes.do { |a|
						if(looped[a].not or: { size[a] >= 5 }) { link.(idx, dirs[a] * 2, flex) }
					}
				}
			};
			flex = this.prMakeLinks(flex, kFlex, dFlex, if(l0.isNumber) { 2 * l0 }, gFlex);
		} { flex = [] };
		// damped borders: a damper from each mobile mass of the face to a fixed point beyond it
		axes.do { |a|
			[0, 1].do { |side|
				if(faces[(2 * a) + side] == \damped) {
					first = borderLinks.size;
					total.do { |idx|
						var p, beyond, cc = coordsOf[idx];
						if(inside[idx] and: { cc[a] == (if(side == 0) { 0 } { size[a] - 1 }) }) {
							beyond = cc.copy; beyond[a] = if(side == 0) { -1 } { size[a] };
							p = this.addMass(0, positionOf.(beyond), group: gBorder);
							fixed.add(p); all.add(p);
							borderLinks.add([lookup[idx], p, cc]);
						}
					}
				}
			}
		};
		dBorder = dBorder ?? {
			var p0 = this.prPosArg(0 ! dim);
			var kv = MSSModel.valueAt(k, 0, p0, 1, 0 ! axes), mv = MSSModel.valueAt(mass, 0, p0, 1, 0 ! axes);
			if(kv.isNumber.not) { kv = 0.1 };
			if(mv.isNumber.not) { mv = 1 };
			(kv * mv).abs.sqrt
		};
		borderLinks = borderLinks.collect { |e, i|
			this.addLink(e[0], e[1], 0, MSSModel.valueAt(dBorder, i, this.prMid(e[0], e[1]), borderLinks.size, e[2]),
				group: gBorder)
		};
		centres = this.prCentres(mobile, kCentre, dCentre, g, centreLinks);
		structures.add((kind: kind, dim: dim, masses: all.asArray ++ centres, mobile: mobile.asArray,
			fixed: fixed.asArray ++ centres, links: ls, flexLinks: flex, borderLinks: borderLinks.asArray,
			centreLinks: centreLinks.asArray, size: if(axes == 1) { size[0] } { size }, borders: faces,
			layout: layout, mass: mass, k: k, d: d, kFlex: kFlex, dFlex: dFlex, kCentre: kCentre,
			dCentre: dCentre, dBorder: dBorder, l0: l0, dEnv: dEnv, group: g));
		^this
	}

	// Creates links from [m1, m2, coords] entries with values or distributions.
	prMakeLinks { |entries, k, d, l0, group|
		var n = entries.size, constant = k.isFunction.not and: { d.isFunction.not } and: { l0.isFunction.not };
		^entries.collect { |e, i|
			// the midpoint only for a distribution (Functions take it)
			var mid = if(constant) { 0 } { this.prMid(e[0], e[1]) };
			this.addLink(e[0], e[1], MSSModel.valueAt(k, i, mid, n, e[2]), MSSModel.valueAt(d, i, mid, n, e[2]),
				MSSModel.valueAt(l0, i, mid, n, e[2]), group: group)
		}.asArray
	}

	prShiftStructure { |s, off|
		var c = s.copy;
		#[\masses, \mobile, \fixed].do { |key| if(c[key].notNil) { c[key] = c[key] + off[\masses] } };
		#[\links, \flexLinks, \borderLinks, \centreLinks, \shapeLinks].do { |key|
			if(c[key].notNil) { c[key] = c[key] + off[\links] }
		};
		if(c[\nlLinks].notNil) { c[\nlLinks] = c[\nlLinks] + off[\nlLinks] };
		if(c[\parts].notNil) { c[\parts] = c[\parts].collect { |p| this.prShiftStructure(p, off) } };
		^c
	}
}
