// pmpd's control objects' structure messages (issue 17): delMass, delLink (by index or Id),
// setMassId, setLinkId, addL, setPosSpherical, in MSSModel.pmpd, MSSController (Score) and
// NRT; and pmpd's clock (MSS1D/2D/3D.kr with trig:). Expected values from pmpd's source
// (pmpd2d_core.c, pmpd3d_core.c: delMass removes the links with an end at the mass, then
// moves the later masses and links down one place, in order; delLink likewise; pmpd*_set.c:
// setMassId / setLinkId replace the Id, addL adds, setPosSpherical x = r cos t,
// y = r sin t cos p, z = r sin t sin p), worked out by hand; the clock against the
// harmonic oscillator's closed form (docs/pmpd-scenarios.md §S1).
TestMSSPmpdStructure : UnitTest {

	prError { |func| ^try { func.value; "" } { |e| e.errorString } }

	// five masses on the X axis at 0 .. 4, Ids a a b b c; links l: 0-1 1-2 2-3 3-4, l2: 0-4
	prFive { |dim|
		var pos = { |i| [i] ++ (0 ! (dim - 1)) };
		^MSSModel.fromPmpd(dim, [\a, \a, \b, \b, \c].collect { |id, i| [\mass, id, 1, 1 + i] ++ pos.(i) }
			++ (0 .. 3).collect { |i| [\link, \l, i, i + 1, 0.1 * (i + 1)] } ++ [[\link, \l2, 0, 4, 0.5]])
	}

	ends { |m| ^m.xLinks.collect { |x| [x[\m1], x[\m2]] } }

	test_delMass_keeps_pmpds_order {
		[1, 2, 3].do { |dim|
			var m = this.prFive(dim);
			m.pmpd(\delMass, 2);
			this.assertEquals(m.masses.collect { |e| e[\x][0] }, [0, 1, 3, 4].collect(_.asFloat), "%D: masses 3, 4 move down".format(dim));
			this.assertEquals(m.masses.collect(_[\m]), [1, 2, 4, 5].collect(_.asFloat), "%D: with their M".format(dim));
			this.assertEquals(this.ends(m), [[0, 1], [2, 3], [0, 3]], "%D: links 1-2, 2-3 gone, the rest re-pointed".format(dim));
			this.assertEquals(m.xLinks.collect(_[\xK]), [0.1, 0.4, 0.5].collect(_.asFloat), "%D: in order".format(dim));
			this.assertEquals([m.group(\a), m.group(\b), m.group(\c)], [[0, 1], [2], [3]], "%D: the Ids follow".format(dim));
			this.assertEquals([m.group(\l, \xLinks), m.group(\l2, \xLinks)], [[0, 1], [2]], "%D: link Ids follow".format(dim));
		};
	}

	test_delMass_and_delLink_of_an_Id {
		var m = this.prFive(2);
		m.pmpd(\delMass, \b); // masses 2 and 3
		this.assertEquals(m.masses.collect { |e| e[\x][0] }, [0, 1, 4].collect(_.asFloat), "every mass of the Id");
		this.assertEquals(this.ends(m), [[0, 1], [0, 2]], "what pmpd's one pass leaves");
		this.assertEquals(m.group(\b), [], "the Id is empty");
		m = this.prFive(3);
		m.pmpd(\delLink, \l);
		this.assertEquals(this.ends(m), [[0, 4]], "delLink Id: every link of the Id");
		m = this.prFive(1);
		m.pmpd(\delLink, 1);
		this.assertEquals(this.ends(m), [[0, 1], [2, 3], [3, 4], [0, 4]], "delLink index: the later ones move down");
		this.assertEquals(m.group(\l, \xLinks), [0, 1, 2], "and their Id");
		this.assert(this.prError({ m.pmpd(\delLink, 4) }).contains("no xlink"), "no xlink 4 any more");
		this.assert(this.prError({ m.pmpd(\delMass, 5) }).contains("no mass"), "no mass 5");
		this.assert(this.prError({ m.pmpd(\delMass, \nope) }).contains("no group"), "an unknown Id");
	}

	test_setMassId_setLinkId {
		var m = this.prFive(1);
		m.pmpd(\setMassId, 0, \z);
		this.assertEquals([m.group(\z), m.group(\a)], [[0], [1]], "index: the mass's Id is replaced");
		m.pmpd(\setMassId, \b, \a);
		this.assertEquals([m.group(\a), m.group(\b)], [[1, 2, 3], []], "Id: every mass of the Id");
		m.pmpd(\setLinkId, \l2, \l);
		this.assertEquals(m.group(\l, \xLinks), [0, 1, 2, 3, 4], "setLinkId Id");
		m.pmpd(\setLinkId, 0, \first);
		this.assertEquals([m.group(\first, \xLinks), m.group(\l, \xLinks)], [[0], [1, 2, 3, 4]], "setLinkId index");
		this.assert(this.prError({ m.pmpd(\setMassId, 0, 3) }).contains("symbol"), "the new Id is a symbol");
	}

	// a mass a binding reads is not deleted (MSS's rule; pmpd has no bindings); one before it
	// goes and the binding follows its mass
	test_bound_mass_is_not_deleted {
		var m = this.prFive(1);
		m.outPos(0, 4);
		this.assert(this.prError({ m.pmpd(\delMass, 4) }).contains("output binding"), "refused, says why");
		this.assertEquals(m.numMasses, 5, "nothing deleted");
		this.assert(this.prError({ m.pmpd(\delMass, \c) }).contains("output binding"), "by Id too");
		m.pmpd(\delMass, 0);
		this.assertEquals(m.outBindings[0][\mass], 3, "the binding follows");
	}

	// pmpd~'s links and NLlinks go with their mass too; parameter bindings follow their link
	// down, and one on a link that would go keeps the mass
	test_delMass_with_links_nllinks_and_parameters {
		var m = MSSModel(1);
		m.param(\stiff, 0.5);
		4.do { |i| m.addMass(1, i) };
		m.addLink(0, 1, 0.1);
		m.addLink(2, 3, \stiff);
		m.addNLLink(1, 2, 0.2);
		m.addPowerLink(0, 3, 0.3);
		this.assert(this.prError({ m.pmpd(\delMass, 3) }).contains("parameter"), "its link follows a parameter: refused");
		m.pmpd(\delMass, 0);
		this.assertEquals([m.numMasses, m.links.collect { |l| [l[\m1], l[\m2]] }, m.nlLinks.collect { |l| [l[\m1], l[\m2]] },
			m.numXLinks], [3, [[1, 2]], [[0, 1]], 0], "links 0-1 and the xlink 0-3 go; the rest moves down");
		this.assertEquals(m.paramBindings.collect { |b| [b[\field], b[\index]] }, [[\k, 0]], "the binding follows its link");
		m.pmpd(\delMass, 0);
		this.assertEquals([m.numMasses, m.links.size, m.nlLinks.size], [2, 1, 0], "the NLlink goes with mass 0 (was 1)");
	}

	test_addL_setPosSpherical {
		var m = this.prFive(2), x;
		x = m.xLinks[3];
		m.pmpd(\addL, 3, 0.25);
		this.assertFloatEquals(x[\xL0], 1.25, "addL i v");
		m.pmpd(\addL, \l2);
		this.assertFloatEquals(m.xLinks[4][\xL0], 8.0, "addL Id: + the length");
		m = this.prFive(1);
		m.pmpd(\addL, 0);
		this.assertFloatEquals(m.xLinks[0][\xL0], -1 + 1, "1D addL i: + x2 - x1 (pmpd_addL, Q-C2)");
		m = this.prFive(3);
		m.masses[1][\v] = [1, 1, 1];
		m.pmpd(\setPosSpherical, 1, 2, 0.5, 1.25);
		this.assertArrayFloatEquals(m.masses[1][\x], [2 * cos(0.5), 2 * sin(0.5) * cos(1.25), 2 * sin(0.5) * sin(1.25)],
			"x = r cos t, y = r sin t cos p, z = r sin t sin p", 1e-6);
		this.assertEquals(m.masses[1][\v], [0.0, 0.0, 0.0], "velocity 0");
		this.assert(this.prError({ this.prFive(2).pmpd(\setPosSpherical, 0, 1, 0, 0) }).contains("3D"), "3D only");
	}

	// pmpd's table form of addL (pmpd_addL, pmpd2d_addL, pmpd3d_addL): addL Id array K adds
	// K * array[n] to the L of the n-th link of the Id (index order) until the array ends;
	// addL offset array (pmpd2d's) adds array[i] to link offset + i until the array or the
	// links end. prFive's links: l 0 1 2 3, l2 4; here 1 and 3 join Id m.
	test_addL_table_form {
		var e1, e2; // (the errors taken first: an error caught inside assert's argument list upset sclang's frame)
		[1, 2, 3].do { |dim| this.prAddLTable(dim) };
		e1 = this.prError({ this.prFive(1).pmpd(\addL, \l, [1, \x]) });
		e2 = this.prError({ this.prFive(1).pmpd(\addL, 0.5, [1]) });
		this.assert(e1.contains("value 1"), "a symbol in the array is named");
		this.assert(e2.contains("offset"), "a fractional offset is refused");
	}

	prAddLTable { |dim|
		var m = this.prFive(dim), before, c, added;
		{
			m.pmpd(\setLinkId, 1, \m); m.pmpd(\setLinkId, 3, \m);
			before = m.xLinks.collect(_[\xL0]);
			m.pmpd(\addL, \l, [0.5, 0.25], 2);
			added = m.xLinks.collect(_[\xL0]) - before;
			this.assertArrayFloatEquals(added, [1.0, 0, 0.5, 0, 0], "%D: addL Id array K: links 0 and 2 of l".format(dim), 1e-6);
			before = m.xLinks.collect(_[\xL0]);
			m.pmpd(\addL, 3, [0.125, 0.375, 7]);
			added = m.xLinks.collect(_[\xL0]) - before;
			this.assertArrayFloatEquals(added, [0, 0, 0, 0.125, 0.375], "%D: addL offset array: links 3, 4, not past the last".format(dim), 1e-6);
			// MSSController: one addL per link, in a Score the model follows
			m.buffer = 0;
			m.outPos(0, 4);
			SynthDef(\mssPmpdAddL, { Out.kr(0, [MSS1D, MSS2D, MSS3D][dim - 1].kr(m)) });
			c = MSSController(1000, m, defName: \mssPmpdAddL);
			this.assertEquals(c.msgs(\addL, \m, [1, 2, 3], 0.5).collect(_.drop(3)), [[\addL, 1, 0.5], [\addL, 3, 1.0]],
				"%D: MSSController: one addL per link of the Id".format(dim));
			before = m.xLinks.collect(_[\xL0]);
			c.scoreEvents(0, \addL, \m, [1, 2]);
			this.assertArrayFloatEquals(m.xLinks.collect(_[\xL0]) - before, [0, 1, 0, 2, 0], "%D: a Score's model follows".format(dim), 1e-6);
		}.value
	}

	// MSSController: an Id becomes one command per mass, the last first; in a Score the model
	// follows as the server does
	test_controller_deletes_last_first {
		var m = this.prFive(1), c;
		m.buffer = 0;
		m.outPos(0, 4);
		SynthDef(\mssPmpdDel, { Out.kr(0, MSS1D.kr(m)) });
		c = MSSController(1000, m, defName: \mssPmpdDel);
		this.assertEquals(c.msgs(\delMass, \b).collect(_.drop(3)), [[\delMass, 3], [\delMass, 2]], "the last first");
		this.assertEquals(c.msgs(\setMassId, 0, \z), [], "setMassId: no server message");
		c.scoreEvent(0, \delMass, \a);
		this.assertEquals([m.numMasses, m.outBindings[0][\mass], this.ends(m)], [3, 2, [[0, 1], [1, 2]]], "the model follows");
		c.scoreEvent(0, \delMass, 2); // bound: the server refuses, so does the model
		this.assertEquals(m.numMasses, 3, "a bound mass stays");
		c.send(\setLinkId, 0, \w);
		this.assertEquals(m.group(\w, \xLinks), [0], "setLinkId changes the model");
	}

	// NRT: the server deletes: after delMass 2, index 3 is the mass that was 4 (the one the
	// output reads), so setPosX 3 moves the output
	test_delMass_in_nrt {
		var m = MSSModel.fromPmpd(1, (0 .. 4).collect { |i| [\mass, \p, 0, 1, i] } ++ [[\link, \l, 1, 2, 0.1]]), y;
		var block = 64 / 48000;
		m.stepOrder = \control;
		m.outPos(0, 4);
		y = MSSTestUtil.render({ K2A.ar(MSS1D.kr(m)) }, m, 40 * block,
			[[10.5 * block, \delMass, 2], [20.5 * block, \setPosX, 3, 10]])[0];
		this.assertEquals([y[15 * 64], y[30 * 64]], [4.0, 10.0], "the bound mass is index 3 after the deletion");
	}

	// pmpd's clock: with trig, one step per trigger (at most one per block); the S1
	// oscillator's position after n steps is MSSTestUtil.oscillator(n - 1)
	test_trigger_clock {
		var m = MSSTestUtil.oscillatorModel(0.1), every3, audio3, fast, plain;
		// a trigger rising in blocks r, r + 3, r + 6 ... (r: the trigger's phase, 0 .. 2): block
		// b's output (y[(b + 1) * 64], K2A) is after (b - r) div 3 + 1 steps, before r after none
		var check = { |y, what|
			var errs = (0 .. 2).collect { |r|
				(0 .. 120).collect { |b|
					var n = if(b < r) { 0 } { (b - r) div: 3 + 1 };
					(y[(b + 1) * 64] - if(n == 0) { 1.0 } { MSSTestUtil.oscillator(n - 1, 0.1) }).abs
				}.maxItem
			};
			this.assert(errs.minItem < 2e-6, "%: a step in every third block (max error %)".format(what, errs.minItem));
		};
		every3 = MSSTestUtil.render({ K2A.ar(MSS1D.kr(m, trig: Phasor.kr(0, 1, 0, 3) < 0.5)) }, m, 0.2)[0];
		check.(every3, "a control-rate trigger every 3 blocks");
		// an audio-rate trigger: the blocks it rises in step, once each
		audio3 = MSSTestUtil.render({ K2A.ar(MSS1D.kr(m, trig: Phasor.ar(0, 1, 0, 192) < 32)) }, m, 0.2)[0];
		check.(audio3, "an audio-rate trigger rising in every third block");
		fast = MSSTestUtil.render({ K2A.ar(MSS1D.kr(m, trig: Impulse.ar(3000))) }, m, 0.2)[0];
		plain = MSSTestUtil.render({ K2A.ar(MSS1D.kr(m)) }, m, 0.2)[0];
		this.assertEquals(fast, plain, "four triggers per block: one step per block, as without trig");
		this.assertEquals(MSSTestUtil.render({ K2A.ar(MSS1D.kr(m, trig: 0)) }, m, 0.05)[0].copyRange(64, 2000).asSet.as(Array),
			[1.0], "a trigger that never rises: the model never steps");
	}
}
