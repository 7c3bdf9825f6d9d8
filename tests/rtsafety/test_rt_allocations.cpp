// Real-time safety of the UGens, proven: the plugin binary is loaded into a small fake
// server (the InterfaceTable, World, Graph, wires and buffers a UGen sees), and every
// heap allocation and free made while a UGen is constructed, calculates, handles unit
// commands and is destroyed is counted. RTAlloc is the only memory a UGen may take; it
// must all be given back. malloc, calloc, realloc, free, new and delete are interposed
// in this executable, so they count calls from the plugin too.
#include "model_packer.hpp"
#include "mss_commands.hpp"

#include "SC_PlugIn.h"

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <new>
#include <string>
#include <vector>

// ---- counting allocator -------------------------------------------------------------

extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void __libc_free(void*);

namespace {
bool gCounting = false; // on while plugin code runs
long gAllocs = 0, gFrees = 0;

// Host functions (Print, RTAlloc...) are the server's, not the plugin's: they pause counting.
struct HostCall {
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

// ---- the fake server ----------------------------------------------------------------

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
long gRTLive = 0;         // RTAlloc blocks not yet freed
long gRTBudget = 1L << 40; // bytes RTAlloc may still hand out (to test failure)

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

void fakeClearUnitOutputs(Unit* unit, int n) {
    for (uint32 o = 0; o < unit->mNumOutputs; ++o)
        std::memset(unit->mOutBuf[o], 0, sizeof(float) * size_t(n));
}

void fakeSendNodeReply(Node*, int, const char*, int, const float*) { ++gReplies; }

InterfaceTable gTable;

void loadPlugin() {
    static bool loaded = false;
    if (loaded)
        return;
    loaded = true;
    gTable.mSineSize = 0;
    gTable.fPrint = fakePrint;
    gTable.fDefineUnit = fakeDefineUnit;
    gTable.fDefineUnitCmd = fakeDefineUnitCmd;
    gTable.fRTAlloc = fakeRTAlloc;
    gTable.fRTFree = fakeRTFree;
    gTable.fClearUnitOutputs = fakeClearUnitOutputs;
    gTable.fSendNodeReply = fakeSendNodeReply;
    void* lib = dlopen(MSS_PLUGIN_PATH, RTLD_NOW | RTLD_LOCAL);
    ASSERT_NE(lib, nullptr) << dlerror();
    auto load = reinterpret_cast<void (*)(InterfaceTable*)>(dlsym(lib, "load"));
    ASSERT_NE(load, nullptr);
    load(&gTable);
}

// An OSC argument block for sc_msg_iter: ",ff..." type tags, then big-endian values.
// Written into fixed storage, so sending a command allocates nothing on either side.
struct OscArgs {
    char data[256];
    int size = 0;
    void put(char c) { data[size++] = c; }
    void pad() {
        do
            put(0);
        while (size % 4);
    }
    OscArgs(std::initializer_list<float> values, const char* symbol) {
        put(',');
        if (symbol)
            put('s');
        for (size_t i = 0; i < values.size(); ++i)
            put('f');
        pad();
        if (symbol) {
            for (const char* c = symbol; *c; ++c)
                put(*c);
            pad();
        }
        for (float v : values) {
            uint32_t bits;
            std::memcpy(&bits, &v, 4);
            for (int k = 3; k >= 0; --k)
                put(char((bits >> (8 * k)) & 0xff));
        }
    }
};

// One UGen instance in a one-unit synth, with its wires, outputs and a model buffer.
struct FakeSynth {
    World world {};
    Graph graph {};
    Rate fullRate {}, bufRate {};
    SndBuf buffers[2] {};
    std::vector<float> model;
    std::vector<Wire> wires;
    std::vector<Wire*> inputs, outputs;
    std::vector<float*> inBufs, outBufs;
    std::vector<std::vector<float>> storage;
    std::vector<char> unitMemory;
    Unit* unit = nullptr;
    const UnitEntry* entry = nullptr;
    int blockSize;

    // inputs: scalar values of every UGen input (as the SynthDef gives them); audioInputs:
    // which of them are audio-rate signals (filled with a test signal).
    FakeSynth(const std::string& name, std::vector<float> model_, const std::vector<float>& inputValues,
              const std::vector<int>& audioInputs, int numOutputs, bool audioRate, int block = 64)
        : model(std::move(model_)), blockSize(block) {
        world.ft = &gTable;
        world.mSampleRate = 48000;
        world.mBufLength = block;
        fullRate.mSampleRate = 48000;
        fullRate.mBufLength = block;
        fullRate.mSlopeFactor = 1.0 / block;
        bufRate.mSampleRate = 48000.0 / block;
        bufRate.mBufLength = 1;
        bufRate.mSlopeFactor = 1.0;
        world.mFullRate = fullRate;
        world.mBufRate = bufRate;
        buffers[0].data = model.data();
        buffers[0].channels = 1;
        buffers[0].samples = buffers[0].frames = int(model.size());
        world.mNumSndBufs = 2; // buffer 1 exists but is not allocated
        world.mSndBufs = buffers;
        graph.mLocalSndBufs = nullptr;
        graph.localBufNum = 0;

        const int n = int(inputValues.size());
        const int length = audioRate ? block : 1;
        wires.resize(size_t(n + numOutputs));
        storage.resize(size_t(n + numOutputs), std::vector<float>(size_t(block), 0.f));
        for (int i = 0; i < n; ++i) {
            bool audio = std::find(audioInputs.begin(), audioInputs.end(), i) != audioInputs.end();
            Wire& w = wires[size_t(i)];
            w.mCalcRate = audio ? calc_FullRate : calc_ScalarRate;
            w.mBuffer = storage[size_t(i)].data();
            for (int s = 0; s < block; ++s)
                w.mBuffer[s] = audio ? 0.01f * float((s * 7) % 13) - 0.06f : inputValues[size_t(i)];
            w.mScalarValue = inputValues[size_t(i)];
            inputs.push_back(&w);
            inBufs.push_back(w.mBuffer);
        }
        for (int o = 0; o < numOutputs; ++o) {
            Wire& w = wires[size_t(n + o)];
            w.mCalcRate = audioRate ? calc_FullRate : calc_BufRate;
            w.mBuffer = storage[size_t(n + o)].data();
            outputs.push_back(&w);
            outBufs.push_back(w.mBuffer);
        }
        entry = &gUnits.at(name);
        unitMemory.assign(entry->size, char(0xCD)); // the server does not zero unit memory
        unit = reinterpret_cast<Unit*>(unitMemory.data());
        unit->mWorld = &world;
        unit->mUnitDef = nullptr;
        unit->mParent = &graph;
        unit->mNumInputs = uint32(n);
        unit->mNumOutputs = uint32(numOutputs);
        unit->mCalcRate = int16(audioRate ? calc_FullRate : calc_BufRate);
        unit->mSpecialIndex = 0;
        unit->mParentIndex = 0;
        unit->mDone = 0;
        unit->mInput = inputs.data();
        unit->mOutput = outputs.data();
        unit->mRate = audioRate ? &world.mFullRate : &world.mBufRate;
        unit->mExtensions = nullptr;
        unit->mInBuf = inBufs.data();
        unit->mOutBuf = outBufs.data();
        unit->mCalcFunc = nullptr;
        unit->mBufLength = length;
        (void)length;
    }

    void construct() { entry->ctor(unit); }
    void calc(int blocks) {
        for (int b = 0; b < blocks; ++b)
            unit->mCalcFunc(unit, unit->mBufLength);
    }
    void command(const std::string& unitName, const char* cmd, std::initializer_list<float> args,
                 const char* symbol = nullptr) {
        OscArgs osc(args, symbol);
        UnitCmdFunc func;
        {
            HostCall host; // finding the command is the server's work, not the UGen's
            func = gUnitCmds.at(unitName).at(cmd);
        }
        sc_msg_iter iter(osc.size, osc.data);
        func(unit, &iter);
    }
    void destroy() {
        if (entry->dtor)
            entry->dtor(unit);
    }
    bool outputsFinite() const {
        for (const float* out : outBufs)
            for (int s = 0; s < int(unit->mBufLength); ++s)
                if (!std::isfinite(out[s]))
                    return false;
        return true;
    }
};

std::vector<float> testModel(int dim) {
    mss_test::Packer p;
    p.dim = dim;
    p.inlets = 1;
    p.outlets = 2;
    p.mass(0.f, { 0.f, 0.f, 0.f }, {}, {}, 0.f, 0.f);
    for (int i = 1; i <= 6; ++i)
        p.mass(1.f, { float(i), 0.1f * float(i % 2), 0.f }, {}, {}, dim > 1 ? 0.001f : 0.f, 0.f);
    p.mass(0.f, { 7.f, 0.f, 0.f }, {}, {}, 0.f, 0.f);
    for (int i = 0; i < 7; ++i) // a chain (vectorised kernel) ...
        p.links.push_back({ float(i), float(i + 1), 0.1f, 0.001f, dim > 1 ? 0.8f : 0.f, 1.f });
    p.links.push_back({ 1.f, 5.f, 0.02f, 0.f, dim > 1 ? 3.5f : 0.f, 4.f }); // ... and a lone link
    p.nlLinks.push_back({ 2.f, 4.f, 0.01f, 0.001f, 1.5f, dim > 1 ? 2.f : 0.5f, -10.f, 10.f, 0.f });
    p.ins.push_back({ 1.f, 0.f, 0.f, 3.f, 0.1f });
    p.outs.push_back({ 0.f, 0.f, 0.f, 2.f, 1.f });
    p.outs.push_back({ 2.f, 0.f, 1.f, 4.f, 1.f });
    p.params.push_back(0.1f);
    p.paramBindings.push_back({ 0.f, float(mss::Field::LinkK), 0.f, 1.f });
    return p.pack();
}

const char* unitName(int dim) { return dim == 1 ? "MSS1D" : dim == 2 ? "MSS2D" : "MSS3D"; }

// UGen inputs: bufnum, loops, numInlets, numParams, 5 capacities, 1 signal, 1 parameter.
std::vector<float> inputsFor(float bufnum, float loops = 1.f, float capacity = 16.f) {
    return { bufnum, loops, 1.f, 1.f, capacity, capacity, capacity, capacity, capacity, 0.f, 0.1f };
}

// Runs a whole life cycle with allocation counting on; returns the allocations + frees seen.
long countedLifeCycle(FakeSynth& synth, const std::string& name, bool withCommands) {
    gAllocs = gFrees = 0;
    gCounting = true;
    synth.construct();
    synth.calc(20);
    if (withCommands) {
        for (const mss::CommandSpec& c : mss::kCommands) {
            synth.command(name, c.name, { 1.f, 2.f, 0.5f, 0.25f, 1.f }); // good or bad: both must be RT-safe
            synth.command(name, c.name, { 99.f, -1.f });                 // out of range
            synth.command(name, c.name, {}, "aGroupName");               // a symbol: refused
            synth.calc(1);
        }
        synth.command(name, "reload", {});
        synth.calc(5);
        synth.command(name, "reset", {});
        synth.calc(5);
    }
    synth.destroy();
    gCounting = false;
    return gAllocs + gFrees;
}

} // namespace

class RTSafety : public ::testing::TestWithParam<int> {
protected:
    void SetUp() override {
        loadPlugin();
        gPrinted.clear();
        gReplies = 0;
        gRTLive = 0;
        gRTBudget = 1L << 40;
    }
};

TEST_P(RTSafety, NoHeapUseInConstructorCalcCommandsDestructor) {
    const int dim = GetParam();
    for (bool audio : { true, false }) {
        FakeSynth synth(unitName(dim), testModel(dim), inputsFor(0.f), audio ? std::vector<int> { 9, 10 } : std::vector<int> {}, 2, audio);
        EXPECT_EQ(countedLifeCycle(synth, unitName(dim), true), 0) << (audio ? ".ar" : ".kr");
        EXPECT_TRUE(synth.outputsFinite());
        EXPECT_EQ(gRTLive, 0) << "every RTAlloc block is freed in the destructor";
        EXPECT_GT(gPrinted.size(), 0u) << "bad commands were reported";
    }
}

TEST_P(RTSafety, FailuresAreSilentAndRTSafe) {
    const int dim = GetParam();
    struct Case {
        const char* what;
        float bufnum;
        float loops;
        long budget;
        std::vector<float> model;
    };
    std::vector<float> corrupt = testModel(dim);
    corrupt[mss::format::kHeaderSize + mss::format::kBoundsSize] = NAN; // a mass with M = NaN
    std::vector<Case> cases = {
        { "missing buffer", 7.f, 1.f, 1L << 40, testModel(dim) },
        { "unallocated buffer", 1.f, 1.f, 1L << 40, testModel(dim) },
        { "corrupt model", 0.f, 1.f, 1L << 40, corrupt },
        { "wrong dimension", 0.f, 1.f, 1L << 40, testModel(dim == 1 ? 2 : 1) },
        { "loops out of range", 0.f, 0.f, 1L << 40, testModel(dim) },
        { "real-time memory exhausted", 0.f, 1.f, 64, testModel(dim) },
    };
    for (const Case& c : cases) {
        gRTBudget = c.budget;
        gPrinted.clear();
        FakeSynth synth(unitName(dim), c.model, inputsFor(c.bufnum, c.loops), { 9 }, 2, true);
        EXPECT_EQ(countedLifeCycle(synth, unitName(dim), true), 0) << c.what;
        for (const float* out : synth.outBufs)
            for (int s = 0; s < 64; ++s)
                EXPECT_EQ(out[s], 0.f) << c.what << ": silence";
        EXPECT_FALSE(gPrinted.empty()) << c.what << ": says why";
        EXPECT_EQ(gRTLive, 0) << c.what;
    }
}

TEST_P(RTSafety, DivergenceIsMutedRepliedAndRTSafe) {
    const int dim = GetParam();
    mss_test::Packer p;
    p.dim = dim;
    p.inlets = 1;
    p.outlets = 1;
    for (int a = 0; a < 3; ++a) {
        p.bounds[a] = -1e38f;
        p.bounds[3 + a] = 1e38f;
    }
    p.mass(0.f, { 0.f, 0.f, 0.f }, {}, {}, 0.f, 0.f);
    p.mass(1.f, { 1.f, 0.f, 0.f }, {}, {}, 0.f, 0.f);
    p.links.push_back({ 0.f, 1.f, 50.f, 0.f, 0.f, 1.f }); // K/M = 50: explodes
    p.outs.push_back({ 0.f, 0.f, 0.f, 1.f, 1.f });
    FakeSynth synth(unitName(dim), p.pack(), { 0.f, 1.f, 1.f, 0.f, 0, 0, 0, 0, 0, 0.f }, { 9 }, 1, true);
    gAllocs = gFrees = 0;
    gCounting = true;
    synth.construct();
    synth.calc(40);
    gCounting = false;
    EXPECT_EQ(gAllocs + gFrees, 0);
    EXPECT_TRUE(synth.outputsFinite());
    EXPECT_EQ(synth.outBufs[0][63], 0.f) << "muted";
    EXPECT_EQ(gReplies, 1) << "one /mss_diverged reply";
    synth.destroy();
}

INSTANTIATE_TEST_SUITE_P(Dims, RTSafety, ::testing::Values(1, 2, 3));
