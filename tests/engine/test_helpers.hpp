// Test helpers for the MSS engine tests: a Network<Dim> with its own memory, driven
// through the command layer with pmpd message names, as a pmpd~ patch would drive it.
#pragma once

#include "mss_commands.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

namespace mss_test {

using Channels = std::vector<std::vector<float>>;

inline mss::Capacity makeCapacity(int masses = 64, int links = 64, int bindings = 64, int params = 8) {
    mss::Capacity cap;
    cap.masses = masses;
    cap.links = links;
    cap.nlLinks = links;
    cap.inBindings = bindings;
    cap.outBindings = bindings;
    cap.params = params;
    cap.paramBindings = params * 4;
    cap.xLinks = links;
    cap.tables = 16;
    cap.interactors = 8;
    cap.interMasses = masses;
    return cap;
}

// A Reply with its own storage: `floats` of it (a network host gives the largest answer
// of its capacity, mss::answerFloats). Movable (the storage stays), not copyable.
struct OwnedReply : mss::Reply {
    std::vector<float> store;
    explicit OwnedReply(long floats = mss::Reply::kMinFloats): store(std::size_t(floats)) {
        attach(store.data(), int(floats));
    }
    OwnedReply(OwnedReply&&) = default;
    OwnedReply(const OwnedReply&) = delete;
    OwnedReply& operator=(const OwnedReply&) = delete;
};

// A network plus the host-side facts the commands need (inlets, outlets, loops).
template <int Dim> struct Model {
    std::vector<char> memory;
    mss::Network<Dim> net;
    int numInlets;
    int numOutlets;
    int loops;
    std::string lastError;
    OwnedReply reply; // the last query's answer (name null: none), as large as a host's
    mss::Changes changes; // what the last command made or changed (its done replies)
    int lastReason = 0; // the last refusal's mss::Refusal

    explicit Model(int inlets = 1, int outlets = 1, int nLoops = 1, const mss::Capacity& cap = makeCapacity())
        : numInlets(inlets), numOutlets(outlets), loops(nLoops), reply(mss::answerFloats<Dim>(cap)) {
        memory.resize(mss::Network<Dim>::bytesNeeded(cap));
        bool ok = net.init(memory.data(), memory.size(), cap);
        EXPECT_TRUE(ok) << "Network::init failed";
    }

    // Sends one command; false (with lastError set) if the engine refused it.
    bool tryMsg(const char* name, const std::vector<float>& args = {}) {
        const mss::CommandSpec* cmd = mss::findCommand(name);
        if (!cmd) {
            lastError = std::string("unknown command ") + name;
            return false;
        }
        mss::Error err;
        reply.start(nullptr);
        changes.count = 0;
        mss::CommandContext ctx { numInlets, numOutlets, &reply, &changes };
        bool ok = mss::runCommand(net, *cmd, args.data(), int(args.size()), ctx, err);
        lastError = ok ? std::string() : std::string(err.text());
        lastReason = ok ? 0 : err.reason();
        return ok;
    }

    // Sends one command that must succeed.
    void msg(const char* name, const std::vector<float>& args = {}) {
        EXPECT_TRUE(tryMsg(name, args)) << name << " refused: " << lastError;
    }

    // Runs n samples. inputs[k]: inlet k's signal (empty = silence, size 1 = constant,
    // else at least n samples); params[p] likewise for parameter p. Returns one vector per outlet.
    Channels run(int n, const Channels& inputs = {}, const Channels& params = {}) {
        static const float kZero = 0.f;
        std::vector<mss::Signal> in(static_cast<std::size_t>(numInlets), mss::Signal { &kZero, 0 });
        for (std::size_t k = 0; k < inputs.size() && k < in.size(); ++k)
            in[k] = signalOf(inputs[k], n, kZero);
        std::vector<mss::Signal> ps;
        for (const auto& p : params)
            ps.push_back(signalOf(p, n, kZero));
        Channels out(static_cast<std::size_t>(numOutlets), std::vector<float>(static_cast<std::size_t>(n), 0.f));
        std::vector<float*> outPtr;
        for (auto& o : out)
            outPtr.push_back(o.data());
        net.process(in.data(), ps.empty() ? nullptr : ps.data(), int(ps.size()), outPtr.data(), numOutlets, n,
                    loops);
        return out;
    }

private:
    static mss::Signal signalOf(const std::vector<float>& v, int n, const float& zero) {
        if (v.empty())
            return { &zero, 0 };
        if (v.size() == 1)
            return { v.data(), 0 };
        EXPECT_GE(int(v.size()), n) << "input signal shorter than the run";
        return { v.data(), 1 };
    }
};

// Everything observable about a network's state, to check that a refused command or
// a refused model changed nothing.
struct Snapshot {
    int masses = 0, links = 0, nlLinks = 0, ins = 0, outs = 0, paramBindings = 0, xLinks = 0, tables = 0;
    std::vector<float> state; // x, v, f of every mass and axis; link and NLlink rest lengths

    bool operator==(const Snapshot& o) const {
        return masses == o.masses && links == o.links && nlLinks == o.nlLinks && ins == o.ins && outs == o.outs
            && paramBindings == o.paramBindings && xLinks == o.xLinks && tables == o.tables
            && bitEqual(state, o.state);
    }

    static bool bitEqual(const std::vector<float>& a, const std::vector<float>& b) {
        if (a.size() != b.size())
            return false;
        for (std::size_t i = 0; i < a.size(); ++i)
            if (std::memcmp(&a[i], &b[i], sizeof(float)) != 0)
                return false;
        return true;
    }
};

template <int Dim> Snapshot snapshot(const mss::Network<Dim>& net) {
    Snapshot s;
    s.masses = net.numMasses();
    s.links = net.numLinks();
    s.nlLinks = net.numNLLinks();
    s.ins = net.numInBindings();
    s.outs = net.numOutBindings();
    s.paramBindings = net.numParamBindings();
    for (int i = 0; i < net.numMasses(); ++i)
        for (int a = 0; a < Dim; ++a) {
            s.state.push_back(net.position(a, i));
            s.state.push_back(net.velocity(a, i));
            s.state.push_back(net.force(a, i));
        }
    for (int i = 0; i < net.numLinks(); ++i)
        s.state.push_back(net.linkRest(i));
    for (int i = 0; i < net.numNLLinks(); ++i)
        s.state.push_back(net.nlRest(i));
    s.xLinks = net.numXLinks();
    s.tables = net.numTables();
    for (int i = 0; i < net.numXLinks(); ++i) {
        const mss::XLink& l = net.xlink(i);
        for (float v : { l.L0, l.lPrev, l.force, float(l.active), float(l.a), float(l.b) })
            s.state.push_back(v);
    }
    return s;
}

// Largest |a[i] - b[i]| over the common length.
inline double maxAbsDiff(const std::vector<float>& a, const std::vector<double>& b) {
    double m = 0.0;
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
        m = std::fmax(m, std::fabs(double(a[i]) - b[i]));
    return m;
}

// y[n] = cos(w(n+1) + w/2) / cos(w/2): a mass released from 1 at rest
// (docs/pmpd-scenarios.md §S1).
inline std::vector<double> releasedOscillator(double cosW, int n, int stepsPerSample = 1) {
    double w = std::acos(cosW);
    std::vector<double> y(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k)
        y[static_cast<std::size_t>(k)] = std::cos(w * stepsPerSample * (k + 1) + w / 2) / std::cos(w / 2);
    return y;
}

} // namespace mss_test
