// Makes the pictures of a guide: for every "note:: Picture: ... ::" line, evaluates the
// code block before it (its MSSRender.play renders offline into a scratch file instead of
// playing) and draws the model it left in `m` with MSSModel:plotPNG into images/.
// The note becomes an image:: line. usage: scripts/sclang-run scripts/make-guide-pictures.scd GUIDE.schelp
(
var path = thisProcess.argv[0];
var lines = File.readAllString(path).split($\n);
var dir = path.dirname +/+ "images";
var block = List.new, inCode = false, lastCode, count = 0, out = List.new;
var base = path.basename.splitext[0].toLower;
MSSRender.outputPath = PathName.tmp +/+ "mss-guide-scratch.wav";
MSSRender.onDone = {};
File.mkdir(dir);
lines.do { |line|
	var name, caption;
	case
	{ line.beginsWith("code::") } { inCode = true; block = List.new; out.add(line) }
	{ inCode and: { line == "::" } } { inCode = false; lastCode = block.join("\n"); out.add(line) }
	{ inCode } { block.add(line); out.add(line) }
	{ line.beginsWith("note:: Picture: ") and: { lastCode.notNil } } {
		count = count + 1;
		name = "%-%.png".format(base, count);
		caption = line.drop(16).drop(-3).stripWhiteSpace;
		thisProcess.interpreter.interpret(lastCode);
		thisProcess.interpreter.m.plotPNG(dir +/+ name, 480, 300);
		out.add("image::images/%#%::".format(name, caption.replace("code::", "").replace("::", "")));
	}
	{ out.add(line) };
};
File.use(path, "w") { |f| f.write(out.join("\n")) };
"% pictures".format(count).postln;
AppClock.sched(2, { 0.exit });
)
