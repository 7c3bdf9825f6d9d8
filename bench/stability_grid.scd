// Stability at the extremes, by grid (issue 18, item 4): an oscillator (a mass M at x = 1
// linked to a fixed mass at 0 by a link of rest length 0, or an NLlink of power pow) for
// masses 1e-9 .. 1e9, K 1e-3 .. 1e6 and pow 1 .. 5, every integrator in float and double,
// rendered offline by MSS1D (0.05 s). For each cell: the stability estimate's verdict
// (MSSModel.stability), the planner's choice for (cents: 50), what the render does
// (bounded, muted by the server, held at the 1e6 bounds) and whether every sample on the
// bus was finite. Writes a Markdown table to stdout (bench/REPORT_stability.md holds one).
//   MSS_SCLANG_INCLUDE=tests/sclang/ignore/classes scripts/sclang-run bench/stability_grid.scd
// (MSSTestUtil.stabilityGrid; the smoke version: TestMSSIntegrators:test_stability_grid_smoke)
fork {
	var masses = [1e-9, 1e-6, 1e-3, 1, 1e3, 1e6, 1e9], ks = [1e-3, 1, 1e3, 1e6], pows = [1, 2, 3, 5];
	var rows = MSSTestUtil.stabilityGrid(masses, ks, pows, nil, nil), cells = Dictionary.new, nonFinite = 0;
	var agree = 0, stableButNot = 0, unstableButBounded = 0;
	"| M | K | pow | K/M | plan for (cents: 50) | pmpd f/d | verlet f/d | forestRuth f/d | implicit f/d |".postln;
	"|---|---|---|---|---|---|---|---|---|".postln;
	rows.do { |r|
		var key = [r[\mass], r[\k], r[\pow]];
		cells[key] = (cells[key] ? []).add(r);
		if(r[\finite].not) { nonFinite = nonFinite + 1 };
		if(r[\stable] == (r[\outcome] == \bounded)) { agree = agree + 1 };
		if(r[\stable] and: { r[\outcome] != \bounded }) { stableButNot = stableButNot + 1 };
		if(r[\stable].not and: { r[\outcome] == \bounded }) { unstableButBounded = unstableButBounded + 1 };
	};
	masses.do { |m| ks.do { |k| pows.do { |p|
		var rs = cells[[m, k, p]], plan = rs[0][\plan], cell;
		cell = { |s| rs.select { |r| r[\integrator] == s }.collect { |r|
			"%%%".format(if(r[\stable]) { "S" } { "U" }, "/", switch(r[\outcome], \bounded, "b", \muted, "m", \atBounds, "B"))
				++ if(r[\finite]) { "" } { "!NaN" } }.join(" ") };
		"| % | % | % | % | % | % | % | % | % |".format(m, k, p, (k / m).asStringPrec(3),
			if(plan[\met] == true) { if(plan[\modal] == true) { "modal, % modes".format(plan[\numModes]) } {
				"% x% %-bit".format(plan[\integrator], plan[\substeps], plan[\precision]) } } { "none meets" },
			cell.(\pmpd), cell.(\verlet), cell.(\forestRuth), cell.(\implicit)).postln;
	} } };
	"".postln;
	"% renders; non-finite on the bus: %; the estimate agrees with the render (stable = bounded): %; estimated stable but not bounded: %; estimated unstable but bounded: %"
		.format(rows.size, nonFinite, agree, stableButNot, unstableButBounded).postln;
	0.exit;
};
