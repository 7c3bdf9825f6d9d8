// MSSModal: modal synthesis of a linear MSS model, and the `mssModes` BufGen that makes
// its modes (plugins/engine/mss_modal.hpp).
//
// /b_gen modesBuf "mssModes" modelBuf maxHz minDb loops [maxDofs [maxError [seconds]]]
//   runs on the server's non-real-time thread (an asynchronous command, in order in an
//   NRT score): eigen-decomposes the model in modelBuf and writes the modes kept into
//   modesBuf (reallocated to fit). Posts how many modes were kept of how many. A model
//   with more mobile degrees of freedom than maxDofs is refused: the decomposition's time
//   grows as their cube and holds up the NRT thread. maxDofs 0 or absent: the defaults,
//   modal::kDefaultMaxDofs for classical damping (the symmetric decomposition), and
//   modal::kDefaultMaxDofsGeneral for any other; a maxDofs given is the cap for both.
//   maxError > 0: the reduction by the scene (modal::Options::maxError; seconds its
//   horizon, default 10); header field 7 holds its predicted error.
//
// MSSModal inputs (mirror MSSModal.sc):
//   0 bufnum     ir  modes Buffer
//   1 numInlets  ir  how many signal inputs follow
//   2..          signal inputs (any rate): the model's force inlets
// Outputs: the model's outlets (more outputs stay at 0).
// Unit command "reset": back to the model's initial state.

#include "SC_PlugIn.hpp"
#include "mss_modal.hpp"

#include <cmath>
#include <cstring>
#include <exception>
#include <new>

static InterfaceTable* ft;

#include "mss_unit_base.hpp"

namespace mss {

void modesGen(World* world, SndBuf* buf, sc_msg_iter* msg) {
    int modelBuf = msg->geti(-1);
    modal::Options opt;
    opt.maxHz = msg->getf(0.f);
    opt.minDb = msg->getf(-200.f);
    opt.stepsPerSample = msg->getf(1.f);
    const int maxDofs = msg->geti(0);
    if (maxDofs > 0)
        opt.setCap(maxDofs);
    const float maxError = msg->getf(0.f), seconds = msg->getf(10.f);
    if (std::isfinite(maxError) && maxError > 0.f)
        opt.maxError = double(maxError);
    if (std::isfinite(seconds) && seconds > 0.f)
        opt.seconds = double(seconds);
    opt.sampleRate = world->mSampleRate;
    std::vector<float> out;
    modal::Summary sum;
    Error err;
    bool ok = false;
    try {
        SndBuf* model
            = modelBuf >= 0 && uint32(modelBuf) < world->mNumSndBufs ? World_GetNRTBuf(world, modelBuf) : nullptr;
        if (!model || !model->data)
            err.fail("model buffer %d does not exist or is not allocated", modelBuf);
        else
            ok = modal::computeModes(model->data, long(model->samples), opt, out, sum, err);
    } catch (const std::exception& e) {
        err.fail("%s", e.what());
    }
    if (ok) {
        Print("mssModes: %d of %d modes kept (%s)\n", sum.kept, sum.total,
              sum.classical ? "classical damping: symmetric decomposition" : "general decomposition");
        if (opt.maxError > 0)
            Print("mssModes: the scene's reduction dropped %d modes; predicted error %g (relative RMS of the outputs)\n",
                  sum.sceneDropped, sum.predictedError);
    } else {
        Print("mssModes: %s; no modes written\n", err.text());
        modal::noModes(opt, out);
    }
    if (BufAlloc(buf, 1, int(out.size()), world->mSampleRate) != 0) {
        Print("mssModes: cannot allocate %d floats\n", int(out.size()));
        return;
    }
    std::memcpy(buf->data, out.data(), sizeof(float) * out.size());
}

class MSSModal : public unit::UnitBase {
public:
    MSSModal(): UnitBase("MSSModal") {
        mMemory = nullptr;
        mBank = nullptr;
        if (!setUp()) {
            mBank = nullptr;
            failed();
            return;
        }
        mCalcFunc = make_calc_function<MSSModal, &MSSModal::next>();
        ClearUnitOutputs(this, 1); // the init sample
    }

    ~MSSModal() {
        if (mMemory)
            RTFree(mWorld, mMemory);
    }

    void reset() {
        if (mBank) {
            mBank->reset();
            mDivergence.recovered();
        }
    }

private:
    static constexpr int kMaxOutputs = modal::kMaxPorts;
    static_assert(kMaxOutputs == ports::kMaxModalPorts, "mss_ports.hpp allows as many");

    bool setUp() {
        if (!unit::checkDeclaration<ports::kModalFixed>(this, mName, ports::modal))
            return false;
        if (!unit::integerInput(mName, "numInlets", in0(1), 0, ports::kMaxNetworkSignals, mInlets))
            return false;
        mModes.bind(this, in0(0));
        SndBuf* buf = mModes.find(this);
        if (!buf)
            return MSS_UNIT_FAIL(mName, "modes buffer %g does not exist", double(in0(0)));
        LOCK_SNDBUF_SHARED(buf);
        Error err;
        modal::ModesHeader h;
        if (!buf->data || !modal::readModesHeader(buf->data, long(buf->samples), h, err))
            return MSS_UNIT_FAIL(mName, "buffer %g: %s", double(in0(0)), buf->data ? err.text() : "not allocated");
        if (h.inlets > mInlets || h.outlets > int(numOutputs()))
            return MSS_UNIT_FAIL(mName, "the modes read %d input(s) and write %d output(s); the UGen has %d and %d",
                                 h.inlets, h.outlets, mInlets, int(numOutputs()));
        const std::size_t bankBytes = modal::ModalBank::bytesNeeded(h);
        const std::size_t total = sizeof(modal::ModalBank) + Arena::kAlign + sizeof(Signal) * (mInlets + 1)
            + Arena::kAlign + bankBytes;
        mMemory = RTAlloc(mWorld, total);
        if (!mMemory)
            return MSS_UNIT_FAIL(mName, "not enough real-time memory (%.1f KB needed); raise ServerOptions.memSize",
                                 double(total) / 1024.0);
        Arena arena = alignedArena(mMemory, total);
        void* bankSpace = arena.take<modal::ModalBank>(1);
        mSignals = arena.take<Signal>(std::size_t(mInlets + 1));
        void* arrays = arena.take<char>(bankBytes);
        mBank = new (bankSpace) modal::ModalBank();
        if (!arrays || !mBank->init(arrays, bankBytes, buf->data, h))
            return MSS_UNIT_FAIL(mName, "internal error: memory layout");
        mOutlets = h.outlets;
        return true;
    }

    void next(int nSamples) {
        unit::DenormalGuard flushDenormals;
        if (mutedBlock(nSamples))
            return;
        for (int k = 0; k < mInlets; ++k)
            mSignals[k] = { in(2 + k), isAudioRateIn(2 + k) && nSamples > 1 ? 1 : 0 };
        float* outs[kMaxOutputs];
        outputPointers(outs, mOutlets);
        mBank->process(mSignals, outs, nSamples);
        for (int o = mOutlets; o < int(numOutputs()); ++o)
            std::memset(out(o), 0, sizeof(float) * std::size_t(nSamples));
        finiteOrMuted(mBank->isFinite(), nSamples, "A non-finite input reached it; send 'reset'");
    }

    unit::BoundBuffer mModes; // the modes Buffer
    void* mMemory;
    modal::ModalBank* mBank;
    Signal* mSignals;
    int mInlets;
    int mOutlets;
};

void resetCommand(Unit* unit, sc_msg_iter*) { static_cast<MSSModal*>(unit)->reset(); }

} // namespace mss

PluginLoad(MSSModalUGens) {
    ft = inTable;
    registerUnit<mss::MSSModal>(ft, "MSSModal", true);
    DefineUnitCmd("MSSModal", "reset", &mss::resetCommand);
    DefineBufGen("mssModes", &mss::modesGen);
}
