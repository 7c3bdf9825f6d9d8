// Fuzz harness: the unit commands of MSS1D/2D/3D (mss_commands.hpp runCommand, pmpd's
// message set), interleaved with blocks of processing, as /u_cmd messages arrive
// between blocks, on a float or double state. Input: dim, capacity, inlets, outlets,
// loops (high bit: double state), then a sequence of
//   command byte (< kNumCommands and not 255: that command; else: one block), argument count,
//   arguments (mss_fuzz::Input::value: mostly plausible numbers, sometimes any bits).
// Every command of kCommands: pmpd's set, xlinks and link life, interactors, and the
// queries (answering into a Reply, as the UGen's node reply). Command byte 254: a flood,
// one command (byte: which, then its arguments) repeated 1 to 1,024 times (byte x 4)
// before the next block, as one packet of many /u_cmd brings them. Answers and posts go
// through the UGen's per-period MessageBudget (mss_message_budget.hpp).
// Promises checked: counts never exceed the capacity; a refused command changes no
// count and says why; a query's answer fits its Reply; processing is memory-safe
// whatever the commands built; however many commands come between two blocks, at most
// the budget of replies and posts goes out per control period, and every reply of an
// answer is sent or counted as dropped (none lost silently); the structure protocol's
// done and refused replies (state replies) are never dropped: a command runs only when the
// budget's FIFO has room for mss::maxStateReplies of its op (no command sends more), and
// every state reply of a command that ran is sent, in order, or still queued; a command
// that did not run changes nothing and is counted as not applied.
#include "fuzz_input.hpp"
#include "mss_commands.hpp"
#include "mss_message_budget.hpp"

#include <vector>

namespace {

constexpr int kMaxArgs = 16; // arguments per command here (the UGen keeps up to mss_host.hpp's kMaxCommandArgs, 32)
constexpr int kBlock = 8;
constexpr int kFlood = 254; // (255 is the seeds' block byte: make_corpus.py)
constexpr int kBlockByte = 255; // (the table has more than 255 rows: 255 is a block, not a row)

struct Counts {
    int m, l, nl, in, out, pb, x, tables, inter;
    bool operator==(const Counts& o) const {
        return m == o.m && l == o.l && nl == o.nl && in == o.in && out == o.out && pb == o.pb && x == o.x
            && tables == o.tables && inter == o.inter;
    }
};

template <int Dim, typename Real> Counts countsOf(const mss::Network<Dim, Real>& n) {
    return { n.numMasses(), n.numLinks(), n.numNLLinks(), n.numInBindings(), n.numOutBindings(),
             n.numParamBindings(), n.numXLinks(), n.numTables(), n.numInteractors() };
}

template <int Dim, typename Real> void run(mss_fuzz::Input& in, const mss::Capacity& cap,
                                           const mss::CommandContext& ctx, int loops);

template <int Dim> void fuzzCommands(mss_fuzz::Input& in) {
    mss::Capacity cap;
    cap.masses = in.below(33);
    cap.links = in.below(33);
    cap.nlLinks = in.below(9);
    cap.inBindings = in.below(9);
    cap.outBindings = in.below(9);
    // the element kinds added later take the capacities of their older relatives (so the
    // corpus keeps its meaning): xlinks as links, tables and interactors as NLlinks
    cap.xLinks = cap.links;
    cap.tables = cap.nlLinks;
    cap.interactors = cap.nlLinks;
    cap.interMasses = cap.masses;
    const mss::CommandContext ctx { in.below(4), in.below(4) };
    // loops 1..3; the byte's high bit: double state (the model header's precision 64)
    const uint8_t b = in.byte();
    const int loops = 1 + (b & 0x7f) % 3;
    if (b & 0x80)
        run<Dim, double>(in, cap, ctx, loops);
    else
        run<Dim, float>(in, cap, ctx, loops);
}

template <int Dim, typename Real>
void run(mss_fuzz::Input& in, const mss::Capacity& cap, const mss::CommandContext& ctx, int loops) {
    mss_fuzz::Block memory(mss::Network<Dim, Real>::bytesNeeded(cap));
    mss::Network<Dim, Real> net;
    MSS_FUZZ_CHECK(net.init(memory.data(), memory.bytes.size(), cap));

    float signal[kBlock];
    std::vector<mss::Signal> inputs(std::size_t(ctx.numInlets) + 1, mss::Signal { signal, 1 });
    float outBuf[4][kBlock];
    float* outs[4] = { outBuf[0], outBuf[1], outBuf[2], outBuf[3] };
    // queries answer here, as the UGen's node reply (mss_queries.hpp)
    // (as large as the UGen's: the largest answer of the capacity, mss::answerFloats)
    const int replyFloats = int(mss::answerFloats<Dim>(cap));
    std::vector<float> replyStore(static_cast<std::size_t>(replyFloats));
    mss::Reply reply;
    reply.attach(replyStore.data(), replyFloats);
    mss::CommandContext withReply = ctx;
    withReply.reply = &reply;
    static const float kTable[] = { 0.f, 0.25f, -0.5f, 1.f, 0.75f, 0.1f };

    // the UGen's budget, its sends counted: per period, and in all (with what was dropped)
    mss::MessageBudget budget;
    static mss::MessageBudget::StateReply fifo[mss::MessageBudget::kStateEntries];
    budget.attach(fifo);
    long produced = 0, sent = 0, dropped = 0;
    long stateProduced = 0, stateSent = 0, notApplied = 0, notAppliedReported = 0;
    float lastStateSerial = -1.f; // state replies carry their serial in this harness: in order
    int sentThisPeriod = 0, postsThisPeriod = 0;
    auto send = [&](const char* name, int n, const float* v) {
        MSS_FUZZ_CHECK(n >= 0 && n <= replyFloats);
        ++sentThisPeriod;
        if (name == mss::kDoneReply || name == mss::kRefusedReply) {
            MSS_FUZZ_CHECK(n >= 1 && v[0] == lastStateSerial + 1.f);
            lastStateSerial = v[0];
            ++stateSent;
        } else
            ++sent;
    };
    auto settle = [&] { // what the budget reports dropped, and the accounting
        int replies = 0, posts = 0, unapplied = 0;
        if (budget.reportDue(0, replies, posts, unapplied)) {
            dropped += replies;
            notAppliedReported += unapplied;
        }
        MSS_FUZZ_CHECK(sentThisPeriod <= mss::MessageBudget::kRepliesPerPeriod);
        MSS_FUZZ_CHECK(postsThisPeriod <= mss::MessageBudget::kPostsPerPeriod);
        MSS_FUZZ_CHECK(produced == sent + dropped + budget.deferred());
        MSS_FUZZ_CHECK(stateProduced == stateSent + budget.queued()); // none dropped
        MSS_FUZZ_CHECK(notApplied == notAppliedReported);
    };
    // a state reply as the UGen queues it (mss_node_replies.hpp; its first float: a serial here, for the order)
    auto stateReply = [&](const char* name) {
        float v[mss::MessageBudget::kStateFloats] = {};
        v[0] = float(stateProduced++);
        budget.state(name, name == mss::kDoneReply ? mss::MessageBudget::kStateFloats : 2, v, send);
    };
    mss::Changes changes;
    withReply.changes = &changes;
    // table outputs wait for the block's end, written into memory the "host" binds: room
    // for 64 floats, or too little (3), as a Buffer too small (mss_outputs.hpp)
    mss::out::TableWrites writes;
    withReply.tables = &writes;
    static float tableMemory[mss::out::TableWrites::kMax][64];

    // One command, as MSS1D/2D/3D run it (MSS.cpp's tableCommand, mss_host.hpp's command).
    auto runOne = [&](int op, const float* argv, int argc) {
        const Counts before = countsOf(net);
        mss::Error err;
        const mss::CommandSpec& cmd = mss::kCommands[op];
        if (!budget.admit(mss::maxStateReplies(cmd.op))) { // not run: the reply queue is full
            ++notApplied;
            MSS_FUZZ_CHECK(budget.room() < mss::maxStateReplies(cmd.op));
            return;
        }
        if (mss::roleOf(cmd.op) == mss::Role::Query && budget.answering()) { // busy: refused, not run
            stateReply(mss::kRefusedReply);
            return;
        }
        reply.start(nullptr);
        changes.count = 0;
        bool ok = mss::runCommand(net, cmd, argv, argc, withReply, err);
        const Counts after = countsOf(net);
        // no command sends more state replies than the unit made room for
        MSS_FUZZ_CHECK(changes.count <= mss::maxStateReplies(cmd.op));
        if (!ok)
            stateReply(mss::kRefusedReply);
        else
            for (int k = 0; k < changes.count; ++k)
                stateReply(mss::kDoneReply);
        if (!ok) {
            postsThisPeriod += budget.allowPost() ? 1 : 0; // the UGen posts why
            if (!(after == before))
                std::fprintf(stderr, "%s refused (%s), yet counts changed\n", cmd.name, err.text());
            MSS_FUZZ_CHECK(after == before);
            MSS_FUZZ_CHECK(err.text()[0] != '\0');
        }
        MSS_FUZZ_CHECK(after.m <= cap.masses && after.l <= cap.links && after.nl <= cap.nlLinks
                       && after.in <= cap.inBindings && after.out <= cap.outBindings && after.x <= cap.xLinks
                       && after.tables <= cap.tables && after.inter <= cap.interactors);
        MSS_FUZZ_CHECK(reply.count >= 0 && reply.count <= replyFloats);
        // records (massInfo: one reply per mass) are whole: never cut, never partial
        MSS_FUZZ_CHECK(reply.record == 0 || (!reply.truncated && reply.count % reply.record == 0));
        // answers refuse rather than cut
        MSS_FUZZ_CHECK(!reply.truncated);
        if (reply.truncated)
            postsThisPeriod += budget.allowPost() ? 1 : 0;
        if (ok && cmd.op != mss::Op::Reset && reply.name) { // the answer, as the UGen sends it
            produced += mss::nodeReplies(reply);
            budget.answer(reply, send);
        }
        // the UGen binds the tables commands named to their Buffers (or to none: the identity)
        for (int t = 0; t < net.numTables(); ++t)
            if (t % 2 == 0)
                net.bindTable(t, kTable, 6 / (1 + t % 3), 1 + t % 3);
    };

    while (!in.empty()) {
        int op = in.byte();
        int repeats = 1;
        if (op == kFlood) { // one command, many times before the next block
            repeats = 1 + 4 * in.byte();
            op = in.below(mss::kNumCommands);
        }
        if (op == kBlockByte || op >= mss::kNumCommands) {
            for (float& v : signal)
                v = in.value();
            net.process(inputs.data(), nullptr, 0, outs, ctx.numOutlets, kBlock, loops);
            for (int t = 0; t < writes.count; ++t) {
                const int size = t % 2 ? 3 : 64;
                writes.w[t].data = tableMemory[t];
                writes.w[t].size = size;
                writes.w[t].stride = 1;
                MSS_FUZZ_CHECK(mss::out::needs(net, writes.w[t]) >= 0);
            }
            mss::out::performWrites(net, writes);
            MSS_FUZZ_CHECK(writes.count == 0);
            settle();
            sentThisPeriod = postsThisPeriod = 0;
            budget.beginPeriod(send);
            continue;
        }
        float argv[kMaxArgs];
        int argc = in.below(kMaxArgs + 1);
        for (int k = 0; k < argc; ++k)
            argv[k] = in.value();
        for (int r = 0; r < repeats; ++r)
            runOne(op, argv, argc);
    }
}

} // namespace

MSS_FUZZ_BY_DIM(fuzzCommands)
