// Physical units: tune a string to Hz and T60 and measure an NRT render; mode
// frequencies (analytic = numerical); stability estimate and the build-time warning.
TestMSSUnits : UnitTest {
	// A 1D string of n mobile masses between fixed ends, its structure Event, excited in
	// its fundamental's shape (so the fundamental dominates), heard at mass n div 3.
	*string { |n = 24, kind = \string|
		var m = MSSModel(1), s;
		m.addMass(0, 0);
		n.do { m.addMass(1, 0) };
		m.addMass(0, 0);
		(n + 1).do { |i| m.addLink(i, i + 1, 0, 0, 0) };
		s = (kind: kind, dim: 1, masses: (0 .. n + 1), mobile: (1 .. n), links: (0 .. n), flexLinks: [],
			size: n, borders: [\fixed, \fixed], mass: 1, k: 0, d: 0, kFlex: 0);
		n.do { |i| m.pmpd(\pos, i + 1, sin((i + 1) * pi / (n + 1))) };
		m.outPos(0, n div: 3);
		^[m, s]
	}

	// Frequency (Hz) from rising zero crossings, linearly interpolated, over the signal.
	*measureFreq { |y, sampleRate = 48000, from = 0|
		var times = List.new;
		(from + 1 .. y.size - 1).do { |i|
			if(y[i - 1] < 0 and: { y[i] >= 0 }) { times.add(i - 1 + (y[i - 1] / (y[i - 1] - y[i]))) }
		};
		^(times.size - 1) / (times.last - times.first) * sampleRate
	}

	// T60 (s) from a least-squares line through the log of the (parabolically
	// interpolated) positive peaks.
	*measureT60 { |y, sampleRate = 48000, from = 0|
		var ts = List.new, ls = List.new, n, mt, ml, slope;
		(max(from, 1) .. y.size - 2).do { |i|
			var a = y[i - 1], b = y[i], c = y[i + 1], p, peak;
			if(b > 0 and: { b > a } and: { b >= c }) {
				p = 0.5 * (a - c) / (a - (2 * b) + c);
				peak = b - (0.25 * (a - c) * p);
				ts.add((i + p) / sampleRate); ls.add(log(peak));
			}
		};
		n = ts.size; mt = ts.sum / n; ml = ls.sum / n;
		slope = (ts.collect { |t, i| (t - mt) * (ls[i] - ml) }.sum) / (ts.collect { |t| (t - mt).squared }.sum);
		^log(1000) / slope.neg
	}

	test_tuned_string_renders_at_pitch_and_t60 {
		[[110, 1.0, 1], [220, 0.8, 1], [440, 0.6, 1], [1760, 0.5, 2]].do { |spec|
			var freq, t60, loops, m, s, result, y, f, cents, t, err;
			#freq, t60, loops = spec;
			#m, s = this.class.string(24);
			result = m.tune(freq, t60, s, 48000, loops);
			this.assertFloatEquals(result[\freq], freq, "% Hz: the model computes back its target".format(freq), 1e-6);
			this.assert(m.stability(48000, loops)[\stable], "% Hz, loops %: stable".format(freq, loops));
			y = MSSTestUtil.render({ MSS1D.ar(m, loops: loops) }, m, 1.0)[0];
			f = this.class.measureFreq(y);
			cents = 1200 * log2(f / freq);
			t = this.class.measureT60(y, 48000, 480);
			err = (t / t60) - 1;
			"TestMSSUnits: % Hz (loops %): measured % Hz, % cents; T60 % s measured % s (% percent)".format(
				freq, loops, f.round(1e-4), cents.round(1e-6), t60, t.round(1e-6), (err * 100).round(1e-4)).postln;
			this.assert(cents.abs < 1, "% Hz within 1 cent (% cents)".format(freq, cents.round(1e-4)));
			this.assert(err.abs < 0.05, "% Hz: T60 % s within 5 percent (measured %)".format(freq, t60, t.round(1e-4)));
		}
	}

	test_loops_and_control_rate_step_rates {
		var m, s, r;
		#m, s = this.class.string(24);
		r = m.tune(220, 1, s, 48000, 2);
		this.assertFloatEquals(r[\stepRate], 96000, "loops 2: 96000 steps per second");
		// the same K and D at loops 1 sound about an octave lower
		this.assertFloatEquals(m.frequencies(s, 48000, 1).first / 220, 0.5, "loops 1: half the frequency", 1e-3);
		r = m.tune(10, 1, s, 48000, rate: \control);
		this.assertFloatEquals(r[\stepRate], 750, ".kr: sampleRate / 64 steps per second");
		this.assertFloatEquals(r[\freq], 10, ".kr: tuned to 10 Hz", 1e-6);
	}

	test_analytic_and_numerical_modes_agree {
		var m, s, a, b;
		#m, s = this.class.string(20);
		m.tune(300, 2, s);
		a = m.frequencies(s);
		s[\kind] = \collection; // no longer recognised: the numerical path
		b = m.frequencies(s);
		this.assertEquals(a.size, 20, "20 modes");
		this.assert((a - b).abs.maxItem < 1e-6, "analytic and Lanczos mode frequencies agree (max % Hz)".format((a - b).abs.maxItem));
		this.assertFloatEquals(m.modes(s).first[\t60], 2, "fundamental T60", 1e-6);
		// S3: the fixed-fixed modes are (4K/M) sin^2(k pi / (2(N + 1)))
		this.assertFloatEquals(m.modes(s)[3][\mu], 4 * m.links[0][\k] * sin(4 * pi / 42).squared, "mu_4 as S3", 1e-12);
	}

	// The eigen solver behind modes and plan (issue 18, item 5: made faster). The QL
	// tridiagonal solver against the closed form of the discrete Laplacian, 2 - 2 cos(k pi /
	// (n + 1)), including its lowest (graded: 1e-4 of the top); a split tridiagonal (zero
	// off-diagonals) with a double eigenvalue. Lanczos with partial reorthogonalisation
	// against the full one (every step against every vector) and against the closed form of
	// a uniform membrane's modes (double eigenvalues: (p, q) and (q, p)) computed
	// numerically: every eigenvalue, each as often as it occurs, to 1e-12 of the top.
	test_eigen_solvers {
		var lap = (1 .. 300).collect { |k| 2 - (2 * cos(k * pi / 301)) }, got, m, s, op, full, partial, exact, w = 9;
		got = MSSModel.tridiagonalEigenvalues(2 ! 300, -1 ! 299);
		this.assert(((got - lap).abs / lap).maxItem < 1e-9, "QL: the Laplacian's 300 eigenvalues, relative %".format(((got - lap).abs / lap).maxItem));
		// [[3, 0.5], [0.5, 2]] (2.5 -+ sqrt(0.5)), then 2, 2 and 1e-6 on their own
		got = MSSModel.tridiagonalEigenvalues([3, 2, 2, 2, 1e-6], [0.5, 0, 0, 0]);
		this.assert((got - ([2, 2, 1e-6] ++ [2.5 - 0.5.sqrt, 2.5 + 0.5.sqrt]).sort).abs.maxItem < 1e-14, "QL: split, a double eigenvalue: %".format(got));
		m = MSSModel(1); m.membrane(w, w, 1, 0.2, 0);
		s = (kind: \collection, masses: Array.series(m.masses.size), links: Array.series(m.links.size), flexLinks: []);
		op = m.prOperator(s, 1, 0);
		full = m.prLanczos(op, 400, true); partial = m.prLanczos(op, 400);
		exact = (1 .. w).collect { |p| (1 .. w).collect { |q| 4 * 0.2 * (sin(p * pi / (2 * (w + 1))).squared + sin(q * pi / (2 * (w + 1))).squared) } }.flat.sort;
		this.assertEquals(partial.size, w * w, "every mode");
		this.assert((partial - exact).abs.maxItem < (1e-12 * exact.last), "partial reorthogonalisation: the membrane's modes, each as often as it occurs (max %)".format((partial - exact).abs.maxItem));
		this.assert((partial - full).abs.maxItem < (1e-12 * exact.last), "partial and full reorthogonalisation agree (max %)".format((partial - full).abs.maxItem));
		// a random 1D network of 120 masses
		thisThread.randSeed = 3;
		m = MSSModel(1);
		120.do { |i| m.addMass(0.5 + 1.0.rand, i) };
		119.do { |i| m.addLink(i, i + 1, 0.01 + 0.2.rand, 0, 0) };
		120.do { m.addLink(120.rand, 120.rand, 0.05.rand, 0, 0) };
		m.addMass(0, 0); m.addLink(120, 0, 0.1, 0, 0);
		s = (kind: \collection, masses: Array.series(m.masses.size), links: Array.series(m.links.size), flexLinks: []);
		op = m.prOperator(s, 1, 0);
		full = m.prLanczos(op, 400, true); partial = m.prLanczos(op, 400);
		this.assert(partial.size == 120 and: { (partial - full).abs.maxItem < (1e-12 * full.last) },
			"random network: partial and full agree (max %)".format((partial - full).abs.maxItem));
	}

	test_ring_and_membrane {
		var m = MSSModel(1), n = 16, s, f, w = 5, h = 4, mem, ms;
		n.do { m.addMass(1, 0) };
		n.do { |i| m.addLink(i, (i + 1) % n, 0.1, 0, 0) };
		s = (kind: \ring, masses: (0 .. n - 1), mobile: (0 .. n - 1), links: (0 .. n - 1), flexLinks: [], borders: [\looped]);
		m.tune(200, nil, s);
		f = m.frequencies(s);
		this.assertFloatEquals(f[0], 200, "ring tuned (the translation mode is left out)", 1e-6);
		this.assertFloatEquals(f[1], 200, "ring modes come in pairs", 1e-6);
		s[\kind] = \collection; s[\borders] = nil;
		this.assertFloatEquals(m.frequencies(s)[0], 200, "ring: numerical agrees", 1e-6);
		// a fixed-edge membrane of 5 x 4 mobile masses: mu = mu_x + mu_y
		mem = MSSModel(1);
		ms = Array.fill2D(h + 2, w + 2, { |y, x| mem.addMass(if(x == 0 or: { y == 0 } or: { x == (w + 1) } or: { y == (h + 1) }) { 0 } { 1 }, 0) });
		(h + 2).do { |y| (w + 2).do { |x|
			if(x <= w and: { y > 0 } and: { y <= h }) { mem.addLink(ms[y][x], ms[y][x + 1], 0.1, 0, 0) };
			if(y <= h and: { x > 0 } and: { x <= w }) { mem.addLink(ms[y][x], ms[y + 1][x], 0.1, 0, 0) };
		} };
		s = (kind: \membrane, masses: ms.flat, mobile: ms.flat.select { |i| mem.masses[i][\m] > 0 },
			links: (0 .. mem.links.size - 1), flexLinks: [], size: [w + 2, h + 2], borders: \fixed ! 4);
		this.assertEquals(mem.links.size, (w * (h + 1)) + (h * (w + 1)), "membrane links");
		mem.tune(150, 1, s);
		f = mem.frequencies(s);
		s[\kind] = \collection;
		this.assert((mem.frequencies(s) - f).abs.maxItem < 1e-6, "membrane: analytic = numerical");
		this.assertFloatEquals(f[0], 150, "membrane tuned", 1e-6);
	}

	test_2d_string_under_tension {
		var m = MSSModel(2), s, f;
		m.addMass(0, [0, 0]); 10.do { |i| m.addMass(1, [i + 1, 0]) }; m.addMass(0, [11, 0]);
		11.do { |i| m.addLink(i, i + 1, 0.1, 0, 0.5) };
		s = (kind: \string, masses: (0 .. 11), mobile: (1 .. 10), links: (0 .. 10), flexLinks: [], borders: [\fixed, \fixed]);
		m.tune(220, 1, s);
		f = m.modes(s);
		this.assertFloatEquals(f[0][\freq], 220, "2D: the lowest (transverse) mode tuned", 1e-6);
		this.assertFloatEquals(f[0][\t60], 1, "2D: mass dEnv gives the T60", 1e-6);
		this.assert(m.masses[1][\dEnv] > 0, "2D damps through dEnv");
	}

	test_stability {
		var m, s, st;
		#m, s = this.class.string(24);
		// 1760 Hz at loops 2 (stable), then the same K and D run one step per sample: unstable
		m.tune(1760, 0.5, s, 48000, 2);
		m.links.do { |l| l[\k] = l[\k] * 4; l[\d] = l[\d] * 2 };
		st = m.stability;
		this.assert(st[\stable].not, "1760 Hz with 24 masses at loops 1 is unstable (%)".format(st[\message]));
		this.assert(st[\muEff] >= 4 and: { st[\bound] >= st[\muEff] }, "Gershgorin bound above the estimate");
		this.assertEquals(st[\loopsNeeded], 2, "it needs 2 sub-steps");
		this.assert(st[\message].contains("loops"), "the message says what to do");
		// the same physical model with 2 sub-steps: K / 4, D / 2
		m.links.do { |l| l[\k] = l[\k] / 4; l[\d] = l[\d] / 2 };
		st = m.stability(48000, 2);
		this.assert(st[\stable], "K / 4 and D / 2 are stable");
		// (not exactly: the frequency warping differs, by about w^2 / 24)
		this.assertFloatEquals(m.frequencies(s, 48000, 2).first / 1760, 1, "and play nearly the same pitch at loops 2", 0.01);
		// exact bound of a single oscillator: K / M + 2 D / M < 4
		m = MSSModel.fromPmpd(1, [[\mass, 0, 0], [\mass, 1, 1], [\link, 0, 1, 3.9, 0]]);
		this.assert(m.stability[\stable], "K 3.9 D 0: stable");
		m.links[0][\d] = 0.1;
		this.assert(m.stability[\stable].not, "K 3.9 D 0.1: 3.9 + 0.2 >= 4, unstable");
		m.links[0][\d] = 0.04;
		this.assert(m.stability[\stable], "K 3.9 D 0.04: 3.98 < 4, stable");
	}

	// issue 18: tune is exact where a stable split of the loss exists (in 1D the part the link
	// dampers cannot carry goes to the masses' dEnv), else gives the nearest stable setting
	// and says so; measured from NRT renders, not only from the coefficients
	test_tune_is_exact_or_honestly_limited {
		var m, s, r, st, y, f, t, check;
		check = { |what, freq, t60, loops = 1, seconds = 1.0, from = 480|
			y = MSSTestUtil.render({ MSS1D.ar(m, loops: loops) }, m, seconds)[0];
			f = this.class.measureFreq(y, 48000, from);
			t = this.class.measureT60(y, 48000, from);
			"TestMSSUnits: %: measured % Hz (% cents), T60 % s (% percent)".format(what, f.round(1e-4),
				(1200 * log2(f / freq)).round(1e-4), t.round(1e-5), ((t / t60 - 1) * 100).round(1e-4)).postln;
			this.assert((1200 * log2(f / freq)).abs < 1, "%: plays % Hz for % Hz".format(what, f, freq));
			this.assert((t / t60 - 1).abs < 0.01, "%: T60 % s for % s".format(what, t, t60));
		};
		// 24 masses at 1760 Hz and loops 1: above the limit; it plays the highest stable freq
		#m, s = this.class.string(24);
		r = m.tune(1760, 0.5, s, 48000, 1);
		st = m.stability;
		this.assert(r[\limited] and: { st[\stable] }, "1760 Hz on 24 masses: limited and stable (%)".format(st[\message]));
		this.assert(r[\freq] < 1760 and: { r[\freq] > 800 }, "it plays the highest stable freq (% Hz)".format(r[\freq]));
		this.assertFloatEquals(r[\t60], 0.5, "with the T60 asked", 1e-6);
		this.assert(st[\muEff] > 3.9, "at the edge of stability (mu + 2 eta = %)".format(st[\muEff]));
		check.("24 masses, 1760 Hz (limited)", r[\freq], 0.5);
		// 256 masses at 41.2 Hz, T60 1 s (the issue's first string): the links carry part of
		// the loss, dEnv the rest; exact, stable, not limited
		#m, s = this.class.string(256);
		m.outPos(0, 37); // near where the issue heard it (0.13), the fundamental well above the rest
		r = m.tune(41.2, 1, s);
		st = m.stability;
		this.assert(r[\limited].not and: { st[\stable] }, "256 masses, 41.2 Hz, 1 s: exact and stable (%)".format(st[\message]));
		this.assert(r[\linkShare] > 0 and: { r[\linkShare] < 1 } and: { r[\dEnv] > 0 },
			"the links carry part of the loss (%), dEnv the rest (%)".format(r[\linkShare], r[\dEnv]));
		this.assertFloatEquals(r[\freq], 41.2, "the freq is kept", 1e-6);
		this.assertFloatEquals(r[\t60], 1, "and the T60", 1e-6);
		check.("256 masses, 41.2 Hz, T60 1 s", 41.2, 1, 1, 1.0, 2400);
		// the same structure retuned where the links carry it all: dEnv back to 0
		r = m.tune(41.2, 10, s);
		this.assert(r[\linkShare] == 1 and: { m.masses[s[\mobile][0]][\dEnv] == 0 }, "T60 10 s: all in the links, dEnv 0");
		// T60 so short no freq oscillates stably at 4000 Hz on 24 masses (even on the ground):
		// the shortest T60 it carries at that freq
		#m, s = this.class.string(24);
		r = m.tune(400, 0.0005, s);
		this.assert(r[\limited] and: { m.stability[\stable] } and: { r[\t60] > 0.0005 },
			"T60 0.5 ms at 400 Hz: limited to % s, stable".format(r[\t60]));
		// a playable request is exact and not limited
		#m, s = this.class.string(24);
		r = m.tune(220, 1, s);
		this.assert(r[\limited].not and: { r[\linkShare] == 1 }, "220 Hz on 24 masses is not limited, all in the links");
		this.assertFloatEquals(r[\freq], 220, "and exact", 1e-6);
	}

	test_unstable_model_warns_at_build {
		var m = MSSTestUtil.oscillatorModel(5);
		m.buffer = 0;
		MSSNetwork.lastWarning = nil;
		SynthDef(\mssUnitsWarn, { Out.ar(0, MSS1D.ar(m)) });
		this.assert(MSSNetwork.lastWarning.notNil and: { MSSNetwork.lastWarning.contains("UNSTABLE") },
			"building a SynthDef with an unstable model warns (%)".format(MSSNetwork.lastWarning));
		m = MSSTestUtil.oscillatorModel(0.1); m.buffer = 0;
		MSSNetwork.lastWarning = nil;
		SynthDef(\mssUnitsWarn, { Out.ar(0, MSS1D.ar(m)) });
		this.assert(MSSNetwork.lastWarning.isNil, "a stable model does not warn");
	}
}
