// Counters that grow with running time (state frames recorded, blocks between them,
// samples between model updates) are 64-bit, safe for any running time, or wrap modulo
// their period explicitly. Tests start them near a 32-bit limit instead of at 0, to show
// that they pass it: counterStart() is 0 unless a test sets it, or a server is started
// with MSS_TEST_COUNTER_START in its environment (read when a plugin loads, never on the
// audio thread).
#pragma once

#include <cstdint>
#include <cstdlib>

namespace mss {

inline std::int64_t& counterStart() {
    static std::int64_t start = 0;
    return start;
}

inline void readCounterStart() {
    if (const char* s = std::getenv("MSS_TEST_COUNTER_START"))
        counterStart() = std::strtoll(s, nullptr, 10);
}

} // namespace mss
