// One run of bench/bench_pargroup.py: a realtime supernova with THREADS DSP threads
// (beside a jackd with the dummy driver, scripts/with-jackd) plays NUM independent MSS1D
// strings of MASSES masses, each its own synth in one ParGroup, for SECONDS after a
// warm-up. Prints the median of the server's average DSP load (/status) and each
// thread's CPU time over the measured window (from /proc).
// usage (scripts/sclang-run): pargroup_rt.scd THREADS NUM MASSES SECONDS   port: MSS_BENCH_PORT
(
var args = thisProcess.argv;
var threads = args[0].asInteger, num = args[1].asInteger, masses = args[2].asInteger, seconds = args[3].asFloat;
var s = Server(\mssParGroup, NetAddr("127.0.0.1", ("MSS_BENCH_PORT".getenv ? "58500").asInteger));
Server.program = "supernova";
s.options.threads = threads;
s.options.ugenPluginsPath = ["MSS_BUILD_DIR".getenv +/+ "plugins", "/usr/lib/SuperCollider/plugins"];
s.options.loadDefs = false;
s.options.bindAddress = "127.0.0.1";
s.options.memSize = 65536;
s.options.numInputBusChannels = 0;
fork {
	var model, group, loads = List.new, before, after, cpuOf;
	// CPU seconds of every thread of the server process
	cpuOf = {
		// s.pid may be the shell that started the server: then the server is its child
		var child = "pgrep -P %".format(s.pid).unixCmdGetStdOut.split($\n).first;
		var pid = if(child.notNil and: { child.size > 0 }) { child } { s.pid };
		var text = "cat /proc/%/task/*/stat".format(pid).unixCmdGetStdOut;
		text.split($\n).reject(_.isEmpty).collect { |line|
			var f = line.split($)).last.split($ );
			(f[12].asInteger + f[13].asInteger) / 100 // utime + stime, in clock ticks of 1/100 s
		}
	};
	s.bootSync;
	model = MSSModel(1);
	model.addMass(0, 0);
	masses.do { |i| model.addMass(1, if(i == (masses div: 3)) { 0.5 } { 0 }) };
	model.addMass(0, 0);
	(masses + 1).do { |i| model.addLink(i, i + 1, 0.1, 0.0005) };
	model.outPos(0, masses div: 2);
	model.load(s);
	SynthDef(\mssParString, { |out = 0| Out.ar(out, MSS1D.ar(model, numOutputs: 1) * 0.1) }).add;
	s.sync;
	group = ParGroup(s);
	num.do { |i| Synth(\mssParString, [\out, i % 2], group) };
	s.sync;
	3.wait;
	before = cpuOf.();
	seconds.asInteger.do { 1.wait; loads.add(s.avgCPU) };
	after = cpuOf.();
	"threads % load % thread_cpu %".format(threads, loads.copy.sort[loads.size div: 2],
		(after.keep(before.size) - before).select { |x| x > 0.05 }.sort.reverse.round(0.01)).postln;
	s.quit;
	1.wait;
	0.exit;
};
)
