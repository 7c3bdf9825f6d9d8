// MSSJSON (classes/MSSJSON.sc): RFC 8259 values, errors at the right character, and a
// document as large as the scenes that crash String:parseJSON, whole and in order.
TestMSSJSON : UnitTest {
	test_values {
		var v = MSSJSON.parse(" {\"a\": [1, -2.5, \"x\", true, false, null, {\"b\": []}], \"c\": {}} ");
		this.assertEquals(v.class, Dictionary, "an object is a Dictionary");
		this.assertEquals(v.keys.asArray.sort, ["a", "c"], "its keys are Strings");
		this.assertEquals(v["a"][0..5], [1, -2.5, "x", true, false, nil], "scalars: numbers, strings, true, false, null");
		this.assertEquals(v["a"][6]["b"], [], "nested: an empty array in an object in an array");
		this.assertEquals(v["c"].size, 0, "an empty object");
		this.assertEquals(MSSJSON.parse("[]"), [], "an empty array");
	}

	test_numbers {
		var n = { |s| MSSJSON.parse(s) };
		this.assertEquals(n.("0").class, Integer, "0 is an Integer");
		this.assertEquals(n.("-17"), -17, "a negative integer");
		this.assertEquals(n.("2147483647").class, Integer, "the largest 32-bit Integer");
		this.assertEquals(n.("-2147483647").class, Integer, "and its negative");
		this.assertEquals(n.("2147483648"), 2147483648.0, "beyond 32 bits: a Float");
		this.assertEquals(n.("2147483648").class, Float, "beyond 32 bits: a Float (class)");
		this.assertEquals(n.("1e3"), 1000.0, "an exponent makes a Float");
		this.assertEquals(n.("1.5E-2"), 0.015, "a fraction and an exponent");
		// the nearest double, as the C library reads it (0.1 is not exact in binary)
		this.assertEquals(n.("0.1"), 0.1, "0.1 is the double nearest 0.1");
		this.assertEquals(n.("123456.789012345678"), 123456.789012345678, "17 digits");
		this.assertEquals(n.("-0.0").sign, 0.0, "minus zero");
	}

	test_strings {
		var s = MSSJSON.parse("\"q\\\"\\\\\\/\\b\\f\\n\\r\\t\\u00e9\\u20ac\\u0041z\"");
		this.assertEquals(s.ascii, [113, 34, 92, 47, 8, 12, 10, 13, 9, 195 - 256, 169 - 256, 226 - 256, 130 - 256, 172 - 256, 65, 122],
			"every escape; \\u in UTF-8 (é two bytes, € three)");
		this.assertEquals(MSSJSON.parse("[\"a,b]\", \"{\"]"), ["a,b]", "{"], "delimiters inside strings are text");
		this.assertEquals(MSSJSON.parse("\"\""), "", "the empty string");
		// characters beyond U+FFFF, written as UTF-16 surrogate pairs; the references are
		// this file's own UTF-8 (the editor's encoding, not ours)
		this.assertEquals(MSSJSON.parse("\"\\uD83D\\uDE00 \\ud834\\udd1e\""), "😀 𝄞",
			"a surrogate pair is one code point, four bytes of UTF-8");
		this.assertEquals(MSSJSON.parse("\"a\\uD83Db \\uDE00 \\uD83D\\u0041 \\uD83D\""), "a�b � �A �",
			"a surrogate without its partner is U+FFFD, the next escape read as its own");
	}

	test_errors_name_the_character {
		[
			["[1,]", 3], ["{\"a\" 1}", 5], ["01", 1], ["1.", 1], ["1e", 1], ["tru", 0], ["\"abc", 0],
			["[1] x", 4], ["", 0], ["-", 1], ["[1 2]", 3], ["\"\\x\"", 1], ["{1: 2}", 1], ["[", 1], ["\"\\u12g4\"", 1], ["\"\\uD83D\\u12g4\"", 7]
		].do { |c|
			var error = try { MSSJSON.parse(c[0]); nil } { |e| e.errorString };
			this.assert(error.notNil, "% is refused".format(c[0].quote));
			this.assert(error.notNil and: { error.contains("at character % of".format(c[1])) },
				"% is refused at character %: %".format(c[0].quote, c[1], error));
		};
		this.assertException({ MSSJSON.parse(42) }, Error, "parse takes a String");
		this.assertException({ MSSJSON.read("/nonexistent/mss.json") }, Error, "read: no such file");
	}

	// 30,000 messages [selector, index, value] (about 800 kB): the size of scene that made
	// String:parseJSON crash sclang or lose messages ("grey count error").
	test_a_large_document_whole_and_in_order {
		var n = 30000, text, v, path = PathName.tmp +/+ "mss-json-%.json".format(1000000.rand), f;
		text = "{\"messages\": [" ++ n.collect { |i| "[\"mass\", %, %]".format(i, i * 0.25 - 100) }.join(", ") ++ "]}";
		f = File(path, "w"); f.write(text); f.close;
		v = MSSJSON.read(path);
		File.delete(path);
		this.assertEquals(v["messages"].size, n, "every message");
		this.assert(v["messages"].every { |m, i| m == ["mass", i, i * 0.25 - 100] }, "each one whole and in its place");
	}
}
