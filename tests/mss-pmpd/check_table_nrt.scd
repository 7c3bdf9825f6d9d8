// pmpd's table outputs in an NRT Score (issue 17 item 2): MSSController.scoreEvent of
// massesPosT with an Id and of linkEndXT, written into Buffers at the end of the step,
// read back from b_write's files. Expected values from the positions set here (fixed
// masses: a at (1, 2), a at (3, -1), b at (5, 5); links 0 -> 1 and 2 -> 0); a Buffer too
// small is left as it was (-7). Prints "N passed, M failed"; exits 0 when all passed.
(
var passed = 0, failed = 0;
var check = { |ok, what| if(ok) { passed = passed + 1 } { failed = failed + 1; ("FAIL: " ++ what).postln } };
var model, def, ctl, score, block = 64 / 48000, dir, osc, paths, read, got, options, cmd, big;
model = MSSModel(2);
model.stepOrder = \control;
model.pmpd(\mass, \a, 0, 1, 1, 2);
model.pmpd(\mass, \a, 0, 1, 3, -1);
model.pmpd(\mass, \b, 0, 1, 5, 5);
model.pmpd(\link, \l, 0, 1, 0, 0);
model.pmpd(\link, \r, 2, 0, 0, 0);
model.buffer = 0;
model.outPos(0, 0, 0); // a silent output binding
model.numOutlets = 1;
def = SynthDef(\mssTableNrt, { Out.kr(0, MSS2D.kr(model, numOutputs: 1)) });
ctl = MSSController(1000, model, defName: \mssTableNrt);
dir = PathName.tmp +/+ "mss-table-nrt-" ++ 1000000.rand;
File.mkdir(dir);
paths = [dir +/+ "t1.wav", dir +/+ "t2.wav", dir +/+ "t3.wav"];
score = List.new;
model.bufferMessages(0).do { |msg| score.add([0.0, msg]) };
score.add([0.0, [\b_alloc, 1, 8, 1]]);
score.add([0.0, [\b_alloc, 2, 2, 1]]);
score.add([0.0, [\b_alloc, 3, 6, 1]]);
score.add([0.0, [\b_fill, 1, 0, 8, -7]]);
score.add([0.0, [\b_fill, 2, 0, 2, -7]]);
score.add([0.0, [\b_fill, 3, 0, 6, -7]]);
score.add([0.0, [\d_recv, def.asBytes]]);
score.add([0.0, [\s_new, \mssTableNrt, 1000, 0, 0]]);
score.add(ctl.scoreEvent(3.5 * block, \massesPosT, 1, \a));
score.add(ctl.scoreEvent(3.5 * block, \linkEndXT, 2)); // 4 values: too small
score.add(ctl.scoreEvent(3.5 * block, \massPosYT, 3));
score.add([6 * block, [\b_write, 1, paths[0], "wav", "float"]]);
score.add([6 * block, [\b_write, 2, paths[1], "wav", "float"]]);
score.add([6 * block, [\b_write, 3, paths[2], "wav", "float"]]);
osc = dir +/+ "score.osc";
Score(score.asArray).writeOSCFile(osc, 0, 8 * block);
options = ServerOptions.new
	.numOutputBusChannels_(1).numInputBusChannels_(0).sampleRate_(48000).blockSize_(64)
	.memSize_(2 ** 16).loadDefs_(false).verbosity_(-1)
	.ugenPluginsPath_(["MSS_BUILD_DIR".getenv +/+ "plugins", "/usr/lib/SuperCollider/plugins"]);
cmd = "scsynth -N" + osc.quote + "_" + (dir +/+ "out.wav").quote + "48000 WAV float" + options.asOptionsString;
got = (cmd + ">" + (dir +/+ "log").quote + "2>&1").systemCmd;
read = { |path|
	var f = SoundFile.openRead(path), a;
	if(f.isNil) { nil } { a = FloatArray.newClear(f.numFrames); f.readData(a); f.close; a.as(Array) }
};
got = paths.collect(read);
check.(got[0] == [1, 2, 3, -1, -7, -7, -7, -7], "massesPosT with an Id, in a Score (got %)".format(got[0]));
check.(got[1] == [-7, -7], "a Buffer too small is left as it was (got %)".format(got[1]));
check.(got[2] == [2, -1, 5, -7, -7, -7], "massPosYT (got %)".format(got[2]));
check.(File.readAllString(dir +/+ "log").contains("linkEndXT: buffer 2 has 2 frames, the output needs 4"),
	"the server says why (log: %)".format(File.readAllString(dir +/+ "log").keep(400)));
(paths ++ [osc, dir +/+ "out.wav", dir +/+ "log"]).do { |p| if(File.exists(p)) { File.delete(p) } };
File.delete(dir);
("% passed, % failed".format(passed, failed)).postln;
if(failed > 0) { 1.exit } { 0.exit };
)
