// Help files: every one parses, every public MSS class has one, every documented
// method exists in its class.
TestMSSHelp : UnitTest {
	helpFiles { ^("MSS_SOURCE_DIR".getenv +/+ "HelpSource/*/*.schelp").pathMatch }

	mssClasses {
		^Class.allClasses.select { |c|
			c.isMetaClass.not and: { c.name.asString.beginsWith("MSS") }
				and: { c.filenameSymbol.asString.beginsWith("MSS_SOURCE_DIR".getenv +/+ "classes") }
		}
	}

	test_every_help_file_parses {
		this.helpFiles.do { |path|
			this.assert(SCDoc.parseFileFull(path).notNil, "% parses".format(path.basename))
		};
		this.assert(this.helpFiles.size >= 9, "the help files are found");
	}

	test_every_public_class_has_help {
		this.mssClasses.do { |c|
			this.assert(File.exists("MSS_SOURCE_DIR".getenv +/+ "HelpSource/Classes" +/+ c.name ++ ".schelp"),
				"% has a help file".format(c.name))
		}
	}

	test_documented_methods_exist {
		this.mssClasses.do { |c|
			var path = "MSS_SOURCE_DIR".getenv +/+ "HelpSource/Classes" +/+ c.name ++ ".schelp";
			var text, section = \instance;
			if(File.exists(path)) {
				text = File.readAllString(path);
				text.split($\n).do { |line|
					case
					{ line.beginsWith("classmethods::") } { section = \class }
					{ line.beginsWith("instancemethods::") } { section = \instance }
					{ line.beginsWith("examples::") } { section = nil }
					{ line.beginsWith("method::") and: { section.notNil } } {
						line.drop(8).split($,).do { |name|
							var selector = name.stripWhiteSpace.asSymbol;
							var owner = if(section == \class) { c.class } { c };
							this.assert(owner.findRespondingMethodFor(selector).notNil
								or: { owner.findRespondingMethodFor(selector.asSetter).notNil },
								"%%% is documented and exists".format(c.name, if(section == \class) { "*" } { ":" }, selector))
						}
					}
				}
			}
		}
	}
}
