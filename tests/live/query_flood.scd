// A query flood on a realtime server (issue 19, item 8): 40 packets of 100 massInfo each
// to a playing 64-mass MSS1D (6,400 replies per packet before replies were budgeted:
// scsynth dropped what its reply queue could not hold and lost the real-time memory each
// took; supernova crashed in SendNodeReply). Checks: the server answers /status all
// along and after; the answers that come are whole massInfo records, at most the budget
// per control period; the UGen says it dropped some (/mss_dropped); a single massInfo
// after the flood is answered whole; real-time memory is back to its start (the largest
// MSS1D the pool gives, probed as bench/soak.scd does).
// Then a creation flood through MSSController: 600 "mass" commands timed for one control
// period, to a synth with room for 1,000 masses. The UGen runs only the commands whose
// done replies fit its reply queue; the rest it does not run, and says how many
// (/mss_dropped). Checks: done replies + commands not applied = 600, the controller's model
// has exactly the masses the done replies made, and a mass made afterwards gets the index
// the model expects (language and server agree).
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
	var m, probeModel, probeBus, probe, baseline, after, x, index, replies = 0, packets = 0, records = true, dropped = 0;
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
	// a massInfo record: index, group Id (0), mobile, M, D2, x, v, f (1D: 8 values); the
	// UGen packs them: [8, record, record ...] per reply (counted here: records)
	infoOsc = OSCFunc({ |msg|
		if(msg[3] != 8 or: { (msg.size - 4) % 8 != 0 }) { records = false };
		replies = replies + ((msg.size - 4) div: 8);
		packets = packets + 1
	}, '/mss_massInfo', s.addr);
	// what the UGen dropped: replies (an answer while another goes out: a query the UGen
	// refuses as busy instead is not run) and posts (its refusals' posts beyond the budget)
	dropOsc = OSCFunc({ |msg| dropped = dropped + msg[3] + msg[4] }, '/mss_dropped', s.addr);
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
	check.(replies >= 64, "at least one whole answer per packet got through (got % records)".format(replies));
	// per packet of 100 queries: a burst of 32 replies (whole answers of 3 replies: 10),
	// one more answer in the next periods, the others refused as busy
	check.(packets <= (40 * (32 + 3)), "the replies were budgeted (got % replies, % records)".format(packets, replies));
	check.(dropped > 0, "the UGen said it dropped replies (/mss_dropped: %)".format(dropped));
	2.wait; // drops are told at most once a second: let the last report pass
	replies = 0;
	s.sendMsg(\u_cmd, x.nodeID, index, \massInfo);
	0.5.wait;
	check.(replies == 64, "after the flood one massInfo is answered whole (got % records)".format(replies));
	infoOsc.free; dropOsc.free;
	x.free;
	s.sync;

	{ var m2 = MSSModel(1), y, ctl, done = 0, notApplied = 0, lastIndex, doneOsc, notOsc, before, msgs;
		m2.addMass(0, 0); m2.addMass(1, 0.5); m2.addLink(0, 1, 0.1, 0.001); m2.outPos(0, 1);
		m2.load(s);
		SynthDef(\floodMake, { Out.ar(0, MSS1D.ar(m2, capacity: 1000) * 0.1) }).add;
		s.sync;
		y = Synth(\floodMake, [], s);
		s.sync;
		ctl = MSSController(y, m2);
		doneOsc = OSCFunc({ |msg| if(msg[1] == y.nodeID) { done = done + 1; lastIndex = msg[5] } }, '/mss_done', s.addr);
		notOsc = OSCFunc({ |msg| if(msg[1] == y.nodeID) { notApplied = notApplied + msg[5] } }, '/mss_dropped', s.addr);
		ctl.send(\mass, 1, 0.25); // (the controller listens from its first send)
		0.5.wait;
		check.(done == 1 and: { m2.numMasses == 3 }, "one mass made and followed (done %, masses %)".format(done, m2.numMasses));
		done = 0;
		msgs = ctl.msgs(\mass, 1, 0.5);
		4.do { s.listSendBundle(0.2, msgs[0] ! 150) }; // the same control period
		2.5.wait;
		("creation flood: % done replies, % commands not applied".format(done, notApplied)).postln;
		check.(notApplied > 0, "the UGen said it did not apply some commands (%)".format(notApplied));
		check.(done + notApplied == 600, "every command answered or counted (% + %)".format(done, notApplied));
		check.(m2.numMasses == (3 + done), "the model has the masses the server made (% vs %)".format(m2.numMasses, 3 + done));
		before = m2.numMasses;
		ctl.send(\mass, 1, 0.75);
		0.5.wait;
		check.(lastIndex == before and: { m2.numMasses == (before + 1) },
			"a mass made after the flood has the index the model expects (% vs %)".format(lastIndex, before));
		doneOsc.free; notOsc.free; ctl.free;
		y.free;
		s.sync;
	}.value;
	after = probe.();
	("after: the pool gives an MSS1D of capacity % at most (baseline %)".format(after, baseline)).postln;
	check.(after >= (baseline - 64), "real-time memory back to its start (capacity % vs %)".format(after, baseline));
	check.(alive.(), "% alive at the end".format(program));
	s.quit;
	"% passed, % failed".format(passed, failed).postln;
	(if(failed == 0) { 0 } { 1 }).exit;
};
)
