// Real-time safety of MSSString and MSSMembrane, as tests/rtsafety/test_rt_allocations.cpp
// proves it for MSS1D/2D/3D: the plugin binary is loaded into a small fake server, and
// every heap allocation and free made while a UGen is constructed, calculates, takes the
// `reset` command and is destroyed is counted (must be 0). RTAlloc must all be given
// back; a failed RTAlloc gives silence; non-finite inputs never reach the outputs;
// divergence sends one reply.
#include <gtest/gtest.h> // before SC_PlugIn.h, whose macros (Print...) would rename gtest's functions

#include "SC_PlugIn.h"

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <new>
#include <string>
#include <vector>

extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void __libc_free(void*);

namespace {
bool gCounting = false;
long gAllocs = 0, gFrees = 0;
struct HostCall { // the server's own functions pause the counting
    bool was;
    HostCall(): was(gCounting) { gCounting = false; }
    ~HostCall() { gCounting = was; }
};
} // namespace

extern "C" void* malloc(size_t n) {
    if (gCounting)
        ++gAllocs;
    return __libc_malloc(n);
}
extern "C" void* calloc(size_t a, size_t b) {
    if (gCounting)
        ++gAllocs;
    return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, size_t n) {
    if (gCounting)
        ++gAllocs;
    return __libc_realloc(p, n);
}
extern "C" void free(void* p) {
    if (gCounting && p)
        ++gFrees;
    __libc_free(p);
}
void* operator new(size_t n) {
    void* p = malloc(n);
    if (!p)
        throw std::bad_alloc();
    return p;
}
void* operator new[](size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { free(p); }
void operator delete[](void* p) noexcept { free(p); }
void operator delete(void* p, size_t) noexcept { free(p); }
void operator delete[](void* p, size_t) noexcept { free(p); }

namespace {

struct UnitEntry {
    size_t size;
    UnitCtorFunc ctor;
    UnitDtorFunc dtor;
};
std::map<std::string, UnitEntry> gUnits;
std::map<std::string, std::map<std::string, UnitCmdFunc>> gUnitCmds;
std::vector<std::string> gPrinted;
int gReplies = 0;
long gRTLive = 0;
long gRTBudget = 1L << 40;

int fakePrint(const char* fmt, ...) {
    HostCall host;
    char text[512];
    va_list args;
    va_start(args, fmt);
    std::vsnprintf(text, sizeof(text), fmt, args);
    va_end(args);
    gPrinted.emplace_back(text);
    return 0;
}
bool fakeDefineUnit(const char* name, size_t size, UnitCtorFunc ctor, UnitDtorFunc dtor, uint32) {
    HostCall host;
    gUnits[name] = { size, ctor, dtor };
    return true;
}
bool fakeDefineUnitCmd(const char* unit, const char* cmd, UnitCmdFunc func) {
    HostCall host;
    gUnitCmds[unit][cmd] = func;
    return true;
}
void* fakeRTAlloc(World*, size_t n) {
    HostCall host;
    if (long(n) > gRTBudget)
        return nullptr;
    gRTBudget -= long(n);
    ++gRTLive;
    return __libc_malloc(n);
}
void fakeRTFree(World*, void* p) {
    HostCall host;
    if (p) {
        --gRTLive;
        __libc_free(p);
    }
}
void fakeSendNodeReply(Node*, int, const char*, int, const float*) { ++gReplies; }
void fakeClearUnitOutputs(Unit* unit, int n) {
    for (uint32 o = 0; o < unit->mNumOutputs; ++o)
        std::memset(unit->mOutBuf[o], 0, sizeof(float) * size_t(n));
}

InterfaceTable gTable;

void loadPlugin() {
    static bool loaded = false;
    if (loaded)
        return;
    loaded = true;
    gTable.fPrint = fakePrint;
    gTable.fDefineUnit = fakeDefineUnit;
    gTable.fDefineUnitCmd = fakeDefineUnitCmd;
    gTable.fRTAlloc = fakeRTAlloc;
    gTable.fRTFree = fakeRTFree;
    gTable.fSendNodeReply = fakeSendNodeReply;
    gTable.fClearUnitOutputs = fakeClearUnitOutputs;
    void* lib = dlopen(MSS_STRING_PLUGIN_PATH, RTLD_NOW | RTLD_LOCAL);
    ASSERT_NE(lib, nullptr) << dlerror();
    auto load = reinterpret_cast<void (*)(InterfaceTable*)>(dlsym(lib, "load"));
    ASSERT_NE(load, nullptr);
    load(&gTable);
}

// One UGen in a one-unit synth: scalar inputs, some audio-rate (a test signal), a
// state buffer (buffer 0, 2 channels).
struct FakeSynth {
    World world {};
    Graph graph {};
    SndBuf buffers[1] {};
    std::vector<float> state;
    std::vector<Wire> wires;
    std::vector<Wire*> inputs, outputs;
    std::vector<float*> inBufs, outBufs;
    std::vector<std::vector<float>> storage;
    std::vector<char> unitMemory;
    Unit* unit = nullptr;
    const UnitEntry* entry = nullptr;

    FakeSynth(const std::string& name, const std::vector<float>& values, const std::vector<int>& audio,
              int numOutputs, int stateFrames = 0, float audioValue = NAN) {
        const int block = 64;
        world.ft = &gTable;
        world.mSampleRate = 48000;
        world.mBufLength = block;
        world.mFullRate.mSampleRate = 48000;
        world.mFullRate.mSampleDur = 1.0 / 48000;
        world.mFullRate.mBufLength = block;
        world.mFullRate.mSlopeFactor = 1.0 / block;
        state.assign(size_t(stateFrames) * 2, 0.f);
        buffers[0].data = stateFrames ? state.data() : nullptr;
        buffers[0].channels = 2;
        buffers[0].frames = stateFrames;
        buffers[0].samples = stateFrames * 2;
        world.mNumSndBufs = 1;
        world.mSndBufs = buffers;
        const int n = int(values.size());
        wires.resize(size_t(n + numOutputs));
        storage.resize(size_t(n + numOutputs), std::vector<float>(size_t(block), 0.f));
        for (int i = 0; i < n; ++i) {
            bool isAudio = std::find(audio.begin(), audio.end(), i) != audio.end();
            Wire& w = wires[size_t(i)];
            w.mCalcRate = isAudio ? calc_FullRate : calc_ScalarRate;
            w.mBuffer = storage[size_t(i)].data();
            for (int s = 0; s < block; ++s)
                w.mBuffer[s] = isAudio ? (std::isnan(audioValue) ? 0.3f * std::sin(0.7f * float(s)) : audioValue)
                                       : values[size_t(i)];
            w.mScalarValue = values[size_t(i)];
            inputs.push_back(&w);
            inBufs.push_back(w.mBuffer);
        }
        for (int o = 0; o < numOutputs; ++o) {
            Wire& w = wires[size_t(n + o)];
            w.mCalcRate = calc_FullRate;
            w.mBuffer = storage[size_t(n + o)].data();
            outputs.push_back(&w);
            outBufs.push_back(w.mBuffer);
        }
        entry = &gUnits.at(name);
        unitMemory.assign(entry->size, char(0xCD)); // unit memory is not zeroed
        unit = reinterpret_cast<Unit*>(unitMemory.data());
        unit->mWorld = &world;
        unit->mParent = &graph;
        unit->mNumInputs = uint32(n);
        unit->mNumOutputs = uint32(numOutputs);
        unit->mCalcRate = calc_FullRate;
        unit->mParentIndex = 0;
        unit->mDone = 0;
        unit->mInput = inputs.data();
        unit->mOutput = outputs.data();
        unit->mRate = &world.mFullRate;
        unit->mInBuf = inBufs.data();
        unit->mOutBuf = outBufs.data();
        unit->mCalcFunc = nullptr;
        unit->mBufLength = block;
    }
    void construct() { entry->ctor(unit); }
    void calc(int blocks) {
        for (int b = 0; b < blocks; ++b)
            unit->mCalcFunc(unit, unit->mBufLength);
    }
    void command(const std::string& unitName, const char* cmd) {
        char osc[4] = { ',', 0, 0, 0 };
        UnitCmdFunc func;
        {
            HostCall host;
            func = gUnitCmds.at(unitName).at(cmd);
        }
        sc_msg_iter iter(4, osc);
        func(unit, &iter);
    }
    void destroy() {
        if (entry->dtor)
            entry->dtor(unit);
    }
    bool outputsFinite() const {
        for (const float* out : outBufs)
            for (int s = 0; s < 64; ++s)
                if (!std::isfinite(out[s]))
                    return false;
        return true;
    }
    float peak() const {
        float p = 0.f;
        for (const float* out : outBufs)
            for (int s = 0; s < 64; ++s)
                p = std::max(p, std::fabs(out[s]));
        return p;
    }
};

// MSSString inputs: N, loops, mode, borders (2), 1 exciter, 2 pickups, stateBuf, params,
// exciter (type, signal, pos, gate), pickups (type, pos) x 2. The signal is audio rate.
std::vector<float> stringInputs(float n, float mode, float p0, float p1, float p2, float p3, float state = 0,
                                float lo = 0, float hi = 1) {
    return { n, 1, mode, lo, hi, 1, 2, state, p0, p1, p2, p3, 0, 0, 0.3f, 1, 0, 0.6f, 1, 0.25f };
}
// MSSMembrane: W, H, loops, mode, borders (4: fixed x, looped y), 1 exciter, 2 pickups,
// stateBuf, params, exciter (type, signal, x, y, gate), pickups (type, x, y) x 2.
std::vector<float> membraneInputs(float w, float h, float mode, float p0, float p1, float p2, float p3) {
    return { w, h, 1, mode, 0, 0, 2, 2, 1, 2, -1, p0, p1, p2, p3, 0, 0, 0.3f, 0.4f, 1, 0, 0.6f, 0.7f, 1, 0.2f, 0.8f };
}

struct Count {
    long allocs, frees;
};
template <typename F> Count counted(F f) {
    gAllocs = gFrees = 0;
    gCounting = true;
    f();
    gCounting = false;
    return { gAllocs, gFrees };
}

} // namespace

TEST(RTSafetyString, NoHeapUseAndAllMemoryReturned) {
    loadPlugin();
    ASSERT_TRUE(gUnits.count("MSSString") && gUnits.count("MSSMembrane"));
    struct Case {
        const char* name;
        std::vector<float> inputs;
        std::vector<int> audio;
        int outputs, stateFrames;
    };
    const std::vector<Case> cases = {
        // Hz mode with a stateBuf (its amplitude channel too); an audio-rate exciter position
        { "MSSString", stringInputs(64, 0, 220, 2, 0.001f, 0.5f, 0), { 13, 14 }, 2, 64 },
        // open ends with bending: the tuner's eigen solver runs in the constructor
        { "MSSString", stringInputs(64, 0, 220, 2, 0.01f, 0.5f, -1, 1, 1), { 13 }, 2, 0 },
        { "MSSString", stringInputs(48, 1, 0.1f, 0.001f, -0.01f, 0.0001f), { 13 }, 2, 0 }, // per-step
        { "MSSMembrane", membraneInputs(12, 9, 0, 200, 1, 0.001f, 0.5f), { 16, 17 }, 2, 0 },
        { "MSSMembrane", membraneInputs(12, 9, 1, 0.1f, 0.001f, -0.004f, 0.0001f), { 16 }, 2, 0 },
    };
    for (const Case& c : cases) {
        FakeSynth synth(c.name, c.inputs, c.audio, c.outputs, c.stateFrames);
        long live = gRTLive;
        Count ctor = counted([&] { synth.construct(); });
        EXPECT_EQ(ctor.allocs + ctor.frees, 0) << c.name << ": heap use in the constructor";
        ASSERT_NE(synth.unit->mCalcFunc, nullptr);
        EXPECT_EQ(gRTLive, live + 1) << c.name << ": one RTAlloc block";
        Count calc = counted([&] { synth.calc(50); });
        EXPECT_EQ(calc.allocs + calc.frees, 0) << c.name << ": heap use in the calc function";
        EXPECT_GT(synth.peak(), 0.f) << c.name << ": it plays";
        EXPECT_TRUE(synth.outputsFinite());
        Count cmd = counted([&] { synth.command(c.name, "reset"); synth.calc(2); });
        EXPECT_EQ(cmd.allocs + cmd.frees, 0) << c.name << ": heap use in reset";
        Count dtor = counted([&] { synth.destroy(); });
        EXPECT_EQ(dtor.allocs + dtor.frees, 0) << c.name << ": heap use in the destructor";
        EXPECT_EQ(gRTLive, live) << c.name << ": RTAlloc given back";
        if (c.stateFrames)
            EXPECT_NE(synth.state[0], 0.f) << "the state buffer was written";
    }
}

TEST(RTSafetyString, FailedRTAllocGivesSilence) {
    loadPlugin();
    gRTBudget = 1000; // bytes: too little for any string
    FakeSynth synth("MSSString", stringInputs(64, 0, 220, 2, 0, 0.5f), { 13 }, 2);
    gPrinted.clear();
    Count all = counted([&] {
        synth.construct();
        synth.calc(3);
        synth.destroy();
    });
    gRTBudget = 1L << 40;
    EXPECT_EQ(all.allocs + all.frees, 0);
    EXPECT_EQ(synth.peak(), 0.f);
    ASSERT_FALSE(gPrinted.empty());
    EXPECT_NE(gPrinted.back().find("not enough real-time memory"), std::string::npos) << gPrinted.back();
}

TEST(RTSafetyString, NonFiniteInputsAndDivergenceNeverReachTheOutputs) {
    loadPlugin();
    const float nan = NAN, inf = INFINITY;
    // NaN parameters and an infinite excitation signal: ignored
    FakeSynth a("MSSString", stringInputs(32, 0, nan, nan, nan, nan), { 13 }, 2, 0, inf);
    a.construct();
    for (int b = 0; b < 20; ++b) {
        a.calc(1);
        ASSERT_TRUE(a.outputsFinite());
    }
    a.destroy();
    // per-step k beyond stability: muted, one reply
    int replies = gReplies;
    FakeSynth d("MSSString", stringInputs(32, 1, 1.5f, 0, 0, 0), { 13 }, 2);
    d.construct();
    for (int b = 0; b < 400; ++b) {
        d.calc(1);
        ASSERT_TRUE(d.outputsFinite());
    }
    EXPECT_EQ(gReplies, replies + 1) << "one /mss_diverged reply";
    EXPECT_EQ(d.peak(), 0.f) << "muted";
    d.command("MSSString", "reset");
    d.calc(1);
    EXPECT_TRUE(d.outputsFinite());
    d.destroy();
}
