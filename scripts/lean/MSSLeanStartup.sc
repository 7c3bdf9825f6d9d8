// Only for scripts that render in NRT and quit (scripts/sclang-run with MSS_SCLANG_LEAN=1,
// which bin/mss-pmpd sets): sclang's start-up builds the JITLib and pattern system
// SynthDefs for 1 .. 16 channels (SystemSynthDefs, StartUp.add), about 1 s of wall time
// and 0.35 s of CPU on the benchmark machine, before the script's first line. Such a
// script plays no NodeProxy or bus pattern, so one channel's worth is built.
MSSLeanStartup {
	*initClass {
		Class.initClassTree(SystemSynthDefs);
		SystemSynthDefs.numChannels = 1;
	}
}
