// Live (realtime) server test: MSSModel.load, MSSController on a playing synth,
// reset and live creation, reload, the /mss_diverged reply, queries and their replies
// (/mss_testMass and its L, N, Number forms, /mss_closestMass, /mss_closestMassN,
// /mss_massInfo, /mss_broken; a massInfo reply as sent: [size, record...], so the
// record's values from msg[4] on). Needs jackd (dummy driver).
(
var s = Server(\mssLive, NetAddr("127.0.0.1", ("MSS_LIVE_PORT".getenv ? "57300").asInteger));
var passed = 0, failed = 0;
var check = { |ok, what| if(ok) { passed = passed + 1 } { failed = failed + 1; ("FAIL: " ++ what).postln } };
s.options.ugenPluginsPath = ["MSS_BUILD_DIR".getenv +/+ "plugins", "/usr/lib/SuperCollider/plugins"];
s.options.loadDefs = false;
s.options.bindAddress = "127.0.0.1";
fork {
	var m, x, c, bus, value, diverged = false, osc, m2, proxyRead;
	var read = { var v; bus.get { |x| v = x }; s.sync; 0.05.wait; v };
	s.bootSync;
	m = MSSModel.fromPmpd(1, [[\mass, 0, 0], [\mass, 1, 1], [\link, 0, 1, 0.1, 0], [\outPos, 0, 1, 1]]);
	m.load(s);
	check.(m.buffer.numFrames == m.asFloatArray.size, "load allocates the model's size");
	bus = Bus.control(s, 1);
	x = { Out.kr(bus, A2K.kr(MSS1D.ar(m, capacity: 4))) }.play(s);
	0.3.wait;
	value = read.();
	check.(value.abs <= 1.013 and: { value != 1 }, "the loaded oscillator plays (got %)".format(value));

	c = MSSController(x, m);
	c.send(\reset);
	c.send(\mass, 0, 0.7);
	c.send(\outPos, 0, 0, 1);
	0.2.wait;
	value = read.();
	check.((value - 0.7).abs < 1e-6, "reset, then live mass + outPos (got %)".format(value));
	check.(m.numMasses == 1, "the controller keeps the language's model in step");

	c.posX(0, -0.25); // a pmpd message name as a method
	0.2.wait;
	check.((read.() + 0.25).abs < 1e-6, "posX as a controller method");

	// divergence: K/M far above 4 with wide bounds overflows; the UGen mutes and replies
	osc = OSCFunc({ diverged = true }, '/mss_diverged', s.addr);
	c.send(\reset);
	c.send(\min, -1e38); c.send(\max, 1e38);
	c.send(\mass, 0, 0); c.send(\mass, 1, 1);
	c.send(\link, 0, 1, 50, 0);
	c.send(\outPos, 0, 1, 1);
	0.5.wait;
	value = read.();
	check.(diverged, "/mss_diverged reply");
	check.(value == 0, "diverged output muted (got %)".format(value));

	// reload reads the Buffer again: the original oscillator is back
	s.sendMsg(\u_cmd, x.nodeID, c.ugenIndex, \reload);
	0.3.wait;
	value = read.();
	check.(value.abs <= 1.013 and: { value != 0 }, "reload restores the model (got %)".format(value));

	// a NodeProxy (Ndef) plays a model; the controller follows its re-definitions
	Server.default = s;
	m2 = MSSModel.fromPmpd(1, [[\mass, 0, 0], [\mass, 1, 1], [\link, 0, 1, 0.1, 0], [\outPos, 0, 1, 1]]);
	m2.load(s);
	Ndef(\mssLive).fadeTime = 0;
	Ndef(\mssLive, { A2K.kr(MSS1D.ar(m2, capacity: 2)) });
	0.3.wait;
	proxyRead = { var v; Ndef(\mssLive).bus.get { |x| v = x }; s.sync; 0.05.wait; v };
	c = MSSController(Ndef(\mssLive), m2);
	c.send(\reset); c.send(\mass, 0, 0.3); c.send(\outPos, 0, 0, 1);
	0.2.wait;
	value = proxyRead.();
	check.((value - 0.3).abs < 1e-6, "a controller on an Ndef (got %)".format(value));
	Ndef(\mssLive, { A2K.kr(MSS1D.ar(m2, capacity: 2)) * 2 });
	0.3.wait;
	c.send(\reset); c.send(\mass, 0, 0.25); c.send(\outPos, 0, 0, 1);
	0.2.wait;
	value = proxyRead.();
	check.((value - 0.5).abs < 1e-6, "it follows the Ndef's re-definition (got %)".format(value));
	Ndef(\mssLive).clear;

	// pmpd's control forms live: the server makes the elements, the model takes the Id as a group
	c = MSSController(x, m);
	c.send(\reset);
	c.send(\mass, \fix, 0, 1, 0);
	c.send(\mass, 1, 0.5); // no Id
	c.send(\mass, \corde, 1, 2, 1); c.send(\mass, \corde, 1, 2, 2);
	0.2.wait; // the Ids are groups once the server has answered
	c.send(\link, \ressort, \corde, \fix, 0.1);
	c.send(\outPos, 0, 3, 1);
	0.3.wait;
	check.([m.numMasses, m.group(\fix), m.group(\corde), m.group(\ressort, \xLinks)] == [4, [0], [2, 3], [0, 1]],
		"live control forms: Ids as groups (got % % % %)".format(m.numMasses, m.group(\fix), m.group(\corde), m.group(\ressort, \xLinks)));
	c.send(\setXK, \ressort, 0); // the link Id: no force
	c.send(\setPos, \corde, 3); // the mass Id: at 3, at rest
	0.2.wait;
	value = read.();
	check.((value - 3).abs < 1e-6, "setXK and setPos on the live Ids: mass 3 rests at 3 (got %)".format(value));

	// MSSView polls the state Buffer a playing network writes: its positions are the
	// model's state, and they move (its PNGs are tested offscreen, in TestMSSView)
	{
		var r = MSSModel(2), y, view, first, got;
		6.do { |i| r.addMass(1, [cos(2pi * i / 6), sin(2pi * i / 6)]) };
		6.do { |i| r.addLink(i, (i + 1) % 6, 0.01, 0) };
		r.masses[0][\v] = [0.002, 0.001];
		r.viewReadout;
		r.load(s);
		r.allocState(s);
		s.sync;
		y = { MSS2D.kr(r, numOutputs: 1); Silent.ar }.play(s);
		view = MSSView(r);
		view.poll(fps: 20);
		0.5.wait;
		first = view.positions.deepCopy;
		r.stateBuffer.getn(0, r.numSlots, { |v| got = v });
		0.5.wait;
		check.(view.state.notNil and: { view.state.size == r.numSlots }, "MSSView polls the state Buffer");
		check.(first != r.masses.collect { |mm| mm[\x] }, "the polled positions are the live state, not the model's");
		check.(view.positions != first, "they move while it plays");
		// the ring drifts as a whole, but its sides keep their length (1)
		check.(got.notNil and: { (0 .. 5).every { |i|
			var a = [got[r.readoutSlots(\viewX)[i]], got[r.readoutSlots(\viewY)[i]]];
			var b = [got[r.readoutSlots(\viewX)[(i + 1) % 6]], got[r.readoutSlots(\viewY)[(i + 1) % 6]]];
			((a - b).squared.sum.sqrt - 1).abs < 0.3 } }, "the Buffer holds the ring's positions (got %)".format(got));
		view.stop;
		y.free;
	}.value;

	// queries answered by node replies, the Id condition filtered in the language, a link
	// that breaks (/mss_broken), and the same test counted on the server as an output
	{
		var q = MSSModel(1), y, qc, answers = (), broke = nil, brokenOsc, qbus = Bus.control(s, 1);
		q.addMass(0, 0);
		q.inGroup(\far) { q.addMass(1, 1); q.addMass(1, 2) };
		q.addMass(1, 0.2);
		q.addPowerLink(0, 3, 0.001, 0, l0: 0.2);
		q.linkLife(0, breakLength: 0.1); // its length 0.2 breaks it at the first step
		q.test(\right, \all, [[\pos, \ge, 0.5]]);
		q.count(\nRight, \right);
		q.load(s);
		brokenOsc = OSCFunc({ |msg| broke = msg[3] }, '/mss_broken', s.addr);
		y = { Out.kr(qbus, A2K.kr(q.readoutChannels(MSS1D.ar(q), \nRight))) }.play(s);
		0.3.wait;
		qc = MSSController(y, q);
		qc.query(\testMass, [5, \posXSup, 0.5, \mobile, 1], { |v| answers[\test] = v });
		qc.query(\testMass, [6, \Id, \far, \posXSup, 1.5], { |v| answers[\id] = v });
		qc.query(\testMass, [7, \nbLinkEqual, 1], { |v| answers[\nb] = v });
		qc.query(\closestMass, [1.9], { |v| answers[\closest] = v });
		// pmpd's other forms: flags, one element, the count (the Id ones filtered here)
		qc.query(\testMassL, [8, \posXSup, 0.5], { |v| answers[\flags] = v });
		qc.query(\testMassL, [9, \Id, \far, \posXSup, 1.5], { |v| answers[\idFlags] = v });
		qc.query(\testMassNumber, [10, \Id, \far, \mobile, 1], { |v| answers[\idNumber] = v });
		qc.query(\testMassNumber, [11, \posXSup, 0.5], { |v| answers[\number] = v });
		qc.query(\testMassN, [12, 3, \posXInf, 0.5], { |v| answers[\one] = v });
		qc.query(\closestMassN, [2, 1.875], { |v| answers[\closestN] = v });
		qc.query(\massInfo, [1], { |v| answers[\info] = v });
		qc.query(\linkInfo, [0], { |v| answers[\link] = v });
		answers[\infos] = List.new;
		qc.query(\massInfo, nil, { |v| answers[\infos].add(v) });
		0.5.wait;
		check.(answers[\flags] == [8, 0, 1, 1, 0], "testMassL reply (got %)".format(answers[\flags]));
		check.(answers[\idFlags] == [9, 0, 0, 1, 0], "testMassL with Id (got %)".format(answers[\idFlags]));
		check.(answers[\idNumber] == [10, 2], "testMassNumber with Id (got %)".format(answers[\idNumber]));
		check.(answers[\number] == [11, 2], "testMassNumber reply (got %)".format(answers[\number]));
		check.(answers[\one] == [12, 3, 1], "testMassN reply (got %)".format(answers[\one]));
		// nearest first; 1D d = x - pos, signed: 1.875 - 2, 1.875 - 1
		check.(answers[\closestN] == [2, -0.125, 1, 0.875], "closestMassN reply (got %)".format(answers[\closestN]));
		check.(answers[\info] == [1, [\far], 1, 1, 0, 1, 0, 0], "massInfo 1 reply (got %)".format(answers[\info]));
		check.(answers[\infos].asArray.collect { |v| [v[0], v[1]] } == [[0, []], [1, [\far]], [2, [\far]], [3, []]],
			"massInfo: one reply per mass, in order, with its groups (got %)".format(answers[\infos]));
		// the broken link: inactive, between masses 0 and 3, K 0.001, L0 0.2
		check.(answers[\link].notNil and: { answers[\link].keep(6) == [\power, 0, [], 0, 0, 3] }
			and: { (answers[\link][6] - 0.001).abs < 1e-9 } and: { (answers[\link][9] - 0.2).abs < 1e-6 }, "linkInfo 0 reply (got %)".format(answers[\link]));
		check.(answers[\test] == [5, 2, 1, 2], "testMass reply (got %)".format(answers[\test]));
		check.(answers[\id] == [6, 1, 2], "the Id condition keeps the group's masses (got %)".format(answers[\id]));
		check.(answers[\nb] == [7, 2, 0, 3], "nbLinkEqual counts the xlink (got %)".format(answers[\nb]));
		check.(answers[\closest].notNil and: { answers[\closest][0] == 2 }, "closestMass reply (got %)".format(answers[\closest]));
		check.(broke == 0, "/mss_broken reply for xlink 0 (got %)".format(broke));
		qbus.get { |v| answers[\count] = v }; s.sync; 0.05.wait;
		check.(answers[\count] == 2, "the test counted on the server, as an output (got %)".format(answers[\count]));
		brokenOsc.free;
		y.free;
	}.value;

	// The server's word (issue 15): the model changes only from the UGen's done replies; a
	// refused command changes nothing, is posted, and leaves the language's counts equal to
	// the UGen's; a Score controller applying the server's rule makes the same model.
	{
		var d = MSSModel(1).string(8), y, dc, refused = List.new, rosc, info, ugenMasses, funcs;
		var countFuncs = { AbstractResponderFunc.allFuncProxies.values.sum(_.size) };
		var commands, live, scored, sc, z, makeModel;
		d.load(s); s.sync;
		y = { MSS1D.ar(d, [DC.ar(0)]); Silent.ar }.play(s);
		0.3.wait;
		dc = MSSController(y, d);
		rosc = OSCFunc({ |msg| refused.add(MSSProtocol.commandAt(msg[3].asInteger)) }, '/mss_refused', s.addr);
		dc.send(\mass, 1, 0);
		dc.send(\link, 0, 1, 0.1, 0);
		dc.send(\setK, 8, 0.1); // link 8 exists
		dc.send(\setK, 9, 0.1); // link 9 does not: the UGen has as many links as the model
		0.3.wait;
		check.([d.numMasses, d.numLinks] == [10, 9], "refused mass and link leave the model unchanged (got % masses, % links)".format(d.numMasses, d.numLinks));
		check.(refused.asArray == [\mass, \link, \setK], "the UGen refused mass, link and setK 9 (got %)".format(refused));
		OSCFunc({ |msg| ugenMasses = msg[5] }, '/mss_massInfo', s.addr).oneShot;
		s.sendMsg(\u_cmd, y.nodeID, dc.ugenIndex, \massInfo, 0);
		0.2.wait;
		check.(ugenMasses == d.numMasses, "the language's masses are the UGen's (% and %)".format(d.numMasses, ugenMasses));
		// a refused query frees its responders
		funcs = countFuncs.();
		dc.query(\massInfo, [99], { info = \answered });
		0.3.wait;
		check.(countFuncs.() == funcs and: { info.isNil }, "a refused query leaves no responder (% before, % after)".format(funcs, countFuncs.()));
		y.free;
		// a group command of any size: 2000 masses, in as many bundles as it needs
		{
			var big = MSSModel(1), yb, bc, x1999;
			big.inGroup(\row) { 2000.do { |i| big.addMass(1, 0) } };
			big.load(s); s.sync;
			yb = { MSS1D.ar(big.buffer.bufnum, numOutputs: 1); Silent.ar }.play(s);
			0.3.wait;
			bc = MSSController(yb, big);
			bc.send(\posX, \row, 0.25);
			0.3.wait;
			OSCFunc({ |msg| x1999 = msg[9] }, '/mss_massInfo', s.addr).oneShot;
			s.sendMsg(\u_cmd, yb.nodeID, bc.ugenIndex, \massInfo, 1999);
			0.2.wait;
			check.(x1999 == 0.25 and: { refused.includes(\posX).not }, "posX on a group of 2000 masses reaches the last (got %)".format(x1999));
			yb.free; bc.free; big.buffer.free;
		}.value;

		// live and Score give the same model: creation with the server's values (a pmpd
		// link's rest length), refusals by capacity and index
		makeModel = { MSSModel.fromPmpd(2, [[\mass, 0, 0, 0], [\mass, 1, 1, 0], [\mass, 1, 0.3, 0.4], [\link, 0, 1, 0.1, 0.01, 1]]) };
		commands = [[\mass, 1, 0.6, 0.1, 0.01], [\mass, 1, -0.5, 0.5], [\mass, 1, 2, 2], [\link, 1, 3, 0.05, 0.001, 0.2],
			[\link, 2, 4, 0.05, 0.001], [\link, 0, 4, 0.1, 0], [\link, 0, 9, 0.1, 0], [\NLlink, 0, 1],
			[\pmpdLink, 2, 3, 0.02, 0.001], [\hinge, 0, 2, 3, 0.01], [\outPosY, 0, 4, 1], [\setLCurrent, 0, 0.5]];
		live = makeModel.(); live.load(s); s.sync;
		z = { MSS2D.ar(live, capacity: (masses: 5, links: 3, outBindings: 1)); Silent.ar }.play(s);
		0.3.wait;
		sc = MSSController(z, live);
		commands.do { |c| sc.send(*c) };
		0.4.wait;
		scored = makeModel.();
		scored.buffer = 0;
		SynthDef(\mssLiveRule, { MSS2D.ar(scored, capacity: (masses: 5, links: 3, outBindings: 1)); Out.ar(0, Silent.ar) });
		sc = MSSController(1000, scored, defName: \mssLiveRule);
		commands.do { |c| sc.scoreEvent(0, *c) };
		check.([live.numMasses, live.numLinks, live.numNLLinks, live.numXLinks, live.outBindings.size] == [5, 3, 0, 2, 1],
			"live: what the UGen had room for (got %)".format([live.numMasses, live.numLinks, live.numNLLinks, live.numXLinks, live.outBindings.size]));
		check.(live.asFloatArray.size == scored.asFloatArray.size
			and: { (live.asFloatArray - scored.asFloatArray).abs.maxItem < 1e-6 },
			"the Score's rule makes the live model (%\n%)".format(live.asFloatArray, scored.asFloatArray));
		check.((live.xLinks[0][\xL0] - (0.3 - 0.6).hypot(0.4 - 0.1)).abs < 1e-6, "the pmpd link's rest length, measured by the server (got %)".format(live.xLinks[0][\xL0]));
		z.free; rosc.free; sc.free;
	}.value;

	// MSSModes on a live server: the header is read once the BufGen ran (inside a Routine
	// the call waits for it; the action is called too). A chain of 3 mobile masses, driven
	// and heard at the first: none on a node, 3 modes; refused by a cap of 2: none.
	{
		var c = MSSModel(1), md, small, acted;
		c.addMass(0, 0); 3.do { c.addMass(1, 0) }; c.addMass(0, 0);
		4.do { |i| c.addLink(i, i + 1, 0.1, 0.001) };
		c.inForce(0, 1); c.outPos(0, 1);
		c.load(s);
		md = MSSModes(c, s, action: { |m| acted = m.numModes });
		check.(md.numModes == 3 and: { md.totalModes == 3 }, "MSSModes live: 3 of 3 modes (got % of %)".format(md.numModes, md.totalModes));
		check.(acted == 3, "MSSModes live: its action saw the modes (got %)".format(acted));
		small = MSSModes(c, s, maxDofs: 2);
		check.(small.numModes == 0, "MSSModes live: refused beyond maxDofs, no modes (got %)".format(small.numModes));
		[md, small].do(_.free);
	}.value;

	// load in few messages: a model beyond one b_setn (8000 floats) arrives whole, and
	// one beyond MSSModel.fileLoadFloats as a temporary file (b_allocRead), deleted after
	{
		var big = MSSModel(1).string(2000), saved = MSSModel.fileLoadFloats, data = big.asFloatArray, read;
		// (inside a Routine loadToFloatArray may call its action before returning: a Condition's test, not hang)
		var readBack = { |b| var v, c = Condition(false); b.loadToFloatArray(action: { |a| v = a; c.test = true; c.signal }); c.wait; v };
		big.outPos(0, 1); data = big.asFloatArray;
		big.load(s);
		read = readBack.(big.buffer);
		check.(data.size > 8000 and: { read == data }, "a model of % floats loads in % messages, whole".format(data.size, (data.size / 8000).roundUp + 1));
		big.buffer.free;
		MSSModel.fileLoadFloats = 1000;
		protect { big.load(s) } { MSSModel.fileLoadFloats = saved };
		read = readBack.(big.buffer);
		check.(read == data, "and through a temporary file (b_allocRead)");
		check.((PathName.tmp +/+ "mss-model-*").pathMatch.isEmpty, "the temporary file is deleted");
		big.buffer.free;
	}.value;

	// pmpd's delMass / delLink live (issue 17): the server deletes; its done replies (record
	// recordRemoved) make the model apply the same rule; a bound mass is refused. The model
	// steps on a trigger (pmpd's clock).
	{
		var ids = [\a, \a, \b, \b, \c], y, pc, pbus = Bus.control(s, 1), got, count;
		var p = MSSModel.fromPmpd(1, (0 .. 4).collect { |i| [\mass, ids[i], 0, 1, i] }
			++ (0 .. 3).collect { |i| [\link, \l, i, i + 1, 0.1] });
		p.stepOrder = \control;
		p.outPos(0, 4);
		p.load(s); s.sync;
		y = { Out.kr(pbus, MSS1D.kr(p, trig: Impulse.kr(20))) }.play(s);
		0.3.wait;
		pc = MSSController(y, p);
		pc.send(\delMass, \b); // delMass 3, then delMass 2
		pc.send(\delLink, 0);
		0.3.wait;
		got = [p.numMasses, p.outBindings[0][\mass], p.xLinks.size, p.group(\c), p.masses.collect { |e| e[\x][0] }];
		check.(got == [3, 2, 0, [2], [0.0, 1.0, 4.0]], "live delMass Id and delLink: the model follows the server (got %)".format(got));
		OSCFunc({ |msg| count = msg[5] }, '/mss_massInfo', s.addr).oneShot;
		s.sendMsg(\u_cmd, y.nodeID, pc.ugenIndex, \massInfo, 0);
		0.2.wait;
		check.(count == 3, "the UGen has 3 masses too (got %)".format(count));
		pc.send(\delMass, 2); // bound to the output: refused
		pc.send(\setPosX, 2, 5);
		0.3.wait;
		pbus.get { |v| got = v }; s.sync; 0.05.wait;
		check.(p.numMasses == 3 and: { got == 5 }, "a bound mass stays; the output follows its mass down (got %)".format(got));
		y.free; pc.free; pbus.free; p.buffer.free;
	}.value;

	osc.free;
	x.free;
	s.quit;
	"% passed, % failed".format(passed, failed).postln;
	(if(failed == 0) { 0 } { 1 }).exit;
};
)
