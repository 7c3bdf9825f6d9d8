// mss_wavdiff: compare a rendered WAV (A) against a reference WAV (B).
//
// usage: mss_wavdiff A.wav B.wav [--rel TOL] [--abs TOL] [--frames N]
//   Per channel: max |A-B| over the compared frames and peak |B|.
//   relative = (max diff over channels) / (max peak over channels).
//   Exit 0 if relative <= --rel (default 1e-5) and max diff <= --abs (if given),
//   1 on mismatch or non-finite samples, 2 on usage/IO errors (including a
//   channel-count mismatch or differing frame counts without --frames).
//   A silent reference gives relative = inf unless A is silent too; use
//   "--rel inf --abs TOL" for an absolute-only check.
// Build: g++ -O2 -std=c++17 mss_wavdiff.cpp -lsndfile -o mss_wavdiff

#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

int usage() {
    std::fprintf(stderr, "usage: mss_wavdiff A.wav B.wav [--rel TOL] [--abs TOL] [--frames N]\n");
    return 2;
}

struct Wav {
    int channels = 0;
    long long frames = 0;
    std::vector<double> data;  // interleaved
};

bool readWav(const char* path, Wav& w) {
    SF_INFO info{};
    SNDFILE* f = sf_open(path, SFM_READ, &info);
    if (!f) {
        std::fprintf(stderr, "mss_wavdiff: cannot open %s: %s\n", path, sf_strerror(nullptr));
        return false;
    }
    // Read raw values: integer files come back scaled to [-1, 1), float files
    // unchanged (doubles, so no extra rounding of float32/float64 data).
    w.channels = info.channels;
    w.frames = info.frames;
    w.data.resize(size_t(info.frames) * size_t(info.channels));
    sf_count_t got = sf_readf_double(f, w.data.data(), info.frames);
    sf_close(f);
    if (got != info.frames) {
        std::fprintf(stderr, "mss_wavdiff: short read on %s\n", path);
        return false;
    }
    return true;
}

bool parseDouble(const char* s, double& out) {
    char* end = nullptr;
    out = std::strtod(s, &end);
    return end != s && *end == '\0' && out >= 0;
}

// Report the first non-finite sample; such a render is always a failure
// (comparisons with NaN would otherwise silently pass).
bool checkFinite(const char* name, const Wav& w, long long frames) {
    for (long long n = 0; n < frames; ++n)
        for (int c = 0; c < w.channels; ++c) {
            double v = w.data[size_t(n) * size_t(w.channels) + size_t(c)];
            if (!std::isfinite(v)) {
                std::printf("%s: non-finite sample %g at frame %lld channel %d\n", name, v, n, c);
                return false;
            }
        }
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    const char* paths[2] = {nullptr, nullptr};
    int npaths = 0;
    double rel = 1e-5, absTol = -1;
    long long frames = -1;
    for (int i = 1; i < argc; ++i) {
        const char* a = argv[i];
        if (!std::strcmp(a, "--rel") || !std::strcmp(a, "--abs") || !std::strcmp(a, "--frames")) {
            if (i + 1 >= argc) return usage();
            const char* v = argv[++i];
            double d;
            if (!parseDouble(v, d)) return usage();
            if (a[2] == 'r') rel = d;
            else if (a[2] == 'a') absTol = d;
            else {
                if (d != std::floor(d)) return usage();
                frames = (long long)d;
            }
        } else if (a[0] == '-' && a[1] == '-') {
            return usage();
        } else {
            if (npaths == 2) return usage();
            paths[npaths++] = a;
        }
    }
    if (npaths != 2) return usage();

    Wav A, B;
    if (!readWav(paths[0], A) || !readWav(paths[1], B)) return 2;
    if (A.channels != B.channels) {
        std::fprintf(stderr, "mss_wavdiff: channel count differs: %d vs %d\n", A.channels,
                     B.channels);
        return 2;
    }
    if (frames < 0) {
        if (A.frames != B.frames) {
            std::fprintf(stderr,
                         "mss_wavdiff: frame count differs: %lld vs %lld (use --frames N)\n",
                         A.frames, B.frames);
            return 2;
        }
        frames = A.frames;
    } else if (A.frames < frames || B.frames < frames) {
        std::fprintf(stderr, "mss_wavdiff: --frames %lld but files have %lld and %lld frames\n",
                     frames, A.frames, B.frames);
        return 2;
    }

    bool finite = checkFinite("A", A, frames);
    finite = checkFinite("B", B, frames) && finite;
    if (!finite) {
        std::printf("FAIL: non-finite samples\n");
        return 1;
    }

    const int ch = A.channels;
    double maxDiff = 0, peak = 0;
    for (int c = 0; c < ch; ++c) {
        double d = 0, p = 0;
        long long at = 0;
        for (long long n = 0; n < frames; ++n) {
            size_t i = size_t(n) * size_t(ch) + size_t(c);
            double e = std::fabs(A.data[i] - B.data[i]);
            if (e > d) { d = e; at = n; }
            p = std::max(p, std::fabs(B.data[i]));
        }
        std::printf("channel %d: max abs diff %.9g (frame %lld), peak %.9g\n", c, d, at, p);
        maxDiff = std::max(maxDiff, d);
        peak = std::max(peak, p);
    }
    // Silent reference: any difference counts as fully relative.
    double relative = peak > 0 ? maxDiff / peak : (maxDiff > 0 ? INFINITY : 0.0);
    std::printf("max abs diff %.9g, peak %.9g, relative %.9g\n", maxDiff, peak, relative);

    bool ok = relative <= rel && (absTol < 0 || maxDiff <= absTol);
    if (!ok) {
        std::printf("FAIL: relative %.9g (limit %g)", relative, rel);
        if (absTol >= 0) std::printf(", abs %.9g (limit %g)", maxDiff, absTol);
        std::printf("\n");
    }
    return ok ? 0 : 1;
}
