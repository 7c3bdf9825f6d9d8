// MSSString and MSSMembrane through scsynth (NRT): the same samples as the equivalent
// MSS1D model, tuning in Hz (1 cent) and T60 (5 %) measured on renders, control-rate
// parameters, bad input and divergence, SynthDef building.
TestMSSString : UnitTest {

	// ---- helpers ----

	// The equivalent MSS1D model of an MSSString in per-step mode (plugins/engine/mss_string.hpp):
	// mobile masses 0..n-1, fixed masses after them, links in the kernel's order.
	*stringModel { |n, lo = \fixed, hi = \fixed, k = 0.1, d = 0, k2 = 0, dg = 0|
		var m = MSSModel(1), left, right, ground;
		n.do { m.addMass(1, 0) };
		left = m.addMass(0, 0); right = m.addMass(0, 0); ground = m.addMass(0, 0);
		this.chainLinks(m, (0 .. n - 1), lo, hi, k, d, left, right);
		this.secondLinks(m, (0 .. n - 1), lo, hi, k2, left, right);
		if(dg != 0) { n.do { |i| m.addLink(i, ground, 0, dg, 0) } };
		^m
	}

	*chainLinks { |m, idx, lo, hi, k, d, left, right|
		var n = idx.size;
		if(lo == \fixed) { m.addLink(left, idx[0], k, d, 0) };
		(n - 1).do { |i| m.addLink(idx[i], idx[i + 1], k, d, 0) };
		if(hi == \fixed) { m.addLink(idx[n - 1], right, k, d, 0) };
		if(lo == \looped) { m.addLink(idx[n - 1], idx[0], k, d, 0) };
	}

	*secondLinks { |m, idx, lo, hi, k2, left, right|
		var n = idx.size;
		if(k2 == 0) { ^this };
		if(lo == \fixed) { m.addLink(left, idx[0], 2 * k2, 0, 0); m.addLink(left, idx[1], k2, 0, 0) };
		(n - 2).do { |i| m.addLink(idx[i], idx[i + 2], k2, 0, 0) };
		if(hi == \fixed) { m.addLink(idx[n - 2], right, k2, 0, 0); m.addLink(idx[n - 1], right, 2 * k2, 0, 0) };
		if(lo == \looped) { m.addLink(idx[n - 2], idx[0], k2, 0, 0); m.addLink(idx[n - 1], idx[1], k2, 0, 0) };
	}

	// Masses and weights around position p on an axis (fixed ends: the fixed masses, at 0).
	*around { |p, n, lo, hi, loMass, hiMass|
		var e0 = if(lo == \fixed) { -1 } { 0 }, e1 = if(hi == \fixed) { n } { n - 1 };
		var t = e0 + (p * (e1 - e0)), i = t.floor.asInteger.min(e1 - 1), w = t - i;
		var at = { |j| case { j < 0 } { loMass } { j >= n } { hiMass } { j } };
		^[[at.(i), 1 - w], [at.(i + 1), w]]
	}

	// |DFT| of a Hann-windowed span at f Hz (a rotating phasor, double precision).
	*dftMag { |x, from, len, rate, f|
		var w = 2pi * f / rate, cr = cos(w), ci = sin(w), pr = 1.0, pi0 = 0.0, re = 0.0, im = 0.0, t;
		len.do { |n|
			var v = x[from + n] * (0.5 - (0.5 * cos(2pi * n / (len - 1))));
			re = re + (v * pr); im = im - (v * pi0);
			t = (pr * cr) - (pi0 * ci); pi0 = (pr * ci) + (pi0 * cr); pr = t;
		};
		^hypot(re, im)
	}

	// The strongest peak within [lo, hi] Hz: a scan, then a golden-section search.
	*peakFrequency { |x, rate, lo, hi, from = 0, len|
		var steps = 24, best = lo, bestMag = -1, a, b, c, dd, mc, md, g = (5.sqrt - 1) / 2;
		len = len ?? { x.size - from };
		(0 .. steps).do { |k|
			var f = lo + ((hi - lo) * k / steps), mag = this.dftMag(x, from, len, rate, f);
			if(mag > bestMag) { bestMag = mag; best = f };
		};
		a = max(lo, best - ((hi - lo) / steps)); b = min(hi, best + ((hi - lo) / steps));
		c = b - (g * (b - a)); dd = a + (g * (b - a));
		mc = this.dftMag(x, from, len, rate, c); md = this.dftMag(x, from, len, rate, dd);
		while { (b - a) > 1e-3 } {
			if(mc > md) { b = dd; dd = c; md = mc; c = b - (g * (b - a)); mc = this.dftMag(x, from, len, rate, c) }
			{ a = c; c = dd; mc = md; dd = a + (g * (b - a)); md = this.dftMag(x, from, len, rate, dd) };
		};
		^(a + b) / 2
	}

	// T60 of the partial at f from the level slope over successive windows (least squares).
	*t60 { |x, rate, f, from, window, count|
		var ts = [], dbs = [], mt, md, slope;
		count.do { |k|
			var start = from + (k * window);
			ts = ts.add((start + (window / 2)) / rate);
			dbs = dbs.add(20 * log10(this.dftMag(x, start, window, rate, f) + 1e-300));
		};
		mt = ts.mean; md = dbs.mean;
		slope = ((ts - mt) * (dbs - md)).sum / ((ts - mt).squared.sum);
		^-60 / slope
	}

	*relDiff { |a, b|
		var peak = b.abs.maxItem.max(1e-30);
		^((a - b).abs.maxItem / peak)
	}

	// ---- SynthDef building ----

	test_inputs_outputs_and_build_errors {
		var def, u;
		def = SynthDef(\testMSSStringBuild, { Out.ar(0, MSSString.ar(24, 330, 1.5, Impulse.ar(1), [0.2, 0.3],
			[0.1, 0.5, 0.9], border: [\fixed, \open], pickupType: [\pos, \vel])) });
		u = def.children.detect { |x| x.isKindOf(MSSString) };
		this.assertEquals(u.channels.size, 3, "one output per pickup");
		this.assertEquals(u.inputs.keep(12), [24, 1, 0, 0, 1, 2, 3, -1, 330, 1.5, 0, 0.5],
			"init-time settings, then freq, t60, inharm, hfLoss (defaults filled)");
		this.assertEquals(u.inputs[12], 0, "first exciter: force");
		this.assertEquals([u.inputs[14], u.inputs[18]], [0.2, 0.3], "two exciters (the signal is shared)");
		this.assertEquals(u.inputs.copyRange(20, 25), [0, 0.1, 1, 0.5, 0, 0.9], "pickups: type, pos (types wrap)");
		def = SynthDef(\testMSSStringStep, { Out.ar(0, MSSString.ar(8, k: 0.2, d: 0.001)) });
		u = def.children.detect { |x| x.isKindOf(MSSString) };
		this.assertEquals(u.inputs.copyRange(2, 2) ++ u.inputs.copyRange(8, 11), [1, 0.2, 0.001, 0, 0], "per-step mode");
		def = SynthDef(\testMSSMembraneBuild, { Out.ar(0, MSSMembrane.ar(8, 6, 200, pickupPos: [[0.1, 0.2], [0.3, 0.4]],
			border: [\looped, \open])) });
		u = def.children.detect { |x| x.isKindOf(MSSMembrane) };
		this.assertEquals(u.channels.size, 2, "membrane: one output per (x, y) pickup");
		this.assertEquals(u.inputs.copyRange(4, 7), [2, 2, 1, 1], "border [x, y] expands to the four edges");
		this.assertException({ SynthDef(\x, { MSSString.ar(1) }) }, Error, "one mass");
		this.assertException({ SynthDef(\x, { MSSString.ar(8.5) }) }, Error, "a fractional count");
		this.assertException({ SynthDef(\x, { MSSString.ar(8, 220, k: 0.1) }) }, Error, "both kinds of parameters");
		this.assertException({ SynthDef(\x, { MSSString.ar(8, border: [\looped, \fixed]) }) }, Error, "half a loop");
		this.assertException({ SynthDef(\x, { MSSString.ar(8, exciteType: \pluck) }) }, Error, "unknown exciter type");
		this.assertException({ SynthDef(\x, { MSSString.ar(8, loops: SinOsc.kr) }) }, Error, "loops is init-time");
		this.assertException({ SynthDef(\x, { MSSMembrane.ar(8, 8, excitePos: 0.5) }) }, Error, "membrane points are pairs");
		this.assert(SynthDef(\x, { MSSString.ar(8, SinOsc.kr(1).range(100, 200), excitePos: SinOsc.ar(3).range(0, 1)) })
			.children.any { |x| x.isKindOf(MSSString) }, "signals are fine for parameters and positions");
	}

	// ---- the same physics as MSS1D ----

	test_string_equals_MSS1D {
		// dyadic positions, so the interpolation weights are exact in float32 on both sides
		var n = 15, k = 0.12, d = 0.0007, k2 = -0.003, dg = 0.00002;
		var m = this.class.stringModel(n, \fixed, \open, k, d, k2, dg), left = n, right = n + 1;
		var y, ex = 0.28125, pk = 0.40625;
		this.class.around(ex, n, \fixed, \open, left, right).do { |mw| m.inForce(0, mw[0], mw[1]) };
		this.class.around(pk, n, \fixed, \open, left, right).do { |mw| m.outPos(0, mw[0], mw[1]) };
		y = MSSTestUtil.render({
			var exc = (Decay2.ar(Impulse.ar(3), 0.0005, 0.003) * 0.1) + (SinOsc.ar(97) * 0.001);
			[MSSString.ar(n, excite: exc, excitePos: ex, pickupPos: pk, border: [\fixed, \open], k: k, d: d, k2: k2, dg: dg),
				MSS1D.ar(m, [exc])]
		}, m, 1.0, numChannels: 2);
		this.assert(y[1].abs.maxItem > 0.01, "the MSS1D model sounds (peak %)".format(y[1].abs.maxItem));
		this.assert(this.class.relDiff(y[0], y[1]) <= 1e-5,
			"MSSString = the equivalent MSS1D model within 1e-5 of the peak over 1 s (difference %)".format(this.class.relDiff(y[0], y[1])));
		this.assertEquals(y[0], y[1], "in fact sample for sample");
	}

	test_membrane_equals_MSS1D {
		var w = 6, h = 5, k = 0.1, d = 0.0005, m = MSSModel(1), fixedMass, y, ex = [0.25, 0.5], pk = [0.5, 0.375];
		(w * h).do { m.addMass(1, 0) };
		fixedMass = m.addMass(0, 0);
		h.do { |j| this.class.chainLinks(m, (0 .. w - 1) + (j * w), \fixed, \fixed, k, d, fixedMass, fixedMass) };
		w.do { |i| this.class.chainLinks(m, (0 .. h - 1) * w + i, \fixed, \fixed, k, d, fixedMass, fixedMass) };
		// bilinear taps in the kernel's order: (i0, j0), (i1, j0), (i0, j1), (i1, j1)
		[[ex, { |mass, g| m.inForce(0, mass, g) }], [pk, { |mass, g| m.outPos(0, mass, g) }]].do { |pair|
			var ax = this.class.around(pair[0][0], w, \fixed, \fixed, -1, -1);
			var ay = this.class.around(pair[0][1], h, \fixed, \fixed, -1, -1);
			[[0, 0], [1, 0], [0, 1], [1, 1]].do { |ij|
				var a = ax[ij[0]], b = ay[ij[1]];
				var mass = if(a[0] < 0 or: { b[0] < 0 }) { fixedMass } { (b[0] * w) + a[0] };
				pair[1].value(mass, a[1] * b[1]);
			}
		};
		y = MSSTestUtil.render({
			var exc = Decay2.ar(Impulse.ar(2), 0.0005, 0.003) * 0.1;
			[MSSMembrane.ar(w, h, excite: exc, excitePos: ex, pickupPos: pk, k: k, d: d), MSS1D.ar(m, [exc])]
		}, m, 1.0, numChannels: 2);
		this.assert(y[1].abs.maxItem > 0.001, "the MSS1D membrane sounds");
		this.assert(this.class.relDiff(y[0], y[1]) <= 1e-5,
			"MSSMembrane = the equivalent MSS1D model within 1e-5 of the peak over 1 s (difference %)".format(this.class.relDiff(y[0], y[1])));
	}

	// ---- tuning ----

	test_tuned_in_hz_within_a_cent_and_t60_within_5_percent {
		var freqs = [110, 220, 440, 1760], y;
		y = MSSTestUtil.render({
			freqs.collect { |f|
				// a force doublet near one end, heard near the other
				MSSString.ar(10, f, 1.0, Impulse.ar(0) - Delay1.ar(Impulse.ar(0)), 0.137, 0.861, hfLoss: 0.5)
			}
		}, [], 1.2, numChannels: freqs.size);
		freqs.do { |f, i|
			var est = this.class.peakFrequency(y[i], 48000, f * 0.98, f * 1.02, 0, 48000);
			var cents = 1200 * log2(est / f);
			var t60 = this.class.t60(y[i], 48000, est, 2400, 4800, 8);
			this.assert(cents.abs < 1, "% Hz: measured % Hz (% cents)".format(f, est.round(0.001), cents.round(0.001)));
			this.assert((t60 / 1.0 - 1).abs < 0.05, "% Hz: T60 % s for 1 s".format(f, t60.round(0.001)));
		};
	}

	// issue 18: long strings whose loss sat in the link dampers played flat (41.2 Hz: 33 Hz)
	// and decayed slowly (1 s: 2.2 s); the link share they cannot carry now goes to the
	// ground. As the issue heard them: an impulse doublet at 0.13, heard at 0.71, 2.6 s.
	test_issue_18_long_strings_play_their_freq_and_t60 {
		var cases = [[256, 41.2, 1.0, 0.5], [128, 55, 1.0, 1], [512, 30, 2.5, 0.5]], y;
		y = MSSTestUtil.render({
			var imp = Impulse.ar(0) - Delay1.ar(Impulse.ar(0));
			cases.collect { |c| MSSString.ar(c[0], c[1], c[2], imp, 0.13, 0.71, hfLoss: c[3]) }
		}, [], 2.6, numChannels: cases.size);
		cases.do { |c, i|
			var f = c[1], est = this.class.peakFrequency(y[i], 48000, f * 0.97, f * 1.03, 0, 96000);
			var cents = 1200 * log2(est / f);
			// the level of the fundamental over 0.2 s windows, from 0.1 s to 60 dB down (or 2.5 s)
			var count = ((c[2].min(2.4) - 0.1) / 0.2).floor.asInteger;
			var t60 = this.class.t60(y[i], 48000, est, 4800, 9600, count);
			this.assert(MSSString.maxFreq(c[0], c[2], c[3]) > f, "% masses: % Hz is below the limit % Hz".format(
				c[0], f, MSSString.maxFreq(c[0], c[2], c[3]).round(0.001)));
			this.assert(cents.abs < 1, "% masses, % Hz, hfLoss %: plays % Hz (% cents)".format(
				c[0], f, c[3], est.round(0.001), cents.round(0.001)));
			this.assert((t60 / c[2] - 1).abs < 0.01, "% masses, % Hz, hfLoss %: T60 % s for % s".format(
				c[0], f, c[3], t60.round(0.0001), c[2]));
		};
	}

	// issue 18: t60 inf is undamped (the help's word). The UGen ignored it as non-finite and
	// kept the "last finite" value, 0 at the start: a T60 of 1 ms. Scalar and control-rate
	// inf, a string and a membrane: the fundamental's level is the same (0.1 dB) at 0.9 s as
	// at 0.1 s, and a damped reference (t60 1) falls by about 48 dB over that time.
	test_issue_18_t60_inf_is_undamped {
		var y = MSSTestUtil.render({
			var imp = Impulse.ar(0) - Delay1.ar(Impulse.ar(0));
			[
				MSSString.ar(16, 220, inf, imp, 0.13, 0.71),
				MSSString.ar(16, 220, DC.kr(inf), imp, 0.13, 0.71),
				MSSMembrane.ar(6, 5, 300, inf, imp, [0.137, 0.291], [0.861, 0.733]),
				MSSString.ar(16, 220, 1, imp, 0.13, 0.71)
			]
		}, [], 1.0, numChannels: 4);
		var freqs = [220, 220, 300, 220];
		var level = { |x, f, from| 20 * log10(this.class.dftMag(x, from, 4800, 48000, f) + 1e-300) };
		4.do { |i|
			var f = this.class.peakFrequency(y[i], 48000, freqs[i] * 0.98, freqs[i] * 1.02, 0, 48000);
			var drop = level.(y[i], f, 2400) - level.(y[i], f, 40800);
			if(i < 3) {
				this.assert(level.(y[i], f, 40800) > -80, "output % still sounds at 0.9 s".format(i));
				this.assert(drop.abs < 0.1, "output %: t60 inf, the fundamental falls % dB from 0.1 to 0.9 s".format(
					i, drop.round(0.001)));
			} {
				this.assert((drop - 48).abs < 2, "the damped reference falls % dB (48 for t60 1 s)".format(drop.round(0.01)));
			};
		};
	}

	// above the limit a string or membrane plays MSSString.maxFreq / MSSMembrane.maxFreq
	// (the limit with damping, the number the server posts), with its T60
	test_above_the_limit_it_plays_maxFreq {
		var strings = [[64, 0.3, 0, \fixed, 1], [32, 0.5, 0.01, [\fixed, \open], 2], [24, 1.0, 0.01, \open, 1],
			[40, 0.2, 0, \looped, 1]];
		var limits = strings.collect { |c| MSSString.maxFreq(c[0], c[1], 0.5, c[2], c[3], c[4]) };
		var mem = MSSMembrane.maxFreq(12, 10, 0.5, 1, 0, [\fixed, \open], 1), y;
		y = MSSTestUtil.render({
			var imp = Impulse.ar(0) - Delay1.ar(Impulse.ar(0));
			strings.collect { |c| MSSString.ar(c[0], 20000, c[1], imp, 0.13, 0.71, inharm: c[2], border: c[3], loops: c[4]) }
			++ [MSSMembrane.ar(12, 10, 20000, 0.5, imp, [0.137, 0.291], [0.861, 0.733], hfLoss: 1, border: [\fixed, \open])]
		}, [], 1.0, numChannels: strings.size + 1);
		(limits ++ [mem]).do { |f, i|
			var est = this.class.peakFrequency(y[i], 48000, f * 0.97, f * 1.03, 0, 24000);
			this.assert((1200 * log2(est / f)).abs < 1, "case %: plays % Hz, maxFreq says % Hz".format(
				i, est.round(0.001), f.round(0.001)));
		};
		this.assert(MSSString.maxFreq(256, 0.05, 0.5, 0.01) == 0, "with that T60 nothing oscillates: 0 Hz");
		this.assert(MSSString.maxFreq(32, inf) > MSSString.maxFreq(32, 0.01), "damping lowers the limit");
		this.assertEquals(MSSString.maxFreq(32, 1, 0), MSSString.maxFreq(32, 1, 1), "hfLoss does not change it");
		this.assertException({ MSSString.maxFreq(1) }, Error, "one mass");
	}

	test_membrane_tuned_in_hz {
		var y = MSSTestUtil.render({
			MSSMembrane.ar(9, 7, 300, 1.0, Impulse.ar(0) - Delay1.ar(Impulse.ar(0)), [0.137, 0.291], [0.861, 0.733])
		}, [], 1.1, numChannels: 1)[0];
		var est = this.class.peakFrequency(y, 48000, 294, 306, 0, 48000);
		this.assert((1200 * log2(est / 300)).abs < 1, "membrane fundamental % Hz for 300 Hz".format(est.round(0.001)));
	}

	test_control_rate_freq_glides {
		// freq at control rate, ramped per block: the string ends at the new pitch, no click
		var y = MSSTestUtil.render({
			MSSString.ar(12, Line.kr(200, 400, 0.3), 3, Impulse.ar(0) - Delay1.ar(Impulse.ar(0)), 0.2, 0.7)
		}, [], 1.0, numChannels: 1)[0];
		var est = this.class.peakFrequency(y, 48000, 390, 410, 24000, 24000);
		this.assert((1200 * log2(est / 400)).abs < 1, "after the glide: % Hz".format(est.round(0.01)));
		this.assert(y.every { |v| v.isNaN.not } and: { y.abs.maxItem < 100 }, "finite (peak %)".format(y.abs.maxItem));
	}

	// ---- state buffer, amplitude map, picture ----

	test_amplitude_map_shows_the_driven_mode {
		// 15 x 11, fixed edges, driven at the frequency of mode (2, 1): its shape
		// |sin(2 pi (i+1)/16) sin(pi (j+1)/12)| with a nodal line through column 7
		var w = 15, h = 11, k = 0.2, dg = 0.0004, cond = Condition.new, amp, pos, shape, corr, png;
		var mu = k * ((4 * sin(2 * pi / 32).squared) + (4 * sin(pi / 24).squared));
		var freq = acos(1 - (mu / 2)) * 48000 / 2pi;
		MSSMembrane.renderState(w, h, 1.5, { |buf|
			MSSMembrane.ar(w, h, excite: SinOsc.ar(freq) * 0.001, excitePos: [0.3, 0.4], k: k, dg: dg, stateBuf: buf)
		}, { |p, a| pos = p; amp = a; cond.unhang });
		cond.hang;
		this.assert(amp.notNil, "the state was rendered");
		shape = (0 .. (w * h) - 1).collect { |m| (sin(2pi * ((m % w) + 1) / 16) * sin(pi * ((m div: w) + 1) / 12)).abs };
		corr = (amp.asArray * shape).sum / ((amp.asArray.squared.sum * shape.squared.sum).sqrt);
		this.assert(corr > 0.99, "the amplitude map has the mode's shape (correlation %)".format(corr));
		this.assert((h.collect { |j| amp[(j * w) + 7] }.maxItem / amp.maxItem) < 0.02,
			"column 7 is a nodal line (% of the peak)".format(h.collect { |j| amp[(j * w) + 7] }.maxItem / amp.maxItem));
		this.assert(pos.abs.maxItem > 0, "channel 0 holds the positions");
		png = PathName.tmp +/+ "mss-test-chladni-%.png".format(1000000.rand);
		MSSMembrane.writePNG(amp, w, h, png, 4);
		this.assert(File.exists(png) and: { File.fileSize(png) > 100 }, "the picture was written");
		this.assertEquals(File.readAllString(png).copyRange(1, 3), "PNG", "as a PNG");
		File.delete(png);
	}

	// ---- bad input ----

	test_bad_input_is_silent_and_spares_others {
		var y, pool = MSSRender.memSize;
		// not on supernova: 3.13 neither refuses an RTAlloc beyond its pool nor survives a
		// pool too small for the score's own bundles (tests/faults/check_faults.py)
		if(MSSRender.serverProgram == "supernova") { ^this };
		MSSRender.memSize = 8192; // the default pool of 8 MB: 2 million masses (16 MB) do not fit
		protect {
			y = MSSTestUtil.render({
				[MSSString.ar(2000000, 220, excite: Impulse.ar(100), excitePos: 0.5, pickupPos: 0.5),
					MSSMembrane.ar(5000, 5000, 220, excite: Impulse.ar(100), excitePos: [0.5, 0.5], pickupPos: [0.5, 0.5]),
					SinOsc.ar(440)]
			}, [], 0.1, numChannels: 3);
		} { MSSRender.memSize = pool };
		this.assertEquals(y[0].abs.maxItem, 0.0, "too many masses for the real-time memory: silence");
		this.assertEquals(y[1].abs.maxItem, 0.0, "more masses than any real-time memory holds: silence");
		this.assert(y[2].abs.maxItem > 0.99, "the sine in the same synth still plays");
	}

	test_server_refuses_invalid_settings {
		// settings the language would refuse, sent anyway: silence, no crash
		var y = MSSTestUtil.render({
			[
				MSSString.multiNewList(['audio', 1, 1, 1, 0, 0, 0, 0, 1, -1, 220, 1, 0, 0.5, 0, 0]),   // 1 mass
				MSSString.multiNewList(['audio', 1, 8, 1, 0, 2, 0, 0, 1, -1, 220, 1, 0, 0.5, 0, 0]),   // half a loop
				MSSString.multiNewList(['audio', 1, 8, 1, 0, 0, 0, 0, 1, -1, 220, 1, 0, 0.5, 7, 0]),   // pickup type 7
				MSSString.ar(8, 220, 1, Impulse.ar(4), 0.3, 0.6)
			]
		}, [], 0.2, numChannels: 4);
		3.do { |i| this.assertEquals(y[i].abs.maxItem, 0.0, "invalid settings % give silence".format(i)) };
		this.assert(y[3].abs.maxItem > 0, "a valid string next to them plays");
	}

	test_non_finite_inputs_never_reach_the_output {
		var nan = SinOsc.kr(0) * inf; // 0 * inf: NaN at control rate
		var y = MSSTestUtil.render({
			[
				MSSString.ar(16, nan, 1, Impulse.ar(10), 0.3, 0.6),
				MSSString.ar(16, 220, 1, Impulse.ar(10) * (SinOsc.ar(0) * inf), nan, DC.ar(0) / 0),
				MSSMembrane.ar(6, 6, 300, nan, Impulse.ar(10), [nan, 0.5], [0.5, nan])
			]
		}, [], 0.3, numChannels: 3);
		y.do { |c, i| this.assert(c.every { |v| v.isNaN.not and: { v.abs < inf } }, "output % finite".format(i)) };
	}

	test_divergence_is_muted {
		// k = 1.5 per step: beyond stability (4 k > 4), the string overflows and is muted
		var y = MSSTestUtil.render({ MSSString.ar(16, excite: Impulse.ar(100), k: 1.5) }, [], 0.5, numChannels: 1)[0];
		this.assert(y.every { |v| v.isNaN.not and: { v.abs < inf } }, "no NaN or Inf on the output");
		this.assertEquals(y.copyRange(12000, 23999).abs.maxItem, 0.0, "muted once diverged");
	}
}
