// Live (realtime) server test of MSSDef: a synth playing a name follows 20 redefinitions,
// in place when the new model fits its memory and made again (same node ID, position and
// controls) when it does not, also when they come in a burst; the name never holds more
// than 2 Buffers on the server (counted with /b_query while the definitions load); a synth started before the first
// definition reached the server starts once it arrives; MSSDef.free, .all, .clear and
// MSSModel.free free their Buffers. Needs jackd (dummy driver).
(
var s = Server(\mssDefLive, NetAddr("127.0.0.1", ("MSS_LIVE_PORT".getenv ? "57300").asInteger));
var passed = 0, failed = 0;
var check = { |ok, what| if(ok) { passed = passed + 1 } { failed = failed + 1; ("FAIL: " ++ what).postln } };
s.options.ugenPluginsPath = ["MSS_BUILD_DIR".getenv +/+ "plugins", "/usr/lib/SuperCollider/plugins"];
s.options.loadDefs = false;
s.options.bindAddress = "127.0.0.1";
fork {
	var bus, x, y, read, countBuffers, model, baseline, most = 0, counting = true, outgrown = 0, osc;
	var pos, masses, order, grown = 0, fitted = 0;
	s.bootSync;
	Server.default = s;
	bus = Bus.control(s, 3);
	read = { |i = 0| var v; bus.getn(3, { |x| v = x }); s.sync; 0.05.wait; v[i] };
	// allocated Buffers on the server: /b_info of every Buffer number, frames > 0
	countBuffers = {
		var n = 0, got = 0, cond = Condition(false), osc;
		osc = OSCFunc({ |m| m.drop(1).clump(4).do { |b| if(b[1] > 0) { n = n + 1 } }; got = got + 1;
			if(got == 4) { cond.test = true; cond.signal } }, '/b_info', s.addr);
		// replies of 1024 Buffers in 4 messages, each under the OSC size limit
		4.do { |k| s.sendMsg(\b_query, *((k * 256) .. (k * 256 + 255))) };
		fork { 1.wait; cond.test = true; cond.signal };
		cond.wait;
		osc.free;
		n
	};
	// a model whose output is `pos` (a fixed mass read at outlet 0), with `masses` masses
	model = { |pos, masses = 1|
		var m = MSSModel(1);
		m.addMass(0, pos);
		(masses - 1).do { |i| m.addMass(1, 10 + i) };
		m.outPos(0, 0);
		m
	};
	baseline = countBuffers.();
	osc = OSCFunc({ outgrown = outgrown + 1 }, '/mss_outgrown', s.addr);

	MSSDef(\live, model.(0.05, 1));
	check.(MSSDef(\live).isKindOf(MSSDef) and: { MSSDef(\live).numMasses == 1 }, "MSSDef(\\name) returns it, its model's methods answer");
	x = { |gain = 1| Out.kr(bus, MSS1D.kr(MSSDef(\live)) * gain) }.play(s);
	// a second synth after it, reading the first one's output, so that its place matters
	y = { Out.kr(bus.index + 1, In.kr(bus.index) + 1) }.play(x, addAction: \addAfter);
	0.2.wait;
	x.set(\gain, 2);
	0.1.wait;
	check.((read.() - 0.1).abs < 1e-6, "the first definition plays (got %)".format(read.()));

	fork { while { counting } { most = max(most, countBuffers.() - baseline); 0.01.wait } };
	20.do { |i|
		var was = MSSDef(\live).buffer.bufnum;
		pos = (i + 2) / 40;
		masses = 1 + i.div(4); // grows every 4th definition: beyond the synth's memory
		MSSDef(\live, model.(pos, masses)); // in a Routine: waits until the server has it
		0.15.wait;
		check.((read.() - (2 * pos)).abs < 1e-6, "definition %: the synth plays it, with its gain (got %, defined %)".format(i, read.(), 2 * pos));
		check.((read.(1) - (2 * pos + 1)).abs < 1e-6, "definition %: still before the synth that reads it".format(i));
		check.(MSSDef(\live).buffer.bufnum == was, "definition %: the same Buffer".format(i));
	};
	// the same 20 as fast as code can evaluate them (no Routine: nothing waits): sent one
	// after the other, and the synth ends on the last
	SystemClock.sched(0, {
		20.do { |i| MSSDef(\live, model.(0.3 + (i / 100), 6 + i.div(4))) };
		nil
	});
	// (on a loaded machine the burst takes a while: wait for its end, up to 10 s)
	block { |break| 100.do { if((read.() - (2 * 0.49)).abs < 1e-6) { break.value }; 0.1.wait } };
	check.((read.() - (2 * 0.49)).abs < 1e-6, "a burst of 20 definitions: the synth plays the last (got %)".format(read.()));
	counting = false;
	0.1.wait;
	"most Buffers seen while redefining: %".format(most).postln;
	check.(most <= 2, "at most 2 Buffers while redefining (got %)".format(most));
	check.(countBuffers.() - baseline == 1, "one Buffer once the definitions are in");
	check.(outgrown >= 4, "the grown models were told by the server (/mss_outgrown % times)".format(outgrown));
	// the default group's children, in order: the re-made synth is still the first
	{
		var tree, cond = Condition(false);
		OSCFunc({ |m| tree = m; cond.test = true; cond.signal }, '/g_queryTree.reply', s.addr).oneShot;
		s.sendMsg(\g_queryTree, 1, 0);
		cond.wait;
		check.(tree[3] == 2 and: { [tree[4], tree[7]] == [x.nodeID, y.nodeID] },
			"the synth keeps its node ID and its place (got %)".format(tree));
	}.value;

	// a synth started before the first definition reaches the server (no Routine: no wait)
	{
		var z, value;
		SystemClock.sched(0, {
			MSSDef(\early, model.(0.3, 2));
			z = { Out.kr(bus.index + 2, MSS1D.kr(MSSDef(\early))) }.play(s);
			nil
		});
		0.5.wait;
		value = read.(2);
		check.((value - 0.3).abs < 1e-6, "a synth started before the definition arrived plays it (got %)".format(value));
		z.free;
	}.value;

	check.(MSSDef.all.keys.asArray.sort == [\early, \live], "MSSDef.all (got %)".format(MSSDef.all.keys));
	MSSDef(\early).free;
	s.sync;
	check.(MSSDef.all.keys.asArray == [\live] and: { countBuffers.() - baseline == 1 }, "MSSDef(\\name).free frees the name and its Buffer");
	x.free; y.free;
	MSSDef.clear;
	s.sync;
	check.(MSSDef.all.isEmpty and: { countBuffers.() == baseline }, "MSSDef.clear frees every Buffer");

	// a model without a name: load, free
	{
		var m = model.(0.1, 1);
		m.load(s);
		check.(countBuffers.() - baseline == 1, "load allocates a Buffer");
		m.free;
		s.sync;
		check.(countBuffers.() == baseline and: { m.buffer.isNil }, "MSSModel.free frees it");
	}.value;

	osc.free;
	s.quit;
	"% passed, % failed".format(passed, failed).postln;
	(if(failed == 0) { 0 } { 1 }).exit;
};
)
