// Every code block of the guides (HelpSource/Guides/*.schelp) that plays with
// MSSRender.play or MSSRender.playPattern is run with MSSRender.outputPath set, so it
// renders offline: it must compile, run, and give a finite sound that is not silent and
// not far beyond full scale. args: GUIDE.schelp ... (default: every guide)
(
var paths = thisProcess.argv.copy;
var failed = 0, passed = 0;
var check = { |ok, what| if(ok) { passed = passed + 1 } { failed = failed + 1; ("FAIL: " ++ what).postln } };
if(paths.isEmpty) { paths = ("MSS_SOURCE_DIR".getenv +/+ "HelpSource/Guides/*.schelp").pathMatch };
fork({
	paths.do { |path|
		var blocks = List.new, block, inCode = false;
		File.readAllString(path).split($\n).do { |line|
			case
			{ inCode.not and: { line.stripWhiteSpace == "code::" } } { inCode = true; block = List.new }
			{ inCode and: { line.stripWhiteSpace == "::" } } { inCode = false; blocks.add(block.join("\n")) }
			{ inCode } { block.add(line) };
		};
		blocks.select { |code| code.contains("MSSRender.play") }.do { |code, i|
			var out = PathName.tmp +/+ "mss-guide-block-%.wav".format(1000000.rand);
			var cond = Condition.new, done = false, what = "% block % (%)".format(path.basename, i, code.keep(60).replace("\n", " "));
			var func = try { thisProcess.interpreter.compile(code) } { nil };
			MSSRender.outputPath = out;
			MSSRender.onDone = { |ok| done = ok; cond.unhang };
			if(func.isNil) { check.(false, what ++ ": does not compile") } {
				if(try { func.value; true } { |e| e.errorString.postln; false }) {
					cond.hang;
					if(done.not) { check.(false, what ++ ": did not render") } {
						var file = SoundFile.openRead(out), data = FloatArray.newClear(file.numFrames * file.numChannels), peak;
						file.readData(data); file.close; File.delete(out);
						peak = data.abs.maxItem;
						check.(data.every { |x| x.isNaN.not and: { x.abs < inf } }, what ++ ": non-finite samples");
						check.(peak > 1e-4, what ++ ": silent (peak %)".format(peak));
						check.(peak < 4, what ++ ": far too loud (peak %)".format(peak));
						"% peak %".format(what, peak.round(0.001)).postln;
					}
				} { check.(false, what ++ ": error when run") }
			}
		};
	};
	"% passed, % failed".format(passed, failed).postln;
	(if(failed == 0) { 0 } { 1 }).exit;
}, AppClock);
)
