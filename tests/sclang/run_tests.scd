// Runs every MSS UnitTest method, each guarded so one error cannot stop the run,
// then prints "N passed, N failed" and exits with 0 only if nothing failed.
// MSS_TESTS=TestMSSIdioms,TestMSSRender runs only those classes (while developing).
(
fork({
	var only = "MSS_TESTS".getenv !? { |names| names.split($,).collect(_.asSymbol) };
	var classes = UnitTest.allSubclasses.select { |c|
		c.name.asString.beginsWith("TestMSS") and: { only.isNil or: { only.includes(c.name) } } };
	var problems = List.new, errors = 0; // problems: "FAIL ..." and "ERROR ..." lines
	UnitTest.reset;
	UnitTest.reportPasses = false;
	classes.sort { |a, b| a.name <= b.name }.do { |testClass|
		"RUNNING %".format(testClass.name).postln;
		testClass.findTestMethods.do { |method|
			var test = testClass.new, before = UnitTest.failures.size;
			try {
				test.setUp;
				test.perform(method.name);
				test.tearDown;
			} { |e|
				errors = errors + 1;
				problems.add("ERROR in %:%: %".format(testClass.name, method.name, e.errorString));
				problems.last.postln;
				e.reportError;
			};
			UnitTest.failures.drop(before).do { |f|
				problems.add("FAIL in %:%: %".format(testClass.name, method.name, f.message)) };
		};
	};
	
	// the failures again at the end, where a truncated log still shows them
	problems.do(_.postln);
	"% passed, % failed".format(UnitTest.passes.size, UnitTest.failures.size + errors).postln;
	(if(UnitTest.failures.size + errors == 0) { 0 } { 1 }).exit;
}, AppClock);
)
