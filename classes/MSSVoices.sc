// Many-element synthesis (the pmpd paper's "many element synthesis"): one voice per
// element of a model, from an Array of signals (a readout's channels, one per mass or
// link). Every argument that shapes a voice may be a number, an Array (one value per
// element, wrapped) or a Function { |x, i| ... } of the element's signal x and index i,
// so any mapping is one function. The results are Arrays of voices: mix them with Mix,
// spread them with Splay (MSSVoices.splay) or PanAz (MSSVoices.panAz), or use them as
// multichannel signals.

MSSVoices {
	// Any function over the elements: { |x, i| ... } for each signal, an Array back.
	*map { |data, func| ^data.asArray.collect { |x, i| func.value(x, i) } }

	// Additive: one oscillator per element (osc: any UGen class taking freq and phase,
	// SinOsc by default), times amp.
	*additive { |data, freq = 440, amp = 0.1, osc, phase = 0|
		osc = osc ? SinOsc;
		^this.map(data, { |x, i| osc.ar(this.param(freq, x, i), this.param(phase, x, i)) * this.param(amp, x, i) })
	}

	// Subtractive: one band of a filter bank per element over a source (default
	// WhiteNoise; a Function { |i| } gives each band its own), filter BPF (any class
	// taking in, freq, rq), times amp.
	*filterBank { |data, source, freq = 1000, rq = 0.05, amp = 0.1, filter|
		var shared;
		filter = filter ? BPF;
		if(source.isKindOf(Function).not) { shared = source ?? { WhiteNoise.ar } };
		^this.map(data, { |x, i|
			var in = shared ?? { source.value(i) };
			filter.ar(in, this.param(freq, x, i).clip(10, 20000), this.param(rq, x, i).clip(0.001, 2)) * this.param(amp, x, i)
		})
	}

	// Granular: one grain stream per element at rate grains per second, each dur
	// seconds long: from a Buffer (GrainBuf: pitch is the playback rate, pos the position
	// 0..1), or sine grains (GrainSin at freq) when buffer is nil; times amp.
	*granular { |data, rate = 10, dur = 0.05, buffer, pos = 0.5, pitch = 1, freq = 440, amp = 0.1|
		^this.map(data, { |x, i|
			var trig = Impulse.ar(this.param(rate, x, i).clip(0, 1000));
			var d = this.param(dur, x, i).clip(0.001, 1);
			var grain = if(buffer.notNil) {
				GrainBuf.ar(1, trig, d, buffer, this.param(pitch, x, i), this.param(pos, x, i).clip(0, 1))
			} {
				GrainSin.ar(1, trig, d, this.param(freq, x, i).clip(10, 20000))
			};
			grain * this.param(amp, x, i)
		})
	}

	// Stereo: the voices spread evenly left to right (Splay).
	*splay { |voices, spread = 1, level = 1, center = 0| ^Splay.ar(voices, spread, level, center) }

	// numChannels around a circle (PanAz): voice i at pos (a number, Array or Function
	// { |voice, i| }; default: evenly around the circle), summed per channel.
	*panAz { |numChannels, voices, pos, width = 2, level = 1|
		var n = voices.size.max(1);
		pos = pos ?? { { |v, i| 2 * i / n } };
		^Mix(voices.collect { |v, i|
			var sig = if(v.rate == \audio) { v } { K2A.ar(v) }; // PanAz takes audio only
			PanAz.ar(numChannels, sig, this.param(pos, v, i), level, width)
		})
	}

	// A voice argument for element i: a Function of (x, i), an Array (wrapped), or as is.
	*param { |spec, x, i|
		^case
		{ spec.isKindOf(Function) } { spec.value(x, i) }
		{ spec.isArray } { spec.wrapAt(i) }
		{ spec }
	}
}
