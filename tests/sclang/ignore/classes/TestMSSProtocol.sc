// The generated protocol (classes/generated/MSSProtocol.sc, printed from the C++ tables;
// the ctest protocol.generated checks that it is current): the classes read their facts
// from it, MSSModel packs and reads records by its field lists, and MSSController follows
// the server's word (done replies; in a Score, the server's rule).
TestMSSProtocol : UnitTest {

	// A model with an element of every list done replies name.
	richModel {
		var m = MSSModel(2);
		m.addMass(0, [0, 0]); m.addMass(1.5, [0.3, 0.4], 0.01); m.addMass(1, [-0.5, 0.2]);
		m.addLink(0, 1, 0.1, 0.01); m.addLink(1, 2, 0.2, 0.02, 0.5);
		m.addNLLink(0, 2, 0.05, 0.01, 1.5, 0.2);
		m.inPos(0, 1, 0.5); m.outPos(0, 2, 1, 1); m.outSpeedNorm(1, 1);
		m.addTable(12); m.addTable(13);
		m.addPowerLink(0, 2, 0.01, 0.001); m.addTabLink(1, 2, 0, 2, 1); m.addHinge(0, 1, 2, 0.01);
		^m
	}

	test_tables_match_the_classes {
		var codes = MSSProtocol.commandNames.collect { |n| MSSProtocol.commands[n][\row] };
		this.assertEquals(codes, (0 .. MSSProtocol.commandNames.size - 1), "rows are the table's order");
		this.assertEquals(MSSModel.magic, 7335, "magic");
		this.assertEquals(MSSModel.sectionMarker, 7336, "section marker");
		this.assertEquals(MSSProtocol.recordSize(\xLinks, 2), 27, "xlink records");
		this.assertEquals(MSSProtocol.recordSize(\interactors, 3), 21, "interactor records");
		this.assertEquals(MSSProtocol.recordSize(\massExtras, 1), 8, "mass extras");
		this.assertEquals(MSSProtocol.recordSize(\masses, 3), 12, "a 3D mass");
		this.assertEquals(MSSController.indexKinds[\setNLLMax], \nlLinks, "setNLLMax addresses NLlinks");
		this.assertEquals(MSSController.indexKinds[\setXK], \xLinks, "xlink setters");
		this.assert(MSSController.structureCommands.includes(\pmpdLink)
			and: { MSSController.structureCommands.includes(\reset) }
			and: { MSSController.structureCommands.includes(\setK).not }, "structure commands from the roles");
		this.assert(MSSController.queryNames.includes(\linkInfo) and: { MSSController.queryNames.includes(\mass).not },
			"queries from the roles");
		this.assertEquals(MSSController.massTestCodes[\distanceCircleSup], MSSController.massTestCodes[\distanceSup],
			"pmpd's other spelling");
		this.assertEquals(MSSModel.lawCodes[\hinge], 3, "law codes");
		// every command the controller knows is a unit command of the table (or one of the UGen's
		// own two, or one of the language's own: pmpd's Ids are the model's groups)
		this.assert(MSSController.commandNames.every { |n| MSSProtocol.commands[n].notNil
			or: { #[\reload, \integrator, \setMassId, \setLinkId].includes(n) } },
			"no command typed by hand");
	}

	// The packer writes what the field lists say: the header by name, each record in order.
	test_packer_follows_the_field_lists {
		var m = this.richModel, a = m.asFloatArray, h = MSSProtocol.headerFields.collect(_[0]);
		var at = MSSProtocol.headerSize + MSSProtocol.boundsSize, size = { |n| MSSProtocol.recordSize(n, 2) };
		this.assertEquals(a[h.indexOf(\dim)], 2.0, "dim where the header list puts it");
		this.assertEquals(a[h.indexOf(\nlLinks)], 1.0, "NLlinks counted");
		this.assertEquals(a[h.indexOf(\outBindings)], 2.0, "output bindings counted");
		// the second link's record, field by field
		at = at + (3 * size.(\masses)) + size.(\links);
		MSSProtocol.fieldNames(\links, 2).do { |f, i|
			this.assertFloatEquals(a[at + i], m.links[1][f], "link 1 field %".format(f), 1e-6)
		};
	}

	// The server's word: a model rebuilt from done replies (records as the Buffer holds
	// them) is the model that made them.
	test_replies_rebuild_the_model {
		var m = this.richModel, a = m.asFloatArray, r = MSSModel(2);
		r.addTable(12); r.addTable(13); // tables arrive as replies too; here in the same order
		#[\masses, \links, \nlLinks, \inBindings, \outBindings, \xLinks].do { |name|
			var codes = if(name == \xLinks) { (law: MSSProtocol.lawCodes) };
			m.perform(name).do { |e, i| r.applyRecord(name, i, m.prAddRecord(List.new, name, e, codes).asArray) }
		};
		this.assertEquals(r.asFloatArray, a, "the same Buffer");
		r.applyRecord(\links, 0, m.prAddRecord(List.new, \links, (m1: 0, m2: 1, k: 0.3, d: 0, l0: 0.7, lPrev: 0.5)).asArray);
		this.assertEquals([r.numLinks, r.links[0][\k], r.links[0][\l0]], [2, 0.3, 0.7], "a changed link is updated in place");
		// a reply's numbers are floats: indices and codes become Integers again
		r.applyRecord(\outBindings, 2, [0.0, 0.0, 3.0, 1.0, 0.5]);
		this.assert(r.outBindings[2][\outlet].isInteger and: { r.outlets == 4 } and: { r.outlets.isInteger },
			"an outlet from a reply is an Integer (got %)".format(r.outlets));
	}

	// In a Score no reply comes: the controller applies the server's rule (the capacity the
	// SynthDef gives, the model's indices). The drift case of issue 15: nothing changes.
	test_score_applies_the_servers_rule {
		var m = MSSModel(1).string(8), c, counts;
		m.buffer = 0; // a SynthDef needs one; the Score would allocate it
		SynthDef(\mssProtocolRule, { Out.ar(0, MSS1D.ar(m, [DC.ar(0)])) });
		c = MSSController(1000, m, defName: \mssProtocolRule);
		counts = [m.numMasses, m.numLinks];
		c.scoreEvent(0, \mass, 1, 0);
		c.scoreEvent(0, \link, 0, 1, 0.1, 0);
		this.assertEquals([m.numMasses, m.numLinks], counts, "beyond capacity: refused, the model unchanged");
		SynthDef(\mssProtocolRoom, { Out.ar(0, MSS1D.ar(m, [DC.ar(0)], capacity: (masses: 11, links: 10))) });
		c = MSSController(1000, m, defName: \mssProtocolRoom);
		c.scoreEvent(0, \mass, 1, 0.5);
		c.scoreEvent(0, \mass, 1, 0.7);
		c.scoreEvent(0, \link, 0, 10, 0.1, 0);
		c.scoreEvent(0, \link, 1, 10, 0.1, 0);
		c.scoreEvent(0, \link, 0, 99, 0.1, 0); // no mass 99: refused as the server does
		this.assertEquals([m.numMasses, m.numLinks], counts + 1, "one mass and one link fit");
	}

	test_group_errors_and_large_groups {
		var m = MSSModel(1), c, bundles;
		m.inGroup(\row) { 2000.do { |i| m.addMass(1, i * 0.001) } };
		c = MSSController(1000, m, 0);
		this.assertException({ c.msgs(\posX, \rwo, 0.1) }, Error, "an unknown group is an error");
		try { c.msgs(\posX, \rwo, 0.1) } { |e| this.assert(e.errorString.contains("row"), "it lists the groups: %".format(e.errorString)) };
		this.assertException({ c.prSplitId(\testMass, [1, \Id]) }, Error, "\\Id without a group name");
		this.assertException({ c.prSplitId(\testMass, [1, \Id, \nope]) }, Error, "\\Id with an unknown group");
		bundles = c.bundles(\posX, \row, 0.25);
		this.assert(bundles.size > 1, "2000 commands need several bundles (got %)".format(bundles.size));
		this.assertEquals(bundles.sum(_.size), 2000, "every element's command, once");
		this.assert(bundles.every { |b| b.sum { |msg| msg.asRawOSC.size + 4 } + 16 <= 8192 },
			"each bundle fits sclang's OSC buffer");
		this.assertEquals(bundles.last.last, [\u_cmd, 1000, 0, \posX, 1999, 0.25], "in order");
		this.assertEquals(c.scoreEvents(0.5, \posX, \row, 0.25).collect(_.drop(1)), bundles, "Score events likewise");
	}
}
