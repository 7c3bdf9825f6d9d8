// MSS engine: how much a unit may say per control period. Every node reply and every
// post from the audio thread takes a slot in one of the server's fixed queues (scsynth
// drops what does not fit and loses its real-time memory; supernova crashes), and one
// packet can hold any number of commands: 100 massInfo to a 64-mass model would be 6,400
// replies at once. So a unit sends at most kRepliesPerPeriod node replies and (on a
// realtime server; the host decides) kPostsPerPeriod posts per control period, whatever
// the commands:
//   - state replies (the structure protocol's /mss_done and /mss_refused, mss_commands.hpp)
//     go first, in order, through a FIFO of kStateEntries replies that the host allocates
//     once, at construction (attach). MSSController changes the language's model only from
//     them, so none is ever dropped: a command is run only if the FIFO has room for every
//     reply it can send (admit, with mss::maxStateReplies); one that does not fit is not
//     run at all, changes nothing on either side, and is counted (notApplied). Done
//     replies carry the element's index and record, and the controller applies them by
//     index, not by their order among the commands: an unapplied command needs no reply
//     of its own for the controller to stay truthful (it is told how many, see below, and
//     warns), so no FIFO slots are kept back for refusals of unapplied commands;
//   - a query's answer (its node replies: mss_reply.hpp's nodeReplies) goes at once as far
//     as the budget goes after the state replies; the rest of it (one answer at a time)
//     goes in the next periods, after the state replies, sent from where the host keeps
//     the answer (not copied: the host must not write another answer there meanwhile;
//     answering() says when it may: the network UGens refuse a query that comes before,
//     busy, mss_node_replies.hpp);
//   - an answer's node replies are also paced (setPeriodRate): at most kAnswerBurst at
//     once, then kAnswerRepliesPerSecond, and at most kAnswerWindow ahead of what the
//     language acknowledged (acknowledge: the unit command answerAck, which MSSController
//     sends per reply it has handled); a client that never acknowledges gets the next
//     window kAckWaitSeconds after the last. A realtime server runs several control
//     periods back to back per hardware period and sends their replies in one burst; the
//     language's UDP socket holds a few hundred packets and the language handles them one
//     by one, as fast as its actions go: more at once overflow it and are lost (measured:
//     256 of 10,000 one-record replies arrived; paced at 2,000 packed replies a second
//     without the window, 2,852 of 10,000 records, the actions being slower than that).
//     With the window a 10,000-record answer arrives whole, whatever the actions cost;
//   - an answer that comes while another one is still going out is dropped, and so are
//     posts beyond the budget: both are counted, and the host says how many were dropped
//     and how many commands were not applied (a post and a /mss_dropped reply), at most
//     once per report interval.
#pragma once

#include "mss_reply.hpp" // Reply, kMaxStateReplyFloats (not the network)

#include <cstddef>
#include <cstring>

namespace mss {

class MessageBudget {
public:
    static constexpr int kRepliesPerPeriod = 32;
    static constexpr int kPostsPerPeriod = 8;
    // An answer's node replies: at most kAnswerBurst at once, kAnswerRepliesPerSecond on
    // average (setPeriodRate; without it, only the per-period budget).
    static constexpr int kAnswerBurst = 32;
    static constexpr double kAnswerRepliesPerSecond = 2000.0;
    static constexpr int kAnswerWindow = 32;
    static constexpr double kAckWaitSeconds = 0.05;
    // The state-reply FIFO: entries, and the floats of the largest state reply (a done
    // reply's command, record, index and an xlink's record).
    static constexpr int kStateEntries = 256;
    static constexpr int kStateFloats = kMaxStateReplyFloats;
    struct StateReply {
        const char* name;
        int count;
        float values[kStateFloats];
    };
    // The memory attach wants (the host allocates it once, at construction).
    static constexpr std::size_t stateBytes() { return sizeof(StateReply) * std::size_t(kStateEntries); }

    // The FIFO's memory: stateBytes() of it, or null (no FIFO: no command is admitted).
    void attach(void* memory) {
        mState = static_cast<StateReply*>(memory);
        mStateCapacity = memory ? kStateEntries : 0;
        mStateHead = mStateCount = 0;
    }

    // The control periods per second (the server's control rate): paces the answers'
    // replies (kAnswerRepliesPerSecond). Not set: only the per-period budget limits them.
    void setPeriodRate(double periodsPerSecond) {
        const double perPeriod = periodsPerSecond > 0 ? kAnswerRepliesPerSecond / periodsPerSecond : kAnswerBurst;
        mCreditPerPeriod = perPeriod < kAnswerBurst ? perPeriod : double(kAnswerBurst);
        const double wait = periodsPerSecond * kAckWaitSeconds;
        mAckWaitPeriods = periodsPerSecond > 0 ? (wait >= 1 ? int(wait) : 1) : 0;
    }

    // The language has handled n more replies of the answer going out (answerAck n).
    void acknowledge(int n) {
        mInFlight = n > 0 && n < mInFlight ? mInFlight - n : n > 0 ? 0 : mInFlight;
        mWaited = 0;
    }

    // Whether a command that can send up to `replies` state replies may run: the FIFO has
    // room for all of them. If not, it must not run; it is counted as not applied.
    bool admit(int replies) {
        if (mStateCapacity - mStateCount >= replies)
            return true;
        ++mNotApplied;
        return false;
    }

    // One state reply (of an admitted command): queued, and the FIFO sent as far as the
    // budget goes. (Beyond an admitted command's room it would be a bug: counted dropped.)
    template <typename Send> void state(const char* name, int n, const float* values, Send&& send) {
        if (mStateCount >= mStateCapacity || n > kStateFloats || n < 0) {
            ++mDroppedReplies;
            return;
        }
        StateReply& e = mState[(mStateHead + mStateCount) % mStateCapacity];
        e.name = name;
        e.count = n;
        std::memcpy(e.values, values, sizeof(float) * std::size_t(n));
        ++mStateCount;
        sendState(send);
    }

    // A new control period: the budget is full again (startPeriod), then the state replies
    // still queued and the rest of a deferred answer go, in that order (flush).
    // send(name, count, values) sends one node reply.
    template <typename Send> void beginPeriod(Send&& send) {
        startPeriod();
        flush(send);
    }
    void startPeriod() {
        mRepliesLeft = kRepliesPerPeriod;
        mPostsLeft = kPostsPerPeriod;
        if (mPeriodsSinceReport < kLongAgo) // saturates: safe for years of running
            ++mPeriodsSinceReport;
        mCredit += mCreditPerPeriod;
        if (mCredit > kAnswerBurst)
            mCredit = kAnswerBurst;
        // a window not acknowledged for kAckWaitSeconds: a client that does not; the next one
        if (mAckWaitPeriods > 0 && mPending.name && mInFlight >= kAnswerWindow && ++mWaited >= mAckWaitPeriods) {
            mInFlight = 0;
            mWaited = 0;
        }
    }
    template <typename Send> void flush(Send&& send) {
        sendState(send);
        if (mPending.name)
            sendFrom(mPending, mPendingNext, send);
    }

    // Whether an answer is still going out (the host keeps its storage as it is meanwhile).
    bool answering() const { return mPending.name != nullptr; }

    // A query's answer (its node replies: nodeReplies). It goes after the state replies
    // queued before it; what the budget leaves is sent from r's storage in the next
    // periods (r's values must stay as they are until answering() is false).
    template <typename Send> void answer(const Reply& r, Send&& send) {
        if (!r.name)
            return;
        const int replies = nodeReplies(r);
        if (mPending.name) { // one answer at a time goes out over several periods
            mDroppedReplies += replies;
            if (r.values == mPending.values) { // written over: the rest of the first is lost too
                mDroppedReplies += nodeReplies(mPending) - mPendingNext;
                mPending.name = nullptr;
            }
            return;
        }
        sendState(send); // (empty, or the budget is spent)
        mInFlight = 0;
        mWaited = 0;
        int next = 0;
        sendFrom(r, next, send);
        if (next < replies) {
            mPending = r; // the storage stays the host's
            mPendingNext = next;
        }
    }

    // One node reply outside the queries (a link broke...): false (and counted) if the
    // period's budget is spent.
    template <typename Send> bool reply(const char* name, int n, const float* values, Send&& send) {
        if (mRepliesLeft <= 0) {
            ++mDroppedReplies;
            return false;
        }
        --mRepliesLeft;
        send(name, n, values);
        return true;
    }

    // Whether one more post fits this period (if not, it is counted as dropped).
    bool allowPost() {
        if (mPostsLeft <= 0) {
            ++mDroppedPosts;
            return false;
        }
        --mPostsLeft;
        return true;
    }

    // What was dropped (replies, posts) and the commands not applied since the last report,
    // if any and if at least `interval` periods have passed since it (then counted again
    // from 0); false otherwise.
    bool reportDue(int interval, int& replies, int& posts, int& notApplied) {
        if ((mDroppedReplies == 0 && mDroppedPosts == 0 && mNotApplied == 0) || mPeriodsSinceReport < interval)
            return false;
        replies = mDroppedReplies;
        posts = mDroppedPosts;
        notApplied = mNotApplied;
        mDroppedReplies = mDroppedPosts = mNotApplied = 0;
        mPeriodsSinceReport = 0;
        return true;
    }

    // State replies queued, not yet sent; the FIFO's free entries.
    int queued() const { return mStateCount; }
    int room() const { return mStateCapacity - mStateCount; }

    // Replies of the deferred answer still to go.
    int deferred() const {
        if (!mPending.name)
            return 0;
        return nodeReplies(mPending) - mPendingNext;
    }

private:
    // The FIFO from its head, as far as the budget goes.
    template <typename Send> void sendState(Send&& send) {
        while (mStateCount > 0 && mRepliesLeft > 0) {
            const StateReply& e = mState[mStateHead];
            send(e.name, e.count, e.values);
            mStateHead = (mStateHead + 1) % mStateCapacity;
            --mStateCount;
            --mRepliesLeft;
        }
    }

    // Replies of r from reply `next` on, as many as the budget and the pace allow; the
    // answer is done (and a deferred one forgotten) when all went.
    template <typename Send> void sendFrom(const Reply& r, int& next, Send&& send) {
        const int replies = nodeReplies(r);
        float buf[Reply::kReplyFloats]; // a split answer's or a pack's reply, built
        while (next < replies && mRepliesLeft > 0 && mCredit >= 1.0
               && (mAckWaitPeriods == 0 || mInFlight < kAnswerWindow)) {
            int n = 0;
            const float* v = nodeReply(r, next, buf, n);
            send(r.name, n, v);
            ++next;
            --mRepliesLeft;
            mCredit -= 1.0;
            ++mInFlight;
        }
        if (next >= replies && &r == &mPending)
            mPending.name = nullptr;
    }

    Reply mPending; // the answer still going out (its values: the host's storage), from reply mPendingNext
    int mPendingNext = 0;
    double mCreditPerPeriod = kAnswerBurst, mCredit = kAnswerBurst; // the pace (setPeriodRate)
    int mAckWaitPeriods = 0; // 0: no window (no rate set)
    int mInFlight = 0, mWaited = 0; // replies sent and not acknowledged; periods waited for an ack
    int mRepliesLeft = kRepliesPerPeriod;
    int mPostsLeft = kPostsPerPeriod;
    int mDroppedReplies = 0, mDroppedPosts = 0, mNotApplied = 0;
    StateReply* mState = nullptr; // the FIFO (the host's memory), mStateCount from mStateHead
    int mStateCapacity = 0, mStateHead = 0, mStateCount = 0;
    static constexpr int kLongAgo = 1 << 30;
    int mPeriodsSinceReport = kLongAgo; // the first drop is told at once
};

} // namespace mss
