// Pictures: plotPNG writes a PNG that shows the structure (not a blank image).
TestMSSModelPlot : UnitTest {
	// pixels that are not the background, and the image
	*inkOf { |path|
		var image = Image.open(path), count = 0, bg = MSSModel.plotColors[\background];
		(0, 2 .. image.width - 1).do { |x| (0, 2 .. image.height - 1).do { |y|
			var c = image.getColor(x, y);
			if((c.red - bg.red).abs + (c.green - bg.green).abs + (c.blue - bg.blue).abs > 0.1) { count = count + 1 }
		} };
		^[count, image]
	}

	*near { |c, d| ^((c.red - d.red).abs + (c.green - d.green).abs + (c.blue - d.blue).abs) < 0.15 }

	// some pixel within 1 of (x, y) has colour d (lines are antialiased)
	*nearAround { |image, point, d|
		var p = point.round.asInteger;
		^[-1, 0, 1].any { |dx| [-1, 0, 1].any { |dy| this.near(image.getColor(p[0] + dx, p[1] + dy), d) } }
	}

	test_2d_string_png_shows_masses_and_links {
		var m = MSSModel(2), path = PathName.tmp +/+ "mss-plot-%.png".format(1000000.rand), ink, image, pts, colors = MSSModel.plotColors;
		m.addMass(0, [0, 0]);
		8.do { |i| m.addMass(1, [i + 1, sin((i + 1) * pi / 9)]) };
		m.addMass(0, [9, 0]);
		9.do { |i| m.addLink(i, i + 1, 0.1, 0, group: \string) };
		m.plotPNG(path, 200, 120);
		this.assert(File.exists(path), "the PNG is written");
		#ink, image = this.class.inkOf(path);
		this.assertEquals([image.width, image.height], [200, 120], "its size");
		this.assert(ink > 60, "it is not blank (% inked pixels of a quarter sample)".format(ink));
		pts = m.plotPoints(200, 120);
		this.assert(this.class.near(image.getColor(*pts[4].round.asInteger), colors[\mass]), "a mobile mass has the mass colour");
		this.assert(this.class.near(image.getColor(*pts[0].round.asInteger), colors[\fixed]), "a fixed mass has the fixed colour");
		this.assert(this.class.nearAround(image, (pts[4] + pts[5]) / 2, colors[\groups][0]),
			"a link of the first group has the first group colour");
		image.free;
		File.delete(path);
	}

	test_1d_and_3d_png {
		var one = MSSTestUtil.oscillatorModel(0.1), three = MSSModel(3), path = PathName.tmp +/+ "mss-plot-%.png".format(1000000.rand), ink, image;
		one.plot(path: path, width: 100, height: 80);
		#ink, image = this.class.inkOf(path);
		this.assert(ink > 5, "1D: drawn (%)".format(ink));
		image.free;
		4.do { |i| three.addMass(1 + i, [i % 2, i div: 2, i * 0.5]) };
		three.addLink(0, 1, 0.1); three.addLink(1, 2, 0.1); three.addNLLink(2, 3, 0.1);
		three.plotPNG(path, 100, 80);
		#ink, image = this.class.inkOf(path);
		this.assert(ink > 20, "3D: drawn (%)".format(ink));
		this.assertEquals(three.plotPoints(100, 80).size, 4, "3D: projected points");
		image.free;
		File.delete(path);
	}
}
