// Model files: a round trip keeps everything; a hand-written file loads.
TestMSSModelFile : UnitTest {
	path { ^PathName.tmp +/+ "mss-test-model-%.scd".format(1000000.rand) }

	*richModel {
		var m = MSSModel(2), list;
		m.param(\stiff, 0.2); m.param(\damp, 0.01);
		m.inGroup(\rim) { m.addMass(0, [0, 0]); m.addMass(0, [4, 0]) };
		m.addMass(1.5, [1, 0.1], 0.001, 0.0001, \body);
		m.addMass(1 / 3, [2, -0.2], group: \body);
		m.addMass(2, [3, 0.3], group: [\body, \tip]);
		m.masses[3][\v] = [0.01, -0.02]; m.masses[4][\f] = [0.5, 0.25];
		m.addLink(0, 2, \stiff -> 0.5, \damp, group: \springs);
		m.addLink(2, 3, 0.1, 0.001, 0.9, \springs);
		m.addLink(3, 4, 0.1 / 7, 0.002);
		m.addLink(4, 1, 0.3, 0, nil, \springs);
		m.pmpd(\setLCurrent, 1, 0.5);
		m.addNLLink(2, 4, 0.05, 0.001, 1.5, 1.2, 0.5, 3, \nl);
		m.inForce(0, 3, 0.5, 1); m.inPos(1, 0, 1);
		m.outPos(0, 3); m.outSpeed(1, 4, 2, 1); m.outSpeedNorm(2, 2, 0.5);
		m.pmpd(\minX, -10); m.pmpd(\maxY, 5.5);
		m.numInlets = 3; m.numOutlets = 4;
		list = m.tryPerform(\structures);
		list !? { list.add((kind: \string, dim: 2, masses: [0, 2, 3, 4, 1], mobile: [2, 3, 4], links: [0, 1, 2, 3],
			flexLinks: [], size: 3, borders: [\fixed, \fixed], mass: 1, k: 0.1, d: 0.001, kFlex: 0, group: \springs)) };
		^m
	}

	test_round_trip_keeps_everything {
		var m = this.class.richModel, path = this.path, r, text;
		m.write(path);
		r = MSSModel.read(path);
		this.assertEquals(r.asFloatArray, m.asFloatArray, "asFloatArray identical after a round trip");
		this.assertEquals(r.asFileString, m.asFileString, "the file of the loaded model is the same file");
		this.assertEquals(r.dim, 2, "dim");
		this.assertEquals(r.group(\body), [2, 3, 4], "groups");
		this.assertEquals(r.group(\springs, \links), [0, 1, 3], "link groups");
		this.assertEquals(r.group(\nl, \nlLinks), [0], "NLlink groups");
		this.assertEquals(r.paramNames, [\stiff, \damp], "params");
		this.assertEquals(r.paramBindings.size, 2, "parameter bindings");
		this.assertEquals([r.numInlets, r.numOutlets], [3, 4], "declared inlets and outlets");
		this.assertEquals(r.masses[3][\m], 1 / 3, "doubles are kept exactly");
		this.assertEquals(r.links[1][\lPrev], m.links[1][\lPrev], "lPrev");
		if(m.tryPerform(\structures).notNil) {
			this.assertEquals(r.structures.size, 1, "structures");
			this.assertEquals(r.structures[0][\mobile], [2, 3, 4], "structure fields");
			this.assertEquals(r.structures[0][\kind], \string, "structure kind");
		};
		text = File.readAllString(path);
		this.assert(text.split($\n).size > (m.numMasses + m.numLinks), "one element a line");
		File.delete(path);
	}

	// the nonlinear parts: tables (a number, an Array), xlinks, link life, interactors, mass
	// extras and own bounds, gravity, step order, the stepping scheme
	test_nonlinear_round_trip {
		var m = MSSModel(2), path = this.path, r, t0, t1;
		m.addMass(0, [0, 0]); m.addMass(1, [0.3, 0.4], group: \cloud); m.addMass(1, [-0.5, 0.2], group: \cloud);
		t0 = m.addTable(7); t1 = m.addTable([0, 0.1, 0.3]);
		m.addTabLink(0, 1, [t0, t1], 2, nil, 1, k: 0.5, morph: 0.25);
		m.inGroup(\contacts) { m.addContact(1, 2, 0.2, 0.01, 0.1, 1.5) };
		m.addHinge(0, 1, 2, 0.02, 0.001);
		m.linkLife(1, creep: 0.01, plastic: 0.5, breakLength: 3);
		m.xDamping(1, -0.01, 0.2);
		m.addInteractor(\circle, \cloud, [0, 0, 1, 0.01]);
		m.addInteractor(\ambient, nil, [0, 0.001, 0, 0, 0.01]);
		m.speedLimit(1, 0.05); m.overdamp(2, 3);
		m.massBounds(2, [-1, -inf], [1, 2]);
		m.gravity = [0, -0.0001]; m.stepOrder = \control;
		m.integrator = \verlet; m.substeps = 2; m.precision = 64;
		m.write(path);
		r = MSSModel.read(path);
		this.assertEquals(r.asFileString, m.asFileString, "the file of the loaded model is the same file");
		m.tableMessages(10); r.tableMessages(10); // the Array table gets a Buffer number in both
		this.assertEquals(r.asFloatArray, m.asFloatArray, "asFloatArray identical after a round trip");
		this.assertEquals(r.group(\contacts, \xLinks), [1], "xlink groups");
		this.assertEquals(r.masses[2][\max], [1.0, 2.0], "own bounds");
		this.assertEquals([r.stepOrder, r.integrator, r.substeps], [\control, \verlet, 2], "step order and scheme");
		File.delete(path);
	}

	test_one_dimensional_round_trip {
		var m = MSSModel.fromPmpd(1, [[\mass, 0, 0], [\mass, 1, 1], [\mass, 1, -0.5], [\link, 0, 1, 0.1, 0.001],
			[\link, 1, 2, 0.2, 0], [\NLlink, 0, 2, 0.3, 0, 3, -1], [\inForce, 0, 1, 1], [\outPos, 0, 2, 1], [\max, 100]]);
		var path = this.path;
		m.write(path);
		this.assertEquals(MSSModel.read(path).asFloatArray, m.asFloatArray, "1D round trip");
		File.delete(path);
	}

	test_hand_written_file_loads {
		var path = this.path, file, m, y;
		file = File(path, "w");
		file.write("// a hand-written oscillator\n(\ndim: 1,\nmasses: [\n\t(m: 0),\n\t(m: 1, x: [1])\n],\n"
			"links: [\n\t(m1: 0, m2: 1, k: 0.1, l0: 0)\n],\noutBindings: [\n\t(kind: 'pos', mass: 1)\n],\n"
			"groups: [\n\t['mobile', (masses: [1])]\n]\n)\n");
		file.close;
		m = MSSModel.read(path);
		this.assertEquals(m.asFloatArray, MSSTestUtil.oscillatorModel(0.1).asFloatArray, "a hand-written S1 oscillator = the built one");
		this.assertEquals(m.group(\mobile), [1], "its group");
		y = MSSTestUtil.render({ MSS1D.ar(m) }, m, 0.01)[0];
		this.assert((y[3] - MSSTestUtil.oscillator(3)).abs < 1e-6, "and it plays");
		File.delete(path);
	}

	test_bad_file_gives_a_clear_error {
		var path = this.path, file, error;
		file = File(path, "w"); file.write("[1, 2, 3]"); file.close;
		try { MSSModel.read(path) } { |e| error = e };
		this.assert(error.notNil and: { error.errorString.contains("not a model file") }, "not a model file");
		File.delete(path);
	}
}
