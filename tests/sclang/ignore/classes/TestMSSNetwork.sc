// MSS1D/2D/3D: SynthDef building, inputs, checks.
TestMSSNetwork : UnitTest {
	test_inputs_and_outputs {
		var m = MSSModel(1), def, ugen;
		m.param(\stiff, 0.1); m.param(\damp, 0.01);
		m.addMass(0, 0); m.addMass(1, 1);
		m.addLink(0, 1, \stiff, \damp);
		m.inForce(0, 1); m.inForce(1, 1); m.outPos(2, 1);
		m.buffer = 3;
		def = SynthDef(\testMSSInputs, { Out.ar(0, MSS1D.ar(m, [DC.ar(0), DC.ar(0)], (damp: 0.02), capacity: 4)) });
		ugen = def.children.detect { |u| u.isKindOf(MSS1D) };
		this.assertEquals(ugen.channels.size, 3, "as many outputs as the model's outlets");
		this.assertEquals(ugen.inputs.keep(9), [3, 1, 2, 2, 6, 5, 4, 6, 5], "settings: buffer, loops, inlets, params, capacities");
		this.assertEquals(ugen.inputs.copyRange(9, 10), [-1, 0], "no state Buffer");
		this.assertEquals(ugen.inputs.drop(13), [0.1, 0.02], "parameters in model order, named ones replaced");
		this.assertEquals(MSSNetwork.instancesIn(\testMSSInputs), [ugen], "instances are registered per SynthDef");
	}

	test_build_errors {
		var m = MSSModel(2);
		m.addMass(1, [0, 0]); m.outPos(0, 0);
		this.assertException({ SynthDef(\x, { MSS2D.ar(m) }) }, Error, "a model without a Buffer");
		m.buffer = 0;
		this.assertException({ SynthDef(\x, { MSS1D.ar(m) }) }, Error, "dimension mismatch");
		this.assertException({ SynthDef(\x, { MSS2D.ar(m, params: (nope: 1)) }) }, Error, "unknown parameter");
		this.assertException({ SynthDef(\x, { MSS2D.ar(m, loops: SinOsc.kr) }) }, Error, "loops is init-time");
		this.assertException({ SynthDef(\x, { MSS2D.ar(0) }) }, Error, "a buffer number needs numOutputs");
		this.assert(SynthDef(\x, { MSS2D.ar(0, numOutputs: 2) }).children.last.isKindOf(MSS2D), "bufnum + numOutputs builds");
	}

}
