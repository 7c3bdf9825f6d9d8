// sclang as a live client (issue 15, item 3): the sclang time to build the SynthDef of a
// model, to build and pack the model, and the wall time to load it on a live server, for
// strings (MSS1D) of 256, 1024, 4096 masses and membranes (MSS2D) of 16 x 16, 32 x 32,
// 64 x 64. Run by bench/run_bench_sclang.sh once with the classes before and once after;
// args: LABEL OUT.tsv REPS. Each line of OUT: label, case, measure, median wall (s),
// CPU per run (s, this process, /proc), runs, floats, load messages.
(
var label = thisProcess.argv[0] ? "run", outPath = thisProcess.argv[1], reps = (thisProcess.argv[2] ? "5").asInteger;
var pid = thisProcess.pid;
var cpu = { var f = "cat /proc/%/stat".format(pid).unixCmdGetStdOut.split($ ); (f[13].asInteger + f[14].asInteger) / 100 };
var out = File(outPath, "a");
var cases = [
	["string 256", 1, { MSSModel(1).string(256) }], ["string 1024", 1, { MSSModel(1).string(1024) }],
	["string 4096", 1, { MSSModel(1).string(4096) }], ["membrane 16x16", 2, { MSSModel(2).membrane(16, 16) }],
	["membrane 32x32", 2, { MSSModel(2).membrane(32, 32) }], ["membrane 64x64", 2, { MSSModel(2).membrane(64, 64) }]
];
// [median wall, CPU per run] of func over n runs
var measure = { |n, func|
	var walls = List.new, c0 = cpu.();
	n.do { var t0 = Main.elapsedTime; func.value; walls.add(Main.elapsedTime - t0) };
	[walls.asArray.sort[walls.size div: 2], (cpu.() - c0) / n]
};
var chunk = if(MSSModel.respondsTo(\liveChunk)) { MSSModel.liveChunk } { 1024 };
var write = { |name, what, r, floats = "", msgs = ""|
	var line = [label, name, what, r[0].round(1e-4), r[1].round(1e-4), reps, floats, msgs].join("\t");
	line.postln; out.write(line ++ "\n");
};
var s = Server(\mssBench, NetAddr("127.0.0.1", ("MSS_BENCH_PORT".getenv ? "57410").asInteger));
s.options.bindAddress = "127.0.0.1"; s.options.loadDefs = false; s.options.numBuffers = 4096;
s.options.memSize = 65536;
fork {
	s.bootSync;
	cases.do { |c|
		var m = c[2].value, floats, r;
		m.outPos(0, 1);
		floats = m.asFloatArray.size;
		m.buffer = 0;
		r = measure.(reps, {
			SynthDef(\mssBench, { Out.ar(0, if(c[1] == 1) { MSS1D.ar(m) } { MSS2D.ar(m) }) })
		});
		write.(c[0], "SynthDef", r);
		r = measure.(reps, { var model = c[2].value; model.outPos(0, 1); model.asFloatArray });
		write.(c[0], "build+pack", r);
		m.buffer = nil;
		r = measure.(reps, { var b = m.load(s); b.free; s.sync });
		write.(c[0], "load (live)", r, floats, 1 + (floats / chunk).roundUp.asInteger);
	};
	out.close;
	s.quit;
	1.wait;
	0.exit;
};
)
