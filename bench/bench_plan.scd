// The planner's choices for bench/bench_plan.py: for each scene and request, the plan
// (modal synthesis left out: the brute force runs the integrators) and the prediction of
// every grid point, as JSON lines on stdout ("PLAN {...}"). Scenes as
// bench/mss_accuracy_driver.cpp builds them: string32 (K 0.25, fixed ends), membrane
// (12 x 12 1D masses, K 0.475, fixed border), nonlinear (string32 + cubic NLlinks K 2
// between every other pair, pre-stressed as the driver's nlprestressed: each NLlink's rest
// length -0.2, the links 0-1 .. 29-30 with the compensating rest length 2 * 0.2^3 / 0.25;
// every mass at its rest, 0: the plan is for the linearisation there, the NLlinks of
// slope 3 * 2 * 0.2^2 = 0.24).
//   scripts/sclang-run bench/bench_plan.scd
(
var scenes = (
	string32: { var m = MSSModel(1); m.string(32, 1, 0.25, 0); m },
	membrane: { var m = MSSModel(1); m.membrane(12, 12, 1, 0.475, 0); m },
	nonlinear: {
		var m = MSSModel(1), lam = 2 * 0.2.cubed / 0.25;
		// the driver's order: mobile 0..31, fixed 32 (left) and 33 (right)
		32.do { m.addMass(1, 0) }; m.addMass(0, 0); m.addMass(0, 0);
		m.addLink(32, 0, 0.25, 0, 0);
		31.do { |i| m.addLink(i, i + 1, 0.25, 0, if(i < 30) { lam } { 0 }) };
		m.addLink(31, 33, 0.25, 0, 0);
		(0, 2 .. 28).do { |i| m.addNLLink(i, i + 2, 2, 0, 3, -0.2) };
		m
	}
);
var requests = [[\loose, (cents: 50)], [\medium, (cents: 5)], [\strict, (cents: 0.5)]];
var grid = #[1, 2, 3, 4, 6, 8, 12, 16];
var json = { |e|
	"{" ++ e.keys.asArray.sort.collect { |k|
		var v = e[k];
		"\"%\": %".format(k, case { v.isKindOf(Symbol) or: { v.isString } } { "\"" ++ v ++ "\"" }
			{ v.isNil } { "null" } { v == inf } { "1e300" } { v.isKindOf(Boolean) } { v.asString } { v.asFloat.asStringPrec(8) })
	}.join(", ") ++ "}"
};
// the library's plot of each scene's predicted front with its three plans (MSSPlan.plotFront):
// bench/out/plan/front_library_<scene>.png (argv[0]: another folder)
var dir = thisProcess.argv[0] ?? { "MSS_SOURCE_DIR".getenv +/+ "bench/out/plan" };
File.mkdir(dir);
[\string32, \membrane, \nonlinear].do { |name|
	var m = scenes[name].value, plans = List.new;
	requests.do { |r|
		var req = r[1].copy.put(\modal, false).put(\maxSubsteps, 16).put(\front, true), p = m.plan(req);
		plans.add(p);
		("PLAN " ++ json.((scene: name, request: r[0], cents: r[1][\cents], met: p[\met], integrator: p[\integrator],
			substeps: p[\substeps], precision: p[\precision], predictedCents: p[\predicted][\cents],
			predictedNs: p[\cost], linear: p[\linear]))).postln;
	};
	MSSPlan.plotFront(plans.asArray, dir +/+ "front_library_%.png".format(name), 640, 420,
		requests.collect { |r| "% (% cents)".format(r[0], r[1][\cents]) }, "%: predicted front, 1..16 sub-steps".format(name));
	// every grid point's prediction (for the plot and the table)
	MSSPlan.schemes.do { |s| grid.do { |n| [32, 64].do { |b|
		var p = m.plan((cents: 1e-30, modal: false, integrators: [s], maxSubsteps: n, precision: b));
		var c = p[\candidates].detect { |c| c[\substeps] == n };
		("GRID " ++ json.((scene: name, integrator: s, substeps: n, precision: b, predictedCents: c[\predicted][\cents],
			stable: c[\predicted][\stable], predictedNs: c[\cost]))).postln;
	} } };
};
0.exit;
)
