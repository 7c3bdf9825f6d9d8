// MSSScan: scanned synthesis from any 1D model; MSSShapeWriter: the model's shape into a
// Buffer after every update (for Osc, VOsc, BufRd, Shaper...). The server side is
// plugins/MSSScan/MSSScan.cpp (input order mirrored there), the engine
// plugins/engine/mss_scan.hpp.

MSSScan : MultiOutUGen {
	classvar <quantityCodes, <tableCodes, <readCodes, <interpCodes, <exciteCodes, <formatCodes;

	*initClass {
		quantityCodes = (pos: 0, position: 0, vel: 1, velocity: 1, speed: 1, acc: 2, acceleration: 2,
			length: 3, linkLength: 3);
		tableCodes = (shape: 0, ordered: 1, sorted: 1, spectrum: 2);
		readCodes = (forward: 0, backForth: 1, phase: 2);
		interpCodes = (linear: 0, cubic: 1);
		exciteCodes = (hammer: 0, pluck: 1);
		formatCodes = (plain: 0, wavetable: 1, shaper: 2);
	}

	// One scanner per item of the longest of freq (or phase), quantity, table and read
	// (the others wrap); each is one output channel.
	*ar { |model, freq = 220, updateRate = 100, quantity = \pos, table = \shape, read = \forward, phase,
		interp = \cubic, trajectory, trig = 0, exciteType = \hammer, excitePos = 0.5, exciteWidth = 0.2,
		exciteAmp = 0.1, exciteBuf, force = 0, forcePos = 0.5, forceWidth = 0.2, stiff = 1, damp = 0,
		mass = 1, centre = 0, shapeBuf, shapeFormat = \plain, shapeQuantity, shapeTable|
		var signals, quantities, tables, reads, n, scanners, common;
		if(phase.notNil) { signals = phase.asArray; read = \phase } { signals = freq.asArray };
		quantities = quantity.asArray; tables = table.asArray; reads = read.asArray;
		n = [signals.size, quantities.size, tables.size, reads.size].maxItem;
		if(n < 1 or: { n > 256 }) { Error("MSSScan: from 1 to 256 scanners, not %".format(n)).throw };
		scanners = n.collect { |i|
			[this.prCode(quantityCodes, quantities.wrapAt(i), "quantity"),
				this.prCode(tableCodes, tables.wrapAt(i), "table"),
				this.prCode(readCodes, reads.wrapAt(i), "read"), signals.wrapAt(i)]
		};
		common = this.prCommon(model, n, interp, trajectory, exciteType, exciteBuf, shapeBuf, shapeFormat,
			shapeQuantity ? quantities[0], shapeTable ? tables[0], updateRate, trig, excitePos, exciteWidth,
			exciteAmp, force, forcePos, forceWidth, stiff, damp, mass, centre);
		^this.multiNewList(['audio', n, common[0], n] ++ common.drop(1) ++ scanners.flat)
	}

	init { |numOuts ... theInputs|
		inputs = theInputs;
		^this.initOutputs(numOuts, rate)
	}

	// inputs 0..9 and each scanner's quantity, table and read are read once, at the start
	*initTimeInputs { |inputs|
		var n = inputs[1];
		^(0 .. 9) ++ n.collect { |s| [22, 23, 24] + (4 * s) }.flat
	}

	checkInputs {
		this.class.initTimeInputs(inputs).do { |i|
			if(inputs[i].rate != \scalar) {
				^"%: % must be a number (init-time), not a signal".format(this.name, this.class.initTimeName(i))
			}
		};
		^this.checkValidInputs
	}

	// The argument init-time input i comes from (inputs 0..9, then 3 per scanner).
	*initTimeName { |i|
		^if(i < 10) { this.commonInitTimeNames[i] } { #["quantity", "table", "read"][(i - 22) % 4] }
	}

	*commonInitTimeNames {
		^#["model (its buffer)", "the number of scanners", "interp", "trajectory", "exciteType", "exciteBuf",
			"shapeBuf", "shapeFormat", "shapeQuantity", "shapeTable"]
	}

	// ---- shared with MSSShapeWriter ----

	*prCode { |codes, value, what|
		var c = if(value.isInteger) { value } { codes[value.asSymbol] };
		if(c.isNil or: { codes.values.includes(c).not }) {
			Error("%: unknown % %; use one of %".format(this.name, what, value, codes.keys.asArray.sort)).throw
		};
		^c
	}

	*prBuf { |buf, what|
		^case
		{ buf.isNil } { -1 }
		{ buf.isKindOf(Buffer) } { buf.bufnum }
		{ buf.isNumber } { buf }
		{ buf.isKindOf(UGen) and: { buf.rate == \scalar } } { buf } // LocalBuf
		{ buf.isSequenceableCollection and: { what == "trajectory" } } { LocalBuf.newFrom(buf.asArray) }
		{ Error("%: % must be a Buffer, a buffer number or a LocalBuf%, not %".format(this.name, what,
			if(what == "trajectory") { " or an Array of indices" } { "" }, buf)).throw }
	}

	*prModel { |model|
		var bufnum;
		model = model.asMSSModel; // an MSSDef: its current model, in the name's Buffer
		bufnum = model;
		if(model.isKindOf(MSSModel)) {
			if(model.dim != 1) { Error("%: the model is %D; scanning reads 1D models".format(this.name, model.dim)).throw };
			bufnum = model.loadedBufnum(this.name);
		};
		if(bufnum.isKindOf(Buffer)) { bufnum = bufnum.bufnum };
		if(bufnum.isNumber.not) { Error("%: model must be an MSSModel, a Buffer or a buffer number, not %".format(this.name, model)).throw };
		^bufnum
	}

	// inputs 0 and 2..21 (input 1, the number of scanners, is the caller's)
	*prCommon { |model, n, interp, trajectory, exciteType, exciteBuf, shapeBuf, shapeFormat, shapeQuantity,
		shapeTable, updateRate, trig, excitePos, exciteWidth, exciteAmp, force, forcePos, forceWidth, stiff,
		damp, mass, centre|
		^[this.prModel(model)] ++ [
			this.prCode(interpCodes, interp, "interp"), this.prBuf(trajectory, "trajectory"),
			this.prCode(exciteCodes, exciteType, "exciteType"), this.prBuf(exciteBuf, "exciteBuf"),
			this.prBuf(shapeBuf, "shapeBuf"), this.prCode(formatCodes, shapeFormat, "shapeFormat"),
			this.prCode(quantityCodes, shapeQuantity, "shapeQuantity"), this.prCode(tableCodes, shapeTable, "shapeTable"),
			updateRate, trig, excitePos, exciteWidth, exciteAmp, force, forcePos, forceWidth, stiff, damp, mass, centre
		]
	}
}

// Runs a 1D model like MSSScan and writes its shape into a Buffer after every update;
// its output counts the updates made. shapeBuf is the Buffer, as MSSScan's shapeBuf
// (buf, last, is its former name, still accepted).
MSSShapeWriter : UGen {
	*kr { |model, shapeBuf, updateRate = 100, quantity = \pos, table = \shape, format = \plain, interp = \cubic,
		trajectory, trig = 0, exciteType = \hammer, excitePos = 0.5, exciteWidth = 0.2, exciteAmp = 0.1,
		exciteBuf, force = 0, forcePos = 0.5, forceWidth = 0.2, stiff = 1, damp = 0, mass = 1, centre = 0, buf|
		^this.prNew('control', model, shapeBuf ? buf, updateRate, quantity, table, format, interp, trajectory, trig,
			exciteType, excitePos, exciteWidth, exciteAmp, exciteBuf, force, forcePos, forceWidth, stiff, damp,
			mass, centre)
	}

	*ar { |model, shapeBuf, updateRate = 100, quantity = \pos, table = \shape, format = \plain, interp = \cubic,
		trajectory, trig = 0, exciteType = \hammer, excitePos = 0.5, exciteWidth = 0.2, exciteAmp = 0.1,
		exciteBuf, force = 0, forcePos = 0.5, forceWidth = 0.2, stiff = 1, damp = 0, mass = 1, centre = 0, buf|
		^this.prNew('audio', model, shapeBuf ? buf, updateRate, quantity, table, format, interp, trajectory, trig,
			exciteType, excitePos, exciteWidth, exciteAmp, exciteBuf, force, forcePos, forceWidth, stiff, damp,
			mass, centre)
	}

	*prNew { |rate, model, buf, updateRate, quantity, table, format, interp, trajectory, trig, exciteType,
		excitePos, exciteWidth, exciteAmp, exciteBuf, force, forcePos, forceWidth, stiff, damp, mass, centre|
		var common;
		if(buf.isNil) { Error("MSSShapeWriter: give the Buffer to write into").throw };
		common = MSSScan.prCommon(model, 0, interp, trajectory, exciteType, exciteBuf, buf, format, quantity,
			table, updateRate, trig, excitePos, exciteWidth, exciteAmp, force, forcePos, forceWidth, stiff, damp,
			mass, centre);
		^this.multiNewList([rate, common[0], 0] ++ common.drop(1))
	}

	checkInputs {
		(0 .. 9).do { |i|
			if(inputs[i].rate != \scalar) {
				^"%: % must be a number (init-time), not a signal".format(this.name,
					MSSScan.commonInitTimeNames[i].replace("shapeFormat", "format").replace("shapeQuantity", "quantity").replace("shapeTable", "table"))
			}
		};
		^this.checkValidInputs
	}
}
