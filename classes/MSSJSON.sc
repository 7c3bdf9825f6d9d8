// A JSON reader written in sclang, for the scene files bin/mss-pmpd renders. sclang's own
// String:parseJSON (the YAML primitive) can crash the interpreter or hand back a corrupted
// structure on a large document ("grey count error": SuperCollider issue #5946), depending on
// when the garbage collector runs; a scene of a few thousand messages was enough. This one
// builds its result with ordinary objects, so the collector sees everything it made.
//
// Objects become Dictionaries with String keys, arrays Arrays, strings Strings, numbers
// Integers (a whole number that fits in 32 bits) or Floats (read by the C library: the
// nearest double), true, false and null true, false and nil (RFC 8259).

MSSJSON {
	var text, pos, size;

	// The value of the JSON document `string`; an Error naming the character where it is
	// not JSON.
	*parse { |string|
		if(string.isString.not) { Error("MSSJSON.parse: give a String, not %".format(string.class)).throw };
		^super.new.prInit(string).prDocument
	}

	// The value of the JSON file at path.
	*read { |path|
		var string;
		path = path.standardizePath;
		if(File.exists(path).not) { Error("MSSJSON.read: no file %".format(path)).throw };
		string = File.readAllString(path);
		if(string.isNil) { Error("MSSJSON.read: cannot read %".format(path)).throw };
		^this.parse(string)
	}

	prInit { |string| text = string; pos = 0; size = string.size }

	prFail { |what|
		Error("MSSJSON: at character % of %: expected %, found %".format(pos, size, what,
			if(pos < size) { text.copyRange(pos, min(pos + 20, size) - 1).quote } { "the end" })).throw
	}

	prSpace {
		var c;
		while { pos < size and: { c = text[pos]; c == $  or: { c == $\n } or: { c == $\t } or: { c == $\r } } } {
			pos = pos + 1
		}
	}

	prDocument {
		var value;
		this.prSpace;
		value = this.prValue;
		this.prSpace;
		if(pos < size) { this.prFail("the end of the document") };
		^value
	}

	// (if, while, and: and or: with literal functions are inlined by the compiler; case,
	// loop and a closure per value were five times slower on a scene of 8,000 messages)
	prValue {
		var c = if(pos < size) { text[pos] };
		if(c == $") { ^this.prString };
		if(c == $[) { ^this.prArray };
		if(c == ${) { ^this.prObject };
		if(c == $t) { ^this.prWord("true", true) };
		if(c == $f) { ^this.prWord("false", false) };
		if(c == $n) { ^this.prWord("null", nil) };
		if(c.notNil and: { c == $- or: { c.isDecDigit } }) { ^this.prNumber };
		^this.prFail("a value")
	}

	prWord { |word, value|
		if(text.copyRange(pos, pos + word.size - 1) != word) { this.prFail(word) };
		pos = pos + word.size;
		^value
	}

	prArray {
		var list = Array.new(8), c;
		pos = pos + 1;
		this.prSpace;
		if(pos < size and: { text[pos] == $] }) { pos = pos + 1; ^list };
		while { true } {
			this.prSpace;
			list = list.add(this.prValue);
			this.prSpace;
			c = if(pos < size) { text[pos] };
			if(c == $]) { pos = pos + 1; ^list };
			if(c != $,) { this.prFail("',' or ']'") };
			pos = pos + 1
		}
	}

	prObject {
		var dict = Dictionary.new, key, c;
		pos = pos + 1;
		this.prSpace;
		if(pos < size and: { text[pos] == $} }) { pos = pos + 1; ^dict };
		while { true } {
			this.prSpace;
			if(pos >= size or: { text[pos] != $" }) { this.prFail("a key (a string)") };
			key = this.prString;
			this.prSpace;
			if(pos >= size or: { text[pos] != $: }) { this.prFail("':'") };
			pos = pos + 1;
			this.prSpace;
			dict[key] = this.prValue;
			this.prSpace;
			c = if(pos < size) { text[pos] };
			if(c == $}) { pos = pos + 1; ^dict };
			if(c != $,) { this.prFail("',' or '}'") };
			pos = pos + 1
		}
	}

	// A string: the text up to the closing quote in one copy when it has no escape.
	prString {
		var close = text.find("\"", offset: pos + 1), out, c;
		if(close.isNil) { this.prFail("a closing '\"'") };
		out = text.copyRange(pos + 1, close - 1);
		if(out.find("\\").isNil) { pos = close + 1; ^out };
		out = String.new;
		pos = pos + 1;
		loop {
			if(pos >= size) { this.prFail("a closing '\"'") };
			c = text[pos];
			case
			{ c == $" } { pos = pos + 1; ^out }
			{ c == $\\ } {
				c = text[pos + 1];
				pos = pos + 2;
				out = out ++ case
				{ c == $" } { "\"" } { c == $\\ } { "\\" } { c == $/ } { "/" }
				{ c == $b } { 8.asAscii.asString } { c == $f } { 12.asAscii.asString }
				{ c == $n } { "\n" } { c == $r } { "\r" } { c == $t } { "\t" }
				{ c == $u } { this.prUnicode }
				{ pos = pos - 2; this.prFail("an escape (\\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX)") }
			}
			{ out = out.add(c); pos = pos + 1 }
		}
	}

	// \uXXXX (pos after the u): the code point in UTF-8, as sclang's Strings hold text. A
	// pair of escapes for a high and a low surrogate (UTF-16, as RFC 8259 writes characters
	// beyond U+FFFF) is one code point; a surrogate without its partner is U+FFFD, the
	// replacement character, so the String stays valid UTF-8.
	prUnicode {
		var code = this.prHex4, low, bytes;
		if(code >= 0xD800 and: { code <= 0xDFFF }) {
			low = if(code <= 0xDBFF and: { text.copyRange(pos, pos + 1) == "\\u" }) {
				pos = pos + 2;
				this.prHex4
			};
			case
			{ low.notNil and: { low >= 0xDC00 } and: { low <= 0xDFFF } } {
				code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00)
			}
			{ low.notNil } { pos = pos - 6; code = 0xFFFD } // not a low one: read as its own
			{ code = 0xFFFD }
		};
		bytes = case
		{ code < 0x80 } { [code] }
		{ code < 0x800 } { [0xC0 | (code >> 6), 0x80 | (code & 0x3F)] }
		{ code < 0x10000 } { [0xE0 | (code >> 12), 0x80 | ((code >> 6) & 0x3F), 0x80 | (code & 0x3F)] }
		{ [0xF0 | (code >> 18), 0x80 | ((code >> 12) & 0x3F), 0x80 | ((code >> 6) & 0x3F), 0x80 | (code & 0x3F)] };
		^String.newFrom(bytes.collect { |b| b.asAscii })
	}

	// The four hexadecimal digits at pos (after a \u) as a number, pos after them.
	prHex4 {
		var hex = text.copyRange(pos, pos + 3);
		if(hex.size != 4 or: { hex.every { |h| h.isDecDigit or: { "abcdefABCDEF".includes(h) } }.not }) {
			pos = pos - 2;
			this.prFail("four hexadecimal digits after \\u")
		};
		pos = pos + 4;
		^("0x" ++ hex).interpret
	}

	// A number as RFC 8259 writes it: -? (0 | [1-9] digits) (. digits)? ([eE] [+-]? digits)?,
	// found by one regular expression (a primitive); a fraction or an exponent makes a Float.
	prNumber {
		var m = text.findRegexpAt("-?(0|[1-9][0-9]*)(\\.[0-9]+)?([eE][-+]?[0-9]+)?", pos), c, f;
		if(m.isNil) { pos = pos + 1; this.prFail("a digit") };
		c = m[0];
		pos = pos + m[1];
		// "1." and "1e" end before the dot or the e, which no value can follow
		if(pos < size and: { text[pos] == $. or: { text[pos] == $e } or: { text[pos] == $E } }) {
			this.prFail("a digit after '%'".format(text[pos]))
		};
		if(c.find(".").notNil or: { c.find("e").notNil } or: { c.find("E").notNil }) { ^c.asFloat };
		// sclang's Integers are 32 bits: a whole number beyond them is a Float
		f = c.asFloat;
		^if(f.abs <= 2147483647) { c.asInteger } { f }
	}
}
