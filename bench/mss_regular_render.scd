// Renders the benchmark string or membrane with MSSString / MSSMembrane in NRT, the
// structure bench/bench_string.py renders with MSS1D (bin/mss-pmpd) and pmpd~:
//   string N: N masses between fixed ends, K = 0.1, D = 0.001 per step, the input (a
//     float32 WAV) as a force on mobile mass max(1, N/3) (1-based), heard at mass (N+1)/2;
//   membrane W H: W x H masses, fixed edges, the same links, force at (W/3, H/3), heard
//     at ((W+1)/2, (H+1)/2) (1-based).
// Run through scripts/sclang-run (bench/bench_string.py does):
//   scripts/sclang-run bench/mss_regular_render.scd string N SAMPLES IN.wav OUT.wav
//   scripts/sclang-run bench/mss_regular_render.scd membrane W H SAMPLES IN.wav OUT.wav
// Output: float32 WAV, one channel, exactly SAMPLES frames.
(
var fail = { |text| ("mss_regular_render: " ++ text).postln; 1.exit };
var args = thisProcess.argv, kind, w, h = 1, samples, inPath, outPath, def, score, options, tmp, osc, raw;
var posOf = { |i, n| (i + 1) / (n + 1) }; // fixed ends: 0-based mass i
kind = args[0];
if(kind == "string" and: { args.size == 5 }) {
	w = args[1].asInteger; samples = args[2].asInteger; inPath = args[3]; outPath = args[4];
} {
	if(kind == "membrane" and: { args.size == 6 }) {
		w = args[1].asInteger; h = args[2].asInteger; samples = args[3].asInteger; inPath = args[4]; outPath = args[5];
	} { fail.("usage: string N SAMPLES IN.wav OUT.wav | membrane W H SAMPLES IN.wav OUT.wav") }
};
def = SynthDef(\mssRegularBench, {
	var in = In.ar(NumOutputBuses.ir, 1);
	var sig = if(kind == "string") {
		MSSString.ar(w, excite: in, excitePos: posOf.(max(1, w div: 3) - 1, w),
			pickupPos: posOf.(((w + 1) div: 2) - 1, w), k: 0.1, d: 0.001)
	} {
		MSSMembrane.ar(w, h, excite: in, excitePos: [posOf.(max(1, w div: 3), w), posOf.(max(1, h div: 3), h)],
			pickupPos: [posOf.((w + 1) div: 2, w), posOf.((h + 1) div: 2, h)], k: 0.1, d: 0.001)
	};
	Out.ar(0, sig)
});
score = Score([[0.0, [\d_recv, def.asBytes]], [0.0, [\s_new, \mssRegularBench, 1000, 0, 0]]]);
tmp = PathName.tmp +/+ "mss-regular-" ++ 1000000.rand;
File.mkdir(tmp);
osc = tmp +/+ "score.osc";
raw = tmp +/+ "raw.wav";
options = ServerOptions.new.numOutputBusChannels_(1).numInputBusChannels_(1).sampleRate_(48000)
	.blockSize_(64).memSize_(2 ** 18).maxSynthDefs_(16).loadDefs_(false).verbosity_(-1)
	.ugenPluginsPath_(["MSS_BUILD_DIR".getenv +/+ "plugins", "/usr/lib/SuperCollider/plugins"]);
fork {
	var cond = Condition.new, file, data, out;
	score.recordNRT(osc, raw, inPath, 48000, "WAV", "float", options, duration: (samples + 64) / 48000,
		action: { cond.unhang });
	cond.hang;
	file = SoundFile.openRead(raw);
	if(file.isNil or: { file.numFrames < samples }) { fail.("scsynth rendered too little (see above)") };
	data = FloatArray.newClear(samples);
	file.readData(data);
	file.close;
	out = SoundFile.new.headerFormat_("WAV").sampleFormat_("float").numChannels_(1).sampleRate_(48000);
	if(out.openWrite(outPath).not) { fail.("cannot write %".format(outPath)) };
	out.writeData(data);
	out.close;
	File.delete(osc); File.delete(raw); File.delete(tmp);
	0.exit
};
)
