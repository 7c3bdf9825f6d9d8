// Realtime soak (bench/soak.sh starts jackd with the dummy driver and this script):
// a realtime scsynth plays MSS1D/2D/3D, MSSString, MSSMembrane, MSSScan with
// MSSShapeWriter, MSSModal (modes from the mssModes BufGen), an MSS1D model with xlinks (a
// table link reading a Buffer table, a link that breaks) and a readout into a state Buffer,
// and an MSS1D model on the implicit scheme (factor from the mssImplicit BufGen) for
// DURATION seconds while synths are added and freed, bursts of unit commands (valid and
// invalid, `integrator` switches included) arrive, parameters are modulated (n_set and
// signals), and models are reloaded (b_setn then `reload`; the implicit factor, the modes
// and the force table remade or rewritten while they play). Checks: the server never stops answering, nothing non-finite reaches
// the output, real-time memory is back to its baseline once every synth is freed (the
// largest block the pool can give, probed with MSS1D capacities), and the CPU load stays
// within the budget measured first with the maximum set of synths playing still.
// usage (scripts/sclang-run): soak.scd DURATION RESULT_FILE     port: MSS_SOAK_PORT
(
var duration = (thisProcess.argv[0] ? "600").asFloat;
var resultPath = thisProcess.argv[1];
var port = ("MSS_SOAK_PORT".getenv ? "57400").asInteger;
var s = Server(\mssSoak, NetAddr("127.0.0.1", port));
var maxSynths = 24;
var failures = List.new, check = { |ok, what| if(ok.not) { failures.add(what); ("FAIL: " ++ what).postln } };
var results = IdentityDictionary.new;
s.options.ugenPluginsPath = ["MSS_BUILD_DIR".getenv +/+ "plugins", "/usr/lib/SuperCollider/plugins"];
s.options.loadDefs = false;
s.options.bindAddress = "127.0.0.1";
s.options.memSize = 16384;
s.options.numOutputBusChannels = 2;
s.options.numInputBusChannels = 0;
s.options.maxNodes = 1024;

fork {
	var m1, m2, m3, mX, mModal, mImp, ring, modes, table, shapeBuf, probeModel, defs, index, families, live = List.new, monitor, monBus, probeBus;
	var probe, baseline, after, cpu = List.new, peaks = List.new, stats, nextId = 5000;
	var slack, t0, budget, lastReload = 0, lastBurst = 0, lastStat = 0, counts = (added: 0, freed: 0, commands: 0, reloads: 0, nsets: 0);
	var median = { |xs| var a = xs.copy.sort; if(a.isEmpty) { 0 } { a[a.size div: 2] } };
	var newSynth = { |fam|
		var id = nextId = nextId + 1;
		s.sendMsg(\s_new, fam, id, 1, 1, \freq, rrand(80, 400), \stiff, rrand(0.05, 0.2));
		live.add([id, fam]);
		counts[\added] = counts[\added] + 1;
	};
	var freeSynth = { |i| var e = live.removeAt(i); s.sendMsg(\n_free, e[0]); counts[\freed] = counts[\freed] + 1 };
	// /status.reply: unused, UGens, synths, groups, SynthDefs, average CPU %, peak CPU %, ...
	var statusCPU = { var c = Condition.new, got;
		OSCFunc({ |msg| got = msg; c.unhang }, '/status.reply', s.addr).oneShot;
		s.sendMsg(\status); fork { 2.wait; c.unhang }; c.hang;
		got // nil: the server did not answer within 2 s
	};

	s.bootSync;
	// models: a plucked string with a stiffness parameter, a 2D and a 3D network
	m1 = MSSModel(1);
	m1.param(\stiff, 0.1);
	m1.addMass(0, 0); 12.do { |i| m1.addMass(1, 0) }; m1.addMass(0, 0);
	13.do { |i| m1.addLink(i, i + 1, \stiff, 0.001) };
	m1.inForce(0, 4); m1.outPos(0, 7);
	m2 = MSSModel(2);
	m2.addMass(0, [0, 0]); 6.do { |i| m2.addMass(1, [i + 1, 0.1 * i]) };
	6.do { |i| m2.addLink(i, i + 1, 0.05, 0.002, 1) };
	m2.inForce(0, 3, 1, 1); m2.outPos(0, 5, 1, 1);
	m3 = MSSModel(3);
	m3.addMass(0, [0, 0, 0]); 4.do { |i| m3.addMass(1, [i + 1, 0, 0.1]) };
	4.do { |i| m3.addLink(i, i + 1, 0.05, 0.002, 1) };
	m3.inForce(0, 2, 1, 2); m3.outPos(0, 4, 1, 2);
	// xlinks: a table link reading a Buffer table (rewritten while it plays), a power link
	// that breaks when stretched beyond 0.6; a readout of every speed into a state Buffer
	table = Buffer.loadCollection(s, [0, 0.1, 0.3, 0.6, 1.0]);
	mX = MSSModel(1);
	mX.addMass(0, 0); 6.do { |i| mX.addMass(1, 0.05 * i) }; mX.addMass(0, 0.3);
	mX.addTabLink(0, 1, mX.addTable(table), 1, nil, 1, 0.05, 0.001, 0);
	5.do { |i| mX.addLink(i + 1, i + 2, 0.05, 0.001) };
	mX.linkLife(mX.addPowerLink(6, 7, 0.05, 0.001, 1.5, 0.3), breakLength: 0.6);
	mX.inForce(0, 3); mX.outPos(0, 4);
	mX.readout(\speed, \vel, \all, out: false);
	// modal synthesis of a damped linear chain; the implicit scheme on a chain 2.5 times
	// stiffer than pmpd's step allows (K = 2.5 > 1: explicit steps diverge, muted)
	mModal = MSSModel(1);
	mModal.addMass(0, 0); 8.do { mModal.addMass(1, 0) }; mModal.addMass(0, 0);
	9.do { |i| mModal.addLink(i, i + 1, 0.08, 0.0005) };
	mModal.inForce(0, 2); mModal.outPos(0, 5);
	mImp = MSSModel(1);
	mImp.integrator = \implicit;
	mImp.addMass(0, 0); 10.do { mImp.addMass(1, 0) }; mImp.addMass(0, 0);
	11.do { |i| mImp.addLink(i, i + 1, 2.5, 0.01) };
	mImp.inForce(0, 3); mImp.outPos(0, 6);
	// a ring for MSSScan and MSSShapeWriter
	ring = MSSModel(1);
	16.do { |i| ring.addMass(1, 0.1 * cos(2pi * i / 16)) };
	16.do { |i| ring.addLink(i, (i + 1) % 16, 0.05, 0.001) };
	probeModel = MSSModel(1); probeModel.addMass(1, 1); probeModel.outPos(0, 0);
	[m1, m2, m3, mX, mModal, mImp, ring, probeModel].do { |m| m.load(s) };
	mX.allocState(s);
	modes = MSSModes(mModal, s);
	// 8 mobile masses, 8 modes; neither the input (mass 2) nor the pickup (mass 5) is on a node
	check.(modes.numModes == 8, "MSSModes made % modes of the chain's 8".format(modes.numModes));
	shapeBuf = Buffer.alloc(s, 16, 1);
	s.sync;
	monBus = Bus.control(s, 2); probeBus = Bus.control(s, 1);

	defs = [
		SynthDef(\soak1, { |stiff = 0.1| Out.ar(0, 0.1 * MSS1D.ar(m1, [PinkNoise.ar(0.002)],
			params: [stiff * LFNoise1.kr(3).range(0.5, 1.5)], capacity: 4) ! 2) }),
		SynthDef(\soak2, { Out.ar(0, 0.1 * MSS2D.ar(m2, [Dust.ar(20) * 0.1], capacity: 4) ! 2) }),
		SynthDef(\soak3, { Out.ar(0, 0.1 * MSS3D.ar(m3, [Dust.ar(20) * 0.1], loops: 2) ! 2) }),
		SynthDef(\soakString, { |freq = 220| Out.ar(0, 0.05 * MSSString.ar(48, freq * LFNoise1.kr(1).exprange(0.9, 1.1), 1.5,
			Impulse.ar(3) * 0.3, LFNoise1.kr(0.5).range(0.1, 0.9), [0.3, 0.7], inharm: LFNoise1.kr(0.3).range(0, 0.001)) ) }),
		SynthDef(\soakMembrane, { |freq = 120| Out.ar(0, 0.05 * MSSMembrane.ar(10, 8, freq, 1, Impulse.ar(2) * 0.3,
			[LFNoise1.kr(0.4).range(0.2, 0.8), 0.4], [[0.7, 0.6], [0.3, 0.2]], stateBuf: LocalBuf(80, 2))) }),
		SynthDef(\soakX, { Out.ar(0, 0.1 * MSS1D.ar(mX, [Dust.ar(10) * 0.2], capacity: 4) ! 2) }),
		SynthDef(\soakImplicit, { Out.ar(0, 0.1 * MSS1D.ar(mImp, [PinkNoise.ar(0.01)]) ! 2) }),
		SynthDef(\soakModal, { Out.ar(0, 0.1 * MSSModal.ar(modes, [Dust.ar(10) * 0.05]) ! 2) }),
		SynthDef(\soakScan, { |freq = 220| var trig = Impulse.kr(LFNoise1.kr(0.5).range(1, 4));
			MSSShapeWriter.kr(ring, shapeBuf, 50, trig: trig);
			Out.ar(0, 0.05 * (MSSScan.ar(ring, freq, 100, trig: trig, exciteAmp: 0.2)
				+ BufRd.ar(1, shapeBuf, Phasor.ar(0, 16 * freq / SampleRate.ir, 0, 16))) ! 2) })
	];
	defs.do(_.add);
	families = defs.collect(_.name);
	// the network UGen's index in each network def, for /u_cmd
	index = IdentityDictionary.new;
	defs.do { |d| d.children.detectIndex { |u| u.isKindOf(MSSNetwork) } !? { |k| index[d.name.asSymbol] = k } };
	SynthDef(\soakMonitor, { var x = In.ar(0, 2).sum; Out.kr(monBus, [Peak.kr(x.abs, Impulse.kr(1)), CheckBadValues.ar(x, 0, 0) > 0]) }).add;
	s.sync;

	// the largest block the real-time pool gives now: the largest MSS1D capacity that loads.
	// No /sync while a probe synth lives: with the pool nearly full, scsynth cannot allocate
	// the command and never answers it. /c_get needs no pool memory; a reply lost in 1 s
	// counts as a failed probe.
	probe = {
		var lo = 0, hi = 1 << 19;
		while { hi - lo > 1 } {
			var mid = (lo + hi) div: 2, v, got = Condition.new;
			SynthDef(\soakProbe, { Out.kr(probeBus, MSS1D.kr(probeModel, capacity: mid)) }).add;
			s.sync;
			s.sendMsg(\c_set, probeBus.index, 0);
			s.sendMsg(\s_new, \soakProbe, 4000, 1, 1);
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

	// CPU budget: the maximum set of synths, playing still, for 10 s (5 s in short runs)
	s.sendMsg(\s_new, \soakMonitor, 3000, 1, 1);
	maxSynths.do { |i| newSynth.(families.wrapAt(i)) };
	3.wait;
	(if(duration < 60) { 5 } { 10 }).do { var st = statusCPU.(); if(st.notNil) { cpu.add(st[6]) }; 1.wait };
	budget = median.(cpu);
	("budget: median avg CPU % % with % synths playing still".format(budget.round(0.01), "%", maxSynths)).postln;
	cpu = List.new;
	// leave half of them playing; the soak adds and frees the rest
	(maxSynths div: 2).do { freeSynth.(0) };

	t0 = Main.elapsedTime;
	while { Main.elapsedTime - t0 < duration } {
		var now = Main.elapsedTime - t0;
		// synths added and freed
		if(0.5.coin and: { live.size < maxSynths }) { newSynth.(families.choose) };
		if(0.45.coin and: { live.size > 2 }) { freeSynth.(live.size.rand) };
		// parameter modulation by n_set
		live.do { |e| if(0.2.coin) { s.sendMsg(\n_set, e[0], \freq, exprand(60, 500), \stiff, rrand(0.02, 0.3)); counts[\nsets] = counts[\nsets] + 1 } };
		// a burst of unit commands every 0.5 s: valid, out of range, non-finite, resets
		if(now - lastBurst > 0.5) {
			lastBurst = now;
			live.select { |e| index[e[1]].notNil }.do { |e|
				var k = index[e[1]];
				10.do {
					var cmd = [
						[\setK, 6.rand, rrand(0.01, 0.2)], [\setD, 6.rand, rrand(0, 0.01)], [\setM, 7.rand, rrand(0.5, 2)],
						[\force, 1 + 5.rand, rrand(-0.1, 0.1)], [\setK, 999, 0.1], [\pos, -1, 0], [\setL, 0, inf],
						[\reset], [\mass, 1, 0], [\link, 0, 1, 0.1, 0.001], [\outPos, 0, 1, 1],
						[\integrator, 4.rand, 1 + 2.rand], [\integrator, 7, 1] // 3: implicit (refused without a factor)
					].choose;
					s.sendMsg(\u_cmd, e[0], k, *cmd);
					counts[\commands] = counts[\commands] + 1;
				};
				if(0.3.coin) { s.sendMsg(\u_cmd, e[0], k, \reload) };
			};
		};
		// model reloads: new data into the string's Buffer, then `reload` in every soak1 synth
		if(now - lastReload > 2) {
			lastReload = now;
			13.do { |i| m1.set(\link, i, \d, rrand(0.0001, 0.003)) };
			s.sendMsg(\b_setn, m1.buffer.bufnum, 0, m1.asFloatArray.size, *m1.asFloatArray.asArray);
			live.select { |e| e[1] == \soak1 }.do { |e| s.sendMsg(\u_cmd, e[0], index[\soak1], \reload) };
			// the implicit factor and the modes remade, the force table rewritten, all while they play
			s.sendMsg(\b_gen, mImp.buffer.bufnum, "mssImplicit");
			live.select { |e| e[1] == \soakImplicit }.do { |e| s.sendMsg(\u_cmd, e[0], index[\soakImplicit], \reload) };
			s.listSendMsg(MSSModes.messages(mModal.buffer.bufnum, modes.buffer.bufnum).last);
			s.sendMsg(\b_setn, table.bufnum, 1, 4, *[0.1, 0.3, 0.6, 1.0] * rrand(0.5, 2));
			counts[\reloads] = counts[\reloads] + 1;
		};
		// once a second: the server answers, CPU, finite output
		if(now - lastStat > 1) {
			var st = statusCPU.(), mon;
			lastStat = now;
			check.(st.notNil, "the server answers /status at % s".format(now.round(0.1)));
			if(st.notNil) { cpu.add(st[6]); peaks.add(st[7]) };
			monBus.get { |v| mon = v }; s.sync;
			check.(mon.notNil and: { mon[1] == 0 } and: { mon[0] == mon[0] } and: { mon[0] < 8 },
				"finite, bounded output at % s (peak %, bad values %)".format(now.round(0.1), mon[0], mon[1]));
		};
		0.05.wait;
	};
	while { live.size > 0 } { freeSynth.(0) };
	s.sendMsg(\n_free, 3000);
	s.sync; 0.5.wait;
	after = probe.();
	stats = statusCPU.();
	("after: the pool gives an MSS1D of capacity % at most (baseline %)".format(after, baseline)).postln;
	// The edge moves by a few masses between probes (the server's own commands in flight take
	// pool memory too: measured 12 masses, 2 KB): 64 masses (~10 KB) of slack, still far less
	// than the hundreds of synths made would leak at 40 bytes each.
	check.(after >= (baseline - 64), "real-time memory back to its baseline (largest block: capacity % vs %)".format(after, baseline));
	check.(stats.notNil and: { stats[3] == 0 }, "no synth left (status %)".format(stats));
	// the short (ctest) run measures its budget over 5 s only, on a shared machine: more slack
	slack = if(duration < 60) { [2, 10] } { [1.5, 2] };
	check.(median.(cpu) <= (budget * slack[0] + slack[1]),
		"median CPU % within budget % x % + %".format(median.(cpu), slack[0], budget, slack[1]));
	results = "duration_s % synths_added % synths_freed % unit_commands % reloads % n_sets % cpu_budget % cpu_median % cpu_p90 % peak_cpu_max % pool_baseline % pool_after % failures %".format(
		duration, counts[\added], counts[\freed], counts[\commands], counts[\reloads], counts[\nsets],
		budget.round(0.01), median.(cpu).round(0.01), (cpu.copy.sort[(cpu.size * 0.9).asInteger.min(cpu.size - 1)] ? 0).round(0.01),
		(peaks.maxItem ? 0).round(0.01), baseline, after, failures.size);
	results.postln;
	if(resultPath.notNil) { File.use(resultPath, "w", { |f| f.write(results ++ "\n") }) };
	s.quit;
	"% passed, % failed".format(if(failures.isEmpty) { 1 } { 0 }, failures.size.min(1)).postln;
	(if(failures.isEmpty) { 0 } { 1 }).exit;
};
)
