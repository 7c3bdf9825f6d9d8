// Renders a pmpd / pmpd2d / pmpd3d (control-rate) scene with MSS in NRT (bin/mss-pmpd
// --control; docs/pmpd-behaviour.md §control-renderer). Exits 0 on success.
// The model plays with MSS1D/2D/3D.kr and stepOrder \control: one control block is one bang.
// Block 0 runs the STEP 0 messages (the model itself, built with MSSModel.pmpd) and does bang
// 1; block s (1..N) runs the script messages of STEP s, then the record messages, then does
// bang s + 1: so the record messages of step s see the state after bang s and the script of
// step s, as in a Pd patch ([t b b]: bang, then the messages). In NRT the UGen posts the
// queries' answers (mss_answer lines: plugins/MSS/MSS.cpp printAnswer), read back here from
// the server's output and written in pmpd's form.
(
var fail = { |text| ("mss-pmpd: " ++ text).postln; 1.exit; this.halt };
var args = thisProcess.argv;
var scenePath, outPath, scene, num, atoms, object, dim, steps, script, record, model, ugenClass;
var capacity, def, defName = \mssPmpdControl, ctl, score, block, rate = 48000, tmpDir, oscPath, wavPath;
var options, cmd, output, answers, out, tags, asPmpd, json, names, later, marker = -8388607, groupsAt;
var getOf, isOutput = { |sel| MSSController.outputSpec(sel).notNil }, logPath;

if(args.size != 2) { fail.("usage: mss-pmpd --control SCENE.json OUT.json") };
scenePath = args[0];
outPath = args[1];
// MSSJSON, not String:parseJSON, which can crash sclang on a large scene (MSSJSON.sc)
scene = try { MSSJSON.read(scenePath) } { |e| fail.("cannot read scene file %: %".format(scenePath, e.errorString)) };
if(scene.isKindOf(Dictionary).not) { fail.("scene file % does not hold a JSON object".format(scenePath)) };

// JSON numbers arrive as Integers and Floats (an integer stays an Integer: it may be an
// index); a string that is a number is one too, any other a Symbol (pmpd's Ids and symbols).
num = { |s|
	var str = s.asString;
	case
	{ s.isNumber } { s }
	{ "^-?[0-9]+$".matchRegexp(str) } { str.asInteger }
	{ "^-?([0-9]+\\.?[0-9]*|\\.[0-9]+)([eE][-+]?[0-9]+)?$".matchRegexp(str) } { str.asFloat }
	{ str.asSymbol }
};
atoms = { |m, what|
	if(m.isKindOf(Array).not or: { m.isEmpty }) { fail.("% must be [SELECTOR, ARGS...], not %".format(what, m)) };
	// a list where pmpd names an array (addL Id array): its values, an Array
	[m[0].asSymbol] ++ m.drop(1).collect { |a| if(a.isKindOf(Array)) { a.collect(num) } { num.(a) } }
};

object = (scene["object"] ? "pmpd").asSymbol;
dim = (pmpd: 1, pmpd2d: 2, pmpd3d: 3)[object];
if(dim.isNil) { fail.("object must be pmpd, pmpd2d or pmpd3d, not %".format(object)) };
steps = num.(scene["steps"] ? 0);
if(steps.isInteger.not or: { steps < 0 }) { fail.("steps must be a whole number >= 0") };
script = (scene["script"] ? []).collect { |e, i|
	var step;
	if(e.isKindOf(Array).not or: { e.size != 2 }) { fail.("script entry % must be [STEP, [SELECTOR, ARGS...]]".format(i)) };
	step = num.(e[0]);
	if(step.isInteger.not or: { step < 0 } or: { step > steps }) {
		fail.("script entry %: STEP must be a whole number from 0 to %, not %".format(i, steps, e[0]))
	};
	[step, atoms.(e[1], "script entry %".format(i))]
};
record = (scene["record"] ? []).collect { |m, i| atoms.(m, "record entry %".format(i)) };
// pmpd's get attribute [index | Id]: asked as the record query it reads (MSSController.get)
getOf = { |m|
	var attr = m[1], named = attr.asString.endsWith("Name");
	var base = if(named) { attr.asString.drop(-4).asSymbol } { attr };
	(massesPos: \massPos, massesSpeeds: \massSpeed, massesForces: \massForce, linksPos: \linkEnd)[base] !? { |ask|
		(ask: ask, named: named, selector: if(base == \linksPos) { \linksPosNo } {
			(attr ++ case { m.size < 3 } { "" } { m[2].isKindOf(Symbol) } { "Id" } { "No" }).asSymbol })
	}
};
record = record.collect { |m, i|
	if(m[0] == \get) {
		var g = getOf.(m);
		if(g.isNil) { fail.("record entry %: get has no attribute % (massesPos, massesSpeeds, massesForces, linksPos and their Name forms)".format(i, m[1])) };
		[g[\ask]] ++ m.drop(2) ++ [g]
	} { m }
};
record.do { |m, i|
	if(MSSController.queryNames.includes(m[0]).not) {
		fail.("record entry %: % is not a message whose output MSS can record (it records %)".format(i, m[0], MSSController.queryNames))
	}
};

// the model: the STEP 0 messages, in order, before the first bang
model = MSSModel(dim);
model.stepOrder = \control;
script.do { |e, i|
	// outputs (lists, tables, get, infosL) change no model: at STEP 0 there is no server yet
	if(e[0] == 0 and: { isOutput.(e[1][0]).not } and: { #[\get, \infosL].includes(e[1][0]).not }) {
		try { model.pmpd(*e[1]) } { |err| fail.("script entry % (%): %".format(i, e[1][0], err.errorString)) }
	}
};
// massInfo Id / linkInfo Id (pmpd: every element of the Id): one record message per element
// of the group as the STEP 0 messages made it
record = record.collect { |m|
	case
	// massDistance with Ids: one record message per pair (MSSController.prDistancePairs)
	{ m[0] == \massDistance and: { m.drop(1).any(_.isKindOf(Symbol)) } } {
		var pairs = try { MSSController(1000, model, 0).prDistancePairs(m.drop(1)) } { |err|
			fail.("record: %: %".format(m, err.errorString)) };
		pairs.collect { |p| [\massDistance] ++ p }
	}
	{ #[\massInfo, \linkInfo].includes(m[0]) and: { m[1].isKindOf(Symbol) } } {
		var kind = if(m[0] == \massInfo) { \masses } { \xLinks };
		if(model.groups[m[1]].isNil) { fail.("record: % %: no such Id (group) in the model".format(m[0], m[1])) };
		model.group(m[1], kind).asArray.sort.collect { |i| [m[0], i] }
	} { [m] }
}.flatten(1);
model.buffer = 0;
// no output binding: the answers are the outputs (a binding would keep its mass from delMass)
model.numOutlets = max(1, model.outlets);
ugenClass = [MSS1D, MSS2D, MSS3D][dim - 1];
// room for what later script messages create (control links: the UGen's spare xlinks)
later = script.select { |e| e[0] > 0 }.collect { |e| e[1][0] };
capacity = (masses: model.numMasses + later.occurrencesOf(\mass),
	links: model.numLinks + later.occurrencesOf(\link), nlLinks: model.numNLLinks + later.occurrencesOf(\NLlink),
	inBindings: model.inBindings.size, outBindings: model.outBindings.size + 1 + later.count { |s| s.asString.beginsWith("out") });
def = SynthDef(defName, { Out.kr(0, ugenClass.kr(model, numOutputs: model.numOutlets, capacity: capacity)) });

block = 64 / rate;
ctl = MSSController(1000, model, defName: defName);
score = List.new;
model.bufferMessages(0).do { |msg| score.add([0.0, msg]) };
score.add([0.0, [\d_recv, def.asBytes]]);
score.add([0.0, [\s_new, defName, 1000, 0, 0]]);
// a record message's tag, for the server a number (its place in the record list)
tags = record.collect { |m| if(ctl.class.testKinds[m[0]].notNil) { m[1] } };
// the model's groups (pmpd's Ids) after each step's script, for the answers of that step
// (delMass, setMassId ... change them as the steps go)
groupsAt = Array.newClear(steps + 1);
(1 .. steps).do { |s|
	var mine = script.select { |e| e[0] == s };
	mine.do { |e, j|
		var t = (s + (0.1 + (0.3 * j / (mine.size + 1)))) * block;
		// get and infosL: answers only (the script's own are not recorded)
		if(#[\get, \infosL].includes(e[1][0])) { e = [e[0], [\massNumber]] };
		try { ctl.scoreEvents(t, *e[1]).do { |ev| score.add(ev) } } { |err|
			fail.("script entry at step % (%): %".format(s, e[1][0], err.errorString))
		}
	};
	groupsAt[s] = model.groups.deepCopy;
	// a marker before the record messages: answers before it are the script's own (not recorded)
	score.add([(s + 0.45) * block] ++ ctl.msgs(\testMassNumber, marker));
	record.do { |m, k|
		var t = (s + (0.5 + (0.3 * k / (record.size + 1)))) * block, a = m.drop(1);
		if(tags[k].notNil) { a = [k] ++ a.drop(1) };
		if(a.notEmpty and: { a.last.isKindOf(Event) }) { a = a.drop(-1) }; // a get's form
		try { score.add([t] ++ ctl.msgs(m[0], *a)) } { |err|
			fail.("record entry % (%): %".format(k, m[0], err.errorString))
		}
	}
};
score = Score(score.asArray);

tmpDir = PathName.tmp +/+ "mss-pmpd-control-" ++ 1000000.rand;
File.mkdir(tmpDir);
oscPath = tmpDir +/+ "score.osc";
wavPath = tmpDir +/+ "out.wav";
score.writeOSCFile(oscPath, 0, (steps + 2) * block);
options = ServerOptions.new
	.numOutputBusChannels_(1).numInputBusChannels_(0).sampleRate_(rate).blockSize_(64)
	.memSize_(2 ** 18).maxSynthDefs_(16).loadDefs_(false).verbosity_(-1)
	.ugenPluginsPath_(["MSS_BUILD_DIR".getenv +/+ "plugins", "/usr/lib/SuperCollider/plugins"]);
// scsynth only: supernova 3.13 runs a Score's bundles in other blocks in NRT (measured: the
// steps come out shifted), so the step a message lands in would not be pmpd's
cmd = "scsynth -N" + oscPath.quote + "_" + wavPath.quote + rate + "WAV float" + options.asOptionsString;
// the server's output through a file: unixCmdGetStdOut loses parts of long lines (a list
// answer's replies are lines of 254 values)
logPath = tmpDir +/+ "server.log";
(cmd + ">" + logPath.quote + "2>&1").systemCmd;
output = File.readAllString(logPath);
File.delete(oscPath); File.delete(wavPath); File.delete(logPath); File.delete(tmpDir);

// the answers, by block: [path, values]; other lines (the server's refusals) are passed on
answers = Array.fill(steps + 2, { List.new });
output.split($\n).do { |line|
	var w = line.split($ ).reject(_.isEmpty);
	if(w.first == "mss_answer") {
		var b = w[1].asInteger;
		if(b >= 0 and: { b < answers.size }) { answers[b].add([w[4].asSymbol, w.drop(6).collect(_.asFloat)]) }
	} {
		if(line.contains("MSS")) { line.postln }
	}
};

// an answer in pmpd's form: [outlet, selector, atoms...] lines (pmpd's objects have one
// outlet, 0); the tag of a test back as the scene gave it
asPmpd = { |m, k, v, s|
	var sel = m[0], tag = { m[1] }, groups = groupsAt[s] ? model.groups;
	var groupsOf = { |i, kind = \masses| groups.keys.asArray.sort.select { |g| (groups[g][kind] ? []).includes(i) } };
	case
	{ sel == \massInfo } {
		// pmpd: massInfo i Id mobile M D2 x.. v.. f.. (a mass without Id: pmpd's "mass"; a
		// fixed mass's M is -M in MSS)
		var i = v[0].asInteger, mobile = v[2] > 0;
		[[0, \massInfo, i, groupsOf.(i).first ? \mass, if(mobile) { 1 } { 0 },
			v[3].abs, v[4]] ++ v.drop(5)]
	}
	{ sel == \testMass or: { sel == \testLink } } {
		// pmpd: one message per passing element, testMass tag index (pmpd2d: from the last down)
		var idx = v.drop(2).collect(_.asInteger);
		if(dim == 2 and: { sel == \testMass }) { idx = idx.reverse };
		idx.collect { |i| [0, sel, tag.value, i] }
	}
	{ ctl.class.testKinds[sel].notNil } { [[0, sel, tag.value] ++ v.drop(1)] }
	{ sel == \linkInfo } {
		[[0, sel, MSSModel.lawCodes.findKeyForValue(v[0].asInteger) ? v[0]] ++ v.drop(1)]
	}
	{ isOutput.(sel) } {
		var spec = MSSController.outputSpec(sel), get = m.last, id = m[1];
		switch(spec[\output],
			// a record [count, index, values...]: pmpd's [Id, index, values...]
			\record, {
				var i = v[1].asInteger, idOf = if(id.isKindOf(Symbol)) { id } {
					groupsOf.(i, spec[\of]).first ?? { if(spec[\of] == \masses) { \mass } { \link } } };
				if(get.isKindOf(Event)) {
					[[0, get[\selector]] ++ (if(get[\named]) { [idOf] } { [i] }) ++ v.drop(2)]
				} { [[0, sel, idOf, i] ++ v.drop(2)] }
			},
			\distance, { [[0, if(dim == 2) { \pmpd2d_distance } { \distance }] ++ v] },
			{ [[0, sel] ++ v] }
		)
	}
	{ [[0, sel] ++ v] }
};
out = (1 .. steps).collect { |s|
	var got = answers[s].copy, lines = List.new, at;
	at = got.detectIndex { |a| a[0] == '/mss_testMassNumber' and: { a[1][0] == marker } };
	got = if(at.isNil) { [] } { got.drop(at + 1) };
	record.do { |m, k|
		var path = ("/mss_" ++ m[0]).asSymbol, taken = 0, form = MSSController.outputSpec(m[0]) !? { |c| c[\output] };
		// massInfo / linkInfo without an index: one answer per element
		var many = #[\massInfo, \linkInfo].includes(m[0]) and: { m.size == 1 };
		case
		{ form == \list } {
			// the replies of one list: first, total, values... (put together)
			var values = List.new, total = 1;
			while { got.notEmpty and: { got.first[0] == path } and: { values.size < total } } {
				var v = got.removeAt(0)[1];
				total = v[1].asInteger;
				values.addAll(v.drop(2).keep(total - v[0].asInteger));
			};
			lines.add([0, m[0]] ++ values.asArray)
		}
		{ form == \record } {
			// one reply per element, the first value says how many
			var n = 1;
			while { got.notEmpty and: { got.first[0] == path } and: { taken < n } } {
				var v = got.removeAt(0)[1];
				n = v[0].asInteger;
				lines.addAll(asPmpd.(m, k, v, s));
				taken = taken + 1
			}
		}
		{
			while { got.notEmpty and: { got.first[0] == path } and: { many or: { taken == 0 } } } {
				lines.addAll(asPmpd.(m, k, got.removeAt(0)[1], s));
				taken = taken + 1
			}
		}
	};
	lines
};

// JSON: numbers as they are (integers plain, floats with 9 significant digits), symbols as strings
json = { |a|
	case
	{ a.isKindOf(Symbol) or: { a.isKindOf(String) } } { a.asString.asCompileString }
	{ a.isInteger } { a.asString }
	{ a.isNaN or: { a.abs == inf } } { "null" }
	{ a.frac == 0 and: { a.abs < 1e15 } } { a.asInteger.asString }
	{ a.asStringPrec(9) }
};
File.use(outPath, "w", { |f|
	f.write("{\"steps\": [");
	out.do { |lines, s|
		if(s > 0) { f.write(",") };
		f.write("\n  [");
		f.write(lines.collect { |l| "[" ++ l.collect(json).join(", ") ++ "]" }.join(", "));
		f.write("]");
	};
	f.write("\n]}\n");
});
0.exit;
)
