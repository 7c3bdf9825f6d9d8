// MSSString: a fast string of N masses, tuned in Hz and seconds (or driven by per-step
// link coefficients), excited and heard at continuous positions. The server side is
// plugins/MSSString/MSSString.cpp (input order mirrored there); the physics, the
// equivalent MSS1D model and the meaning of positions are in plugins/engine/mss_string.hpp.
// The argument handling and the input layout are MSSRegular's (MSSRegular.sc), shared
// with MSSMembrane.

MSSString : MSSRegular {
	*ar { |numMasses = 32, freq, t60, excite = 0, excitePos = 0.25, pickupPos = 0.7, inharm, hfLoss,
		border = \fixed, exciteType = \force, exciteGate = 1, pickupType = \pos, loops = 1,
		k, d, k2, dg, stateBuf = -1, accuracy|
		// accuracy: an Event as *plan takes: loops from the cheapest plan that meets it
		accuracy !? { loops = this.prPlanLoops([numMasses], ["numMasses"], freq, t60, accuracy, hfLoss, inharm, border) };
		^this.prNew([numMasses], ["numMasses"], freq, t60, excite, excitePos, pickupPos, inharm, hfLoss, border,
			exciteType, exciteGate, pickupType, loops, k, d, k2, dg, stateBuf)
	}

	// The highest fundamental (Hz) this string plays with decay t60 (s): any freq above it
	// plays this (and the server posts it). hfLoss does not lower it (the loss the link
	// dampers cannot carry moves to ground damping). Arguments as in *ar; sampleRate in Hz.
	*maxFreq { |numMasses = 32, t60 = 2, hfLoss = 0.5, inharm = 0, border = \fixed, loops = 1, sampleRate = 48000|
		^this.prMaxFreq([numMasses], ["numMasses"], t60, hfLoss, inharm, border, loops, sampleRate)
	}

	// indices of the inputs that are read once, when the synth starts
	*initTimeInputs { |inputs| ^this.prInitTimeIndices(inputs, 8, 5, 6, 4, 2) }
	*prSizeNames { ^["numMasses"] }
	*prCountsIndex { ^5 } // the input holding the number of exciters (then of pickups)
}
