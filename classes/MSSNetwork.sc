// MSS1D, MSS2D, MSS3D: the generic mass-spring network UGens, equivalents of pmpd~,
// pmpd2d~ and pmpd3d~. MSSNetwork holds what the three share; the server side is
// plugins/MSS/MSS.cpp (input order mirrored there).

MSSNetwork : MultiOutUGen {
	// SynthDef name -> the network UGens built into it, so MSSController can find
	// a UGen's index in a playing Synth.
	classvar <instances;
	// The last warning posted at SynthDef build time (nil: none: a stable model with
	// outputs), for tests.
	classvar <>lastWarning;
	// The plan the last accuracy: argument made (MSSModel's plan), for tests and inspection.
	classvar <>lastPlan;
	// The model's counts when the SynthDef was built (masses, links, NLlinks, input and
	// output bindings, xlinks, tables): the UGen's capacity starts from them.
	var <>modelCounts;

	*initClass { instances = IdentityDictionary.new }

	*dim { ^this.subclassResponsibility(thisMethod) }

	// model: an MSSModel (loaded: uses its Buffer, outlets and parameters), an MSSDef (its
	//   model, followed through redefinitions), or a Buffer
	//   or buffer number (then give numOutputs).
	// inputs: signals for the model's inlets (any rate), in inlet order.
	// params: values or signals for the model's named parameters: an Array in the
	//   model's order, or an Event / Dictionary by name; missing ones take their defaults.
	// loops: sub-steps per sample (pmpd~'s nLoop), init-time.
	// capacity: room for elements created live: an Event (masses, links, nlLinks,
	//   inBindings, outBindings) or a number added to every count of the model.
	// buffer: plays this Buffer (number, or a scalar-rate control such as \buf.ir)
	//   instead of the model's own, e.g. one of several models of the same shape chosen
	//   per Synth (Pbind); the model then only gives outlets, inlets and parameters.
	// An Array of models makes one network per model (multichannel expansion).
	// stateBuf: Buffer (or number, LocalBuf, or a control) the model's readout slots are
	//   written into every block (default: model.stateBuffer; nil: none). stateEvery: 0
	//   overwrites the Buffer's start each block (live state); n >= 1 records one frame
	//   every n blocks (a Buffer of numSlots channels, frames in a ring). Both init-time.
	// accuracy: an Event as MSSModel's plan takes (e.g. (cents: 1, upTo: 5000)): the model
	//   gets the integrator, sub-steps and precision of the cheapest plan that meets it
	//   (modal synthesis left out: that is MSSModal), posted when none does. The settings
	//   are in the model's Buffer: a live Buffer is updated, MSSRender writes the Score's
	//   after the synth function; otherwise load the model after building the SynthDef.
	*ar { |model, inputs, params, loops = 1, numOutputs, capacity, buffer, stateBuf, stateEvery, accuracy|
		^this.prExpand(\audio, model, inputs, params, loops, numOutputs, capacity, buffer, stateBuf, stateEvery, accuracy)
	}

	// trig (.kr only): pmpd's clock. Given, the model steps once per trigger (a rise from
	// <= 0 to > 0, control or audio rate) instead of once per control block, as a pmpd object
	// steps once per bang; at most once per block (faster triggers make one step per block).
	*kr { |model, inputs, params, loops = 1, numOutputs, capacity, buffer, stateBuf, stateEvery, accuracy, trig|
		^this.prExpand(\control, model, inputs, params, loops, numOutputs, capacity, buffer, stateBuf, stateEvery, accuracy, trig)
	}

	*prExpand { |rate, model, inputs, params, loops, numOutputs, capacity, buffer, stateBuf, stateEvery, accuracy, trig|
		if(model.isArray) {
			^model.collect { |m| this.prNew(rate, m, inputs, params, loops, numOutputs, capacity, buffer, stateBuf, stateEvery, accuracy, trig) }
		};
		^this.prNew(rate, model, inputs, params, loops, numOutputs, capacity, buffer, stateBuf, stateEvery, accuracy, trig)
	}

	// Applies the plan for accuracy to model (MSS1D's accuracy:); the plan is lastPlan.
	*prApplyAccuracy { |model, accuracy, rate, loops|
		var plan, before, sr;
		if(loops.isNumber.not) { Error("%: accuracy: needs a number for loops".format(this.name)).throw };
		sr = accuracy[\sampleRate] ?? { Server.default.sampleRate ? 48000 };
		plan = model.plan(accuracy.copy.put(\modal, false).put(\sampleRate, sr), nil,
			if(rate == \control) { 1 / 64 } { loops });
		lastPlan = plan;
		if(plan[\met].not) { "%: accuracy: %; it plays the closest".format(this.name, plan[\message]).warn };
		before = [model.integrator, model.substeps, model.precision];
		model.applyPlan(plan);
		if(before != [model.integrator, model.substeps, model.precision] and: { model.buffer.isKindOf(Buffer) }
			and: { model.buffer.server.serverRunning }) {
			model.update
		};
	}

	*prNew { |rate, model, inputs, params, loops, numOutputs, capacity, buffer, stateBuf, stateEvery, accuracy, trig|
		var bufnum, outs, ins, paramValues, caps, counts, ugen;
		// loops: the rule of every UGen with sub-steps (MSSRegular's too, and the server's):
		// an Integer from 1 to 1024; 2.5 is refused, not truncated (a signal: checkInputs says so)
		if(loops.isNumber and: { loops.isInteger.not or: { loops < 1 } or: { loops > 1024 } }) {
			Error("%: loops must be an Integer from 1 to 1024 (init-time), not %".format(this.name, loops)).throw
		};
		model = model.asMSSModel; // an MSSDef plays its current model, from the name's Buffer
		if(accuracy.notNil) {
			if(model.isKindOf(MSSModel).not) { Error("%: accuracy: needs an MSSModel, not %".format(this.name, model)).throw };
			this.prApplyAccuracy(model, accuracy, rate, loops)
		};
		ins = inputs.asArray.flat;
		if(model.isKindOf(MSSModel)) {
			if(model.dim != this.dim) {
				Error("%: the model is %D; play it with MSS%D".format(this.name, model.dim, model.dim)).throw
			};
			bufnum = buffer ?? { model.loadedBufnum(this.name) };
			outs = numOutputs ?? { model.outlets + model.statusOutput.if(1, 0) };
			if(ins.size < model.inlets) {
				Error("%: the model reads % input(s) but % given".format(this.name, model.inlets, ins.size)).throw
			};
			paramValues = this.prParams(model, params);
			this.prWarnIfUnstable(model);
			// a pmpd control object (.kr, stepOrder \control) has no signal outlets: such a model
			// is often read through queries only, so no warning for it
			if(rate != \control or: { model.stepOrder != \control }) { this.prWarnIfSilent(model) };
			counts = [model.numMasses, model.numLinks, model.numNLLinks, model.inBindings.size, model.outBindings.size];
			stateBuf = stateBuf ? model.stateBuffer;
			stateEvery = stateEvery ? model.stateEvery;
		} {
			bufnum = buffer ? model;
			outs = numOutputs ?? {
				Error("%: give numOutputs when the model is a buffer number".format(this.name)).throw
			};
			paramValues = params.asArray.flat;
			counts = 0 ! 5;
		};
		if(bufnum.isKindOf(Buffer)) {
			bufnum = bufnum.bufnum ?? { Error("%: the Buffer given was freed: load the model again with m.load(s), or use MSSDef".format(this.name)).throw }
		};
		if(stateBuf.isKindOf(Buffer)) { stateBuf = stateBuf.bufnum };
		caps = case
		{ capacity.isNil } { 0 ! 5 }
		{ capacity.isNumber } { counts + capacity }
		{ [\masses, \links, \nlLinks, \inBindings, \outBindings].collect { |k, i| capacity[k] ? counts[i] } };
		if(outs.isInteger.not or: { outs < 1 }) {
			Error("%: numOutputs must be an Integer >= 1, not %".format(this.name, outs)).throw
		};
		ugen = this.multiNewList([rate, outs, bufnum, loops, ins.size, paramValues.size] ++ caps
			++ [stateBuf ? -1, stateEvery ? 0] ++ ins ++ paramValues ++ (trig !? { [trig] } ? []));
		UGen.buildSynthDef !? { |def|
			instances[def.name.asSymbol] !? { |list|
				list.last.modelCounts = counts ++ if(model.isKindOf(MSSModel)) { [model.numXLinks, model.tables.size] } { [0, 0] }
			}
		};
		^ugen
	}

	// The room the server gives the elements commands make (mss_instance.hpp's capacityFor): each count
	// the larger of the capacity input and the model's own; xlinks and tables get spares.
	capacity {
		var c = modelCounts ? (0 ! 7);
		var caps = [\masses, \links, \nlLinks, \inBindings, \outBindings].collect { |k, i| k -> max(inputs[4 + i], c[i]) };
		^Event.newFrom(caps.collect { |a| [a.key, a.value] }.flat)
			.put(\xLinks, c[5] + MSSProtocol.spareXLinks).put(\tables, c[6] + MSSProtocol.spareTables)
	}

	// Posts a warning (not an error) unless the one-pass bound proves the model stable
	// (MSSModel.stabilityBound: linear in the model's size; the precise estimate,
	// MSSModel.stability, runs only on request).
	*prWarnIfUnstable { |model|
		var st = try { model.stabilityBound } { nil };
		if(st.notNil and: { st[\stable].not }) {
			lastWarning = "%: the model may be UNSTABLE: %".format(this.name, st[\message]);
			lastWarning.warn;
		}
	}

	// A model with no output binding, no readout on an outlet and none in the state
	// Buffer (MSSView) gives nothing to hear or see: say so.
	*prWarnIfSilent { |model|
		if(model.outBindings.isEmpty and: { model.prReadoutOutletEnd == 0 }
			and: { model.readouts.every { |r| r[\slots] != true } }) {
			lastWarning = "%: the model has no output binding: it plays silence until one is added (outPos, outSpeed, outSpeedNorm, a readout with an outlet, or live with MSSController and a capacity)".format(this.name);
			lastWarning.warn;
		}
	}

	*prParams { |model, params|
		var names = model.paramNames, defaults = model.paramDefaults;
		if(params.isNil) { ^defaults };
		if(params.isKindOf(Dictionary)) {
			params.keysDo { |k|
				if(names.includes(k.asSymbol).not) {
					Error("%: the model has no parameter '%' (it has %)".format(this.name, k, names)).throw
				}
			};
			^names.collect { |n, i| params[n] ? defaults[i] }
		};
		params = params.asArray;
		if(params.size > names.size) {
			Error("%: % parameter values for % parameters".format(this.name, params.size, names.size)).throw
		};
		^defaults.collect { |d, i| params[i] ? d }
	}

	init { |numOuts ... theInputs|
		var def = UGen.buildSynthDef, list;
		inputs = theInputs;
		if(def.notNil) {
			list = instances[def.name.asSymbol];
			// a new build of the same SynthDef name replaces the old one's entries
			if(list.isNil or: { list.first.synthDef !== def }) {
				list = List.new;
				instances[def.name.asSymbol] = list;
			};
			list.add(this)
		};
		^this.initOutputs(numOuts, rate)
	}

	// The argument each of inputs 0..10 comes from (all init-time).
	*initTimeNames {
		^#["model (its buffer)", "loops", "the number of inputs", "the number of parameters",
			"capacity (masses)", "capacity (links)", "capacity (nlLinks)", "capacity (inBindings)",
			"capacity (outBindings)", "stateBuf", "stateEvery"]
	}

	checkInputs {
		// inputs 0..10 are init-time settings: they must not be signals; the buffer (0)
		// and the state Buffer (9) may be controls (SynthDef arguments): their values when
		// the synth starts are read
		[0, 9].do { |k|
			if(inputs[k].rate == \audio) {
				^"%: % must be a number or a control (init-time), not an audio signal".format(this.name, this.class.initTimeNames[k])
			}
		};
		inputs.keep(11).do { |in, i|
			if(i != 0 and: { i != 9 } and: { in.rate != \scalar }) {
				^"%: % must be a number (init-time), not a signal".format(this.name, this.class.initTimeNames[i])
			}
		};
		^this.checkValidInputs
	}

	// The network UGens built into the SynthDef named defName, in build order.
	*instancesIn { |defName| ^(instances[defName.asSymbol] ? []).asArray }
}

MSS1D : MSSNetwork { *dim { ^1 } }
MSS2D : MSSNetwork { *dim { ^2 } }
MSS3D : MSSNetwork { *dim { ^3 } }
