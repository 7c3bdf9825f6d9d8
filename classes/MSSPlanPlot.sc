// The planner's front, drawn by the library (issue 18): every candidate a plan evaluated,
// predicted cost (ns per sample) against predicted error (the largest |cents| of the modes
// heard), both on log axes, with the chosen configuration of each plan marked. One plan,
// or several plans of the same model (e.g. loose, medium and strict requests): the points
// are the first plan's candidates, each plan's choice is a ring with its label, and its
// cents request a dotted line. MSSPlan.plotFront opens a Qt window; with a path it writes
// the drawing to a PNG (headless: QT_QPA_PLATFORM=offscreen). bench/bench_plan.scd writes
// bench/plan_front.png with it; the guide MSS Speed and Accuracy shows it.

+ MSSPlan {
	*frontColors {
		^(background: Color.white, axis: Color.grey(0.3), grid: Color.grey(0.88), chosen: Color(0.85, 0.0, 0.0),
			request: Color.grey(0.5), text: Color.black,
			pmpd: Color(0.1, 0.3, 0.8), verlet: Color(0.0, 0.6, 0.3), forestRuth: Color(0.6, 0.2, 0.7),
			implicit: Color(0.9, 0.5, 0.0), modal: Color(0.3, 0.3, 0.3))
	}

	// The points the front plots: one Event per candidate of plan (a plan, or the first of
	// an Array of plans) that is stable and has a frequency error: cost, error (|cents|; 0
	// drawn at the floor, errorFloor), integrator, substeps, precision, modal, numModes.
	*frontPoints { |plans|
		var plan = this.prPlans(plans)[0];
		^plan[\candidates].select { |c| c[\predicted][\stable] and: { c[\predicted][\cents].notNil }
			and: { c[\predicted][\cents].abs < inf } }.collect { |c|
			(cost: c[\cost], error: c[\predicted][\cents].abs, integrator: c[\integrator], substeps: c[\substeps],
				precision: c[\precision], modal: c[\modal], numModes: c[\numModes])
		}
	}

	// The index in frontPoints of a plan's chosen configuration (nil: not on the front).
	*frontChosen { |plan, points|
		points = points ?? { this.frontPoints(plan) };
		^points.detectIndex { |p| p[\integrator] == plan[\integrator] and: { p[\substeps] == plan[\substeps] }
			and: { p[\precision] == plan[\precision] } and: { p[\modal] == plan[\modal] } }
	}

	*errorFloor { ^1e-6 }

	// The drawing's mapping: (plot: the plotting Rect, xRange, yRange (decades, log10),
	// toPixel: { |cost, error| Point }).
	*frontLayout { |plans, width = 640, height = 420|
		var pts = this.frontPoints(plans), floor = this.errorFloor, xs, ys, xr, yr, plot;
		xs = pts.collect { |p| log10(p[\cost].max(1e-3)) };
		ys = pts.collect { |p| log10(p[\error].max(floor)) };
		this.prPlans(plans).do { |p| p[\request][\cents] !? { |c| ys = ys.add(log10(c.max(floor))) } };
		if(xs.isEmpty) { xs = [0, 1]; ys = [0, 1] };
		xr = [xs.minItem.floor, xs.maxItem.ceil]; if(xr[1] <= xr[0]) { xr[1] = xr[0] + 1 };
		yr = [ys.minItem.floor, ys.maxItem.ceil]; if(yr[1] <= yr[0]) { yr[1] = yr[0] + 1 };
		plot = Rect(64, 30, width - 64 - 150, height - 30 - 46);
		^(plot: plot, xRange: xr, yRange: yr, toPixel: { |cost, error|
			Point(plot.left + ((log10(cost.max(1e-3)) - xr[0]) / (xr[1] - xr[0]) * plot.width),
				plot.bottom - ((log10(error.max(floor)) - yr[0]) / (yr[1] - yr[0]) * plot.height))
		})
	}

	// Opens a window with the front (path: writes a PNG of width x height instead).
	// plans: a plan (MSSModel.plan, MSSString.plan, ...) or an Array of plans of the same
	// model; labels: one String per plan (default: its request). Returns the Window, or
	// the path when writing.
	*plotFront { |plans, path, width = 640, height = 420, labels, title|
		var window;
		plans = this.prPlans(plans);
		if(path.notNil) {
			var image = Image.new(width, height);
			image.draw { this.prDrawFront(plans, width, height, labels, title) };
			image.write(path.standardizePath, "png");
			image.free;
			^path
		};
		window = Window(title ? "MSSPlan front", Rect(100, 100, width, height));
		UserView(window, window.view.bounds).resize_(5).drawFunc = { |v|
			this.prDrawFront(plans, v.bounds.width, v.bounds.height, labels, title) };
		^window.front
	}

	*prPlans { |plans|
		plans = if(plans.isKindOf(Dictionary)) { [plans] } { plans.asArray };
		if(plans.isEmpty or: { plans.any { |p| p.isKindOf(Dictionary).not or: { p[\candidates].isNil } } }) {
			Error("MSSPlan.plotFront: give a plan (MSSModel.plan) or an Array of plans").throw
		};
		^plans
	}

	*prDrawFront { |plans, width, height, labels, title|
		var colors = this.frontColors, lay = this.frontLayout(plans, width, height), plot = lay[\plot];
		var pts = this.frontPoints(plans), font = Font.sansSerif(10), small = Font.sansSerif(9);
		var xr = lay[\xRange], yr = lay[\yRange], px = lay[\toPixel], seen = IdentitySet.new;
		Pen.fillColor = colors[\background];
		Pen.fillRect(Rect(0, 0, width, height));
		// grid and decades
		(xr[0] .. xr[1]).do { |d|
			var x = px.(10 ** d, 1).x;
			Pen.strokeColor = colors[\grid]; Pen.width = 1;
			Pen.line(Point(x, plot.top), Point(x, plot.bottom)); Pen.stroke;
			Pen.stringAtPoint(if(d >= 0) { (10 ** d).asInteger.asString } { "1e%".format(d.asInteger) }, Point(x - 10, plot.bottom + 4), small, colors[\text]);
		};
		(yr[0] .. yr[1]).do { |d|
			var y = px.(1, 10 ** d).y;
			Pen.strokeColor = colors[\grid]; Pen.width = 1;
			Pen.line(Point(plot.left, y), Point(plot.right, y)); Pen.stroke;
			Pen.stringAtPoint(if(d.asInteger == d) { "1e%".format(d.asInteger) } { (10 ** d).asString },
				Point(4, y - 7), small, colors[\text]);
		};
		Pen.strokeColor = colors[\axis]; Pen.width = 1;
		Pen.strokeRect(plot);
		Pen.stringAtPoint("predicted cost, ns per sample", Point(plot.left + (plot.width / 2) - 80, height - 22), font, colors[\text]);
		Pen.stringAtPoint("|cents| (largest mode error, predicted)", Point(4, 8), font, colors[\text]);
		title !? { Pen.stringAtPoint(title, Point(plot.left + 200, 8), font, colors[\text]) };
		// the requests
		plans.do { |p|
			p[\request][\cents] !? { |c|
				var y = px.(1, c).y;
				Pen.strokeColor = colors[\request]; Pen.width = 1;
				Pen.lineDash = FloatArray[3, 3];
				Pen.line(Point(plot.left, y), Point(plot.right, y)); Pen.stroke;
				Pen.lineDash = FloatArray[1, 0];
			}
		};
		// the candidates: float hollow, double filled
		pts.do { |p|
			var key = if(p[\modal]) { \modal } { p[\integrator] }, c = px.(p[\cost], p[\error]), r = 3.5;
			var box = Rect(c.x - r, c.y - r, 2 * r, 2 * r);
			seen.add(key);
			Pen.width = 1.2;
			if(p[\precision] == 64) { Pen.fillColor = colors[key]; Pen.fillOval(box) }
				{ Pen.strokeColor = colors[key]; Pen.strokeOval(box) };
		};
		// the plans' choices
		plans.do { |plan, i|
			var k = this.frontChosen(plan, pts), c, label;
			k !? {
				c = px.(pts[k][\cost], pts[k][\error]);
				label = labels !? { labels[i] } ?? { this.prRequestString(plan[\request]) };
				Pen.strokeColor = colors[\chosen]; Pen.width = 2;
				Pen.strokeOval(Rect(c.x - 8, c.y - 8, 16, 16));
				Pen.fillColor = colors[\chosen]; Pen.fillOval(Rect(c.x - 2.5, c.y - 2.5, 5, 5));
				Pen.stringAtPoint(label.asString, Point(c.x + 10, c.y - 16 + (i * 12)), small, colors[\chosen]);
			}
		};
		// legend
		(this.schemes ++ [\modal]).select { |s| seen.includes(s) }.do { |s, i|
			var y = plot.top + 6 + (i * 16), x = plot.right + 14;
			Pen.fillColor = colors[s]; Pen.fillOval(Rect(x, y, 7, 7));
			Pen.strokeColor = colors[s]; Pen.width = 1.2; Pen.strokeOval(Rect(x + 10, y, 7, 7));
			Pen.stringAtPoint(s.asString, Point(x + 22, y - 3), small, colors[\text]);
		};
		Pen.stringAtPoint("filled: double; ring: float", Point(plot.right + 8, plot.top + 100), small, colors[\text]);
		Pen.strokeColor = colors[\chosen]; Pen.width = 2;
		Pen.strokeOval(Rect(plot.right + 12, plot.top + 118, 12, 12));
		Pen.stringAtPoint("the plan", Point(plot.right + 30, plot.top + 117), small, colors[\chosen]);
	}
}
