// MSSModel.pmpd / fromPmpd as pmpd users write messages (issue 17 item 4): strict number
// arguments, the control objects' symbol Ids (pmpd_core.c, pmpd2d_core.c: mass Id mobile M
// X.., link Id m1 m2 K D Pow Lmin Lmax with Ids for ends), group names, and the messages
// MSSController sends to a playing model applied before it plays. Expected values from
// pmpd's source (defaults, M <= 0 -> 1, (int) mobile, the pairs of an Id-to-Id link) and
// from the interactors' equations (docs/pmpd-behaviour.md §interactors) on hand-computed
// cases.
TestMSSPmpdMessages : UnitTest {

	// the error an action throws, as a String ("" if none)
	prError { |func| ^try { func.value; "" } { |e| e.errorString } }

	assertErrorMentions { |func, words, what|
		var text = this.prError(func);
		this.assert(text.notEmpty and: { words.every { |w| text.contains(w) } },
			"% (got: %)".format(what, text))
	}

	test_symbol_where_a_number_belongs_is_an_error {
		var m = MSSModel(1);
		m.pmpd(\mass, 1, 0);
		this.assertErrorMentions({ m.pmpd(\mass, 1, \corde, 0) }, ["mass", "argument 2", "(X)", "corde"],
			"mass with a symbol position names message, argument and value");
		this.assertErrorMentions({ m.pmpd(\setK, 0, \stiff) }, ["setK", "argument 2", "stiff"],
			"setK with a symbol value");
		this.assertErrorMentions({ m.pmpd(\outPos, 0, 0, "1") }, ["outPos", "argument 3", "(gain)"],
			"a String gain");
		this.assertErrorMentions({ m.pmpd(\link, 0, 1, \k) }, ["link", "argument 3", "(K)"], "link K");
		this.assertEquals(m.numMasses, 1, "the refused messages made nothing");
		// a declared parameter is a value, as in MSSModel.set
		m.param(\stiff, 0.3);
		m.pmpd(\mass, 1, 1);
		m.pmpd(\link, 0, 1, \stiff, 0);
		this.assertFloatEquals(m.links[0][\k], 0.3, "a parameter name is still a value");
	}

	test_control_mass_with_symbol_id {
		var m = MSSModel.fromPmpd(1, [[\mass, \corde, 1, 50, 0], [\mass, \corde, 0, 2, 1],
			[\mass, \corde, 1, -3, 2], [\mass, \bout, 0.7, 4, 3], [\mass, \bout]]);
		// pmpd_mass: Id mobile M X; M <= 0 -> 1; (int) mobile, > 0 mobile; defaults 1 1 0
		this.assertEquals(m.masses.collect(_[\m]), [50, -2, 1, -4, 1].collect(_.asFloat), "M, -M when fixed");
		this.assertEquals(m.masses.collect { |e| e[\x][0] }, [0, 1, 2, 3, 0].collect(_.asFloat), "positions");
		this.assertEquals(m.group(\corde), [0, 1, 2], "the Id is a group");
		this.assertEquals(m.group(\bout), [3, 4], "another Id");
		m = MSSModel.fromPmpd(3, [[\mass, \p, 1, 2, 1, 2, 3]]);
		this.assertEquals(m.masses[0][\x], [1.0, 2.0, 3.0], "3D: Id mobile M X Y Z");
		this.assertEquals(m.masses[0][\m], 2.0, "3D M");
		this.assertErrorMentions({ MSSModel.fromPmpd(2, [[\mass, \p, 1, \heavy, 0, 0]]) },
			["mass", "argument 3", "(M)", "heavy"], "control mass: a symbol M");
	}

	test_control_link_with_ids {
		var m = MSSModel.fromPmpd(1, [[\mass, \fix, 0, 1, 0], [\mass, \c, 1, 1, 1], [\mass, \c, 1, 1, 2],
			[\mass, \c, 1, 1, 4]]);
		var ends = { m.xLinks.collect { |x| [x[\m1], x[\m2]] } };
		// Id-to-same-Id: each pair once (pmpd: i <= j, a mass never to itself)
		m.pmpd(\link, \inner, \c, \c, 0.1, 0.01, 1.5);
		this.assertEquals(ends.value, [[1, 2], [1, 3], [2, 3]], "every pair of the group once");
		this.assertEquals(m.group(\inner, \xLinks), [0, 1, 2], "the links' Id is a group of xlinks");
		this.assertEquals(m.xLinks.collect(_[\xPow]), [1.5, 1.5, 1.5].collect(_.asFloat), "Pow");
		this.assertEquals(m.xLinks[0][\xL0], -1.0, "rest length: the current length (1D: signed x1 - x2)");
		this.assertEquals(m.xLinks[0][\xLMin], -1e6, "pmpd's Lmin default");
		// Id to index, index to Id; a mass is not linked to itself
		m.pmpd(\link, \toFix, \c, 0, 0.2);
		m.pmpd(\link, \fromTwo, 2, \c, 0.3);
		this.assertEquals(ends.value.drop(3), [[1, 0], [2, 0], [3, 0], [2, 1], [2, 3]], "Id-index and index-Id pairs");
		this.assertEquals(m.xLinks.drop(3).collect(_[\xK]), [0.2, 0.2, 0.2, 0.3, 0.3].collect(_.asFloat), "K");
		this.assertEquals(m.xLinks[3][\xD], 0.0, "D default 0");
		// indices
		m.pmpd(\link, \one, 0, 3, 0.4, 0.1, 1, -5, 5);
		this.assertEquals([m.xLinks.last[\m1], m.xLinks.last[\m2], m.xLinks.last[\xLMin], m.xLinks.last[\xLMax]],
			[0, 3, -5.0, 5.0], "indices and gates");
		this.assertErrorMentions({ m.pmpd(\link, \x, \nobody, 0) }, ["link", "nobody"], "an unknown Id");
		this.assertErrorMentions({ m.pmpd(\link, \x, 0, 1, \soft) }, ["link", "argument 4", "(K)", "soft"],
			"a symbol K in the control form");
		// the server's form of it (what MSSController sends)
		this.assertEquals(m.pmpdServerMessages(\link, \inner, \c, 0, 0.1),
			[[\pmpdLink, 1, 0, 0.1, 0, 1, -1e6, 1e6], [\pmpdLink, 2, 0, 0.1, 0, 1, -1e6, 1e6],
				[\pmpdLink, 3, 0, 0.1, 0, 1, -1e6, 1e6]], "pmpdServerMessages expands the Id");
		this.assertEquals(m.pmpdServerMessages(\mass, \c, 0, 3, 7), [[\mass, -3, 7]], "a fixed control mass: -M");
	}

	test_control_tlink_tablink_hinge_with_ids {
		var m = MSSModel.fromPmpd(2, [[\mass, \a, 1, 1, 0, 0], [\mass, \a, 1, 1, 1, 0], [\mass, \a, 1, 1, 1, 1]]);
		m.pmpd(\tLink, \t, 0, 1, 0.1, 0.01, 0, 2);
		this.assertEquals([m.xLinks[0][\law], m.xLinks[0][\xP0], m.xLinks[0][\xP1]], [\tLink, 0.0, 1.0],
			"tLink Id m1 m2 K D Vx Vy: V normalised");
		m.pmpd(\hinge, \h, 0, 1, 2, 0.5, 0.1);
		this.assertEquals([m.xLinks[1][\law], m.xLinks[1][\m3], m.xLinks[1][\xK]], [\hinge, 2, 0.5], "hinge Id m1 m2 m3 K D");
		m.pmpd(\tabLink, \tab, 0, 2, -1, 1, -1, 1);
		this.assertEquals(m.xLinks[2][\law], \table, "tabLink Id m1 m2 ...");
		this.assertEquals([m.group(\t, \xLinks), m.group(\h, \xLinks), m.group(\tab, \xLinks)], [[0], [1], [2]], "their Ids");
	}

	test_group_names_address_elements {
		var m = MSSModel.fromPmpd(1, [[\mass, \c, 1, 1, 0], [\mass, \c, 1, 1, 1], [\mass, \d, 1, 1, 2],
			[\link, \s, \c, \d, 0.1]]);
		m.pmpd(\posX, \c, 5);
		this.assertEquals(m.masses.collect { |e| e[\x][0] }, [5.0, 5.0, 2.0], "posX Id value: every mass of the Id");
		m.pmpd(\setXK, \s, 0.7);
		this.assertEquals(m.xLinks.collect(_[\xK]), [0.7, 0.7], "setXK Id value");
		m.pmpd(\forceX, \d, 0.25);
		this.assertEquals(m.masses[2][\f][0], 0.25, "forceX Id");
		this.assertErrorMentions({ m.pmpd(\setM, \nobody, 1) }, ["setM", "nobody"], "an unknown group");
	}

	test_controller_messages_before_playing {
		var m = MSSModel.fromPmpd(2, [[\mass, 0, 0, 0], [\mass, 1, 1, 0], [\mass, 1, 0, 2],
			[\pmpdLink, 0, 1, 1], [\hinge, 0, 1, 2]]), x = m.xLinks[0];
		// setXLCurrent: L0 += p (Lprev - L0)
		m.pmpd(\setXL, 0, 3);
		m.pmpd(\setXLCurrent, 0, 0.5);
		this.assertFloatEquals(x[\xL0], 2.0, "setXLCurrent 0.5: half-way to the length 1");
		m.pmpd(\setXLCurrent, 0);
		this.assertFloatEquals(x[\xL0], 1.0, "setXLCurrent: p = 1 by default");
		// setEnd2 / setEnd1 / setEnd: reconnect, the damper restarts from the new length
		m.pmpd(\setEnd2, 0, 2);
		this.assertEquals([x[\m1], x[\m2]], [0, 2], "setEnd2");
		this.assertFloatEquals(x[\lPrev], 2.0, "the new length");
		m.pmpd(\setEnd1, 0, 1);
		this.assertEquals([x[\m1], x[\m2]], [1, 2], "setEnd1");
		this.assertFloatEquals(x[\lPrev], 5.sqrt, "the new length");
		m.pmpd(\setEnd, 0, 2, 0);
		this.assertEquals([x[\m1], x[\m2]], [2, 0], "setEnd");
		this.assertErrorMentions({ m.pmpd(\setEnd, 0, 1, 1) }, ["setEnd", "differ"], "equal ends");
		this.assertErrorMentions({ m.pmpd(\setEnd1, 0, 7) }, ["setEnd1", "exist"], "a missing mass");
		this.assertErrorMentions({ m.pmpd(\setEnd1, 1, 0) }, ["hinge"], "hinges stay");
		this.assertErrorMentions({ m.pmpd(\setXLCurrent, 9) }, ["setXLCurrent", "no xlink"], "a missing xlink");
		// setInter: a persistent interactor's parameter
		m.addInteractor(\circle, nil, [0, 0, 1, 0.5]);
		m.pmpd(\setInter, 0, 3, 0.25);
		this.assertEquals(m.interactors[0][\p][3], 0.25, "setInter index param value");
		this.assertErrorMentions({ m.pmpd(\setInter, 0, 16, 1) }, ["setInter", "parameter"], "param out of range");
	}

	test_one_shot_interactors_before_playing {
		var f = { |m, i = 0| m.masses[i][\f] };
		var m = MSSModel.fromPmpd(2, [[\mass, 1, 2, 0], [\mass, 1, 0, 3]]);
		// iCircle m cx cy R K (p = 0: magnitude K), radial towards the centre from outside
		m.pmpd(\iCircle, 0, 0, 0, 1, 0.5);
		this.assertEquals(f.(m), [-0.5, 0.0], "iCircle");
		this.assertEquals(f.(m, 1), [0, 0], "on the mass given only");
		// -1: every mass; iLine x1 y1 x2 y2 K: n = (0, -1), d = -y, f = -P(d) K n
		m.pmpd(\iLine, -1, 0, 0, 1, 0, 0.2);
		this.assertFloatEquals(f.(m, 1)[1], -0.6, "iLine on mass 1 (y = 3)");
		this.assertFloatEquals(f.(m)[1], 0, "iLine on mass 0 (y = 0): d = 0");
		m = MSSModel.fromPmpd(2, [[\mass, 1, 0.5, -0.1]]);
		// iSeg x1 y1 x2 y2 Pmax FN KN DN DT: under the segment, Fn = FN - KN depth
		m.pmpd(\iSeg, 0, 0, 0, 1, 0, 1, 0, 2, 0, 0);
		this.assertFloatEquals(f.(m)[1], 0.2, "iSeg normal force");
		this.assertFloatEquals(f.(m)[0], 0, "iSeg: no tangential force at rest");
		// iAmbient F.. Rnd.. D: F - D v
		m = MSSModel.fromPmpd(2, [[\mass, 1, 0, 0]]);
		m.masses[0][\v] = [1, 0];
		m.pmpd(\iAmbient, 0, 0.1, -0.2, 0, 0, 0.5);
		this.assertFloatEquals(f.(m)[0], -0.4, "iAmbient x");
		this.assertFloatEquals(f.(m)[1], -0.2, "iAmbient y");
		// 3D: iSphere cx cy cz R K -> P(K (R - r)) n; iPlane n p0 K -> K P(-depth) n;
		// iCylinder axis centre R K -> P(K (R - r)) radial
		m = MSSModel.fromPmpd(3, [[\mass, 1, 0, 0, 0.5], [\mass, 1, 0, 0, -0.5], [\mass, 1, 0.5, 0, 3]]);
		m.pmpd(\iSphere, 0, 0, 0, 0, 1, 0.5);
		this.assertFloatEquals(f.(m)[2], 0.25, "iSphere");
		m.pmpd(\iPlane, 1, 0, 0, 1, 0, 0, 0, 2);
		this.assertFloatEquals(f.(m, 1)[2], 1, "iPlane");
		m.pmpd(\iCylinder, 2, 0, 0, 1, 0, 0, 0, 1, 0.5);
		this.assertFloatEquals(f.(m, 2)[0], 0.25, "iCylinder radial");
		this.assertFloatEquals(f.(m, 2)[2], 0, "iCylinder: nothing along the axis");
		this.assertErrorMentions({ m.pmpd(\iCircle, 0, 0, 0, 1, 1) }, ["iCircle", "3D"], "iCircle is 2D");
		this.assertErrorMentions({ MSSModel.fromPmpd(2, [[\mass, 1, 0, 0], [\iMatrix, 0, 1, 0, 1, 0, 1, 2, 2, 5]]) },
			["iMatrix", "MSSController"], "iMatrix says why and what to do");
		this.assertErrorMentions({ m.pmpd(\iSphere, 5, 0, 0, 0, 1, 1) }, ["iSphere", "no mass"], "a missing mass");
	}

	// MSSController takes the control forms too: the unit commands of the model's
	// translation, and in a Score the model follows with the Id as a group.
	test_controller_sends_control_forms {
		var m = MSSModel.fromPmpd(1, [[\mass, \fix, 0, 1, 0], [\mass, \c, 1, 1, 1]]), c, ev;
		m.buffer = 0;
		SynthDef(\mssPmpdIds, { Out.kr(0, MSS1D.kr(m, capacity: (masses: 4, links: 0))) });
		c = MSSController(1000, m, defName: \mssPmpdIds);
		this.assertEquals(c.msgs(\mass, \c, 1, 2, 3).collect(_.drop(3)), [[\mass, 2, 3]], "mass Id mobile M X");
		this.assertEquals(c.msgs(\link, \s, \c, \fix, 0.1).collect(_.drop(3)),
			[[\pmpdLink, 1, 0, 0.1, 0, 1, -1e6, 1e6]], "link Id with Id ends: pmpdLink per pair");
		ev = c.scoreEvent(0, \mass, \c, 1, 2, 3);
		this.assertEquals([m.numMasses, m.group(\c)], [3, [1, 2]], "in a Score the model follows, the Id a group");
		c.scoreEvent(0, \link, \s, \c, \fix, 0.1);
		this.assertEquals([m.numXLinks, m.group(\s, \xLinks)], [2, [0, 1]], "two links, group s");
		c.scoreEvent(0, \mass, \c, 1, 1, 9);
		c.scoreEvent(0, \mass, \c, 1, 1, 10);
		this.assertEquals(m.numMasses, 4, "beyond capacity: refused, the model unchanged");
		this.assertException({ c.msgs(\mass, 1, \x) }, Error, "a symbol value is refused");
	}

	// pmpd's state setters before playing (pmpd_set.c, pmpd_various.c): setPos sets the
	// position and zeroes the velocity and force of its axes, addPos adds, setSpeed and
	// setForce replace, setFixed keeps M as -M, setMobile gives it back (M 0: 1); setPow is
	// an xlink's Pow; Xmin .. Zmax the bounds.
	test_state_setters_before_playing {
		var m = MSSModel.fromPmpd(2, [[\mass, \a, 1, 2, 1, 1], [\mass, \a, 0, 3, 0, 0], [\link, \l, 0, 1, 0.1]]), e = m.masses[0];
		e[\v] = [0.5, 0.5]; e[\f] = [0.25, 0.25];
		m.pmpd(\setPosY, 0, 4);
		this.assertEquals([e[\x], e[\v], e[\f]], [[1.0, 4.0], [0.5, 0.0], [0.25, 0.0]], "setPosY: Y only, v and f 0 there");
		m.pmpd(\setPos, \a, 2, 3);
		this.assertEquals([m.masses[1][\x], e[\v]], [[2.0, 3.0], [0.0, 0.0]], "setPos Id x y");
		m.pmpd(\addPosX, 0, 0.5);
		m.pmpd(\setSpeed, 0, 1, -1);
		m.pmpd(\setForceY, 0, 0.125);
		this.assertEquals([e[\x], e[\v], e[\f]], [[2.5, 3.0], [1.0, -1.0], [0.0, 0.125]], "addPosX, setSpeed, setForceY");
		this.assertEquals(m.masses[1][\m], -3.0, "a fixed control mass is -M");
		m.pmpd(\setMobile, 1);
		m.pmpd(\setFixed, 0);
		this.assertEquals([m.masses[1][\m], e[\m]], [3.0, -2.0], "setMobile, setFixed");
		m.pmpd(\setPow, \l, 2);
		this.assertEquals(m.xLinks[0][\xPow], 2.0, "setPow Id");
		m.pmpd(\Ymax, 7); m.pmpd(\Xmin, -7);
		this.assertEquals([m.maxBounds[1], m.minBounds[0]], [7, -7], "Ymax, Xmin");
		this.assertErrorMentions({ m.pmpd(\setPos, 0, 1) }, ["setPos", "2 value"], "setPos needs a value per axis");
		this.assertErrorMentions({ m.pmpd(\setPosZ, 0, 1) }, ["Z axis"], "no Z in 2D");
		this.assertErrorMentions({ m.pmpd(\setSpeedX, 0, \fast) }, ["setSpeedX", "argument 2", "fast"], "a symbol speed");
		this.assertErrorMentions({ m.pmpd(\setFixed, 5) }, ["setFixed", "no mass"], "a missing mass");
	}

	// everything MSSController takes is taken before playing: queries and reload do nothing
	// there (nobody to answer), integrator sets the model's
	test_every_controller_command_is_taken {
		var m = MSSModel.fromPmpd(1, [[\mass, 1, 0], [\testMass, \t, \posXSup, 1], [\massInfo], [\closestMass, 0.5],
			[\reload], [\integrator, \verlet, 2]]), refused;
		this.assertEquals([m.numMasses, m.integrator, m.substeps], [1, \verlet, 2], "queries ignored, integrator set");
		refused = MSSController.commandNames.reject { |name|
			var model = MSSModel(2), ok = true;
			model.addMass(1, [0, 0]); model.addMass(1, [1, 0]); model.addMass(0, [0, 1]);
			model.addPowerLink(0, 1); model.addInteractor(\circle, nil, [0, 0, 1, 0.1]);
			// the error says the message is unknown only if it is not taken at all
			try { model.pmpd(name, *MSSProtocol.commands[name] !? { [0, 1, 2, 0.5] } ?? { [\verlet] }) } { |e|
				ok = e.errorString.contains("unknown pmpd message").not };
			ok
		};
		this.assertEquals(refused, [], "no MSSController command is unknown to MSSModel.pmpd");
	}
}
