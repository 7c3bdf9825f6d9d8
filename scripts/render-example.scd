// Renders one example file offline: MSSRender.play inside it renders to the output path.
(
var args = thisProcess.argv;
var done = false;
MSSRender.outputPath = args[1];
MSSRender.onDone = { |ok|
	if(ok) { ("rendered " ++ args[1]).postln; 0.exit } { "render failed".postln; 1.exit }
};
try {
	thisProcess.interpreter.executeFile(args[0]);
} { |e|
	e.reportError;
	1.exit;
};
// an example that never calls MSSRender.play cannot be rendered
AppClock.sched(120, { "example did not render within 120 s".postln; 1.exit });
)
