// A small fake SuperCollider server for RT-safety tests: it loads a plugin binary,
// builds one unit of a one-unit synth (wires, rates, Buffers, unit memory not zeroed),
// and counts every heap allocation and free while plugin code runs. malloc, calloc,
// realloc, free, new and delete are interposed in the test executable (fake_server.cpp),
// so calls from the plugin are counted too; the server's own functions (Print,
// RTAlloc...) pause the counting. RTAlloc is the only memory a UGen may take.
#pragma once

#include <gtest/gtest.h> // before SC_PlugIn.h, whose macros (Print...) would rename gtest's functions

#include "SC_PlugIn.h"

#include <cmath>
#include <functional>
#include <initializer_list>
#include <map>
#include <string>
#include <vector>

namespace fake {

// Heap use seen while counting was on.
struct Count {
    long allocs = 0, frees = 0;
    long total() const { return allocs + frees; }
};

// Runs f with counting on.
Count counted(const std::function<void()>& f);

// The server's side of a call: counting paused for its lifetime.
struct HostCall {
    bool was;
    HostCall();
    ~HostCall();
};

struct UnitEntry {
    size_t size;
    UnitCtorFunc ctor;
    UnitDtorFunc dtor;
};

// What the plugin registered and did.
extern std::map<std::string, UnitEntry> units;
extern std::map<std::string, std::map<std::string, UnitCmdFunc>> unitCommands;
extern std::map<std::string, BufGenFunc> bufGens;
extern std::vector<std::string> printed;
extern int replies;    // SendNodeReply calls
// Every node reply sent, in order (path and values); clear it as `replies` is reset.
struct SentReply {
    std::string path;
    std::vector<float> values;
};
extern std::vector<SentReply> sent;
extern long rtLive;    // RTAlloc blocks not yet freed
extern long rtBudget;  // bytes RTAlloc may still hand out (lower it to test failure)

// Loads the plugin (once per path) and lets it register its units.
void loadPlugin(const char* path);

// A test's fresh start: nothing printed, replied or allocated, an unlimited RT budget.
void resetState();

// An OSC argument block for sc_msg_iter (",sff..."), in fixed storage: building it
// allocates nothing.
struct OscArgs {
    char data[256];
    int size = 0;
    OscArgs(std::initializer_list<float> values, const char* symbol = nullptr);

private:
    void put(char c) { data[size++] = c; }
    void pad();
};

// What the audio-rate inputs carry: a test tone, or one value in every sample (any value:
// NaN, Inf and 1e30 are what a bus can carry too). A type of its own, so that a plain float
// (NAN once meant "the tone") no longer compiles as this argument.
struct AudioIn {
    static AudioIn tone() { return AudioIn(); }
    static AudioIn constant(float v) {
        AudioIn a;
        a.isTone = false;
        a.value = v;
        return a;
    }
    bool isTone = true;
    float value = 0.f;
};

// A Buffer the synth can see: data (nullptr: not allocated), channels, frames.
struct BufferSpec {
    float* data;
    int channels;
    int frames;
};

// One UGen instance in a one-unit synth.
struct FakeSynth {
    World world {};
    Graph graph {};
    std::vector<SndBuf> buffers;
    std::vector<Wire> wires;
    std::vector<Wire*> inputs, outputs;
    std::vector<float*> inBufs, outBufs;
    std::vector<std::vector<float>> storage;
    std::vector<char> unitMemory;
    Unit* unit = nullptr;
    const UnitEntry* entry = nullptr;
    std::string name;

    // values: every input's value (scalar rate); audioInputs: which inputs are audio-rate
    // signals instead, carrying audioIn (a test tone, or a constant).
    FakeSynth(const std::string& unitName, const std::vector<float>& values, const std::vector<int>& audioInputs,
              int numOutputs, bool audioRate = true, std::vector<BufferSpec> bufferSpecs = {},
              AudioIn audioIn = AudioIn::tone(), int block = 64);

    void construct() { entry->ctor(unit); }
    void calc(int blocks);
    void command(const char* cmd, std::initializer_list<float> args = {}, const char* symbol = nullptr);
    // A BufGen (/b_gen buffer "name" args...) on this synth's Buffers, run in place. The
    // real server runs it on its non-real-time thread, where it may allocate (what
    // `counted` sees of it is allowed). BufAlloc's memory lives until the program ends.
    void bufGen(const char* name, int buffer, std::initializer_list<float> args);
    void destroy();
    bool outputsFinite() const;
    float peak() const;
};

} // namespace fake
