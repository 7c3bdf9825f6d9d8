// Reduction by the scene (issue 18, item 3): for the paper's three scenes (a plucked string
// heard at one point, a struck membrane heard at two, a 3D lattice struck and heard at
// one), the modes MSSModes keeps with and without the scene's reduction (maxError), the
// predicted and the measured error of the reduction (the reduced modes' output against the
// full set's, rendered by mss::modal::ModalBank: the code MSSModal runs), and the cost
// (CPU ns per sample, blocks of 64) of the full network (mss::Network, pmpd's step in
// float, as MSS1D runs it at loops 1), the full modes and the reduced ones.
// Prints one JSON line per scene and maxError.
//   mss_scene_driver SECONDS   (the render and the energies' horizon)
#include "mss_modal.hpp"
#include "model_packer.hpp"
#include "bench_driver.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

namespace {

struct Scene {
    std::string name;
    mss_test::Packer p;
};

// 1D masses on a grid (nx x ny x nz mobile, a fixed layer around the borders given), links K,
// D to the neighbours along each axis.
mss_test::Packer grid(int nx, int ny, int nz, float K, float D, bool fixedAll) {
    mss_test::Packer p;
    p.dim = 1;
    const int gx = nx + 2, gy = ny > 1 ? ny + 2 : 1, gz = nz > 1 ? nz + 2 : 1;
    auto idx = [&](int i, int j, int k) { return (k * gy + j) * gx + i; };
    for (int k = 0; k < gz; ++k)
        for (int j = 0; j < gy; ++j)
            for (int i = 0; i < gx; ++i) {
                bool border = i == 0 || i == gx - 1 || (gy > 1 && (j == 0 || j == gy - 1)) || (gz > 1 && (k == 0 || k == gz - 1));
                if (!fixedAll && gz > 1) // the lattice: fixed at its x = 0 face only; the others free
                    border = i == 0;
                p.mass(border ? 0.f : 1.f, { 0.f }, {}, {}, 0.f, 0.f);
            }
    for (int k = 0; k < gz; ++k)
        for (int j = 0; j < gy; ++j)
            for (int i = 0; i < gx; ++i) {
                if (!fixedAll && gz > 1 && (i == gx - 1)) {
                } // (kept simple: links along every axis inside the grid)
                if (i + 1 < gx)
                    p.links.push_back({ float(idx(i, j, k)), float(idx(i + 1, j, k)), K, D, 0.f, 0.f });
                if (j + 1 < gy)
                    p.links.push_back({ float(idx(i, j, k)), float(idx(i, j + 1, k)), K, D, 0.f, 0.f });
                if (k + 1 < gz)
                    p.links.push_back({ float(idx(i, j, k)), float(idx(i, j, k + 1)), K, D, 0.f, 0.f });
            }
    return p;
}

std::vector<Scene> scenes() {
    std::vector<Scene> s;
    { // a string of 64 plucked at 0.2 (a triangle), heard at 0.7 (pos), force inlet at the pluck point
        mss_test::Packer p = grid(64, 1, 1, 0.2f, 0.0002f, true);
        const int n = 64, at = 13; // mobile mass at (i + 1) / 65
        for (int i = 1; i <= n; ++i)
            p.masses[std::size_t(i)][1] = 0.01f * float(i <= at ? double(i) / at : double(n + 1 - i) / (n + 1 - at));
        p.inlets = 1;
        p.outlets = 1;
        p.ins.push_back({ 1.f, 0.f, 0.f, float(at), 1.f });
        p.outs.push_back({ 0.f, 0.f, 0.f, 45.f, 1.f });
        s.push_back({ "string64 plucked at 0.2, heard at 0.7", p });
    }
    { // a 16 x 16 membrane (fixed border) struck at (4, 5), heard at (11, 9) and (7, 13)
        mss_test::Packer p = grid(16, 16, 1, 0.2f, 0.0004f, true);
        auto at = [](int i, int j) { return float(j * 18 + i); };
        p.inlets = 1;
        p.outlets = 2;
        p.ins.push_back({ 1.f, 0.f, 0.f, at(4, 5), 1.f });
        p.outs.push_back({ 0.f, 0.f, 0.f, at(11, 9), 1.f });
        p.outs.push_back({ 0.f, 0.f, 1.f, at(7, 13), 1.f });
        s.push_back({ "membrane 16x16 struck at one point, heard at two", p });
    }
    { // a 6 x 6 x 6 lattice (1D displacements), fixed at its border, struck near a corner, heard inside
        mss_test::Packer p = grid(6, 6, 6, 0.15f, 0.0003f, true);
        auto at = [](int i, int j, int k) { return float((k * 8 + j) * 8 + i); };
        p.inlets = 1;
        p.outlets = 1;
        p.ins.push_back({ 1.f, 0.f, 0.f, at(2, 2, 1), 1.f });
        p.outs.push_back({ 0.f, 0.f, 0.f, at(5, 4, 3), 1.f });
        s.push_back({ "lattice 6x6x6 struck near a corner, heard inside", p });
    }
    return s;
}

// Renders `samples` samples through process(inputs, outputs, len), 64 at a time, a unit
// force impulse on every inlet at the first sample; the time per sample in ns. With y,
// the outlets' samples (interleaved) are kept there.
template <typename Process>
double renderImpulse(int inlets, int outlets, int samples, Process process, std::vector<double>* y) {
    std::vector<float> force(bench::kBlock, 0.f);
    force[0] = 1.f;
    std::vector<std::vector<float>> out(std::size_t(outlets), std::vector<float>(bench::kBlock));
    std::vector<float*> outs;
    for (auto& o : out)
        outs.push_back(o.data());
    std::vector<mss::Signal> in(std::size_t(std::max(inlets, 1)), mss::Signal { force.data(), 1 });
    bool ok;
    return 1e9 / samples * bench::timeBlocks(samples, [&](int pos, int len) {
        process(in.data(), outs.data(), len);
        if (y)
            for (int s = 0; s < len; ++s)
                for (auto& o : out)
                    y->push_back(o[std::size_t(s)]);
        if (pos == 0)
            force[0] = 0.f;
        return true;
    }, ok);
}

// The outlets' samples (interleaved) of a modes buffer, from the initial state.
std::vector<double> render(const std::vector<float>& modes, int samples, double& nsPerSample) {
    using namespace mss::modal;
    ModesHeader h;
    mss::Error err;
    if (!readModesHeader(modes.data(), long(modes.size()), h, err)) {
        std::fprintf(stderr, "%s\n", err.text());
        std::exit(1);
    }
    std::vector<char> mem(ModalBank::bytesNeeded(h));
    ModalBank bank;
    bank.init(mem.data(), mem.size(), modes.data(), h);
    std::vector<double> y;
    nsPerSample = renderImpulse(
        h.inlets, h.outlets, samples,
        [&](const mss::Signal* in, float* const* outs, int len) { bank.process(in, outs, len); }, &y);
    return y;
}

// The full network's cost: MSS1D's step (pmpd, float, loops 1) on the same model.
double networkNs(const std::vector<float>& model, int samples) {
    mss::ModelHeader h;
    mss::Error err;
    if (!mss::readHeader(model.data(), long(model.size()), h, err)) {
        std::fprintf(stderr, "%s\n", err.text());
        std::exit(1);
    }
    std::vector<char> memory(mss::Network<1, float>::bytesNeeded(h.counts));
    mss::Network<1, float> net;
    net.init(memory.data(), memory.size(), h.counts);
    if (!mss::loadModel(model.data(), long(model.size()), h.inlets, h.outlets, net, err)) {
        std::fprintf(stderr, "%s\n", err.text());
        std::exit(1);
    }
    return renderImpulse(
        h.inlets, h.outlets, samples,
        [&](const mss::Signal* in, float* const* outs, int len) {
            net.process(in, nullptr, 0, outs, h.outlets, len, 1);
        },
        nullptr);
}

} // namespace

int main(int argc, char** argv) {
    const double seconds = argc > 1 ? std::atof(argv[1]) : 2.0;
    const int samples = int(seconds * 48000);
    bench::flushDenormals();
    for (Scene& sc : scenes()) {
        const std::vector<float> model = sc.p.pack();
        mss::modal::Options full;
        full.seconds = seconds;
        mss::modal::Summary sf;
        std::vector<float> fm;
        mss::Error err;
        if (!mss::modal::computeModes(model.data(), long(model.size()), full, fm, sf, err)) {
            std::fprintf(stderr, "%s: %s\n", sc.name.c_str(), err.text());
            return 1;
        }
        double nsFull, nsNet = 1e300;
        for (int r = 0; r < 3; ++r)
            nsNet = std::min(nsNet, networkNs(model, samples));
        std::vector<double> yf = render(fm, samples, nsFull);
        for (double maxError : { 1e-3, 1e-2, 3e-2, 1e-1 }) {
            mss::modal::Options opt = full;
            opt.maxError = maxError;
            mss::modal::Summary sr;
            std::vector<float> rm;
            mss::modal::computeModes(model.data(), long(model.size()), opt, rm, sr, err);
            double nsRed = 1e300, nsF = nsFull, t;
            std::vector<double> yr;
            for (int r = 0; r < 3; ++r) {
                yr = render(rm, samples, t);
                nsRed = std::min(nsRed, t);
                render(fm, samples, t);
                nsF = std::min(nsF, t);
            }
            double e = 0, ref = 0;
            for (std::size_t i = 0; i < yf.size(); ++i) {
                e += (yr[i] - yf[i]) * (yr[i] - yf[i]);
                ref += yf[i] * yf[i];
            }
            std::printf("{\"scene\": \"%s\", \"mobile\": %d, \"links\": %d, \"maxError\": %g, \"modesTotal\": %d, "
                        "\"modesFull\": %d, \"modesKept\": %d, \"predictedError\": %.4g, \"measuredError\": %.4g, "
                        "\"nsNetwork\": %.1f, \"nsModalFull\": %.1f, \"nsModalReduced\": %.1f}\n",
                        sc.name.c_str(), sf.total, int(sc.p.links.size()), maxError, sf.total, sf.kept, sr.kept,
                        sr.predictedError, std::sqrt(e / ref), nsNet, nsF, nsRed);
            std::fflush(stdout);
        }
    }
    return 0;
}
