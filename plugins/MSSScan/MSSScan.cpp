// MSSScan, MSSShapeWriter: scanned synthesis (plugins/engine/mss_scan.hpp), a thin
// wrapper: the model Buffer is read and validated at construction (the input layout, the
// codes, the checks of the model and its Buffers and the memory from the engine's scan
// host, mss_scan_host.hpp), all memory comes
// from one RTAlloc block, and the engine runs the model at its update rate and its
// scanners at audio rate. MSSShapeWriter is the same unit with no scanner: it runs the
// model and writes its shape into a Buffer (its one output counts the updates).
//
// Inputs: plugins/common/mss_ports.hpp (scan(); mirrored in classes/MSSScan.sc).
//
// Real-time safety: one RTAlloc block (null-checked), freed in the destructor; no
// allocation in the calc function or the `reload` command. Nothing non-finite leaves the
// unit: non-finite inputs are ignored by the engine, and a model that diverges is muted
// and reported once (post and /mss_diverged); `reload` reads the model Buffer again.

#include "SC_PlugIn.hpp"
#include "mss_scan_host.hpp"

#include <new>

static InterfaceTable* ft;

#include "mss_unit_base.hpp"

namespace mss {
namespace scan {

constexpr std::int64_t kUpdateWrap = 1 << 24; // the shape writer's update count wraps here
constexpr int kMaxScanners = ports::kMaxScanners;
static_assert(FirstScanner == ports::kScanFixed && kScannerInputs == ports::kScannerInputs,
              "mss_ports.hpp reads the same layout");

class ScanUnit : public unit::UnitBase {
public:
    explicit ScanUnit(bool writer): UnitBase(writer ? "MSSShapeWriter" : "MSSScan") {
        mMemory = nullptr;
        mScan = nullptr;
        mWarnedTrajectory = false;
        mWarnedShapeBuf = false;
        mUpdates = counterStart() % kUpdateWrap; // 0 (tests: near a limit)
        if (!setUp()) {
            mScan = nullptr;
            failed();
            return;
        }
        mCalcFunc = make_calc_function<ScanUnit, &ScanUnit::next>();
        silence(1); // the init sample; the first block reads the first state
        if (!writeShape())
            diverged(1);
    }

    ~ScanUnit() {
        if (mMemory)
            RTFree(mWorld, mMemory);
    }

    // /u_cmd ... "reload": read the model Buffer again (after b_setn, or to recover).
    void reload() {
        if (!mScan) {
            Print("%s: reload ignored: no model is loaded (see the error above)\n", mName);
            return;
        }
        Error err;
        if (!load(err))
            Print("%s: reload failed: %s\n", mName, err.text());
        mDivergence.recovered();
    }

private:
    bool setUp() {
        if (!unit::checkDeclaration<FirstScanner>(this, mName, ports::scan))
            return false;
        int numScanners;
        if (!unit::integerInput(mName, "numScanners", in0(NumScanners), 0, kMaxScanners, numScanners))
            return false;
        mModelBuf.bind(this, in0(BufNum));
        mTrajBuf.bind(this, in0(TrajBuf));
        mExciteBuf.bind(this, in0(ExciteBuf));
        mShapeBuf.bind(this, in0(ShapeBuf));
        Config c;
        ScannerSpec specs[kMaxScanners]; // copied by Scanner::init
        Error err;
        if (!readCodes([this](int i) { return in0(i); }, numScanners, mShapeBuf.given(), c, specs, mShapeFormat, err))
            return MSS_UNIT_FAIL(mName, "%s", err.text());

        // the model's counts, from its Buffer (under its lock), and the Buffers beside it
        if (!mModelBuf.locked(this, [&](SndBuf* buf) {
                SndBuf* tb = mTrajBuf.given() ? mTrajBuf.find(this) : nullptr;
                const ScanBuffers b { mModelBuf.number(), buf != nullptr, buf ? buf->data : nullptr,
                                      buf ? long(buf->samples) : 0, buf && mShapeBuf.given() && mShapeBuf.find(this) == buf,
                                      mShapeBuf.number(), mTrajBuf.given(), mTrajBuf.number(),
                                      tb && tb->data ? int(tb->frames) : 0 };
                return readModel(b, c, err);
            }))
            return MSS_UNIT_FAIL(mName, "%s", err.text());
        // one block: the engine object, its arrays, the scanner signal table and ramps
        if (!mHost.plan(c, bufferSize(), err))
            return MSS_UNIT_FAIL(mName, "%s", err.text());
        mMemory = RTAlloc(mWorld, mHost.bytes());
        if (!mMemory)
            return MSS_UNIT_FAIL(mName, "not enough real-time memory for the model (%.1f KB needed); raise ServerOptions.memSize",
                        double(mHost.bytes()) / 1024.0);
        if (!mHost.create(mMemory, mHost.bytes(), c))
            return MSS_UNIT_FAIL(mName, "internal error: memory layout");
        mScan = mHost.scan;
        if (!load(err))
            return MSS_UNIT_FAIL(mName, "buffer %g: %s", double(in0(BufNum)), err.text());
        for (int s = 0; s < numScanners; ++s)
            mHost.lastValues()[s] = in0(FirstScanner + kScannerInputs * s + kScannerSignal);
        if (mShapeBuf.given())
            checkShapeBuffer();
        return true;
    }

    bool load(Error& err) {
        return mModelBuf.read(this, err, [&](const float* data, long samples) { return mScan->load(data, samples, err); });
    }

    void checkShapeBuffer() {
        SndBuf* b = shapeBuffer();
        if (!b)
            return;
        const int half = int(b->frames) / 2;
        if (mShapeFormat != Format::Plain && (half < 1 || (half & (half - 1)) != 0))
            Print("%s: shape buffer %g has %d frames; Osc and Shaper need twice a power of two\n", mName,
                  double(mShapeBuf.number()), int(b->frames));
    }

    // The shape Buffer, or null: said once that it does not exist or is not allocated.
    SndBuf* shapeBuffer() {
        SndBuf* b = mShapeBuf.find(this);
        if (b && b->data)
            return b;
        if (!mWarnedShapeBuf)
            Print("%s: shape buffer %g does not exist or is not allocated; nothing is written\n", mName,
                  double(mShapeBuf.number()));
        mWarnedShapeBuf = true;
        return nullptr;
    }

    // The shape into its Buffer; false (zeros written) if the table held NaN.
    bool writeShape() {
        if (!mShapeBuf.given())
            return true;
        SndBuf* b = shapeBuffer();
        if (!b)
            return true;
        LOCK_SNDBUF(b);
        return mScan->writeShape(mShapeFormat, b->data, int(b->frames), int(b->channels));
    }

    // A model that left the finite range: muted, told once, until reload.
    void diverged(int nSamples) {
        mDivergence.diverged(this, mName, 1.f, true, "Send 'reload', or lower stiffness / raise mass", nSamples);
    }

    void readTrajectory() {
        SndBuf* b = mTrajBuf.find(this);
        bool ok = false;
        if (b) {
            LOCK_SNDBUF_SHARED(b);
            ok = b->data && mScan->setTrajectory(b->data, int(b->frames), int(b->channels));
        }
        if (!ok && !mWarnedTrajectory) {
            Print("%s: trajectory buffer %g holds an index that is not an element of the model (or is gone); "
                  "those points keep their previous element\n",
                  mName, double(mTrajBuf.number()));
            mWarnedTrajectory = true;
        }
    }

    Signal signal(int input, int nSamples) const { return { in(input), isAudioRateIn(input) && nSamples > 1 ? 1 : 0 }; }

    void next(int nSamples) {
        unit::DenormalGuard flushDenormals;
        if (mutedBlock(nSamples))
            return;
        if (mTrajBuf.given())
            readTrajectory();
        // scanner frequencies and phases: control-rate values ramp across the block
        const int numScanners = mHost.numScanners();
        for (int sc = 0; sc < numScanners; ++sc) {
            const int idx = FirstScanner + kScannerInputs * sc + kScannerSignal;
            if (isControlRateIn(idx) && nSamples > 1 && std::isfinite(in0(idx)))
                mHost.signals()[sc] = unit::rampedSignal(mHost.rampOf(sc), mHost.lastValues()[sc], in0(idx), nSamples);
            else
                mHost.signals()[sc] = signal(idx, nSamples);
        }
        // inputs UpdateRate .. Centre, in the engine's order
        Inputs inputs = mHost.inputs([&](int k) { return signal(k, nSamples); });
        float* outs[kMaxScanners];
        outputPointers(outs, numScanners);
        int updates;
        {
            SndBuf* eb = mExciteBuf.given() ? mExciteBuf.find(this) : nullptr;
            if (eb) {
                LOCK_SNDBUF_SHARED(eb);
                inputs.exciteShape = eb->data;
                inputs.exciteFrames = eb->data ? int(eb->frames) : 0;
                inputs.exciteChannels = int(eb->channels);
                updates = mScan->process(inputs, outs, nSamples, sampleRate());
            } else {
                updates = mScan->process(inputs, outs, nSamples, sampleRate());
            }
        }
        // counted modulo 2^24, where every count is exact in the float output: past that a
        // float would stop showing single updates (after 4.7 hours at 1 kHz)
        mUpdates = (mUpdates + std::int64_t(updates)) % kUpdateWrap;
        // never let NaN or Inf reach a bus or the shape Buffer (which keeps its last finite
        // shape, or zeros): mute, tell once, wait for reload
        if (!mScan->isFinite() || !unit::outputsFinite(this, nSamples) || (updates > 0 && !writeShape())) {
            diverged(nSamples);
            return;
        }
        if (numScanners == 0) {
            float* o = out(0);
            for (int i = 0; i < nSamples; ++i)
                o[i] = float(mUpdates);
        }
    }

    ScanHost mHost; // the scanner and its signals (in mMemory)
    void* mMemory;
    Scanner* mScan; // mHost's, once made (null: the UGen could not start)
    unit::BoundBuffer mModelBuf, mTrajBuf, mExciteBuf, mShapeBuf; // the Buffer inputs (mss_unit_base.hpp)
    Format mShapeFormat;
    std::int64_t mUpdates; // updates made, modulo kUpdateWrap
    bool mWarnedTrajectory, mWarnedShapeBuf;
};

struct ScanUGen : ScanUnit {
    ScanUGen(): ScanUnit(false) {}
};
struct ShapeWriterUGen : ScanUnit {
    ShapeWriterUGen(): ScanUnit(true) {}
};

template <typename U> void reloadCommand(Unit* unit, sc_msg_iter*) { static_cast<U*>(unit)->reload(); }

} // namespace scan
} // namespace mss

PluginLoad(MSSScanUGens) {
    ft = inTable;
    mss::readCounterStart();
    registerUnit<mss::scan::ScanUGen>(ft, "MSSScan", true);
    registerUnit<mss::scan::ShapeWriterUGen>(ft, "MSSShapeWriter", true);
    DefineUnitCmd("MSSScan", "reload", &mss::scan::reloadCommand<mss::scan::ScanUGen>);
    DefineUnitCmd("MSSShapeWriter", "reload", &mss::scan::reloadCommand<mss::scan::ShapeWriterUGen>);
}
