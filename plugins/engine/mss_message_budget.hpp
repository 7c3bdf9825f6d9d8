// MSS engine: how much a unit may say per control period. Every node reply and every
// post from the audio thread takes a slot in one of the server's fixed queues (scsynth
// drops what does not fit and loses its real-time memory; supernova crashes), and one
// packet can hold any number of commands: 100 massInfo to a 64-mass model would be 6,400
// replies at once. So a unit sends at most kRepliesPerPeriod node replies and (on a
// realtime server; the host decides) kPostsPerPeriod posts per control period, whatever
// the commands:
//   - a query's answer goes at once as far as the budget goes; the rest of it (one answer
//     at a time) goes first in the next periods, in order;
//   - an answer that comes while another one is still going out is dropped, and so are
//     posts beyond the budget: both are counted, and the host says how many were dropped
//     (a post and a /mss_dropped reply), at most once per report interval.
#pragma once

#include "mss_queries.hpp"

#include <cstring>

namespace mss {

class MessageBudget {
public:
    static constexpr int kRepliesPerPeriod = 32;
    static constexpr int kPostsPerPeriod = 8;

    // A new control period: the budget is full again, and the rest of a deferred answer
    // goes first. send(name, count, values) sends one node reply.
    template <typename Send> void beginPeriod(Send&& send) {
        mRepliesLeft = kRepliesPerPeriod;
        mPostsLeft = kPostsPerPeriod;
        if (mPeriodsSinceReport < kLongAgo) // saturates: safe for years of running
            ++mPeriodsSinceReport;
        if (mPending.name)
            sendFrom(mPending, mPendingNext, send);
    }

    // A query's answer: records (record > 0) one reply each, else one reply.
    template <typename Send> void answer(const Reply& r, Send&& send) {
        if (!r.name)
            return;
        const int replies = r.record > 0 ? r.count / r.record : 1;
        if (mPending.name) { // one answer at a time goes out over several periods
            mDroppedReplies += replies;
            return;
        }
        int next = 0;
        sendFrom(r, next, send);
        if (next < replies) {
            copy(r, mPending);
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

    // What was dropped since the last report, if any and if at least `interval` periods
    // have passed since it (then counted again from 0); false otherwise.
    bool reportDue(int interval, int& replies, int& posts) {
        if ((mDroppedReplies == 0 && mDroppedPosts == 0) || mPeriodsSinceReport < interval)
            return false;
        replies = mDroppedReplies;
        posts = mDroppedPosts;
        mDroppedReplies = mDroppedPosts = 0;
        mPeriodsSinceReport = 0;
        return true;
    }

    // Replies of the deferred answer still to go.
    int deferred() const {
        if (!mPending.name)
            return 0;
        return (mPending.record > 0 ? mPending.count / mPending.record : 1) - mPendingNext;
    }

private:
    // Replies of r from reply `next` on, as many as the budget allows; the answer is done
    // (and a deferred one forgotten) when all went.
    template <typename Send> void sendFrom(const Reply& r, int& next, Send&& send) {
        const int replies = r.record > 0 ? r.count / r.record : 1;
        while (next < replies && mRepliesLeft > 0) {
            if (r.record > 0)
                send(r.name, r.record, r.values + next * r.record);
            else
                send(r.name, r.count, r.values);
            ++next;
            --mRepliesLeft;
        }
        if (next >= replies && &r == &mPending)
            mPending.name = nullptr;
    }

    static void copy(const Reply& from, Reply& to) {
        to.name = from.name;
        to.count = from.count;
        to.record = from.record;
        to.truncated = from.truncated;
        std::memcpy(to.values, from.values, sizeof(float) * std::size_t(from.count));
    }

    Reply mPending; // the rest of one answer, sent in the next periods
    int mPendingNext = 0;
    int mRepliesLeft = kRepliesPerPeriod;
    int mPostsLeft = kPostsPerPeriod;
    int mDroppedReplies = 0, mDroppedPosts = 0;
    static constexpr int kLongAgo = 1 << 30;
    int mPeriodsSinceReport = kLongAgo; // the first drop is told at once
};

} // namespace mss
