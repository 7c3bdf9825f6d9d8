// Loading a model costs time linear in its size (issue 19, item 6): the UGen loads on the
// audio thread, at construction and at every reload (and every reset after a divergence),
// so a load quadratic in a section's size stops the server for seconds. Measured here as
// the CPU time of the load alone (this thread's), the median of several runs, for a size
// and 4 times that size: the larger may cost at most about 5 times the time. Sizes are
// large enough that the quadratic versions (before the fix: the readout's checks walking
// every earlier record per probe; bindings inserted one by one in sorted order) would cost
// 16 times as much, far above the noise.
#include "model_packer.hpp"
#include "mss_readout.hpp"
#include "test_helpers.hpp"

#include <algorithm>
#include <ctime>
#include <functional>
#include <vector>

namespace {

double threadCpuSeconds() {
    timespec t {};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// Median CPU seconds of `repeats` calls of load, over 5 runs.
double medianSeconds(const std::function<void()>& load, int repeats) {
    std::vector<double> runs;
    for (int r = 0; r < 5; ++r) {
        const double t0 = threadCpuSeconds();
        for (int k = 0; k < repeats; ++k)
            load();
        runs.push_back(threadCpuSeconds() - t0);
    }
    std::sort(runs.begin(), runs.end());
    return runs[runs.size() / 2];
}

// The limit on that ratio: linear work gives 4 (n log n about 4.5), quadratic 16; 8 lies
// between them, so that a loaded machine (caches shared with other jobs: x5.3 seen under
// the sanitizers at load 6.5) does not fail a linear load and a quadratic one still fails.
constexpr double kLinear = 8.0;

// The time of makeLoad(4 n) over the time of makeLoad(n), each repeated as often as the
// small one needs to take 50 ms (once, if it takes longer), so that both are far above
// the clock's and the machine's noise. The count is found by doubling: a coarse clock
// (Windows' thread clock ticks every 15.6 ms) reads 0 for one short load.
double growthFor4x(const std::function<std::function<void()>(int)>& makeLoad, int n) {
    const std::function<void()> small = makeLoad(n), large = makeLoad(4 * n);
    int repeats = 1;
    for (;;) {
        const double t0 = threadCpuSeconds();
        for (int k = 0; k < repeats; ++k)
            small();
        if (threadCpuSeconds() - t0 >= 0.05 || repeats >= (1 << 20))
            break;
        repeats *= 2;
    }
    const double ts = medianSeconds(small, repeats), tl = medianSeconds(large, repeats);
    std::printf("n %d: %.3g s, 4n: %.3g s (%d repeats each): x%.2f\n", n, ts, tl, repeats, tl / ts);
    return tl / ts;
}

// A readout section of n selections (one mass each) and n probes, every probe on the last
// selection: before the fix each probe's check walked every record before it.
std::vector<float> readoutSection(int n) {
    std::vector<float> d;
    for (int s = 0; s < n; ++s)
        d.insert(d.end(), { float(mss::readout::kSelection), 5.f, 0.f, 1.f, 0.f });
    for (int p = 0; p < n; ++p)
        d.insert(d.end(), { float(mss::readout::kProbe), float(mss::readout::kProbeSize), float(n - 1),
                            float(mss::Quantity::Pos), 0.f, -1.f, 1.f, 0.f, 0.f, 0.f, 1.f });
    return d;
}

// A model of one mass and n input and n output bindings, the later half of each before
// the earlier half in pmpd's order (forces before positions, speeds before positions):
// inserted one by one in order, each of the later half moved every binding of the first.
mss_test::Packer bindingModel(int n) {
    mss_test::Packer p;
    p.dim = 1;
    p.inlets = 2;
    p.outlets = 2;
    p.mass(1.f, { 0.f }, {}, {}, 0.f, 0.f);
    for (int i = 0; i < n; ++i) {
        const bool later = i >= n / 2;
        p.ins.push_back({ later ? 0.f : 1.f, 0.f, float(i % 2), 0.f, 1.f + float(i) });
        p.outs.push_back({ later ? 0.f : 1.f, 0.f, float(i % 2), 0.f, 1.f + float(i) });
    }
    return p;
}

} // namespace

TEST(LoadScaling, ReadoutChecksAndLoadsInLinearTime) {
    auto makeLoad = [](int n) -> std::function<void()> {
        auto section = std::make_shared<std::vector<float>>(readoutSection(n));
        auto model = std::make_shared<mss_test::Model<1>>(1, 1, 1, mss_test::makeCapacity(1, 1, 1));
        mss::Capacity elements = mss_test::makeCapacity(1, 1, 1);
        mss::Error err;
        mss::readout::Counts counts;
        EXPECT_TRUE(mss::Readout<1>::measure(section->data(), int(section->size()), elements, 1, counts, err, {}));
        auto memory = std::make_shared<std::vector<char>>(mss::Readout<1>::bytesNeeded(counts, 1));
        auto ro = std::make_shared<mss::Readout<1>>();
        EXPECT_TRUE(ro->init(memory->data(), memory->size(), counts, 1));
        // what the UGen does at a reload: check, then load (the lambda keeps the memory alive)
        return [section, model, memory, ro, elements, n] {
            mss::Error e;
            mss::readout::Counts c;
            const bool ok = ro->check(section->data(), int(section->size()), elements, 1, c, e)
                && ro->load(section->data(), int(section->size()), c, model->net);
            EXPECT_TRUE(ok) << e.text();
            EXPECT_EQ(ro->numSlots(), n);
        };
    };
    EXPECT_LE(growthFor4x(makeLoad, 20000), kLinear) << "4 times the readout costs more than 8 times the time";
}

TEST(LoadScaling, BindingsLoadInLinearTimeInPmpdsOrder) {
    auto makeLoad = [](int n) -> std::function<void()> {
        auto buffer = std::make_shared<std::vector<float>>(bindingModel(n).pack());
        auto model = std::make_shared<mss_test::Model<1>>(2, 2, 1, mss_test::makeCapacity(1, 1, n));
        return [=] {
            mss::Error err;
            EXPECT_TRUE(mss::loadModel(buffer->data(), long(buffer->size()), 2, 2, model->net, err)) << err.text();
        };
    };
    EXPECT_LE(growthFor4x(makeLoad, 32000), kLinear) << "4 times the bindings cost more than 8 times the time";

    // the order is pmpd's: kind, then axis, then creation order (a stable sort of the records)
    const int n = 100;
    const std::vector<float> buffer = bindingModel(n).pack();
    mss_test::Model<1> m(2, 2, 1, mss_test::makeCapacity(1, 1, n));
    mss::Error err;
    ASSERT_TRUE(mss::loadModel(buffer.data(), long(buffer.size()), 2, 2, m.net, err)) << err.text();
    const mss_test::Packer p = bindingModel(n);
    std::vector<int> order(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
        order[std::size_t(i)] = i;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        return p.ins[std::size_t(a)][0] * 4 + p.ins[std::size_t(a)][1] < p.ins[std::size_t(b)][0] * 4 + p.ins[std::size_t(b)][1];
    });
    ASSERT_EQ(m.net.numInBindings(), n);
    ASSERT_EQ(m.net.numOutBindings(), n);
    for (int k = 0; k < n; ++k) {
        const float gain = p.ins[std::size_t(order[std::size_t(k)])][4];
        EXPECT_EQ(m.net.inBinding(k).gain, gain) << "input binding " << k;
        EXPECT_EQ(m.net.outBinding(k).gain, gain) << "output binding " << k;
    }
}
