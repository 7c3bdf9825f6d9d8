// A library compiled from an installed copy only (a Quark folder or `make install`'s
// Extensions/MSS): its classes come from there, its help is found, and its plugins render
// docs/pmpd-scenarios.md §S1 (the harmonic oscillator) exactly.
// args: ROOT (the installed package folder) PLUGIN_DIR
(
var args = thisProcess.argv, root = args[0].withoutTrailingSlash, plugins = args[1];
var failed = 0, check = { |ok, what| if(ok) { ("ok: " ++ what).postln } { failed = failed + 1; ("FAIL: " ++ what).postln } };
var finish = { "% failed".format(failed).postln; (failed == 0).if { 0.exit } { 1.exit } };
var k = 0.1, w = acos(1 - (k / 2)), m, stray;
check.(MSSModel.filenameSymbol.asString.beginsWith(root), "MSSModel is compiled from % (%)".format(root, MSSModel.filenameSymbol));
// sclang compiles every .sc file under a Quark's folder but those in folders named `ignore`
// (or `help`): the tests' classes (tests/sclang/ignore/classes) stay out of a user's library
stray = Class.allClasses.reject(_.isMetaClass).select { |c|
	var file = c.filenameSymbol.asString;
	file.beginsWith(root) and: { file.beginsWith(root +/+ "classes").not }
}.collect(_.name);
check.(stray.isEmpty, "every class of the package is compiled from %/classes (not: %)".format(root, stray));
SCDoc.indexAllDocuments;
["Classes/MSSModel", "Classes/MSS1D", "Classes/MSSString", "Overviews/MSS"].do { |name|
	var doc = SCDoc.documents[name];
	check.(doc.notNil and: { doc.fullPath.asString.beginsWith(root) }, "help % is found in the package".format(name));
};
// the pages the help cites, where the guide "MSS for pmpd users" says they are
["docs/pmpd-behaviour.md", "docs/pmpd-scenarios.md"].do { |page|
	check.(File.exists(MSSModel.filenameSymbol.asString.dirname.dirname +/+ page), "% is in the package".format(page));
};
m = MSSModel.fromPmpd(1, [[\mass, 0, 0], [\mass, 1, 1], [\link, 0, 1, k, 0], [\outPos, 0, 1, 1]]);
MSSRender.pluginPaths = [plugins, "/usr/lib/SuperCollider/plugins"]; // the core UGens too
fork {
	var path = PathName.tmp +/+ "mss-package-%.wav".format(1000000.rand), cond = Condition.new, ok = false;
	MSSRender.nrt(path, { MSS1D.ar(m) }, [m], 0.02, numChannels: 1, action: { |success| ok = success; cond.unhang });
	cond.hang;
	check.(ok, "the installed plugins render");
	if(ok) {
		var file = SoundFile.openRead(path), data = FloatArray.newClear(file.numFrames);
		var err;
		file.readData(data); file.close; File.delete(path);
		// the first 512 samples (the synth is freed at the end: the last block is silent)
		err = data.keep(512).collect { |x, n| (x - (cos((w * (n + 1)) + (w / 2)) / cos(w / 2))).abs }.maxItem;
		check.(data.size >= 512 and: { err < 2e-6 }, "the render is the analytic oscillator (max error %)".format(err));
	};
	finish.();
};
)
