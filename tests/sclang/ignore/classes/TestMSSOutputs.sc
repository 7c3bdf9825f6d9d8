// pmpd's control outputs on the language side (issue 17): what MSSController sends for
// them (an Id as index ranges, a Buffer as its number, a test's keywords as codes), the
// refusals before anything is sent (an unknown Id, an Id in too many pieces, a table form
// without its Buffer or asked as a query), the protocol's description of each output
// (forms, elements, values per element from pmpd's list layouts), and MSSModel.pmpd
// taking them before a model plays. No server: the answers are tested live
// (tests/live/outputs.scd), in NRT (tests/mss-pmpd) and in the engine (engine.Outputs*).
TestMSSOutputs : UnitTest {

	prError { |func| ^try { func.value; "" } { |e| e.errorString } }

	prModel {
		var m = MSSModel(2);
		m.stepOrder = \control;
		m.pmpd(\mass, \a, 0, 1, 0, 0);   // 0
		m.pmpd(\mass, \a, 0, 1, 1, 0);   // 1
		m.pmpd(\mass, \b, 0, 1, 2, 0);   // 2
		m.pmpd(\mass, \a, 0, 1, 3, 0);   // 3
		m.pmpd(\link, \l, 0, 1, 0, 0);
		^m
	}

	test_arguments_for_the_server {
		var m = this.prModel, c = MSSController(1000, m, 0), cmd = { |...a| c.msgs(*a).collect(_.drop(3)) };
		this.assertEquals(cmd.(\massPosXL), [[\massPosXL]], "no argument: every mass");
		this.assertEquals(cmd.(\massPosXL, 2), [[\massPosXL, 2]], "an index");
		// a's masses 0, 1, 3: two runs of indices
		this.assertEquals(cmd.(\massPosXL, \a), [[\massPosXL, 0, 1, 3, 3]], "an Id as ranges");
		this.assertEquals(cmd.(\massesPosMean, \b), [[\massesPosMean, 2, 2]], "a statistic with an Id");
		this.assertEquals(cmd.(\linkPosL, \l), [[\linkPosL, 0, 0]], "an xlink Id");
		// an Id of the other kind of element: nothing selected (0 -1)
		this.assertEquals(cmd.(\massPosXL, \l), [[\massPosXL, 0, -1]], "an Id without masses");
		this.assertEquals(cmd.(\massPosXT, 7, \a), [[\massPosXT, 7, 0, 1, 3, 3]], "a table form: buffer, then the Id");
		this.assertEquals(cmd.(\testMassT, 7, \posXSup, 1), [[\testMassT, 7, MSSController.massTestCodes[\posXSup], 1]],
			"testMassT: buffer, then the keywords as codes");
		this.assertEquals(cmd.(\massDistance, 0, 3), [[\massDistance, 0, 3]], "massDistance i j");
		this.assertEquals(c.prDistancePairs([\a, \a]), [[0, 1], [0, 3], [1, 3]], "massDistance Id Id: each pair once");
		this.assertEquals(c.prDistancePairs([2, \a]), [[2, 0], [2, 1], [2, 3]], "massDistance i Id");
	}

	assertRefused { |func, words, what|
		var text = this.prError(func);
		this.assert(text.notEmpty and: { words.every { |w| text.contains(w) } }, "% (got: %)".format(what, text))
	}

	test_refusals_before_sending {
		var m = this.prModel, c = MSSController(1000, m, 0), many = MSSModel(1);
		this.assertRefused({ c.msgs(\massPosXL, \nobody) }, ["no group", "nobody"], "an unknown Id");
		this.assertRefused({ c.msgs(\massPosXT) }, ["needs the Buffer"], "a table form without its Buffer");
		this.assertRefused({ c.query(\massPosXT, [1], { }) }, ["writes a Buffer"], "a table form asked");
		this.assertRefused({ c.msgs(\massPosXL, \a, \b) }, ["numbers"], "a second symbol");
		// an Id in 20 separate runs: more than one command holds (16 ranges)
		40.do { |i| many.pmpd(\mass, if(i.even) { \even } { \odd }, 0, 1, i) };
		this.assertRefused({ MSSController(1000, many, 0).msgs(\massPosXL, \even) }, ["20 separate runs"],
			"an Id in too many pieces");
		this.assertRefused({ c.get(\massesPosition, nil, { }) }, ["no attribute"], "get: an unknown attribute");
	}

	test_the_protocol_describes_each_output {
		var spec = { |sel| MSSController.outputSpec(sel) };
		this.assertEquals([spec.(\massPosXL)[\output], spec.(\massPosXL)[\of], spec.(\massPosXL)[\width]],
			[\list, \masses, [1, 1, 1]], "massPosXL: one value per mass");
		// pmpd2d_list.c: massPosL x y per mass; linkEnd x1 y1 x2 y2; massPosNormL none in 1D
		this.assertEquals(spec.(\massPosL)[\width], [1, 2, 3], "the vector form");
		this.assertEquals(spec.(\massPosNormL)[\width], [0, 1, 1], "the norm: not in 1D");
		this.assertEquals(spec.(\massPosZL)[\width], [0, 0, 1], "Z: 3D only");
		this.assertEquals(spec.(\linkEndT)[\width], [2, 4, 6], "linkEndT: both ends");
		this.assertEquals(spec.(\linkEndXT)[\width], [2, 2, 2], "linkEndXT: x1, x2");
		this.assertEquals(spec.(\massPosSphericalT)[\width], [0, 0, 3], "spherical: 3D");
		this.assertEquals(spec.(\linkLength).atAll([\output, \width]), [\record, [1, 3, 4]], "linkLength: x1 - x2.. and the norm");
		this.assertEquals(spec.(\linksLengthSpeedYT).atAll([\output, \of]), [\table, \xLinks], "an older spelling");
		this.assertEquals(spec.(\testMassT)[\output], \testTable, "testMassT");
		this.assertEquals([\massesForecesMean, \massNumber, \massDistance].collect { |s| spec.(s)[\output] },
			[\mean, \number, \distance], "the other forms");
		this.assert(spec.(\setK).isNil and: { spec.(\massInfo).isNil }, "not outputs");
		// the counts of pmpd's families
		this.assertEquals(MSSProtocol.commands.count { |c| c[\output] == \list }, 70, "70 list outputs");
		this.assertEquals(MSSProtocol.commands.count { |c| c[\output] == \table }, 85, "84 T forms and linkEndForceNorm");
		this.assert(MSSController.queryNames.includes(\massPosXL) and: { MSSController.queryNames.includes(\massPosXT).not },
			"lists are queries, tables are not");
	}

	test_model_takes_outputs_before_playing {
		var m = this.prModel;
		m.pmpd(\massPosXL); m.pmpd(\massPosXT, 3, \a); m.pmpd(\get, \massesPos); m.pmpd(\infosL);
		this.assertEquals(m.numMasses, 4, "the outputs change nothing before the model plays");
	}
}
