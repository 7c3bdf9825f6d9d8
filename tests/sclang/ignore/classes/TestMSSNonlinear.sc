// MSSModelNonlinear: table links (packing, Array tables given Buffers, NRT renders
// against analytic values), the record sections after the model, and the other xlinks' packing.
TestMSSNonlinear : UnitTest {
	// Offset of the first section in a packed model.
	sectionsStart { |m|
		^MSSModel.headerSize + 6 + (m.masses.size * (3 + (3 * m.dim))) + (m.links.size * 6)
			+ (m.nlLinks.size * 9) + ((m.inBindings.size + m.outBindings.size) * 5)
			+ m.params.size + (m.paramBindings.size * 4)
	}

	test_plain_model_has_no_sections {
		var m = MSSTestUtil.oscillatorModel(0.1);
		this.assertEquals(m.asFloatArray[1], 1.0, "layout version 1");
		this.assertEquals(m.asFloatArray.size, this.sectionsStart(m), "no sections");
	}

	test_tab_link_packing {
		var m = MSSModel(2), t0, t1, t2, x, a, s;
		m.addMass(0, [0, 0]); m.addMass(1, [0.3, 0.4]);
		t0 = m.addTable(5); t1 = m.addTable(6); t2 = m.addTable(9);
		x = m.addTabLink(0, 1, [t0, t1], 2, t2, 0.5, k: 0.7, d: 0.2, morph: 0.5);
		a = m.asFloatArray;
		this.assertEquals(a[1], 1.0, "version 1");
		s = this.sectionsStart(m);
		this.assertEquals(a.copyRange(s, s + 5).as(Array), [7337, 4, 1, 5, 6, 9].collect(_.asFloat), "table section: marker + kind 1, size 1 + 3, records of 1 (buffer numbers)");
		s = s + 6;
		this.assertEquals(a.copyRange(s, s + 2).as(Array), [7338.0, 28, 27], "xlink section: marker + kind 2, size 1 + 27, records of 27");
		s = s + 3;
		this.assertEquals(a.size, s + 27, "nothing after the sections");
		this.assertEquals(a[s], 0.0, "law 0: table");
		this.assertEquals([a[s + 1], a[s + 2]], [0.0, 1], "masses");
		this.assertFloatEquals(a[s + 4], 0.7, "K");
		this.assertFloatEquals(a[s + 5], 0.2, "D");
		this.assertFloatEquals(a[s + 7], 0.0, "L0: pmpd's tabLink indexes by the length");
		this.assertFloatEquals(a[s + 10], 0.5, "Lprev: the current length");
		this.assertEquals([a[s + 11], a[s + 12]], [2.0, 0.5], "K_L, D_L");
		this.assertFloatEquals(a[s + 21], 0.5, "morph");
		this.assertEquals(a.copyRange(s + 22, s + 26).as(Array), [0.0, 2, 2, 1, 1], "K tables 0..1, D table 2, active");
	}

	test_non_consecutive_tables_are_copied {
		var m = MSSModel(1);
		m.addMass(0, 0); m.addMass(1, 1);
		m.addTable(3); m.addTable(4); m.addTable(5);
		m.addTabLink(0, 1, [2, 0]);
		this.assertEquals(m.tables.size, 5, "two entries appended");
		this.assertEquals([m.xLinks[0][\kTable], m.xLinks[0][\kCount]], [3, 2], "a consecutive run");
		this.assertEquals([m.tableBufnum(3), m.tableBufnum(4)], [5, 3], "in the order given");
		this.assertException({ m.addTabLink(0, 1, 9) }, Error, "a missing table");
	}

	test_array_tables_need_a_buffer {
		var m = MSSModel(1), msgs;
		m.addMass(0, 0); m.addMass(1, 1);
		m.addTabLink(0, 1, m.addTable([0, 0.1, 0.2]));
		this.assertException({ m.asFloatArray }, Error, "an Array table without a Buffer cannot be packed");
		msgs = m.tableMessages(10);
		this.assertEquals(msgs[1], 11, "next free buffer number");
		this.assertEquals(msgs[0][0], [\b_alloc, 10, 3, 1], "b_alloc");
		this.assertEquals(m.tableBufnum(0), 10, "the table now names its buffer");
		this.assertEquals(m.asFloatArray[this.sectionsStart(m) + 3], 10.0, "packs once it has one");
	}

	test_pmpd_messages_mirror_the_engine {
		var m = MSSModel.fromPmpd(2, [[\mass, 0, 0, 0], [\mass, 1, 1, 0], [\mass, 1, 1, 1],
			[\tabLink, 0, 1, 4, 2, -1, 1, 2], [\pmpdLink, 1, 2, 0.1, 0.01, 2], [\tLink, 0, 2, 1, 0, 1, 1],
			[\hinge, 0, 1, 2, 0.1], [\setCreep, 1, 0.01], [\setInactive, 2], [\gravity, 0, -0.01]]);
		this.assertEquals(m.numXLinks, 4, "four xlinks");
		this.assertEquals(m.tables.collect { |t, i| m.tableBufnum(i) }.as(Array), [4, 5], "tabLink's K tables 4, 5 (morph)");
		this.assertFloatEquals(m.xLinks[1][\xL0], 1.0, "pmpd link: rest length = the current length");
		this.assertFloatEquals(m.xLinks[2][\xP0], 0.5.sqrt, "tLink direction normalised");
		this.assertFloatEquals(m.xLinks[3][\xL0], 0.5pi, "hinge rest angle: from the arm to m1 to the arm to m3");
		this.assertEquals(m.xLinks[2][\active], 0.0, "setInactive");
		this.assertEquals(m.gravity, [0, -0.01], "gravity");
		this.assertException({ var m3 = MSSModel(3); 3.do { |i| m3.addMass(1, [i, 0, 0]) }; m3.addHinge(0, 1, 2) },
			Error, "hinges are 2D");
	}

	// The laws' own parameters by name (MSSProtocol.lawParams, the engine's mss::LawParam):
	// set writes the slot the law keeps it in, refuses a name the law lacks; pmpd's
	// setLKTab leaves a tLink's direction alone (only table links read K_L).
	test_law_parameters_by_name {
		var m = MSSModel(1);
		3.do { |i| m.addMass(1, i * 0.5) };
		m.addPluck(0, 1, 0.1, 0.2);
		m.addClippedLink(1, 2, 0.1, 0, 1);
		m.addTabLink(0, 2, m.addTable([0, 1]), 2, nil, 3);
		m.set(\x, 0, \scale, 0.3);
		this.assertFloatEquals(m.xLinks[0][\xP0], 0.3, "scale: the pluck's slot 0");
		m.set(\x, 1, \kMax, 0.5);
		m.set(\x, 1, \kCubic, 2);
		this.assertFloatEquals(m.xLinks[1][\xP1], 0.5, "kMax: the clipped spring's slot 1");
		this.assertFloatEquals(m.xLinks[1][\xP0], 2, "kCubic: its slot 0");
		m.set(\x, 2, \dL, 4);
		this.assertFloatEquals(m.xLinks[2][\xP1], 4, "dL: the table link's slot 1");
		this.assertException({ m.set(\x, 0, \kCubic, 1) }, Error, "a pluck has no kCubic");
		this.assertFloatEquals(m.xLinks[0][\xP0], 0.3, "the refused set changed nothing");
		this.assertException({ m.set(\x, 2, \scale, 1) }, Error, "a table link has no scale");
		m.pmpd(\setScale, 0, 0.25);
		this.assertFloatEquals(m.xLinks[0][\xP0], 0.25, "pmpd-style setScale, as the server's command");
		this.assertException({ m.pmpd(\setKMax, 0, 1) }, Error, "setKMax on a pluck: refused, as the server");
		m = MSSModel.fromPmpd(2, [[\mass, 1, 0, 0], [\mass, 1, 0, 1], [\tLink, 0, 1, 0.1, 0, 0, 1],
			[\setLKTab, 0, 3], [\setLDTab, 0, 5]]);
		this.assertFloatEquals(m.xLinks[0][\xP0], 0, "setLKTab leaves a tLink's direction x alone");
		this.assertFloatEquals(m.xLinks[0][\xP1], 1, "setLDTab leaves its direction y alone");
		this.assertEquals(MSSModel.lawParams[\scale][\laws], ['pluck', 'bow'], "the table names the laws");
	}

	// A linear table is a spring: the table link renders the S1 oscillator (live-fed
	// table Buffer, number given by MSSRender after the model's).
	test_table_link_renders_a_spring {
		var m = MSSModel(1), y, err, n = 64;
		m.addMass(0, 0); m.addMass(1, -1);
		m.addTabLink(0, 1, m.addTable((0 .. n - 1) / n * 8), 8, k: 0.1, d: 0);
		m.outPos(0, 1);
		y = MSSTestUtil.render({ MSS1D.ar(m) }, m, 0.02)[0];
		err = (0..400).collect { |i| (y[i] + MSSTestUtil.oscillator(i, 0.1)).abs }.maxItem;
		this.assert(err < 2e-5, "table link with a linear table = spring K L (max error %)".format(err));
	}

	// S16 through the UGen: pmpd's control order (.kr), a fixed and a mobile mass; the
	// mobile one's first move equals the table force T(0.5) = 0.5.
	test_control_order_tab_link {
		var m = MSSModel(1), y;
		m.stepOrder = \control;
		m.addMass(0, 0); m.addMass(1, -0.5);
		m.addTabLink(0, 1, m.addTable([0, 0.2, 0.4, 0.6, 0.8]), 1, m.addTable(0 ! 5), 1);
		m.outPos(0, 1);
		y = MSSTestUtil.render({ K2A.ar(MSS1D.kr(m)) }, m, 0.05)[0];
		// bang 1 computes the force (+0.5 on mass 1), bang 2 moves it: -0.5 + 0.5 = 0
		this.assertFloatEquals(y[64], -0.5, "bang 1: masses first, nothing moves");
		this.assertFloatEquals(y[2 * 64], 0.0, "bang 2: v = 0.5, x = 0", 1e-6);
	}

	test_interactor_packing {
		var m = MSSModel(2), a, s, i0, i1;
		m.addMass(1, [2, 0], group: \cloud); m.addMass(1, [0, 3], group: \cloud); m.addMass(1, [5, 5]);
		i0 = m.addInteractor(\circle, \cloud, [0, 0, 1, 0.5]);
		i1 = m.addInteractor(\ambient, nil, [0.1, 0, 0.01, 0.01, 0.2]);
		a = m.asFloatArray;
		s = this.sectionsStart(m);
		this.assertEquals(a.copyRange(s, s + 2).as(Array), [7341.0, 43, 21], "interactor section: marker + kind 5, size 1 + 2 x 21, records of 21");
		this.assertEquals(a.copyRange(s + 3, s + 7).as(Array), [1.0, 0, 2, -1, -1], "circle on the 2 masses of the list from 0");
		this.assertEquals(a.copyRange(s + 8, s + 16).as(Array), [0, 0, 1, 0.5, 0, 0, 0, 0, 1e6].collect(_.asFloat),
			"circle params with pmpd's defaults");
		this.assertEquals(a.copyRange(s + 24, s + 28).as(Array), [0.0, 0, -1, -1, -1], "ambient on every mass");
		this.assertFloatEquals(a[s + 24 + 5 + 6], 0.2, "ambient viscosity D");
		this.assertEquals(a[s + 24 + 5 + 7], -1e6, "ambient box open");
		this.assertEquals(a.copyRange(s + 45, s + 49).as(Array), [7342.0, 3, 1, 0, 1], "mass list section");
		this.assertException({ MSSModel(3).addMass(1, 0).addInteractor(\circle) }, Error, "circle is 2D");
		this.assertException({ m.addInteractor(\matrix, nil, [1]) }, Error, "a matrix needs its tables");
	}

	// a persistent circle with p = 0 pushes a mass outside it with the constant force K:
	// x_n = 2 - K n (n + 1) / 2 (pmpd's step)
	test_persistent_interactor_renders {
		var m = MSSModel(2), y, err;
		m.addMass(1, [2, 0]);
		m.addInteractor(\circle, [0], [0, 0, 1, 0.001]);
		m.outPos(0, 0);
		y = MSSTestUtil.render({ MSS2D.ar(m) }, m, 0.01)[0];
		err = (1..40).collect { |n| (y[n - 1] - (2 - (0.001 * n * (n + 1) / 2))).abs }.maxItem;
		this.assert(err < 1e-5, "constant inward force while outside the circle (max error %)".format(err));
	}

	test_query_messages {
		var c = MSSController(1000, nil, 0);
		this.assertEquals(c.msgs(\testMass, 7, \posXSup, 1, \mobile, 1)[0], [\u_cmd, 1000, 0, \testMass, 7, 1, 1, 0, 1],
			"pmpd's keywords become the engine's codes");
		this.assertEquals(c.msgs(\testLink, 1, \lengthInf, 2)[0].drop(4), [1, 2, 2], "link tests too");
		this.assertException({ c.msgs(\testMass, 1, \noSuchTest, 1) }, Error, "unknown keyword");
		this.assertEquals(c.msgs(\massPosMean)[0], [\u_cmd, 1000, 0, \massPosMean], "statistics");
		this.assertException({ c.query(\setK, [0, 1], {}) }, Error, "only queries");
		// pmpd's other test forms take the same keywords (testMassN: tag, index, conditions)
		this.assertEquals(c.msgs(\testMassL, 7, \posXSup, 1)[0], [\u_cmd, 1000, 0, \testMassL, 7, 1, 1], "testMassL");
		this.assertEquals(c.msgs(\testMassN, 7, 2, \mobile, 1)[0].drop(4), [7, 2, 0, 1], "testMassN");
		this.assertEquals(c.msgs(\testLinkNumber, 3, \connectedTo, 0)[0].drop(3), [\testLinkNumber, 3, 5, 0], "link keywords");
		this.assertException({ c.msgs(\testLinkL, 1, \posXSup, 1) }, Error, "a mass keyword in a link test");
		this.assertEquals(c.msgs(\closestMassN, 3, 0.5)[0].drop(3), [\closestMassN, 3, 0.5], "closestMassN");
		this.assertEquals(c.msgs(\massInfo)[0].drop(3), [\massInfo], "massInfo");
	}

	// The Id condition on the other test forms: the language keeps the group's elements
	// in the reply (flags outside the group become 0; Number counts the L form's flags).
	test_query_id_filters {
		var m = MSSModel(1), c, split;
		m.addMass(1, 0);
		m.inGroup(\far) { m.addMass(1, 1); m.addMass(1, 2) };
		m.addMass(1, 3, group: [\far, \last]);
		c = MSSController(1000, m, 0);
		split = c.prSplitId(\testMassL, [4, \Id, \far, \posXSup, 1]);
		this.assertEquals(split[0], [4, \posXSup, 1], "Id split off");
		this.assertEquals(split[1].asArray.sort, [1, 2, 3], "the group's masses");
		this.assertEquals(c.prIdFilter(\testMassL, Set[1, 2, 3]).value([4, 1, 1, 0, 1]), [4, 0, 1, 0, 1], "L flags");
		this.assertEquals(c.prIdFilter(\testMassN, Set[1, 2, 3]).value([4, 0, 1]), [4, 0, 0], "N outside the group");
		this.assertEquals(c.prIdFilter(\testMassN, Set[1, 2, 3]).value([4, 2, 1]), [4, 2, 1], "N inside the group");
		this.assertEquals(c.prIdFilter(\testMassNumber, Set[1, 2, 3]).value([4, 1, 1, 0, 1]), [4, 2], "Number from the L flags");
		this.assertEquals(c.prIdFilter(\testMass, Set[1, 2, 3]).value([4, 3, 0, 1, 3]), [4, 2, 1, 3], "indices");
		this.assertEquals(c.prGroupsOf(3), [\far, \last], "massInfo's Id: the mass's group names");
		this.assertEquals(c.prGroupsOf(0), [], "a mass in no group");
		this.assertEquals(c.prInfo(\massInfo, [3, 4, 1, 1, 0, 3, 0, 0]), [3, [\far, \last], 1, 1, 0, 3, 0, 0], "massInfo's Id slot");
		this.assertEquals(c.prInfo(\linkInfo, [2, 0, 1, 1, 0, 3]), [\tLink, 0, [], 1, 0, 3], "linkInfo's type and Id");
		// the table an answer of every element looks the names up in: the same, per index
		split = c.prGroupTable(\masses);
		this.assertEquals((0 .. 3).collect { |i| c.prGroupsOf(i, \masses, split) }, (0 .. 3).collect { |i| c.prGroupsOf(i) },
			"prGroupTable: each mass's group names");
		this.assertEquals(c.prInfo(\massInfo, [3, 4, 1, 1, 0, 3, 0, 0], split), [3, [\far, \last], 1, 1, 0, 3, 0, 0], "massInfo's Id slot from the table");
		// the split answers: what heads each of their replies
		this.assertEquals(#[\testMass, \testMassL, \testLinkL, \closestMassN, \testMassN, \massInfo].collect { |q| MSSController.prSplitLead(q) },
			[2, 1, 1, 0, nil, nil], "the split answers' lead");
	}
}
