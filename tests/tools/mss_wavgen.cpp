// mss_wavgen: write deterministic float32 WAV test inputs.
//
// usage: mss_wavgen OUT.wav KIND FRAMES [RATE=48000] [SEED=1] [CHANNELS=1]
//   KIND: impulse      1 at frame 0, else 0
//         noise        uniform in [-1, 1), xorshift64* seeded per channel
//         sine:FREQ    sin(2*pi*FREQ*n/RATE)
//         step         1 for every frame (a step at frame 0)
//         const:VALUE  VALUE for every frame
// Every channel gets the same signal except for noise (independent streams).
// Build: g++ -O2 -std=c++17 mss_wavgen.cpp -lsndfile -o mss_wavgen

#include <sndfile.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

int usage() {
    std::fprintf(stderr,
                 "usage: mss_wavgen OUT.wav KIND FRAMES [RATE=48000] [SEED=1] [CHANNELS=1]\n"
                 "  KIND: impulse | noise | sine:FREQ | step | const:VALUE\n");
    return 2;
}

bool parseLong(const char* s, long long& out) {
    char* end = nullptr;
    out = std::strtoll(s, &end, 10);
    return end != s && *end == '\0';
}

bool parseDouble(const char* s, double& out) {
    char* end = nullptr;
    out = std::strtod(s, &end);
    return end != s && *end == '\0' && std::isfinite(out);
}

// xorshift64*: tiny, well-defined on every platform, so generated inputs
// are bit-identical everywhere (std::mt19937 distributions are not).
struct XorShift {
    uint64_t s;
    explicit XorShift(uint64_t seed) : s(seed) {
        // splitmix64 scrambling so that seeds 1, 2, 3... give unrelated streams
        // and seed 0 does not produce the all-zero state.
        uint64_t z = seed + 0x9E3779B97F4A7C15ull;
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        s = (z ^ (z >> 31)) | 1;
    }
    uint64_t next() {
        s ^= s >> 12;
        s ^= s << 25;
        s ^= s >> 27;
        return s * 0x2545F4914F6CDD1Dull;
    }
    // 24 random bits -> exactly representable float in [-1, 1).
    float uniform() { return float(int64_t(next() >> 40) - (1 << 23)) / float(1 << 23); }
};

}  // namespace

int main(int argc, char** argv) {
    if (argc < 4 || argc > 7) return usage();
    const char* outPath = argv[1];
    std::string kind = argv[2];
    long long frames = 0, rate = 48000, seed = 1, channels = 1;
    if (!parseLong(argv[3], frames) || frames < 0) return usage();
    if (argc > 4 && (!parseLong(argv[4], rate) || rate <= 0 || rate > 1 << 24)) return usage();
    if (argc > 5 && !parseLong(argv[5], seed)) return usage();
    if (argc > 6 && (!parseLong(argv[6], channels) || channels < 1 || channels > 256))
        return usage();

    enum { Impulse, Noise, Sine, Step, Const } k;
    double param = 0;
    auto arg = [&](const char* prefix) {
        size_t n = std::string(prefix).size();
        return kind.compare(0, n, prefix) == 0 ? kind.c_str() + n : nullptr;
    };
    if (kind == "impulse") k = Impulse;
    else if (kind == "noise") k = Noise;
    else if (kind == "step") k = Step;
    else if (const char* p = arg("sine:")) {
        if (!parseDouble(p, param)) return usage();
        k = Sine;
    } else if (const char* p = arg("const:")) {
        if (!parseDouble(p, param)) return usage();
        k = Const;
    } else {
        std::fprintf(stderr, "mss_wavgen: unknown KIND '%s'\n", kind.c_str());
        return usage();
    }

    std::vector<XorShift> rng;
    for (long long c = 0; c < channels; ++c)
        rng.emplace_back(uint64_t(seed) * 0x100000001B3ull + uint64_t(c));

    std::vector<float> buf(size_t(frames * channels));
    const double twoPi = 2.0 * 3.14159265358979323846;
    for (long long n = 0; n < frames; ++n) {
        for (long long c = 0; c < channels; ++c) {
            float v = 0.f;
            switch (k) {
                case Impulse: v = n == 0 ? 1.f : 0.f; break;
                case Noise: v = rng[size_t(c)].uniform(); break;
                // double phase, then round once: same value on every platform
                // with a correctly rounded-enough libm, no drift over long files.
                case Sine: v = float(std::sin(twoPi * param * double(n) / double(rate))); break;
                case Step: v = 1.f; break;
                case Const: v = float(param); break;
            }
            buf[size_t(n * channels + c)] = v;
        }
    }

    SF_INFO info{};
    info.samplerate = int(rate);
    info.channels = int(channels);
    info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
    SNDFILE* f = sf_open(outPath, SFM_WRITE, &info);
    if (!f) {
        std::fprintf(stderr, "mss_wavgen: cannot open %s: %s\n", outPath, sf_strerror(nullptr));
        return 2;
    }
    // No normalisation/clipping: values must land in the file unchanged.
    sf_command(f, SFC_SET_NORM_FLOAT, nullptr, SF_FALSE);
    sf_count_t written = sf_writef_float(f, buf.data(), frames);
    int err = sf_close(f);
    if (written != frames || err != 0) {
        std::fprintf(stderr, "mss_wavgen: write error on %s\n", outPath);
        return 2;
    }
    return 0;
}
