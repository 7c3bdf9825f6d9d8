// The planner (MSSPlan, MSSModel.plan, MSSString.plan, accuracy:): its predicted errors
// against independent references (the analytic eigenfrequencies of a fixed-end string,
// 2 sqrt(K/M) sin(j pi / (2 (N + 1))), and the closed forms of the pmpd step and of the
// trapezoidal rule for them; bench/REPORT_accuracy.md's measured Forest-Ruth error; NRT
// renders measured from the audio), that the plan meets the request, that the cheaper
// grid point does not, and that an impossible request says so.
TestMSSPlan : UnitTest {

	*stringModel { |n = 32, k = 0.25, d = 0|
		var m = MSSModel(1);
		m.string(n, 1, k, d);
		^m
	}

	// continuous-time omega (rad per step) of mode j of the fixed-end string
	*omega { |j, n, k = 0.25, mass = 1| ^2 * (k / mass).sqrt * sin(j * pi / (2 * (n + 1))) }

	// the undamped single-mode error of the pmpd step (2 n asin(w / 2n)) and of the
	// trapezoidal rule (2 n atan(w / 2n)) at n sub-steps, in cents (docs/pmpd-scenarios.md §S1)
	*analyticCents { |scheme, w, n|
		var wd = if(scheme == \implicit) { 2 * n * atan(w / (2 * n)) } { 2 * n * asin(w / (2 * n)) };
		^1200 * log2(wd / w)
	}

	test_mode_errors_match_closed_forms {
		var n = 32;
		[\pmpd, \verlet, \implicit].do { |scheme|
			[1, 2, 3, 4, 8].do { |sub|
				[1, 5, 16, 32].do { |j|
					var w = this.class.omega(j, n), e = MSSPlan.modeError(scheme, w.squared, 0, sub);
					this.assertFloatEquals(e[\cents], this.class.analyticCents(scheme, w, sub),
						"% x%, mode %: cents as the closed form".format(scheme, sub, j), within: 1e-6, report: false);
				}
			}
		};
		// the damped pmpd step: x[n+1] = (2 - mu - eta) x[n] - (1 - eta) x[n-1] (MSSModelUnits.sc's
		// header): decay -ln(1 - eta) / 2 per step against eta / 2
		[0.001, 0.01, 0.1].do { |eta|
			var e = MSSPlan.modeError(\pmpd, 0.3, eta, 1);
			this.assertFloatEquals(e[\t60], (eta / 2) / (log(1 - eta).neg / 2) - 1, "pmpd T60 error, eta %".format(eta), within: 1e-9);
			this.assertFloatEquals(e[\omega], acos((2 - 0.3 - eta) / (2 * (1 - eta).sqrt)), "pmpd damped frequency", within: 1e-12);
		};
		// Forest-Ruth: the top mode of string32 at 2 sub-steps, measured in bench/REPORT_accuracy.md: -7.46 cents
		this.assertFloatEquals(MSSPlan.modeError(\forestRuth, this.class.omega(32, 32).squared, 0, 2)[\cents], -7.46,
			"Forest-Ruth x2 as measured", within: 0.01);
		// stability limits (tests/engine/test_integrators.cpp measures them): 4, 4, 2.4756, none
		[[\pmpd, 4], [\verlet, 4], [\forestRuth, 2.4756]].do { |c|
			this.assert(MSSPlan.modeError(c[0], c[1] * 0.999)[\stable] and: { MSSPlan.modeError(c[0], c[1] * 1.001)[\stable].not },
				"% stable below mu = %, not above".format(c[0], c[1]));
			this.assert(MSSPlan.modeError(c[0], c[1] * 4 * 0.999, 0, 2)[\stable], "% x2: the limit x4".format(c[0]));
		};
		this.assert(MSSPlan.modeError(\implicit, 1e6, 0.1)[\stable], "implicit: stable at mu 1e6");
	}

	// The plan for a string: cheapest first, its predicted worst error equals the closed
	// form's over the modes up to upTo, and the cheaper grid point of the same scheme misses.
	test_string_plan_meets_and_cheaper_misses {
		var n = 32, m = this.class.stringModel(n), req = (cents: 5, upTo: 5000, modal: false), p, heard, worst, prev;
		p = m.plan(req);
		this.assert(p[\met], "met: %".format(p[\message]));
		this.assertEquals(p[\candidates].last[\integrator], p[\integrator], "the last candidate evaluated is the plan");
		heard = (1 .. n).select { |j| this.class.omega(j, n) * 48000 / 2pi <= 5000 };
		this.assertEquals(p[\numHeard], heard.size, "modes up to upTo");
		if([\pmpd, \verlet, \implicit].includes(p[\integrator])) {
			worst = heard.collect { |j| this.class.analyticCents(p[\integrator], this.class.omega(j, n), p[\substeps]) }
				.maxItem { |x| x.abs };
			this.assertFloatEquals(p[\predicted][\cents], worst, "predicted = closed form", within: 1e-6);
			this.assert(worst.abs <= 5, "closed form meets the request");
			prev = MSSPlan.substepGrid.select { |s| s < p[\substeps] }.last;
			prev !? {
				this.assert(heard.collect { |j| this.class.analyticCents(p[\integrator], this.class.omega(j, n), prev).abs }.maxItem > 5,
					"% x% (cheaper) would not meet it (closed form)".format(p[\integrator], prev))
			};
		};
		// every candidate cheaper than the plan misses the request (by the prediction)
		p[\candidates].drop(-1).do { |c|
			this.assert(c[\meets].not and: { c[\cost] <= p[\cost] }, "cheaper % x% %-bit misses".format(c[\integrator], c[\substeps], c[\precision]), report: false)
		};
		// the drift bound decides the precision: a minute of float rounding is about 1e-4
		p = m.plan((cents: 5, upTo: 5000, drift: 1e-8, modal: false));
		this.assert(p[\met] and: { p[\precision] == 64 }, "drift 1e-8: double (%)".format(p[\message]));
		p = m.plan((cents: 5, upTo: 5000));
		this.assert(p[\met] and: { p[\modal] }, "modal synthesis is a candidate for a linear model (%)".format(p[\message]));
	}

	test_impossible_request_says_so {
		var m = this.class.stringModel(32), p;
		p = m.plan((cents: 1e-9, modal: false));
		this.assert(p[\met].not, "1e-9 cents everywhere: not met");
		this.assert(p[\message].contains("no configuration meets"), "says so: %".format(p[\message]));
		this.assert(p[\reach][\cents] > 1e-9 and: { p[\reach][\cents] < 1e-3 }, "what the best reaches: %".format(p[\reach][\cents]));
		this.assert(p[\predicted][\stable], "the closest is stable");
		// a stiff link (K/M 400 between two masses: mu 800) with pmpd only, at most 4 sub-steps: nothing is stable
		m.links[5][\k] = 400;
		p = m.plan((cents: 100, integrators: [\pmpd], maxSubsteps: 4, modal: false));
		this.assert(p[\met].not and: { p[\predicted][\stable].not }, "unstable everywhere: %".format(p[\message]));
		this.assert(m.plan((cents: 1000, integrators: [\pmpd], modal: false))[\substeps] >= 15,
			"the stiff link needs 15 sub-steps or more with pmpd (sqrt(800) / 2 < n)");
		this.assertEquals(m.plan((cents: 1000, integrators: [\implicit], maxSubsteps: 1, modal: false))[\met], true,
			"the implicit scheme runs it at one sub-step");
	}

	// An NRT render of the top mode of a 16-mass string with the plan that accuracy:
	// chose, its frequency measured from the audio, against the analytic eigenfrequency:
	// within the request and as predicted; the cheaper grid point, rendered, misses it.
	test_render_meets_prediction {
		var n = 16, req = (cents: 5, upTo: 8000, modal: false, integrators: [\pmpd, \verlet, \forestRuth]), p, cheaper;
		var render = { |integrator, substeps, accuracy|
			var m = this.class.stringModel(n), x, wd;
			// the top mode's shape: a pure partial at its discrete frequency
			(1 .. n).do { |i| m.masses[i][\x] = [0.01 * sin(n * pi * i / (n + 1))] };
			m.outSpeed(0, 4, 1);
			if(accuracy.isNil) { m.integrator = integrator; m.substeps = substeps };
			x = MSSTestUtil.render({ MSS1D.ar(m, accuracy: accuracy) }, [m], 0.25).first;
			// the last block or two are silent (the synth freed): left out
			wd = this.class.crossingOmega(x.copyRange(64, x.size - 257));
			[1200 * log2(wd / this.class.omega(n, n)), m]
		};
		var measured = render.(nil, nil, req);
		p = MSSNetwork.lastPlan;
		this.assert(p[\met], "a plan: %".format(p[\message]));
		this.assertEquals([measured[1].integrator, measured[1].substeps], [p[\integrator], p[\substeps]], "MSS1D took the plan");
		this.assert(measured[0].abs <= 5, "rendered: % cents (<= 5)".format(measured[0]));
		this.assertFloatEquals(measured[0], p[\predicted][\cents], "rendered as predicted (% against %)".format(measured[0], p[\predicted][\cents]), within: 0.05);
		cheaper = MSSPlan.substepGrid.select { |s| s < p[\substeps] }.last;
		cheaper !? {
			var c = render.(p[\integrator], cheaper, nil)[0];
			this.assert(c.abs > 5, "% x% rendered misses it: % cents".format(p[\integrator], cheaper, c));
		};
	}

	*crossingOmega { |x|
		var first, last, count = 0;
		(1 .. x.size - 1).do { |s|
			if(x[s - 1] < 0 and: { x[s] >= 0 }) {
				var t = (s - 1) + (x[s - 1] / (x[s - 1] - x[s]));
				first = first ? t; last = t; count = count + 1;
			}
		};
		^2pi * (count - 1) / (last - first)
	}

	// MSSString.plan: the fundamental exact (the tuner), the overtones against the
	// continuous string of the same fundamental, f1 sqrt(lambda_j / lambda_1); the chosen
	// loops meet the request and the grid point below does not; the UGen takes the loops.
	test_regular_string_plan {
		var n = 64, f1 = 200, req = (cents: 1, upTo: 3000), p, loops, check, ugen;
		p = MSSString.plan(n, f1, inf, req, 0);
		this.assert(p[\met], p[\message]);
		loops = p[\loops];
		// undamped, closed forms: mu_j = mu_1 lambda_j / lambda_1, mu_1 = 4 sin^2(w / 2)
		check = { |l|
			var w = 2pi * f1 / (48000 * l), mu1 = 4 * sin(w / 2).squared, lam = { |j| sin(j * pi / (2 * (n + 1))).squared };
			(1 .. n).select { |j| f1 * (lam.(j) / lam.(1)).sqrt <= 3000 }.collect { |j|
				1200 * log2(2 * asin((mu1 * lam.(j) / lam.(1)).sqrt / 2) / (w * (lam.(j) / lam.(1)).sqrt))
			}
		};
		this.assertFloatEquals(check.(loops)[0], 0, "the fundamental is exact", within: 1e-9);
		this.assertFloatEquals(p[\predicted][\cents], check.(loops).maxItem { |x| x.abs }, "predicted = closed form", within: 1e-6);
		MSSPlan.substepGrid.select { |s| s < loops }.last !? { |below|
			this.assert(check.(below).abs.maxItem > 1, "loops % would not meet it".format(below))
		};
		SynthDef(\mssPlanString, { ugen = MSSString.ar(n, f1, inf, Impulse.ar(1), hfLoss: 0, accuracy: req); Out.ar(0, ugen) });
		this.assertEquals(ugen.asArray.first.source.inputs[1], loops, "MSSString.ar(accuracy:) builds with the plan's loops");
		this.assert(MSSString.plan(n, f1, 2, (cents: 1e-6, upTo: 20000))[\met].not, "impossible for the regular kernel: said");
	}

	// A T60 request: a damped oscillator (K 0.2, D 0.05 per unit mass: eta 0.05 per step).
	// pmpd's step at n sub-steps decays by -n ln(1 - eta/n) / 2 per step (its matrix's
	// determinant, (1 - eta/n)^n) against eta / 2: the closed form of the T60 error. The
	// rendered decay, measured from the audio (x[n+1] = a x[n] + b x[n-1] fitted by least
	// squares: r^2 = -b), is what was predicted, within the request; one sub-step fewer misses.
	test_t60_request_rendered {
		var k = 0.2, d = 0.05, req = (t60: 0.01, integrators: [\pmpd], modal: false), p, closed, measure;
		var model = { MSSModel.fromPmpd(1, [[\mass, 0, 0], [\mass, 1, 1], [\link, 0, 1, k, d], [\outPos, 0, 1, 1]]) };
		closed = { |n| (d / 2) / (n.neg * log(1 - (d / n)) / 2) - 1 };
		measure = { |m, accuracy|
			var x = MSSTestUtil.render({ MSS1D.ar(m, accuracy: accuracy) }, [m], 0.02).first.as(Array).keep(300);
			var s11 = 0, s12 = 0, s22 = 0, r1 = 0, r2 = 0, det, b;
			(2 .. x.size - 1).do { |i|
				var u = x[i - 1], w = x[i - 2];
				s11 = s11 + (u * u); s12 = s12 + (u * w); s22 = s22 + (w * w);
				r1 = r1 + (x[i] * u); r2 = r2 + (x[i] * w);
			};
			det = (s11 * s22) - (s12 * s12);
			b = ((s11 * r2) - (s12 * r1)) / det;
			// the measured decay per step against the continuous eta / 2
			(d / 2) / (log(b.neg).neg / 2) - 1
		};
		p = model.value.plan(req);
		this.assert(p[\met] and: { p[\substeps] == 3 }, "pmpd x3 is the first to meet 1 %: %".format(p[\message]));
		this.assertFloatEquals(p[\predicted][\t60], closed.(p[\substeps]), "predicted = closed form", within: 1e-9);
		this.assert(closed.(2).abs > 0.01, "x2 misses it (closed form %)".format(closed.(2)));
		[[p[\substeps], req], [2, nil]].do { |c|
			var m = model.value, e;
			if(c[1].isNil) { m.substeps = c[0] };
			e = measure.(m, c[1]);
			this.assertEquals(m.substeps, c[0], "rendered at % sub-steps".format(c[0]));
			this.assertFloatEquals(e, closed.(c[0]), "x%: rendered T60 error % as predicted %".format(c[0], e, closed.(c[0])), within: 2e-4);
			this.assert((e.abs <= 0.01) == (c[0] == p[\substeps]), "x%: rendered within 1 % only for the plan".format(c[0]));
		}
	}

	// NLlinks of pow != 1: the plan is for the linearisation at the current state. One mass
	// held by a cubic NLlink (K 0.1) displaced by e: its slope there is 3 K e^2, so the
	// predicted error is pmpd's closed form for mu = 3 K e^2; at rest (e = 0) the cubic
	// law has no slope, nothing vibrates, and the cheapest configuration is the plan.
	test_nonlinear_plan_is_the_linearisation {
		var e = 2, k = 0.1, m, p, mu = 3 * k * e.squared;
		m = MSSModel.fromPmpd(1, [[\mass, 0, 0], [\mass, 1, e], [\outPos, 0, 1, 1]]);
		m.addNLLink(0, 1, k, 0, 3);
		p = m.plan((cents: 1000, integrators: [\pmpd], maxSubsteps: 1, modal: false));
		this.assert(p[\linear].not and: { p[\linearisedAt] == \currentState }, "says it is the linearisation");
		this.assert(p[\message].contains("linearisation"), "and says so in the message");
		this.assertFloatEquals(p[\predicted][\cents], this.class.analyticCents(\pmpd, mu.sqrt, 1), "pmpd at mu = 3 K e^2", within: 1e-9);
		this.assertEquals(m.nlLinks.size, 1, "the model keeps its NLlink");
		this.assertEquals(m.links.size, 0, "and gets no link");
		m.masses[1][\x] = [0];
		this.assertEquals(m.plan((cents: 1, modal: false))[\numHeard], 0, "at rest: no mode");
	}

	// MSSModes(maxError:) end to end (issue 18, item 3): a damped string of 40 masses struck
	// at mass 12 (its initial state), heard at mass 5. One NRT score renders the network
	// (MSS1D, converged: the implicit scheme, second order in the damping too, at 64
	// sub-steps in double, so that it plays the continuous-time model that modal synthesis
	// plays, within 1e-3; Forest-Ruth's velocity kicks are first order in the link
	// damping: 0.056 at 8 sub-steps, 0.028 at 16), the full modal model
	// (every mode) and the model reduced by the scene (maxError 0.05 over 1 s), and writes
	// the reduced modes' Buffer (its header: the modes kept, the modes of the model, the
	// predicted error). Measured from the audio: the full modal model is the network, the
	// reduced one keeps fewer modes, and its relative RMS error against the network over
	// the second is at most maxError and close to the predicted error (within a factor of
	// 1.5: the dropped modes' cross terms over a finite time).
	test_scene_reduction_rendered {
		var m = MSSModel(1), msgs = List.new, dir = PathName.tmp, tag = 1000000.rand;
		var wav = dir +/+ "mss-scene-%.wav".format(tag), modesPath = dir +/+ "mss-scene-modes-%.wav".format(tag);
		var cond = Condition.new, ok = false, x, header, rel, net, full, reduced, maxError = 0.05, measured;
		m.string(40, 1, 0.1, 0.002);
		m.masses[12][\x][0] = 0.5;
		m.outPos(0, 5, 1);
		m.integrator = \implicit; m.substeps = 64; m.precision = 64;
		m.bufferMessages(0).do { |msg| msgs.add([0.0, msg]) };
		MSSModes.messages(0, 1, 0, -200, 1, 0, 0).do { |msg| msgs.add([0.0, msg]) };
		MSSModes.messages(0, 2, 0, -200, 1, 0, maxError, 1).do { |msg| msgs.add([0.0, msg]) };
		msgs.add([0.0, [\b_write, 2, modesPath, "wav", "float"]]);
		msgs.add([0.0, MSSRender.defMessage(SynthDef(\mssSceneReduction, {
			Out.ar(0, [MSS1D.ar(0, numOutputs: 1), MSSModal.ar(1, [], 1), MSSModal.ar(2, [], 1)]) }))]);
		msgs.add([0.0, [\s_new, \mssSceneReduction, 1000, 0, 0]]);
		msgs.add([1.0, [\n_free, 1000]]);
		MSSRender.renderScore(Score(msgs), wav, 1.0, 3, 48000, { |success| ok = success; cond.unhang });
		cond.hang;
		this.assert(ok, "rendered");
		if(ok.not) { ^this };
		x = MSSTestUtil.read(wav);
		header = MSSTestUtil.read(modesPath)[0].copyRange(0, 7);
		File.delete(wav); File.delete(modesPath);
		#net, full, reduced = x.collect { |c| c.copyRange(0, 47999).as(Array) };
		rel = { |a, b| ((a - b).squared.sum / b.squared.sum).sqrt };
		measured = rel.(reduced, net);
		"scene reduction rendered: % of % modes kept, predicted error %, measured % (against the full modal model %), full modal against the network %".format(
			header[2], header[5], header[7], measured, rel.(reduced, full), rel.(full, net)).postln;
		this.assert(header[5] == 40 and: { header[2] < header[5] } and: { header[2] > 0 },
			"reduced: % of % modes kept".format(header[2], header[5]));
		this.assert(rel.(full, net) < 1e-3, "the full modal model is the converged network: % relative".format(rel.(full, net)));
		this.assert(header[7] > 0 and: { header[7] <= maxError }, "predicted error % within maxError".format(header[7]));
		this.assert(measured <= maxError, "measured error % within maxError %".format(measured, maxError));
		this.assert((measured / header[7]).inclusivelyBetween(1 / 1.5, 1.5),
			"measured % against predicted %".format(measured, header[7]));
	}

	// The reduction by the scene as a candidate (issue 18): told how many modes MSSModes
	// (maxError) kept (sceneModes), the plan offers modal synthesis with that many, costed
	// by the cost model (MSSPlan.modalCost), beside the full modal candidate and the
	// network's; here it is the cheapest, and the plan says it is the scene's reduction and
	// its error bound (sceneError, default 1e-3). Without sceneModes, no such candidate;
	// sceneModes must be a positive Integer.
	test_scene_reduction_is_a_candidate {
		var m = this.class.stringModel(32), full, p, threw = false;
		full = m.plan((cents: 5, upTo: 5000));
		this.assert(full[\candidates].every { |c| c[\scene] != true }, "no scene candidate unless told");
		p = m.plan((cents: 5, upTo: 5000, sceneModes: 4, sceneError: 0.01));
		this.assert(p[\modal] == true and: { p[\scene] == true } and: { p[\numModes] == 4 }, "the scene's 4 modes: %".format(p[\message]));
		this.assertFloatEquals(p[\cost], MSSPlan.modalCost(4, 1, 1), "costed as 4 modes");
		this.assert(p[\cost] < full[\cost], "cheaper than the full modal plan (% modes)".format(full[\numModes]));
		this.assert(p[\message].contains("reduced by the scene") and: { p[\message].contains("0.01") }, "says so: %".format(p[\message]));
		try { m.plan((cents: 5, sceneModes: 0)) } { threw = true };
		this.assert(threw, "sceneModes 0 refused");
	}

	// Every mode above the Nyquist frequency (issue 18): one mass on a link of K/M = 1000
	// (omega = sqrt(1000) = 31.6 rad per step, i.e. 241.6 kHz at 48 kHz, far above 24 kHz).
	// Modal synthesis would play no mode (silence): it is no candidate, and the plan says
	// the model is silent at this rate (silent: true, and in the message), with the
	// lowest mode's frequency; the network schemes that are stable at K/M = 1000 (only the
	// implicit one at one sub-step) remain. An audible model (K/M = 0.01) is not silent.
	test_no_audible_mode_is_said {
		var m = MSSTestUtil.oscillatorModel(1000), p, fHz = 1000.sqrt * 48000 / 2pi;
		p = m.plan((cents: 50, sampleRate: 48000));
		this.assertEquals(p[\numHeard], 0, "no mode up to 24 kHz");
		this.assert(p[\silent] == true, "the plan says it is silent");
		this.assert(p[\modal] != true, "not modal synthesis with 0 modes");
		this.assert(p[\candidates].every { |c| c[\modal] != true }, "modal is no candidate");
		this.assert(p[\message].contains("no mode of the model is at or below 24000"), "the message says so: %".format(p[\message]));
		this.assert(p[\message].contains(fHz.round(0.1).asString), "with the lowest mode's frequency (% Hz)".format(fHz.round(0.1)));
		this.assertEquals(p[\integrator], \implicit, "the implicit scheme, the one stable at K/M = 1000 in one sub-step");
		this.assert(m.plan((cents: 50, modal: true, integrators: [\pmpd], maxSubsteps: 1))[\met].not,
			"pmpd alone at one sub-step: nothing meets (unstable), and modal is not offered");
		p = MSSTestUtil.oscillatorModel(0.01).plan((cents: 50));
		this.assert(p[\silent] == false and: { p[\numHeard] == 1 }, "K/M = 0.01: one audible mode, not silent");
	}

	// MSSString.ar(accuracy:) rendered: an (almost) undamped string of 64 at 200 Hz struck once, its
	// highest partial up to 3 kHz isolated by a narrow band-pass at the continuous string's
	// frequency for it (f1 sqrt(lambda_j / lambda_1)), its frequency measured from the audio
	// after the filter's own ringing has died: the error the plan predicted for it, within
	// the request; at the loops below the plan's, rendered, the error misses the request.
	test_regular_string_rendered {
		var n = 64, f1 = 200, req = (cents: 1, upTo: 3000), lam = { |j| sin(j * pi / (2 * (n + 1))).squared };
		var j = (1 .. n).select { |i| f1 * (lam.(i) / lam.(1)).sqrt <= 3000 }.last, fRef = f1 * (lam.(j) / lam.(1)).sqrt;
		// t60 1e6 s: undamped to the plan's and the render's resolution (the UGen ignores a
		// non-finite t60, inf, keeping its last finite value)
		var p = MSSString.plan(n, f1, 1e6, req, 0), predicted, render;
		predicted = { |l| var w = 2pi * f1 / (48000 * l), mu = 4 * sin(w / 2).squared * lam.(j) / lam.(1);
			1200 * log2(2 * asin(mu.sqrt / 2) / (w * (lam.(j) / lam.(1)).sqrt)) };
		render = { |loops, accuracy|
			var x = MSSTestUtil.render({
				BPF.ar(MSSString.ar(n, f1, 1e6, Impulse.ar(0) * 0.5, 0.13, 0.71, hfLoss: 0, loops: loops, accuracy: accuracy), fRef, 0.002)
			}, [], 1.5).first;
			// 48000 / 2pi * omega per sample
			1200 * log2(this.class.crossingOmega(x.copyRange(48000, x.size - 257)) * 48000 / 2pi / fRef)
		};
		this.assert(p[\met], p[\message]);
		this.assertFloatEquals(render.(1, req), predicted.(p[\loops]), "loops %: the partial at % Hz rendered as predicted".format(p[\loops], fRef.round(0.1)), within: 0.05);
		this.assert(predicted.(p[\loops]).abs <= 1, "within the request");
		MSSPlan.substepGrid.select { |s| s < p[\loops] }.last !? { |below|
			var c = render.(below, nil);
			this.assert(c.abs > 1, "loops % rendered misses it: % cents (predicted %)".format(below, c, predicted.(below)));
		};
	}

	// MSSPlan.plotFront (issue 18: the front drawn by the library). The data: with front:
	// true every candidate is evaluated (4 integrators x 8 sub-steps x 2 precisions) and the
	// choice is the one of the lazy search; the points are the plan's stable candidates, with
	// their predicted cost and |cents|; the chosen one is the cheapest that meets. The
	// picture: its size, not blank, the chosen point ringed in the chosen colour, a double
	// point filled with its integrator's colour.
	test_plot_front_draws_the_candidates_and_marks_the_plan {
		var m = MSSModel(1), req = (cents: 5, modal: false, maxSubsteps: 16), lazy, plan, pts, k, ok, path, image, lay;
		var colors = MSSPlan.frontColors, ink = 0, p, near, dbl;
		m.string(32, 1, 0.25, 0);
		lazy = m.plan(req.copy);
		plan = m.plan(req.copy.put(\front, true));
		this.assertEquals([plan[\integrator], plan[\substeps], plan[\precision]], [lazy[\integrator], lazy[\substeps], lazy[\precision]],
			"front: true leaves the choice as it is");
		this.assert(lazy[\candidates].size < plan[\candidates].size, "the lazy plan evaluates fewer candidates (% of %)".format(
			lazy[\candidates].size, plan[\candidates].size));
		this.assertEquals(plan[\candidates].size, 4 * 8 * 2, "every candidate evaluated");
		pts = MSSPlan.frontPoints(plan);
		this.assertEquals(pts.size, plan[\candidates].count { |c| c[\predicted][\stable] and: { c[\predicted][\cents].notNil } },
			"one point per stable candidate");
		pts.do { |q| var c = plan[\candidates].detect { |c| c[\integrator] == q[\integrator] and: { c[\substeps] == q[\substeps] }
				and: { c[\precision] == q[\precision] } };
			this.assert(c.notNil and: { c[\cost] == q[\cost] } and: { c[\predicted][\cents].abs == q[\error] },
				"point % x% %-bit is its candidate's cost and |cents|".format(q[\integrator], q[\substeps], q[\precision])) };
		// pmpd at n sub-steps: the error of a mode of mu falls as 1/n^2 (the analytic step) -> monotone
		k = MSSPlan.frontChosen(plan, pts);
		this.assert(k.notNil, "the plan is on the front");
		ok = pts.select { |q| q[\error] <= 5 };
		this.assertEquals(pts[k][\cost], ok.collect(_[\cost]).minItem, "the plan is the cheapest point within 5 cents");
		this.assert(pts[k][\error] <= 5, "the plan's point is within the request");
		path = PathName.tmp +/+ "mss-front-%.png".format(1000000.rand);
		MSSPlan.plotFront(plan, path, 400, 300);
		this.assert(File.exists(path), "the PNG is written");
		image = Image.open(path);
		this.assertEquals([image.width, image.height], [400, 300], "its size");
		(0, 2 .. 399).do { |x| (0, 2 .. 299).do { |y| var c = image.getColor(x, y);
			if(c.red + c.green + c.blue < 2.7) { ink = ink + 1 } } };
		this.assert(ink > 300, "it is not blank (% inked pixels of a quarter sample)".format(ink));
		lay = MSSPlan.frontLayout(plan, 400, 300);
		near = { |c, d| ((c.red - d.red).abs + (c.green - d.green).abs + (c.blue - d.blue).abs) < 0.2 };
		p = lay[\toPixel].(pts[k][\cost], pts[k][\error]);
		this.assert(near.(image.getColor(p.x.round.asInteger, p.y.round.asInteger), colors[\chosen]),
			"the plan's point is marked in the chosen colour");
		this.assert([0, 0.7854, 1.5708, 2.3562, 3.1416, 3.927, 4.7124, 5.4978].any { |a|
			near.(image.getColor((p.x + (8 * cos(a))).round.asInteger, (p.y + (8 * sin(a))).round.asInteger), colors[\chosen]) },
			"and ringed");
		dbl = pts.detect { |q| q[\precision] == 64 and: { q[\integrator] == \verlet } and: {
			lay[\toPixel].(q[\cost], q[\error]).dist(p) > 20 } };
		p = lay[\toPixel].(dbl[\cost], dbl[\error]);
		this.assert(near.(image.getColor(p.x.round.asInteger, p.y.round.asInteger), colors[\verlet]),
			"a double verlet point is filled with verlet's colour");
		image.free;
		File.delete(path);
		this.assert({ MSSPlan.plotFront(nil, path) }.try { |e| e.isKindOf(Error) } == true, "no plan: an error");
	}

	// The eigenvalue cache (MSSPlan.prEigenvalues): a second plan of the same model gives the
	// same plan; an edit to a link is a new key (the plan follows it: as a fresh model built
	// with the edit plans it).
	test_plan_cache_follows_edits {
		var make = { |k3|
			var m = MSSModel(1), r = 0.37;
			40.do { |i| r = (r * 3.7 * (1 - r)); m.addMass(1 + r, [0]) };
			m.addMass(0, [0]);
			40.do { |i| m.addLink(i, if(i == 39) { 40 } { i + 1 }, 0.05 + (0.01 * (i % 3)), 0) };
			(0, 4 .. 36).do { |i| m.addLink(i, 40, 0.02, 0) };
			m.links[3][\k] = k3;
			m
		};
		var m = make.(0.05), p1, p2, p3, fresh;
		MSSPlan.clearCache;
		p1 = m.plan((cents: 5, modal: false));
		p2 = m.plan((cents: 5, modal: false));
		this.assertEquals(p2[\message], p1[\message], "the same plan from the cache");
		this.assertEquals(p2[\candidates].collect { |c| c[\predicted][\cents] }, p1[\candidates].collect { |c| c[\predicted][\cents] },
			"the same predictions");
		m.links[3][\k] = 0.9;
		p3 = m.plan((cents: 5, modal: false));
		MSSPlan.clearCache;
		fresh = make.(0.9).plan((cents: 5, modal: false));
		this.assertEquals(p3[\message], fresh[\message], "after an edit: the plan of the edited model");
		this.assert(p3[\message] != p1[\message], "which differs from the first");
	}
}
