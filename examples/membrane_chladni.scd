// MSSMembrane: a Chladni-like picture. Sand on a vibrating plate gathers where the plate
// does not move: on the nodal lines of the mode it is driven at. Here a 32 x 32 membrane
// with fixed edges is driven by a sine force at the frequency of its modes (2, 5) and
// (5, 2) (a degenerate pair: at an off-centre point both are excited, in a mix that
// depends on the point). Its stateBuf's second channel holds every mass's movement
// amplitude; after 2 s of steady driving it is drawn as a PNG, dark where the masses rest
// (the nodal lines), bright where they move. Then the membrane is heard, driven at the
// same frequency, struck now and then, with a pickup circling over the pattern.
// The picture goes next to the rendered sound (offline), or into the temp folder (live).
(
var w = 32, h = 32, k = 0.2, dg = 0.0003;
// mode (m, n) of a fixed membrane: mu = k (4 sin^2(m pi / 2(w + 1)) + 4 sin^2(n pi / 2(h + 1)))
var mu = k * ((4 * sin(2 * pi / (2 * (w + 1))).squared) + (4 * sin(5 * pi / (2 * (h + 1))).squared));
var freq = acos(1 - (mu / 2)) * 48000 / 2pi;
var png = (MSSRender.outputPath !? { |p| p.splitext[0] ++ ".png" }) ?? { PathName.tmp +/+ "membrane_chladni.png" };
var drive = { |bufnum = -1|
	MSSMembrane.ar(w, h, excite: SinOsc.ar(freq) * 0.002, excitePos: [0.37, 0.29], pickupPos: [0.5, 0.5],
		k: k, dg: dg, stateBuf: bufnum)
};
"Chladni: driving modes (2, 5) and (5, 2) at % Hz".format(freq.round(0.01)).postln;
MSSMembrane.renderState(w, h, 2, drive, { |positions, amplitudes|
	if(amplitudes.isNil) { "Chladni: the state render failed".postln } {
		MSSMembrane.writePNG(amplitudes, w, h, png, scale: 8);
		"Chladni: picture written to %".format(png).postln;
	};
	MSSRender.play({
		var strike = Decay2.ar(Dust.ar(1.5), 0.0003, 0.002) * 0.3;
		var circle = [SinOsc.ar(0.3).range(0.2, 0.8), SinOsc.ar(0.3, 0.5pi).range(0.2, 0.8)];
		var sig = MSSMembrane.ar(w, h, excite: [SinOsc.ar(freq) * 0.002, strike], excitePos: [[0.37, 0.29], [0.61, 0.23]],
			pickupPos: [circle, circle.reverse], k: k, dg: dg);
		LeakDC.ar(sig) * 3
	}, nil, duration: 4);
});
)
