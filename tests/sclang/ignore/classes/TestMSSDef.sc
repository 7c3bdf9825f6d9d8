// MSSDef without a live server (its live behaviour: tests/live/mssdef.scd): the messages of
// a redefinition in a Score (the synth follows at its next block when the model fits its
// memory, keeps the old model when it does not: no reply comes back in a Score), an MSSDef
// in MSSRender, the name's methods and its errors.
TestMSSDef : UnitTest {
	// a model whose output is pos (a fixed mass heard at outlet 0), with numMasses masses
	*model { |pos, numMasses = 1|
		var m = MSSModel(1);
		m.addMass(0, pos);
		(numMasses - 1).do { |i| m.addMass(1, 10 + i) };
		m.outPos(0, 0);
		^m
	}

	// renders msgs (a Score's [time, msg] list) with one synth playing buffer 0 from time 0
	*renderWith { |model, events, duration = 0.2, capacity|
		var path = PathName.tmp +/+ "mss-def-test-%.wav".format(1000000.rand);
		var def = SynthDef(\mssDefTest, { Out.ar(0, MSS1D.ar(model, capacity: capacity, buffer: 0)) });
		var cond = Condition.new, ok, result, score;
		score = Score(model.bufferMessages(0).collect { |m| [0.0, m] }
			++ [[0.0, MSSRender.defMessage(def)], [0.0, [\s_new, \mssDefTest, 1000, 0, 0]]]
			++ events ++ [[duration, [\n_free, 1000]]]);
		MSSRender.renderScore(score, path, duration, 1, 48000, { |success| ok = success; cond.unhang });
		cond.hang;
		if(ok.not) { Error("NRT render failed").throw };
		result = MSSTestUtil.read(path)[0];
		File.delete(path);
		^result
	}

	test_score_redefinition_that_fits_is_followed {
		var a = this.class.model(0.25, 3), b = this.class.model(0.5, 2);
		var y = this.class.renderWith(a, MSSDef.messages(b, 0, 1).collect { |m| [0.1, m] });
		var at = (0.1 * 48000).asInteger;
		this.assertEquals(y[at - 64], 0.25, "before the redefinition: the first model");
		this.assertEquals(y[at + 128], 0.5, "from the block after it: the new model, reloaded in place");
	}

	test_score_redefinition_that_does_not_fit_keeps_the_old_model {
		var a = this.class.model(0.25, 1), b = this.class.model(0.5, 4);
		var y = this.class.renderWith(a, MSSDef.messages(b, 0, 1).collect { |m| [0.1, m] });
		this.assertEquals(y[7200], 0.25, "4 masses do not fit a synth made for 1: it plays the old model on");
		// with room for them (capacity), the same redefinition is followed
		y = this.class.renderWith(a, MSSDef.messages(b, 0, 1).collect { |m| [0.1, m] }, capacity: 4);
		this.assertEquals(y[7200], 0.5, "given the capacity, it is followed");
	}

	test_render_plays_the_current_definition {
		var m = MSSTestUtil.oscillatorModel(0.1), direct, named;
		MSSDef(\testRender, MSSTestUtil.oscillatorModel(0.2));
		MSSDef(\testRender, m);
		direct = MSSTestUtil.render({ MSS1D.ar(m) }, m, 0.05)[0];
		named = MSSTestUtil.render({ MSS1D.ar(MSSDef(\testRender)) }, MSSDef(\testRender), 0.05)[0];
		this.assertEquals(named, direct, "MSSRender of an MSSDef renders its current model");
		this.assert(MSSDef(\testRender).buffer.isKindOf(Buffer) and: { m.buffer === MSSDef(\testRender).buffer },
			"afterwards the model has the name's Buffer again");
		MSSDef(\testRender).free;
	}

	test_names_and_errors {
		var m = this.class.model(0.1, 2), def;
		def = MSSDef(\testNames, m);
		this.assert(MSSDef(\testNames) === def, "MSSDef(\\name) returns the definition");
		this.assert(MSSDef.all[\testNames] === def, "MSSDef.all holds it by name");
		this.assertEquals(def.numMasses, 2, "the model's methods answer through the name");
		this.assert(def.asMSSModel === m and: { m.buffer === def.buffer }, "its model plays from the name's Buffer");
		this.assertEquals(def.asControlInput, def.buffer.bufnum, "in Synth arguments: the Buffer number");
		this.assert(try { MSSDef(\testUndefined); false } { |e| e.errorString.contains("nothing is defined") },
			"an undefined name is an error naming it");
		this.assert(try { MSSDef(\testNames, 3); false } { |e| e.errorString.contains("not an MSSModel") },
			"a definition must be a model");
		MSSDef.clear;
		this.assert(MSSDef.all.isEmpty and: { def.isFreed } and: { m.buffer.isNil }, "clear frees every name");
	}
}
