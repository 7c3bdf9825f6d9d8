// Integrators, precision, divergence choices (MSSModel's integrator, substeps, precision,
// onDiverge, statusOutput): header packing, argument checks, MSSModes' messages, and the
// agreement of MSSModel.stability with what MSS1D does (NRT renders on both sides of each
// integrator's limit).
TestMSSIntegrators : UnitTest {

	test_header_fields {
		var m = MSSTestUtil.oscillatorModel(0.1), a;
		a = m.asFloatArray;
		this.assertEquals(a.copyRange(12, 15).as(Array), [0, 1, 32, 0], "defaults: pmpd, 1 sub-step, float, mute");
		m.integrator = \forestRuth; m.substeps = 4; m.precision = 64; m.onDiverge = \clamp; m.statusOutput = true;
		a = m.asFloatArray;
		this.assertEquals(a.copyRange(12, 15).as(Array), [2, 4, 64, 6], "Forest-Ruth, 4, double, clamp + status");
		m.integrator = \verlet; m.onDiverge = \reset; m.statusOutput = false;
		this.assertEquals(m.asFloatArray.copyRange(12, 15).as(Array), [1, 4, 64, 1], "Verlet, reset");
	}

	test_bad_values {
		var m = MSSModel(1);
		[{ m.integrator = \rk4 }, { m.substeps = 0 }, { m.substeps = 65 }, { m.substeps = 1.5 },
			{ m.precision = 16 }, { m.onDiverge = \explode }].do { |f, i|
			var threw = false;
			try { f.value } { threw = true };
			this.assert(threw, "bad value % refused".format(i));
		};
		this.assertEquals(m.integrator, \pmpd, "unchanged");
	}

	test_status_output_adds_an_output {
		var m = MSSTestUtil.oscillatorModel(0.1), n;
		m.statusOutput = true;
		m.buffer = 0;
		SynthDef(\mssStatusOutTest, { n = MSS1D.ar(m).size; Out.ar(0, 0) });
		this.assertEquals(n, 2, "one outlet + the status");
	}

	test_modes_messages {
		var msgs = MSSModes.messages(3, 7, 5000, -60, 2);
		this.assertEquals(msgs, [[\b_alloc, 7, 8, 1], [\b_gen, 7, "mssModes", 3, 5000, -60, 2, 0]], "alloc, then the BufGen");
		this.assertEquals(MSSModes.messages(3, 7, 0, -200, 1, 1000).last.last, 1000, "the size cap raised");
		this.assertEquals(MSSModes.messages(3, 7, 0, -200, 1, 0, 0.01, 2).last, [\b_gen, 7, "mssModes", 3, 0, -200, 1, 0, 0.01, 2],
			"the scene's reduction: maxError and seconds appended");
		this.assertEquals(MSSModes.maxErrorFor((sceneError: 0.02)), 0.02, "maxError from the accuracy");
		this.assertEquals(MSSModes.maxErrorFor(nil), 1e-3, "by default -60 dB");
	}

	// MSSModel.stability (the theory) against MSS1D (measured): an oscillator K/M just
	// below and above each integrator's limit (x substeps^2), rendered offline.
	test_stability_estimate_agrees_with_renders {
		[[\pmpd, 1], [\verlet, 1], [\forestRuth, 1], [\forestRuth, 2]].do { |c|
			var limit = MSSModel.stabilityLimits[c[0]] * c[1].squared;
			[0.97, 1.03].do { |f|
				var m = MSSTestUtil.oscillatorModel(limit * f), x, early, late, grows;
				m.integrator = c[0]; m.substeps = c[1];
				x = MSSTestUtil.render({ MSS1D.ar(m) }, [m], 0.05).first;
				early = 1; // the start: x = 1, v = 0
				late = x.copyRange(x.size - 600, x.size - 1).abs.maxItem;
				// started at 1: bounded stays within a few units (the orbit of a stable step
				// near its limit is elongated); growing reaches the 1e6 bounds, or is muted
				// after it stopped being finite (zeros at the end)
				grows = (late > (1000 * early)) or: { late == 0 };
				this.assert(grows == m.stability[\stable].not,
					"% x%, K/M = % x limit: rendered %, estimate: %".format(c[0], c[1], f,
						if(grows) { "growing" } { "bounded" }, m.stability[\message]));
			}
		};
	}

	// Stability at the extremes (issue 18, item 4; the full grid: bench/stability_grid.scd,
	// bench/REPORT_stability.md), the smoke version: masses 1e-9, 1, 1e9, K 1 and 1e6, every
	// integrator in float and double. Nothing non-finite reaches the bus; for links (pow 1)
	// the estimate's verdict is what the render does (stable: bounded; unstable: muted or
	// held at the bounds), and the implicit scheme is stable and bounded in every cell. An
	// NLlink of pow 5: finite on the bus (the estimate's verdict is not checked: it leaves
	// NLlinks out, see the report).
	test_stability_grid_smoke {
		var rows = MSSTestUtil.stabilityGrid([1e-9, 1, 1e9], [1, 1e6], [1, 5], nil, nil);
		this.assertEquals(rows.size, 3 * 2 * 2 * 8, "every cell rendered");
		rows.do { |r|
			var what = "M %, K %, pow %, % %-bit".format(r[\mass], r[\k], r[\pow], r[\integrator], r[\precision]);
			this.assert(r[\finite], what ++ ": every sample on the bus finite");
			if(r[\pow] == 1) {
				this.assert(r[\stable] == (r[\outcome] == \bounded), what ++ ": estimate % and render %".format(
					if(r[\stable]) { "stable" } { "unstable" }, r[\outcome]));
				if(r[\integrator] == \implicit) { this.assert(r[\stable] and: { r[\outcome] == \bounded }, what ++ ": implicit stable") };
			};
		};
	}

	// \implicit: header code 3, and the model's messages end with the BufGen that makes
	// its factor on the server (load and every Score send them).
	test_implicit_messages {
		var m = MSSTestUtil.oscillatorModel(0.1), msgs;
		m.integrator = \implicit;
		this.assertEquals(m.asFloatArray[12], 3.0, "header: implicit");
		msgs = m.bufferMessages(5);
		this.assertEquals(msgs.last, [\b_gen, 5, "mssImplicit", 0], "the factor is made after the model is filled");
		this.assertEquals(m.bufferMessages(5, 1024, 9).last, [\b_gen, 5, "mssImplicit", 9], "the factor's size cap");
		this.assertEquals(msgs.first[0], \b_alloc, "allocated first");
		m.integrator = \pmpd;
		this.assert(m.bufferMessages(5).every { |msg| msg[0] != \b_gen }, "no BufGen for the other integrators");
	}

	// An oscillator rendered offline with the implicit scheme (the BufGen runs in the NRT
	// score): at K/M = 1000, 250 times pmpd's limit, it stays bounded and rings at the
	// trapezoidal rule's 2 atan(sqrt(K/M) / 2) per sample; at K/M = 0.01 too (both from a
	// least-squares fit of x[n+1] + x[n-1] = 2 cos(w) x[n]); the estimate calls both stable.
	test_implicit_renders_past_the_explicit_limit {
		[1000, 0.01].do { |k|
			var m = MSSTestUtil.oscillatorModel(k), x, num = 0, den = 0, w;
			m.integrator = \implicit;
			// (the file ends with a block of zeros after the synth: not part of the fit)
			x = MSSTestUtil.render({ MSS1D.ar(m) }, [m], 0.05).first.copyRange(0, 2299);
			(1 .. x.size - 2).do { |n| num = num + (x[n] * (x[n + 1] + x[n - 1])); den = den + (2 * x[n] * x[n]) };
			w = acos(num / den);
			this.assert(x.abs.maxItem <= 1.0001, "K/M %: bounded by its start (max %)".format(k, x.abs.maxItem));
			this.assert(x.abs.maxItem > 0.5, "K/M %: it rings".format(k));
			this.assertFloatEquals(w, 2 * atan(k.sqrt / 2), "K/M %: the trapezoidal frequency".format(k), 1e-4);
			this.assert(m.stability[\stable], "K/M %: the estimate agrees: %".format(k, m.stability[\message]));
		};
	}

	// MSSModel.stability for the implicit scheme against renders, where the stiff linear part
	// is beyond the explicit limit (a link K = 10: 2.5 times pmpd's 4) and an NLlink of pow 1
	// runs explicitly around it. The split step (half kick, trapezoid, half kick) of one mass
	// has the trace 2a - b kE (a = (1 - kI/4) / (1 + kI/4), b = 1 / (1 + kI/4)): stable iff
	// kE < 4 whatever kI, the explicit rest's own limit. At 0.97 x 4 the estimate says stable
	// and the render stays within its start, no divergence reported (status output 0); at
	// 1.03 x 4 both say it diverges: the render grows by 1.2 a step to the model's bounds
	// (1e6, where it stays finite: muted, status 1, only once it is not). pmpd's step is
	// unstable at K = 10 in both cases.
	test_implicit_stability_with_an_explicit_rest {
		[0.97, 1.03].do { |f|
			var m = MSSTestUtil.oscillatorModel(10), x, diverged;
			m.addNLLink(0, 1, 4 * f, 0, 1);
			m.integrator = \implicit; m.statusOutput = true;
			x = MSSTestUtil.render({ MSS1D.ar(m) }, [m], 0.05, nil, 2);
			diverged = (x[1].maxItem > 0) or: { x[0].abs.maxItem > 1000 };
			if(diverged.not) { this.assert(x[0].abs.maxItem <= 1.0001, "kE = % x 4: bounded by its start".format(f)) };
			this.assert(diverged == (f > 1), "kE = % x 4: the render %".format(f,
				if(diverged) { "reported a divergence" } { "ran without one" }));
			this.assert(m.stability[\stable] == diverged.not, "kE = % x 4: the estimate agrees: %".format(f,
				m.stability[\message]));
			if(diverged.not) { this.assert(x[0].abs.maxItem > 0.5, "kE = % x 4: it rings".format(f)) };
			m.integrator = \pmpd;
			this.assert(m.stability[\stable].not, "kE = % x 4: pmpd's step alone would not be stable".format(f));
		};
	}

	// The integrator unit command: one UGen's own scheme. The implicit model, switched to the
	// pmpd step by MSSController in the Score, rings at the pmpd step's 2 asin(sqrt(K) / 2)
	// instead of the trapezoidal 2 atan(sqrt(K) / 2) (they differ by 1.9e-4 here).
	test_integrator_command_per_ugen {
		var m = MSSTestUtil.oscillatorModel(0.01), fit, a, b;
		fit = { |x| var num = 0, den = 0;
			(1 .. x.size - 2).do { |n| num = num + (x[n] * (x[n + 1] + x[n - 1])); den = den + (2 * x[n] * x[n]) };
			acos(num / den) };
		m.integrator = \implicit;
		a = MSSTestUtil.render({ MSS1D.ar(m) }, m, 0.1)[0].copyRange(0, 4699);
		b = MSSTestUtil.render({ MSS1D.ar(m) }, m, 0.1, [[0.0, \integrator, \pmpd]])[0].copyRange(0, 4699);
		this.assertFloatEquals(fit.(a), 2 * atan(0.05), "implicit", 1e-6);
		this.assertFloatEquals(fit.(b), 2 * asin(0.05), "switched to pmpd's step", 1e-6);
		this.assertEquals(MSSController(1000, m, 0).msgs(\integrator, \forestRuth, 2),
			[[\u_cmd, 1000, 0, \integrator, 2, 2]], "names become codes");
	}
}
