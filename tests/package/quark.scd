// The folder as a Quark: its MSS.quark parses, names the package and the version the build
// and the CHANGELOG give, and Quarks.install adds the folder to the class library.
// args: QUARK_DIR (a folder named MSS) VERSION
(
var args = thisProcess.argv, dir = args[0], version = args[1];
var failed = 0, check = { |ok, what| if(ok) { ("ok: " ++ what).postln } { failed = failed + 1; ("FAIL: " ++ what).postln } };
var quark = Quark.fromLocalPath(dir);
check.(quark.data[\name] == "MSS", "MSS.quark names the package MSS (got %)".format(quark.data[\name]));
check.(quark.version == version, "MSS.quark's version % is the build's %".format(quark.version, version));
check.(quark.data[\summary].size > 20, "MSS.quark has a summary");
check.(File.exists(dir +/+ "HelpSource" +/+ quark.data[\schelp] ++ ".schelp"), "its schelp % exists".format(quark.data[\schelp]));
check.(quark.isCompatible, "it is compatible with this SuperCollider");
Quarks.install(dir);
check.(LanguageConfig.includePaths.any { |p| p.withoutTrailingSlash == dir.withoutTrailingSlash },
	"Quarks.install adds the folder to the class library (%)".format(LanguageConfig.includePaths));
"% failed".format(failed).postln;
(failed == 0).if { 0.exit } { 1.exit };
)
