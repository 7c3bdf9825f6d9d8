// What every start-up-free benchmark driver in bench/ needs beside the engine headers:
// the process CPU clock, scsynth's denormal mode, a median, float32 WAV in and out.
// Header-only, included as "bench_driver.hpp" by the drivers (same folder).
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <vector>
#if defined(__x86_64__) || defined(__i386__)
#include <pmmintrin.h>
#include <xmmintrin.h>
#endif

namespace bench {

inline double cpuSeconds() {
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

constexpr int kBlock = 64; // scsynth's default block size, as bin/mss-pmpd and MSSRender run

// Steps `samples` samples in blocks of kBlock: block(pos, len) runs one and returns false
// where the state went non-finite (ok is then false). Returns the CPU seconds it took.
template <class Block> double timeBlocks(int samples, Block block, bool& ok) {
    ok = true;
    double t0 = cpuSeconds();
    for (int pos = 0; pos < samples; pos += kBlock)
        ok &= block(pos, std::min(kBlock, samples - pos));
    return cpuSeconds() - t0;
}

// scsynth runs its UGens with denormals flushed (FTZ/DAZ); a driver that does the same
// gets the same samples as an NRT render.
// (aarch64: FPCR.FZ, as mss::unit::DenormalGuard sets it.)
inline void flushDenormals() {
#if defined(__x86_64__) || defined(__i386__)
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
#elif defined(__aarch64__)
    std::uint64_t fpcr;
    __asm__ __volatile__("mrs %0, fpcr" : "=r"(fpcr));
    __asm__ __volatile__("msr fpcr, %0" : : "r"(fpcr | (std::uint64_t(1) << 24)));
#endif
}

// The median (the mean of the middle two for an even count); v must not be empty.
inline double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Reads the first channel of a float32 WAV (format 3 or extensible); empty on failure.
inline std::vector<float> readWav(const char* path) {
    std::vector<float> out;
    FILE* f = std::fopen(path, "rb");
    if (!f)
        return out;
    std::vector<unsigned char> d;
    unsigned char buf[65536];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0)
        d.insert(d.end(), buf, buf + n);
    std::fclose(f);
    auto u16 = [&](size_t p) { return uint32_t(d[p]) | uint32_t(d[p + 1]) << 8; };
    auto u32 = [&](size_t p) { return u16(p) | u16(p + 2) << 16; };
    if (d.size() < 12 || std::memcmp(d.data(), "RIFF", 4) || std::memcmp(d.data() + 8, "WAVE", 4))
        return out;
    size_t pos = 12;
    int channels = 0, bits = 0, tag = 0;
    while (pos + 8 <= d.size()) {
        uint32_t size = u32(pos + 4);
        size_t body = pos + 8;
        if (!std::memcmp(d.data() + pos, "fmt ", 4)) {
            tag = int(u16(body));
            channels = int(u16(body + 2));
            bits = int(u16(body + 14));
            if (tag == 0xFFFE && size >= 40)
                tag = int(u16(body + 24));
        } else if (!std::memcmp(d.data() + pos, "data", 4)) {
            if (tag != 3 || bits != 32 || channels < 1)
                return out;
            size_t frames = std::min<size_t>(size, d.size() - body) / (4 * size_t(channels));
            out.resize(frames);
            for (size_t i = 0; i < frames; ++i)
                std::memcpy(&out[i], d.data() + body + i * 4 * size_t(channels), 4);
            return out;
        }
        pos = body + size + (size & 1);
    }
    return out;
}

// Writes a mono float32 WAV (with the fact chunk, as scsynth writes them).
inline bool writeWav(const char* path, const std::vector<float>& x, int rate) {
    FILE* f = std::fopen(path, "wb");
    if (!f)
        return false;
    auto w32 = [&](uint32_t v) { std::fwrite(&v, 4, 1, f); };
    auto w16 = [&](uint16_t v) { std::fwrite(&v, 2, 1, f); };
    uint32_t bytes = uint32_t(x.size() * 4);
    std::fwrite("RIFF", 1, 4, f);
    w32(4 + 8 + 16 + 8 + 4 + 8 + bytes);
    std::fwrite("WAVEfmt ", 1, 8, f);
    w32(16);
    w16(3);
    w16(1);
    w32(uint32_t(rate));
    w32(uint32_t(rate) * 4);
    w16(4);
    w16(32);
    std::fwrite("fact", 1, 4, f);
    w32(4);
    w32(uint32_t(x.size()));
    std::fwrite("data", 1, 4, f);
    w32(bytes);
    std::fwrite(x.data(), 4, x.size(), f);
    return std::fclose(f) == 0;
}

} // namespace bench
