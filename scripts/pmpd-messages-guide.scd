// Writes HelpSource/Guides/MSS_pmpd_Messages.schelp: every message of pmpd's objects
// (docs/pmpd-messages.tsv) with what it is in MSS, read from the protocol table
// (MSSProtocol: the server's commands, their roles and output forms) and from
// MSSController and MSSModel, so that the table says what the code does.
//   scripts/sclang-run scripts/pmpd-messages-guide.scd [OUTPUT]   (default: the guide's file)
// The test guides.pmpd_messages fails while the committed file differs from what this writes.
(
var repo = "MSS_SOURCE_DIR".getenv;
var outPath = thisProcess.argv[0] ? (repo +/+ "HelpSource/Guides/MSS_pmpd_Messages.schelp");
var objectNames = Dictionary["~1" -> "pmpd~", "~2" -> "pmpd2d~", "~3" -> "pmpd3d~", "c1" -> "pmpd", "c2" -> "pmpd2d",
	"c3" -> "pmpd3d"];
var rows = File.readAllString(repo +/+ "docs/pmpd-messages.tsv").split($\n)
	.reject { |l| l.isEmpty or: { l[0] == $# } }.collect { |l| l.split($\t) };
var code = { |text| "code::" ++ text ++ "::" };
var call = { |receiver, sel, rest = ""| code.(receiver ++ "(\\" ++ sel ++ rest ++ ")") };
var describe = { |sel|
	var c = MSSProtocol.commands[sel], list = ", ..."; // the arguments: the family's row in MSS_for_pmpd_users
	case
	{ sel == \bang } {
		["the step", "a pmpd object steps once per bang: " ++ code.("MSS1D.kr(model, trig: Impulse.kr(50))")
			++ " steps once per trigger (link::Guides/MSS_for_pmpd_users#The clock::); without code::trig::, once per control block"]
	}
	{ c.isNil and: { MSSController.commandNames.includes(sel) } } {
		["the language's Ids", call.("c.send", sel, list) ++ ", " ++ call.("m.pmpd", sel, list)
			++ ": Ids are the model's groups (the server knows none)"]
	}
	{ c.isNil } {
		["MSSController method", code.("c.%".format(sel)) ++ " (link::Classes/MSSController#-%::)".format(sel)]
	}
	{ c[\output].notNil } {
		var what = (
			list: "a list: one Array", record: "one answer per element", mean: "a mean", std: "a standard deviation",
			number: "a count", table: "a table: the Buffer is written at the end of the step",
			testTable: "a table: one flag per element in the Buffer"
		)[c[\output]] ? c[\output].asString;
		if(#[\table, \testTable].includes(c[\output])) {
			["output, " ++ what, call.("c.send", sel, ", buffer, ...")]
		} {
			["output, " ++ what, call.("c.query", sel, ", [...], action")]
		}
	}
	{ c[\role] == \query } { ["query", call.("c.query", sel, ", [...], action")] }
	{
		var role = (set: "sets", create: "creates (needs capacity live)", restructure: "restructures")[c[\role]];
		["unit command, " ++ role, call.("c.send", sel, list) ++ ", " ++ call.("m.pmpd", sel, list)]
	}
};
var lines = List[
	"title:: MSS pmpd Messages",
	"summary:: Every message of pmpd's objects (pmpd~, pmpd2d~, pmpd3d~, pmpd, pmpd2d, pmpd3d) and what it is in MSS",
	"categories:: Libraries>MSS",
	"related:: Guides/MSS_for_pmpd_users, Classes/MSSController, Classes/MSSModel, Classes/MSSProtocol",
	"",
	"description::",
	"The " ++ rows.size ++ " selectors that pmpd's current objects accept (from their source), one row each: which objects take it, what it is in MSS, and how to send it. code::c:: is an link::Classes/MSSController:: of a playing model, code::m:: an link::Classes/MSSModel:: before it plays (link::Classes/MSSModel#-pmpd::, link::Classes/MSSModel#*fromPmpd::, code::bin/mss-pmpd::). Arguments (code::...::) are pmpd's, in pmpd's order; where a message takes an element, an index or a group name (pmpd's Id) may be given. Each family's arguments, defaults, what it does and where MSS differs from pmpd: link::Guides/MSS_for_pmpd_users#Every message::. This page is generated (code::scripts/pmpd-messages-guide.scd::) from the protocol table and the classes; the test code::guides.pmpd_messages:: keeps it current, and code::TestMSSPmpdCoverage:: checks that MSS accepts every message here.",
	"",
	"section:: The messages",
	"table::",
	"## strong::message:: || strong::pmpd objects:: || strong::in MSS:: || strong::how::"
];
rows.do { |r|
	var sel = r[0].replace("(", "").replace(")", "").asSymbol;
	var objects = r[1].split($ );
	var d = describe.(sel);
	lines.add("## % || % || % || %".format(r[0], objects.collect { |o| objectNames[o] }.join(", "), d[0], d[1]));
};
lines.add("::");
File.use(outPath, "w", { |f| f.write(lines.join("\n") ++ "\n") });
"wrote %".format(outPath).postln;
0.exit;
)
