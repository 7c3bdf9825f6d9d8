// chdh's "emergence" (the pmpd paper, "Example : chdh – emergence"): 200 identical masses
// in 2D, each linked to every other one by the same table link, and no external force.
// The link's force-versus-length curve is interpolated (\morph, 0 .. 2) between three
// predefined curves (tables), and the masses arrange themselves differently for each:
//   0 crystal   repulsion at short range, attraction at mid range, nothing beyond
//   1 rings     repulsion out to mid range, a constant pull beyond: concentric shells
//   2 clusters  repulsion, then attraction, then repulsion again: separate swarms
// Each mass is one voice: a sawtooth through a resonant low-pass filter whose cutoff and
// amplitude follow the mass's speed (MSSVoices over the \speed readout); the sound is the
// sum of all masses (spread with Splay). The morph moves through the three curves.
// Pictures of the three arrangements: scripts/make-emergence-pictures.scd (it reuses
// ~emergence below). Run it live (select all, evaluate) or offline: scripts/render-example.
(
var e = ~emergence = ();
e[\n] = 200;
e[\names] = [\crystal, \rings, \clusters];
// force (> 0 pulls together) at length L = p * kL, p in [0, 1), 32 points (pmpd's tabLink
// reads the table linearly, the last value beyond its end)
e[\curves] = [
	{ |p| if(p < 0.1) { (p / 0.1 - 1) * 2 } { if(p < 0.4) { 0.5 * sin(pi * (p - 0.1) / 0.3) } { 0 } } },
	{ |p| if(p < 0.6) { -0.5 * (1 - (p / 0.6)).squared } { 0.2 } },
	{ |p| case { p < 0.05 } { -1 } { p < 0.12 } { 0.6 } { p < 0.45 } { -0.15 * sin(pi * (p - 0.12) / 0.33) } { 0.05 } }
].collect { |f| (0 .. 31).collect { |j| f.(j / 32) } };
e[\kL] = 2;      // the tables span lengths 0 .. 2
// The model steps once per control block (.kr). Forces are small because every mass
// feels 199 links: a new curve rearranges the swarm in about two seconds, and the link
// damping lets it settle in a few more (ten times less damping: it never settles).
e[\k] = 2e-7;   // force scale
e[\d] = 1e-5;   // damping of the length rate
// The model: n masses at seeded random points of the unit disc, all linked to all by table
// links morphing between the three curves with the parameter \morph.
e[\model] = { |morph = 0|
	var m = MSSModel(2), tables;
	m.param(\morph, morph);
	tables = e[\curves].collect { |c| m.addTable(c) };
	MSSModel.seeded(7) {
		e[\n].do {
			var p;
			while { p = { 1.0.rand2 } ! 2; p.squared.sum > 1 } {};
			m.addMass(1, p, group: \swarm)
		}
	};
	e[\n].do { |a| e[\n].do { |b| if(b > a) {
		m.addTabLink(a, b, tables, e[\kL], nil, 1, e[\k], e[\d], 0, \morph, group: \links)
	} } };
	m.readout(\speed, \vel, \swarm);
	m
};
// The instrument: one voice per mass, speed to filter cutoff and amplitude.
e[\voices] = { |m, morph|
	var sp = m.readoutChannels(MSS2D.kr(m, params: (morph: morph)), \speed).lag(0.05);
	var voices = MSSVoices.filterBank(sp,
		{ |i| Saw.ar((36 + (i % 30 * 1.5) + (i div: 30 * 0.07)).midicps) },
		{ |x| 150 + (x * 4e6).clip(0, 8000) }, 0.3, { |x| (x * 2000).clip(0, 1) * 0.2 }, RLPF);
	LeakDC.ar(MSSVoices.splay(voices)).tanh
};
if(~emergenceDefineOnly != true) {
	var m = e[\model].(0);
	MSSRender.play({
		// crystal, then rings, then clusters: the swarm rearranges at each change
		var morph = EnvGen.kr(Env([0, 0, 1, 1, 2, 2], [3, 0.5, 3, 0.5, 3]));
		e[\voices].(m, morph)
	}, m, duration: 10);
};
)
