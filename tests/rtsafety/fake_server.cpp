// The fake server of fake_server.hpp, and the counting allocator.
#include "fake_server.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <new>

extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void __libc_free(void*);

namespace {
bool gCounting = false; // on while plugin code runs
long gAllocs = 0, gFrees = 0;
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

namespace fake {

std::map<std::string, UnitEntry> units;
std::map<std::string, std::map<std::string, UnitCmdFunc>> unitCommands;
std::map<std::string, BufGenFunc> bufGens;
std::vector<std::string> printed;
int replies = 0;
std::vector<SentReply> sent;
long rtLive = 0;
long rtBudget = 1L << 40;

HostCall::HostCall(): was(gCounting) { gCounting = false; }
HostCall::~HostCall() { gCounting = was; }

Count counted(const std::function<void()>& f) {
    gAllocs = gFrees = 0;
    gCounting = true;
    f();
    gCounting = false;
    return { gAllocs, gFrees };
}

namespace {

int fakePrint(const char* fmt, ...) {
    HostCall host;
    char text[512];
    va_list args;
    va_start(args, fmt);
    std::vsnprintf(text, sizeof(text), fmt, args);
    va_end(args);
    printed.emplace_back(text);
    return 0;
}

bool fakeDefineUnit(const char* name, size_t size, UnitCtorFunc ctor, UnitDtorFunc dtor, uint32) {
    HostCall host;
    units[name] = { size, ctor, dtor };
    return true;
}

bool fakeDefineUnitCmd(const char* unit, const char* cmd, UnitCmdFunc func) {
    HostCall host;
    unitCommands[unit][cmd] = func;
    return true;
}

void* fakeRTAlloc(World*, size_t n) {
    HostCall host;
    if (long(n) > rtBudget)
        return nullptr;
    rtBudget -= long(n);
    ++rtLive;
    return __libc_malloc(n);
}

void fakeRTFree(World*, void* p) {
    HostCall host;
    if (p) {
        --rtLive;
        __libc_free(p);
    }
}

void fakeClearUnitOutputs(Unit* unit, int n) {
    for (uint32 o = 0; o < unit->mNumOutputs; ++o)
        std::memset(unit->mOutBuf[o], 0, sizeof(float) * size_t(n));
}

void fakeSendNodeReply(Node*, int, const char* path, int n, const float* values) {
    HostCall host;
    ++replies;
    sent.push_back({ path, std::vector<float>(values, values + n) });
}

bool fakeDefineBufGen(const char* name, BufGenFunc func) {
    HostCall host;
    bufGens[name] = func;
    return true;
}

// As the server's BufAlloc (called by BufGens only): fresh zeroed storage for the Buffer.
int fakeBufAlloc(SndBuf* buf, int channels, int frames, double sampleRate) {
    HostCall host;
    static std::vector<std::vector<float>> storage; // until the program ends, as Buffers live
    storage.emplace_back(std::size_t(channels) * std::size_t(frames), 0.f);
    buf->data = storage.back().data();
    buf->channels = channels;
    buf->frames = frames;
    buf->samples = channels * frames;
    buf->samplerate = sampleRate;
    return 0;
}

InterfaceTable gTable;

} // namespace

void loadPlugin(const char* path) {
    static std::vector<std::string> loaded;
    if (std::find(loaded.begin(), loaded.end(), path) != loaded.end())
        return;
    loaded.emplace_back(path);
    gTable.fPrint = fakePrint;
    gTable.fDefineUnit = fakeDefineUnit;
    gTable.fDefineUnitCmd = fakeDefineUnitCmd;
    gTable.fDefineBufGen = fakeDefineBufGen;
    gTable.fBufAlloc = fakeBufAlloc;
    gTable.fRTAlloc = fakeRTAlloc;
    gTable.fRTFree = fakeRTFree;
    gTable.fClearUnitOutputs = fakeClearUnitOutputs;
    gTable.fSendNodeReply = fakeSendNodeReply;
    void* lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    ASSERT_NE(lib, nullptr) << dlerror();
    auto load = reinterpret_cast<void (*)(InterfaceTable*)>(dlsym(lib, "load"));
    ASSERT_NE(load, nullptr);
    load(&gTable);
}

void resetState() {
    printed.clear();
    replies = 0;
    sent.clear();
    rtLive = 0;
    rtBudget = 1L << 40;
}

void OscArgs::pad() {
    do
        put(0);
    while (size % 4);
}

OscArgs::OscArgs(std::initializer_list<float> values, const char* symbol) {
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

FakeSynth::FakeSynth(const std::string& unitName, const std::vector<float>& values,
                     const std::vector<int>& audioInputs, int numOutputs, bool audioRate,
                     std::vector<BufferSpec> bufferSpecs, AudioIn audioIn, int block)
    : name(unitName) {
    world.ft = &gTable;
    world.mSampleRate = 48000;
    world.mBufLength = block;
    world.mFullRate.mSampleRate = 48000;
    world.mFullRate.mSampleDur = 1.0 / 48000;
    world.mFullRate.mBufLength = block;
    world.mFullRate.mSlopeFactor = 1.0 / block;
    world.mBufRate.mSampleRate = 48000.0 / block;
    world.mBufRate.mSampleDur = block / 48000.0;
    world.mBufRate.mBufLength = 1;
    world.mBufRate.mSlopeFactor = 1.0;
    // made in place: under SUPERNOVA a SndBuf holds a lock and cannot be copied
    buffers = std::vector<SndBuf>(bufferSpecs.size());
    for (size_t i = 0; i < bufferSpecs.size(); ++i) {
        const BufferSpec& b = bufferSpecs[i];
        SndBuf& buf = buffers[i];
        buf.data = b.data;
        buf.channels = b.channels;
        buf.frames = b.frames;
        buf.samples = b.frames * b.channels;
    }
    world.mNumSndBufs = uint32(buffers.size());
    world.mSndBufs = buffers.data();
    world.mSndBufsNonRealTimeMirror = buffers.data(); // one set of Buffers: BufGens see the same
    graph.mLocalSndBufs = nullptr;
    graph.localBufNum = 0;

    const int n = int(values.size());
    wires.resize(size_t(n + numOutputs));
    storage.resize(size_t(n + numOutputs), std::vector<float>(size_t(block), 0.f));
    for (int i = 0; i < n; ++i) {
        bool audio = std::find(audioInputs.begin(), audioInputs.end(), i) != audioInputs.end();
        Wire& w = wires[size_t(i)];
        w.mCalcRate = audio ? calc_FullRate : calc_ScalarRate;
        w.mBuffer = storage[size_t(i)].data();
        for (int s = 0; s < block; ++s)
            w.mBuffer[s] = !audio ? values[size_t(i)]
                                  : audioIn.isTone ? 0.3f * std::sin(0.7f * float(s)) : audioIn.value;
        w.mScalarValue = values[size_t(i)];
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
    entry = &units.at(name);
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
    unit->mBufLength = audioRate ? block : 1;
}

void FakeSynth::calc(int blocks) {
    for (int b = 0; b < blocks; ++b)
        unit->mCalcFunc(unit, unit->mBufLength);
}

void FakeSynth::command(const char* cmd, std::initializer_list<float> args, const char* symbol) {
    OscArgs osc(args, symbol);
    UnitCmdFunc func;
    {
        HostCall host; // finding the command is the server's work, not the UGen's
        func = unitCommands.at(name).at(cmd);
    }
    sc_msg_iter iter(osc.size, osc.data);
    func(unit, &iter);
}

void FakeSynth::bufGen(const char* gen, int buffer, std::initializer_list<float> args) {
    OscArgs osc(args);
    BufGenFunc func;
    {
        HostCall host;
        func = bufGens.at(gen);
    }
    sc_msg_iter iter(osc.size, osc.data);
    func(&world, &buffers.at(size_t(buffer)), &iter);
}

void FakeSynth::destroy() {
    if (entry->dtor)
        entry->dtor(unit);
}

bool FakeSynth::outputsFinite() const {
    for (const float* out : outBufs)
        for (int s = 0; s < unit->mBufLength; ++s)
            if (!std::isfinite(out[s]))
                return false;
    return true;
}

float FakeSynth::peak() const {
    float p = 0.f;
    for (const float* out : outBufs)
        for (int s = 0; s < unit->mBufLength; ++s)
            p = std::max(p, std::fabs(out[s]));
    return p;
}

} // namespace fake
