// MSS engine: the generic mass-spring network of pmpd~, pmpd2d~ and pmpd3d~.
//
// One Network<Dim> holds masses, links, nonlinear links (NLlinks), xlinks, input and
// output bindings and parameter bindings, as structure-of-arrays in memory handed in by
// the host. `process` steps it exactly as pmpd~ does (docs/pmpd-behaviour.md §step and
// §float32): float32 state, the same order of operations, the same rounding, so a scene
// built like a pmpd~ patch gives the same samples.
//
// Real is the type of the state (positions, velocities, forces, link memories):
// float (pmpd's, the default) or double. Element parameters stay float. Every stepping
// scheme computes forces through one function, accumulateForces(): links, NLlinks,
// xlinks (nonlinear laws, mss_laws.hpp), interactors (mss_interactors.hpp) and the
// masses' velocity damping; the mass extras (gravity, overdamp, speed limit) are part of
// every scheme's mass update.
//
// Plain C++17, no SuperCollider include: the UGens, the tests and the benchmarks
// all drive this same code.
//
// The parts, each in its own header, each class built on the one before it (no virtual
// call: every part is a base class template, the step is inlined as before):
//   mss_network_state.hpp     NetworkState    the masses' arrays, global bounds, gravity,
//                                             the Capacity, the memory layout of the masses
//   mss_network_links.hpp     LinkTable       links, NLlinks and xlinks (LinkTier), tables,
//                                             interactors: creation, removal, the queue of
//                                             broken links, the kernels' incidence lists
//   mss_network_bindings.hpp  NetworkBindings input, output and parameter bindings (Field)
//   mss_network_forces.hpp    ForceLaws       every force: links, NLlinks, xlinks, hinges,
//                                             interactors, DEnv (accumulateForces)
//   mss_network_schemes.hpp   NetworkSchemes  pmpd's step and the schemes with sub-steps
//                                             (Scheme), the implicit one through its hook
//                                             (the plain mass update and DEnv, per
//                                             instruction set: mss_masskernel.hpp)
//   mss_network.hpp           Network         the whole: memory layout, reset, deletions
//                                             that touch several parts, process()
// Users include this header only.
#pragma once

#include "mss_network_schemes.hpp"

#include <cstddef>

namespace mss {

template <int Dim, typename Real = float> class Network : public NetworkSchemes<Dim, Real> {
    using Base = NetworkSchemes<Dim, Real>;

protected:
    // the parts below, by name (members of a dependent base need a using-declaration)
    using Base::mCap; using Base::mF; using Base::mGrabbed; using Base::mLinkKernel; using Base::mNumX;
    using Base::mScheme; using Base::mSubsteps; using Base::mV; using Base::mX; using Base::mXL;
    using Base::updateParams;

public:
    using Base::schemeStep; using Base::step; using Base::validMass; using Base::validXLink;
    using Base::writeOutputs; using Base::xlinkTouches;
    static constexpr int kDim = Dim;
    using RealType = Real;
    using XLinkType = XLinkT<Real>;

    // Bytes of memory `init` needs for this capacity.
    static std::size_t bytesNeeded(const Capacity& cap) {
        Network probe;
        Arena counter;
        probe.carve(counter, cap);
        return counter.used();
    }

    // Lays the network out in `memory`; false if it does not fit. Starts empty.
    bool init(void* memory, std::size_t bytes, const Capacity& cap) {
        if (cap.masses < 0 || cap.links < 0 || cap.nlLinks < 0 || cap.inBindings < 0 || cap.outBindings < 0
            || cap.params < 0 || cap.paramBindings < 0 || cap.xLinks < 0 || cap.tables < 0 || cap.interactors < 0
            || cap.interMasses < 0)
            return false;
        Arena arena = alignedArena(memory, bytes);
        carve(arena, cap);
        if (arena.overflowed())
            return false;
        mCap = cap;
        mLinkKernel = linkkernel::best();
        clear();
        return true;
    }

    // pmpd's `reset`: removes every element and binding, bounds back to ±1e6.
    void clear() {
        this->clearMasses();
        this->clearLinkTable();
        this->clearBindings();
    }

    // The state of one mass, one axis (declared here, so that &Network::position is a
    // pointer to a member of Network).
    Real position(int axis, int mass) const { return mX[axis][mass]; }
    Real velocity(int axis, int mass) const { return mV[axis][mass]; }
    Real force(int axis, int mass) const { return mF[axis][mass]; }

    // ---- structure: pmpd's delLink and delMass (pmpd*_core.c) ----
    // Both keep the order of what remains: the elements after the deleted one move down by
    // one (pmpd shifts its arrays), and every index that pointed past it is lowered. Time
    // linear in the network's size; no allocation.

    // pmpd's delLink: removes xlink i (false if there is none).
    bool removeXLink(int i) {
        if (!validXLink(i))
            return false;
        this->dropXLink(i);
        this->dropXLinkParams(i);
        return true;
    }

    // pmpd's delMass: removes mass m and every link, NLlink and xlink (hinges too: m1, m2
    // or m3) attached to it; the masses after it move down. Bindings, interactors and the
    // grabbed mass that name a later mass follow it (the caller refuses the deletion of a
    // mass deletionBlocker names). False if there is no mass m.
    bool removeMass(int m) {
        if (!validMass(m))
            return false;
        this->dropLinksAt(m, [this](LinkTier tier, int from, int to) { this->remapTier(tier, from, to); });
        // xlinks: from the last, so that each removal shifts only what follows it
        for (int k = mNumX - 1; k >= 0; --k)
            if (xlinkTouches(mXL[k], m))
                removeXLink(k);
        this->shiftMassRefs(m);
        this->shiftBoundMasses(m);
        mGrabbed = mGrabbed == m ? -1 : (mGrabbed > m ? mGrabbed - 1 : mGrabbed);
        this->eraseMass(m);
        this->structureChanged();
        return true;
    }

    // Computes nSamples output samples. in[k]: signal of inlet k (numInlets of them);
    // params[p]: signal of parameter p (numParams of them, may be null if none);
    // out[o]: output buffers (numOutlets). Every output binding's outlet must be
    // < numOutlets and every input binding's inlet < numInlets (the loader checks).
    // Inputs are all read before outputs are written, so buffers may alias.
    // observer: what watches the stepping (Readout::Observer, mss_readout.hpp), called in
    // this one loop every sample: before(net, s) ahead of the sample's parameters and
    // steps, after(net, out, numOutlets, s) once its outputs are written. The default
    // does nothing: the plain loop, no call per sample.
    struct NoObserver {
        void before(const Network&, int) {}
        void after(const Network&, float* const*, int, int) {}
    };
    template <typename Observer = NoObserver>
    void process(const Signal* in, const Signal* params, int numParams, float* const* out,
                 int numOutlets, int nSamples, int loops, Observer&& observer = Observer()) {
        for (int s = 0; s < nSamples; ++s) {
            observer.before(*this, s);
            if (numParams > 0)
                updateParams(params, numParams < mCap.params ? numParams : mCap.params, s);
            for (int l = 0; l < loops; ++l) {
                if (mScheme == Scheme::Pmpd && mSubsteps == 1)
                    step(in, s);
                else
                    schemeStep(in, s);
            }
            writeOutputs(out, numOutlets, s);
            observer.after(*this, out, numOutlets, s);
        }
    }

private:
    // The memory layout: the parts' arrays, one block after the other.
    template <typename A> void carve(A& arena, const Capacity& cap) {
        this->carveMasses(arena, cap);
        this->carveLinkTiers(arena, cap);
        this->carveBindings(arena, cap);
        this->carveXLinks(arena, cap);
    }
};

} // namespace mss
