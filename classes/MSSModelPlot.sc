// Pictures of a model's topology: model.plot opens a Qt window, model.plotPNG (or
// plot(path: ...)) writes the same drawing to a PNG (works headless, offscreen).
// Layout: 2D models at their positions (y up); 3D models in an oblique projection
// (x + z/2 cos 30°, y + z/2 sin 30°); 1D models with the masses along X in index order and
// their displacement (position) on Y, except 1D membranes and lattices, drawn on their grid. Mobile masses: dark blue dots, area in proportion to
// the mass; fixed masses (M <= 0): red squares; links: coloured by group (first group a
// link belongs to; ungrouped links grey); NLlinks: orange.

+ MSSModel {
	*plotColors {
		^(background: Color.white, mass: Color(0.1, 0.2, 0.6), fixed: Color(0.85, 0.1, 0.1),
			link: Color.grey(0.55), nlLink: Color(1, 0.55, 0),
			groups: [Color(0.0, 0.6, 0.3), Color(0.6, 0.2, 0.7), Color(0.0, 0.55, 0.8), Color(0.7, 0.5, 0.0),
				Color(0.9, 0.3, 0.5), Color(0.3, 0.3, 0.3)])
	}

	// Opens a window with the drawing (path: writes a PNG instead). Returns the Window
	// (or the model when writing).
	plot { |path, width = 480, height = 360, name|
		var window, view;
		if(path.notNil) { ^this.plotPNG(path, width, height) };
		window = Window(name ? this.asString, Rect(100, 100, width, height));
		view = UserView(window, window.view.bounds).resize_(5);
		view.drawFunc = { |v| this.prPlotDraw(v.bounds.width, v.bounds.height) };
		^window.front
	}

	// Writes the drawing as a PNG of width x height pixels. Returns the model.
	plotPNG { |path, width = 480, height = 360|
		var image = Image.new(width, height);
		image.draw { this.prPlotDraw(width, height) };
		image.write(path.standardizePath, "png");
		image.free;
	}

	// Pixel positions ([x, y] from the top left) of every mass in a drawing of that size.
	// positions: one coordinate Array per mass (default: the model's own, as built;
	// MSSView passes the live state). range: nil (fit the drawing) or [lo, hi], each an
	// [x, y] of the plane drawn (1D: index and position; 3D: the oblique projection).
	plotPoints { |width = 480, height = 360, positions, range|
		var margin = 16, pts, lo, hi, span, scale, offset, grid = false;
		positions = positions ?? { masses.collect { |m| m[\x] } };
		pts = this.prProject(positions);
		if(pts.isEmpty) { ^[] };
		if(dim == 1 and: { this.prPlotGrid(pts, positions) }) { grid = true };
		lo = [pts.collect(_[0]).minItem, pts.collect(_[1]).minItem];
		hi = [pts.collect(_[0]).maxItem, pts.collect(_[1]).maxItem];
		if(range.notNil) { lo = range[0].copy; hi = range[1].copy };
		if(dim == 1 and: { grid.not } and: { range.isNil }) {
			// displacements: a range of at least ±1 around their middle
			span = (hi[1] - lo[1]).max(2);
			lo[1] = ((hi[1] + lo[1]) / 2) - (span / 2); hi[1] = lo[1] + span;
		};
		span = (hi - lo).max(1e-9);
		scale = [(width - (2 * margin)) / span[0], (height - (2 * margin)) / span[1]];
		if(dim > 1 or: grid) { scale = scale.minItem ! 2 };
		if(hi[0] == lo[0]) { scale[0] = 0 };
		offset = [(width - (span[0] * scale[0])) / 2, (height - (span[1] * scale[1])) / 2];
		^pts.collect { |p|
			[offset[0] + ((p[0] - lo[0]) * scale[0]), height - (offset[1] + ((p[1] - lo[1]) * scale[1]))]
		}
	}

	// ---- private ----

	// The plane drawn: 1D [index, position], 2D [x, y], 3D the oblique projection.
	prProject { |positions|
		^positions.collect { |x, i|
			switch(dim,
				1, { [i, x[0]] },
				2, { x.keep(2) },
				3, { [x[0] + (0.5 * cos(pi / 6) * x[2]), x[1] + (0.5 * sin(pi / 6) * x[2])] })
		}
	}

	// 1D membranes and lattices are graphs: draw their masses on the grid they were built
	// on (raster order; a lattice's depth obliquely, as 3D), displaced by their position,
	// and each border mass just outside the mass it holds. True if any grid was found.
	prPlotGrid { |pts, positions|
		var found = false, placed = Set.new;
		(this.tryPerform(\structures) ? []).do { |st|
			var size = st[\size], centre, w, h;
			if([\membrane, \lattice].includes(st[\kind]) and: { size.isArray } and: { size.size >= 2 }) {
				found = true;
				w = size[0]; h = size[1];
				st[\mobile].do { |m, k|
					var x = k % w, y = (k div: w) % h, z = k div: (w * h);
					pts[m] = [x + (0.5 * cos(pi / 6) * z), y + (0.5 * sin(pi / 6) * z) + (0.3 * positions[m][0])];
					placed.add(m);
				};
				centre = [w - 1, h - 1] / 2;
				st[\masses].do { |m|
					var other;
					if(placed.includes(m).not) {
						links.do { |l| if(l[\m1] == m and: { placed.includes(l[\m2]) }) { other = l[\m2] } {
							if(l[\m2] == m and: { placed.includes(l[\m1]) }) { other = l[\m1] } } };
						if(other.notNil) {
							pts[m] = pts[other] + ((pts[other] - centre) / ((pts[other] - centre).squared.sum.sqrt.max(1e-9)) * 0.7);
						}
					}
				};
			}
		};
		^found
	}

	prPlotDraw { |width, height| this.prDrawNetwork(this.plotPoints(width, height), width, height) }

	// The drawing for pixel points pts (one [x, y] per mass): links, then masses.
	// massColors, massRadii: nil (by kind and mass, as plot draws them) or one per mass
	// (MSSView colours and sizes masses by a readout). trails: nil or, per mass, earlier
	// points to draw as a fading line.
	prDrawNetwork { |pts, width, height, massColors, massRadii, trails, drawLinks = true|
		var colors = MSSModel.plotColors, linkColor, maxM;
		var groupNames = groups.keys.asArray.sort.select { |g| groups[g][\links].size > 0 };
		var radius;
		linkColor = Array.fill(links.size, colors[\link]);
		groupNames.do { |g, i| groups[g][\links].do { |j|
			if(linkColor[j] == colors[\link]) { linkColor[j] = colors[\groups].wrapAt(i) }
		} };
		maxM = masses.collect { |m| m[\m] }.maxItem ? 1;
		radius = (min(width, height) / (4 * (masses.size.sqrt.max(1)))).clip(2, 8);
		Pen.fillColor = colors[\background];
		Pen.fillRect(Rect(0, 0, width, height));
		trails.do { |trail, i|
			Pen.width = 1;
			(trail.size - 1).do { |k|
				Pen.strokeColor = (massColors !? { |c| c[i] } ? colors[\mass]).copy.alpha_(0.15 + (0.5 * k / trail.size));
				Pen.line(trail[k].asPoint, trail[k + 1].asPoint);
				Pen.stroke;
			}
		};
		Pen.width = 1.5;
		if(drawLinks) {
			links.do { |l, j|
				Pen.strokeColor = linkColor[j];
				Pen.line(pts[l[\m1]].asPoint, pts[l[\m2]].asPoint);
				Pen.stroke;
			};
			Pen.strokeColor = colors[\nlLink];
			nlLinks.do { |l| Pen.line(pts[l[\m1]].asPoint, pts[l[\m2]].asPoint); Pen.stroke };
		};
		masses.do { |m, i|
			var p = pts[i], r;
			if(m[\m] <= 0) {
				Pen.fillColor = massColors !? { |c| c[i] } ? colors[\fixed];
				r = massRadii !? { |rr| rr[i] } ? radius;
				Pen.fillRect(Rect.aboutPoint(p.asPoint, r, r));
			} {
				r = massRadii !? { |rr| rr[i] } ?? { radius * (m[\m] / maxM.max(1e-30)).sqrt.max(0.35) };
				Pen.fillColor = massColors !? { |c| c[i] } ? colors[\mass];
				Pen.fillOval(Rect.aboutPoint(p.asPoint, r, r));
			}
		};
	}
}
