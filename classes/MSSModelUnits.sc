// Physical units and stability for MSSModel: mode frequencies (Hz) and decay times
// (T60, s) of the default (pmpd~) integrator, tuning a structure to a fundamental and a
// T60, and a stability estimate. The maths (docs/pmpd-scenarios.md §S1, §S2, §S3), per
// mode of M⁻¹K with eigenvalue mu (stiffness) and eta (damping, same mode) per step:
//   x[n+1] = (2 - mu - eta) x[n] - (1 - eta) x[n-1]
//   amplitude factor per step r = sqrt(1 - eta), cos w = (2 - mu - eta) / (2 r)
//   inverse: mu = 1 - 2 r cos w + r^2, eta = 1 - r^2
//   stable iff mu > 0, eta >= 0 and mu + 2 eta < 4 (Jury: |1 - eta| < 1, |2 - mu - eta| < 2 - eta)
// A step is one sample times loops (.ar) or one control block (.kr).

+ MSSModel {

	// Steps per second: sampleRate * loops (.ar) or sampleRate / blockSize (.kr).
	*stepRate { |sampleRate = 48000, loops = 1, rate = \audio, blockSize = 64|
		^if(rate == \control) { sampleRate / blockSize } { sampleRate * loops }
	}

	// Frequency (Hz) and T60 (s) of one mode with per-step eigenvalues mu, eta.
	*modeOf { |mu, eta = 0, stepRate = 48000|
		var r2 = 1 - eta, r, c, w, t60;
		if(r2 <= 0) { ^(mu: mu, eta: eta, freq: nil, t60: 0, stable: false) };
		r = r2.sqrt;
		c = (2 - mu - eta) / (2 * r);
		t60 = if(eta <= 0) { inf } { 2 * log(1000) / (-1 * log(r2)) / stepRate };
		if(c.abs > 1) {
			// real roots: overdamped (c > 1) or unstable (c < -1)
			^(mu: mu, eta: eta, freq: if(c > 1) { 0 } { nil }, t60: t60, stable: (mu + (2 * eta) < 4) and: { mu > 0 })
		};
		w = acos(c);
		^(mu: mu, eta: eta, freq: w * stepRate / 2pi, t60: t60, stable: (mu + (2 * eta) < 4) and: { eta >= 0 })
	}

	// The per-step mu and eta that give a mode freq (Hz) and t60 (s; nil or inf: undamped).
	*modeTarget { |freq, t60, stepRate = 48000|
		var w = 2pi * freq / stepRate;
		var r = if(t60.isNil or: { t60 == inf }) { 1 } { 10 ** (-3 / (t60 * stepRate)) };
		if(freq <= 0 or: { w >= pi }) {
			Error("MSSModel.tune: % Hz is not between 0 and the Nyquist frequency of the step rate (% Hz)".format(
				freq, stepRate / 2)).throw
		};
		^[1 - (2 * r * cos(w)) + r.squared, 1 - r.squared]
	}

	// Mode frequencies (Hz), lowest first, of a structure (nil: the last of
	// model.structures, else the whole model; a structure Event, its index, or a group name).
	frequencies { |structure, sampleRate = 48000, loops = 1, rate = \audio, numModes|
		^this.modes(structure, sampleRate, loops, rate, numModes).collect { |m| m[\freq] }
	}

	// The modes of a structure: Events (mu, eta, freq (Hz), t60 (s), stable), lowest first;
	// zero modes (free motion) left out. Exact for proportional damping (link D / K the same
	// for all links, or dEnv / M the same for all masses), otherwise an estimate.
	modes { |structure, sampleRate = 48000, loops = 1, rate = \audio, numModes, blockSize = 64|
		var s = this.prStructure(structure);
		var stepRate = MSSModel.stepRate(sampleRate, loops, rate, blockSize);
		var mus = this.prEigenvalues(s), damp = this.prDampingOf(s), result;
		mus = mus.select { |mu| mu > (1e-9 * (mus.maxItem ? 0).abs.max(1e-30)) };
		if(numModes.notNil) { mus = mus.keep(numModes) };
		result = mus.collect { |mu| MSSModel.modeOf(mu, (damp[0] * mu) + damp[1], stepRate) };
		^result
	}

	// Sets the structure's link K (and link D in 1D, mass dEnv in 2D/3D) so that its lowest
	// mode has frequency freq (Hz) and decay time t60 (s, nil: no damping) at the step rate
	// (sampleRate * loops, or sampleRate / blockSize for rate \control). Inverts the
	// integrator exactly. Link K ratios (e.g. flexural links) are kept; all K zero: K 1 and
	// the structure's kFlex / k ratio. damping: \links (D = K * eta / mu, every mode
	// decays in proportion to its mu; the default in 1D) or \masses (dEnv = M * eta,
	// every mode the same T60; the default in 2D/3D, link D set to 0).
	// In 1D, where the link dampers cannot carry eta stably (their damping of the top mode
	// grows with the structure's size), the part they cannot carry goes to the masses' dEnv
	// (ground damping, which MSS's 1D step has): freq and t60 stay exact, linkShare says how
	// much the links carry. Where no split is stable (too high a freq), it tunes to the
	// nearest stable setting and posts it (prStableTarget): limited is then true.
	// Returns an Event: k, d, kFlex, dFlex, dEnv, scale, mu, eta, stepRate, freq, t60
	// (freq and t60: what the model now has, computed back from the new values), limited,
	// linkShare (the share of eta in the link dampers).
	tune { |freq, t60, structure, sampleRate = 48000, loops = 1, rate = \audio, damping, blockSize = 64|
		var s = this.prStructure(structure);
		var stepRate = MSSModel.stepRate(sampleRate, loops, rate, blockSize);
		var target = MSSModel.modeTarget(freq, t60, stepRate), mu, eta, mu1, scale, ratio, c;
		var near = s[\links].asArray, flex = s[\flexLinks].asArray, all = near ++ flex;
		var mobile = this.prMobile(s), mode, muTop, limited, share, ground;
		#mu, eta = target;
		damping = damping ?? { if(dim == 1) { \links } { \masses } };
		if([\links, \masses].includes(damping).not) {
			Error("MSSModel.tune: damping is \\links or \\masses, not %".format(damping)).throw
		};
		if(all.isEmpty) { Error("MSSModel.tune: the structure has no links").throw };
		if(all.every { |j| links[j][\k] == 0 }) {
			near.do { |j| links[j][\k] = 1.0 };
			ratio = if(s[\k].isNumber and: { s[\kFlex].isNumber } and: { s[\k] != 0 }) { s[\kFlex] / s[\k] } { 0 };
			flex.do { |j| links[j][\k] = ratio.asFloat };
		};
		mu1 = this.prEigenvalues(s);
		muTop = mu1.maxItem;
		mu1 = mu1.select { |m| m > (1e-9 * mu1.maxItem.abs.max(1e-30)) }.minItem;
		if(mu1.isNil) { Error("MSSModel.tune: the structure has no vibrating mode").throw };
		#mu, eta, limited, share = this.prStableTarget(freq, t60, mu, eta, muTop / mu1, damping, stepRate);
		scale = mu / mu1;
		all.do { |j| this.prSet(\link, j, \k, links[j][\k] * scale) };
		c = eta * share / mu;
		all.do { |j| this.prSet(\link, j, \d, links[j][\k] * c) };
		// the rest of eta on the masses (with \links in 1D: where the links cannot carry it
		// all; a dEnv an earlier split left is cleared)
		ground = eta * (1 - share);
		if(damping == \masses or: { ground > 0 } or: { dim == 1 and: { mobile.any { |i| masses[i][\dEnv] != 0 } } }) {
			mobile.do { |i| this.prSet(\mass, i, \dEnv, masses[i][\m] * ground) };
		};
		mode = this.modes(s, sampleRate, loops, rate, 1, blockSize).first;
		^(k: near.first !? { |j| links[j][\k] }, d: near.first !? { |j| links[j][\d] },
			kFlex: flex.first !? { |j| links[j][\k] }, dFlex: flex.first !? { |j| links[j][\d] },
			dEnv: if(damping == \masses or: { ground > 0 }) { mobile.first !? { |i| masses[i][\dEnv] } },
			scale: scale, mu: mu, eta: eta, stepRate: stepRate, freq: mode[\freq], t60: mode[\t60], limited: limited,
			linkShare: share)
	}

	// The nearest stable target to (mu, eta) for the fundamental, as MSSString's tuner does
	// (plugins/engine/mss_regular.hpp): the top mode must keep mu_top + 2 eta_top <= 3.99,
	// with mu_top = mu * ratio (ratio: the top mode's stiffness eigenvalue over the
	// fundamental's) and eta_top = eta (h ratio + 1 - h) in 1D with a share h of eta in the
	// link dampers (D = K h eta / mu: every mode in proportion to its mu) and the rest on
	// the masses (dEnv: every mode alike); 2D/3D link damping does not damp the transverse
	// modes, so it adds no bound. 1D with \links: the largest h up to 1 that is stable
	// (freq and T60 exact, posted when below 1). Too high a freq even then: the highest
	// stable one with this T60; if none oscillates with this T60, the shortest T60 the
	// structure carries at this freq. Returns [mu, eta, limited, h] and posts what it changed.
	prStableTarget { |freq, t60, mu, eta, ratio, damping, stepRate|
		var limit = 3.99, share = if(damping == \links) { 1 } { 0 }, perEta, muMax, r, etaMax, played, muAt, lo, hi;
		var linkTop = if(dim == 1) { ratio } { 1 };
		perEta = { |h| (h * linkTop) + (1 - h) };
		if((mu * ratio) + (2 * eta * perEta.(share)) <= limit) { ^[mu, eta, false, share] };
		if(share > 0 and: { dim == 1 }) {
			// the link share the top mode can take; the rest on the masses' dEnv
			share = ((limit - (mu * ratio) - (2 * eta)) / (2 * eta * (ratio - 1))).clip(0, 1);
			if((mu * ratio) + (2 * eta) <= limit) {
				"MSSModel.tune: the link dampers of this structure can carry only % of the loss for T60 % s at % Hz (its top mode would be unstable); the rest is on the masses' dEnv, so freq and T60 stay exact".format(
					share.round(0.001), t60, freq).warn;
				^[mu, eta, false, share]
			};
		};
		muMax = (limit - (2 * eta * perEta.(share))) / ratio;
		r = (1 - eta).sqrt;
		if(muMax > (1 - r).squared) {
			played = MSSModel.modeOf(muMax, eta, stepRate)[\freq];
			"MSSModel.tune: % Hz is above the highest stable fundamental of this structure with T60 % s (% Hz at % steps per second); it is tuned to that, with that T60. Raise loops, or use fewer masses".format(
				freq, t60, played, stepRate).warn;
			^[muMax, eta, true, share]
		};
		// the largest eta whose mu (at this freq) leaves the top mode stable, by bisection
		// (mu + 2 eta of the top mode grows with eta); 0 if even no damping does not
		muAt = { |e| MSSModel.modeTarget(freq, MSSModel.modeOf(0, e, stepRate)[\t60], stepRate)[0] };
		lo = 0; hi = eta;
		if((muAt.(0) * ratio) > limit) { ^[limit * 0.999 / ratio, 0, true, share] };
		60.do { var mid = (lo + hi) / 2; if((muAt.(mid) * ratio) + (2 * mid * perEta.(share)) <= limit) { lo = mid } { hi = mid } };
		etaMax = lo;
		mu = muAt.(etaMax);
		played = MSSModel.modeOf(mu, etaMax, stepRate);
		"MSSModel.tune: this structure cannot carry T60 % s at % Hz stably (its top mode would be unstable, and no frequency oscillates with that T60); it is tuned to % Hz with T60 % s, the shortest it carries".format(
			t60, freq, played[\freq], played[\t60]).warn;
		^[mu, etaMax, true, share]
	}

	// Stability of the whole model under the default integrator. Per mode the step is
	// stable iff mu + 2 eta < 4 (mu: stiffness eigenvalue of M⁻¹K, eta: damping eigenvalue
	// of M⁻¹C; 2D/3D links linearised at the current positions). muEff, the highest
	// eigenvalue of M⁻¹(K + 2C), must stay below 4: exact for proportional damping, close
	// otherwise. bound: the Gershgorin bound on it (max over masses of the row sum of
	// M⁻¹(K + 2C)); below 4 the model is surely stable, otherwise a Lanczos estimate decides.
	// loops does not change stability (each sub-step runs the same per-step K and D; loops
	// multiplies every frequency instead); loopsNeeded is how many sub-steps the same
	// physical model needs, i.e. with K / loops² and D / loops (and dEnv / loops) per step.
	// Returns an Event: stable, muMax, etaMax, muEff, bound, loopsNeeded, fMax (Hz of the
	// highest mode at sampleRate * loops), message.
	// Stability limits of mu h^2 (no damping) per sub-step of each integrator: where the
	// one-step matrix's |trace| reaches 2 (tests/engine/test_integrators.cpp measures them).
	// \implicit: its linear part (mss_implicit.hpp) is unconditionally stable; the limit is
	// that of the explicit rest, kicked around it as by velocity Verlet.
	*stabilityLimits { ^(pmpd: 4, verlet: 4, forestRuth: 2.4756, implicit: 4) }

	// The safety factor on an NLlink's tangent slope (issue 18): a single mass on an NLlink
	// of power pow, started at rest at deformation A, leaves every bound once the tangent
	// slope at A, pow K A^(pow - 1) / M, passes 0.43 to 0.8 of the scheme's linear limit
	// (measured with pmpd's step, velocity Verlet and Forest-Ruth for pow 1.25 .. 7: the
	// discrete orbit overshoots A, where the slope is higher). Counting the slope times
	// min(2.5, 2 pow - 1) covers every one of them, and is 1 (exact) for pow 1.
	*nlSafety { |pow| ^min(2.5, (2 * pow) - 1).max(1) }

	// The stiffness the stability estimates count for each NLlink (issue 18), an Array with
	// one entry per NLlink: nil (pow 1: counted as a link; pow < 1: its force grows slower
	// than its deformation, it cannot diverge, left out; no force in its range) or
	// (k: the stiffness counted, amplitude: A, slope: the tangent slope at A).
	// A is the largest deformation the NLlink can reach from the model's state: with no
	// inputs the mechanical energy E (kinetic M v^2 / 2, links K e^2 / 2, NLlinks
	// K |e|^(pow + 1) / (pow + 1), at the current positions and velocities) bounds it,
	// K A^(pow + 1) / (pow + 1) <= E; it is at least the current deformation, and at most
	// the edge of the NLlink's gate (lMin, lMax: the force is 0 outside). nlRange (a number,
	// or an Array with one per NLlink) replaces the energy bound: the deformation the
	// inputs are expected to reach (the gate still bounds it). The stiffness counted is the
	// tangent slope at A, pow K A^(pow - 1), times nlSafety(pow). 2D/3D: along the link
	// (its tension's transverse stiffness, F / L, is left out).
	nlStiffness { |nlRange|
		var energy = 0, valid = true;
		if(nlLinks.isEmpty) { ^[] };
		if(nlRange.isNil) {
			masses.do { |m| if(m[\m] > 0) { energy = energy + (0.5 * m[\m] * m[\v].asArray.squared.sum) } };
			links.do { |l|
				if(l[\k] < 0) { valid = false };
				energy = energy + (0.5 * l[\k] * (this.currentLength(l[\m1], l[\m2]) - l[\l0]).squared)
			};
			nlLinks.do { |l|
				var e = this.prNLDeformation(l);
				if(l[\nlK] < 0) { valid = false };
				if(this.prNLInGate(l, e)) { energy = energy + (l[\nlK] * (e.abs ** (l[\nlPow] + 1)) / (l[\nlPow] + 1)) }
			};
		};
		^nlLinks.collect { |l, j|
			var pow = l[\nlPow], k = l[\nlK], e = this.prNLDeformation(l), amp, edge, slope;
			if(pow <= 1 or: { k == 0 }) { nil } {
				amp = case
				{ nlRange.isNumber } { nlRange.abs }
				{ nlRange.notNil } { nlRange.asArray.wrapAt(j).abs }
				{ valid and: { k > 0 } } { max(e.abs, ((pow + 1) * energy / k) ** (1 / (pow + 1))) }
				{ e.abs };
				// the gate: 1D on the deformation, 2D/3D on the length (>= 0)
				edge = if(dim == 1) { max(l[\nlLMin].abs, l[\nlLMax].abs) } {
					max((l[\nlLMin].max(0) - l[\nlL0]).abs, (l[\nlLMax] - l[\nlL0]).abs) };
				amp = min(amp, edge);
				slope = k * pow * (amp ** (pow - 1));
				if(slope == 0 or: { slope.isNaN }) { nil } {
					(k: slope * this.class.nlSafety(pow), amplitude: amp, slope: slope) }
			}
		}
	}

	// An NLlink's deformation: 1D x1 - x2 - L0 (signed), 2D/3D its length minus L0.
	prNLDeformation { |l| ^this.currentLength(l[\m1], l[\m2]) - l[\nlL0] }

	// Is an NLlink's force on at deformation e (pmpd: 1D the deformation, 2D/3D the length
	// strictly inside lMin .. lMax)?
	prNLInGate { |l, e|
		var q = if(dim == 1) { e } { e + l[\nlL0] };
		^(l[\nlLMin] < q) and: { q < l[\nlLMax] }
	}

	// The build-time check (MSS1D, MSS2D, MSS3D call it when a SynthDef is built): one
	// pass over the masses and links, no eigenvalue estimate. Gershgorin's circles bound
	// every eigenvalue of the per-sub-step operator M⁻¹(K h² + 2 C h) (h = 1 / substeps;
	// the same operator and links as stability), with each mass's own block summed over its
	// links first, so that uniform strings and membranes get the exact maximum (4 K / M):
	// below the integrator's limit, with no negative damping, the model is surely stable;
	// otherwise it may not be, and stability decides. Returns an Event: stable (proven),
	// bound, limit, message.
	stabilityBound { |nlRange|
		var implicit = this.integrator == \implicit, n = this.substeps, nlk = this.nlStiffness(nlRange);
		var wk = 1 / n.squared, wd = 2 / n, limit = this.class.stabilityLimits[this.integrator];
		var nm = masses.size, invM = Array.newClear(nm), negative = false, bound = 0, message;
		// per mass, stride values: the diagonal block, c1 I + (sum of c2 u u') (c1 first,
		// then the upper triangle), then the off-diagonal row sums, one per axis
		var stride = [2, 6, 10][dim - 1], acc = Array.newClear(nm * stride).fill(0);
		var addLink = { |a, b, k, d, l0|
			var kk = k * wk, dd = d * wd, ia = invM[a], ib = invM[b], both, len, c1, c2, ux, uy, uz, ax, ay, az;
			var xx, xy, xz, yy, yz, zz, r0, r1, r2, o, x1, x2;
			if(a != b and: { ia.notNil or: { ib.notNil } }) {
				both = ia.notNil and: { ib.notNil };
				if(dim == 1) {
					// the 1D block is K + D (times wk, wd), off the diagonal -(K + D)
					c1 = kk + dd; r0 = c1.abs;
					if(ia.notNil) { o = a * 2; acc[o] = acc[o] + (c1 * ia); if(both) { acc[o + 1] = acc[o + 1] + (r0 * ia) } };
					if(ib.notNil) { o = b * 2; acc[o] = acc[o] + (c1 * ib); if(both) { acc[o + 1] = acc[o + 1] + (r0 * ib) } };
				} {
					// 2D/3D, linearised at the current positions: K t I + (K + D - K t) u u',
					// u the unit vector along the link, t = 1 - L0 / L
					x1 = masses[a][\x]; x2 = masses[b][\x];
					ux = x2[0] - x1[0]; uy = x2[1] - x1[1]; uz = if(dim == 3) { x2[2] - x1[2] } { 0 };
					len = ((ux * ux) + (uy * uy) + (uz * uz)).sqrt;
					if(len > 0) {
						ux = ux / len; uy = uy / len; uz = uz / len;
						c1 = kk * (1 - (l0 / len)); c2 = kk + dd - c1;
					} {
						// a zero-length spring at rest pulls alike in every direction; with a rest
						// length its direction is undefined (left out, as in stability)
						if(l0 == 0) { c1 = kk.abs + dd.abs; c2 = 0 }
					};
					if(c1.notNil) {
						xx = c2 * ux * ux; xy = c2 * ux * uy; yy = c2 * uy * uy;
						ax = ux.abs; ay = uy.abs; az = uz.abs;
						// |row p of the block|: |c1 + c2 u_p²| + |c2 u_p| (sum of |u_q|, q != p)
						r0 = (c1 + xx).abs + (c2 * ax * (ay + az)).abs;
						r1 = (c1 + yy).abs + (c2 * ay * (ax + az)).abs;
						if(dim == 2) {
							if(ia.notNil) {
								o = a * 6; acc[o] = acc[o] + (c1 * ia); acc[o + 1] = acc[o + 1] + (xx * ia);
								acc[o + 2] = acc[o + 2] + (xy * ia); acc[o + 3] = acc[o + 3] + (yy * ia);
								if(both) { acc[o + 4] = acc[o + 4] + (r0 * ia); acc[o + 5] = acc[o + 5] + (r1 * ia) }
							};
							if(ib.notNil) {
								o = b * 6; acc[o] = acc[o] + (c1 * ib); acc[o + 1] = acc[o + 1] + (xx * ib);
								acc[o + 2] = acc[o + 2] + (xy * ib); acc[o + 3] = acc[o + 3] + (yy * ib);
								if(both) { acc[o + 4] = acc[o + 4] + (r0 * ib); acc[o + 5] = acc[o + 5] + (r1 * ib) }
							}
						} {
							xz = c2 * ux * uz; yz = c2 * uy * uz; zz = c2 * uz * uz;
							r2 = (c1 + zz).abs + (c2 * az * (ax + ay)).abs;
							[[a, ia], [b, ib]].do { |end|
								var w = end[1];
								if(w.notNil) {
									o = end[0] * 10;
									acc[o] = acc[o] + (c1 * w); acc[o + 1] = acc[o + 1] + (xx * w);
									acc[o + 2] = acc[o + 2] + (xy * w); acc[o + 3] = acc[o + 3] + (xz * w);
									acc[o + 4] = acc[o + 4] + (yy * w); acc[o + 5] = acc[o + 5] + (yz * w);
									acc[o + 6] = acc[o + 6] + (zz * w);
									if(both) {
										acc[o + 7] = acc[o + 7] + (r0 * w); acc[o + 8] = acc[o + 8] + (r1 * w);
										acc[o + 9] = acc[o + 9] + (r2 * w)
									}
								}
							}
						}
					}
				}
			}
		};
		masses.do { |m, i|
			var o, w;
			if(m[\m] > 0) {
				invM[i] = w = 1 / m[\m];
				// the mass's damping to the environment (1D too, an MSS extension; implicit: in
				// the implicit step)
				if(implicit.not) { o = i * stride; acc[o] = acc[o] + (m[\dEnv] * wd * w) }
			};
			if(m[\dEnv] < 0) { negative = true };
		};
		links.do { |l|
			if(l[\d] < 0) { negative = true };
			if(implicit.not or: { this.prIsImplicitLink(l).not }) { addLink.(l[\m1], l[\m2], l[\k], l[\d], l[\l0]) }
		};
		nlLinks.do { |l, j|
			if(l[\nlD] < 0) { negative = true };
			if(l[\nlPow] == 1) { addLink.(l[\m1], l[\m2], l[\nlK], l[\nlD], l[\nlL0]) } {
				// pow != 1: its counted slope (nlStiffness), along the link (rest length: the
				// current length)
				nlk[j] !? { |c| addLink.(l[\m1], l[\m2], c[\k], l[\nlD], this.currentLength(l[\m1], l[\m2])) }
			}
		};
		// the highest row sum of |M⁻¹ W|: the row of the mass's block plus its off-diagonal sum
		// (no Array made per mass: this runs at every SynthDef build)
		nm.do { |i|
			var o = i * stride, c;
			if(invM[i].notNil) {
				c = acc[o];
				switch(dim,
					1, { bound = max(bound, c.abs + acc[o + 1]) },
					2, {
						bound = max(bound, (c + acc[o + 1]).abs + acc[o + 2].abs + acc[o + 4]);
						bound = max(bound, acc[o + 2].abs + (c + acc[o + 3]).abs + acc[o + 5])
					},
					3, {
						bound = max(bound, (c + acc[o + 1]).abs + acc[o + 2].abs + acc[o + 3].abs + acc[o + 7]);
						bound = max(bound, acc[o + 2].abs + (c + acc[o + 4]).abs + acc[o + 5].abs + acc[o + 8]);
						bound = max(bound, acc[o + 3].abs + acc[o + 5].abs + (c + acc[o + 6]).abs + acc[o + 9])
					})
			}
		};
		message = case
		{ negative } { "negative damping makes it grow" }
		{ bound < limit } { "stable: Gershgorin's bound on mu + 2 eta per sub-step is % < %".format(bound.round(1e-4), limit) }
		{ "Gershgorin's bound on mu + 2 eta per sub-step is % >= % (%, % substeps): model.stability gives the precise estimate and what to change".format(
			bound.round(1e-4), limit, this.integrator, n) };
		^(stable: negative.not and: { bound < limit }, bound: bound, limit: limit, message: message)
	}

	stability { |sampleRate = 48000, loops = 1, rate = \audio, blockSize = 64, nlRange|
		// implicit: only what runs explicitly counts (1D links with K or D < 0; 2D/3D links with
		// a rest length or K < 0; NLlinks); the linear part and DEnv are implicit
		var implicit = this.integrator == \implicit;
		var s = (kind: \model, masses: Array.series(masses.size),
			links: Array.series(links.size).reject { |j| implicit and: { this.prIsImplicitLink(links[j]) } },
			flexLinks: [], nlLinks: Array.series(nlLinks.size), noDEnv: implicit,
			nlStiffness: this.nlStiffness(nlRange));
		var stepRate = MSSModel.stepRate(sampleRate, loops, rate, blockSize);
		// per sub-step of h = 1 / substeps: mu h^2 + 2 eta h below the integrator's limit
		var n = this.substeps, limit = this.class.stabilityLimits[this.integrator];
		var eff = this.prOperator(s, 1 / n.squared, 2 / n), stiff, damp, bound, muEff, muMax, etaMax, stable, needed, negative;
		var notes = List.new, fMax, message, steps;
		bound = this.stabilityBound(nlRange)[\bound];
		negative = links.any { |l| l[\d] < 0 } or: { masses.any { |m| m[\dEnv] < 0 } }
			or: { nlLinks.any { |l| l[\nlD] < 0 } };
		if(nlLinks.any { |l| l[\nlPow] > 1 }) {
			notes.add("NLlinks of pow > 1 counted at %x their slope at the deformation %".format(
				nlLinks.select { |l| l[\nlPow] > 1 }.collect { |l| this.class.nlSafety(l[\nlPow]).round(0.01) }.asSet.asArray.sort.join("/"),
				if(nlRange.notNil) { "nlRange (%)".format(nlRange) } {
					"the state's energy can reach" ++ if(inBindings.notEmpty) { "; inputs can drive them further: pass nlRange" } { "" } }))
		};
		if(nlLinks.any { |l| l[\nlPow] < 1 }) { notes.add("NLlinks of pow < 1 are left out (their force grows slower than linearly)") };
		if(implicit) {
			notes.add("implicit: the linear part is stable at any K/M, this is the explicit rest");
			if(dim > 1 and: { links.any { |l| this.prIsImplicitLink(l) and: { l[\d] != 0 } } }) {
				notes.add("the dampers of zero-length links run explicitly, left out")
			}
		};
		if(eff[\n] == 0) {
			^(stable: true, muMax: 0, etaMax: 0, muEff: 0, bound: 0, loopsNeeded: 1, fMax: 0,
				message: "no mobile mass: nothing moves")
		};
		stiff = this.prOperator(s, 1, 0);
		damp = this.prOperator(s, 0, 1);
		// Lanczos: a few steps give the highest eigenvalue closely (from below); the
		// bound decides when it is below 4, so big models take fewer steps then
		steps = if(eff[\n] > 2000) { if(bound < limit) { 12 } { 30 } } { if(bound < limit) { 40 } { 120 } };
		muEff = this.prLanczos(eff, steps).maxItem;
		muMax = this.prLanczos(stiff, steps).maxItem;
		etaMax = this.prLanczos(damp, steps).maxItem;
		stable = (muEff < limit) and: { negative.not };
		needed = (1 .. 4096).detect { |n| (muMax / n.squared) + (2 * etaMax / n) < 4 } ? inf;
		if(negative) { needed = inf; notes.add("negative damping makes it grow") };
		fMax = if(muMax < 4) { acos(1 - (muMax / 2)) * stepRate / 2pi } { nil };
		message = if(stable) {
			"stable: highest mode mu + 2 eta = % < % (Gershgorin bound %)".format(muEff.round(1e-4), limit, bound.round(1e-4))
		} {
			"UNSTABLE: highest mode mu + 2 eta = % >= % (per sub-step; loops does not help with the same K and D). "
			"More substeps (% needed with %), or the same physical model with loops: % with K / %, D and dEnv / %".format(
				muEff.round(1e-4), limit,
				(1 .. 64).detect { |k| (muMax / k.squared) + (2 * etaMax / k) < limit } ? ">64", this.integrator,
				needed, needed.squared, needed)
		};
		if(notes.notEmpty) { message = message ++ " (" ++ notes.join("; ") ++ ")" };
		^(stable: stable, muMax: muMax, etaMax: etaMax, muEff: muEff, bound: bound, loopsNeeded: needed,
			fMax: fMax, message: message)
	}

	// ---- private ----

	// A structure Event from nil (last of structures, else whole model), an index into
	// structures, a group name, or an Event.
	prStructure { |structure|
		var list = this.tryPerform(\structures), g;
		if(structure.isNil) {
			structure = if(list.notNil and: { list.size > 0 }) { list.last };
			if(structure.isNil) {
				^(kind: \model, masses: Array.series(masses.size), links: Array.series(links.size), flexLinks: [])
			};
		};
		if(structure.isNumber) { ^list[structure] };
		if(structure.isKindOf(Symbol) or: { structure.isString }) {
			g = structure.asSymbol;
			^(kind: \group, masses: this.group(g, \masses), links: this.group(g, \links), flexLinks: [])
		};
		^structure
	}

	// Mobile masses of a structure (M > 0), structure order.
	prMobile { |s|
		var list = s[\mobile] ?? { s[\masses] };
		if(list.isNil or: { list.isEmpty }) {
			list = ((s[\links].asArray ++ s[\flexLinks].asArray).collect { |j| [links[j][\m1], links[j][\m2]] }).flat.asSet.asArray.sort
		};
		^list.asArray.select { |i| masses[i][\m] > 0 }
	}

	// The symmetric operator M^-1/2 (wk K + wd C) M^-1/2 on the mobile masses of a
	// structure (its links; 2D/3D linearised at the current positions: K (u u' + t (I - u u'))
	// with t = 1 - L0/L, link damping D u u', mass dEnv on the diagonal), as sparse rows.
	// Is link l in the implicit scheme's linear part? (plugins/engine/mss_implicit.hpp)
	prIsImplicitLink { |l|
		^(l[\k] >= 0) and: { if(dim == 1) { l[\d] >= 0 } { l[\l0] == 0 } }
	}

	prOperator { |s, wk = 1, wd = 0|
		var mobile = this.prMobile(s), map = IdentityDictionary.new, n, entries;
		var add = { |r, c, v| var row; if(v != 0) { row = entries[r] ?? { var d = IdentityDictionary.new; entries[r] = d; d }; row[c] = (row[c] ? 0) + v } };
		var rows, cols, vals, gersh, invSqrtM;
		var linkList = (s[\links].asArray ++ s[\flexLinks].asArray).collect { |j|
			var l = links[j]; [l[\m1], l[\m2], l[\k], l[\d], l[\l0]]
		};
		(s[\nlLinks] ? []).do { |j|
			var l = nlLinks[j], c;
			if(l[\nlPow] == 1) { linkList = linkList.add([l[\m1], l[\m2], l[\nlK], l[\nlD], l[\nlL0]]) } {
				// the stability estimate's counted slope (nlStiffness), along the link
				c = s[\nlStiffness] !? { |a| a[j] };
				c !? { linkList = linkList.add([l[\m1], l[\m2], c[\k], l[\nlD], this.currentLength(l[\m1], l[\m2])]) }
			}
		};
		mobile.do { |m, i| map[m] = i };
		n = mobile.size * dim;
		entries = Array.newClear(n);
		invSqrtM = mobile.collect { |m| masses[m][\m].sqrt.reciprocal };
		linkList.do { |l|
			var a = map[l[0]], b = map[l[1]], blk, len, u, t, kk = l[2] * wk, dd = l[3] * wd;
			if(a.notNil or: { b.notNil }) {
				if(dim == 1) {
					blk = [[kk + dd]]
				} {
					u = masses[l[1]][\x] - masses[l[0]][\x];
					len = u.squared.sum.sqrt;
					if(len > 0) {
						u = u / len;
						t = 1 - (l[4] / len);
						blk = dim.collect { |p| dim.collect { |q|
							((kk + dd) * u[p] * u[q]) + (kk * t * ((if(p == q) { 1 } { 0 }) - (u[p] * u[q])))
						} };
					};
				};
				if(blk.notNil) {
					dim.do { |p| dim.do { |q|
						var v = blk[p][q];
						if(a.notNil) { add.(a * dim + p, a * dim + q, v * invSqrtM[a].squared) };
						if(b.notNil) { add.(b * dim + p, b * dim + q, v * invSqrtM[b].squared) };
						if(a.notNil and: { b.notNil }) {
							add.(a * dim + p, b * dim + q, v.neg * invSqrtM[a] * invSqrtM[b]);
							add.(b * dim + p, a * dim + q, v.neg * invSqrtM[a] * invSqrtM[b]);
						}
					} }
				}
			}
		};
		// mass dEnv damps in 1D too (an MSS extension of pmpd~, mss_network.hpp)
		if(wd != 0 and: { s[\noDEnv] != true }) {
			mobile.do { |m, i| dim.do { |p| add.(i * dim + p, i * dim + p, masses[m][\dEnv] * wd / masses[m][\m]) } }
		};
		rows = Array.fill(n, { List.new }); vals = Array.fill(n, { List.new });
		entries.do { |row, r| row !? { row.keysValuesDo { |c, v| rows[r].add(c); vals[r].add(v) } } };
		cols = rows.collect(_.asArray); vals = vals.collect(_.asArray);
		// Gershgorin on M^-1 W (same spectrum): row sums of |M^-1 W| = sqrt(M_i) |A_i.| / sqrt(M_j)
		gersh = Array.series(n).collect { |r|
			var sum = 0;
			cols[r].do { |c, k| sum = sum + (vals[r][k].abs * invSqrtM[c div: dim] / invSqrtM[r div: dim]) };
			sum
		}.maxItem ? 0;
		^(n: n, cols: cols, vals: vals, gershgorin: gersh, mobile: mobile)
	}

	prApply { |op, x|
		// inlined loops (while): a closure per element costs twice as much (issue 18, item 5)
		var cols = op[\cols], vals = op[\vals], n = cols.size, y = Array.newClear(n), r = 0;
		while { r < n } {
			var c = cols[r], v = vals[r], sum = 0, k = 0, m = c.size;
			while { k < m } { sum = sum + (v[k] * x[c[k]]); k = k + 1 };
			y[r] = sum; r = r + 1
		};
		^y
	}

	// Ritz values (eigenvalue estimates, all of them when steps >= n) of a symmetric
	// operator: Lanczos, restarted on breakdown (so multiple eigenvalues appear as often as
	// they occur), then Sturm bisection on the tridiagonal. The basis is kept orthogonal by
	// partial reorthogonalisation (Simon 1984): the three-term recurrence and one local pass
	// against the last two vectors every step, and a full modified Gram-Schmidt pass
	// against every basis vector (a second when the first removed most of the vector:
	// Kahan and Parlett's "twice is enough", ratio 0.7) only when the estimated loss of
	// orthogonality (Simon's omega recurrence) passes sqrt(eps), for that vector and the
	// next; semi-orthogonality keeps the Ritz values accurate to rounding. full: true
	// reorthogonalises every step (the reference the tests compare with). The vector
	// operations are inlined loops in place (issue 18, item 5: a 200-mass model's 200
	// steps took 2.6 s with a closure per element and full reorthogonalisation).
	prLanczos { |op, steps, full = false|
		var n = op[\n], m, alphas = List.new, betas = List.new, basis = List.new, q, qPrev, w, a, b, bPrev = 0, restart = 0;
		var eps = 1.1102230246251565e-16, root = eps.sqrt, omega = [1], omegaPrev = [], forceNext = false, anorm;
		var dot = { |x, y| var sum = 0, i = 0; while { i < n } { sum = sum + (x[i] * y[i]); i = i + 1 }; sum };
		var axpy = { |v, p, c| var i = 0; while { i < n } { v[i] = v[i] - (p[i] * c); i = i + 1 }; v };
		var orthPass = { |v|
			var j = 0, nb = basis.size;
			while { j < nb } { axpy.(v, basis[j], dot.(v, basis[j])); j = j + 1 };
			v
		};
		var orth = { |v|
			var before = dot.(v, v).sqrt;
			orthPass.(v);
			if(dot.(v, v).sqrt < (0.7 * before)) { orthPass.(v) };
			v
		};
		var fresh = { restart = restart + 1; n.collect { |i| ((sin((i + 1) * 12.9898 + (restart * 78.233)) * 43758.5453).frac) - 0.5 } };
		var scale, scaled = { |v, f| var i = 0, r = Array.newClear(n); while { i < n } { r[i] = v[i] * f; i = i + 1 }; r };
		if(n == 0) { ^[] };
		if(op[\cols].every(_.isEmpty)) { ^0 ! n };
		m = min(n, steps ? n);
		q = fresh.value; q = scaled.(q, dot.(q, q).sqrt.reciprocal);
		scale = op[\gershgorin].max(1e-300);
		anorm = scale;
		block {|break|
			m.do { |j|
				var omegaNew, worst = 0, k;
				basis.add(q);
				w = this.prApply(op, q);
				if(qPrev.notNil and: { bPrev != 0 }) { axpy.(w, qPrev, bPrev) };
				a = dot.(w, q); alphas.add(a);
				if(j + 1 == m) { break.value };
				axpy.(w, q, a);
				if(full) { orth.(w) } {
					axpy.(w, q, dot.(w, q));
					if(qPrev.notNil) { axpy.(w, qPrev, dot.(w, qPrev)) };
				};
				b = dot.(w, w).sqrt;
				if(b < (1e-9 * scale)) {
					// breakdown: an invariant subspace is done; restart orthogonal to it
					w = orth.(fresh.value);
					b = dot.(w, w).sqrt;
					if(b < 1e-12) { break.value };
					q = scaled.(w, 1 / b); betas.add(0);
					omegaNew = Array.fill(j + 2, eps); omegaNew[j + 1] = 1;
					forceNext = false;
				} {
					if(full.not) {
						// omega_{j+1,k} = (beta_k w_{j,k+1} + (alpha_k - alpha_j) w_{j,k}
						//   + beta_{k-1} w_{j,k-1} - beta_{j-1} w_{j-1,k}) / beta_j (+ rounding)
						omegaNew = Array.newClear(j + 2);
						k = 0;
						while { k < j } {
							var t = (betas[k] * omega[k + 1]) + ((alphas[k] - a) * omega[k])
								+ (if(k > 0) { betas[k - 1] * omega[k - 1] } { 0 }) - (bPrev * omegaPrev[k]);
							t = (t + (t.sign * 2 * eps * anorm)) / b;
							omegaNew[k] = t;
							if(t.abs > worst) { worst = t.abs };
							k = k + 1
						};
						omegaNew[j] = eps * anorm / b * n.sqrt;
						omegaNew[j + 1] = 1;
						if(forceNext or: { worst > root }) {
							orth.(w);
							b = dot.(w, w).sqrt;
							k = 0; while { k <= j } { omegaNew[k] = eps; k = k + 1 };
							forceNext = forceNext.not;
						};
					};
					q = scaled.(w, 1 / b); betas.add(b);
				};
				if(full.not) { omegaPrev = omega; omega = omegaNew };
				qPrev = basis.last; bPrev = betas.last;
			}
		};
		^MSSModel.tridiagonalEigenvalues(alphas.asArray, betas.asArray)
	}

	// All eigenvalues (ascending) of the symmetric tridiagonal matrix with diagonal
	// alphas and off-diagonal betas: the QL algorithm with implicit Wilkinson shifts, no
	// eigenvectors (O(n^2); Sturm bisection, which it replaces, was O(n^2) times 50 and took
	// 0.4 s at n = 200). Accurate to rounding relative to the largest |eigenvalue|.
	*tridiagonalEigenvalues { |alphas, betas|
		var n = alphas.size, d, e, l = 0, eps = 2.220446049250313e-16;
		var hyp = { |x, y| var ax = x.abs, ay = y.abs; if(ax > ay) { ax * (1 + (ay / ax).squared).sqrt } { if(ay == 0) { 0 } { ay * (1 + (ax / ay).squared).sqrt } } };
		if(n == 0) { ^[] };
		d = alphas.asArray.collect(_.asFloat);
		e = Array.fill(n, { |i| if(i < (n - 1)) { betas[i].asFloat } { 0.0 } });
		while { l < n } {
			var iter = 0, m, done = false;
			while { done.not } {
				var dd, g, r, sn = 1.0, c = 1.0, p = 0.0, i, f, bb, under = false;
				m = l;
				while { m < (n - 1) and: {
					dd = d[m].abs + d[m + 1].abs;
					e[m].abs > (eps * dd)
				} } { m = m + 1 };
				if(m == l or: { iter >= 60 }) { done = true } {
					iter = iter + 1;
					g = (d[l + 1] - d[l]) / (2 * e[l]);
					r = hyp.(g, 1);
					g = d[m] - d[l] + (e[l] / (g + (if(g >= 0) { r } { r.neg })));
					i = m - 1;
					while { i >= l and: { under.not } } {
						f = sn * e[i]; bb = c * e[i];
						r = hyp.(f, g);
						e[i + 1] = r;
						if(r == 0) {
							// underflow: deflate and start again
							d[i + 1] = d[i + 1] - p; e[m] = 0; under = true
						} {
							sn = f / r; c = g / r;
							g = d[i + 1] - p;
							r = ((d[i] - g) * sn) + (2 * c * bb);
							p = sn * r;
							d[i + 1] = g + p;
							g = (c * r) - bb;
							i = i - 1
						}
					};
					if(under.not) { d[l] = d[l] - p; e[l] = g; e[m] = 0 };
				}
			};
			l = l + 1
		};
		^d.sort
	}

	// Eigenvalues of M⁻¹K of a structure, ascending: analytic for uniform fixed-fixed
	// strings, rings and fixed-edge membranes (1D), numerical otherwise.
	prEigenvalues { |s|
		var mobile = this.prMobile(s), near = s[\links].asArray, flex = s[\flexLinks].asArray;
		var ks = near.collect { |j| links[j][\k] }, ms = mobile.collect { |i| masses[i][\m] };
		var uniform, n = mobile.size, kind = s[\kind], borders = s[\borders].asArray, size = s[\size].asArray;
		var w, h, k, m;
		uniform = dim == 1 and: { ks.notEmpty } and: { ms.notEmpty }
			and: { ks.every { |v| v == ks[0] } } and: { ms.every { |v| v == ms[0] } }
			and: { flex.every { |j| links[j][\k] == 0 } };
		if(uniform) {
			k = ks[0]; m = ms[0];
			if(kind == \string and: { borders.size == 0 or: { borders.every { |b| b == \fixed } } }
				and: { near.size == (n + 1) }) {
				^(1 .. n).collect { |i| 4 * k / m * sin(i * pi / (2 * (n + 1))).squared }
			};
			if((kind == \ring or: { borders.includes(\looped) }) and: { near.size == n } and: { n > 2 }) {
				^(0 .. n - 1).collect { |i| 4 * k / m * sin(i * pi / n).squared }.sort
			};
			if(kind == \membrane and: { size.size == 2 } and: { borders.every { |b| b == \fixed } }) {
				#w, h = case
				{ size[0] * size[1] == n } { size }
				{ (size[0] - 2) * (size[1] - 2) == n } { size - 2 }
				{ [nil, nil] };
				if(w.notNil and: { near.size == ((w * (h + 1)) + (h * (w + 1))) }) {
					^(1 .. w).collect { |p| (1 .. h).collect { |q|
						4 * k / m * (sin(p * pi / (2 * (w + 1))).squared + sin(q * pi / (2 * (h + 1))).squared)
					} }.flat.sort
				}
			}
		};
		^this.prLanczos(this.prOperator(s, 1, 0), 400)
	}

	// [c, b]: the damping of a structure as eta = c * mu + b (exact when proportional).
	prDampingOf { |s|
		var all = s[\links].asArray ++ s[\flexLinks].asArray, mobile = this.prMobile(s);
		var sk = 0, sd = 0, c, b = 0;
		all.do { |j| sk = sk + links[j][\k].abs; sd = sd + (links[j][\d] * links[j][\k].abs) };
		c = if(sk > 0) { sd / all.collect { |j| links[j][\k].squared }.sum.max(1e-300) } { 0 };
		// 2D/3D link damping acts along links only: it damps no transverse mode
		if(dim > 1) { c = 0 };
		// mass dEnv damps every mode alike (in 1D too: an MSS extension of pmpd~)
		if(mobile.notEmpty) { b = mobile.collect { |i| masses[i][\dEnv] / masses[i][\m] }.mean };
		^[c, b]
	}
}
