// Bouncing balls in a box (the pmpd paper's space-limited links, "bouncing ball inside
// the computer screen"): three balls fall under gravity inside a box whose walls are rows
// of fixed masses. Every ball has a contact with every wall mass and with the other balls
// (MSSModel:addContact: a repulsive spring that acts only closer than its distance), so
// they bounce off the walls and off each other. The physics runs at control rate; each
// bounce (a jump of a ball's speed) rings a resonator, panned by the ball's X position.
// Run it live (select all, evaluate) or offline: scripts/render-example.
(
var model = MSSModel(2), balls, walls = List.new, n = 3;
model.gravity = [0, -0.0004];
balls = [[-0.5, 0.6], [0.1, 0.2], [0.6, 0.7]].collect { |p| model.addMass(1, p, group: \balls) };
// the walls: fixed masses every 0.1 along the four sides of [-1, 1]^2
(-1, -0.9 .. 1.001).do { |t|
	[[t, -1], [t, 1], [-1, t], [1, t]].do { |p| walls.add(model.addMass(0, p, group: \walls)) }
};
balls.do { |b, i|
	walls.do { |w| model.addContact(b, w, k: 0.05, d: 0.001, dist: 0.25, group: \wallContacts) };
	balls.do { |c, j| if(j > i) { model.addContact(b, c, k: 0.2, d: 0.001, dist: 0.2, group: \ballContacts) } };
};
// a speed limit keeps a ball from being thrown through a wall between two wall masses
balls.do { |b| model.speedLimit(b, 0.03) };
// start them moving sideways
model.masses[balls[0]][\v] = [0.012, 0];
model.masses[balls[1]][\v] = [-0.01, 0.004];
model.masses[balls[2]][\v] = [-0.006, -0.002];
balls.do { |b, i| model.outPos(i, b, 1, 0); model.outSpeedNorm(n + i, b, 1) };

MSSRender.play({
	var out = MSS2D.kr(model);
	var x = out.keep(n), speed = out.drop(n);
	var voices = n.collect { |i|
		var hit = K2A.ar(HPZ1.kr(speed[i]).abs * 40).clip(0, 1);
		Pan2.ar(Ringz.ar(hit, [330, 495, 660][i] * (1 + (0.05 * x[i])), 0.25), x[i].clip(-1, 1))
	};
	(Mix(voices) * 0.2).tanh
}, model, duration: 4);
)
