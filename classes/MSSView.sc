// MSSView: draws a model's masses and links as they move. The state comes from the
// model's readout slots (a state Buffer written by the network UGen every block):
// positions from the readouts that MSSModel:viewReadout declares (\viewX, \viewY,
// \viewZ), colour and size from any per-mass readout. Live, it polls the Buffer at
// screen rate on a realtime server; offscreen, it writes PNG snapshots and numbered
// frame sequences, also from a state recorded during an NRT render (MSSRender state:).

MSSView {
	var <model, <window, <userView, <state, <positions;
	// colorBy / sizeBy: a readout name (one value per mass), or nil (plot's colours, sizes
	// by mass). colorMap: { |value, t, i| Color } (t: value scaled into 0..1 by colorRange;
	// default blue (low) to red (high)); colorRange / sizeRange: [lo, hi] of the values
	// (nil: the frame's own); radii: [smallest, largest] radius in pixels.
	var <>colorBy, <>sizeBy, <>colorMap, <>colorRange, <>sizeRange, <>radii;
	// range: nil fits every frame; or [[xlo, ylo], [xhi, yhi]] in model space (MSSModel.plotPoints).
	// trail: how many earlier positions to draw behind each mass (0: none).
	var <>range, <>trail = 0, <>drawLinks = true;
	var history, poller;
	// why polling stopped by itself (nil: it did not)
	var <stopMessage;

	*new { |model, parent, bounds|
		^super.new.init(model, parent, bounds)
	}

	init { |argModel, parent, bounds|
		model = argModel;
		radii = [2, 8];
		history = [];
		positions = model.masses.collect { |m| m[\x] };
		if(parent.notNil) { this.prMakeView(parent, bounds ?? { parent.bounds.moveTo(0, 0) }) };
	}

	// A window holding the view (made if needed). Returns this.
	front { |bounds, name|
		if(window.isNil) {
			bounds = bounds ?? { Rect(100, 100, 480, 360) };
			window = Window(name ? model.asString, bounds);
			this.prMakeView(window, window.view.bounds);
			window.onClose = { this.stop };
		};
		window.front;
	}

	// Sets the state from readout slot values (an Array or FloatArray, as the state
	// Buffer holds them) and redraws.
	state_ { |slots|
		state = slots;
		positions = this.prPositions(slots);
		if(trail > 0) { history = history.add(positions).keep(trail.neg) } { history = [] };
		userView !? { |v| { if(v.isClosed.not) { v.refresh } }.defer };
	}

	// Polls the state Buffer (default the model's stateBuffer) fps times a second on a
	// realtime server and redraws. Returns this; stop ends it.
	poll { |buffer, fps = 25|
		var n = model.numSlots;
		buffer = buffer ? model.stateBuffer;
		if(buffer.isNil) { Error("MSSView.poll: no state Buffer (model.allocState(server) makes one)").throw };
		this.stop;
		stopMessage = nil;
		poller = Routine {
			// a freed Buffer (its bufnum nil) ends the polling, with one message
			while { buffer.bufnum.notNil } {
				buffer.getn(0, n, { |values| this.state = values });
				fps.reciprocal.wait;
			};
			stopMessage = "MSSView: the state Buffer was freed: polling stopped (poll again with a new one, e.g. from model.allocState(server))";
			stopMessage.postln;
			poller = nil;
		}.play(AppClock);
	}

	stop { poller !? { |p| p.stop }; poller = nil }

	isPolling { ^poller.notNil }

	// Draws the current state into a PNG file. Returns the path.
	writePNG { |path, width = 480, height = 360|
		var image = Image.new(width, height);
		image.draw { this.draw(width, height) };
		path = path.standardizePath;
		image.write(path, "png");
		image.free;
		^path
	}

	// Draws each state of frames (an Array of slot arrays) into dir/prefix_00000.png ...
	// Returns the paths.
	writeFrames { |dir, frames, width = 480, height = 360, prefix = "frame"|
		dir = dir.standardizePath;
		File.mkdir(dir);
		^frames.collect { |slots, k|
			this.state = slots;
			this.writePNG(dir +/+ "%_%.png".format(prefix, k.asStringToBase(10, 5)), width, height)
		}
	}

	// The frames of a state file recorded during an NRT render (MSSRender.nrt state:),
	// every step-th of them (an Array of slot arrays).
	*readFrames { |path, step = 1|
		var file = SoundFile.openRead(path.standardizePath), data, frames;
		if(file.isNil) { Error("MSSView: cannot read state file %".format(path)).throw };
		data = FloatArray.newClear(file.numFrames * file.numChannels);
		file.readData(data);
		file.close;
		frames = data.clump(file.numChannels);
		^(0, step .. frames.size - 1).collect { |k| frames[k] }
	}

	// Draws the current state with Pen into a width x height area (for UserView or Image).
	draw { |width, height|
		var r = range, trails;
		if(trail > 0 and: { history.size > 1 }) {
			r = r ?? { this.prRangeOf(history) }; // one scale for the trails and the masses
			trails = history.collect { |p| model.plotPoints(width, height, p, r) }.flop;
		};
		model.prDrawNetwork(model.plotPoints(width, height, positions, r), width, height,
			this.prColors, this.prRadii, trails, drawLinks);
	}

	// ---- private ----

	prMakeView { |parent, bounds|
		userView = UserView(parent, bounds).resize_(5);
		userView.drawFunc = { |v| this.draw(v.bounds.width, v.bounds.height) };
		userView.background = MSSModel.plotColors[\background];
	}

	// positions of every mass from the view readouts (masses not read keep their last)
	prPositions { |slots|
		var pos = positions.collect(_.copy), names = [\viewX, \viewY, \viewZ].keep(model.dim);
		names.do { |name, axis|
			var r = model.readouts.detect { |e| e[\name] == name };
			if(r.notNil) {
				model.readoutSlots(name).do { |slot, k| pos[r[\indices][k]][axis] = slots[slot] ? 0 }
			}
		};
		^pos
	}

	// one value per mass from a readout (nil where it does not read)
	prValues { |name|
		var r = model.readouts.detect { |e| e[\name] == name.asSymbol }, values = nil ! model.numMasses;
		if(r.isNil or: { state.isNil }) { ^nil };
		model.readoutSlots(name).do { |slot, k| values[r[\indices][k]] = state[slot] };
		^values
	}

	prScaled { |values, valueRange|
		var lo, hi, known = values.select(_.notNil);
		if(known.isEmpty) { ^values };
		#lo, hi = valueRange ?? { [known.minItem, known.maxItem] };
		^values.collect { |v| v !? { ((v - lo) / (hi - lo).max(1e-12)).clip(0, 1) } }
	}

	prColors {
		var values = colorBy !? { this.prValues(colorBy) }, t;
		if(values.isNil) { ^nil };
		t = this.prScaled(values, colorRange);
		^values.collect { |v, i|
			if(v.isNil) { MSSModel.plotColors[\mass] } {
				colorMap !? { |f| f.value(v, t[i], i) } ?? { Color.hsv(0.66 * (1 - t[i]), 0.85, 0.9) }
			}
		}
	}

	prRadii {
		var values = sizeBy !? { this.prValues(sizeBy) }, t;
		if(values.isNil) { ^nil };
		t = this.prScaled(values, sizeRange);
		^t.collect { |x| radii[0] + ((x ? 0) * (radii[1] - radii[0])) }
	}

	// the range fitting several frames of positions
	prRangeOf { |frames|
		var pts = frames.collect { |p| model.prProject(p) }.flatten(1);
		var lo = [pts.collect(_[0]).minItem, pts.collect(_[1]).minItem];
		var hi = [pts.collect(_[0]).maxItem, pts.collect(_[1]).maxItem];
		if(model.dim == 1) { lo[1] = lo[1].min(-1); hi[1] = hi[1].max(1) };
		^[lo, hi]
	}
}

+ MSSModel {
	// Declares the readouts MSSView draws positions from: \viewX, \viewY (and \viewZ) of
	// the elements (default all masses), into the slots only. Returns the model.
	viewReadout { |elements = \all|
		[\viewX, \viewY, \viewZ].keep(dim).do { |name, axis|
			if(readouts.any { |r| r[\name] == name }) { this.removeReadout(name) };
			this.readout(name, \pos, elements, axis, out: false, slots: true)
		};
	}
}
