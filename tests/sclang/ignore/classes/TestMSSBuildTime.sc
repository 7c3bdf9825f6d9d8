// The build-time stability check (MSSModel:stabilityBound): one pass, a true bound.
// It warns for a known-unstable model and stays silent for a stable one; its cost grows
// linearly with the model; it never calls a model stable that the precise estimate
// (MSSModel:stability, Lanczos) or an NRT render shows diverging.
TestMSSBuildTime : UnitTest {
	// Models of every kind the bound handles: 1D and 2D/3D links (at rest, under tension,
	// at zero length), uneven masses and stiffnesses, NLlinks of pow 1, dEnv, fixed masses.
	*models {
		^[
			{ MSSModel(1).string(12, mass: MSSModel.random(0.5, 2, 1), k: MSSModel.random(0.05, 0.3, 2), d: 0.002) },
			{ MSSModel(1).random(20, k: 0.2, mass: MSSModel.random(0.3, 3, 3), seed: 4, numFixed: 2) },
			{ MSSModel(2).membrane(4, 4, layout: \triangle, l0: 0.8, mass: MSSModel.random(0.5, 2, 5)) },
			{ MSSModel(2).string(8, l0: 0.5, kFlex: 0.05, dEnv: 0.01) },
			{ MSSModel(2).random(16, k: 0.1, seed: 6, numFixed: 3, extent: 3) },
			{ MSSModel(3).lattice(3, 3, 2, k: MSSModel.random(0.05, 0.2, 7), d: 0.01) },
			{ MSSModel(2).morph(6, [\circle, \line]) },
			{ var m = MSSModel(1).string(6); m.addNLLink(2, 5, 0.3, 0.01, 1); m },
			// 1D masses damped to the environment (dEnv, an MSS extension of pmpd~)
			{ var m = MSSModel(1).string(6, k: 0.05); m.setAll(\mass, m.structures.last, \dEnv, 0.3); m }
		].collect(_.value)
	}

	// Every K and D of the model times f (links and NLlinks).
	*scale { |m, f|
		m.links.do { |l| l[\k] = l[\k] * f; l[\d] = l[\d] * f };
		m.nlLinks.do { |l| l[\nlK] = l[\nlK] * f; l[\nlD] = l[\nlD] * f };
		m.masses.do { |e| e[\dEnv] = e[\dEnv] * f };
		^m
	}

	test_bound_is_above_the_precise_estimate {
		this.class.models.do { |m, i|
			var b = m.stabilityBound, st = m.stability;
			this.assert(b[\bound] >= (st[\muEff] - 1e-9),
				"model %: the bound % is at least the highest mode %".format(i, b[\bound], st[\muEff]));
			// at the bound's edge it claims stability: the precise estimate must agree
			this.class.scale(m, 3.98 / b[\bound]);
			b = m.stabilityBound; st = m.stability;
			this.assert(b[\stable], "model %: the bound proves it stable at 3.98 (%)".format(i, b[\message]));
			this.assert(st[\stable], "model %: and so does the precise estimate (%)".format(i, st[\message]));
			// where the precise estimate finds an unstable mode, the bound never says stable
			this.class.scale(m, 4.05 / st[\muEff]);
			b = m.stabilityBound; st = m.stability;
			this.assert(st[\stable].not, "model %: unstable at mu + 2 eta = 4.05 (%)".format(i, st[\message]));
			this.assert(b[\stable].not, "model %: the bound does not call it stable (%)".format(i, b[\message]));
		};
	}

	// Substeps and integrators change the limit the bound is compared with.
	test_bound_follows_substeps_and_integrator {
		var m = MSSTestUtil.oscillatorModel(6);
		this.assert(m.stabilityBound[\stable].not, "K 6: beyond 4");
		m.substeps = 2;
		this.assertFloatEquals(m.stabilityBound[\bound], 1.5, "2 substeps: K / 4", 1e-9);
		this.assert(m.stabilityBound[\stable] and: { m.stability[\stable] }, "and both call it stable");
		m = MSSTestUtil.oscillatorModel(3);
		m.integrator = \forestRuth;
		this.assert(m.stabilityBound[\stable].not and: { m.stability[\stable].not }, "Forest-Ruth's limit is 2.4756");
		m = MSSTestUtil.oscillatorModel(3.9);
		m.links[0][\d] = -0.01;
		this.assert(m.stabilityBound[\stable].not, "negative damping is never proven stable");
	}

	// NRT renders at the bound's edge: stable where it says so; a model the precise
	// estimate calls unstable diverges (so the comparison can fail).
	test_bound_against_renders {
		[[1, 3.98, false], [1, 4.1, true], [2, 3.98, false], [2, 4.2, true]].do { |c|
			var m, x, diverged, peak;
			m = if(c[0] == 1) { MSSModel(1).string(10, mass: MSSModel.random(0.5, 2, 8), k: MSSModel.random(0.1, 0.3, 9)) } {
				MSSModel(2).membrane(3, 3, l0: 0.9, mass: MSSModel.random(0.5, 2, 10))
			};
			m.masses.do { |e, i| if(e[\m] > 0) { e[\x][0] = e[\x][0] + (0.01 * sin(i * 1.7)) } };
			m.outPos(0, m.masses.detectIndex { |e| e[\m] > 0 });
			m.statusOutput = true;
			// the edge-stable case scaled by the bound, the unstable one by the precise estimate
			this.class.scale(m, if(c[2]) { c[1] / m.stability[\muEff] } { c[1] / m.stabilityBound[\bound] });
			m.minBounds = -1e30 ! 3; m.maxBounds = 1e30 ! 3;
			x = MSSTestUtil.render({ if(c[0] == 1) { MSS1D.ar(m) } { MSS2D.ar(m) } }, [m], 0.1, nil, 2);
			peak = x[0].abs.maxItem;
			diverged = (x[1].maxItem > 0) or: { peak > 100 };
			this.assertEquals(diverged, c[2], "%D at %: the render %".format(c[0], c[1], if(diverged) { "diverges" } { "stays bounded (peak %)".format(peak) }));
			if(diverged) {
				this.assert(m.stabilityBound[\stable].not, "%D at %: the bound does not call a diverging model stable".format(c[0], c[1]))
			} {
				this.assert(m.stabilityBound[\stable], "%D at %: the bound proves the bounded one stable".format(c[0], c[1]))
			}
		}
	}

	test_build_warns_only_when_not_proven_stable {
		var m = MSSTestUtil.oscillatorModel(5);
		m.buffer = 0;
		MSSNetwork.lastWarning = nil;
		SynthDef(\mssBuildTime, { Out.ar(0, MSS1D.ar(m)) });
		this.assert(MSSNetwork.lastWarning.notNil and: { MSSNetwork.lastWarning.contains("stability") },
			"K 5: a warning that points to m.stability (%)".format(MSSNetwork.lastWarning));
		m = MSSModel(2).membrane(16, 16);
		m.outPos(0, 20); m.buffer = 0;
		MSSNetwork.lastWarning = nil;
		SynthDef(\mssBuildTime, { Out.ar(0, MSS2D.ar(m)) });
		this.assert(MSSNetwork.lastWarning.isNil, "a stable membrane builds silently (%)".format(MSSNetwork.lastWarning));
	}

	// Seconds of this process's CPU time (Linux: /proc; elsewhere the wall clock): on a
	// loaded machine the wall clock of one run says more about the others than about us.
	*cpuTime {
		var stat = "/proc/%/stat".format(thisProcess.pid);
		if(File.exists(stat).not) { ^Main.elapsedTime };
		stat = "cat %".format(stat).unixCmdGetStdOut.split($ );
		^(stat[13].asInteger + stat[14].asInteger) / 100 // clock ticks of 10 ms
	}

	// The CPU time of one run of func, over enough runs for about 0.3 s in all.
	*timeOf { |func|
		var runs = 1, t0, t;
		while {
			t0 = this.cpuTime; runs.do { func.value }; t = this.cpuTime - t0;
			t < 0.3 and: { runs < 10000 }
		} { runs = runs * 4 };
		^t / runs
	}

	// The check is one pass: 4 times the masses cost at most about 6 times the time (CPU
	// time), and building the SynthDef of a 32 x 32 membrane costs far less than the
	// precise estimate.
	test_build_check_is_linear {
		var small = MSSModel(1).string(1024), large = MSSModel(1).string(4096), m, build, precise;
		var ts = this.class.timeOf({ small.stabilityBound }), tl = this.class.timeOf({ large.stabilityBound });
		this.assert(tl <= (6 * ts), "4 x the masses: % x the time (% s, % s)".format((tl / ts).round(0.1), ts, tl));
		m = MSSModel(2).membrane(32, 32); m.outPos(0, 40); m.buffer = 0;
		build = this.class.timeOf({ SynthDef(\mssBuildTime, { Out.ar(0, MSS2D.ar(m)) }) });
		precise = this.class.timeOf({ m.stability });
		this.assert(build < (precise / 5), "32 x 32 membrane: the SynthDef in % s, the precise estimate % s".format(
			build.round(1e-4), precise.round(1e-4)));
	}
}
