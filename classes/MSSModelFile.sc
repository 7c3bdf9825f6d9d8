// Model files: MSSModel.write(path) saves everything a model holds as a readable,
// diff-friendly text file (a SuperCollider Event literal, one element per line, element
// index in a comment); MSSModel.read(path) loads it (also a hand-written or edited one:
// missing fields take addMass / addLink defaults). The live Buffer is not saved.

+ MSSModel {
	// The file layout's version (bumped when it changes incompatibly).
	*fileFormat { ^1 }

	// Writes the model to path (text). Returns the model.
	write { |path|
		var file = File(path.standardizePath, "w");
		if(file.isOpen.not) { Error("MSSModel.write: cannot open % for writing".format(path)).throw };
		protect { file.write(this.asFileString) } { file.close };
		^this
	}

	// Reads a model file written by write (or by hand).
	*read { |path|
		var text, data;
		path = path.standardizePath;
		if(File.exists(path).not) { Error("MSSModel.read: no file %".format(path)).throw };
		text = File.readAllString(path);
		data = text.interpret;
		if(data.isKindOf(Dictionary).not) {
			Error("MSSModel.read: % is not a model file (it must hold one Event literal: ( dim: 1, masses: [...], ... ))".format(path)).throw
		};
		^this.fromFileData(data)
	}

	// A model from the Event a model file holds.
	*fromFileData { |data|
		var format = data[\format] ? MSSModel.fileFormat;
		if(format > MSSModel.fileFormat) {
			Error("MSSModel.read: file format % is newer than this MSS reads (%)".format(format, MSSModel.fileFormat)).throw
		};
		^this.new(data[\dim] ? 1).prFromFileData(data)
	}

	// The file's text.
	asFileString {
		var str = CollStream.new, lit = { |v| MSSModel.prLiteral(v) };
		var list = { |name, items, func|
			str << name << ": [";
			if(items.isEmpty) { str << "],\n" } {
				str << "\n";
				items.do { |item, i|
					str << "\t" << func.value(item) << (if(i < (items.size - 1)) { "," } { "" }) << " // " << i << "\n"
				};
				str << "],\n";
			}
		};
		var fields = { |e, keys| "(" ++ keys.collect { |k| k ++ ": " ++ lit.(e[k]) }.join(", ") ++ ")" };
		var structures = this.tryPerform(\structures) ? [];
		str << "// MSSModel file, format " << MSSModel.fileFormat << ": a SuperCollider Event literal, one element a line.\n";
		str << "// Load with MSSModel.read(path). Indices count from 0. " << this.asString << "\n(\n";
		str << "format: " << MSSModel.fileFormat << ",\n";
		str << "dim: " << dim << ",\n";
		str << "numInlets: " << lit.(numInlets) << ",\n";
		str << "numOutlets: " << lit.(numOutlets) << ",\n";
		str << "minBounds: " << lit.(minBounds) << ",\n";
		str << "maxBounds: " << lit.(maxBounds) << ",\n";
		list.("params", params, { |p| lit.(p) });
		list.("masses", masses, { |m|
			// the mass extras only where set (MSSModelNonlinear.sc)
			fields.(m, #[\m, \x, \v, \f, \dEnv, \dEnvOffset] ++ #[\speedLimit, \overdamp, \min, \max].select { |k|
				m[k].notNil and: { m[k] != 0 }
			})
		});
		list.("links", links, { |l| fields.(l, #[\m1, \m2, \k, \d, \l0, \lPrev]) });
		list.("nlLinks", nlLinks, { |l| fields.(l, #[\m1, \m2, \nlK, \nlD, \nlPow, \nlL0, \nlLMin, \nlLMax, \lStore]) });
		list.("inBindings", inBindings, { |b|
			fields.(b.copy.put(\kind, [\pos, \force][b[\kind]] ? b[\kind]), #[\kind, \inlet, \mass, \gain, \axis])
		});
		list.("outBindings", outBindings, { |b|
			fields.(b.copy.put(\kind, [\pos, \speed, \speedNorm][b[\kind]] ? b[\kind]), #[\kind, \outlet, \mass, \gain, \axis])
		});
		list.("paramBindings", paramBindings, { |b| fields.(b, #[\param, \field, \index, \factor]) });
		// the nonlinear parts (MSSModelNonlinear.sc); a table's Buffer is saved as its number
		list.("tables", tables, { |t| lit.(if(t[\data].notNil) { (data: t[\data]) } { (bufnum: this.tableBufnum(tables.indexOf(t))) }) });
		list.("xLinks", xLinks, { |x| fields.(x, #[\law, \m1, \m2, \m3, \lPrev, \kTable, \kCount, \dTable, \dCount] ++ this.class.xLinkKeys) });
		list.("interactors", interactors, { |it| fields.(it, #[\kind, \masses, \p, \tables]) });
		str << "gravity: " << lit.(gravity) << ",\n";
		str << "stepOrder: " << lit.(stepOrder) << ",\n";
		// how the UGen steps it
		str << "integrator: " << lit.(integrator) << ", substeps: " << lit.(substeps) << ", precision: " << lit.(precision)
			<< ", onDiverge: " << lit.(onDiverge) << ", statusOutput: " << lit.(statusOutput) << ",\n";
		list.("groups", groups.keys.asArray.sort, { |name|
			"[" ++ lit.(name) ++ ", " ++ fields.(groups[name], #[\masses, \links, \nlLinks, \xLinks]) ++ "]"
		});
		list.("structures", structures, { |s| lit.(s) });
		str << "currentGroup: " << lit.(currentGroup) << "\n)\n";
		^str.contents
	}

	// ---- private ----

	// Text for a value that reads back as the same value (floats: the shortest digits
	// that give the same double).
	*prLiteral { |v|
		var s;
		^case
		{ v.isNil } { "nil" }
		{ v.isKindOf(Float) } {
			case
			{ v == inf } { "inf" } { v == -inf } { "-inf" } { v.isNaN } { "(0.0 / 0.0)" }
			{
				s = v.asString;
				if(s.interpret != v) { s = (15 .. 17).collect { |p| v.asStringPrec(p) }.detect { |t| t.interpret == v } ?? { v.asStringPrec(17) } };
				s = s.replace("e+", "e");
				if(s.includes($.).not and: { s.includes($e).not }) { s = s ++ ".0" };
				s
			}
		}
		{ v.isKindOf(Integer) } { v.asString }
		{ v.isKindOf(Symbol) } { v.asCompileString }
		{ v.isString } { v.asCompileString }
		{ v.isKindOf(Boolean) } { v.asString }
		{ v.isKindOf(Association) } { "(" ++ this.prLiteral(v.key) ++ " -> " ++ this.prLiteral(v.value) ++ ")" }
		{ v.isKindOf(Dictionary) } {
			if(v.keys.every { |k| k.isKindOf(Symbol) and: { k.asString.first.isLower } and: { k.asString.every { |c| c.isAlphaNum or: { c == $_ } } } }) {
				"(" ++ v.keys.asArray.sort.collect { |k| k ++ ": " ++ this.prLiteral(v[k]) }.join(", ") ++ ")"
			} {
				"%.newFrom([%])".format(if(v.isKindOf(Event)) { "Event" } { v.class.name },
					v.keys.asArray.sort { |a, b| a.asString <= b.asString }.collect { |k| this.prLiteral(k) ++ ", " ++ this.prLiteral(v[k]) }.join(", "))
			}
		}
		{ v.isKindOf(SequenceableCollection) } { "[" ++ v.asArray.collect { |x| this.prLiteral(x) }.join(", ") ++ "]" }
		{ v.asCompileString }
	}

	prFromFileData { |data|
		// numbers keep the type they have in the file (the Buffer holds floats anyway)
		var num = { |v, default = 0.0| v ? default };
		var vec = { |v| if(v.isNil) { 0.0 ! dim } { v.asArray.extend(dim, 0.0) } };
		var inKinds = (pos: 0, force: 1), outKinds = (pos: 0, speed: 1, speedNorm: 2);
		var list;
		this.clear;
		numInlets = data[\numInlets]; numOutlets = data[\numOutlets];
		currentGroup = data[\currentGroup];
		data[\minBounds] !? { |b| minBounds = b.asArray.extend(3, -1e6) };
		data[\maxBounds] !? { |b| maxBounds = b.asArray.extend(3, 1e6) };
		(data[\params] ? []).do { |p| params.add([p[0].asSymbol, p[1]]) };
		(data[\masses] ? []).do { |m|
			if(m.isNumber) { m = (m: m) }; // a bare number: a mass of that M at 0
			masses.add((m: num.(m[\m], 1), x: vec.(m[\x]), v: vec.(m[\v]), f: vec.(m[\f]),
				dEnv: num.(m[\dEnv]), dEnvOffset: num.(m[\dEnvOffset]),
				speedLimit: num.(m[\speedLimit]), overdamp: num.(m[\overdamp])));
			m[\min] !? { |b| masses.last[\min] = b.asArray };
			m[\max] !? { |b| masses.last[\max] = b.asArray };
		};
		(data[\links] ? []).do { |l|
			var len = this.prFileLength(l[\m1], l[\m2]);
			links.add((m1: l[\m1].asInteger, m2: l[\m2].asInteger, k: num.(l[\k]), d: num.(l[\d]),
				l0: num.(l[\l0], len), lPrev: num.(l[\lPrev], len)))
		};
		(data[\nlLinks] ? []).do { |l|
			var len = this.prFileLength(l[\m1], l[\m2]), e;
			e = (m1: l[\m1].asInteger, m2: l[\m2].asInteger, nlK: num.(l[\nlK]), nlD: num.(l[\nlD]),
				nlPow: num.(l[\nlPow], 1), nlL0: num.(l[\nlL0]), nlLMin: num.(l[\nlLMin], -1e6), nlLMax: num.(l[\nlLMax], 1e6));
			e[\lStore] = num.(l[\lStore], if(dim == 1) { len - e[\nlL0] } { len });
			nlLinks.add(e)
		};
		(data[\inBindings] ? []).do { |b|
			inBindings.add((kind: inKinds[b[\kind]] ? b[\kind], axis: (b[\axis] ? 0).asInteger,
				inlet: (b[\inlet] ? 0).asInteger, mass: b[\mass].asInteger, gain: b[\gain] ? 1))
		};
		(data[\outBindings] ? []).do { |b|
			outBindings.add((kind: outKinds[b[\kind]] ? b[\kind], axis: (b[\axis] ? 0).asInteger,
				outlet: (b[\outlet] ? 0).asInteger, mass: b[\mass].asInteger, gain: b[\gain] ? 1))
		};
		(data[\paramBindings] ? []).do { |b|
			var p = if(b[\param].isNumber) { b[\param].asInteger } { this.paramIndex(b[\param]) };
			if(p.isNil) { Error("MSSModel.read: a parameter binding names an unknown parameter '%'".format(b[\param])).throw };
			paramBindings.add((param: p, field: b[\field].asSymbol, index: b[\index].asInteger, factor: b[\factor] ? 1))
		};
		(data[\tables] ? []).do { |t| tables.add(if(t[\data].notNil) { (data: t[\data].asArray) } { (bufnum: t[\bufnum].asInteger) }) };
		(data[\xLinks] ? []).do { |x| xLinks.add(x.copy) };
		(data[\interactors] ? []).do { |it| interactors.add(it.copy) };
		data[\gravity] !? { |g| gravity = g.asArray };
		data[\stepOrder] !? { |o| stepOrder = o.asSymbol };
		data[\integrator] !? { |v| this.integrator = v };
		data[\substeps] !? { |v| this.substeps = v };
		data[\precision] !? { |v| this.precision = v };
		data[\onDiverge] !? { |v| this.onDiverge = v };
		data[\statusOutput] !? { |v| statusOutput = v };
		(data[\groups] ? []).do { |g|
			groups[g[0].asSymbol] = (masses: List.newFrom(g[1][\masses] ? []), links: List.newFrom(g[1][\links] ? []),
				nlLinks: List.newFrom(g[1][\nlLinks] ? []), xLinks: List.newFrom(g[1][\xLinks] ? []))
		};
		list = this.tryPerform(\structures);
		if(list.notNil) { (data[\structures] ? []).do { |s| list.add(s) } };
		this.tryPerform(\validate);
	}

	prFileLength { |m1, m2|
		^if(m1.isNumber and: { m2.isNumber } and: { m1 < masses.size } and: { m2 < masses.size }) {
			this.currentLength(m1.asInteger, m2.asInteger)
		} { 0 }
	}
}
