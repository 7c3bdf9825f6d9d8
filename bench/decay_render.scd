// Writes one NRT score for bench/bench_decay.py: SYNTHS synths of MSS1D, each a string
// of N masses between fixed ends (integrator INTEGRATOR, float state), for SECONDS:
//   moving   driven all along by noise (a force on the third mass)
//   decayed  plucked once and damped: silent after about a second, its float state in the
//            subnormal range soon after (where a CPU without flush-to-zero slows down)
// usage (through scripts/sclang-run): decay_render.scd OUT.osc MODE N SYNTHS SECONDS INTEGRATOR
(
var args = thisProcess.argv, path = args[0], mode = args[1].asSymbol, n = args[2].asInteger;
var synths = args[3].asInteger, seconds = args[4].asFloat, integrator = args[5].asSymbol;
var server = Server(\mssDecayBench), m = MSSModel(1), def, msgs = List.new;
m.addMass(0, 0);
n.do { |i| m.addMass(1, if(mode == \decayed and: { i == 2 }) { 0.3 } { 0 }) };
m.addMass(0, 0);
(n + 1).do { |i| m.addLink(i, i + 1, 0.1, if(mode == \decayed) { 0.01 } { 0.001 }, 0) };
if(mode == \moving) { m.inForce(0, 3) };
m.outPos(0, n div: 2);
m.integrator = integrator;
def = SynthDef(\mssDecayBench, {
	var in = if(mode == \moving) { [WhiteNoise.ar(0.01)] } { [] };
	RandSeed.ir(1, 1);
	Out.ar(0, MSS1D.ar(0, in, numOutputs: 1) * 0.001)
});
msgs.add([0, [\d_recv, def.asBytes]]);
m.bufferMessages(0).do { |x| msgs.add([0, x]) };
synths.do { |i| msgs.add([0, [\s_new, \mssDecayBench, 1000 + i, 1, 0]]) };
msgs.add([seconds, [\c_set, 0, 0]]);
Score(msgs).writeOSCFile(path);
server.remove;
"score written".postln;
0.exit;
)
