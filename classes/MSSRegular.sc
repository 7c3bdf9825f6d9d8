// MSSRegular: what MSSString and MSSMembrane share (not used directly). Their inputs
// have one layout (sizes, loops, mode, borders, numbers of exciters and pickups, stateBuf,
// the 4 parameters, then each exciter and pickup), built by *prNew from the same
// arguments with the same checks (the pr* class methods). The server side is
// plugins/MSSString/MSSString.cpp (input order mirrored there).

MSSRegular : MultiOutUGen {
	classvar <borderCodes, <exciteCodes, <pickupCodes;

	*initClass {
		borderCodes = (fixed: 0, open: 1, free: 1, looped: 2, loop: 2);
		exciteCodes = (force: 0, pos: 1, position: 1);
		pickupCodes = (pos: 0, position: 0, vel: 1, velocity: 1, speed: 1);
	}

	// sizes: [numMasses] (a string) or [width, height] (a membrane), sizeNames their
	// argument names; the rest are the *ar arguments of MSSString and MSSMembrane
	*prNew { |sizes, sizeNames, freq, t60, excite, excitePos, pickupPos, inharm, hfLoss, border, exciteType,
		exciteGate, pickupType, loops, k, d, k2, dg, stateBuf|
		var dims = sizes.size, mode, params, borders, ex, pk;
		sizes.do { |n, i| this.prCheckCount(n, sizeNames[i]) };
		mode = this.prMode(freq, t60, inharm, hfLoss, k, d, k2, dg);
		params = this.prParams(mode, freq, t60, inharm, hfLoss, k, d, k2, dg);
		borders = this.prBorders(border, dims);
		ex = this.prExciters(excite, excitePos, exciteType, exciteGate, dims);
		pk = this.prPickups(pickupPos, pickupType, dims);
		^this.multiNewList(['audio', pk.size] ++ sizes ++ [this.prLoops(loops), mode] ++ borders
			++ [ex.size, pk.size, this.prStateBuf(stateBuf)] ++ params ++ ex.flat ++ pk.flat)
	}

	init { |numOuts ... theInputs|
		inputs = theInputs;
		^this.initOutputs(numOuts, rate)
	}

	checkInputs {
		var names = this.class.initTimeNames(inputs);
		this.class.initTimeInputs(inputs).do { |i, j|
			if(inputs[i].rate != \scalar) {
				^"%: % must be a number (init-time), not a signal".format(this.name, names[j])
			}
		};
		^this.checkValidInputs
	}

	// The argument each init-time input (initTimeInputs, same order) comes from.
	*initTimeNames { |inputs|
		var numFixed = this.initTimeInputs(inputs).size - inputs[this.prCountsIndex] - inputs[this.prCountsIndex + 1];
		var fixed = this.prSizeNames ++ ["loops", "the mode (freq/t60 or k/d)"]
			++ (this.prSizeNames.size * 2).collect { |i| "border" } ++ ["the number of exciters", "the number of pickups", "stateBuf"];
		^fixed.keep(numFixed) ++ (inputs[this.prCountsIndex].collect { "exciteType" }) ++ (inputs[this.prCountsIndex + 1].collect { "pickupType" })
	}

	// params: index of the first of the 4 parameters; every input before it is init-time,
	// and so is the type of every exciter and pickup (the first of its inputs)
	*prInitTimeIndices { |inputs, params, exIndex, pkIndex, exInputs, pkInputs|
		var numEx = inputs[exIndex], numPk = inputs[pkIndex], first = params + 4;
		^(0 .. params - 1) ++ numEx.collect { |e| first + (e * exInputs) }
			++ numPk.collect { |p| first + (numEx * exInputs) + (p * pkInputs) }
	}

	*prCheckCount { |n, what|
		if(n.isInteger.not or: { n < 2 }) {
			Error("%: % must be an Integer of at least 2 (init-time), not %".format(this.name, what, n)).throw
		}
	}

	*prLoops { |loops|
		if(loops.isInteger.not or: { loops < 1 } or: { loops > 1024 }) {
			Error("%: loops must be an Integer from 1 to 1024 (init-time), not %".format(this.name, loops)).throw
		};
		^loops
	}

	*prStateBuf { |buf|
		if(buf.isKindOf(Buffer)) { ^buf.bufnum };
		// a number, or a scalar-rate UGen such as LocalBuf
		if(buf.isNumber.not and: { buf.isKindOf(UGen).not or: { buf.rate != \scalar } }) {
			Error("%: stateBuf must be a Buffer, a buffer number or a LocalBuf (init-time), not %".format(this.name, buf)).throw
		};
		^buf
	}

	// 0: physical units (freq, t60, inharm, hfLoss); 1: per-step coefficients (k, d, k2, dg)
	*prMode { |freq, t60, inharm, hfLoss, k, d, k2, dg|
		var physical = [freq, t60, inharm, hfLoss].any(_.notNil);
		var step = [k, d, k2, dg].any(_.notNil);
		if(physical and: step) {
			Error("%: give either freq, t60, inharm, hfLoss (physical units) or k, d, k2, dg (per-step coefficients), not both".format(this.name)).throw
		};
		^if(step) { 1 } { 0 }
	}

	*prParams { |mode, freq, t60, inharm, hfLoss, k, d, k2, dg|
		^if(mode == 0) { [freq ? 220, t60 ? 2, inharm ? 0, hfLoss ? 0.5] } { [k ? 0.1, d ? 0, k2 ? 0, dg ? 0] }
	}

	// dims 1: [first end, last end]; dims 2: [left, right, first row, last row]
	*prBorders { |border, dims|
		var list = border.asArray, codes;
		codes = list.collect { |b|
			var c = if(b.isInteger) { b } { borderCodes[b.asSymbol] };
			if(c.isNil or: { [0, 1, 2].includes(c).not }) {
				Error("%: unknown border %; use \\fixed, \\open or \\looped".format(this.name, b)).throw
			};
			c
		};
		codes = case
		{ codes.size == 1 } { codes.first ! (2 * dims) }
		{ codes.size == 2 and: { dims == 2 } } { [codes[0], codes[0], codes[1], codes[1]] }
		{ codes.size == (2 * dims) } { codes }
		{ Error("%: border takes 1% or % values, not %".format(this.name, if(dims == 2) { ", 2" } { "" }, 2 * dims, border)).throw };
		codes.clump(2).do { |pair|
			if((pair[0] == 2) != (pair[1] == 2)) {
				Error("%: a looped border must be looped at both ends of its axis (%)".format(this.name, border)).throw
			}
		};
		^codes
	}

	*prPoints { |pos, dims, what|
		var list = pos.asArray;
		if(dims == 1) {
			list.do { |p| if(p.isSequenceableCollection) { Error("%: % takes numbers or signals, not %".format(this.name, what, pos)).throw } };
			^list.collect { |p| [p] }
		};
		if(list.first.isSequenceableCollection.not) { list = [list] };
		list.do { |p|
			if(p.isSequenceableCollection.not or: { p.size != 2 }) {
				Error("%: % takes [x, y] pairs (or an Array of them), not %".format(this.name, what, pos)).throw
			}
		};
		^list
	}

	*prCode { |codes, value, what|
		var c = if(value.isInteger) { value } { codes[value.asSymbol] };
		if(c.isNil or: { [0, 1].includes(c).not }) {
			Error("%: unknown % %; use %".format(this.name, what, value, codes.keys.asArray.sort)).throw
		};
		^c
	}

	// [[type, signal, pos..., gate], ...], one per exciter (the longest argument sets how many)
	*prExciters { |excite, excitePos, exciteType, exciteGate, dims|
		var signals, points, types, gates, n;
		if(excite.isNil) { ^[] };
		signals = excite.asArray;
		points = this.prPoints(excitePos, dims, "excitePos");
		types = exciteType.asArray;
		gates = exciteGate.asArray;
		n = [signals.size, points.size, types.size, gates.size].maxItem;
		if(n > 64) { Error("%: at most 64 exciters, not %".format(this.name, n)).throw };
		^n.collect { |i|
			[this.prCode(exciteCodes, types.wrapAt(i), "exciteType"), signals.wrapAt(i)]
				++ points.wrapAt(i) ++ [gates.wrapAt(i)]
		}
	}

	// [[type, pos...], ...], one per pickup (= output channel)
	*prPickups { |pickupPos, pickupType, dims|
		var points = this.prPoints(pickupPos, dims, "pickupPos"), types = pickupType.asArray, n;
		n = max(points.size, types.size);
		if(n < 1 or: { n > 512 }) { Error("%: from 1 to 512 pickups, not %".format(this.name, n)).throw };
		^n.collect { |i| [this.prCode(pickupCodes, types.wrapAt(i), "pickupType")] ++ points.wrapAt(i) }
	}
}
