// A model buffer written field by field following the layout in mss_model_format.hpp (its
// record field lists, which MSSModel.sc packs by too), for the engine and plugin tests.
#pragma once

#include "mss_readout.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace mss_test {

// A model buffer written field by field following the layout in mss_model_format.hpp.
struct Packer {
    int dim = 1;
    int inlets = 2, outlets = 2;
    float bounds[6] = { -1e6f, -1e6f, -1e6f, 1e6f, 1e6f, 1e6f };
    std::vector<std::vector<float>> masses, links, nlLinks, ins, outs, paramBindings;
    std::vector<float> params;
    // header 12..15: scheme, sub-steps, precision, divergence choice (0: the defaults)
    float scheme = 0.f, substeps = 0.f, precision = 0.f, onDiverge = 0.f;
    std::vector<float> readout; // the readout section's records (mss_readout.hpp); empty: none
    // record sections of the nonlinear parts (empty: none)
    std::vector<std::vector<float>> tables, xlinks, massExtras, options, interactors, interMasses;

    void mass(float M, std::vector<float> x, std::vector<float> v, std::vector<float> f, float dEnv, float dOff) {
        std::vector<float> r { M };
        for (auto* part : { &x, &v, &f }) {
            part->resize(static_cast<std::size_t>(dim), 0.f);
            r.insert(r.end(), part->begin(), part->end());
        }
        r.push_back(dEnv);
        r.push_back(dOff);
        masses.push_back(r);
    }

    std::vector<float> pack() const {
        namespace h = mss::format::rec::header;
        std::vector<float> b(h::size, 0.f);
        b[h::magic] = mss::format::kMagic;
        b[h::version] = float(mss::format::kVersion);
        b[h::dim] = float(dim);
        b[h::masses] = float(masses.size());
        b[h::links] = float(links.size());
        b[h::nlLinks] = float(nlLinks.size());
        b[h::inBindings] = float(ins.size());
        b[h::outBindings] = float(outs.size());
        b[h::params] = float(params.size());
        b[h::paramBindings] = float(paramBindings.size());
        b[h::inlets] = float(inlets);
        b[h::outlets] = float(outlets);
        b[h::scheme] = scheme;
        b[h::substeps] = substeps;
        b[h::precision] = precision;
        b[h::onDiverge] = onDiverge;
        b.insert(b.end(), bounds, bounds + mss::format::kBoundsSize);
        auto add = [&](const std::vector<std::vector<float>>& records, std::size_t size) {
            for (const auto& r : records) {
                EXPECT_EQ(r.size(), size) << "test bug: record of the wrong size";
                b.insert(b.end(), r.begin(), r.end());
            }
        };
        add(masses, static_cast<std::size_t>(mss::format::massSize(dim)));
        add(links, mss::format::kLinkSize);
        add(nlLinks, mss::format::kNLSize);
        add(ins, mss::format::kInSize);
        add(outs, mss::format::kOutSize);
        b.insert(b.end(), params.begin(), params.end());
        add(paramBindings, mss::format::kParamBindingSize);
        // every section: marker + kind, size, payload (record sections: record size, records)
        auto section = [&](int kind, const std::vector<std::vector<float>>& records, int size) {
            if (records.empty())
                return;
            b.insert(b.end(), { mss::format::kSectionMarker + float(kind), float(1 + records.size() * std::size_t(size)),
                                float(size) });
            add(records, static_cast<std::size_t>(size));
        };
        using namespace mss::format;
        section(STables, tables, kTableSize);
        section(SXLinks, xlinks, kXLinkSize);
        section(SMassExtras, massExtras, massExtras.empty() ? 0 : int(massExtras[0].size())); // 2 or 8
        section(SOptions, options, kOptionsSize);
        section(SInteractors, interactors, kInteractorSize);
        section(SInterMasses, interMasses, 1);
        if (!readout.empty()) {
            b.push_back(mss::format::kReadoutMarker);
            b.push_back(float(readout.size()));
            b.insert(b.end(), readout.begin(), readout.end());
        }
        return b;
    }

    // Offsets of each section in the packed buffer (for targeted corruption).
    int massOffset(int i) const { return mss::format::kHeaderSize + mss::format::kBoundsSize + i * mss::format::massSize(dim); }
    int linkOffset(int i) const { return massOffset(int(masses.size())) + i * mss::format::kLinkSize; }
    int nlOffset(int i) const { return linkOffset(int(links.size())) + i * mss::format::kNLSize; }
    int inOffset(int i) const { return nlOffset(int(nlLinks.size())) + i * mss::format::kInSize; }
    int outOffset(int i) const { return inOffset(int(ins.size())) + i * mss::format::kOutSize; }
    int paramOffset(int i) const { return outOffset(int(outs.size())) + i; }
    int paramBindingOffset(int i) const {
        return paramOffset(int(params.size())) + i * mss::format::kParamBindingSize;
    }
    // Where the readout section's marker is (its size follows, then its records),
    // when the model has no other section.
    int readoutMarkerOffset() const { return paramBindingOffset(int(paramBindings.size())); }
    int sectionsOffset() const { return paramBindingOffset(int(paramBindings.size())); }

    // An xlink record (mss_model_format.hpp's field list) with pmpd's defaults.
    static std::vector<float> xlink(mss::LawKind kind, float m1, float m2, float K, float D, float L0, float lPrev,
                                    int dim) {
        namespace x = mss::format::rec::xLink;
        std::vector<float> r(static_cast<std::size_t>(x::size), 0.f);
        r[x::law] = float(int(kind));
        r[x::m1] = m1;
        r[x::m2] = m2;
        r[x::m3] = -1;
        r[x::xK] = K;
        r[x::xD] = D;
        r[x::xPow] = 1;
        r[x::xL0] = L0;
        r[x::xLMin] = dim == 1 ? -1e6f : 0.f;
        r[x::xLMax] = 1e6f;
        r[x::lPrev] = lPrev;
        r[x::xP0] = r[x::xP1] = 1; // table scales K_L, D_L
        r[x::active] = 1;
        return r;
    }
};

// Readout records, written field by field following the layout in mss_readout.hpp.
struct ReadoutSection {
    static constexpr float kNone = -1.f; // no outlet, no test
    static constexpr float kNorm = 3.f;  // the norm axis
    std::vector<float> d;
    int slots = 0;
    void record(int type, std::vector<float> payload) {
        d.push_back(float(type));
        d.push_back(float(payload.size() + 2));
        d.insert(d.end(), payload.begin(), payload.end());
    }
    void selection(int kind, const std::vector<int>& idx) {
        std::vector<float> p { float(kind), float(idx.size()) };
        for (int i : idx)
            p.push_back(float(i));
        record(1, p);
    }
    void probe(int sel, mss::Quantity q, float axis, float outlet, bool slots = false, float gain = 1.f,
               std::vector<float> pt = { 0, 0, 0 }) {
        record(2, { float(sel), float(int(q)), axis, outlet, gain, pt[0], pt[1], pt[2], slots ? 1.f : 0.f });
    }
    void stat(int sel, mss::Quantity q, float axis, mss::StatKind st, float outlet, float test = kNone,
              bool slots = false) {
        record(3, { float(sel), float(int(q)), axis, outlet, 1.f, 0, 0, 0, float(int(st)), test, slots ? 1.f : 0.f });
    }
    // conds: quantity, axis, op, value, px, py, pz
    void test(int sel, bool mask, const std::vector<std::vector<float>>& conds) {
        std::vector<float> p { float(sel), mask ? 1.f : 0.f, float(conds.size()) };
        for (const auto& c : conds)
            p.insert(p.end(), c.begin(), c.end());
        record(4, p);
    }
};

} // namespace mss_test
