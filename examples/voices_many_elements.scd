// Many-element synthesis (the MSS Guide's "Sound synthesis: many-element"): a sound per
// element. A 2D web of 20 masses (a ring with spokes to a fixed hub) is kicked now and
// then; every mass's speed drives a voice of its own with MSSVoices, so the texture
// follows the web's global motion:
//   additive   an inharmonic partial per mass, loud while the mass moves fast;
//   filterBank a band of noise per link of the ring, its centre set by the link's length;
//   granular   a grain stream per mass, denser the faster it moves.
// All the voices are spread over the stereo field by MSSVoices.splay.
// Run it live (select all, evaluate) or offline (the tests render it).
(
var n = 20;
m = MSSModel(2).ring(n, mass: 1, k: 0.004, d: 0.00002, group: \rim);
m.addMass(0, [0, 0]);                                   // the hub, fixed
n.do { |i| m.addLink(i, n, 0.0005, 0.00001, group: \spoke) };
m.inForce(0, 0, 1); m.inForce(1, n div: 2, 1);          // kicks, on two masses
m.readout(\speed, \vel, \all);                          // n + 1 outputs (the hub reads 0)
m.readout(\len, \length, \rim);                         // n outputs
MSSRender.play({
	var kicks = [Dust.ar(0.8), Dust.ar(0.6)].collect { |d| Decay2.ar(d, 0.001, 0.01) * 0.02 };
	var out = MSS2D.ar(m, kicks);
	var sp = m.readoutChannels(out, \speed).keep(n), len = m.readoutChannels(out, \len);
	var add = MSSVoices.additive(sp, { |x, i| 150 * (1 + (i * 0.37)) }, { |x| (x * 40).clip(0, 0.05) });
	var sub = MSSVoices.filterBank(len, PinkNoise.ar, { |x| (x * 4000).clip(100, 8000) }, 0.02, 0.4);
	var gran = MSSVoices.granular(sp, { |x| (x * 3000).clip(0, 40) }, 0.02,
		freq: { |x, i| 600 + (i * 55) }, amp: 0.03);
	LeakDC.ar(MSSVoices.splay(add ++ sub ++ gran, level: 0.5)).tanh
}, m, duration: 5);
)
