// What every MSS fuzz harness shares: the fuzzer's bytes read as small integers and raw
// floats (any bit pattern: NaN, Inf, denormals), and a check that aborts (so libFuzzer
// reports the input) when an engine promise is broken. Harnesses include only engine
// headers: no SuperCollider, memory handed in as in the tests.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

namespace mss_fuzz {

class Input {
public:
    Input(const uint8_t* data, std::size_t size): mData(data), mSize(size) {}

    bool empty() const { return mPos >= mSize; }
    std::size_t remaining() const { return mSize - mPos; }

    uint8_t byte() { return mPos < mSize ? mData[mPos++] : 0; }
    // 0 .. n-1 (n > 0)
    int below(int n) { return int(byte()) % n; }
    // Any 32-bit pattern, little-endian; 0 once the input is used up.
    float raw() {
        uint32_t bits = 0;
        for (int k = 0; k < 4; ++k)
            bits |= uint32_t(byte()) << (8 * k);
        float f;
        std::memcpy(&f, &bits, sizeof f);
        return f;
    }
    // A float that is usually a plausible value (small integers, unit fractions), sometimes
    // an extreme finite one, sometimes any bit pattern: indices and counts are found far
    // faster this way.
    float value() {
        uint8_t kind = byte();
        if (kind < 128)
            return float(int(kind) - 16);        // -16 .. 111: indices, counts, flags
        if (kind < 224)
            return float(int(byte()) - 128) / 64.f; // about -2 .. 2
        if (kind < 240)
            return extreme();
        return raw();
    }
    // A finite float from 1e19 to 3e38, either sign: squares, sums and differences of these
    // overflow float.
    float extreme() {
        const uint8_t b = byte();
        const double magnitude = std::min(std::pow(10.0, 19.0 + double(b & 0x7f) * (19.5 / 127.0)), 3.0e38);
        return float(b & 0x80 ? -magnitude : magnitude);
    }

private:
    const uint8_t* mData;
    std::size_t mSize;
    std::size_t mPos = 0;
};

// Memory for an engine object, as the host would hand it in.
struct Block {
    std::vector<unsigned char> bytes;
    explicit Block(std::size_t n): bytes(n ? n : 1) {}
    void* data() { return bytes.data(); }
};

#define MSS_FUZZ_CHECK(cond)                                                                                 \
    do {                                                                                                     \
        if (!(cond)) {                                                                                       \
            std::fprintf(stderr, "%s:%d: engine promise broken: %s\n", __FILE__, __LINE__, #cond);           \
            std::abort();                                                                                    \
        }                                                                                                    \
    } while (0)

} // namespace mss_fuzz

// The fuzzer's entry for a harness templated on the dimension: the input's first byte
// picks fn<1>, fn<2> or fn<3>, which reads the rest.
#define MSS_FUZZ_BY_DIM(fn)                                                                                  \
    extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {                           \
        mss_fuzz::Input in(data, size);                                                                      \
        switch (in.below(3)) {                                                                               \
        case 0: fn<1>(in); break;                                                                            \
        case 1: fn<2>(in); break;                                                                            \
        default: fn<3>(in); break;                                                                           \
        }                                                                                                    \
        return 0;                                                                                            \
    }
