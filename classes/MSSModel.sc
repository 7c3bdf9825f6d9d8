// MSSModel: the description of a mass-spring network (masses, links, NLlinks, input and
// output bindings, named parameters and groups), packed into a Buffer for the MSS1D,
// MSS2D and MSS3D UGens. Buffer layout: plugins/engine/mss_model_format.hpp (version 1,
// with sections after the model for the readout and the nonlinear parts: MSSModelNonlinear.sc).

MSSModel {
	// the fields of a new mass and link, copied for each (faster than an Event literal)
	classvar massProto, linkProto;
	// asFloatArray validates the model first (see validate); false only to test how the
	// server refuses a corrupt buffer.
	classvar <>validateOnPack = true;
	// load: models larger than this (floats) go to a local server as a temporary float
	// sound file read with b_allocRead (one message, whatever the size).
	classvar <>fileLoadFloats = 400000;

	var <dim, <masses, <links, <nlLinks, <inBindings, <outBindings;
	var <params, <paramBindings, <groups, <>minBounds, <>maxBounds;
	var <>numInlets, <>numOutlets, <>currentGroup, <>buffer;
	// What the builders made (classes/MSSModelBuilders.sc): one Event per structure.
	var <structures;
	// How the UGen steps it (guide: MSS Speed and Accuracy): integrator (\pmpd, \verlet,
	// \forestRuth, \implicit: its factor is made on the server by the mssImplicit BufGen,
	// which bufferMessages and load send), sub-steps per step (1..64), precision of the state (32 or 64 bits),
	// what a divergence does (\mute, \reset, \clamp), and whether the UGen gets one more
	// output, last, reporting it (0 running, 1 muted, 2 reset, 3 clamped).
	var <integrator = \pmpd, <substeps = 1, <precision = 32, <onDiverge = \mute, <>statusOutput = false;
	// Readout declarations (classes/MSSModelReadout.sc), and the Buffer the UGen writes
	// their slots into every block (nil: none), with its mode (MSSNetwork's stateEvery).
	var <readouts, <>stateBuffer, <>stateEvery;
	// Nonlinear-law links, force tables, gravity, step order (MSSModelNonlinear.sc).
	var <xLinks, <tables, <>gravity, <>stepOrder, <interactors;

	*initClass {
		massProto = (m: 0, x: nil, v: nil, f: nil, dEnv: 0, dEnvOffset: 0, speedLimit: 0, overdamp: 0);
		linkProto = (m1: 0, m2: 0, k: 0, d: 0, l0: 0, lPrev: 0);
	}

	// The Buffer layout's facts (the engine's tables, classes/generated/MSSProtocol.sc).
	// Sections follow the model, each [sectionMarker + kind, size, size floats]: kind 0 the
	// readout, the others the nonlinear parts (MSSModelNonlinear.sc).
	*magic { ^MSSProtocol.magic }
	*version { ^MSSProtocol.version }
	*headerSize { ^MSSProtocol.headerSize }
	*sectionMarker { ^MSSProtocol.sectionMarker }
	// Element fields a named parameter can drive (mss::Field in the engine).
	*fieldCodes { ^MSSProtocol.fieldCodes }

	*new { |dim = 1|
		if([1, 2, 3].includes(dim).not) {
			Error("MSSModel: dim must be 1, 2 or 3, not %".format(dim)).throw
		};
		^super.new.init(dim)
	}

	// Builds a model from a pmpd~ / pmpd2d~ / pmpd3d~ message list, e.g.
	// [[\mass, 0, 0], [\mass, 1, 1], [\link, 0, 1, 0.1, 0.001], [\outPos, 0, 1, 1]]
	*fromPmpd { |dim = 1, messages|
		var model = this.new(dim);
		messages.do { |msg| model.pmpd(*msg) };
		^model
	}

	init { |argDim|
		dim = argDim;
		this.clear;
	}

	// pmpd's `reset`: removes everything; bounds back to ±1e6.
	clear {
		masses = List.new; links = List.new; nlLinks = List.new;
		inBindings = List.new; outBindings = List.new;
		params = List.new; paramBindings = List.new;
		groups = IdentityDictionary.new; structures = List.new; readouts = List.new;
		minBounds = -1e6 ! 3; maxBounds = 1e6 ! 3;
		xLinks = List.new; tables = List.new; gravity = 0 ! 3; stepOrder = \audio; interactors = List.new;
	}

	*integratorCodes { ^MSSProtocol.integratorCodes }
	*onDivergeCodes { ^MSSProtocol.onDivergeCodes }

	integrator_ { |name|
		if(this.class.integratorCodes[name].isNil) {
			Error("MSSModel: integrator must be one of %, not %".format(this.class.integratorCodes.keys.asArray.sort, name)).throw
		};
		integrator = name
	}
	substeps_ { |n|
		if(n.isInteger.not or: { n < 1 } or: { n > 64 }) {
			Error("MSSModel: substeps must be an Integer from 1 to 64, not %".format(n)).throw
		};
		substeps = n
	}
	precision_ { |bits|
		if([32, 64].includes(bits).not) { Error("MSSModel: precision must be 32 or 64 (bits), not %".format(bits)).throw };
		precision = bits
	}
	onDiverge_ { |what|
		if(this.class.onDivergeCodes[what].isNil) {
			Error("MSSModel: onDiverge must be \\mute, \\reset or \\clamp, not %".format(what)).throw
		};
		onDiverge = what
	}

	numMasses { ^masses.size }
	numLinks { ^links.size }
	numNLLinks { ^nlLinks.size }

	// Inlets and outlets the UGen needs: declared ones, or enough for every binding.
	inlets { ^max(numInlets ? 0, (inBindings.collect { |b| b[\inlet] }.maxItem ? -1) + 1) }
	outlets { ^max(numOutlets ? 1, this.prNextOutlet) }
	prNextOutlet {
		^max((outBindings.collect { |b| b[\outlet] }.maxItem ? -1) + 1, this.prReadoutOutletEnd)
	}

	// ---- creation ----

	// mass: M (<= 0: fixed), pos: a number (1D) or an array of dim coordinates.
	addMass { |mass = 1, pos = 0, dEnv = 0, dEnvOffset = 0, group|
		var index = masses.size;
		var p = this.prVector(pos, "addMass: pos");
		// Array.newClear(n).fill(0): ten times faster than 0 ! n (builders add thousands)
		var e = massProto.copy.put(\x, p).put(\v, Array.newClear(dim).fill(0)).put(\f, Array.newClear(dim).fill(0));
		masses.add(e);
		this.prSetField(e, \mass, index, \m, mass);
		this.prSetField(e, \mass, index, \dEnv, dEnv);
		this.prSetField(e, \mass, index, \dEnvOffset, dEnvOffset);
		this.prAddToGroup(group, \masses, index);
		^index
	}

	// A linear spring and damper. l0: rest length (1D: signed x1 - x2); nil takes the
	// current length, so the link starts at rest.
	addLink { |m1, m2, k = 0, d = 0, l0, group|
		var index = links.size, n = masses.size, len, e;
		// builders give Integers in range: checked inline; anything else by prCheckMass
		if(m1.isInteger.not or: { m1 < 0 } or: { m1 >= n }) { this.prCheckMass(m1, "addLink"); m1 = m1.asInteger };
		if(m2.isInteger.not or: { m2 < 0 } or: { m2 >= n }) { this.prCheckMass(m2, "addLink"); m2 = m2.asInteger };
		len = this.currentLength(m1, m2);
		e = linkProto.copy.put(\m1, m1).put(\m2, m2).put(\lPrev, len);
		links.add(e);
		this.prSetField(e, \link, index, \k, k);
		this.prSetField(e, \link, index, \d, d);
		this.prSetField(e, \link, index, \l0, l0 ? len);
		this.prAddToGroup(group, \links, index);
		^index
	}

	// A nonlinear link: F = K*|e|^pow (signed) + damping, only while the deformation
	// (1D) or the length (2D/3D) lies strictly between lMin and lMax.
	addNLLink { |m1, m2, k = 0, d = 0, pow = 1, l0 = 0, lMin = -1e6, lMax = 1e6, group|
		var index = nlLinks.size, len;
		this.prCheckMass(m1, "addNLLink"); this.prCheckMass(m2, "addNLLink");
		m1 = m1.asInteger; m2 = m2.asInteger;
		len = this.currentLength(m1, m2);
		nlLinks.add((m1: m1, m2: m2, nlK: 0, nlD: 0, nlPow: 1, nlL0: 0, nlLMin: -1e6, nlLMax: 1e6, lStore: 0));
		[\nlK, k, \nlD, d, \nlPow, pow, \nlL0, l0, \nlLMin, lMin, \nlLMax, lMax].pairsDo { |key, value|
			this.prSet(\nl, index, key, value)
		};
		nlLinks[index][\lStore] = if(dim == 1) { len - nlLinks[index][\nlL0] } { len };
		this.prAddToGroup(group, \nlLinks, index);
		^index
	}

	// Input bindings: UGen input `inlet` sets the position of, or adds a force to, a mass.
	inPos { |inlet, mass, gain = 1, axis = 0| ^this.prAddIn(MSSProtocol.inKindCodes[\pos], inlet, mass, gain, axis) }
	inForce { |inlet, mass, gain = 1, axis = 0| ^this.prAddIn(MSSProtocol.inKindCodes[\force], inlet, mass, gain, axis) }

	// Output bindings: summed into UGen output `outlet`, times gain.
	outPos { |outlet, mass, gain = 1, axis = 0| ^this.prAddOut(MSSProtocol.outKindCodes[\pos], outlet, mass, gain, axis) }
	outSpeed { |outlet, mass, gain = 1, axis = 0| ^this.prAddOut(MSSProtocol.outKindCodes[\speed], outlet, mass, gain, axis) }
	outSpeedNorm { |outlet, mass, gain = 1| ^this.prAddOut(MSSProtocol.outKindCodes[\speedNorm], outlet, mass, gain, 0) }

	// A named parameter: elements reference it as \name or (\name -> factor); its value
	// arrives as a UGen input, so any UGen can modulate it.
	param { |name, value = 0|
		var index = this.paramIndex(name);
		this.prCheckFinite(value, { "parameter '%'".format(name) });
		if(index.notNil) { params[index][1] = value; ^index };
		params.add([name.asSymbol, value]);
		^params.size - 1
	}
	paramIndex { |name| ^params.detectIndex { |p| p[0] == name.asSymbol } }
	paramNames { ^params.collect { |p| p[0] } }
	paramDefaults { ^params.collect { |p| p[1] } }

	// Sets one field of an element, to a number or to a parameter reference (\name or
	// (\name -> factor)). kind: \mass (keys \m, \dEnv, \dEnvOffset), \link (\k, \d, \l0),
	// \nl (\nlK, \nlD, \nlPow, \nlL0, \nlLMin, \nlLMax) or \x (xLinkKeys, and the laws' own
	// parameters by name: \kL, \dL, \scale, \kCubic, \kMax, \dirX .. \dirZ, see lawParams).
	set { |kind, index, key, value|
		var keys = (mass: #[\m, \dEnv, \dEnvOffset, \speedLimit, \overdamp], link: #[\k, \d, \l0],
			nl: #[\nlK, \nlD, \nlPow, \nlL0, \nlLMin, \nlLMax], x: this.class.xLinkKeys)[kind];
		if(keys.isNil) { Error("MSSModel.set: kind must be \\mass, \\link, \\nl or \\x, not %".format(kind)).throw };
		if(kind == \x and: { MSSProtocol.lawParams[key].notNil }) { key = this.prLawParamSlot(index, key) };
		if(keys.includes(key).not) {
			Error("MSSModel.set: a % has no field '%' (it has %)".format(kind, key, keys)).throw
		};
		this.prSet(kind, index, key, value)
	}

	// Runs `func` with every element created inside it added to group `name`.
	inGroup { |name, func|
		var previous = currentGroup;
		currentGroup = name;
		protect { func.value(this) } { currentGroup = previous };
	}

	// Indices of a group's elements; kind is \masses, \links or \nlLinks.
	group { |name, kind = \masses|
		var g = groups[name.asSymbol];
		^if(g.isNil) { [] } { g[kind].asArray }
	}

	// ---- pmpd messages ----

	// Interprets one pmpd~ / pmpd2d~ / pmpd3d~ message exactly as pmpd does: same
	// argument order, missing arguments 0 (or pmpd's default). `pmpd` (MSSModelPmpd.sc)
	// checks the arguments, resolves symbol Ids and group names, then calls this.
	prPmpd { |selector ... args|
		var a = { |i, default = 0| (args[i] ? default) };
		var axisOf = { |sel| "XYZ".indexOf(sel.asString.last) ? 0 };
		var sel = selector.asSymbol;
		switch(sel,
			\mass, {
				switch(dim,
					1, { this.addMass(a.(0), a.(1)) },
					2, { this.addMass(a.(0), [a.(1), a.(2)], a.(3)) },
					3, { this.addMass(a.(0), [a.(1), a.(2), a.(3)], a.(4)) })
			},
			// pmpd~ (1D) ignores a 5th argument: its links have no rest length
			\link, { this.addLink(a.(0), a.(1), a.(2), a.(3), if(dim == 1) { 0 } { a.(4) }) },
			\NLlink, {
				if(args.size < 2) { Error("NLlink needs at least 2 arguments").throw };
				this.addNLLink(a.(0), a.(1), a.(2), a.(3), a.(4, 1), a.(5), a.(6, -1e6), a.(7, 1e6))
			},
			\outSpeed, {
				if(dim == 1) { this.outSpeed(a.(0), a.(1), a.(2)) } { this.outSpeedNorm(a.(0), a.(1), a.(2)) }
			},
			\float, {
				if(dim > 1) { Error("MSSModel: float: only pmpd~ (1D) adds a float to every mass's force; use forceX").throw };
				masses.do { |m| m[\f][0] = m[\f][0] + a.(0) }
			},
			\setK, { this.prSet(\link, a.(0), \k, a.(1)) },
			\setD, { this.prSet(\link, a.(0), \d, a.(1)) },
			\setL, { this.prSet(\link, a.(0), \l0, a.(1)) },
			\setLCurrent, {
				var l = links[a.(0)];
				l[\l0] = l[\l0] + (a.(1, 1) * (l[\lPrev] - l[\l0]))
			},
			\setM, { this.prSet(\mass, a.(0), \m, a.(1)) },
			\setDEnv, { this.prSet(\mass, a.(0), \dEnv, a.(1)) },
			\setDEnvOffset, { this.prSet(\mass, a.(0), \dEnvOffset, a.(1)) },
			\setNLK, {
				this.prSet(\nl, a.(0), \nlK, a.(1));
				if(args.size > 2) { this.prSet(\nl, a.(0), \nlPow, a.(2)) }
			},
			\setNLKPow, { this.prSet(\nl, a.(0), \nlPow, a.(1)) },
			\setNLD, { this.prSet(\nl, a.(0), \nlD, a.(1)) },
			\setNLL, { this.prSet(\nl, a.(0), \nlL0, a.(1)) },
			\setNLLMin, { this.prSet(\nl, a.(0), \nlLMin, a.(1)) },
			\setNLLMax, { this.prSet(\nl, a.(0), \nlLMax, a.(1)) },
			\setNLLCurrent, {
				var l = nlLinks[a.(0)];
				l[\nlL0] = l[\nlL0] + (a.(1, 1) * (l[\lStore] - l[\nlL0]))
			},
			\min, { this.prNeedValues(sel, args); dim.do { |k| minBounds[k] = a.(k) } },
			\max, { this.prNeedValues(sel, args); dim.do { |k| maxBounds[k] = a.(k) } },
			\reset, { this.clear },
			// what MSSController sends to a playing model, here before it plays (MSSModelPmpd.sc)
			\setXLCurrent, { this.prPmpdXLCurrent(a.(0), a.(1, 1)) },
			\setEnd1, { this.prPmpdSetEnds(sel, a.(0), a.(1, -1)) },
			\setEnd2, { this.prPmpdSetEnds(sel, a.(0), a.(1, -1)) },
			\setEnd, { this.prPmpdSetEnds(sel, a.(0), a.(1, -1), a.(2, -1)) },
			\setInter, { this.prPmpdSetInter(a.(0), a.(1), a.(2)) },
			// pmpd's control objects' state setters (MSSModelPmpd.sc)
			\setFixed, { this.prPmpdMobile(a.(0, -1), false) },
			\setMobile, { this.prPmpdMobile(a.(0, -1), true) },
			\setPow, { this.prSet(\x, a.(0), \xPow, a.(1)) },
			\print, { this.dump },
			\bang, { this.dump }, // HEAD pmpd~: bang = print (Debian 0.9 added force 1: use \float)
			{
				case
				{ [\inPos, \inPosX, \inPosY, \inPosZ].includes(sel) } { this.inPos(a.(0), a.(1), a.(2), axisOf.(sel)) }
				{ [\inForce, \inForceX, \inForceY, \inForceZ].includes(sel) } { this.inForce(a.(0), a.(1), a.(2), axisOf.(sel)) }
				{ [\outPos, \outPosX, \outPosY, \outPosZ].includes(sel) } { this.outPos(a.(0), a.(1), a.(2), axisOf.(sel)) }
				{ [\outSpeedX, \outSpeedY, \outSpeedZ].includes(sel) } { this.outSpeed(a.(0), a.(1), a.(2), axisOf.(sel)) }
				{ [\pos, \posX, \posY, \posZ].includes(sel) } { this.prMassVector(a.(0), \x, axisOf.(sel), a.(1), false) }
				{ [\force, \forceX, \forceY, \forceZ].includes(sel) } { this.prMassVector(a.(0), \f, axisOf.(sel), a.(1), true) }
				{ [\minX, \minY, \minZ].includes(sel) } { minBounds[this.prAxis(axisOf.(sel))] = a.(0) }
				{ [\maxX, \maxY, \maxZ].includes(sel) } { maxBounds[this.prAxis(axisOf.(sel))] = a.(0) }
				// pmpd's old spellings Xmin .. Zmax
				{ [\Xmin, \Ymin, \Zmin].includes(sel) } { minBounds[this.prAxis("XYZ".indexOf(sel.asString[0]))] = a.(0) }
				{ [\Xmax, \Ymax, \Zmax].includes(sel) } { maxBounds[this.prAxis("XYZ".indexOf(sel.asString[0]))] = a.(0) }
				{ #[\setPos, \setPosX, \setPosY, \setPosZ, \addPos, \addPosX, \addPosY, \addPosZ, \setSpeed, \setSpeedX,
					\setSpeedY, \setSpeedZ, \setForce, \setForceX, \setForceY, \setForceZ].includes(sel) } {
					this.prPmpdState(sel, a.(0, -1), args.drop(1))
				}
				{ #[\iAmbient, \iCircle, \iLine, \iSeg, \iSphere, \iPlane, \iCylinder, \iMatrix].includes(sel) } {
					this.prPmpdInteract(sel, a.(0, -2), args.drop(1))
				}
				{ this.prPmpdNonlinear(sel, args) } { }
				{ Error("MSSModel: unknown pmpd message '%'".format(sel)).throw }
			}
		);
	}

	// The length pmpd measures: 1D signed x1 - x2, 2D/3D Euclidean.
	currentLength { |m1, m2|
		var a = masses[m1][\x], b = masses[m2][\x], sum = 0, i = 0;
		if(dim == 1) { ^a[0] - b[0] };
		while { i < dim } { sum = sum + (b[i] - a[i]).squared; i = i + 1 };
		^sum.sqrt
	}

	// ---- packing ----

	// The model as the flat float array the UGens read (layout version 1).
	asFloatArray {
		// a FloatArray with room for the model's records reserved at once (add and addAll
		// are primitives; a List is four times slower). add returns a new array when the
		// room runs out (sections, readout), so every add is assigned back.
		var data = FloatArray.new(MSSProtocol.headerSize + 6 + (masses.size * (3 + (3 * dim)))
			+ (links.size * 6) + (nlLinks.size * 9) + ((inBindings.size + outBindings.size) * 5)
			+ params.size + (paramBindings.size * 4) + 2), readout, sections;
		if(validateOnPack) { this.validate };
		readout = this.readoutSection;
		sections = this.prSections;
		data = this.prAddRecord(data, \header, (magic: MSSProtocol.magic, version: MSSProtocol.version, dim: dim,
			masses: masses.size, links: links.size, nlLinks: nlLinks.size,
			inBindings: inBindings.size, outBindings: outBindings.size, params: params.size,
			paramBindings: paramBindings.size, inlets: this.inlets, outlets: this.outlets,
			scheme: this.class.integratorCodes[integrator], substeps: substeps, precision: precision,
			onDiverge: this.class.onDivergeCodes[onDiverge] + (statusOutput.if(MSSProtocol.statusOutputFlag, 0))));
		data = this.prAddRecord(data, \bounds, (min: minBounds.copy.extend(3, -1e6), max: maxBounds.copy.extend(3, 1e6)));
		#[\masses, \links, \nlLinks, \inBindings, \outBindings].do { |name|
			this.perform(name).do { |e| data = this.prAddRecord(data, name, e) }
		};
		params.do { |p| data = data.add(p[1]) };
		paramBindings.do { |b| data = this.prAddRecord(data, \paramBindings, b, (field: MSSProtocol.fieldCodes)) };
		// a record section's payload: its record size, then the records
		sections.do { |sec|
			data = data.addAll([MSSProtocol.sectionMarker + sec[0], 1 + (sec[1].size * sec[2]), sec[2]]);
			sec[1].do { |r| data = data.addAll(r) }
		};
		if(readout.notEmpty) {
			data = data.add(MSSProtocol.sectionMarker + MSSProtocol.sections[\readout]).add(readout.size).addAll(readout)
		};
		^FloatArray.newFrom(data)
	}

	// Messages that allocate and fill Buffer `bufnum` (for a Score, or to send live).
	// Chunks keep every message under OSC's size limit. With the implicit integrator the
	// last one makes its factor on the server (the mssImplicit BufGen, asynchronous and in
	// order: it grows the Buffer by the factor). maxFactorWork: the factorisation's cap in
	// multiply-adds (0: the server's default, 1e9).
	bufferMessages { |bufnum, chunk = 1024, maxFactorWork = 0|
		^this.prBufferMessages(this.asFloatArray, bufnum, chunk, maxFactorWork)
	}

	prBufferMessages { |data, bufnum, chunk, maxFactorWork = 0|
		var msgs = Array(2 + (data.size div: chunk)).add([\b_alloc, bufnum, data.size, 1]);
		(0, chunk .. data.size - 1).do { |start|
			var part = data.copyRange(start, min(start + chunk, data.size) - 1);
			msgs = msgs.add([\b_setn, bufnum, start, part.size] ++ part.asArray);
		};
		if(integrator == \implicit) { msgs = msgs.add([\b_gen, bufnum, "mssImplicit", maxFactorWork]) };
		^msgs
	}

	// Floats per b_setn when loading on a live server: few messages (a 64 x 64 membrane
	// takes 11), each well under the 65 kB of a UDP datagram and sclang's message buffer.
	*liveChunk { ^8000 }

	// Loads the model into a new Buffer on a live server (kept as this.buffer) and
	// returns it. Inside a Routine it waits until the server has the data; otherwise it
	// loads in the background. action is called with the Buffer once it is loaded.
	load { |server, action|
		var work;
		server = server ? Server.default;
		buffer = Buffer.new(server, 0, 1);
		work = {
			var data, path, msgs;
			this.loadTables(server); // Array tables get their Buffers first: the model names them
			data = this.asFloatArray;
			buffer.numFrames = data.size;
			if(data.size > fileLoadFloats and: { server.isLocal }) {
				path = this.prWriteTemporary(data);
				msgs = [[\b_allocRead, buffer.bufnum, path]] ++ this.prBufferMessages([], buffer.bufnum, 1).drop(1);
			} {
				msgs = this.prBufferMessages(data, buffer.bufnum, this.class.liveChunk);
			};
			server.sendMsg(*msgs[0]);
			server.sync; // b_alloc is asynchronous: fill the buffer only once it exists
			msgs.drop(1).do { |msg| server.sendMsg(*msg) };
			server.sync;
			path !? { File.delete(path) };
			action.value(buffer);
		};
		if(thisThread.isKindOf(Routine)) { work.value } { fork(work) };
		^buffer
	}

	// The model as a one-channel float WAV file in the temporary folder; returns its path.
	prWriteTemporary { |data|
		var path = PathName.tmp +/+ "mss-model-%-%.wav".format(this.identityHash.abs, 1000000.rand);
		var file = SoundFile.new.headerFormat_("WAV").sampleFormat_("float").numChannels_(1);
		if(file.openWrite(path).not) { Error("MSSModel.load: cannot write %".format(path)).throw };
		file.writeData(data);
		file.close;
		^path
	}

	// In a Synth's arguments or an event (Pbind), a model stands for its buffer number
	// (an Error that says what to do when it has none).
	asControlInput { ^this.loadedBufnum("MSSModel (as a Synth argument)") }

	// The number of the Buffer the model was loaded into (or the number it was given), for
	// what (a UGen or a method name); an Error that says what to do when it was never
	// loaded or its Buffer was freed.
	loadedBufnum { |what = "MSSModel"|
		if(buffer.isNil) {
			Error("%: the model has no Buffer: load it with m.load(s) (or set m.buffer), or use MSSDef".format(what)).throw
		};
		if(buffer.isNumber) { ^buffer };
		if(buffer.bufnum.isNil) {
			Error("%: the model's Buffer was freed: load it again with m.load(s), or use MSSDef".format(what)).throw
		};
		^buffer.bufnum
	}

	// Sends the current description to this.buffer again (then send the UGen 'reload').
	update {
		var data, bufnum = this.loadedBufnum("MSSModel.update"), server;
		if(buffer.isKindOf(Buffer).not) { Error("MSSModel.update: m.buffer is %, not a Buffer: load the model with m.load(s)".format(buffer)).throw };
		server = buffer.server;
		data = this.asFloatArray;
		if(data.size > buffer.numFrames) {
			Error("MSSModel.update: the model grew beyond its Buffer (% > % floats): load it again".format(
				data.size, buffer.numFrames)).throw
		};
		this.prBufferMessages(data, bufnum, this.class.liveChunk).drop(1).do { |msg| server.sendMsg(*msg) };
		// a smaller model: zeros after it, so that the old one's sections are not read
		if(data.size < buffer.numFrames) { server.sendMsg(\b_fill, bufnum, data.size, buffer.numFrames - data.size, 0) };
	}

	// Checks the whole model (asFloatArray calls it, so load and scores do): every link
	// and binding names an existing mass, every number is finite, no group holds both
	// links and NLlinks, and no input binding uses an inlet beyond a declared numInlets.
	// Throws an Error naming the element.
	validate {
		// one sum per element: its values are all finite iff the sum is (x - x == 0); the
		// element-by-element checks, which name the culprit, run only when it is not
		masses.do { |m, i|
			var sum = m[\m] + m[\dEnv] + m[\dEnvOffset], x = m[\x], v = m[\v], f = m[\f], k = 0;
			while { k < dim } { sum = sum + x[k] + v[k] + f[k]; k = k + 1 };
			if((sum - sum) != 0) {
				[\m, \dEnv, \dEnvOffset].do { |key| this.prCheckFinite(m[key], { "mass %: %".format(i, key) }) };
				[\x, \v, \f].do { |key| m[key].do { |x| this.prCheckFinite(x, { "mass %: %".format(i, key) }) } };
			}
		};
		[[links, "link", #[\k, \d, \l0, \lPrev]],
			[nlLinks, "NLlink", #[\nlK, \nlD, \nlPow, \nlL0, \nlLMin, \nlLMax, \lStore]],
			[xLinks, "xlink", this.class.xLinkKeys ++ #[\lPrev]]].do { |spec|
			var numMasses = masses.size, keys = spec[2];
			spec[0].do { |l, i|
				var sum = 0;
				if(this.prIsIndex(l[\m1], numMasses).not or: { this.prIsIndex(l[\m2], numMasses).not }) {
					Error("MSSModel: % % connects mass %, which does not exist (the model has % masses)".format(
						spec[1], i, if(this.prIsIndex(l[\m1], numMasses)) { l[\m2] } { l[\m1] }, numMasses)).throw
				};
				// links and NLlinks hold numbers only: summed without a loop over their keys
				sum = case
				{ spec[0] === links } { l[\k] + l[\d] + l[\l0] + l[\lPrev] }
				{ spec[0] === nlLinks } { l[\nlK] + l[\nlD] + l[\nlPow] + l[\nlL0] + l[\nlLMin] + l[\nlLMax] + l[\lStore] }
				{ keys.do { |key| var v = l[key]; if(v.isNumber) { sum = sum + v } }; sum };
				if((sum - sum) != 0) { keys.do { |key| this.prCheckFinite(l[key], { "% %: %".format(spec[1], i, key) }) } }
			}
		};
		[[inBindings, "input"], [outBindings, "output"]].do { |spec|
			spec[0].do { |b, i|
				if(this.prIsIndex(b[\mass], masses.size).not) {
					Error("MSSModel: % binding % reads mass %, which does not exist".format(spec[1], i, b[\mass])).throw
				};
				this.prCheckFinite(b[\gain], { "% binding %: gain".format(spec[1], i) });
			}
		};
		inBindings.do { |b, i| this.prCheckInlet(b[\inlet], i) };
		params.do { |p| this.prCheckFinite(p[1], { "parameter '%'".format(p[0]) }) };
		this.prValidateNonlinear;
		groups.keysValuesDo { |name, g|
			if(g[\links].size > 0 and: { g[\nlLinks].size > 0 }) {
				Error("MSSModel: group '%' holds both links and NLlinks; a group name may hold one kind of connection (use two groups)".format(name)).throw
			}
		};
	}

	// Posts every element, like pmpd~'s print.
	dump {
		this.postln;
		masses.do { |m, i| "mass % M % x % v % f % dEnv % off %".format(i, m[\m], m[\x], m[\v], m[\f], m[\dEnv], m[\dEnvOffset]).postln };
		links.do { |l, i| "link % masses % % K % D % L0 %".format(i, l[\m1], l[\m2], l[\k], l[\d], l[\l0]).postln };
		nlLinks.do { |l, i|
			"NLlink % masses % % K % D % Pow % L0 % Lmin % Lmax %".format(i, l[\m1], l[\m2], l[\nlK], l[\nlD],
				l[\nlPow], l[\nlL0], l[\nlLMin], l[\nlLMax]).postln
		};
		inBindings.do { |b, i| "in % % axis % inlet % mass % gain %".format(i, MSSProtocol.inKindCodes.findKeyForValue(b[\kind]), b[\axis], b[\inlet], b[\mass], b[\gain]).postln };
		outBindings.do { |b, i| "out % % axis % outlet % mass % gain %".format(i, MSSProtocol.outKindCodes.findKeyForValue(b[\kind]), b[\axis], b[\outlet], b[\mass], b[\gain]).postln };
		"bounds min % max %".format(minBounds.keep(dim), maxBounds.keep(dim)).postln;
	}

	printOn { |stream|
		stream << "MSSModel(%D: % masses, % links, % NLlinks, % in, % out)".format(
			dim, masses.size, links.size, nlLinks.size, inBindings.size, outBindings.size)
	}

	// ---- records: the Buffer's layout, by MSSProtocol's field lists ----

	// The server's word on one element (a done reply of MSSController): element `index` of
	// the list `name` (\masses, \links, \nlLinks, \inBindings, \outBindings, \tables,
	// \xLinks) is the record `values`, in the Buffer's layout. The next index adds it.
	applyRecord { |name, index, values|
		var list = this.perform(name), e = this.prFromRecord(name, values, (law: MSSProtocol.lawCodes));
		case
		{ index == list.size } {
			if(name == \masses) { e[\speedLimit] = 0; e[\overdamp] = 0 };
			list.add(e)
		}
		{ index < list.size } { list[index].putAll(e) }
		{ "MSSModel: the server made % % but the model has % (out of step): load the model again".format(
			name, index, list.size).warn };
	}

	// Appends element e's record `name` to data, field by field in the layout's order, and
	// returns data (a new array when data had no room left: assign the result back);
	// codes: field -> the Dictionary giving the code of the symbol e holds there.
	prAddRecord { |data, name, e, codes|
		var fields = switch(name, \header, { MSSProtocol.headerFields }, \bounds, { MSSProtocol.boundsFields },
			{ MSSProtocol.records[name][\fields] });
		fields.do { |f|
			var v = e[f[0]];
			if(codes.notNil and: { codes[f[0]].notNil }) { v = codes[f[0]][v] };
			data = if(f[1] == 1) { data.add(v) } { data.addAll(v) }
		};
		^data
	}

	// An element as an Event from its record (a done reply's values): the inverse of
	// prAddRecord. codes: field -> the Dictionary whose key for the code is the symbol.
	prFromRecord { |name, values, codes|
		var e = (), k = 0;
		MSSProtocol.records[name][\fields].do { |f|
			var n = if(f[1] == \dim) { dim } { f[1] };
			var v = if(n == 1 and: { f[1] != \dim }) { values[k] } { values.copyRange(k, k + n - 1) };
			if(f[2] == \int) { v = v.asInteger }; // indices, counts, codes arrive as floats
			if(codes.notNil and: { codes[f[0]].notNil }) { v = codes[f[0]].findKeyForValue(v) ? v };
			e[f[0]] = v;
			k = k + n;
		};
		^e
	}

	// ---- private ----

	prNeedMultiD { |sel|
		if(dim == 1) { Error("MSSModel: % is not available in 1D models (pmpd~ has none)".format(sel)).throw }
	}

	prNeedValues { |sel, args|
		if(args.size < dim) { Error("MSSModel: % needs % value(s), one per axis".format(sel, dim)).throw }
	}

	prAxis { |axis|
		if(axis >= dim) { Error("MSSModel: a %D model has no % axis".format(dim, "XYZ"[axis])).throw };
		^axis
	}

	// A whole number (1 or 1.0) in [0, size).
	prIsIndex { |index, size|
		^index.isNumber and: { index.frac == 0 } and: { index >= 0 } and: { index < size }
	}

	prVector { |value, what|
		var v = value.asArray, out, i = 0, x;
		if(v.size == 1 and: { dim > 1 }) { v = v ++ (0 ! (dim - 1)) };
		if(v.size != dim) { Error("%: needs % coordinate(s), got %".format(what, dim, value)).throw };
		out = Array.newClear(dim);
		while { i < dim } {
			x = v[i];
			if(x.isNumber.not) { Error("%: coordinates must be numbers, got %".format(what, value)).throw };
			if((x - x) != 0) { this.prCheckFinite(x, what) };
			out[i] = x.asFloat; i = i + 1
		};
		^out
	}

	// what: a String, or a Function making it (only when the value is not finite)
	prCheckFinite { |value, what|
		if(value.isNumber and: { value.isNaN or: { value.abs == inf } }) {
			Error("MSSModel: %: % is not a finite number".format(what.value, value)).throw
		}
	}

	prCheckInlet { |inlet, binding|
		if(numInlets.notNil and: { inlet >= numInlets }) {
			Error("MSSModel: input binding % uses inlet %, but the model declares numInlets = % (inlets 0..%)".format(
				binding, inlet, numInlets, numInlets - 1)).throw
		}
	}

	prCheckMass { |index, what|
		if(this.prIsIndex(index, masses.size).not) {
			Error("%: no mass at index % (the model has %)".format(what, index, masses.size)).throw
		}
	}

	prMassVector { |index, key, axis, value, add|
		var vec;
		this.prCheckMass(index, "pos/force");
		vec = masses[index.asInteger][key];
		this.prAxis(axis);
		vec[axis] = if(add) { vec[axis] + value } { value };
	}

	// Sets a field of an element to a number, or binds it to a parameter:
	// \name (factor 1) or (\name -> factor). kind: \mass, \link or \nl.
	prSet { |kind, index, key, value|
		var list = switch(kind, \mass, { masses }, \link, { links }, \nl, { nlLinks }, \x, { xLinks });
		if(this.prIsIndex(index, list.size).not) {
			Error("MSSModel: no % at index %".format(kind, index)).throw
		};
		index = index.asInteger;
		this.prSetField(list[index], kind, index, key, value)
	}

	// prSet on the element itself (the builders' path: no list lookup).
	prSetField { |element, kind, index, key, value|
		var field, name, factor, p;
		if(value.isNumber) {
			// finite iff value - value is 0 (inline: a closure for the message would cost more)
			if((value - value) != 0) { this.prCheckFinite(value, "% %: %".format(kind, index, key)) };
			element[key] = value.asFloat; ^this
		};
		field = if(key == \m) { \mass } { key };
		if(MSSProtocol.fieldCodes[field].isNil) { Error("MSSModel: % cannot follow a parameter; give a number".format(key)).throw };
		case
		{ value.isKindOf(Symbol) } { name = value; factor = 1 }
		{ value.isKindOf(Association) } { name = value.key; factor = value.value }
		{ Error("MSSModel: % must be a number, \\param or (\\param -> factor), not %".format(key, value)).throw };
		p = this.paramIndex(name);
		if(p.isNil) { Error("MSSModel: unknown parameter '%'; declare it with .param".format(name)).throw };
		element[key] = factor * params[p][1];
		paramBindings.add((param: p, field: field, index: index, factor: factor));
	}

	prAddToGroup { |group, kind, index|
		group = group ? currentGroup;
		if(group.notNil) {
			if(group.isKindOf(Symbol)) { this.prGroupList(group, kind).add(index) } {
				group.asArray.do { |g| this.prGroupList(g.asSymbol, kind).add(index) }
			}
		}
	}

	// The List of group name's elements of kind (made if need be).
	prGroupList { |name, kind|
		var entry = groups[name];
		if(entry.isNil) {
			entry = (masses: List.new, links: List.new, nlLinks: List.new, xLinks: List.new);
			groups[name] = entry;
		};
		^entry[kind] ?? { entry[kind] = List.new }
	}

	prAddIn { |kind, inlet, mass, gain, axis|
		this.prCheckMass(mass, "input binding"); this.prAxis(axis);
		if(inlet.isNumber.not or: { inlet.frac != 0 } or: { inlet < 0 }) { Error("input binding: bad inlet %".format(inlet)).throw };
		this.prCheckFinite(gain, "input binding: gain"); this.prCheckInlet(inlet, inBindings.size);
		inBindings.add((kind: kind, axis: axis, inlet: inlet.asInteger, mass: mass.asInteger, gain: gain));
		^inBindings.size - 1
	}

	prAddOut { |kind, outlet, mass, gain, axis|
		this.prCheckMass(mass, "output binding"); this.prAxis(axis);
		if(outlet.isNumber.not or: { outlet.frac != 0 } or: { outlet < 0 }) { Error("output binding: bad outlet %".format(outlet)).throw };
		this.prCheckFinite(gain, "output binding: gain");
		outBindings.add((kind: kind, axis: axis, outlet: outlet.asInteger, mass: mass.asInteger, gain: gain));
		^outBindings.size - 1
	}
}
