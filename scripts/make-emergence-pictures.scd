// Pictures of chdh's emergence instrument (examples/emergence.scd): for each of its three
// force curves, renders the swarm offline with the state recorded (MSSRender state:),
// and draws the arrangement it reaches with MSSView (the last positions as trails,
// masses coloured by speed), the curve in a corner. Checks every picture is drawn (not
// blank, and unlike the others) and exits 1 if not.
// usage: scripts/sclang-run scripts/make-emergence-pictures.scd [DIR [SECONDS]]
//   DIR default HelpSource/Guides/images (mss_emergence-1.png .. -3.png), SECONDS default 8
(
var args = thisProcess.argv;
var dir = args[0] ?? { "MSS_SOURCE_DIR".getenv +/+ "HelpSource/Guides/images" };
var seconds = (args[1] ? "8").asFloat;
var fail = { |text| ("make-emergence-pictures: " ++ text).postln; 1.exit };
~emergenceDefineOnly = true;
thisProcess.interpreter.executeFile("MSS_SOURCE_DIR".getenv +/+ "examples/emergence.scd");
~emergenceDefineOnly = nil;
File.mkdir(dir);
fork({
	var e = ~emergence, paths = List.new, lums = List.new;
	e[\curves].do { |curve, c|
		var m = e[\model].(c), cond = Condition.new, ok = false, frames, view, image, path, lum = List.new;
		var state = PathName.tmp +/+ "mss-emergence-%-%.wav".format(c, 1000000.rand);
		var scratch = PathName.tmp +/+ "mss-emergence-out-%.wav".format(1000000.rand);
		m.viewReadout;
		MSSRender.nrt(scratch, { K2A.ar(MSS2D.kr(m).asArray.first) }, m, seconds, numChannels: 1,
			action: { |success| ok = success; cond.unhang }, state: (path: state, every: 25));
		cond.hang;
		if(ok.not or: { File.exists(state).not }) { fail.("the render of curve % failed".format(c)) };
		frames = MSSView.readFrames(state);
		File.delete(state); File.delete(scratch);
		if(frames.flat.every { |x| x.isNaN.not and: { x.abs < inf } }.not) { fail.("non-finite state") };
		view = MSSView(m).colorBy_(\speed).colorRange_([0, 1e-4]).trail_(16).drawLinks_(false).radii_([2, 3]);
		frames.keep(-16).do { |f| view.state = f }; // the last frames make the trails
		path = dir +/+ "mss_emergence-%.png".format(c + 1);
		image = Image.new(480, 360);
		image.draw {
			var box = Rect(8, 280, 110, 72), lo = curve.minItem.min(0), hi = curve.maxItem.max(0);
			var y = { |v| box.bottom - ((v - lo) / (hi - lo).max(1e-9) * box.height) };
			view.draw(480, 360);
			Pen.strokeColor = Color.grey(0.6); Pen.width = 1;
			Pen.strokeRect(box);
			Pen.line(box.left @ y.(0), box.right @ y.(0)); Pen.stroke; // zero force
			Pen.strokeColor = Color(0.8, 0.3, 0); Pen.width = 1.5;
			curve.doAdjacentPairs { |a, b, j|
				Pen.line((box.left + (j / 31 * box.width)) @ y.(a), (box.left + ((j + 1) / 31 * box.width)) @ y.(b));
			};
			Pen.stroke;
			Pen.stringAtPoint(e[\names][c].asString ++ "  (force vs length)", (box.left + 2) @ (box.top - 14),
				Font.sansSerif(10), Color.grey(0.3));
		};
		image.write(path, "png");
		// the picture's luminance on a grid: not blank, and unlike the others
		(0, 4 .. 479).do { |x| (0, 4 .. 359).do { |yy| var col = image.getColor(x, yy);
			lum.add((0.3 * col.red) + (0.59 * col.green) + (0.11 * col.blue)) } };
		image.free;
		lum = lum.asArray;
		if((lum - lum.mean).squared.mean < 1e-3) { fail.("% is blank".format(path)) };
		lums.add(lum);
		paths.add(path);
		"%: % frames, %".format(e[\names][c], frames.size, path).postln;
	};
	lums.do { |a, i| lums.do { |b, j|
		if(j > i and: { (a - b).abs.mean < 1e-3 }) { fail.("pictures % and % are the same".format(i + 1, j + 1)) }
	} };
	"emergence pictures: %".format(paths.size).postln;
	0.exit;
}, AppClock);
)
