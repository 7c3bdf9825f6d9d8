// MSSModel: building, pmpd message semantics, packing (layout v1), errors.
TestMSSModel : UnitTest {
	test_fromPmpd_packs_layout_v1 {
		var m = MSSModel.fromPmpd(1, [[\mass, 0, 0], [\mass, 2, 1.5], [\link, 0, 1, 0.1, 0.001],
			[\inForce, 0, 1, 0.5], [\outPos, 0, 1, 1], [\outSpeed, 1, 1, 2]]);
		var a = m.asFloatArray;
		var masses = 16 + 6;
		this.assertEquals(a.keep(12).as(Array), [7335, 1, 1, 2, 1, 0, 1, 2, 0, 0, 1, 2].collect(_.asFloat), "header");
		this.assertEquals(a.size, 16 + 6 + (2 * 6) + 6 + (3 * 5), "total size");
		// mass 1: M, x, v, f, dEnv, dEnvOffset
		this.assertEquals(a.copyRange(masses + 6, masses + 11).as(Array), [2, 1.5, 0, 0, 0, 0].collect(_.asFloat), "mass record");
		// link: m1 m2 K D L0 Lprev (1D: pmpd~ links have no rest length; Lprev = x1 - x2)
		this.assertFloatEquals(a[masses + 12 + 2], 0.1, "link K", 1e-7);
		this.assertEquals(a.copyRange(masses + 12 + 3, masses + 12 + 5).as(Array).round(1e-6), [0.001, 0, -1.5], "link D L0 Lprev");
		// bindings: kind axis inlet/outlet mass gain
		this.assertEquals(a.copyRange(masses + 18, masses + 32).as(Array), [1, 0, 0, 1, 0.5, 0, 0, 0, 1, 1, 1, 0, 1, 1, 2].collect(_.asFloat), "bindings: inForce, outPos, outSpeed");
	}

	test_pmpd_defaults_follow_pmpd {
		var m = MSSModel.fromPmpd(2, [[\mass, 1, 0, 0], [\mass, 1, 3, 4, 0.2], [\NLlink, 0, 1], [\inPosY, 0, 1]]);
		var nl = m.nlLinks[0];
		this.assertEquals([nl[\nlK], nl[\nlD], nl[\nlPow], nl[\nlL0], nl[\nlLMin], nl[\nlLMax]], [0, 0, 1, 0, -1e6, 1e6], "NLlink defaults");
		this.assertFloatEquals(nl[\lStore], 5, "2D NLlink starts from the current length");
		this.assertEquals(m.masses[1][\dEnv], 0.2, "2D mass: M X Y DEnv");
		this.assertEquals(m.inBindings[0][\gain], 0, "a missing gain is 0 as in pmpd");
		this.assertEquals(m.inBindings[0][\axis], 1, "inPosY binds the Y axis");
		m.pmpd(\link, 0, 1, 0.1);
		this.assertEquals(m.links[0][\l0], 0, "pmpd2d~ link: rest length defaults to 0");
	}

	test_addLink_starts_at_rest {
		var m = MSSModel(3);
		m.addMass(0, [0, 0, 0]); m.addMass(1, [1, 2, 2]);
		m.addLink(0, 1, 0.1);
		this.assertFloatEquals(m.links[0][\l0], 3, "nil rest length takes the current length");
		this.assertFloatEquals(m.links[0][\lPrev], 3, "damper starts from the current length");
	}

	test_groups_and_params {
		var m = MSSModel(1), k;
		m.param(\stiff, 0.2);
		m.addMass(0, 0, group: \ends);
		m.inGroup(\body) { 3.do { |i| m.addMass(1, i + 1) } };
		m.addMass(0, 4, group: \ends);
		4.do { |i| m.addLink(i, i + 1, \stiff -> 0.5, 0.001, group: [\body, \all]) };
		this.assertEquals(m.group(\ends), [0, 4], "mass group");
		this.assertEquals(m.group(\body), [1, 2, 3], "inGroup");
		this.assertEquals(m.group(\all, \links), [0, 1, 2, 3], "link group");
		this.assertFloatEquals(m.links[0][\k], 0.1, "initial K = factor * default");
		this.assertEquals(m.paramBindings.size, 4, "one binding per link");
		k = m.asFloatArray;
		// last record: param field index factor (field 3 = link K)
		this.assertEquals(k.keep(-4).as(Array), [0, 3, 3, 0.5].collect(_.asFloat), "parameter binding record");
		this.assertException({ m.addLink(0, 1, \missing) }, Error, "an unknown parameter is an error");
	}

	test_errors_are_clear {
		var m = MSSModel(1);
		m.addMass(1, 0);
		this.assertException({ MSSModel(4) }, Error, "dim must be 1, 2 or 3");
		this.assertException({ m.addLink(0, 5) }, Error, "link to a missing mass");
		this.assertException({ m.outPos(0, 0, 1, 1) }, Error, "no Y axis in 1D");
		this.assertException({ m.pmpd(\bogus, 1) }, Error, "unknown pmpd message");
		this.assertException({ m.addMass(1, [1, 2]) }, Error, "wrong number of coordinates");
	}

	test_bufferMessages_chunk_large_models {
		var m = MSSModel(2), msgs, joined;
		1000.do { |i| m.addMass(1, [i, 0]) };
		999.do { |i| m.addLink(i, i + 1, 0.1, 0.01) };
		msgs = m.bufferMessages(7);
		this.assertEquals(msgs[0], [\b_alloc, 7, m.asFloatArray.size, 1], "b_alloc first");
		this.assert(msgs.drop(1).every { |msg| msg[3] <= 1024 }, "chunks of at most 1024 floats");
		joined = msgs.drop(1).collect { |msg| msg.drop(4) }.flatten;
		this.assertEquals(joined, m.asFloatArray.as(Array), "chunks rebuild the model");
	}

	test_pmpd_setters_and_reset {
		var m = MSSModel.fromPmpd(1, [[\mass, 0, 0], [\mass, 1, 2], [\NLlink, 0, 1, 1, 0, 1, 0.5, -10, 10],
			[\setNLLCurrent, 0], [\posX, 1, 3], [\min, -2], [\forceX, 1, 0.25], [\float, 0.5]]);
		// pmpd~ quirk Q-A3: setNLLCurrent uses the stored deformation (x1 - x2 - L0 = -2.5)
		this.assertFloatEquals(m.nlLinks[0][\nlL0], -2.5, "Q-A3: L0 += (deformation - L0)");
		this.assertEquals(m.masses[1][\x], [3.0], "posX");
		this.assertEquals(m.masses[1][\f], [0.75], "forceX and float add up");
		this.assertEquals(m.minBounds[0], -2, "min");
		m.pmpd(\reset);
		this.assertEquals([m.numMasses, m.numNLLinks, m.minBounds[0]], [0, 0, -1e6], "reset empties the model");
	}
}
