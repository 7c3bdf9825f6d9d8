// MSSShapeWriter: a ring's shape shared through Buffers. The writer runs the ring and
// writes its shape after every update, as a wavetable that Osc plays (left, a fifth) and
// as a transfer function that Shaper applies to a sine (right). Run it live (select all,
// evaluate) or offline (the tests render it).
(
m = MSSModel(1).ring(64, k: 0.05, d: 0.0005);
MSSRender.play({
	var wave = LocalBuf(1024), shaper = LocalBuf(1024), trig = Impulse.kr(1);
	MSSShapeWriter.kr(m, wave, 150, format: \wavetable, trig: trig, exciteAmp: 0.5, centre: 0.002, damp: 0.01);
	MSSShapeWriter.kr(m, shaper, 150, format: \shaper, trig: trig, excitePos: 0.3, exciteAmp: 0.5,
		centre: 0.002, damp: 0.01);
	[
		LeakDC.ar(Osc.ar(wave, [110, 165]).sum) * 0.1,
		LeakDC.ar(Shaper.ar(shaper, SinOsc.ar(220, 0, 0.95))) * 0.15
	]
}, m, duration: 3);
)
