// MSSString: a fast string of N masses, tuned in Hz and seconds (or driven by per-step
// link coefficients), excited and heard at continuous positions. The server side is
// plugins/MSSString/MSSString.cpp (input order mirrored there); the physics, the
// equivalent MSS1D model and the meaning of positions are in plugins/engine/mss_string.hpp.
// The argument handling and the input layout are MSSRegular's (MSSRegular.sc), shared
// with MSSMembrane.

MSSString : MSSRegular {
	*ar { |numMasses = 32, freq, t60, excite = 0, excitePos = 0.25, pickupPos = 0.7, inharm, hfLoss,
		border = \fixed, exciteType = \force, exciteGate = 1, pickupType = \pos, loops = 1,
		k, d, k2, dg, stateBuf = -1|
		^this.prNew([numMasses], ["numMasses"], freq, t60, excite, excitePos, pickupPos, inharm, hfLoss, border,
			exciteType, exciteGate, pickupType, loops, k, d, k2, dg, stateBuf)
	}

	// indices of the inputs that are read once, when the synth starts
	*initTimeInputs { |inputs| ^this.prInitTimeIndices(inputs, 8, 5, 6, 4, 2) }
	*prSizeNames { ^["numMasses"] }
	*prCountsIndex { ^5 } // the input holding the number of exciters (then of pickups)
}
