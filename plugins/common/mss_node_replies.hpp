// What a unit says, within its per-period budget (mss_message_budget.hpp): node replies
// (the structure protocol's state replies, never dropped; query answers; others such as
// /mss_broken, reportBroken) and posts, the report of what was dropped (at most once a
// second), a query's answer printed in NRT, what a unit command did (tell), and a
// command's numeric arguments. Independent of the network (portability.headers checks it).
//
// Include after SC_PlugIn.hpp and after the plugin's `static InterfaceTable* ft;`.
#pragma once

#include "mss_base.hpp" // Error
#include "mss_message_budget.hpp"

namespace mss::unit {

class NodeReplies {
public:
    // At construction: the state-reply FIFO's RT memory, taken once (even by a UGen that
    // fails, for its refusals). False (posted) when there is none: then no command runs.
    bool attach(Unit* unit, const char* name) {
        mUnit = unit;
        mName = name;
        mMemory = RTAlloc(unit->mWorld, MessageBudget::stateBytes());
        mBudget.attach(mMemory);
        mBudget.setPeriodRate(unit->mWorld->mBufRate.mSampleRate); // the answers' pace
        if (!mMemory)
            Print("%s: not enough real-time memory for the reply queue (%.1f KB); raise ServerOptions.memSize\n",
                  name, double(MessageBudget::stateBytes()) / 1024.0);
        return mMemory != nullptr;
    }
    // In the destructor.
    void release() {
        if (mMemory)
            RTFree(mUnit->mWorld, mMemory);
        mMemory = nullptr;
    }

    // Whether a command that can send up to `replies` state replies may run (if not, it
    // is counted as not applied and must not run).
    bool admit(int replies) { return mBudget.admit(replies); }
    // A state reply (done, refused): queued, never dropped.
    void state(const char* path, int n, const float* values) { mBudget.state(path, n, values, sender()); }
    // A query's answer (/mss_<query>): as far as the budget goes, the rest in the next
    // periods, sent from r's storage (busy until then).
    void answer(const Reply& r) { mBudget.answer(r, sender()); }
    // Whether an answer is still going out: a query now would write over it. The UGen
    // refuses it (refuseBusy) rather than run it.
    bool busy() const { return mBudget.answering(); }
    // /u_cmd ... "answerAck" n: the language handled n more replies of the answer going
    // out (mss_message_budget.hpp: the next ones go as it acknowledges).
    void acknowledge(int n) { mBudget.acknowledge(n); }
    // A query refused because an answer is still going out: posted, and its refused
    // reply (row: its row in the command table; reason: Refusal::Busy's code).
    void refuseBusy(const char* command, float row, float reason) {
        post("%s: %s refused: the answer to an earlier query is still going out (%d node replies left); "
             "ask again when it came (MSSController asks again itself)\n",
             mName, command, mBudget.deferred());
        const float v[2] = { row, reason };
        state(kRefusedReply, 2, v);
    }
    // Any other reply: false (and counted) when the period's budget is spent.
    bool reply(const char* path, int n, const float* values) { return mBudget.reply(path, n, values, sender()); }
    // A reply outside the budget (the rare /mss_outgrown).
    void send(const char* path, int n, const float* values) {
        SendNodeReply(&mUnit->mParent->mNode, mUnit->mParentIndex, path, n, values);
    }

    // A post, within the period's budget on a realtime server (in NRT, posts are written
    // as they come, through no queue: every one is kept).
    template <typename... Args> void post(const char* format, Args... args) {
        if (!mUnit->mWorld->mRealTime || mBudget.allowPost())
            Print(format, args...);
    }

    // What a unit command (cmd: its row of the command table) did, told (mss_host.hpp's
    // CommandOutcome r; err its reason): not run or refused, posted, and the refused
    // reply; done, its done replies (host.doneReplies) and a query's answer (in NRT
    // printed instead: no long answer waits there, no query is ever busy); an answer cut
    // short, posted.
    template <typename Host, typename Command, typename Outcome>
    void tell(const Host& host, const Command& cmd, const Outcome& r, const Error& err) {
        if (r.ignored)
            post("%s: %s ignored: %s\n", mName, cmd.name, r.ignored);
        else if (r.refused)
            post("%s: %s\n", mName, err.text());
        if (r.refused) {
            state(kRefusedReply, 2, r.refusedReply);
        } else {
            host.doneReplies(cmd, [this](int n, const float* v) { state(kDoneReply, n, v); });
            if (!mUnit->mWorld->mRealTime)
                printAnswer(host.answer()); // NRT: nobody hears node replies (scsynth drops them): posted
            else
                answer(host.answer()); // a query's answer: /mss_<query> nodeID ugenIndex values...
        }
        if (r.ran && r.truncated)
            post("%s: %s: the reply was cut to %d values\n", mName, cmd.name, host.answer().capacity);
    }

    // In NRT no node reply reaches anyone: a query's answer is also posted, whole and at
    // once (NRT posts go straight to the output, through no queue), one line per reply:
    //   mss_answer <block> <nodeID> <ugenIndex> /mss_<query> <n> v1 ... vn
    // block: the control block the command ran before (a Score event's block); values with
    // 9 significant digits (a float's exact value). bin/mss-pmpd --control reads these.
    void printAnswer(const Reply& r) {
        forEachAnswerLine(r, [&](int first, int n) {
            Print("mss_answer %d %d %d %s %d", int(mUnit->mWorld->mBufCounter), int(mUnit->mParent->mNode.mID),
                  int(mUnit->mParentIndex), r.name, n);
            for (int k = 0; k < n; ++k)
                Print(" %.9g", double(r.values[first + k]));
            Print("\n");
        });
    }

    // Each control period: the budget again, (at most once a second) how much was
    // dropped: a post and /mss_dropped replies posts notApplied, then the queued state
    // replies and a deferred answer's rest. The report goes before the queued replies, so
    // that the budget always has room for it.
    void beginPeriod() {
        mBudget.startPeriod();
        report();
        mBudget.flush(sender());
    }

private:
    struct Sender {
        NodeReplies* self;
        void operator()(const char* path, int n, const float* values) const { self->send(path, n, values); }
    };
    Sender sender() { return { this }; }
    void report() {
        int replies = 0, posts = 0, notApplied = 0;
        const double rate = mUnit->mWorld->mBufRate.mSampleRate;
        if (!mBudget.reportDue(rate >= 1.0 ? int(rate) : 1, replies, posts, notApplied))
            return;
        if (replies > 0 || posts > 0)
            Print("%s: %d node replies and %d posts dropped (at most %d replies and %d posts per control period "
                  "and unit; one query answer at a time spreads over several): send fewer queries at once\n",
                  mName, replies, posts, MessageBudget::kRepliesPerPeriod, MessageBudget::kPostsPerPeriod);
        if (notApplied > 0)
            post("%s: %d commands not applied: the server's reply queue was full; send fewer at once\n", mName,
                 notApplied);
        const float dropped[3] = { float(replies), float(posts), float(notApplied) };
        mBudget.reply(kDroppedReply, 3, dropped, sender());
    }

    Unit* mUnit = nullptr;
    const char* mName = "";
    void* mMemory = nullptr; // the FIFO (RT memory, from construction)
    MessageBudget mBudget;
};

// Links of a model instance (takeBroken, takeBrokenLost) that broke this block: a post
// and a /mss_broken reply (link index) each, as far as the period's budget goes (the rest
// counted as dropped), and a post of how many more broke than were listed.
template <typename Instance> void reportBroken(NodeReplies& replies, const char* name, Instance& inst) {
    int broken[8];
    int n;
    while ((n = inst.takeBroken(broken, 8)) > 0)
        for (int k = 0; k < n; ++k) {
            float idx = float(broken[k]);
            replies.post("%s: xlink %d broke\n", name, broken[k]);
            replies.reply("/mss_broken", 1, &idx);
        }
    if (int lost = inst.takeBrokenLost())
        replies.post("%s: %d more xlinks broke (not listed)\n", name, lost);
}

// A unit command's arguments, all numbers (up to `max` kept; the rest read and ignored).
// False at the first one that is not a number (a symbol, a string, a blob).
inline bool numberArgs(sc_msg_iter* args, float* argv, int max, int& argc) {
    argc = 0;
    while (args->remain() > 0 && args->tags && args->tags[args->count]) {
        const char tag = args->nextTag();
        if (tag != 'f' && tag != 'i' && tag != 'd')
            return false;
        const float v = args->getf();
        if (argc < max)
            argv[argc++] = v;
    }
    return true;
}

} // namespace mss::unit
