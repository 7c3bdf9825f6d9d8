// Renders a pmpd~ scene file with MSS in NRT (see bin/mss-pmpd). Exits 0 on success.
(
var fail = { |text| ("mss-pmpd: " ++ text).postln; 1.exit; this.halt }; // halt: nothing after it runs
var args = thisProcess.argv;
var scenePath, outPath, scene, num, dim, loops, samples, rate, inlets, outlets, messages, inputPath;
var model, ugenClass, def, score, options, tmpDir, oscPath, rawPath;

if(args.size != 2) { fail.("usage: mss-pmpd SCENE.json OUT.wav") };
scenePath = args[0];
outPath = args[1];
// MSSJSON, not String:parseJSON, which can crash sclang on a large scene (MSSJSON.sc)
scene = try { MSSJSON.read(scenePath) } { |e| fail.("cannot read scene file %: %".format(scenePath, e.errorString)) };
if(scene.isKindOf(Dictionary).not) { fail.("scene file % does not hold a JSON object".format(scenePath)) };

// JSON numbers arrive as Integers and Floats (integers stay integers: they may be indices);
// a string that is a number is one too. Any other string becomes a symbol (pmpd's Ids;
// anywhere else MSSModel.pmpd refuses it, naming the message, the argument and the value).
num = { |s, default|
	var str;
	if(s.isNil or: { s.isNumber }) { s ? default } {
		str = s.asString;
		case
		{ "^-?[0-9]+$".matchRegexp(str) } { str.asInteger }
		{ "^-?([0-9]+\\.?[0-9]*|\\.[0-9]+)([eE][-+]?[0-9]+)?$".matchRegexp(str) } { str.asFloat }
		{ str.asSymbol }
	}
};
dim = num.(scene["dim"], 1);
loops = num.(scene["loops"], 1);
samples = num.(scene["samples"], 48000);
rate = num.(scene["rate"], 48000);
inlets = num.(scene["inlets"], 1);
outlets = num.(scene["outlets"], 1);
if([1, 2, 3].includes(dim).not) { fail.("dim must be 1, 2 or 3") };
if(samples.isInteger.not or: { samples < 1 }) { fail.("samples must be a positive integer") };
messages = (scene["messages"] ? []).collect { |m| [m[0].asSymbol] ++ m.drop(1).collect { |a| num.(a) } };
inputPath = scene["input"] !? { |p| if(p[0] == $/) { p } { scenePath.dirname +/+ p } };
if(inputPath.notNil and: { File.exists(inputPath).not }) { fail.("input file % not found".format(inputPath)) };

model = try { MSSModel.fromPmpd(dim, messages) } { |e| fail.("bad message list: %".format(e.errorString)) };
model.numInlets = inlets;
model.numOutlets = outlets;
model.buffer = 0;
ugenClass = [MSS1D, MSS2D, MSS3D][dim - 1];

def = SynthDef(\mssPmpdScene, {
	var in = if(inputPath.notNil) { In.ar(NumOutputBuses.ir, inlets) } { DC.ar(0) ! inlets };
	Out.ar(0, ugenClass.ar(model, in.asArray, loops: loops, numOutputs: outlets))
});

score = Score(model.bufferMessages(0).collect { |msg| [0.0, msg] }
	++ [[0.0, [\d_recv, def.asBytes]], [0.0, [\s_new, \mssPmpdScene, 1000, 0, 0]]]);

tmpDir = PathName.tmp +/+ "mss-pmpd-" ++ 1000000.rand;
File.mkdir(tmpDir);
oscPath = tmpDir +/+ "score.osc";
rawPath = tmpDir +/+ "raw.wav";
options = ServerOptions.new
	.numOutputBusChannels_(outlets)
	.numInputBusChannels_(inlets)
	.sampleRate_(rate)
	.blockSize_(64)
	.memSize_(2 ** 18)
	.maxSynthDefs_(16)
	.loadDefs_(false)
	.verbosity_(-1)
	.ugenPluginsPath_(["MSS_BUILD_DIR".getenv +/+ "plugins", "/usr/lib/SuperCollider/plugins"]);

// MSS_SERVER=supernova renders with supernova (same NRT arguments as scsynth)
Score.program = MSSRender.serverProgram;

fork {
	var cond = Condition.new, file, data, out, frames;
	score.recordNRT(oscPath, rawPath, inputPath, rate, "WAV", "float", options,
		duration: (samples + 64) / rate, action: { cond.unhang });
	cond.hang;
	file = SoundFile.openRead(rawPath);
	if(file.isNil) { fail.("scsynth wrote no output (see its messages above)") };
	frames = file.numFrames;
	if(frames < samples) { file.close; fail.("scsynth rendered % frames, fewer than %".format(frames, samples)) };
	data = FloatArray.newClear(samples * outlets);
	file.readData(data);
	file.close;
	out = SoundFile.new.headerFormat_("WAV").sampleFormat_("float").numChannels_(outlets).sampleRate_(rate);
	if(out.openWrite(outPath).not) { fail.("cannot write %".format(outPath)) };
	out.writeData(data);
	out.close;
	File.delete(oscPath); File.delete(rawPath); File.delete(tmpDir);
	0.exit
};
)
