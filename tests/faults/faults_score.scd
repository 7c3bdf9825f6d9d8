// Writes the NRT scores of the server-level fault test (tests/faults/check_faults.py):
//   faults.osc  a sine (channel 0) and a valid MSS1D (channel 1) play beside synths fed
//               malformed, wrong-size, out-of-range and missing model Buffers, Buffers
//               freed or replaced while they play, models too big for the real-time
//               pool, an infinite input, bad unit commands, synths added and freed;
//   clean.osc   the same sine and MSS1D without any of the faults.
// Every UGen family appears (MSS1D/2D/3D, MSSString, MSSMembrane, MSSScan, MSSShapeWriter,
// MSSModal and the mssModes BufGen), so the valgrind test plays this score too. Non-finite
// inputs arrive as they can on a server: sclang refuses a NaN constant in a SynthDef
// ("bad input"), but a NaN made at run time (0/0 of two signals) travels on a bus, and a
// control set to NaN or 1e30 by /s_new or /n_set reaches the UGen (scsynth and supernova
// pass both unchanged). Channels: 0 sine + every muted faulty synth (must stay silent),
// 1 the valid MSS1D, 2 synths that sound while their Buffers are freed or replaced.
// A new UGen family joins by a SynthDef in `defs` and a synth in the faulty score (with
// its own bad inputs, and its posts in check_faults.py's EXPECTED), so valgrind plays it too.
// usage (through scripts/sclang-run): faults_score.scd OUTDIR [supernova]
// With `supernova`, without the models beyond the real-time pool: supernova 3.13 does not
// refuse them (an RTAlloc of 546 MB succeeded with -m 8192), it runs them. (Nor does it
// survive a pool too small for a score's own bundles: -m 512 with 120 b_setn of 1024
// floats crashes it in its own memcpy, with no MSS plugin loaded.) Nor the two bad commands
// that supernova refuses itself (no such unit command, no such UGen): it prints those errors
// from another thread than the plugins' posts, character by character into the middle of
// them, so the posts could not be matched (the commands test the server, not MSS).
(
var dir = thisProcess.argv[0];
var scsynth = thisProcess.argv[1] != "supernova";
var nrtServer = Server(\mssFaults);
var write, model1, model2, model3, modelIn, modelX, modelBig, modelImp, ring, ring8, bad, defs, scanDef, scanBufs;
var sine = SynthDef(\mssFaultSine, { Out.ar(0, SinOsc.ar(440, 0, 0.25)) });
// a string of 6 masses between fixed ends, plucked, heard at mass 3
model1 = MSSModel(1);
model1.addMass(0, 0);
5.do { |i| model1.addMass(1, if(i == 2) { 0.5 } { 0 }) };
model1.addMass(0, 0);
6.do { |i| model1.addLink(i, i + 1, 0.05, 0.0005) };
model1.outPos(0, 3);
// beyond mssModes's size cap for non-classical damping (300 mobile degrees of freedom): a
// chain of 301 with one damper ten times the others (decomposed, with its damping all alike,
// by the symmetric path, whose cap is larger); the
// plucked string again on the implicit scheme, its factor refused by a cap of 1 multiply-add
modelBig = MSSModel(1);
modelBig.addMass(0, 0); 301.do { modelBig.addMass(1, 0) }; modelBig.addMass(0, 0);
302.do { |i| modelBig.addLink(i, i + 1, 0.05, if(i == 7) { 0.005 } { 0.0005 }) };
modelBig.inForce(0, 1); modelBig.outPos(0, 150);
modelImp = MSSModel(1);
modelImp.integrator = \implicit;
modelImp.addMass(0, 0);
5.do { |i| modelImp.addMass(1, if(i == 2) { 0.5 } { 0 }) };
modelImp.addMass(0, 0);
6.do { |i| modelImp.addLink(i, i + 1, 0.05, 0.0005) };
modelImp.outPos(0, 3);
model2 = MSSModel(2);
model2.addMass(0, [0, 0]); model2.addMass(1, [1, 0.5]);
model2.addLink(0, 1, 0.05, 0.001, 1);
model2.outPos(0, 1);
model3 = MSSModel(3);
model3.addMass(0, [0, 0, 0]); model3.addMass(1, [1, 0.5, 0.25]);
model3.addLink(0, 1, 0.05, 0.001, 1);
model3.outPos(0, 1);
modelIn = MSSModel(1);
modelIn.addMass(0, 0); modelIn.addMass(1, 0);
modelIn.addLink(0, 1, 0.1, 0.001);
modelIn.inForce(0, 1); modelIn.outPos(0, 1);
// xlinks and interactors: a plucked mass on a table link (its table in Buffer 24) and a
// power link, noise from an ambient interactor
modelX = MSSModel(1);
modelX.addMass(0, 0); modelX.addMass(1, 0.4); modelX.addMass(1, 0.8);
modelX.addTabLink(0, 1, modelX.addTable(24), 1, nil, 1, 0.05, 0.001, 0);
modelX.addPowerLink(1, 2, 0.05, 0.001, 1.5, 0.3);
modelX.addInteractor(\ambient, nil, [0, 0.0001, 0.0005]);
modelX.outPos(0, 1);
// rings for MSSScan (16 masses), and one of another size for a reload
ring = { |n| var m = MSSModel(1);
	n.do { |i| m.addMass(1, 0.1 * cos(2pi * i / n)) };
	n.do { |i| m.addLink(i, (i + 1) % n, 0.05, 0.001) };
	m };
ring8 = ring.(8);
ring = ring.(16);
// MSSScan on model Buffer `model` (a number: fixed in the SynthDef), trajectory and excitation
// Buffers from controls; NaN or 1e30 can come in through freq and trig
scanDef = { |name, model|
	SynthDef(name, { |out = 0, freq = 220, trig = 0|
		Out.ar(out, MSSScan.ar(model, freq, 200, trig: Impulse.kr(30) + trig, exciteAmp: 0.2,
			trajectory: \traj.ir(-1), exciteBuf: \exciteBuf.ir(-1))) }) };

defs = [
	sine,
	SynthDef(\mssFaultNet1, { |out = 0| var buf = \buf.ir(0); Out.ar(out, MSS1D.ar(buf, numOutputs: 1)) }),
	SynthDef(\mssFaultNet1Huge, { // init-time capacity far beyond the real-time pool
		var buf = \buf.ir(0);
		Out.ar(0, MSS1D.ar(buf, numOutputs: 1, capacity: 4000000)) }),
	SynthDef(\mssFaultNet2, { |out = 0| var buf = \buf.ir(0); Out.ar(out, MSS2D.ar(buf, numOutputs: 1)) }),
	SynthDef(\mssFaultNet3, { |out = 0| var buf = \buf.ir(0); Out.ar(out, MSS3D.ar(buf, numOutputs: 1)) }),
	SynthDef(\mssFaultNetInf, { var buf = \buf.ir(0); Out.ar(0, MSS1D.ar(buf, [DC.ar(inf)], numOutputs: 1)) }),
	SynthDef(\mssFaultString, { |out = 2| var stateBuf = \stateBuf.ir(-1);
		Out.ar(out, MSSString.ar(24, 220, 1, Impulse.ar(50), stateBuf: stateBuf)) }),
	SynthDef(\mssFaultStringHuge, { Out.ar(0, MSSString.ar(3000000, 220, 1, Impulse.ar(50))) }),
	SynthDef(\mssFaultMembrane, { |out = 2| var stateBuf = \stateBuf.ir(-1);
		Out.ar(out, MSSMembrane.ar(8, 6, 150, 1, Impulse.ar(40), stateBuf: stateBuf)) }),
	SynthDef(\mssFaultMembraneHuge, { Out.ar(0, MSSMembrane.ar(2000, 2000, 150, 1, Impulse.ar(40))) }),
	// non-finite inputs: a NaN made at run time on a private bus, and a control (NaN or 1e30)
	SynthDef(\mssFaultNaNBus, { Out.ar(20, DC.ar(0) / DC.ar(0)) }),
	SynthDef(\mssFaultNetBus, { Out.ar(0, MSS1D.ar(\buf.ir(0), [In.ar(20)], numOutputs: 1)) }),
	SynthDef(\mssFaultNetCtl, { |out = 0| Out.ar(out, MSS1D.ar(\buf.ir(0), [K2A.ar(\x.kr(0))], numOutputs: 1)) }),
	scanDef.(\mssFaultScan1, 1),     // bad magic number
	scanDef.(\mssFaultScan4, 4),     // a 2D model
	scanDef.(\mssFaultScan900, 900), // not allocated
	scanDef.(\mssFaultScan5000, 5000), // no such Buffer
	scanDef.(\mssFaultScan10, 10),   // the ring
	SynthDef(\mssFaultWriter, { // the update counter goes to a private bus
		Out.kr(100, MSSShapeWriter.kr(10, \shapeBuf.ir(-1), 300, trig: Impulse.kr(20))) }),
	SynthDef(\mssFaultModal, { |out = 0| Out.ar(out, MSSModal.ar(\buf.ir(0), [In.ar(\in.ir(21))], 1)) })
];

write = { |name, faulty|
	var msgs = List.new, at = { |t, msg| msgs.add([t, msg]) };
	var node = 1000, synth = { |t, def, args| node = node + 1; at.(t, [\s_new, def, node, 1, 0] ++ args); node };
	var v, first, last, sounding;
	// the network UGen's index in mssFaultNet1/2/3 (after their Controls), for /u_cmd
	var k = defs[1].children.detectIndex { |u| u.isKindOf(MSS1D) };
	var ks = defs.detect { |d| d.name.asSymbol == \mssFaultScan10 }.children.detectIndex { |u| u.isKindOf(MSSScan) };
	var km = defs.detect { |d| d.name.asSymbol == \mssFaultModal }.children.detectIndex { |u| u.isKindOf(MSSModal) };
	defs.do { |d| at.(0.0, [\d_recv, d.asBytes]) };
	model1.bufferMessages(0).do { |m| at.(0.0, m) };
	synth.(0.0, \mssFaultSine, []);
	v = synth.(0.0, \mssFaultNet1, [\buf, 0, \out, 1]);
	if(faulty) {
		// malformed: a buffer that is no model (bad magic number)
		at.(0.0, [\b_alloc, 1, 40, 1]);
		at.(0.0, [\b_setn, 1, 0, 4, 1234, 1, 1, 3]);
		// wrong size: a model whose buffer is shorter than its header declares
		at.(0.0, [\b_alloc, 2, 30, 1]);
		at.(0.0, [\b_setn, 2, 0, 30] ++ model1.asFloatArray.keep(30).asArray);
		// out of range: a link to mass 99 of a 2-mass model
		at.(0.0, [\b_alloc, 3, model2.asFloatArray.size, 1]);
		at.(0.0, [\b_setn, 3, 0, model2.asFloatArray.size] ++ model2.asFloatArray.asArray);
		at.(0.0, [\b_set, 3, 16 + 6 + (2 * 9), 99]); // first field of the first link record
		modelIn.bufferMessages(7).do { |m| at.(0.0, m) };
		first = synth.(0.0, \mssFaultNet1, [\buf, 1]);
		synth.(0.0, \mssFaultNet1, [\buf, 2]);
		synth.(0.0, \mssFaultNet2, [\buf, 3]);
		synth.(0.0, \mssFaultNet2, [\buf, 0]);    // a 1D model on MSS2D
		synth.(0.0, \mssFaultNet3, [\buf, 900]);  // a Buffer never allocated
		synth.(0.0, \mssFaultNet1, [\buf, 5000]); // beyond the server's Buffers
		synth.(0.0, \mssFaultNet1, [\buf, -1]);
		if(scsynth) {
			synth.(0.0, \mssFaultNet1Huge, [\buf, 0]);
			synth.(0.0, \mssFaultStringHuge, []);
			synth.(0.0, \mssFaultMembraneHuge, []);
		};
		synth.(0.0, \mssFaultNetInf, [\buf, 7]);  // an infinite input force: muted, reported once
		synth.(0.0, \mssFaultNaNBus, []);
		synth.(0.0, \mssFaultNetBus, [\buf, 7]); // after the NaN maker (tail order): a NaN input force
		synth.(0.0, \mssFaultNetCtl, [\buf, 7, \x, 0/0]);
		// MSSScan on bad model Buffers, a missing trajectory Buffer; MSSShapeWriter without its Buffer
		ring.bufferMessages(10).do { |m| at.(0.0, m) };
		synth.(0.0, \mssFaultScan1, []);
		synth.(0.0, \mssFaultScan4, []);
		synth.(0.0, \mssFaultScan900, []);
		synth.(0.0, \mssFaultScan5000, []);
		synth.(0.0, \mssFaultScan10, [\traj, 901]);
		synth.(0.0, \mssFaultWriter, [\shapeBuf, 902]);
		// MSSModal on a Buffer that holds no modes, on none; modes the mssModes BufGen could not
		// make (a malformed model, no model, absurd steps per sample): a Buffer without modes, silence
		synth.(0.0, \mssFaultModal, [\buf, 1]);
		synth.(0.0, \mssFaultModal, [\buf, 5000]);
		[[12, 1, 1], [13, 5000, 1], [14, 10, inf], [15, 10, 0/0]].do { |a|
			MSSModes.messages(a[1], a[0], 0, -200, a[2]).do { |m| at.(0.0, m) };
			synth.(0.0, \mssFaultModal, [\buf, a[0]]) };
		// models beyond mssModes's size cap: refused before any work, a Buffer without modes,
		// silence; the default cap (301 of 300), and one lowered by the argument (the string's 5, cap 2)
		modelBig.bufferMessages(26).do { |m| at.(0.0, m) };
		MSSModes.messages(26, 27).do { |m| at.(0.0, m) };
		synth.(0.0, \mssFaultModal, [\buf, 27]);
		MSSModes.messages(0, 28, 0, -200, 1, 2).do { |m| at.(0.0, m) };
		synth.(0.0, \mssFaultModal, [\buf, 28]);
		// an implicit factorisation beyond its cap (1 multiply-add): the model stays without a factor and
		// plays pmpd's step (channel 2), said so
		modelImp.bufferMessages(29, 1024, 1).do { |m| at.(0.0, m) };
		synth.(0.0, \mssFaultNet1, [\buf, 29, \out, 2]);
		// MSSModal given a NaN input (the bus of the NaN maker): muted, reported once
		MSSModes.messages(7, 16).do { |m| at.(0.0, m) };
		synth.(0.0, \mssFaultModal, [\buf, 16, \in, 20]);
		last = node;
		// sounding synths whose Buffers go away while they play
		model2.bufferMessages(4).do { |m| at.(0.0, m) };
		at.(0.0, [\b_alloc, 5, 24, 2]);
		at.(0.0, [\b_alloc, 6, 48, 2]);
		model3.bufferMessages(8).do { |m| at.(0.0, m) };
		// a trajectory (the ring backwards), an excitation shape, a shape Buffer, modes of the ring
		at.(0.0, [\b_alloc, 17, 16, 1]);
		at.(0.0, [\b_setn, 17, 0, 16] ++ (15 .. 0));
		at.(0.0, [\b_alloc, 18, 8, 1]);
		at.(0.0, [\b_setn, 18, 0, 8, 0, 0.5, 1, 1, 1, 1, 0.5, 0]);
		at.(0.0, [\b_alloc, 19, 16, 1]);
		at.(0.0, [\b_alloc, 22, 16, 1]);
		at.(0.0, [\b_setn, 22, 0, 16, 0, 1, 99, 3, 4, 5, -1, 0.5] ++ (8 .. 15)); // indices out of range
		MSSModes.messages(0, 23).do { |m| at.(0.0, m) }; // the plucked string's modes
		at.(0.0, [\b_alloc, 24, 4, 1]);
		at.(0.0, [\b_setn, 24, 0, 4, 0, 0.1, 0.3, 0.2]);
		modelX.bufferMessages(25).do { |m| at.(0.0, m) };
		sounding = [
			synth.(0.0, \mssFaultNet2, [\buf, 4, \out, 2]),
			synth.(0.0, \mssFaultString, [\stateBuf, 5]),
			synth.(0.0, \mssFaultMembrane, [\stateBuf, 6]),
			synth.(0.0, \mssFaultNet3, [\buf, 8, \out, 2]),
			synth.(0.0, \mssFaultScan10, [\out, 2, \traj, 17, \exciteBuf, 18]),
			synth.(0.0, \mssFaultWriter, [\shapeBuf, 19]),
			synth.(0.0, \mssFaultScan10, [\out, 2, \traj, 22, \freq, 0/0, \trig, 0/0]), // NaN: ignored
			synth.(0.0, \mssFaultScan10, [\out, 2, \freq, 1e30, \trig, 1e30]),
			synth.(0.0, \mssFaultModal, [\buf, 23, \out, 2]),
			synth.(0.0, \mssFaultNetCtl, [\buf, 7, \x, 1e30, \out, 2]), // held at the bounds: finite
			synth.(0.0, \mssFaultNet1, [\buf, 25, \out, 2]) // xlinks, an interactor: its table freed below
		];
		// bad unit commands to the valid MSS1D: they must change nothing
		[
			[\setK, 999, 0.3], [\setK, -1, 0.3], [\setK, 0.5, 0.3], [\setK, 0, inf], [\setD, 0, -inf],
			[\setM, 1e9, 1], [\pos, 7, 0.5], [\posY, 1, 0.5], [\link, 0, 99, 0.1, 0], [\outPos, 7, 1, 1],
			[\inForce, 0, 1, 1], [\setNLK, 0, 1], [\min], [\float, 0/0], [\setK, \string, 1],
			// xlinks, interactors, queries
			[\tabLink, 0, 1, 5, 1, 0.5, 1], [\pmpdLink, 0, 99], [\setXK, 9, 1], [\setInter, 5, 0, 1],
			[\iAmbient, 7, 1], [\testMass, 0, 1e30, 1], [\testLink, 0, 99, 1], [\gravity, 0/0],
			// pmpd's state setters
			[\setPosX, 7, 1], [\setFixed, 0/0], [\setSpeed, 0], [\setPow, 9, 2], [\Ymin, 1]
		].do { |c| at.(0.03, [\u_cmd, v, k] ++ c) };
		if(scsynth) {
			at.(0.03, [\u_cmd, v, k, \noSuchCommand, 1]);
			at.(0.03, [\u_cmd, v, 7, \setK, 0, 1]); // no UGen 7 in the synth
		};
		at.(0.03, [\u_cmd, first, k, \setK, 0, 1]); // a synth with no model
		at.(0.03, [\u_cmd, first, k, \reload]);
		at.(0.04, [\b_free, 0]); // the valid synth's own model Buffer: it keeps playing
		// the sounding synths' Buffers freed, then replaced by wrong ones, while they play
		at.(0.06, [\b_free, 4]);
		at.(0.06, [\b_free, 5]);
		at.(0.06, [\b_free, 6]);
		[17, 18, 19, 23, 24].do { |b| at.(0.06, [\b_free, b]) }; // trajectory, excitation, shape, modes, table
		at.(0.07, [\u_cmd, sounding[8], km, \reset]);
		at.(0.08, [\u_cmd, sounding[0], k, \reload]); // the model Buffer is gone
		at.(0.10, [\b_alloc, 4, 4, 1]);
		at.(0.10, [\b_alloc, 5, 3, 1]);                // too small for the string's state
		at.(0.10, [\b_alloc, 6, 1, 1]);
		model1.bufferMessages(8).do { |m| at.(0.10, m) }; // a 1D model where a 3D one was
		at.(0.12, [\u_cmd, sounding[0], k, \reload]);
		at.(0.12, [\u_cmd, sounding[3], k, \reload]);
		// the scans' model Buffer freed, then replaced by a ring of another size: reloads refused
		at.(0.08, [\b_free, 10]);
		at.(0.09, [\u_cmd, sounding[4], ks, \reload]);
		ring8.bufferMessages(10).do { |m| at.(0.10, m) };
		at.(0.10, [\b_alloc, 19, 3, 1]); // a shape Buffer of 3 frames
		at.(0.12, [\u_cmd, sounding[6], ks, \reload]);
		// synths freed and added: after every failure above, memory is still there
		(first .. last).do { |n| at.(0.15, [\n_free, n]) };
		synth.(0.16, \mssFaultString, [\out, 2]);
		if(scsynth) { synth.(0.16, \mssFaultNet1Huge, [\buf, 7]) };
	};
	at.(0.25, [\c_set, 0, 0]); // the score's end
	Score(msgs.sort { |a, b| a[0] <= b[0] }).writeOSCFile(dir +/+ name);
};
write.("faults.osc", true);
write.("clean.osc", false);
nrtServer.remove;
"scores written".postln;
0.exit;
)
