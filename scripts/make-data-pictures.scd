// Makes the pictures of the MSS Guide's "Sound synthesis: many-element" and "Visual
// synthesis" sections (HelpSource/Guides/images), from MSS renders drawn by the library:
//   mss_guide-voices.png  the 20 voices of a web (examples/voices_many_elements.scd's
//                         model): each mass's speed over 4 s, one row per voice, the
//                         brightness its loudness; below, the sum of the voices' levels
//   mss_guide-view.png    four frames of a ring (examples/view_ring_frames.scd's model)
//                         drawn by MSSView from the state recorded during an NRT render
// usage: scripts/sclang-run scripts/make-data-pictures.scd [OUTPUT_DIR]
// (tests/guides/check_pictures.py runs it and compares with the committed pictures)
(
var dir = thisProcess.argv[0] ?? { "MSS_SOURCE_DIR".getenv +/+ "HelpSource/Guides/images" };
// renders func (the model's state recorded every `every` blocks); returns the frames
var record = { |func, model, duration, every|
	var tmp = PathName.tmp +/+ "mss-data-%".format(1000000.rand), cond = Condition.new, frames;
	MSSRender.nrt(tmp ++ ".wav", func, model, duration, state: (path: tmp ++ "-state.wav", every: every),
		action: { cond.unhang });
	cond.hang;
	frames = MSSView.readFrames(tmp ++ "-state.wav").reject { |f| f.every(_ == 0) };
	[tmp ++ ".wav", tmp ++ "-state.wav"].do { |p| if(File.exists(p)) { File.delete(p) } };
	frames
};
var caption = { |text, x, y| Pen.stringAtPoint(text, x @ y, Font.sansSerif(11), Color.gray(0.25)) };
{
	var n = 20, web, frames, seen, image, w = 640, h = 300, rows, level, peak;
	File.mkdir(dir);

	// many-element: the web, kicked as in the example; its speeds per block (the slots)
	web = MSSModel(2).ring(n, mass: 1, k: 0.004, d: 0.00002, group: \rim);
	web.addMass(0, [0, 0]);
	n.do { |i| web.addLink(i, n, 0.0005, 0.00001, group: \spoke) };
	web.inForce(0, 0, 1); web.inForce(1, n div: 2, 1);
	web.readout(\speed, \vel, \all, out: false);
	frames = record.({
		var kicks = [Impulse.ar(0.8, 0.9), Impulse.ar(0.6, 0.3)].collect { |d| Decay2.ar(d, 0.001, 0.01) * 0.02 };
		K2A.ar(A2K.kr(MSS2D.ar(web, kicks, numOutputs: 1)))
	}, web, 4, 4);
	// one row per mass: its speed's envelope (the largest of every 10 frames: the speed
	// itself oscillates at audio frequencies)
	rows = frames.flop.keep(n).collect { |row| row.clump(10).collect(_.maxItem) };
	level = rows.flop.collect(_.sum);
	peak = rows.flat.maxItem.max(1e-12);
	image = Image.new(w, h);
	image.draw {
		var left = 40, top = 24, gridW = w - 60, gridH = 200, cellH = gridH / n, cellW = gridW / level.size;
		Pen.fillColor = Color.white; Pen.fillRect(Rect(0, 0, w, h));
		caption.("one voice per mass: its speed (brightness), 4 s", left, 6);
		rows.do { |row, i|
			row.do { |v, k|
				Pen.fillColor = MSSMembrane.colorFor((v / peak).sqrt); // black, blue, orange, white
				Pen.fillRect(Rect(left + (k * cellW), top + (i * cellH), cellW.ceil, cellH.ceil));
			}
		};
		caption.("1", 24, top); caption.(n.asString, 18, top + gridH - 14);
		caption.("the sum of the levels", left, top + gridH + 8);
		Pen.strokeColor = Color(0.1, 0.3, 0.8); Pen.width = 1.5;
		level.do { |v, k|
			var pt = (left + (k * cellW)) @ (h - 8 - (v / level.maxItem.max(1e-12) * 50));
			if(k == 0) { Pen.moveTo(pt) } { Pen.lineTo(pt) };
		};
		Pen.stroke;
	};
	image.write(dir +/+ "mss_guide-voices.png", "png");
	image.free;
	(dir +/+ "mss_guide-voices.png").postln;

	// visual: the ring, four moments of its first 2 s, on one scale
	seen = MSSModel(2).ring(24, mass: 1, k: 0.02, d: 0.0001);
	seen.masses[0][\v] = [0.02, 0.006];
	seen.viewReadout;
	seen.readout(\speed, \vel, out: false);
	frames = record.({ K2A.ar(MSS2D.kr(seen, numOutputs: 1)) }, seen, 2, 25);
	frames = [0, 0.33, 0.66, 1].collect { |f| frames[(f * (frames.size - 1)).round.asInteger] };
	image = Image.new(w, 200);
	image.draw {
		var v = MSSView(seen).colorBy_(\speed).colorRange_([0, 0.03]), all;
		all = frames.collect { |f| v.state = f; v.positions }.flatten(1);
		v.range = [all.flop.collect(_.minItem) - 0.1, all.flop.collect(_.maxItem) + 0.1]; // one scale for all
		Pen.fillColor = Color.white; Pen.fillRect(Rect(0, 0, w, 200));
		frames.do { |f, k|
			Pen.push;
			Pen.translate(k * (w / 4), 0);
			v.state = f;
			v.draw(w / 4, 180);
			Pen.pop;
			caption.("t = % s".format((k * 0.66).round(0.01)), (k * (w / 4)) + 60, 182);
		};
	};
	image.write(dir +/+ "mss_guide-view.png", "png");
	image.free;
	(dir +/+ "mss_guide-view.png").postln;
	0.exit;
}.fork(AppClock); // Qt images only on the application thread
)
