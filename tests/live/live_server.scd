// Live (realtime) server test: MSSModel.load, MSSController on a playing synth,
// reset and live creation, reload, and the /mss_diverged reply. Needs jackd (dummy driver).
(
var s = Server(\mssLive, NetAddr("127.0.0.1", ("MSS_LIVE_PORT".getenv ? "57300").asInteger));
var passed = 0, failed = 0;
var check = { |ok, what| if(ok) { passed = passed + 1 } { failed = failed + 1; ("FAIL: " ++ what).postln } };
s.options.ugenPluginsPath = ["MSS_BUILD_DIR".getenv +/+ "plugins", "/usr/lib/SuperCollider/plugins"];
s.options.loadDefs = false;
s.options.bindAddress = "127.0.0.1";
fork {
	var m, x, c, bus, value, diverged = false, osc, m2, proxyRead;
	var read = { var v; bus.get { |x| v = x }; s.sync; 0.05.wait; v };
	s.bootSync;
	m = MSSModel.fromPmpd(1, [[\mass, 0, 0], [\mass, 1, 1], [\link, 0, 1, 0.1, 0], [\outPos, 0, 1, 1]]);
	m.load(s);
	check.(m.buffer.numFrames == m.asFloatArray.size, "load allocates the model's size");
	bus = Bus.control(s, 1);
	x = { Out.kr(bus, A2K.kr(MSS1D.ar(m, capacity: 4))) }.play(s);
	0.3.wait;
	value = read.();
	check.(value.abs <= 1.013 and: { value != 1 }, "the loaded oscillator plays (got %)".format(value));

	c = MSSController(x, m);
	c.send(\reset);
	c.send(\mass, 0, 0.7);
	c.send(\outPos, 0, 0, 1);
	0.2.wait;
	value = read.();
	check.((value - 0.7).abs < 1e-6, "reset, then live mass + outPos (got %)".format(value));
	check.(m.numMasses == 1, "the controller keeps the language's model in step");

	c.posX(0, -0.25); // a pmpd message name as a method
	0.2.wait;
	check.((read.() + 0.25).abs < 1e-6, "posX as a controller method");

	// divergence: K/M far above 4 with wide bounds overflows; the UGen mutes and replies
	osc = OSCFunc({ diverged = true }, '/mss_diverged', s.addr);
	c.send(\reset);
	c.send(\min, -1e38); c.send(\max, 1e38);
	c.send(\mass, 0, 0); c.send(\mass, 1, 1);
	c.send(\link, 0, 1, 50, 0);
	c.send(\outPos, 0, 1, 1);
	0.5.wait;
	value = read.();
	check.(diverged, "/mss_diverged reply");
	check.(value == 0, "diverged output muted (got %)".format(value));

	// reload reads the Buffer again: the original oscillator is back
	s.sendMsg(\u_cmd, x.nodeID, c.ugenIndex, \reload);
	0.3.wait;
	value = read.();
	check.(value.abs <= 1.013 and: { value != 0 }, "reload restores the model (got %)".format(value));

	// a NodeProxy (Ndef) plays a model; the controller follows its re-definitions
	Server.default = s;
	m2 = MSSModel.fromPmpd(1, [[\mass, 0, 0], [\mass, 1, 1], [\link, 0, 1, 0.1, 0], [\outPos, 0, 1, 1]]);
	m2.load(s);
	Ndef(\mssLive).fadeTime = 0;
	Ndef(\mssLive, { A2K.kr(MSS1D.ar(m2, capacity: 2)) });
	0.3.wait;
	proxyRead = { var v; Ndef(\mssLive).bus.get { |x| v = x }; s.sync; 0.05.wait; v };
	c = MSSController(Ndef(\mssLive), m2);
	c.send(\reset); c.send(\mass, 0, 0.3); c.send(\outPos, 0, 0, 1);
	0.2.wait;
	value = proxyRead.();
	check.((value - 0.3).abs < 1e-6, "a controller on an Ndef (got %)".format(value));
	Ndef(\mssLive, { A2K.kr(MSS1D.ar(m2, capacity: 2)) * 2 });
	0.3.wait;
	c.send(\reset); c.send(\mass, 0, 0.25); c.send(\outPos, 0, 0, 1);
	0.2.wait;
	value = proxyRead.();
	check.((value - 0.5).abs < 1e-6, "it follows the Ndef's re-definition (got %)".format(value));
	Ndef(\mssLive).clear;

	osc.free;
	x.free;
	s.quit;
	"% passed, % failed".format(passed, failed).postln;
	(if(failed == 0) { 0 } { 1 }).exit;
};
)
