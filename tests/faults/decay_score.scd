// Writes the NRT score of the long-decay test (tests/faults/check_decay.py): plucked,
// damped networks left to decay to silence for SECONDS, one per integrator (every one
// MSSModel knows) and state precision (32, 64 bits), each on its own channel; then an
// MSSString and an MSSModal of the same kind, decaying too. The channel order goes to
// OUTDIR/channels.txt (one name a line).
// usage (through scripts/sclang-run): decay_score.scd OUTDIR SECONDS
(
var dir = thisProcess.argv[0], seconds = thisProcess.argv[1].asFloat;
var nrtServer = Server(\mssDecay);
var msgs = List.new, at = { |t, msg| msgs.add([t, msg]) }, names = List.new, buf = 0, node = 1000;
var string = { |integrator, bits|
	var m = MSSModel(1);
	m.addMass(0, 0);
	7.do { |i| m.addMass(1, if(i == 2) { 0.3 } { 0 }) }; // plucked at the third mass
	m.addMass(0, 0);
	8.do { |i| m.addLink(i, i + 1, 0.1, 0.0008, 0) };     // rest length 0; D = 8e-4: below 2^-126 after ~30 s
	m.addNLLink(2, 5, 0.01, 0.001, 1.5);                  // and a nonlinear link across
	m.outPos(0, 3);
	m.integrator = integrator;
	m.precision = bits;
	m
};
var play = { |name, def|
	at.(0.0, [\d_recv, def.asBytes]);
	node = node + 1;
	at.(0.0, [\s_new, def.name, node, 1, 0]);
	names.add(name)
};
MSSModel.integratorCodes.keys.asArray.sort.do { |integrator|
	[32, 64].do { |bits|
		var m = string.(integrator, bits), ch = names.size;
		m.bufferMessages(buf).do { |x| at.(0.0, x) };
		play.("MSS1D %, % bits".format(integrator, bits),
			SynthDef("mssDecay%".format(ch).asSymbol, { Out.ar(ch, MSS1D.ar(buf, numOutputs: 1)) }));
		buf = buf + 1
	}
};
{ var ch = names.size;
	play.("MSSString", SynthDef(\mssDecayString, { Out.ar(ch, MSSString.ar(24, 220, 0.5, Impulse.ar(0))) }));
}.value;
{ var ch = names.size, m = string.(\pmpd, 32);
	m.bufferMessages(buf).do { |x| at.(0.0, x) };
	MSSModes.messages(buf, buf + 1).do { |x| at.(0.0, x) };
	play.("MSSModal", SynthDef(\mssDecayModal, { Out.ar(ch, MSSModal.ar(buf + 1, [], 1)) }));
}.value;
at.(seconds, [\c_set, 0, 0]); // the score's end
Score(msgs).writeOSCFile(dir +/+ "decay.osc");
File.use(dir +/+ "channels.txt", "w", { |f| names.do { |n| f.write(n ++ "\n") } });
nrtServer.remove;
"score written: % channels".format(names.size).postln;
0.exit;
)
