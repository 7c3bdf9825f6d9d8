// MSSModel builders (classes/MSSModelBuilders.sc): structure, borders, metadata,
// composition, distributions, validation, and an NRT render of every builder's model.
TestMSSBuilders : UnitTest {

	// every link of the model as a Set of [m1, m2] sorted pairs
	pairs { |m, indices| ^(indices ?? { (0 .. m.links.size - 1) }).collect { |i| [m.links[i][\m1], m.links[i][\m2]].sort } }

	hasLink { |m, a, b| ^m.links.any { |l| [l[\m1], l[\m2]].sort == [a, b].sort } }

	isFixed { |m, i| ^m.masses[i][\m] <= 0 }

	test_string_fixed_ends {
		var m = MSSModel(1).string(8, 1, 0.1, 0.001), s = m.structures.last;
		this.assertEquals(s[\kind], \string, "kind");
		this.assertEquals(m.numMasses, 10, "8 mobile + 2 fixed");
		this.assertEquals(s[\masses].size, 10, "all masses, in structure order");
		this.assertEquals(s[\mobile].size, 8, "mobile");
		this.assert(this.isFixed(m, s[\masses].first) and: { this.isFixed(m, s[\masses].last) }, "fixed ends are fixed masses");
		this.assert(s[\mobile].every { |i| m.masses[i][\m] == 1 }, "mobile masses have M = 1");
		this.assertEquals(s[\links].size, 9, "9 neighbour links");
		this.assert((0 .. 8).every { |i| this.hasLink(m, s[\masses][i], s[\masses][i + 1]) }, "chain order");
		this.assertEquals(s[\borders], [\fixed, \fixed], "borders");
		this.assertEquals(s[\size], 8, "size");
		this.assert(m.links.every { |l| l[\l0] == 0 }, "1D: at rest at 0");
		this.assertEquals(m.group(\string), s[\mobile], "mobile masses in \\string");
		this.assertEquals(m.group(\string, \links), s[\links], "links in \\string");
		this.assertEquals(m.group(\stringBorder), [s[\masses].first, s[\masses].last], "fixed ends in \\stringBorder");
		this.assert([\mass, \k, \d, \kFlex, \group, \dim, \flexLinks].every { |key| s[key].notNil }, "metadata fields");
	}

	test_string_borders_per_end {
		var m = MSSModel(1).string(6, borders: [\open, \damped]), s = m.structures.last, damper;
		this.assertEquals(s[\mobile].size, 6, "no fixed mass at an open end");
		this.assertEquals(s[\links].size, 5, "open/damped: 5 neighbour links");
		this.assertEquals(s[\borderLinks].size, 1, "one damper");
		damper = m.links[s[\borderLinks][0]];
		this.assert([damper[\m1], damper[\m2]].includes(s[\mobile].last), "damper on the last mass");
		this.assert(this.isFixed(m, damper[\m2]), "damper to a fixed point");
		this.assertEquals(damper[\k], 0, "a damper has no spring");
		this.assertFloatEquals(damper[\d], (0.1 * 1).sqrt, "default damping: the impedance sqrt(K M)");
		m = MSSModel(1).string(6, borders: \looped); s = m.structures.last;
		this.assertEquals(m.numMasses, 6, "looped: no extra masses");
		this.assertEquals(s[\links].size, 6, "looped: 6 links");
		this.assert(this.hasLink(m, s[\mobile].last, s[\mobile].first), "looped ends link last to first");
		this.assertException({ MSSModel(1).string(6, borders: [\looped, \fixed]) }, Error, "looped on one end only");
		this.assertException({ MSSModel(1).string(6, borders: \glued) }, Error, "unknown border");
	}

	test_string_flex_and_centre {
		var m = MSSModel(2).string(6, kFlex: 0.02, kCentre: 0.01, l0: 0.8), s = m.structures.last;
		this.assertEquals(s[\flexLinks].size, 6, "second neighbours over 8 chain masses");
		this.assert(s[\flexLinks].every { |i| m.links[i][\k] == 0.02 }, "flex stiffness");
		this.assertFloatEquals(m.links[s[\flexLinks][0]][\l0], 1.6, "flex rest length 2 * l0");
		this.assertEquals(m.group(\stringFlex, \links), s[\flexLinks], "\\stringFlex group");
		this.assertEquals(s[\centreLinks].size, 6, "one centre link per mobile mass");
		this.assert(s[\centreLinks].every { |i| this.isFixed(m, m.links[i][\m2]) and: { m.links[i][\l0] == 0 } },
			"centre links: to a fixed point at the mass, rest length 0");
		this.assertEquals(m.masses[s[\mobile][3]][\x], [3.0, 0.0], "2D: along X, spacing 1");
		this.assertFloatEquals(m.links[s[\links][0]][\l0], 0.8, "tension: l0 0.8");
	}

	test_ring {
		var m = MSSModel(2).ring(12), s = m.structures.last, d;
		this.assertEquals([m.numMasses, m.numLinks], [12, 12], "12 masses, 12 links");
		this.assert(this.hasLink(m, 11, 0), "closed");
		this.assertEquals(s[\borders], [\looped, \looped], "looped");
		d = (m.masses[0][\x] - m.masses[1][\x]).squared.sum.sqrt;
		this.assertFloatEquals(d, 1, "neighbours about 1 apart on the circle", 0.02);
		this.assertEquals(s[\kind], \ring, "kind");
	}

	test_membrane_square_borders {
		var m = MSSModel(1).membrane(4, 3, borders: [\fixed, \open, \looped, \looped]), s = m.structures.last;
		var mob = s[\mobile];
		this.assertEquals(s[\size], [4, 3], "size");
		this.assertEquals(mob.size, 12, "mobile: w * h");
		this.assertEquals(m.numMasses, 15, "plus 3 fixed on the left edge");
		this.assertEquals(s[\links].size, (3 * 3) + 3 + (4 * 3), "x links + left border + looped y links");
		this.assert(this.hasLink(m, mob[0 + (4 * 2)], mob[0]), "y looped: top row to bottom row");
		this.assert(m.masses.every { |e| e[\x] == [0] }, "1D membrane: every mass at 0");
		this.assertEquals(s[\borders], [\fixed, \open, \looped, \looped], "borders per edge");
		m = MSSModel(2).membrane(5, 5, borders: \fixed); s = m.structures.last;
		this.assertEquals(m.numMasses, 25 + 20, "fixed border masses along every edge, no corners");
		this.assertEquals(s[\links].size, (2 * 4 * 5) + 20, "grid + border links");
		this.assertEquals(m.masses[s[\mobile][7]][\x], [2.0, 1.0], "raster order, x fastest");
	}

	test_membrane_triangle_and_hex {
		var m = MSSModel(2).membrane(4, 4, borders: \open, layout: \triangle), s = m.structures.last;
		this.assertEquals(s[\links].size, (2 * 3 * 4) + 9, "square + diagonals");
		this.assert(s[\links].every { |i| (m.currentLength(m.links[i][\m1], m.links[i][\m2]) - 1).abs < 1e-9 },
			"triangle layout: every link of length 1");
		m = MSSModel(2).membrane(4, 4, borders: \open, layout: \hex); s = m.structures.last;
		this.assertEquals(s[\links].size, 12 + 6, "honeycomb: rows + alternate rungs");
		this.assert(s[\mobile].every { |i| m.links.count { |l| l[\m1] == i or: { l[\m2] == i } } <= 3 }, "at most 3 neighbours");
	}

	test_lattice {
		var m = MSSModel(3).lattice(3, 3, 3, borders: \open), s = m.structures.last;
		this.assertEquals([m.numMasses, m.numLinks], [27, 3 * 2 * 9], "27 masses, 54 links");
		this.assertEquals(s[\size], [3, 3, 3], "size");
		m = MSSModel(1).lattice(2, 2, 2, borders: \fixed);
		this.assertEquals(m.numMasses, 8 + 24, "a fixed mass beyond every face mass");
		this.assertException({ MSSModel(2).lattice(2, 2, 2) }, Error, "no 2D lattice");
	}

	test_random_is_reproducible {
		var a = MSSModel(2).random(20, seed: 7), b = MSSModel(2).random(20, seed: 7), c = MSSModel(2).random(20, seed: 8);
		var s = a.structures.last;
		this.assertEquals(a.asFloatArray, b.asFloatArray, "same seed, same model");
		this.assert(a.asFloatArray != c.asFloatArray, "another seed, another model");
		this.assert(s[\links].every { |i| a.currentLength(a.links[i][\m1], a.links[i][\m2]) <= s[\amount] }, "links within the radius");
		this.assert(s[\links].size > 0, "some links");
		a = MSSModel(1).random(10, connect: \probability, amount: 1, numFixed: 2, mass: MSSModel.random(0.5, 2));
		this.assertEquals(a.numLinks, 45 - 1, "probability 1: every pair but the two fixed ones");
		this.assert(this.isFixed(a, 0) and: { this.isFixed(a, 1) }, "numFixed");
		this.assert(a.structures.last[\mobile].every { |i| a.masses[i][\m].inclusivelyBetween(0.5, 2) }, "random masses");
		this.assert(a.random(5, seed: nil).numMasses == 15, "no seed: still builds");
	}

	test_allToAll {
		var m = MSSModel(2).allToAll(6, 0.01, nl: true, pow: 2, l0: 0.5), s = m.structures.last;
		this.assertEquals([m.numMasses, m.numNLLinks, m.numLinks], [6, 15, 0], "6 masses, 15 NLlinks");
		this.assertEquals(s[\nlLinks].size, 15, "nlLinks recorded");
		this.assert(m.nlLinks.every { |l| l[\nlPow] == 2 and: { l[\nlL0] == 0.5 } }, "NL settings");
		m = MSSModel(1).string(4, borders: \open).allToAll(\string, 0.001);
		this.assertEquals(m.numLinks, 3 + 6, "a group: every pair linked");
	}

	test_collection {
		var m = MSSModel(1).collection(5, \string, (n: { |i| i + 2 }, k: { |i| 0.05 * (i + 1) }, borders: \fixed));
		var s = m.structures.last;
		this.assertEquals(s[\kind], \collection, "kind");
		this.assertEquals(s[\parts].size, 5, "5 parts");
		this.assertEquals(s[\parts].collect { |p| p[\size] }, [2, 3, 4, 5, 6], "varied sizes");
		this.assert((s[\parts].collect { |p| m.links[p[\links][0]][\k] } - [0.05, 0.1, 0.15, 0.2, 0.25]).abs.maxItem < 1e-7, "varied k");
		this.assertEquals(m.group(\collection).size, m.numMasses, "every mass in \\collection");
		this.assertEquals(m.group(\collection3), s[\parts][3][\mobile], "part groups");
		this.assert(s[\parts].every { |p| p[\links].every { |i| s[\parts].every { |q| q === p or: { q[\masses].includes(m.links[i][\m1]).not } } } },
			"independent parts");
		m = MSSModel(2).collection(3, { |model, i| model.ring(4 + i, origin: [10 * i, 0]) });
		this.assertEquals(m.structures.last[\parts].collect { |p| p[\size] }, [4, 5, 6], "a builder function");
	}

	test_morph {
		var m = MSSModel(2).morph(8, [\circle, \line, [[0, 3]]], k: 0.02, weights: [1, 0, 0]), s = m.structures.last;
		this.assertEquals(m.paramNames, [\morph0, \morph1, \morph2], "a parameter per shape");
		this.assertEquals(m.paramDefaults, [0.02, 0, 0], "k * weights");
		this.assertEquals(s[\shapeLinks].collect(_.size), [8, 8, 8], "every free mass linked to every shape");
		this.assertEquals(m.group(\morph1, \links), s[\shapeLinks][1], "shape link groups");
		this.assert(s[\shapeLinks][1].every { |i| m.paramBindings.any { |b| b[\index] == i and: { b[\param] == 1 } } },
			"shape 1's links follow \\morph1");
		this.assertEquals(s[\fixed].size, 8 + 8 + 1, "fixed points of each shape");
		this.assert(s[\mobile].every { |i, n| (m.masses[i][\x] - MSSModel.shape(\circle, 8, 2)[n]).abs.sum < 1e-9 },
			"masses start on the weighted shape (the circle)");
		m = MSSModel(1).morph(4, [\line, \point], weights: [1, 1]);
		this.assertFloatEquals(m.masses[0][\x][0], -0.5, "1D: halfway between -1 and 0");
	}

	test_distributions {
		var lin = MSSModel.linear(1, 2), r = MSSModel.random(0, 1, 3), m;
		this.assertEquals((0..4).collect { |i| lin.(i, 0, 5) }, [1, 1.25, 1.5, 1.75, 2], "linear ramp");
		this.assertEquals(r.(4), r.(4), "seeded random: same value for the same index");
		this.assert(r.(4) != r.(5), "different indices differ");
		this.assert(MSSModel.valueAt(\stiff, 3) == \stiff and: { MSSModel.valueAt(\a -> 2, 3) == (\a -> 2) }, "references pass through");
		this.assertEquals(MSSModel.valueAt([1, 2], 3), 2, "arrays wrap");
		m = MSSModel(1).string(4, mass: MSSModel.linear(1, 4), k: { |i| 0.01 * (i + 1) }, borders: \open);
		this.assertEquals(m.structures.last[\mobile].collect { |i| m.masses[i][\m] }, [1, 2, 3, 4], "mass ramp");
		this.assert((m.links.collect { |l| l[\k] } - [0.01, 0.02, 0.03]).abs.maxItem < 1e-7, "a function of the index");
		m = MSSModel(2).membrane(3, 3, mass: { |i, pos| 1 + pos[0] }, borders: \open);
		this.assertEquals(m.masses.collect { |e| e[\m] }, [1, 2, 3, 1, 2, 3, 1, 2, 3], "a function of the position");
		m.param(\stiff, 0.1);
		m.setAll(\link, nil, \k, \stiff -> 0.5);
		this.assertEquals(m.paramBindings.size, m.numLinks, "setAll binds every link to a parameter");
	}

	test_merge_offsets_indices_and_groups {
		var a = MSSModel(1).string(4), b = MSSModel(1), n;
		b.param(\stiff, 0.2);
		b.ring(3, k: \stiff, group: \ring);
		b.outPos(0, 1);
		n = a.numMasses;
		a.merge(b);
		this.assertEquals(a.numMasses, n + 3, "masses appended");
		this.assertEquals(a.group(\ring), [0, 1, 2] + n, "group indices offset");
		this.assertEquals(a.structures.last[\mobile], [0, 1, 2] + n, "structure indices offset");
		this.assertEquals(a.structures.last[\links], [0, 1, 2] + 5, "structure links offset");
		this.assertEquals(a.outBindings.last[\mass], 1 + n, "bindings offset");
		this.assertEquals(a.paramBindings.collect { |x| x[\index] }, [5, 6, 7], "parameter bindings offset");
		this.assertEquals(a.paramNames, [\stiff], "parameters merged by name");
		this.assertException({ a.merge(MSSModel(2)) }, Error, "dimensions must match");
		a = MSSModel(2).string(2, borders: \open).merge(MSSModel(2).string(2, borders: \open), [0, 5]);
		this.assertEquals(a.masses[2][\x], [0.0, 5.0], "merge with a position offset");
	}

	test_connect_and_select {
		var m = MSSModel(2).string(4, borders: \open, group: \a).string(4, borders: \open, origin: [0, 2], group: \b);
		var sa = m.structures[0], sb = m.structures[1];
		m.connect(sa, \b, 0.05, mode: \pairs, group: \bridge);
		this.assertEquals(m.group(\bridge, \links).size, 4, "pairs");
		this.assert(this.hasLink(m, sa[\mobile][2], sb[\mobile][2]), "a[i] to b[i]");
		m.connect([0], \b, mode: \nearest);
		this.assert(this.hasLink(m, 0, 4), "nearest");
		m.connect(\a, \b, mode: \all, group: \mesh);
		this.assertEquals(m.group(\mesh, \links).size, 16, "all");
		this.assertEquals(m.select({ |e| e[\x][1] > 1 }), sb[\mobile], "select by predicate");
		this.assertEquals(m.select([\a, \b]), (0..7), "select a union of groups");
		this.assertEquals(m.select(sb, \links), sb[\links], "select a structure's links");
		m.addToGroup(\ends, [0, 7]);
		this.assertEquals(m.group(\ends), [0, 7], "addToGroup");
	}

	test_validation_errors {
		var m = MSSModel(1).string(3), net;
		this.assertException({ m.addLink(0, 99) }, Error, "a link to a missing mass");
		this.assertException({ m.addMass(inf, 0) }, Error, "non-finite mass");
		this.assertException({ m.addLink(0, 1, 0 / 0) }, Error, "non-finite stiffness");
		this.assertException({ m.param(\p, inf) }, Error, "non-finite parameter");
		this.assertException({ m.addMass(1, -inf) }, Error, "non-finite position");
		this.assertException({ MSSModel(1).string(3, k: { inf }) }, Error, "a distribution giving inf");
		m.links[0][\m2] = 42;
		this.assertException({ m.asFloatArray }, Error, "validation at build time: a link to a missing mass");
		m = MSSModel(1).string(3);
		m.masses[1][\x][0] = 0 / 0;
		this.assertException({ m.asFloatArray }, Error, "validation at build time: a NaN position");
		m = MSSModel(1).string(3);
		m.addNLLink(1, 2, group: \string);
		this.assertException({ m.validate }, Error, "a group holding both links and NLlinks");
		m = MSSModel(1).string(3);
		m.numInlets = 1;
		this.assertException({ m.inForce(1, 1) }, Error, "an inlet beyond numInlets");
		m.numInlets = nil; m.inForce(1, 1); m.numInlets = 1;
		this.assertException({ m.validate }, Error, "an inlet beyond numInlets at build time");
		m = MSSModel(1).string(3); m.inForce(1, 1); m.buffer = 0;
		this.assertException({ SynthDef(\mssNoInput, { MSS1D.ar(m, [DC.ar(0)]) }) }, Error, "fewer inputs than inlets");
		this.assertException({ MSSModel(1).string(0) }, Error, "size must be >= 1");
		this.assertException({ MSSModel(2).membrane(3, 3, layout: \penrose) }, Error, "unknown layout");
	}

	renderOK { |model, name, numIn = 1, axis = 0|
		var s = model.structures.last, mob = s[\mobile], y;
		model.inForce(0, mob[0], 1, axis);
		model.outPos(0, mob[0], 1, axis);
		model.outPos(0, mob[mob.size div: 2], 1, axis);
		model.outPos(0, mob.last, 1, axis);
		y = MSSTestUtil.render({
			var net = switch(model.dim, 1, { MSS1D }, 2, { MSS2D }, 3, { MSS3D });
			net.ar(model, [Impulse.ar(0) * 0.1])
		}, model, 0.1)[0];
		this.assert(y.every { |x| x.isNaN.not and: { x.abs < inf } }, "%: finite".format(name));
		this.assert(y.collect(_.abs).maxItem > 1e-6, "%: not silent (peak %)".format(name, y.collect(_.abs).maxItem));
	}

	test_every_builder_renders {
		this.renderOK(MSSModel(1).string(16, kFlex: 0.01, kCentre: 0.001, borders: [\fixed, \damped]), "1D string");
		this.renderOK(MSSModel(2).string(16, l0: 0.7), "2D string", axis: 1);
		this.renderOK(MSSModel(1).ring(12), "1D ring");
		this.renderOK(MSSModel(1).membrane(6, 6, layout: \triangle), "1D membrane");
		this.renderOK(MSSModel(3).membrane(5, 5, l0: 0.8, layout: \hex), "3D membrane (XY plane)", axis: 2);
		this.renderOK(MSSModel(3).lattice(3, 3, 3), "3D lattice");
		this.renderOK(MSSModel(2).random(24, numFixed: 4, seed: 1), "2D random");
		this.renderOK(MSSModel(2).allToAll(8, 0.001, nl: true, pow: 1.5, l0: 0.5), "2D all-to-all");
		this.renderOK(MSSModel(1).collection(4, \string, (n: { |i| 3 + i })), "1D collection");
		this.renderOK(MSSModel(2).morph(8, [\circle, \line], k: 0.01, weights: [1, 0.5]), "2D morph");
	}
}
