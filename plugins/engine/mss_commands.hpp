// MSS engine: pmpd~'s message set as commands on a Network (the UGens' unit commands).
//
// Arguments arrive as floats, exactly as pmpd~ takes them (pmpd-spec §1.3): missing
// arguments are 0 (or the documented default), extra ones are ignored. A command with a
// bad argument (index out of range, non-finite value, axis the model lacks, full
// capacity) changes nothing and returns false with a message.
#pragma once

#include "mss_model_format.hpp"

#include <cstring>

namespace mss {

enum class Op {
    Mass,
    Link,
    NLLink,
    InPos,
    InForce,
    OutPos,
    OutSpeed,
    OutSpeedNorm,
    Pos,
    Force,
    ForceAll,
    SetK,
    SetD,
    SetL,
    SetLCurrent,
    SetM,
    SetDEnv,
    SetDEnvOffset,
    SetNLK,
    SetNLKPow,
    SetNLD,
    SetNLL,
    SetNLLMin,
    SetNLLMax,
    SetNLLCurrent,
    Min,
    Max,
    MinAll, // `min` / `max` with one value per axis
    MaxAll,
    Reset
};

struct CommandSpec {
    const char* name;
    Op op;
    int axis; // -1: not axis-specific
};

// Every command name the UGens answer to. `outSpeed` means the X speed in 1D and the
// speed norm in 2D/3D, as in pmpd~ and pmpd2d~/pmpd3d~.
inline constexpr CommandSpec kCommands[] = {
    { "mass", Op::Mass, -1 },
    { "link", Op::Link, -1 },
    { "NLlink", Op::NLLink, -1 },
    { "inPos", Op::InPos, 0 },
    { "inPosX", Op::InPos, 0 },
    { "inPosY", Op::InPos, 1 },
    { "inPosZ", Op::InPos, 2 },
    { "inForce", Op::InForce, 0 },
    { "inForceX", Op::InForce, 0 },
    { "inForceY", Op::InForce, 1 },
    { "inForceZ", Op::InForce, 2 },
    { "outPos", Op::OutPos, 0 },
    { "outPosX", Op::OutPos, 0 },
    { "outPosY", Op::OutPos, 1 },
    { "outPosZ", Op::OutPos, 2 },
    { "outSpeed", Op::OutSpeedNorm, -1 },
    { "outSpeedX", Op::OutSpeed, 0 },
    { "outSpeedY", Op::OutSpeed, 1 },
    { "outSpeedZ", Op::OutSpeed, 2 },
    { "pos", Op::Pos, 0 },
    { "posX", Op::Pos, 0 },
    { "posY", Op::Pos, 1 },
    { "posZ", Op::Pos, 2 },
    { "force", Op::Force, 0 },
    { "forceX", Op::Force, 0 },
    { "forceY", Op::Force, 1 },
    { "forceZ", Op::Force, 2 },
    { "float", Op::ForceAll, -1 },
    { "setK", Op::SetK, -1 },
    { "setD", Op::SetD, -1 },
    { "setL", Op::SetL, -1 },
    { "setLCurrent", Op::SetLCurrent, -1 },
    { "setM", Op::SetM, -1 },
    { "setDEnv", Op::SetDEnv, -1 },
    { "setDEnvOffset", Op::SetDEnvOffset, -1 },
    { "setNLK", Op::SetNLK, -1 },
    { "setNLKPow", Op::SetNLKPow, -1 },
    { "setNLD", Op::SetNLD, -1 },
    { "setNLL", Op::SetNLL, -1 },
    { "setNLLMin", Op::SetNLLMin, -1 },
    { "setNLLMax", Op::SetNLLMax, -1 },
    { "setNLLCurrent", Op::SetNLLCurrent, -1 },
    { "min", Op::MinAll, -1 },
    { "max", Op::MaxAll, -1 },
    { "minX", Op::Min, 0 },
    { "maxX", Op::Max, 0 },
    { "minY", Op::Min, 1 },
    { "maxY", Op::Max, 1 },
    { "minZ", Op::Min, 2 },
    { "maxZ", Op::Max, 2 },
    { "reset", Op::Reset, -1 },
};

inline constexpr int kNumCommands = int(sizeof(kCommands) / sizeof(kCommands[0]));

inline const CommandSpec* findCommand(const char* name) {
    for (const CommandSpec& c : kCommands)
        if (std::strcmp(c.name, name) == 0)
            return &c;
    return nullptr;
}

// What the host knows that the network does not: its signal inputs and outputs.
struct CommandContext {
    int numInlets;
    int numOutlets;
};

namespace detail {

// Reads the command's float arguments with pmpd's defaults for missing ones.
class Args {
public:
    Args(const float* v, int n): mV(v), mN(n) {}
    float get(int i, float dflt = 0.f) const { return i < mN ? mV[i] : dflt; }
    int count() const { return mN; }
    bool allFinite() const { return detail::allFinite(mV, mN); }
    bool index(int i, int limit, int& out) const { return asIndex(get(i, -1.f), limit, out); }

private:
    const float* mV;
    int mN;
};

} // namespace detail

template <int Dim, typename Real>
bool runCommand(Network<Dim, Real>& net, const CommandSpec& cmd, const float* argv, int argc, const CommandContext& ctx,
                Error& err) {
    detail::Args a(argv, argc);
    const char* name = cmd.name;
    if (!a.allFinite())
        return err.fail("%s: arguments must be finite numbers", name);
    if (cmd.axis >= Dim)
        return err.fail("%s: a %dD model has no %c axis", name, Dim, "XYZ"[cmd.axis]);

    int i = 0, j = 0;
    auto needMass = [&](int arg) {
        return a.index(arg, net.numMasses(), i) ||
            err.fail("%s: no mass at index %g (the model has %d)", name, double(a.get(arg, -1.f)), net.numMasses());
    };
    auto needLink = [&]() {
        return a.index(0, net.numLinks(), i) ||
            err.fail("%s: no link at index %g (the model has %d)", name, double(a.get(0, -1.f)), net.numLinks());
    };
    auto needNL = [&]() {
        return a.index(0, net.numNLLinks(), i) ||
            err.fail("%s: no NLlink at index %g (the model has %d)", name, double(a.get(0, -1.f)), net.numNLLinks());
    };
    auto needMultiD = [&]() { return Dim > 1 || err.fail("%s: not available in 1D models (pmpd~ has none)", name); };

    switch (cmd.op) {
    case Op::Mass: {
        // 1D: M X;  2D: M X Y DEnv;  3D: M X Y Z DEnv
        float x[3] = { a.get(0 + 1), a.get(2), a.get(3) };
        float dEnv = Dim > 1 ? a.get(1 + Dim) : 0.f;
        if (net.addMass(a.get(0), x, dEnv, 0.f) < 0)
            return err.fail("mass: too many masses (capacity %d)", net.capacity().masses);
        return true;
    }
    case Op::Link: {
        // 1D: m1 m2 K D, as pmpd~ (a 5th argument is ignored; setL sets a signed rest length).
        // 2D/3D: m1 m2 K D L0.
        if (!a.index(0, net.numMasses(), i) || !a.index(1, net.numMasses(), j))
            return err.fail("link: masses %g and %g must be < %d", double(a.get(0, -1.f)), double(a.get(1, -1.f)),
                            net.numMasses());
        if (net.numLinks() >= net.capacity().links)
            return err.fail("link: too many links (capacity %d)", net.capacity().links);
        net.addLink(i, j, a.get(2), a.get(3), Dim == 1 ? 0.f : a.get(4), net.currentLength(i, j));
        return true;
    }
    case Op::NLLink: {
        if (a.count() < 2)
            return err.fail("NLlink: needs at least 2 arguments (m1 m2 [K D Pow L0 Lmin Lmax])");
        if (!a.index(0, net.numMasses(), i) || !a.index(1, net.numMasses(), j))
            return err.fail("NLlink: masses %g and %g must be < %d", double(a.get(0, -1.f)),
                            double(a.get(1, -1.f)), net.numMasses());
        if (net.numNLLinks() >= net.capacity().nlLinks)
            return err.fail("NLlink: too many NLlinks (capacity %d)", net.capacity().nlLinks);
        float L0 = a.get(5);
        float L = net.currentLength(i, j);
        net.addNLLink(i, j, a.get(2), a.get(3), a.get(4, 1.f), L0, a.get(6, kDefaultMin), a.get(7, kDefaultMax),
                      Dim == 1 ? L - L0 : L);
        return true;
    }
    case Op::InPos:
    case Op::InForce: {
        int inlet;
        if (!a.index(0, ctx.numInlets, inlet))
            return err.fail("%s: no inlet %g (the UGen has %d inputs)", name, double(a.get(0, -1.f)), ctx.numInlets);
        if (!needMass(1))
            return false;
        InKind kind = cmd.op == Op::InPos ? InKind::Pos : InKind::Force;
        if (!net.addInBinding({ kind, cmd.axis, inlet, i, a.get(2) }))
            return err.fail("%s: too many input bindings (capacity %d)", name, net.capacity().inBindings);
        return true;
    }
    case Op::OutPos:
    case Op::OutSpeed:
    case Op::OutSpeedNorm: {
        int outlet;
        if (!a.index(0, ctx.numOutlets, outlet))
            return err.fail("%s: no outlet %g (the UGen has %d outputs)", name, double(a.get(0, -1.f)),
                            ctx.numOutlets);
        if (!needMass(1))
            return false;
        OutKind kind = cmd.op == Op::OutPos ? OutKind::Pos : OutKind::Speed;
        int axis = cmd.axis < 0 ? 0 : cmd.axis;
        if (cmd.op == Op::OutSpeedNorm && Dim > 1)
            kind = OutKind::SpeedNorm;
        if (!net.addOutBinding({ kind, axis, outlet, i, a.get(2) }))
            return err.fail("%s: too many output bindings (capacity %d)", name, net.capacity().outBindings);
        return true;
    }
    case Op::Pos:
        if (!needMass(0))
            return false;
        net.setPosition(cmd.axis, i, a.get(1));
        return true;
    case Op::Force:
        if (!needMass(0))
            return false;
        net.addForce(cmd.axis, i, a.get(1));
        return true;
    case Op::ForceAll:
        if (Dim > 1)
            return err.fail("float: only pmpd~ (1D) adds a float to every mass's force; use forceX in %dD", Dim);
        net.addForceAll(a.get(0));
        return true;
    case Op::SetK:
        if (!needLink())
            return false;
        net.setLinkK(i, a.get(1));
        return true;
    case Op::SetD:
        if (!needLink())
            return false;
        net.setLinkD(i, a.get(1));
        return true;
    case Op::SetL:
        if (!needLink())
            return false;
        net.setLinkL(i, a.get(1));
        return true;
    case Op::SetLCurrent:
        if (!needLink())
            return false;
        net.setLinkLCurrent(i, a.get(1, 1.f));
        return true;
    case Op::SetM:
        if (!needMass(0))
            return false;
        net.setMass(i, a.get(1));
        return true;
    case Op::SetDEnv:
        if (!needMultiD() || !needMass(0))
            return false;
        net.setDEnv(i, a.get(1));
        return true;
    case Op::SetDEnvOffset:
        if (!needMultiD() || !needMass(0))
            return false;
        net.setDEnvOffset(i, a.get(1));
        return true;
    case Op::SetNLK:
        if (!needNL())
            return false;
        net.setNLK(i, a.get(1));
        if (a.count() > 2)
            net.setNLPow(i, a.get(2));
        return true;
    case Op::SetNLKPow:
        if (!needNL())
            return false;
        net.setNLPow(i, a.get(1));
        return true;
    case Op::SetNLD:
        if (!needNL())
            return false;
        net.setNLD(i, a.get(1));
        return true;
    case Op::SetNLL:
        if (!needNL())
            return false;
        net.setNLL(i, a.get(1));
        return true;
    case Op::SetNLLMin:
        if (!needNL())
            return false;
        net.setNLLMin(i, a.get(1));
        return true;
    case Op::SetNLLMax:
        if (!needNL())
            return false;
        net.setNLLMax(i, a.get(1));
        return true;
    case Op::SetNLLCurrent:
        if (!needNL())
            return false;
        net.setNLLCurrent(i, a.get(1, 1.f));
        return true;
    case Op::Min:
        net.setMin(cmd.axis, a.get(0));
        return true;
    case Op::Max:
        net.setMax(cmd.axis, a.get(0));
        return true;
    case Op::MinAll:
    case Op::MaxAll:
        if (a.count() < Dim)
            return err.fail("%s: needs %d value(s), one per axis", name, Dim);
        for (int k = 0; k < Dim; ++k)
            (cmd.op == Op::MinAll) ? net.setMin(k, a.get(k)) : net.setMax(k, a.get(k));
        return true;
    case Op::Reset:
        net.clear();
        return true;
    }
    return err.fail("%s: unknown command", name);
}

} // namespace mss
