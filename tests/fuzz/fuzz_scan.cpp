// Fuzz harness: MSSScan and MSSShapeWriter (mss_scan.hpp), driven as MSSScan.cpp drives
// them: the init-time choices (scanners, interpolation, excitation, shape writer and its
// format, a trajectory Buffer), the model Buffer (checked, sized, loaded), then a sequence
// of what arrives between blocks:
//   op 0  a block: 1..64 samples, every signal input (update rate, trigger, excitation,
//         force, factors, each scanner's frequency or phase) a value (any bits sometimes)
//   op 1  the trajectory Buffer replaced (any frames, channels, contents: read every block)
//   op 2  the excitation-shape Buffer replaced (or gone)
//   op 3  the shape Buffer replaced: the writer writes into it (exactly its size: ASan
//         sees any write beyond)
//   op 4  `reload` from a new model Buffer (any contents, any counts)
// Input: 8 bytes of init choices, then the model (2 bytes: its length in floats, then raw
// floats), then ops. Promises checked: a refused configuration or model says why; a
// loaded model has at least 2 masses and exactly the counts the UGen was built for (a
// reload of another size is refused: the trajectory and tables were sized for it); while
// no model is loaded (a reload failed) the scanners are silent and the model holds still;
// after a divergence the host mutes (no more blocks until a reload), as the unit does;
// every value written into the shape Buffer is finite (zeros, and the unit mutes, when
// the table held NaN), with extreme finite inputs (1e19 to 3e38: fuzz_input.hpp's value)
// and with the update's sample counter started near INT32_MAX (first byte's high bit).
#include "fuzz_input.hpp"
#include "mss_scan.hpp"

namespace {

using namespace mss;
using namespace mss::scan;

constexpr int kMaxBlock = 64;
constexpr int kNumSignals = 12; // Inputs::updateRate .. centre

std::vector<float> floatsOf(mss_fuzz::Input& in) {
    int n = in.byte() | (in.byte() << 8);
    std::vector<float> v;
    while (n-- > 0 && !in.empty())
        v.push_back(in.raw());
    return v;
}

// A Buffer's contents: frames x channels, values mostly plausible.
std::vector<float> bufferOf(mss_fuzz::Input& in, int& frames, int& channels) {
    frames = in.below(48);
    channels = 1 + in.below(3);
    std::vector<float> v(std::size_t(frames) * channels + 1); // one more: a Buffer of 0 frames has no data
    for (std::size_t k = 0; k + 1 < v.size(); ++k)
        v[k] = in.value();
    return v;
}

void fuzzScan(mss_fuzz::Input& in) {
    const int numScanners = in.below(5); // 0: MSSShapeWriter
    Config c;
    c.interp = Interp(in.below(int(Interp::Count)));
    c.excite = Excite(in.below(int(Excite::Count)));
    const int writer = in.below(kNumTableKinds + 1) - 1; // -1: no shape Buffer
    const Format format = Format(in.below(int(Format::Count)));
    const int trajFrames = in.below(40); // < 2: no trajectory Buffer
    ScannerSpec specs[4];
    for (int s = 0; s < numScanners; ++s)
        specs[s] = { Quantity(in.below(int(Quantity::Count))), scan::Table(in.below(int(scan::Table::Count))),
                     Read(in.below(int(Read::Count))) };
    if (numScanners == 0 && writer < 0)
        return; // MSSShapeWriter refuses to run without a Buffer to write into
    c.numScanners = numScanners;
    c.scanners = specs;
    c.writerKind = writer;

    std::vector<float> model = floatsOf(in);
    ModelHeader header;
    Error err;
    if (!readHeader(model.data(), long(model.size()), header, err) || header.dim != 1)
        return;
    c.counts = header.counts;
    long elements = long(c.counts.masses) + c.counts.links + c.counts.nlLinks + c.counts.inBindings
        + c.counts.outBindings + c.counts.params + c.counts.paramBindings;
    if (elements > 1 << 16)
        return; // keep the fuzzer's memory bounded (the unit asks RTAlloc, which refuses)
    if (trajFrames >= 2)
        c.massPoints = c.linkPoints = trajFrames;
    if (!Scanner::check(c, err)) {
        MSS_FUZZ_CHECK(err.text()[0] != '\0');
        return;
    }
    mss_fuzz::Block memory(Scanner::bytesNeeded(c));
    Scanner scan;
    MSS_FUZZ_CHECK(scan.init(memory.data(), memory.bytes.size(), c));
    if (!scan.load(model.data(), long(model.size()), err)) {
        MSS_FUZZ_CHECK(err.text()[0] != '\0' && !scan.loaded());
        return;
    }
    auto checkLoaded = [&] {
        MSS_FUZZ_CHECK(scan.loaded() && scan.network().numMasses() >= 2);
        MSS_FUZZ_CHECK(scan.network().numMasses() == c.counts.masses && scan.network().numLinks() == c.counts.links);
    };
    checkLoaded();

    std::vector<float> traj, excite, shape;
    int trajF = 0, trajC = 1, exF = 0, exC = 1, shapeF = 0, shapeC = 1;
    bool haveExcite = false, haveShape = false, muted = false;
    // The shape into its Buffer, as the unit writes it: every value finite; a table that
    // held NaN writes zeros and the unit mutes.
    auto writeShape = [&] {
        const bool ok = scan.writeShape(format, shapeF > 0 ? shape.data() : nullptr, shapeF, shapeC);
        const int written = format == Format::Plain ? shapeF : 2 * (shapeF / 2); // the rest keeps what it held
        for (int j = 0; j < written; ++j) {
            const float v = shape[std::size_t(j) * shapeC];
            MSS_FUZZ_CHECK(std::isfinite(v));
            MSS_FUZZ_CHECK(ok || v == 0.f);
        }
        return ok;
    };
    float values[kNumSignals + 4];
    float outBuf[4][kMaxBlock];
    float* outs[4] = { outBuf[0], outBuf[1], outBuf[2], outBuf[3] };
    Signal scanSignals[4];
    while (!in.empty()) {
        switch (in.below(5)) {
        case 0: {
            if (muted)
                break;
            const int n = 1 + in.below(kMaxBlock);
            for (float& v : values)
                v = in.value();
            Inputs inputs;
            Signal* fields[kNumSignals] = { &inputs.updateRate, &inputs.trig,      &inputs.excitePos, &inputs.exciteWidth,
                                            &inputs.exciteAmp,  &inputs.force,     &inputs.forcePos,  &inputs.forceWidth,
                                            &inputs.stiff,      &inputs.damp,      &inputs.mass,      &inputs.centre };
            for (int k = 0; k < kNumSignals; ++k)
                *fields[k] = { &values[k], 0 };
            for (int s = 0; s < numScanners; ++s)
                scanSignals[s] = { &values[kNumSignals + s], 0 };
            inputs.scan = scanSignals;
            if (haveExcite) {
                inputs.exciteShape = exF > 0 ? excite.data() : nullptr;
                inputs.exciteFrames = exF;
                inputs.exciteChannels = exC;
            }
            if (trajFrames >= 2 && !traj.empty())
                scan.setTrajectory(traj.data(), trajF, trajC);
            const int updates = scan.process(inputs, outs, n, 48000.0);
            if (!scan.loaded()) {
                MSS_FUZZ_CHECK(updates == 0);
                for (int s = 0; s < numScanners; ++s)
                    for (int i = 0; i < n; ++i)
                        MSS_FUZZ_CHECK(outBuf[s][i] == 0.f);
            }
            if (!scan.isFinite()) {
                muted = true; // the unit mutes and waits for a reload
                break;
            }
            if (updates > 0 && haveShape)
                muted = !writeShape();
            break;
        }
        case 1: traj = bufferOf(in, trajF, trajC); break;
        case 2:
            excite = bufferOf(in, exF, exC);
            haveExcite = in.below(4) != 0;
            break;
        case 3:
            shape = bufferOf(in, shapeF, shapeC);
            haveShape = writer >= 0;
            if (haveShape && !muted)
                muted = !writeShape();
            break;
        default: {
            model = floatsOf(in);
            Error reloadErr;
            if (scan.load(model.data(), long(model.size()), reloadErr)) {
                checkLoaded();
                muted = false;
            } else {
                MSS_FUZZ_CHECK(reloadErr.text()[0] != '\0' && !scan.loaded());
                muted = false; // the unit runs on: silence until a reload succeeds
            }
            break;
        }
        }
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
    // long-running counters: the first byte's high bit starts them near INT32_MAX
    // (mss_counters.hpp), as after 12 hours of force input with updateRate 0
    mss::counterStart() = size > 0 && (data[0] & 0x80) ? std::int64_t(INT32_MAX) - 1000 : 0;
    mss_fuzz::Input in(data, size);
    fuzzScan(in);
    return 0;
}
