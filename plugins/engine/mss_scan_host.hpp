// MSS engine: the host side of MSSScan and MSSShapeWriter, what their wrapper decides
// without the server: the UGen's input layout, its init-time codes read into a scanner
// Config (interpolation, excitation, the shape writer's table and format, each scanner's
// quantity, table and read), the model Buffer and the Buffers beside it checked
// (readModel: the model's counts, the trajectory's points), and ScanHost: one block of memory
// for the Scanner, its arrays, the scanner signal table and the scanner signals' ramps,
// and each block's Inputs from the UGen's signals.
//
// Plain C++17, no SuperCollider include, no allocation: the UGens and the tests drive it.
#pragma once

#include "mss_arena.hpp"
#include "mss_scan.hpp"

#include <cmath>
#include <cstddef>
#include <new>

namespace mss {
namespace scan {

// The inputs of MSSScan and MSSShapeWriter (mirror classes/MSSScan.sc; mss_ports.hpp
// reads the same layout: MSSScan.cpp checks). Per scanner from FirstScanner: quantity,
// table, read, signal.
enum Input { BufNum = 0, NumScanners, InterpIn, TrajBuf, ExciteType, ExciteBuf, ShapeBuf, ShapeFormat, ShapeQuantity,
             ShapeTable, UpdateRate, Trig, ExcitePos, ExciteWidth, ExciteAmp, Force, ForcePos, ForceWidth, Stiff,
             Damp, Mass, Centre, FirstScanner };
constexpr int kScannerInputs = 4; // per scanner: quantity, table, read, its signal
constexpr int kScannerSignal = 3;

// A whole-number code below count, or false.
inline bool code(float v, int count, int& out) {
    if (!(v >= 0.f) || v >= float(count) || v != std::floor(v))
        return false;
    out = int(v);
    return true;
}

// The init-time codes, input(i) being input i's value: into c (its scanners in specs,
// numScanners of them), the shape writer's table and format (shapeGiven: a shape Buffer
// is bound; without one and without scanners the UGen has nothing to do). False (err).
template <typename In>
bool readCodes(In&& input, int numScanners, bool shapeGiven, Config& c, ScannerSpec* specs, Format& format,
               Error& err) {
    int interp, excite, fmt = 0;
    if (!code(input(InterpIn), int(Interp::Count), interp))
        return err.fail("interp must be 0 (linear) or 1 (cubic)");
    if (!code(input(ExciteType), int(Excite::Count), excite))
        return err.fail("exciteType must be 0 (hammer) or 1 (pluck)");
    c.interp = Interp(interp);
    c.excite = Excite(excite);
    if (shapeGiven) {
        int q, t;
        if (!code(input(ShapeFormat), int(Format::Count), fmt) || !code(input(ShapeQuantity), int(Quantity::Count), q)
            || !code(input(ShapeTable), int(Table::Count), t))
            return err.fail("shapeFormat, shapeQuantity or shapeTable out of range");
        c.writerKind = tableKind(Quantity(q), Table(t));
        format = Format(fmt);
    } else if (numScanners == 0) {
        return err.fail("MSSShapeWriter needs a Buffer to write into");
    }
    for (int s = 0; s < numScanners; ++s) {
        int q, t, r;
        const int first = FirstScanner + kScannerInputs * s;
        if (!code(input(first), int(Quantity::Count), q) || !code(input(first + 1), int(Table::Count), t)
            || !code(input(first + 2), int(Read::Count), r))
            return err.fail("scanner %d: quantity, table or read out of range", s);
        specs[s] = { Quantity(q), Table(t), Read(r) };
    }
    c.numScanners = numScanners;
    c.scanners = specs;
    return true;
}

// The model Buffer and the Buffers beside it, as the UGen finds them at construction (the
// model's data under its shared lock).
struct ScanBuffers {
    float model;          // the model Buffer's number
    bool found;           // it exists
    const float* data;    // its data (null: not allocated)
    long samples;
    bool shapeIsModel;    // shapeBuf names the model Buffer itself
    float shape;          // shapeBuf's number
    bool trajectory;      // a trajectory Buffer is given
    float trajectoryBuf;  // its number
    int trajectoryFrames; // its frames (0: it does not exist or is not allocated)
};

// The model's counts and (with a trajectory) the points scanned into c, checked in this
// order: the model Buffer exists, is allocated and holds a model header, the shape Buffer
// is not the model's, the model is 1D, the trajectory has at least 2 frames. False: err
// says what.
inline bool readModel(const ScanBuffers& b, Config& c, Error& err) {
    if (!b.found)
        return err.fail("model buffer %g does not exist", double(b.model));
    if (!b.data)
        return err.fail("model buffer %g is not allocated", double(b.model));
    ModelHeader header;
    Error why;
    if (!readHeader(b.data, b.samples, header, why))
        return err.fail("buffer %g: %s", double(b.model), why.text());
    if (b.shapeIsModel)
        return err.fail("shapeBuf %g is the model Buffer itself (the shape would overwrite the model); give it a "
                        "Buffer of its own", double(b.shape));
    if (header.dim != 1)
        return err.fail("buffer %g holds a %dD model; scanning reads 1D models", double(b.model), header.dim);
    c.counts = header.counts;
    if (b.trajectory) {
        if (b.trajectoryFrames < 2)
            return err.fail("trajectory buffer %g does not exist or holds fewer than 2 frames", double(b.trajectoryBuf));
        c.massPoints = c.linkPoints = b.trajectoryFrames;
    }
    return true;
}

class ScanHost {
public:
    // The memory for config c (checked first: false, err) with blocks of bufferSize.
    bool plan(const Config& c, int bufferSize, Error& err) {
        if (!Scanner::check(c, err))
            return false;
        mNumScanners = c.numScanners;
        mBlock = std::size_t(bufferSize);
        mScanBytes = Scanner::bytesNeeded(c);
        mBytes = sizeof(Scanner) + sizeof(Signal) * std::size_t(mNumScanners + 1)
            + sizeof(float) * std::size_t(mNumScanners + 1) * (mBlock + 1) + 4 * Arena::kAlign + mScanBytes;
        return true;
    }
    std::size_t bytes() const { return mBytes; }

    // The Scanner in the memory taken (bytes() of it), laid out for c; load() next.
    bool create(void* memory, std::size_t bytes, const Config& c) {
        Arena arena = alignedArena(memory, bytes);
        void* space = arena.take<Scanner>(1);
        mSignals = arena.take<Signal>(std::size_t(mNumScanners + 1));
        mRamp = arena.take<float>(std::size_t(mNumScanners + 1) * (mBlock + 1));
        void* arrays = arena.take<char>(mScanBytes);
        if (!memory || !space || !arrays)
            return false;
        scan = new (space) Scanner();
        return scan->init(arrays, mScanBytes, c);
    }

    int numScanners() const { return mNumScanners; }
    // Scanner s's signal ramp (bufferSize floats) and the last values (one per scanner).
    float* rampOf(int s) const { return mRamp + std::size_t(s) * mBlock; }
    float* lastValues() const { return mRamp + std::size_t(mNumScanners) * mBlock; }
    Signal* signals() const { return mSignals; }

    // A block's Inputs from the UGen's signals (signal(k): input k, UpdateRate .. Centre)
    // and the scanners' (already in signals()).
    template <typename Sig> Inputs inputs(Sig&& signal) const {
        static Signal Inputs::*const kSignals[] = { &Inputs::updateRate, &Inputs::trig,      &Inputs::excitePos,
                                                    &Inputs::exciteWidth, &Inputs::exciteAmp, &Inputs::force,
                                                    &Inputs::forcePos,   &Inputs::forceWidth, &Inputs::stiff,
                                                    &Inputs::damp,       &Inputs::mass,       &Inputs::centre };
        static_assert(sizeof(kSignals) / sizeof(kSignals[0]) == Centre - UpdateRate + 1, "one per input");
        Inputs in;
        for (int k = UpdateRate; k <= Centre; ++k)
            in.*kSignals[k - UpdateRate] = signal(k);
        in.scan = mSignals;
        return in;
    }

    Scanner* scan = nullptr;

private:
    Signal* mSignals = nullptr;
    float* mRamp = nullptr; // numScanners ramps of bufferSize, then the last value of each scanner's signal
    int mNumScanners = 0;
    std::size_t mBlock = 1, mScanBytes = 0, mBytes = 0;
};

} // namespace scan
} // namespace mss
