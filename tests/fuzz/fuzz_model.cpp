// Fuzz harness: the model Buffer parser and validator (mss_model_format.hpp loadModel),
// as MSS1D/2D/3D call it at construction and on `reload`, then a block of the loaded
// model. Input: 4 bytes of host facts (dim, spare capacity, inlets, outlets), then the
// buffer's floats as raw little-endian bit patterns (seeds: corpus/model/, valid models).
// Promises checked: a refused buffer leaves the network empty; an accepted one holds
// exactly the counts its header declares (xlinks, tables, interactors too); stepping a
// loaded model, its force tables bound to a small table, with its readout section
// (mss_readout.hpp) when that is accepted, is memory-safe, in the state type the header
// chooses (float, or double: Network<Dim, double> and Readout<Dim, double>); the state
// Buffer's slots are finite; a diverged model clamped ("clamp") is finite again.
#include "fuzz_input.hpp"
#include "mss_readout.hpp"

namespace {

template <int Dim, typename Real>
void run(const std::vector<float>& buffer, const mss::ModelHeader& header, int spare, int numInlets, int numOutlets);

template <int Dim> void fuzzModel(mss_fuzz::Input& in) {
    const int spare = in.below(4);
    const int numInlets = in.below(5);
    const int numOutlets = in.below(5);
    std::vector<float> buffer;
    while (!in.empty())
        buffer.push_back(in.raw());

    // The UGen sizes its network from the header (plus spare capacity), as MSS.cpp does,
    // with the state type the header asks for (header field 14: 64 is double).
    mss::ModelHeader header;
    mss::Error err;
    if (!mss::readHeader(buffer.data(), long(buffer.size()), header, err))
        return;
    if (header.doublePrecision)
        run<Dim, double>(buffer, header, spare, numInlets, numOutlets);
    else
        run<Dim, float>(buffer, header, spare, numInlets, numOutlets);
}

template <int Dim, typename Real>
void run(const std::vector<float>& buffer, const mss::ModelHeader& header, int spare, int numInlets, int numOutlets) {
    mss::Error err;
    mss::Capacity cap = header.counts;
    // keep the fuzzer's memory bounded: real headers may ask for 2^24 of everything
    long elements = long(cap.masses) + cap.links + cap.nlLinks + cap.inBindings + cap.outBindings + cap.params
        + cap.paramBindings + cap.xLinks + cap.tables + cap.interactors + cap.interMasses;
    if (elements > 1 << 16)
        return;
    cap.masses += spare;
    cap.links += spare;
    cap.params += spare;
    cap.xLinks += spare;
    cap.tables += spare;
    mss_fuzz::Block memory(mss::Network<Dim, Real>::bytesNeeded(cap));
    mss::Network<Dim, Real> net;
    MSS_FUZZ_CHECK(net.init(memory.data(), memory.bytes.size(), cap));
    mss::Error loadErr;
    bool ok = mss::loadModel(buffer.data(), long(buffer.size()), numInlets, numOutlets, net, loadErr);
    if (!ok) {
        MSS_FUZZ_CHECK(net.numMasses() == 0 && net.numLinks() == 0 && net.numNLLinks() == 0);
        MSS_FUZZ_CHECK(loadErr.text()[0] != '\0');
        return;
    }
    MSS_FUZZ_CHECK(header.dim == Dim);
    MSS_FUZZ_CHECK(net.numMasses() == header.counts.masses && net.numLinks() == header.counts.links
                   && net.numNLLinks() == header.counts.nlLinks && net.numInBindings() == header.counts.inBindings
                   && net.numOutBindings() == header.counts.outBindings
                   && net.numParamBindings() == header.counts.paramBindings
                   && net.numXLinks() == header.counts.xLinks && net.numTables() == header.counts.tables
                   && net.numInteractors() == header.counts.interactors);
    // the UGen binds every table to its Buffer (or to nothing: the identity)
    static const float kTable[] = { 0.f, 0.25f, -0.5f, 1.f, 0.75f, 0.1f };
    for (int t = 0; t < net.numTables(); ++t)
        if (t % 2 == 0)
            net.bindTable(t, kTable, 6 / (1 + t % 3), 1 + t % 3);

    // One block, with moving inputs and parameters (the UGen's signal table).
    constexpr int kBlock = 16;
    std::vector<float> signal(kBlock);
    for (int s = 0; s < kBlock; ++s)
        signal[s] = float(s % 5) * 0.25f - 0.5f;
    std::vector<mss::Signal> inputs(std::size_t(numInlets) + header.counts.params + 1, mss::Signal { signal.data(), 1 });
    std::vector<std::vector<float>> outs(std::size_t(numOutlets), std::vector<float>(kBlock, 0.f));
    std::vector<float*> outPtrs;
    for (auto& o : outs)
        outPtrs.push_back(o.data());
    // The readout as the UGen builds it: measured, given memory, loaded; then the block
    // through the readout driver and the slots written.
    mss::readout::Counts counts;
    mss::Readout<Dim, Real> ro;
    mss_fuzz::Block roMemory(1);
    const float* section = buffer.data() + header.readoutOffset;
    if (mss::Readout<Dim, Real>::measure(section, header.readoutSize, header.counts, numOutlets, counts, err, {})) {
        roMemory = mss_fuzz::Block(mss::Readout<Dim, Real>::bytesNeeded(counts, cap.masses));
        MSS_FUZZ_CHECK(ro.init(roMemory.data(), roMemory.bytes.size(), counts, cap.masses));
        mss::readout::Counts checked;
        if (ro.check(section, header.readoutSize, header.counts, numOutlets, checked, err)) {
            // the count alone (no notes) and the check agree on what the memory holds
            MSS_FUZZ_CHECK(checked.selections == counts.selections && checked.indices == counts.indices
                           && checked.probes == counts.probes && checked.stats == counts.stats
                           && checked.tests == counts.tests && checked.conds == counts.conds);
            MSS_FUZZ_CHECK(ro.load(section, header.readoutSize, checked, net));
        }
    }
    ro.process(net, inputs.data(), inputs.data() + numInlets, header.counts.params, outPtrs.data(), numOutlets, kBlock,
               1 + spare);
    std::vector<float> slots(std::size_t(ro.numSlots()) + 1);
    ro.writeSlots(net, slots.data(), ro.numSlots());
    for (int k = 0; k < ro.numSlots(); ++k)
        MSS_FUZZ_CHECK(std::isfinite(slots[std::size_t(k)])); // a state Buffer never holds NaN or Inf
    // A divergence handled as the UGen's "clamp" does: the state is finite again, and runs on.
    if (!net.isFinite() && header.onDiverge == mss::format::OnDiverge::Clamp) {
        net.sanitize();
        MSS_FUZZ_CHECK(net.isFinite());
        ro.process(net, inputs.data(), inputs.data() + numInlets, header.counts.params, outPtrs.data(), numOutlets,
                   kBlock, 1 + spare);
    }
}

} // namespace

MSS_FUZZ_BY_DIM(fuzzModel)
