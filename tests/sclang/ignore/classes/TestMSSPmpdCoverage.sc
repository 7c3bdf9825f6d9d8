// Every message of pmpd's objects (docs/pmpd-messages.tsv: the 303 selectors read from pmpd's
// source, and which objects take each) is accepted by MSS, on both paths a pmpd user takes:
// a playing model (MSSController: its commandNames, the server's command table
// MSSProtocol.commands, which bin/mss-pmpd sends too, and its own; or its methods)
// and MSSModel.pmpd (fromPmpd, bin/mss-pmpd's build), for every dimension whose object has it.
// A row may say "missing" in its third column: the test then checks that MSS indeed refuses
// it, so the list (and the guide made from it) never claims more or less than MSS does.
TestMSSPmpdCoverage : UnitTest {

	// [selector, objects, missing] rows of the list
	prRows {
		var path = "MSS_SOURCE_DIR".getenv +/+ "docs/pmpd-messages.tsv";
		^File.readAllString(path).split($\n).reject { |l| l.isEmpty or: { l[0] == $# } }.collect { |l|
			var f = l.split($\t);
			[f[0].asSymbol, f[1].split($ ), f[2] == "missing"]
		}
	}

	// the dimensions of the objects that take a message (~1 and c1: 1, ...)
	prDims { |objects| ^objects.collect { |o| o.last.digit }.asSet.asArray.sort }

	// The selector as MSS names it: pmpd's (bang) is the model's step (the clock input of
	// MSS1D.kr and MSSModel.pmpd(\bang)), (float) pmpd~'s float inlet.
	prName { |sel| ^sel.asString.replace("(", "").replace(")", "").asSymbol }

	// Known to MSSModel.pmpd for a model of dim: anything but "unknown pmpd message" (a
	// message with wrong arguments is known; zeros are not valid arguments for every one).
	prModelKnows { |name, dim|
		var m = MSSModel(dim), text;
		3.do { m.addMass(1, 0 ! dim) };
		m.addLink(0, 1, 0.1);
		text = try { m.pmpd(name, 0, 0, 0); "" } { |e| e.errorString };
		^text.contains("unknown pmpd message").not
	}

	// Known to a playing model: one of MSSController's commands (the server's command
	// table, and the language's own: setMassId ...), one of its methods (what it answers
	// from the server's replies: get, infosL ...), or the step itself (pmpd's bang: the
	// clock, trig:).
	prControllerKnows { |name|
		^name == \bang or: { MSSController.commandNames.includes(name) } or: { MSSController.findRespondingMethodFor(name).notNil }
	}

	test_the_list_is_complete {
		var rows = this.prRows;
		this.assertEquals(rows.size, 303, "303 selectors");
		this.assertEquals(rows.collect(_[0]).asSet.size, 303, "each once");
	}

	test_every_message_is_accepted {
		var wrong = List.new;
		this.prRows.do { |row|
			var sel = row[0], name = this.prName(sel), missing = row[2];
			var dims = this.prDims(row[1]);
			var known = this.prControllerKnows(name) and: { dims.every { |d| this.prModelKnows(name, d) } };
			if(known == missing) {
				wrong.add("% (%): %".format(sel, row[1].join(" "),
					if(missing) { "the list says missing, MSS accepts it" } { "not accepted" }))
			}
		};
		wrong.do(_.postln);
		this.assert(wrong.isEmpty, "every message of the list as it says (% wrong)".format(wrong.size));
	}
}
