// MSS engine: the counts among a UGen's init-time inputs (how many signal inputs,
// parameters, scanners or inlets follow) and their limits, what the engine's hosts read of
// them (mss_host.hpp). The SynthDef declaration checks built on these are the wrappers'
// (plugins/common/mss_ports.hpp).
//
// Plain C++17, no SuperCollider include, no allocation.
#pragma once

#include <cmath>

namespace mss::ports {

// A count input: a whole number from 0 to max, or -1.
inline int countOf(float v, int max) { return v >= 0.f && v <= float(max) && v == std::floor(v) ? int(v) : -1; }

// The limits the wrappers hold to (their own messages name them).
constexpr int kMaxNetworkOutputs = 256; // MSS1D/2D/3D: output pointers on the stack
constexpr int kMaxNetworkSignals = 1 << 20;
constexpr int kMaxScanners = 256;
constexpr int kMaxModalPorts = 256; // modal::kMaxPorts

} // namespace mss::ports
