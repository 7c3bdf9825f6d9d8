// Stability at the extremes, 1e5 masses (issue 18, item 4; bench/REPORT_stability.md): a
// fixed-end string (chain) of 100,000 masses M 1 (MSSModel.string: 100,002 masses with the
// two fixed ends, 100,001 links), every mass displaced at random by up to 1e-3 (so that
// every mode, the top one too, is excited), heard at mass 50,000, K 0.5, 0.9 and 1000
// (top mode mu = 4 K / M sin^2(N pi / (2 (N + 1))): 2.0, 3.6 and 4000 per step), rendered
// offline by MSS1D for 0.01 s (480 samples) with every integrator in float and double.
// Per cell: the build-time bound's verdict (MSSModel.stabilityBound: exact for a uniform
// chain, 4 K / M; the Lanczos estimate, MSSModel.stability, is timed once), the plan for
// (cents: 50) (closed forms of the string), the render (bounded, muted by the server,
// held at the bounds), every sample finite, and the time the render took.
//   MSS_SCLANG_INCLUDE=tests/sclang/ignore/classes scripts/sclang-run bench/stability_grid_big.scd
fork {
	var n = 100000, ks = [0.5, 0.9, 1000], schemes = [\pmpd, \verlet, \forestRuth, \implicit], bits = [32, 64];
	var agree = 0, total = 0, nonFinite = 0, t;
	"| K | 4K/M | plan for (cents: 50) | pmpd f/d | verlet f/d | forestRuth f/d | implicit f/d | render s (8 models) |".postln;
	"|---|---|---|---|---|---|---|---|".postln;
	ks.do { |k|
		var make = { |s, b|
			var m = MSSModel(1);
			thisThread.randSeed = 1234;
			m.string(n, 1, k, 0);
			m.masses.do { |e| if(e[\m] > 0) { e[\x][0] = e[\x][0] + 1e-3.rand2 } };
			m.outPos(0, n div: 2, 1);
			m.integrator = s; m.precision = b;
			m
		};
		var models = List.new, keys = List.new, plan, x, cells = IdentityDictionary.new, secs, build;
		build = { schemes.do { |s| bits.do { |b| models.add(make.(s, b)); keys.add([s, b]) } } }.bench(false);
		plan = try { models[0].plan((cents: 50)) } { |e| (message: e.errorString, met: false) };
		secs = { x = MSSTestUtil.render({ models.collect { |m| MSS1D.ar(m) } }, models.asArray, 0.01, numChannels: models.size) }.bench(false);
		models.do { |m, i|
			var y = x[i], late = y.copyRange(y.size - 100, y.size - 1).abs.maxItem;
			var finite = y.every { |v| v.isNaN.not and: { v.abs < inf } };
			var stable = m.stabilityBound[\stable];
			var outcome = case { late == 0 } { \muted } { late >= 1e5 } { \atBounds } { \bounded };
			total = total + 1;
			if(finite.not) { nonFinite = nonFinite + 1 };
			if(stable == (outcome == \bounded)) { agree = agree + 1 };
			cells[keys[i][0]] = (cells[keys[i][0]] ? []).add("%/%".format(if(stable) { "S" } { "U" },
				switch(outcome, \bounded, "b", \muted, "m", \atBounds, "B")) ++ if(finite) { "" } { "!NaN" });
		};
		"| % | % | % | % | % | % | % | % (build %) |".format(k, (4 * k).round(0.01),
			if(plan[\met] == true) { if(plan[\modal] == true) { "modal, % modes".format(plan[\numModes]) } {
				"% x% %-bit".format(plan[\integrator], plan[\substeps], plan[\precision]) } } { "none meets" },
			cells[\pmpd].join(" "), cells[\verlet].join(" "), cells[\forestRuth].join(" "), cells[\implicit].join(" "),
			secs.round(0.1), build.round(0.1)).postln;
	};
	"".postln;
	"% renders of 100,000 masses; non-finite on the bus: %; the verdict agrees with the render: %".format(total, nonFinite, agree).postln;
	// the Lanczos estimate once, timed (K 0.9, pmpd)
	t = { var m = MSSModel(1); m.string(n, 1, 0.9, 0); m }.value;
	"MSSModel.stability at 100,000 masses: % s (%)".format({ x = t.stability }.bench(false).round(0.1), x[\message]).postln;
	"MSSModel.stabilityBound at 100,000 masses: % s".format({ t.stabilityBound }.bench(false).round(0.01)).postln;
	0.exit;
};
