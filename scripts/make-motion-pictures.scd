// Makes the time-series pictures of the guide "MSS Guide" (HelpSource/Guides/images):
//   mss_guide-motion.png       a linear ramp and a mass-spring movement to the same target:
//                              position, speed and acceleration (the guide's "Motivations")
//   mss_guide-instability.png  the oscillator just below and just above K/M = 4
// Each curve is rendered by MSS itself (MSS1D in NRT) and drawn with Pen offscreen.
// usage: scripts/sclang-run scripts/make-motion-pictures.scd [OUTPUT_DIR]
(
var dir = thisProcess.argv[0] ?? { "MSS_SOURCE_DIR".getenv +/+ "HelpSource/Guides/images" };
var render = { |func, models, duration, numChannels|
	var path = PathName.tmp +/+ "mss-guide-%.wav".format(1000000.rand), cond = Condition.new, data;
	MSSRender.nrt(path, func, models, duration, numChannels: numChannels, action: { cond.unhang });
	cond.hang;
	data = SoundFile.use(path, { |f|
		var d = FloatArray.newClear(f.numFrames * f.numChannels); f.readData(d); d });
	File.delete(path);
	data.unlace(numChannels)
};
// panels: [[title, [[label, values, colour], ...]], ...], stacked from the top
var plot = { |path, panels, xLabel, width = 640, panelHeight = 150|
	var margin = 40, height = panels.size * panelHeight + 20, image = Image.new(width, height);
	image.draw {
		Pen.fillColor = Color.white; Pen.fillRect(Rect(0, 0, width, height));
		panels.do { |panel, p|
			var title = p * panelHeight + 6, top = title + 18, h = panelHeight - 44, w = width - (2 * margin);
			var all = panel[1].collect(_[1]).flat, lo = all.minItem, hi = all.maxItem, span;
			span = (hi - lo).max(1e-9); lo = lo - (0.08 * span); hi = hi + (0.08 * span);
			Pen.strokeColor = Color.gray(0.6); Pen.width = 1;
			Pen.strokeRect(Rect(margin, top, w, h));
			if(lo < 0 and: { hi > 0 }) { // the zero line
				var y0 = top + h - ((0 - lo) / (hi - lo) * h);
				Pen.strokeColor = Color.gray(0.85); Pen.line(margin @ y0, (margin + w) @ y0); Pen.stroke;
			};
			Pen.stringAtPoint(panel[0], margin @ title, Font.sansSerif(12, true), Color.black);
			panel[1].do { |curve, c|
				var values = curve[1], n = values.size;
				Pen.strokeColor = curve[2]; Pen.width = 2;
				values.do { |v, i|
					var pt = (margin + (i / (n - 1) * w)) @ (top + h - ((v - lo) / (hi - lo) * h));
					if(i == 0) { Pen.moveTo(pt) } { Pen.lineTo(pt) };
				};
				Pen.stroke;
				if(panel[1].size > 1) { // a legend
					Pen.stringAtPoint(curve[0], (margin + w - (110 * (c + 1))) @ title, Font.sansSerif(11), curve[2]) };
			};
			if(p == (panels.size - 1)) {
				Pen.stringAtPoint(xLabel, (margin + (w / 2) - 50) @ (top + h + 4), Font.sansSerif(11), Color.gray(0.3));
			};
		};
	};
	image.write(path, "png");
	image.free;
	path.postln;
};
{
	var blue = Color(0.1, 0.3, 0.8), red = Color(0.8, 0.2, 0.1), m, y, diff, pos, speed, ramp;
	File.mkdir(dir);
	// At 0.1 s the fixed mass jumps to 1; the mobile mass follows through the link
	// (K = 0.001, D = 0.02 per control block: about 3.8 Hz, damping ratio 0.32).
	// The ramp goes from 0 to 1 in 0.3 s. One value per control block (.kr).
	m = MSSModel.fromPmpd(1, [[\mass, 0, 0], [\mass, 1, 0], [\link, 0, 1, 0.001, 0.02],
		[\inPos, 0, 0, 1], [\outPos, 0, 1, 1], [\outSpeed, 1, 1, 1]]);
	y = render.({
		var target = EnvGen.kr(Env([0, 0, 1], [0.1, 0]));
		K2A.ar(MSS1D.kr(m, [target]) ++ [EnvGen.kr(Env([0, 0, 1], [0.1, 0.3]))])
	}, m, 1.6, 3).collect { |ch| ch.select { |x, i| i % 64 == 0 }.keep(1125) }; // 1.5 s (the synth ends at 1.6)
	diff = { |v| v.differentiate.drop(1) }; // per control block, as the model's speed
	pos = y[0]; speed = y[1]; ramp = y[2];
	plot.(dir +/+ "mss_guide-motion.png", [
		["position", [["linear ramp", ramp, red], ["mass-spring", pos, blue]]],
		["speed", [["linear ramp", diff.(ramp), red], ["mass-spring", speed.drop(1), blue]]],
		["acceleration", [["linear ramp", diff.(diff.(ramp)), red], ["mass-spring", diff.(speed), blue]]]
	], "time: 0 to 1.5 s");
	// The pmpd step's oscillator is stable for K/M < 4 only.
	y = [3.99, 4.01].collect { |k|
		var osc = MSSModel.fromPmpd(1, [[\mass, 0, 0], [\mass, 1, 1], [\link, 0, 1, k, 0], [\outPos, 0, 1, 1]]);
		render.({ MSS1D.ar(osc) }, osc, 0.01, 1)[0].keep(80)
	};
	plot.(dir +/+ "mss_guide-instability.png", [
		["K/M = 3.99: stable (just below the Nyquist frequency: it beats)", [["position", y[0], blue]]],
		["K/M = 4.01: unstable (the amplitude grows 10 % every step)", [["position", y[1], red]]]
	], "80 steps (samples)");
	0.exit;
}.fork(AppClock); // Qt images only on the application thread
)
