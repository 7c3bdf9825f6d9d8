// Renders the scanned-synthesis benchmark ring with MSSScan in NRT (bench/bench_scan.py
// renders the same ring with Csound's scantable):
//   N masses (M = 1) on a ring, links K = 0.01 per update, no damping, rest length 0,
//   starting from the shape sin(x) + 0.3 sin(3x) at rest; updated 750 times a second
//   (Csound's kr at ksmps 64); scanned forward at 220 Hz, amplitude 0.5.
//   scripts/sclang-run bench/mss_scan_render.scd N SAMPLES linear|cubic OUT.wav
// Output: float32 WAV, one channel, exactly SAMPLES frames.
(
var fail = { |text| ("mss_scan_render: " ++ text).postln; 1.exit };
var args = thisProcess.argv, n, samples, interp, outPath, m, def, score, options, tmp, osc, raw;
if(args.size != 4) { fail.("usage: N SAMPLES linear|cubic OUT.wav") };
n = args[0].asInteger; samples = args[1].asInteger; interp = args[2].asSymbol; outPath = args[3];
m = MSSModel(1).ring(n, k: 0.01, d: 0);
n.do { |i| m.masses[i][\x][0] = sin(2pi * i / n) + (0.3 * sin(6pi * i / n)) };
m.buffer = 0;
def = SynthDef(\mssScanBench, { Out.ar(0, MSSScan.ar(m, 220, 750, interp: interp) * 0.5) });
score = Score(m.bufferMessages(0).collect { |msg| [0.0, msg] }
	++ [[0.0, [\d_recv, def.asBytes]], [0.0, [\s_new, \mssScanBench, 1000, 0, 0]]]);
tmp = PathName.tmp +/+ "mss-scan-" ++ 1000000.rand;
File.mkdir(tmp);
osc = tmp +/+ "score.osc";
raw = tmp +/+ "raw.wav";
options = ServerOptions.new.numOutputBusChannels_(1).numInputBusChannels_(0).sampleRate_(48000)
	.blockSize_(64).memSize_(2 ** 16).loadDefs_(false).verbosity_(-1)
	.ugenPluginsPath_(["MSS_BUILD_DIR".getenv +/+ "plugins", "/usr/lib/SuperCollider/plugins"]);
fork {
	var cond = Condition.new, file, data, out;
	score.recordNRT(osc, raw, nil, 48000, "WAV", "float", options, duration: (samples + 64) / 48000,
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
