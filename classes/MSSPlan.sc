// MSSPlan: say the accuracy, get the cheapest configuration (issue 18, item 2; guide: MSS
// Speed and Accuracy, "The planner"). For each candidate (integrator x sub-steps x
// precision, or modal synthesis) it predicts, per mode of the model, the error the
// scheme makes, from the scheme's exact one-step 2x2 matrix for that mode (no
// simulation), and the cost from a cost model calibrated on this machine
// (bench/bench_plan_cost.py writes classes/generated/MSSCostModel.sc); the cheapest
// candidate that meets every requested bound is the plan.
//
// One mode of a linear model, time in steps (one step: one sample of MSS1D's loops, the
// model's time unit): x'' = -mu x - eta x' (mu, eta: the mode's stiffness and damping
// eigenvalues per step, MSSModel.modes). The schemes as plugins/engine/mss_network.hpp
// and mss_implicit.hpp run them, n sub-steps of h = 1 / n per step, on the state (x, v):
//   kick(a)   v += a (-mu x - eta v)    (forces at the current x and v: Damping::Velocity)
//   drift(b)  x += b v
//   pmpd        kick(h) then drift(h)   (symplectic Euler; at n = 1 pmpd~'s step exactly)
//   verlet      kick(h/2) drift(h) kick(h/2)
//   forestRuth  drift(th h/2) kick(th h) drift((1-th) h/2) kick((1-2th) h) drift((1-th) h/2)
//               kick(th h) drift(th h/2), th = 1 / (2 - 2^(1/3))
//   implicit    the trapezoidal rule: (1 + h eta/2 + h^2 mu/4) dv = h (-mu x - eta v) - (h^2/2) mu v,
//               x += h (v + dv/2), v += dv
// The step matrix's eigenvalues r e^(+-i w) give the discrete mode: w rad per step, decay
// -ln r per step; the continuous mode is s = -eta/2 +- i sqrt(mu - eta^2/4). cents =
// 1200 log2(w / wc); t60 error = T60 / T60c - 1; stable iff the spectral radius is <= 1.

MSSPlan {
	classvar <theta = 1.3512071919596576340476878089715;
	// the stiffness eigenvalues of the models planned lately, by content (prEigenvalues:
	// seconds for a few hundred masses of no closed form; a second plan of the same model,
	// e.g. MSS1D.ar(accuracy:) after model.plan, or several requests, reuses them)
	classvar eigenCache, eigenOrder;
	*clearCache { eigenCache = nil; eigenOrder = nil }

	// The model's stiffness eigenvalues for structure s (MSSModel.prEigenvalues), cached by
	// the content they depend on (dimension, structure, masses, links, NLlinks): an edit to
	// the model makes a new key. The last 8 are kept.
	*prEigenvalues { |model, s|
		var key = [model.dim, s[\kind], s[\masses].copy, s[\links].copy, s[\flexLinks].copy, s[\nlLinks].copy,
			s[\borders].copy, s[\size].copy,
			model.masses.collect { |e| [e[\m], e[\x].copy] },
			model.links.collect { |l| [l[\m1], l[\m2], l[\k], l[\d], l[\l0]] },
			model.nlLinks.collect { |l| [l[\m1], l[\m2], l[\nlK], l[\nlD], l[\nlPow], l[\nlL0]] }];
		var mus;
		eigenCache = eigenCache ?? { Dictionary.new };
		eigenOrder = eigenOrder ?? { List.new };
		mus = eigenCache[key];
		if(mus.notNil) { ^mus.copy };
		mus = model.prEigenvalues(s);
		eigenCache[key] = mus.copy;
		eigenOrder.add(key);
		if(eigenOrder.size > 8) { eigenCache.removeAt(eigenOrder.removeAt(0)) };
		^mus
	}

	*schemes { ^#[\pmpd, \verlet, \forestRuth, \implicit] }
	*substepGrid { ^#[1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64] }
	// the unit roundoff of each precision
	*epsilon { |bits| ^if(bits == 64) { 2 ** -53 } { 2 ** -24 } }
	// Force evaluations per sub-step (mss_network.hpp's schemeStep).
	*evaluations { |scheme| ^(pmpd: 1, verlet: 2, forestRuth: 3, implicit: 2)[scheme] }

	// ---- one mode, one step ----

	// 2x2 matrices as [a, b, c, d]: x' = a x + b v, v' = c x + d v
	*prMul { |p, q|
		^[(p[0] * q[0]) + (p[1] * q[2]), (p[0] * q[1]) + (p[1] * q[3]),
			(p[2] * q[0]) + (p[3] * q[2]), (p[2] * q[1]) + (p[3] * q[3])]
	}
	*prKick { |a, mu, eta| ^[1, 0, a.neg * mu, 1 - (a * eta)] }
	*prDrift { |b| ^[1, b, 0, 1] }
	*prPow { |m, n|
		var result = [1, 0, 0, 1], base = m;
		while { n > 0 } {
			if(n.odd) { result = this.prMul(base, result) };
			base = this.prMul(base, base);
			n = n div: 2;
		};
		^result
	}

	// The matrix of one step (n sub-steps) of scheme for the mode (mu, eta per step).
	*stepMatrix { |scheme, mu, eta = 0, substeps = 1|
		var h = 1 / substeps, s, th = theta, a, dv;
		s = switch(scheme,
			\pmpd, { this.prMul(this.prDrift(h), this.prKick(h, mu, eta)) },
			\verlet, {
				this.prMul(this.prKick(h / 2, mu, eta), this.prMul(this.prDrift(h), this.prKick(h / 2, mu, eta)))
			},
			\forestRuth, {
				[this.prDrift(th * h / 2), this.prKick(th * h, mu, eta), this.prDrift((1 - th) * h / 2),
					this.prKick((1 - (2 * th)) * h, mu, eta), this.prDrift((1 - th) * h / 2),
					this.prKick(th * h, mu, eta), this.prDrift(th * h / 2)]
				.inject([1, 0, 0, 1]) { |acc, m| this.prMul(m, acc) }
			},
			\implicit, {
				a = 1 + (h * eta / 2) + (h * h * mu / 4);
				// dv = dx x + dvv v
				dv = [(h * mu).neg / a, ((h * eta).neg - (h * h * mu / 2)) / a];
				[1 + (h * dv[0] / 2), h + (h * dv[1] / 2), dv[0], 1 + dv[1]]
			},
			{ Error("MSSPlan: integrator must be one of %, not %".format(this.schemes, scheme)).throw });
		^this.prPow(s, substeps)
	}

	// The discrete mode of a step matrix: (omega: rad per step, sigma: amplitude decay rate
	// per step, radius: spectral radius, oscillates: complex eigenvalues).
	*discreteMode { |m|
		var tr = m[0] + m[3], det = (m[0] * m[3]) - (m[1] * m[2]), disc = (tr * tr) - (4 * det), r, l1, l2;
		if(disc < 0) {
			r = det.max(0).sqrt;
			^(omega: acos((tr / (2 * r)).clip(-1, 1)), sigma: log(r).neg, radius: r, oscillates: true)
		};
		l1 = (tr + disc.sqrt) / 2; l2 = (tr - disc.sqrt) / 2;
		r = max(l1.abs, l2.abs);
		^(omega: if(min(l1, l2) < 0) { pi } { 0 }, sigma: log(r.max(1e-300)).neg, radius: r, oscillates: false)
	}

	// The continuous mode (omega rad per step, sigma per step) of mu, eta.
	*continuousMode { |mu, eta = 0|
		var q = mu - (eta * eta / 4);
		if(q > 0) { ^(omega: q.sqrt, sigma: eta / 2) };
		^(omega: 0, sigma: (eta / 2) - (q.neg.sqrt))
	}

	// One mode under one scheme: its discrete mode, and its errors against ref (a
	// continuous mode: omega, sigma; default the continuous mode of mu, eta): cents (nil
	// when either does not oscillate), t60 (relative error of the T60), stable.
	*modeError { |scheme, mu, eta = 0, substeps = 1, ref|
		var d = this.discreteMode(this.stepMatrix(scheme, mu, eta, substeps)), cents, t60;
		ref = ref ?? { this.continuousMode(mu, eta) };
		cents = if(d[\oscillates] and: { ref[\omega] > 0 }) { 1200 * log2(d[\omega] / ref[\omega]) };
		t60 = case
		{ ref[\sigma] > 0 and: { d[\sigma] > 0 } } { (ref[\sigma] / d[\sigma]) - 1 }
		{ ref[\sigma] == 0 and: { d[\sigma].abs < 1e-12 } } { 0 }
		{ ref[\sigma] == 0 } { if(d[\sigma] > 0) { -1 } { inf } } // should ring: decays, or grows
		{ inf }; // should decay: does not
		^d.put(\cents, cents).put(\t60, t60).put(\stable, d[\radius] <= (1 + 1e-12))
	}

	// ---- costs and rounding ----

	// ns per sample of a network of masses (mobile), links and nlLinks with scheme,
	// precision bits, substeps, at loops steps per sample: loops (a + n (b masses + c links
	// + e nlLinks)), the coefficients of MSSCostModel (bench/bench_plan_cost.py).
	*networkCost { |scheme, bits, substeps, masses, links, nlLinks = 0, loops = 1|
		// pmpd at one sub-step runs its own path (mss_network.hpp's step)
		var c = if(scheme == \pmpd and: { substeps == 1 }) { MSSCostModel.network[("pmpd" ++ bits ++ "_1").asSymbol] };
		c = c ?? { MSSCostModel.network[(scheme ++ bits).asSymbol] };
		^loops * (c[0] + (substeps * ((c[1] * masses) + (c[2] * links) + (c[3] * nlLinks))))
	}

	// ns per sample of MSSModal with modes modes, inlets inputs and outlets outputs.
	*modalCost { |modes, inlets = 1, outlets = 1|
		var c = MSSCostModel.modal;
		^c[0] + (modes * (c[1] + (c[2] * inlets) + (c[3] * outlets)))
	}

	// Predicted relative energy drift by rounding over `steps` sub-steps: a random walk of
	// one rounding per sub-step, C eps sqrt(steps); C from the measured 60 s float drifts
	// (bench/REPORT_accuracy.md, MSSCostModel.driftScale). Not included: the energy's
	// bounded oscillation around each explicit scheme's own conserved energy (step error,
	// no growth: it is part of the frequency error).
	*roundingDrift { |bits, steps|
		^MSSCostModel.driftScale * this.epsilon(bits) * steps.max(1).sqrt
	}

	// ---- the search ----

	// The plan for a list of modes. modes: Events (mu, eta per step; ref: the continuous
	// mode to compare with, default that of mu, eta; hz: its frequency in Hz, for upTo),
	// all modes of the model (the top one decides stability). request: Event (cents,
	// t60, drift, seconds, upTo), info: Event (stepRate, loops, masses, links, nlLinks,
	// inlets, outlets, linear, modalOk, modalModes, schemes, substeps, bits, modal,
	// cost: a Function (scheme, bits, n) -> ns, replacing networkCost).
	// Returns an Event: met, integrator, substeps, precision, modal, numModes, predicted
	// (cents, t60, drift, stable: the worst over the modes up to upTo; stable over all),
	// cost (ns per sample), message, reach (when not met: the best each quantity reaches),
	// candidates (every candidate evaluated, cheapest first, with its figures).
	*search { |modes, request, info|
		var upTo = request[\upTo] ?? { info[\stepRate] / 2 }, seconds = request[\seconds] ? 60;
		var schemes = info[\schemes] ? this.schemes, grid = info[\substeps] ? this.substepGrid;
		var bitsList = info[\bits] ? #[32, 64], cands = List.new, cache = IdentityDictionary.new;
		var heard = modes.select { |m| (m[\hz] ? 0) <= upTo }, evaluate, chosen, best, limit, result;
		var stepsPerSecond = info[\stepRate];
		schemes.do { |s| grid.do { |n| bitsList.do { |b|
			cands.add((integrator: s, substeps: n, precision: b, modal: false,
				cost: if(info[\cost].notNil) { info[\cost].(s, b, n) } {
					this.networkCost(s, b, n, info[\masses], info[\links], info[\nlLinks] ? 0, info[\loops] ? 1) }))
		} } };
		// modal synthesis with no mode to play is no candidate: it would be silent
		if(info[\modal] != false and: { info[\modalOk] == true } and: { (info[\modalModes] ? heard.size) > 0 }) {
			cands.add((integrator: \modal, substeps: 1, precision: 64, modal: true, numModes: info[\modalModes] ? heard.size,
				cost: this.modalCost(info[\modalModes] ? heard.size, info[\inlets] ? 1, info[\outlets] ? 1)));
			// the reduction by the scene (MSSModes with maxError): a candidate of its own when
			// the request says how many modes it keeps (sceneModes: MSSModes.numModes; the
			// scene's error, sceneError, is the reduction's, not the planner's prediction)
			request[\sceneModes] !? { |k|
				cands.add((integrator: \modal, substeps: 1, precision: 64, modal: true, scene: true, numModes: k,
					sceneError: MSSModes.maxErrorFor(request),
					cost: this.modalCost(k, info[\inlets] ? 1, info[\outlets] ? 1)))
			}
		};
		cands = cands.sort { |a, b| a[\cost] <= b[\cost] };
		// the errors of a scheme and sub-steps do not depend on the precision: computed once
		evaluate = { |c|
			var key = (c[\integrator] ++ "_" ++ c[\substeps]).asSymbol, e = cache[key];
			if(e.isNil) {
				e = (cents: 0, t60: 0, stable: true, centsMode: nil);
				if(c[\modal].not) {
					// NLlinks of pow != 1: the stability estimate's counted slopes decide too
					// (MSSModel.nlStiffness; the linearised modes below give the accuracy)
					if(info[\stabilityCheck].notNil and: { info[\stabilityCheck].(c[\integrator], c[\substeps]).not }) {
						e[\stable] = false };
					modes.do { |m|
						var r = this.modeError(c[\integrator], m[\mu], m[\eta] ? 0, c[\substeps], m[\ref]);
						if(r[\stable].not) { e[\stable] = false };
						if((m[\hz] ? 0) <= upTo) {
							if(r[\cents].isNil and: { m[\ref].notNil and: { m[\ref][\omega] > 0 } }) { r[\cents] = inf };
							r[\cents] !? { |x| if(x.abs > e[\cents].abs) { e[\cents] = x; e[\centsMode] = m } };
							if(r[\t60].abs > e[\t60].abs) { e[\t60] = r[\t60] };
						}
					}
				};
				cache[key] = e;
			};
			c[\predicted] = (cents: e[\cents], t60: e[\t60], stable: e[\stable],
				drift: if(c[\modal]) { this.roundingDrift(64, seconds * stepsPerSecond) } {
					this.roundingDrift(c[\precision], seconds * stepsPerSecond * c[\substeps]) });
			c[\meets] = this.prMeets(c[\predicted], request);
			c[\shortfall] = this.prShortfall(c[\predicted], request);
			c
		};
		block { |break|
			cands.do { |c| evaluate.(c); if(c[\meets]) { chosen = c; break.value } };
		};
		// front: true: every candidate evaluated (for MSSPlan.plotFront), the choice the same
		if(request[\front] == true) { cands.do { |c| if(c[\predicted].isNil) { evaluate.(c) } } };
		result = (request: request, stepRate: info[\stepRate], upTo: upTo, numHeard: heard.size,
			linear: info[\linear] ? true, candidates: cands.select { |c| c[\predicted].notNil });
		if(chosen.notNil) {
			result.putAll(chosen).put(\met, true).put(\message, this.prDescribe(chosen, result));
			^this.prNoneHeard(result, modes)
		};
		// nothing meets: the candidate closest to the request (smallest worst ratio), and
		// the best each quantity reaches on its own (over the stable candidates)
		best = cands.select { |c| c[\predicted][\stable] }.sort { |a, b|
			(a[\shortfall] < b[\shortfall]) or: { a[\shortfall] == b[\shortfall] and: { a[\cost] <= b[\cost] } } }.first
			?? { cands.first };
		limit = (cents: cands.select { |c| c[\predicted][\stable] }.collect { |c| c[\predicted][\cents].abs }.minItem,
			t60: cands.select { |c| c[\predicted][\stable] }.collect { |c| c[\predicted][\t60].abs }.minItem,
			drift: cands.collect { |c| c[\predicted][\drift] }.minItem);
		result.putAll(best).put(\met, false).put(\reach, limit)
			.put(\message, "no configuration meets %: the closest is %; the best reachable: % cents, T60 within %, drift %".format(
				this.prRequestString(request), this.prDescribe(best, result), limit[\cents] !? { |x| x.asFloat.asStringPrec(3) },
				limit[\t60] !? { |x| x.asFloat.asStringPrec(3) }, limit[\drift]));
		^this.prNoneHeard(result, modes)
	}

	// No mode at or below upTo (e.g. every mode above the Nyquist frequency of the step
	// rate): the request measures nothing, modal synthesis is no candidate (it would play
	// silence), and the plan says so (silent: true; the network plays its modes folded
	// below the Nyquist frequency by the scheme, or not at all when unstable).
	*prNoneHeard { |result, modes|
		var lowest;
		if(result[\numHeard] > 0) { ^result.put(\silent, false) };
		lowest = modes.collect { |m| m[\hz] ? inf }.minItem;
		^result.put(\silent, true).put(\message, "no mode of the model is at or below % Hz (%): the request measures nothing audible at this rate, and modal synthesis would be silent; %".format(
			result[\upTo].round(0.1),
			if(lowest.notNil and: { lowest < inf }) { "the lowest is % Hz at a step rate of % Hz".format(lowest.round(0.1), result[\stepRate]) } { "no oscillating mode" },
			result[\message]))
	}

	*prMeets { |p, req|
		^p[\stable] and: { this.prShortfall(p, req) <= 1 }
	}

	// The worst ratio of predicted to requested over the quantities requested (<= 1: met).
	*prShortfall { |p, req|
		var worst = 0;
		if(p[\stable].not) { ^inf };
		req[\cents] !? { |x| worst = max(worst, p[\cents].abs / x.max(1e-300)) };
		req[\t60] !? { |x| worst = max(worst, p[\t60].abs / x.max(1e-300)) };
		req[\drift] !? { |x| worst = max(worst, p[\drift] / x.max(1e-300)) };
		^worst
	}

	*prRequestString { |req|
		^[\cents, \upTo, \t60, \drift, \seconds].select { |k| req[k].notNil }.collect { |k| "%: %".format(k, req[k]) }.join(", ")
	}

	*prDescribe { |c, result|
		var p = c[\predicted];
		^"% % (% ns per sample): max % cents and T60 within % up to % Hz (% modes), drift % over % s%".format(
			if(c[\modal]) { "MSSModal with % modes%".format(c[\numModes],
				if(c[\scene] == true) { " (reduced by the scene: MSSModes with maxError %, its outputs' relative RMS error)".format(c[\sceneError]) } { "" }) } {
				"% x%, %-bit".format(c[\integrator], c[\substeps], c[\precision]) },
			if(p[\stable]) { "stable" } { "UNSTABLE" }, c[\cost].round(0.1),
			p[\cents].asFloat.asStringPrec(3), p[\t60].asFloat.asStringPrec(3), result[\upTo].round(0.1), result[\numHeard],
			p[\drift].asFloat.asStringPrec(3), result[\request][\seconds] ? 60,
			if(result[\linear] == false) { " (for the linearisation at the current state: NLlinks of pow != 1 as links of their slope there; xlinks and interactors left out)" } { "" })
	}

	// A request, checked: an Event with any of cents, upTo, t60, drift, seconds.
	*prRequest { |accuracy|
		var known = #[\cents, \upTo, \t60, \drift, \seconds, \sampleRate, \modal, \integrators, \maxSubsteps, \precision, \front, \sceneError, \nlRange, \sceneModes];
		if(accuracy.isKindOf(Dictionary).not) {
			Error("plan: accuracy is an Event such as (cents: 1, upTo: 5000, t60: 0.02, drift: 1e-3, seconds: 60), not %".format(accuracy)).throw
		};
		accuracy.keysDo { |k|
			if(known.includes(k).not) { Error("plan: unknown accuracy key % (known: %)".format(k, known)).throw }
		};
		accuracy[\sceneModes] !? { |k|
			if(k.isInteger.not or: { k < 1 }) { Error("plan: sceneModes is the number of modes MSSModes kept (an Integer >= 1), not %".format(k)).throw } };
		[\cents, \t60, \drift].do { |k| accuracy[k] !? { |x|
			if(x.isNumber.not or: { x <= 0 }) { Error("plan: % must be a positive number, not %".format(k, x)).throw } } };
		^accuracy
	}

	// info's candidate restrictions from the request (integrators, maxSubsteps, precision, modal)
	*prRestrict { |info, req|
		req[\integrators] !? { |list| info[\schemes] = list.asArray };
		req[\maxSubsteps] !? { |n| info[\substeps] = this.substepGrid.select { |k| k <= n } };
		req[\precision] !? { |b| info[\bits] = [b] };
		req[\modal] !? { |m| if(m == false) { info[\modal] = false } };
		^info
	}
}

+ MSSModel {
	// The cheapest configuration that meets accuracy (an Event: cents: the largest mode
	// frequency error, in cents, of the modes up to upTo Hz; t60: the largest relative
	// error of their T60; drift: the relative energy drift by rounding over seconds; any of
	// them may be left out; sampleRate, and optionally integrators, maxSubsteps, precision,
	// modal: false to restrict the candidates). loops: MSS1D's loops (the step rate is
	// sampleRate * loops; 1/64 for .kr). structure: as modes (nil: the whole model; its one
	// structure, for the closed forms, when that holds every mass and link).
	// Returns an Event (MSSPlan.search): met, integrator, substeps, precision, modal,
	// numModes, predicted, cost, message, reach (when not met), candidates.
	plan { |accuracy, structure, loops = 1|
		// NLlinks of another power than 1: planned for the linearisation at the current
		// state (prLinearised), costed with the NLlinks
		if(nlLinks.any { |l| l[\nlPow] != 1 }) {
			^this.prLinearised.prPlan(accuracy, structure, loops, (links: links.size, nlLinks: nlLinks.size,
				stabilityCheck: this.prNLStabilityCheck(accuracy[\nlRange])))
		};
		^this.prPlan(accuracy, structure, loops)
	}

	prPlan { |accuracy, structure, loops = 1, counts|
		var req = MSSPlan.prRequest(accuracy), sr = accuracy[\sampleRate] ? 48000, stepRate = sr * loops;
		var s, mus, damp, modes, mobile, classical, info, nonlinear, all = Array.series(masses.size), floor;
		// nil: the whole model (its one structure when that spans every mass: closed forms)
		s = if(structure.isNil) {
			if(structures.size == 1 and: { structures[0][\masses].asArray.size == masses.size }
				and: { (structures[0][\links].asArray.size + structures[0][\flexLinks].asArray.size) == links.size }) {
				structures[0]
			} {
				(kind: \model, masses: all, links: Array.series(links.size), flexLinks: [],
					nlLinks: Array.series(nlLinks.size)) }
		} { this.prStructure(structure) };
		mus = MSSPlan.prEigenvalues(this, s);
		// the floor once (maxItem inside the select was quadratic: 8 s at 10,000 masses)
		floor = 1e-9 * (mus.maxItem ? 0).abs.max(1e-30);
		mus = mus.select { |mu| mu > floor };
		damp = this.prDampingOf(s);
		modes = mus.collect { |mu|
			var eta = (damp[0] * mu) + damp[1], c = MSSPlan.continuousMode(mu, eta);
			(mu: mu, eta: eta, hz: c[\omega] * stepRate / 2pi)
		};
		mobile = masses.count { |m| m[\m] > 0 };
		nonlinear = counts.notNil or: { nlLinks.any { |l| l[\nlPow] != 1 } } or: { this.tryPerform(\xLinks).size > 0 }
			or: { this.tryPerform(\interactors).size > 0 };
		// classical damping (proportional): the modal decomposition's larger size cap
		classical = links.collect { |l| if(l[\k] != 0) { l[\d] / l[\k] } { if(l[\d] == 0) { nil } { inf } } }
			.reject(_.isNil).asSet.size <= 1 and: {
				masses.select { |m| m[\m] > 0 }.collect { |m| m[\dEnv] / m[\m] }.asSet.size <= 1 };
		info = (stepRate: stepRate, loops: loops, masses: mobile, links: counts !? { counts[\links] } ?? { links.size },
			nlLinks: counts !? { counts[\nlLinks] } ?? { nlLinks.size },
			inlets: this.inlets.max(1), outlets: this.outlets, linear: nonlinear.not,
			modalOk: nonlinear.not and: { (mobile * dim) <= if(classical) { 1200 } { 300 } },
			modalModes: modes.count { |m| m[\hz] <= (req[\upTo] ?? { sr / 2 }) });
		counts !? { info[\stabilityCheck] = counts[\stabilityCheck] };
		MSSPlan.prRestrict(info, req);
		^MSSPlan.search(modes, req, info).put(\linearisedAt, if(counts.notNil) { \currentState })
	}

	// For the planner, a Function (integrator, substeps) -> stable: the stability estimate's
	// test (stability: mu / n^2 + 2 eta / n below the integrator's limit per sub-step) with
	// the NLlinks of pow > 1 counted as nlStiffness(nlRange) counts them; the implicit
	// scheme: its explicit rest only (the NLlinks, and the links outside its linear part).
	prNLStabilityCheck { |nlRange|
		var nlk = this.nlStiffness(nlRange), tops = IdentityDictionary.new, limits = this.class.stabilityLimits;
		var top = { |implicit|
			var s = (kind: \model, masses: Array.series(masses.size),
				links: Array.series(links.size).reject { |j| implicit and: { this.prIsImplicitLink(links[j]) } },
				flexLinks: [], nlLinks: Array.series(nlLinks.size), noDEnv: implicit, nlStiffness: nlk);
			var stiff = this.prOperator(s, 1, 0), damp = this.prOperator(s, 0, 1);
			if(stiff[\n] == 0) { [0, 0] } {
				[this.prLanczos(stiff, 30).maxItem ? 0, this.prLanczos(damp, 30).maxItem ? 0] }
		};
		^{ |scheme, n|
			var t = tops[scheme == \implicit] ?? { var r = top.(scheme == \implicit); tops[scheme == \implicit] = r; r };
			((t[0] / n.squared) + (2 * t[1] / n)) < limits[scheme]
		}
	}

	// A copy of the model with each NLlink of pow != 1 replaced by a link of its stiffness
	// at the current state, K pow |e|^(pow - 1) (e: the deformation, 1D x1 - x2 - L0;
	// 2D/3D the length minus L0, the link along the current direction: the tension's
	// transverse stiffness is left out), and its damper; outside its gate (lMin, lMax) or
	// with an infinite slope (pow < 1 at rest) it adds nothing. NLlinks of pow 1 stay.
	prLinearised {
		// a new model with copies of the elements the planner reads (no Buffers copied)
		var m = MSSModel(dim), keep = List.new;
		masses.do { |e| m.masses.add(e.copy.put(\x, e[\x].copy).put(\v, e[\v].copy).put(\f, e[\f].copy)) };
		links.do { |e| m.links.add(e.copy) };
		inBindings.do { |e| m.inBindings.add(e.copy) };
		outBindings.do { |e| m.outBindings.add(e.copy) };
		m.numInlets = numInlets; m.numOutlets = numOutlets;
		nlLinks.do { |l|
			var len, e, slope;
			if(l[\nlPow] == 1) { keep.add(l) } {
				len = m.currentLength(l[\m1], l[\m2]);
				e = len - l[\nlL0];
				slope = if(this.prNLInGate(l, e)) {
					if(e == 0) { if(l[\nlPow] > 1) { 0 } { nil } } { l[\nlK] * l[\nlPow] * (e.abs ** (l[\nlPow] - 1)) }
				} { 0 };
				if(slope.notNil and: { slope.isNaN.not } and: { slope != inf }) {
					// rest length the current length: the force's slope about the current state
					m.addLink(l[\m1], l[\m2], slope, l[\nlD], len)
				}
			}
		};
		m.nlLinks.addAll(keep.collect(_.copy));
		^m
	}

	// Sets integrator, substeps and precision from a plan (modal plans: play the model
	// with MSSModal instead; an Error). Returns the model. The settings are in the model's
	// Buffer: load it (or update it) after.
	applyPlan { |plan|
		if(plan[\modal] == true) {
			Error("MSSModel.applyPlan: the plan is modal synthesis: play the model with MSSModes / MSSModal (or plan with modal: false)").throw
		};
		this.integrator = plan[\integrator]; this.substeps = plan[\substeps]; this.precision = plan[\precision];
	}
}

+ MSSRegular {
	// The plan for a regular structure (MSSString, MSSMembrane): its UGen runs pmpd's step
	// in float, so the choice is loops (the tuner retunes for the step rate: the fundamental
	// stays exact, the overtones and the stability change). Its modes from the closed forms
	// of the axes' operators (mss_regular.hpp; bending as lambda + beta lambda^2, exact for
	// hinged ends), mu and eta per mode as the Tuner sets them (Tuner::coeffs: the link
	// share of the loss, the stiffness clamp); the reference per mode is the continuous-time
	// structure whose fundamental has exactly freq and t60, with hfLoss's split of the loss.
	*prPlan { |sizes, sizeNames, freq, t60, accuracy, hfLoss, inharm, border|
		var req = MSSPlan.prRequest(accuracy), sr = accuracy[\sampleRate] ? 48000, dims = sizes.size;
		var codes, axes, len, beta, lists, lams, lam1, quad1, h, grid, info, modesAt, plan;
		sizes.do { |n, i| this.prCheckCount(n, sizeNames[i]) };
		if(freq.isNumber.not or: { t60.notNil and: { t60.isNumber.not } }) {
			Error("%.plan: freq and t60 must be numbers".format(this.name)).throw
		};
		codes = this.prBorders(border, dims);
		axes = dims.collect { |k| (n: sizes[k], lo: codes[2 * k], hi: codes[2 * k + 1]) };
		len = axes.collect { |a| if(a[\lo] == 2) { a[\n] / 2 } { this.prSpan(a) } }.maxItem;
		beta = if(inharm.notNil and: { inharm > 0 }) { min(inharm * (len / pi).squared, 1e6) } { 0 };
		// per mode: [lambda (stiffness per unit K_s), lambdaA (nearest-neighbour operator)]
		lists = axes.collect { |a| a[\n].collect { |m| this.prEigenA(a, m) } };
		lams = if(dims == 1) { lists[0].collect { |la| [la + (beta * la.squared), la] } } {
			lists[0].collect { |lx| lists[1].collect { |ly|
				[lx + (beta * lx.squared) + ly + (beta * ly.squared), lx + ly] } }.flatten(1)
		};
		lams = lams.select { |l| l[0] > 1e-12 }.sort { |a, b| a[0] <= b[0] };
		lam1 = lams[0][0]; quad1 = lams[0][1];
		h = (hfLoss ? 0.5).clip(0, 1);
		// the modes at loops: mu, eta as the Tuner sets them, ref the continuous ideal
		modesAt = { |loops|
			var rate = sr * loops, w = (2pi * freq / rate).min(pi), delta = 0, r, mu1, ks, muTopPerKs, muTopMax;
			var share = h, excess, most, sigma = 0, muC, etaC;
			if(t60.notNil and: { t60 < 1e30 }) {
				delta = (-6 * log(10) / (max(t60, 1e-3) * rate)).exp.neg + 1;
				sigma = log(1000) / (max(t60, 1e-3) * rate);
			};
			r = (1 - delta).sqrt;
			mu1 = (1 - r).squared + (4 * r * sin(w / 2).squared);
			ks = mu1 / lam1;
			muTopPerKs = dims * (4 + (16 * beta)); muTopMax = 3.99 - (2 * delta);
			if(ks * muTopPerKs > muTopMax) { ks = muTopMax / muTopPerKs };
			excess = (4 * dims / quad1) - 1;
			if(h > 0 and: { delta > 0 } and: { excess > 0 }) {
				most = (muTopMax - (ks * muTopPerKs)) / (2 * delta * excess);
				share = min(h, most.max(0));
			};
			muC = w.squared + sigma.squared; etaC = 2 * sigma;
			lams.collect { |l|
				var ref = MSSPlan.continuousMode(muC * l[0] / lam1, etaC * ((h * l[1] / quad1) + 1 - h));
				(mu: ks * l[0], eta: delta * ((share * l[1] / quad1) + 1 - share), ref: ref, hz: ref[\omega] * rate / 2pi)
			}
		};
		grid = MSSPlan.substepGrid.select { |n| n <= (req[\maxSubsteps] ? 64) };
		// loops are candidates of their own (the modes change with them): cheapest first
		plan = nil;
		block { |break|
			grid.do { |loops|
				var p = MSSPlan.search(modesAt.(loops), req, (stepRate: sr * loops, loops: loops, schemes: [\pmpd],
					substeps: [1], bits: [32], modal: false,
					cost: { MSSCostModel.regular[0] + (loops * MSSCostModel.regular[1] * sizes.product) }));
				p[\loops] = loops; p[\substeps] = loops;
				if(plan.isNil or: { p[\met] }) { plan = p };
				if(p[\met]) { break.value };
				// keep the closest so far when nothing meets
				if(p[\shortfall] < plan[\shortfall]) { plan = p };
			}
		};
		plan[\message] = plan[\message].replace("pmpd x1, 32-bit", "loops %".format(plan[\loops]));
		^plan
	}
}

+ MSSRegular {
	// *ar's accuracy: the plan's loops (posted when nothing meets accuracy); the plan is lastPlan.
	*prPlanLoops { |sizes, sizeNames, freq, t60, accuracy, hfLoss, inharm, border|
		var plan;
		freq = freq ? 220;
		if(freq.isNumber.not or: { t60.notNil and: { t60.isNumber.not } }) {
			Error("%: accuracy: needs freq and t60 as numbers (the plan is made when the SynthDef is built)".format(this.name)).throw
		};
		accuracy = accuracy.copy;
		accuracy[\sampleRate] = accuracy[\sampleRate] ?? { Server.default.sampleRate ? 48000 };
		plan = this.prPlan(sizes, sizeNames, freq, t60 ? 2, accuracy, hfLoss ? 0.5, inharm ? 0, border);
		MSSNetwork.lastPlan = plan;
		if(plan[\met].not) { "%: accuracy: %; it plays the closest".format(this.name, plan[\message]).warn };
		^plan[\loops]
	}
}

+ MSSString {
	// The cheapest loops for this string to meet accuracy (see MSSModel:plan; Events as
	// there); the other arguments as in *ar. Returns the plan (loops: the choice).
	*plan { |numMasses = 32, freq = 220, t60 = 2, accuracy, hfLoss = 0.5, inharm = 0, border = \fixed|
		^this.prPlan([numMasses], ["numMasses"], freq, t60, accuracy, hfLoss, inharm, border)
	}
}

+ MSSMembrane {
	*plan { |width = 16, height = 16, freq = 220, t60 = 2, accuracy, hfLoss = 0.5, inharm = 0, border = \fixed|
		^this.prPlan([width, height], ["width", "height"], freq, t60, accuracy, hfLoss, inharm, border)
	}
}
