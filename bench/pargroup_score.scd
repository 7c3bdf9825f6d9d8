// Writes the NRT score of bench/bench_pargroup.py: NUM independent MSS1D strings of
// MASSES masses each (fixed ends, plucked, heard in the middle), every one its own synth
// inside one ParGroup (supernova may run them on different threads), mixed to 2 channels.
// usage (scripts/sclang-run): pargroup_score.scd OUT.osc NUM MASSES SECONDS
(
var args = thisProcess.argv;
var path = args[0], num = args[1].asInteger, masses = args[2].asInteger, seconds = args[3].asFloat;
var nrt = Server(\mssParGroup), msgs = List.new, model, def;
model = MSSModel(1);
model.addMass(0, 0);
masses.do { |i| model.addMass(1, if(i == (masses div: 3)) { 0.5 } { 0 }) };
model.addMass(0, 0);
(masses + 1).do { |i| model.addLink(i, i + 1, 0.1, 0.0005) };
model.outPos(0, masses div: 2);
def = SynthDef(\mssParString, { |out = 0| Out.ar(out, MSS1D.ar(\buf.ir(0), numOutputs: 1) * 0.1) });
msgs.add([0.0, [\d_recv, def.asBytes]]);
num.do { |i| model.bufferMessages(i).do { |m| msgs.add([0.0, m]) } };
msgs.add([0.0, [\p_new, 2, 0, 0]]); // a ParGroup at the head of the root group
num.do { |i| msgs.add([0.0, [\s_new, \mssParString, 1000 + i, 1, 2, \buf, i, \out, i % 2]]) };
msgs.add([seconds, [\c_set, 0, 0]]);
Score(msgs).writeOSCFile(path);
nrt.remove;
"score written".postln;
0.exit;
)
