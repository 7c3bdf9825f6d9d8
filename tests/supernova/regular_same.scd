// MSSString and MSSMembrane on supernova: the same samples as on scsynth, and as the
// equivalent MSS1D model on supernova itself (plugins/engine/mss_string.hpp gives the model).
// The excitation comes from UGens: supernova 3.13 in NRT does not feed an input file.
// Prints "PASS"/"FAIL" lines and exits with 0 only if everything passed.
(
fork({
	var n = 23, k = 0.12, d = 0.0007, k2 = -0.003, dg = 0.00002, ex = 0.28125, pk = 0.40625;
	var m = TestMSSString.stringModel(n, \fixed, \open, k, d, k2, dg), failures = 0;
	var func, renders = (), check;
	TestMSSString.around(ex, n, \fixed, \open, n, n + 1).do { |mw| m.inForce(0, mw[0], mw[1]) };
	TestMSSString.around(pk, n, \fixed, \open, n, n + 1).do { |mw| m.outPos(0, mw[0], mw[1]) };
	func = {
		var exc = (Decay2.ar(Impulse.ar(3), 0.0005, 0.003) * 0.1) + (SinOsc.ar(97) * 0.001);
		[
			MSSString.ar(n, excite: exc, excitePos: ex, pickupPos: pk, border: [\fixed, \open],
				k: k, d: d, k2: k2, dg: dg),
			MSS1D.ar(m, [exc]),
			// Hz mode, a moving pickup, a looped string, a position exciter
			MSSString.ar(40, 180, 1.2, Impulse.ar(2) * 0.05, SinOsc.ar(0.7).range(0.1, 0.9),
				[LFTri.ar(1.3).range(0, 1), 0.3], border: \looped).sum,
			MSSString.ar(16, 300, 0.8, SinOsc.ar(5) * 0.01, 0.5, 0.25, exciteType: \pos),
			MSSMembrane.ar(12, 9, 150, 1.5, exc, [0.3, 0.4], [[0.6, 0.7], [0.2, 0.5]]).sum
		]
	};
	[\scsynth, \supernova].do { |server|
		var cond = Condition.new, path = PathName.tmp +/+ "mss-regular-%-%.wav".format(server, 1000000.rand);
		var ok = false;
		"MSS_SERVER".setenv(server.asString); // MSSRender.serverProgram
		MSSRender.nrt(path, func, m, 1.0, nil, 5, action: { |success| ok = success; cond.unhang });
		cond.hang;
		if(ok) { renders[server] = MSSTestUtil.read(path); File.delete(path) };
		"MSS_SERVER".unsetenv;
	};
	check = { |ok, what| "% %".format(if(ok) { "PASS" } { failures = failures + 1; "FAIL" }, what).postln };
	check.(renders[\scsynth].notNil and: { renders[\supernova].notNil }, "both servers rendered");
	if(failures == 0) {
		var sc = renders[\scsynth], sn = renders[\supernova];
		var names = ["MSSString (per-step K, D, K2, Dg)", "MSS1D", "MSSString (Hz, looped, moving pickup)",
			"MSSString (position exciter)", "MSSMembrane (Hz)"];
		sn.do { |ch, i| check.(ch.abs.maxItem > 1e-4, "% sounds on supernova (peak %)".format(names[i], ch.abs.maxItem)) };
		// the synth's 1 s (the servers differ in the block after it: freed on one, not yet on the other)
		sn.do { |ch, i|
			var len = 48000, a = ch.keep(len), b = sc[i].keep(len);
			check.(ch.size >= len and: { sc[i].size >= len } and: { a == b },
				"% renders the same samples on supernova as on scsynth (% samples, max difference %)"
				.format(names[i], len, (a - b).abs.maxItem))
		};
		check.(sn[0] == sn[1], "MSSString = its MSS1D model, sample for sample, on supernova");
	};
	"% failed".format(failures).postln;
	(if(failures == 0) { 0 } { 1 }).exit;
}, AppClock);
)
