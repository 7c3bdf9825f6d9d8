// Live (realtime) server test of pmpd's control outputs through MSSController (issue 17):
// a list (massPosXL), with an Id, a vector list, a list larger than one reply (put back
// together), one-element records with pmpd's Id, statistics, counts, get, and the table
// outputs written into a Buffer (with an Id; a Buffer too small: unchanged); answers of
// 7,000 and 10,000 masses: lists, testMassL / testLinkL / testMass (split, put together),
// testMassT, massInfo's and massPos's records (packed, paced: every one arrives, in
// order). Expected values from the positions set here. Needs jackd (dummy driver).
(
var s = Server(\mssLiveOutputs, NetAddr("127.0.0.1", ("MSS_LIVE_PORT".getenv ? "57300").asInteger));
var passed = 0, failed = 0;
var check = { |ok, what| if(ok) { passed = passed + 1 } { failed = failed + 1; ("FAIL: " ++ what).postln } };
// Waits (at most 5 s) until the controller's UGen has taken its model of k masses: on a
// loaded machine a large model's first block may come later than a fixed wait.
var ready = { |sc, k|
	var n, tries = 0;
	while { n != k and: { tries < 50 } } { sc.query(\massNumber, [], { |v| n = v }); 0.1.wait; tries = tries + 1 };
	if(n != k) { ("outputs: the model of % masses was not taken in 5 s (massNumber %)".format(k, n)).postln };
};
var near = { |a, b| a.notNil and: { b.notNil } and: { a.size == b.size } and: { (a - b).abs.every(_ < 1e-5) } };
s.options.ugenPluginsPath = ["MSS_BUILD_DIR".getenv +/+ "plugins", "/usr/lib/SuperCollider/plugins"];
s.options.loadDefs = false;
s.options.bindAddress = "127.0.0.1";
fork {
	var m, x, c, got = (), buf, small, big, bx, bc, tb, n = 600;
	s.bootSync;
	// 2D, fixed masses (they stay where they are): a at (1, 2), a at (3, -1), b at (5, 5)
	m = MSSModel(2);
	m.stepOrder = \control;
	m.pmpd(\mass, \a, 0, 1, 1, 2);
	m.pmpd(\mass, \a, 0, 1, 3, -1);
	m.pmpd(\mass, \b, 0, 1, 5, 5);
	m.pmpd(\link, \l, 0, 1, 0, 0);
	m.pmpd(\link, \r, 2, 0, 0, 0);
	m.load(s);
	s.sync;
	x = { MSS2D.kr(m); Silent.ar }.play(s);
	0.3.wait;
	c = MSSController(x, m);
	c.query(\massPosXL, nil, { |v| got[\xl] = v });
	c.query(\massPosXL, [\b], { |v| got[\xlb] = v }); // the same selector at once: it waits its turn
	c.query(\massesPosMean, [\b], { |v| got[\meanb] = v });
	c.query(\massPosYL, [\a], { |v| got[\yl] = v });
	c.query(\massPosL, [2], { |v| got[\one] = v });
	c.query(\linkLengthL, nil, { |v| got[\len] = v });
	got[\rec] = List.new;
	c.query(\massPos, [\a], { |v| got[\rec].add(v) });
	c.query(\linkLength, [1], { |v| got[\ll] = v });
	c.query(\massesPosMean, nil, { |v| got[\mean] = v });
	c.query(\massNumber, [\a], { |v| got[\num] = v });
	c.query(\massDistance, [0, 2], { |v| got[\dist] = v });
	c.get(\massesPosName, [1], { |v, sel| got[\get] = [sel] ++ v });
	c.query(\massPosNormL, [\l], { |v| got[\empty] = v });
	got[\pairs] = List.new;
	c.query(\massDistance, [\a, \a], { |v| got[\pairs].add(v) });
	0.5.wait;
	check.(got[\xl] == [1, 3, 5], "massPosXL (got %)".format(got[\xl]));
	check.(got[\yl] == [2, -1], "massPosYL with an Id (got %)".format(got[\yl]));
	check.(got[\xlb] == [5], "a second massPosXL asked at once gets its own answer (got %)".format(got[\xlb]));
	check.(near.(got[\meanb], [5, 5, 50.sqrt]), "massesPosMean b asked beside massesPosMean (got %)".format(got[\meanb]));
	check.(got[\one] == [5, 5], "massPosL of one mass (got %)".format(got[\one]));
	// x2 - x1 per link: (3 - 1, -1 - 2), (1 - 5, 2 - 5)
	check.(got[\len] == [2, -3, -4, -3], "linkLengthL (got %)".format(got[\len]));
	check.(got[\rec].asArray == [[\a, 0, 1, 2], [\a, 1, 3, -1]], "massPos with an Id: one answer per mass (got %)".format(got[\rec]));
	check.(got[\ll].notNil and: { got[\ll][0] == \r } and: { near.(got[\ll].drop(1), [1, 4, 3, 5]) }, "linkLength 1: pmpd's x1 - x2 and norm (got %)".format(got[\ll]));
	check.(near.(got[\mean], [3, 2, (5.sqrt + 10.sqrt + 50.sqrt) / 3]), "massesPosMean (got %)".format(got[\mean]));
	check.(got[\num] == 2, "massNumber with an Id (got %)".format(got[\num]));
	check.(got[\dist] == [0, 2, -4, -3, 5], "massDistance (got %)".format(got[\dist]));
	check.(got[\get] == [\massesPosNameNo, \a, 3, -1], "get massesPosName 1 (got %)".format(got[\get]));
	check.(got[\empty].isNil or: { got[\empty] == [] }, "an Id without masses (got %)".format(got[\empty]));
	check.(got[\pairs].size == 1 and: { near.(got[\pairs][0], [0, 1, -2, 3, 13.sqrt]) }, "massDistance a a: each pair once (got %)".format(got[\pairs]));

	// tables: written at the end of the step
	buf = Buffer.alloc(s, 8); small = Buffer.alloc(s, 2);
	s.sync;
	buf.setn(0, -7 ! 8); small.setn(0, [-7, -7]);
	s.sync;
	c.send(\massesPosT, buf, \a);
	c.send(\linkEndXT, small); // 2 links, 4 values: too small
	0.2.wait;
	buf.getn(0, 8, { |v| got[\table] = v }); small.getn(0, 2, { |v| got[\small] = v });
	s.sync; 0.1.wait;
	check.(got[\table] == [1, 2, 3, -1, -7, -7, -7, -7], "massesPosT with an Id (got %)".format(got[\table]));
	check.(got[\small] == [-7, -7], "a Buffer too small is left as it was (got %)".format(got[\small]));
	x.free;

	// a list larger than one reply: 600 masses' positions (1200 values, 5 replies)
	big = MSSModel(2);
	big.stepOrder = \control;
	n.do { |i| big.pmpd(\mass, \g, 0, 1, i, i.neg / 2) };
	big.load(s);
	s.sync;
	bx = { MSS2D.kr(big); Silent.ar }.play(s);
	0.3.wait;
	bc = MSSController(bx, big);
	bc.query(\massPosL, nil, { |v| got[\big] = v });
	0.5.wait;
	check.(got[\big] == (0 .. n - 1).collect { |i| [i, i.neg / 2] }.flatten, "a list of % values put together (got % values)".format(2 * n, got[\big] !? (_.size)));
	bx.free;

	// answers far larger than one period's replies (the UGen's reply storage follows the
	// model's capacity; the rest goes in the next periods): 10,000 fixed masses in 1D at
	// x_i = i / 4 - 1000 (exact in float), massPosXL through get; in 3D 7,000 masses at
	// (i / 4, -i / 8, i / 16 - 3): massPosL is 21,000 values (83 replies of 254)
	[[1, 10000], [3, 7000]].do { |dn|
		var d = dn[0], k = dn[1], want, mm, sx, sc, wait = 0;
		var pos = { |i| [i / 4 - if(d == 1) { 1000 } { 0 }, i.neg / 8, i / 16 - 3].keep(d) };
		mm = MSSModel(d);
		mm.stepOrder = \control;
		k.do { |i| mm.pmpd(\mass, \h, 0, 1, *pos.(i)) };
		mm.load(s);
		s.sync;
		sx = { [MSS1D, MSS2D, MSS3D][d - 1].kr(mm); Silent.ar }.play(s);
		sc = MSSController(sx, mm);
		ready.(sc, k);
		got[\long] = nil;
		// (one long answer at a time: a query answered while another still goes out is dropped)
		if(d == 1) {
			want = k.collect { |i| pos.(i)[0] };
			sc.get(\massPosXL, nil, { |v| got[\long] = v });
		} {
			want = k.collect(pos).flatten;
			sc.get(\massPosL, nil, { |v| got[\long] = v });
		};
		while { got[\long].isNil and: { wait < 40 } } { 0.1.wait; wait = wait + 1 };
		check.(got[\long] == want, "%D: an answer of % values, in order and exact (got % values%)".format(d, want.size,
			got[\long] !? (_.size), got[\long] !? { |g| ", first difference at %".format(g.detectIndex { |v, i| v != want[i] }) } ? ""));

		// testMassL: one flag per mass, pmpd's [tag, 0/1 ...] (split into replies of 253
		// flags, put together): posXSup t passes from mass 4 (t + 1000) on in 1D (x_i = i / 4
		// - 1000), from 4 t in 3D; and testMass's indices, [tag, count, indices...]
		{
			var t = if(d == 1) { -250 } { 1000 }, from = if(d == 1) { 3000 } { 4000 }, flags, indices;
			got[\flags] = nil; got[\indices] = nil; wait = 0;
			sc.get(\testMassL, [3, \posXSup, t], { |v| got[\flags] = v });
			sc.query(\testMass, [4, \posXSup, t], { |v| got[\indices] = v }); // (asked at once: busy, asked again)
			while { (got[\flags].isNil or: { got[\indices].isNil }) and: { wait < 40 } } { 0.1.wait; wait = wait + 1 };
			flags = [3] ++ k.collect { |i| if(i >= from) { 1 } { 0 } };
			indices = [4, k - from] ++ (from .. k - 1);
			check.(got[\flags] == flags, "%D: testMassL of % masses: % flags, pmpd's (got % values%)".format(d, k, k,
				got[\flags] !? (_.size), got[\flags] !? { |g| ", first difference at %".format(g.detectIndex { |v, i| v != flags[i] }) } ? ""));
			check.(got[\indices] == indices, "%D: testMass of % masses: % indices (got % values)".format(d, k, k - from,
				got[\indices] !? (_.size)));
			// the table form: testMassT into a Buffer of k frames, written at the end of the step
			got[\table] = nil;
			tb = Buffer.alloc(s, k); s.sync;
			sc.send(\testMassT, tb, \posXSup, t);
			0.2.wait;
			tb.loadToFloatArray(action: { |a| got[\table] = a.as(Array) }); // (through a file: 10,000 values)
			wait = 0;
			while { got[\table].isNil and: { wait < 40 } } { 0.1.wait; wait = wait + 1 };
			check.(got[\table] == flags.drop(1), "%D: testMassT of % masses (got % values%)".format(d, k, got[\table] !? (_.size),
				got[\table] !? { |g| ", first difference at %: %".format(g.detectIndex { |v, i| v != flags[i + 1] } ? -1, g.copyRange(0, 3)) } ? ""));
			tb.free;
		}.value;

		// massInfo of every mass: k records (packed several to a reply, paced), every one
		// arrives, in order, with its mass's position; massPos likewise (pmpd's [Id, i, x..])
		{
			var infos = List.new, poss = List.new, okInfo = true, okPos = true;
			wait = 0;
			sc.query(\massInfo, nil, { |v|
				if(v[0] != infos.size or: { v.copyRange(5, 4 + d) != pos.(infos.size) } or: { v[1] != [\h] }) { okInfo = false };
				infos.add(v[0])
			});
			while { infos.size < k and: { wait < 100 } } { 0.1.wait; wait = wait + 1 };
			check.(infos.size == k and: { okInfo }, "%D: massInfo of % masses: every record, in order, right (got %%)".format(d, k,
				infos.size, if(okInfo) { "" } { ", some out of order or wrong" }));
			wait = 0;
			sc.query(\massPos, nil, { |v|
				if(v[0] != \h or: { v[1] != poss.size } or: { v.drop(2) != pos.(poss.size) }) { okPos = false };
				poss.add(v[1])
			});
			while { poss.size < k and: { wait < 100 } } { 0.1.wait; wait = wait + 1 };
			check.(poss.size == k and: { okPos }, "%D: massPos of % masses: every record, in order, right (got %%)".format(d, k,
				poss.size, if(okPos) { "" } { ", some out of order or wrong" }));
		}.value;
		sx.free;
	};

	// testLinkL of 10,000 xlinks (a chain of fixed masses, and one more from mass 0 to the
	// last): connectedTo 0 passes xlinks 0 and 9,999 only
	{
		var k = 10000, mm = MSSModel(1), sx, sc, flags, wait = 0;
		mm.stepOrder = \control;
		k.do { |i| mm.pmpd(\mass, \h, 0, 1, i) };
		(k - 1).do { |i| mm.pmpd(\link, \c, i, i + 1, 0, 0) };
		mm.pmpd(\link, \c, 0, k - 1, 0, 0);
		mm.load(s);
		s.sync;
		sx = { MSS1D.kr(mm); Silent.ar }.play(s);
		sc = MSSController(sx, mm);
		ready.(sc, k);
		got[\links] = nil;
		sc.get(\testLinkL, [6, \connectedTo, 0], { |v| got[\links] = v });
		while { got[\links].isNil and: { wait < 40 } } { 0.1.wait; wait = wait + 1 };
		flags = [6] ++ k.collect { |i| if(i == 0 or: { i == (k - 1) }) { 1 } { 0 } };
		check.(got[\links] == flags, "testLinkL of % xlinks (got % values%)".format(k, got[\links] !? (_.size),
			got[\links] !? { |g| ", first difference at %".format(g.detectIndex { |v, i| v != flags[i] }) } ? ""));
		sx.free;
	}.value;
	("% passed, % failed".format(passed, failed)).postln;
	s.quit;
	0.exit;
};
)
