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
	// NLlink of pow 5: finite on the bus, and estimated stable only where it renders
	// bounded (the estimate counts NLlinks by their slope, MSSModel.nlStiffness).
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
			} {
				if(r[\stable]) { this.assert(r[\outcome] == \bounded, what ++ ": estimated stable, rendered %".format(r[\outcome])) };
			};
		};
	}

	// NLlinks in the stability estimate (issue 18): one mass M = 1 at x = 1 on an NLlink of
	// pow 3 to a fixed mass at 0 (rest length 0), no inputs. Its energy K / 4 bounds the
	// deformation by A = 1 (K A^4 / 4 <= K / 4), where the tangent slope is 3 K A^2 / M;
	// the estimate counts it times nlSafety(3) = 2.5 against each scheme's linear limit
	// (pmpd's step: 4, the Jury bound of x[n+1] = (2 - k) x[n] - x[n-1]), so pmpd is called
	// stable for K < 4 / 7.5 = 0.5333 and unstable above. At K = 1000 (slope 3000 per step)
	// every explicit render leaves the bounds, and the estimate must say unstable for every
	// integrator (the implicit scheme runs NLlinks explicitly), in stabilityBound too; at
	// K = 0.5 every scheme's limit but Forest-Ruth's (2.4756 / 7.5 = 0.33) holds and pmpd
	// renders bounded. Before, NLlinks of pow != 1 were left out: stable at any K.
	test_stability_counts_nllinks {
		var make = { |k, pow = 3|
			var m = MSSModel.fromPmpd(1, [[\mass, 0, 0], [\mass, 1, 1], [\outPos, 0, 1, 1]]);
			m.addNLLink(0, 1, k, 0, pow); m
		};
		var m, x, late, nl;
		nl = make.(1).nlStiffness.first;
		this.assertFloatEquals(nl[\amplitude], 1.0, "the deformation bound from the energy: 1");
		this.assertFloatEquals(nl[\slope], 3.0, "the tangent slope at it: 3 K");
		this.assertFloatEquals(nl[\k], 7.5, "counted at 2.5 times the slope");
		[\pmpd, \verlet, \forestRuth, \implicit].do { |s|
			m = make.(1000); m.integrator = s;
			this.assert(m.stability[\stable].not, "K 1000, pow 3, %: unstable (%)".format(s, m.stability[\message]));
			this.assert(m.stabilityBound[\stable].not, "K 1000, pow 3, %: not proven stable at build time".format(s));
		};
		m = make.(1000);
		x = MSSTestUtil.render({ MSS1D.ar(m) }, [m], 0.05).first;
		late = x.copyRange(x.size - 600, x.size - 1).abs.maxItem;
		this.assert((late == 0) or: { late >= 1e5 }, "K 1000, pow 3, pmpd: the render diverges (muted or at the bounds), late max %".format(late));
		// pmpd's threshold, K = 4 / (3 * 2.5)
		m = make.(0.5);
		this.assert(m.stability[\stable], "K 0.5: below 0.5333, stable");
		this.assert(m.stabilityBound[\stable], "K 0.5: proven at build time");
		m.integrator = \forestRuth;
		this.assert(m.stability[\stable].not, "K 0.5, Forest-Ruth: above 2.4756 / 7.5");
		m = make.(0.54);
		this.assert(m.stability[\stable].not, "K 0.54: above 0.5333, unstable");
		m = make.(0.5);
		x = MSSTestUtil.render({ MSS1D.ar(m) }, [m], 0.05).first;
		late = x.copyRange(x.size - 600, x.size - 1).abs.maxItem;
		this.assert(late <= 1.5, "K 0.5, pow 3, pmpd: the render stays bounded, late max %".format(late));
		// the energy of a velocity: at rest at e = 0 with v = 1, K A^4 / 4 = 1 / 2, A = 2^(1/4)
		m = MSSModel.fromPmpd(1, [[\mass, 0, 0], [\mass, 1, 0]]);
		m.addNLLink(0, 1, 1, 0, 3);
		m.masses[1][\v][0] = 1;
		this.assertFloatEquals(m.nlStiffness.first[\amplitude], 2 ** 0.25, "A from the kinetic energy");
		// at rest: no energy, no slope (pow 3); nlRange gives the deformation the inputs reach
		m.masses[1][\v][0] = 0;
		this.assert(m.nlStiffness.first.isNil, "at rest: no slope counted");
		this.assertFloatEquals(m.nlStiffness(2).first[\slope], 12.0, "nlRange 2: the slope 3 K 2^2");
		this.assert(m.stability(nlRange: 2)[\stable].not, "nlRange 2: unstable");
		// the gate bounds it: no force beyond lMax
		m = MSSModel.fromPmpd(1, [[\mass, 0, 0], [\mass, 1, 1]]);
		m.addNLLink(0, 1, 1000, 0, 3, 0, -0.01, 0.01);
		this.assertFloatEquals(m.nlStiffness.first[\amplitude], 0.01, "the gate's edge");
		// pow < 1 is left out, pow 1 is a link
		m = make.(1000, 0.5);
		this.assert(m.stability[\stable], "pow 0.5: left out");
		m = make.(5, 1);
		this.assert(m.stability[\stable].not, "pow 1, K 5: a link, above 4");
		// the planner refuses the schemes the estimate calls unstable
		m = make.(1000);
		m.plan((cents: 50)) !? { |p|
			if(p[\met]) {
				this.assert(p[\modal].not and: { ((3000 * 2.5) / p[\substeps].squared) < MSSModel.stabilityLimits[p[\integrator]] },
					"plan for K 1000, pow 3: enough sub-steps for the counted slope (% x%)".format(p[\integrator], p[\substeps]))
			}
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
