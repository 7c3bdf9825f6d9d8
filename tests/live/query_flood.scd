// A query flood on a realtime server (issue 19, item 8): 40 packets of 100 massInfo each
// to a playing 64-mass MSS1D (6,400 replies per packet before replies were budgeted:
// scsynth dropped what its reply queue could not hold and lost the real-time memory each
// took; supernova crashed in SendNodeReply). Checks: the server answers /status all
// along and after; the answers that come are whole massInfo records, at most the budget
// per control period; the UGen says it dropped some (/mss_dropped); a single massInfo
// after the flood is answered whole; real-time memory is back to its start (the largest
// MSS1D the pool gives, probed as bench/soak.scd does).
// usage (tests/live/flood.sh, beside jackd's dummy driver): query_flood.scd scsynth|supernova
(
var program = (thisProcess.argv[0] ? "scsynth").asSymbol;
var port = ("MSS_LIVE_PORT".getenv ? "57300").asInteger;
var s = Server(\mssFlood, NetAddr("127.0.0.1", port));
var passed = 0, failed = 0;
var check = { |ok, what| if(ok) { passed = passed + 1 } { failed = failed + 1; ("FAIL: " ++ what).postln } };
if(program == \supernova) { Server.supernova } { Server.scsynth };
s.options.ugenPluginsPath = ["MSS_BUILD_DIR".getenv +/+ "plugins", "/usr/lib/SuperCollider/plugins"];
s.options.loadDefs = false;
s.options.bindAddress = "127.0.0.1";
s.options.memSize = 8192;
s.options.numInputBusChannels = 0;
s.options.numOutputBusChannels = 2;
fork {
	var m, probeModel, probeBus, probe, baseline, after, x, index, replies = 0, records = true, dropped = 0;
	var infoOsc, dropOsc, alive, single;
	// /status answered within 2 s
	alive = { var c = Condition.new, got = false;
		OSCFunc({ got = true; c.unhang }, '/status.reply', s.addr).oneShot;
		s.sendMsg(\status); fork { 2.wait; c.unhang }; c.hang;
		got
	};
	s.bootSync;
	probeBus = Bus.control(s, 1);
	probeModel = MSSModel(1); probeModel.addMass(1, 1); probeModel.outPos(0, 0);
	probeModel.load(s);
	// the largest MSS1D capacity the pool gives (bench/soak.scd: no /sync while a probe lives)
	probe = {
		var lo = 0, hi = 1 << 19;
		while { hi - lo > 1 } {
			var mid = (lo + hi) div: 2, v, got = Condition.new;
			SynthDef(\floodProbe, { Out.kr(probeBus, MSS1D.kr(probeModel, capacity: mid)) }).add;
			s.sync;
			s.sendMsg(\c_set, probeBus.index, 0);
			s.sendMsg(\s_new, \floodProbe, 4000, 1, 1);
			0.1.wait;
			OSCFunc({ |msg| v = msg[2]; got.unhang }, '/c_set', s.addr, argTemplate: [probeBus.index]).oneShot;
			s.sendMsg(\c_get, probeBus.index);
			fork { 1.wait; got.unhang }; got.hang;
			s.sendMsg(\n_free, 4000); s.sync;
			if(v == 1) { lo = mid } { hi = mid };
		};
		lo
	};
	baseline = probe.();
	("baseline: the pool gives an MSS1D of capacity % at most".format(baseline)).postln;

	m = MSSModel(1);
	m.addMass(0, 0); 62.do { m.addMass(1, 0) }; m.addMass(0, 0);
	63.do { |i| m.addLink(i, i + 1, 0.1, 0.001) };
	m.inForce(0, 10); m.outPos(0, 20);
	m.load(s);
	SynthDef(\floodNet, { Out.ar(0, MSS1D.ar(m, PinkNoise.ar(0.01)) * 0.1) }).add;
	s.sync;
	index = SynthDescLib.global[\floodNet].def.children.detectIndex { |u| u.isKindOf(MSSNetwork) };
	x = Synth(\floodNet, [], s);
	s.sync;
	// a massInfo record: index, group Id (0), mobile, M, D2, x, v, f (1D: 8 values)
	infoOsc = OSCFunc({ |msg| replies = replies + 1; if(msg.size != (3 + 8)) { records = false } }, '/mss_massInfo', s.addr);
	dropOsc = OSCFunc({ |msg| dropped = dropped + msg[3] }, '/mss_dropped', s.addr);
	40.do {
		s.sendBundle(nil, *({ [\u_cmd, x.nodeID, index, \massInfo] } ! 100));
		0.05.wait;
	};
	1.wait;
	("massInfo replies received: %, dropped (told): %".format(replies, dropped)).postln;
	if(alive.().not) { // (no /sync would be answered: stop here)
		("FAIL: % does not answer /status after the flood".format(program)).postln;
		"% passed, % failed".format(passed, failed + 1).postln;
		1.exit;
	};
	check.(records, "every reply is a whole massInfo record");
	check.(replies >= 64, "at least one whole answer per packet got through (got %)".format(replies));
	check.(replies <= (40 * 100 * 64 / 10), "the replies were budgeted (got %)".format(replies));
	check.(dropped > 0, "the UGen said it dropped replies (/mss_dropped: %)".format(dropped));
	2.wait; // drops are told at most once a second: let the last report pass
	replies = 0;
	s.sendMsg(\u_cmd, x.nodeID, index, \massInfo);
	0.5.wait;
	check.(replies == 64, "after the flood one massInfo is answered whole (got % replies)".format(replies));
	infoOsc.free; dropOsc.free;
	x.free;
	s.sync;
	after = probe.();
	("after: the pool gives an MSS1D of capacity % at most (baseline %)".format(after, baseline)).postln;
	check.(after >= (baseline - 64), "real-time memory back to its start (capacity % vs %)".format(after, baseline));
	check.(alive.(), "% alive at the end".format(program));
	s.quit;
	"% passed, % failed".format(passed, failed).postln;
	(if(failed == 0) { 0 } { 1 }).exit;
};
)
