// MSS engine: what a host sends back to the language: a Reply (a query's answer, and its
// lines: forEachAnswerLine), the node reply paths of the structure protocol, and the size
// of its largest state reply.
// Independent of the network, so that the hosts' reply machinery (mss_message_budget.hpp,
// plugins/common) does not include it.
#pragma once

namespace mss {

// A reply for the host to send: name and up to `capacity` values, in storage the host
// hands in (attach: RT-safe, no allocation; the network hosts size it from the model's
// capacity, mss_commands.hpp answerFloats, inside the unit's one block). Without storage
// (capacity 0) every add() is lost (truncated). A list output is split into replies of
// 256 floats (mss_outputs.hpp), records go one reply each: the host's budget sends as
// many per control period as it may and the rest in the next periods
// (mss_message_budget.hpp).
// record > 0: the values are count / record replies of record values each, sent one by
// one (massInfo, linkInfo without an index: pmpd's one message per element).
struct Reply {
    // The least storage a host gives (the small answers, closestMassN's 2 * 256 values);
    // the most values an answer sent as one node reply may have (testMass's lists).
    static constexpr int kMinFloats = 512;
    static constexpr int kMaxSingle = 4096;
    const char* name = nullptr;
    float* values = nullptr;
    int capacity = 0;
    int count = 0;
    int record = 0;
    bool truncated = false;

    void attach(float* storage, int floats) {
        values = storage;
        capacity = storage ? floats : 0;
        count = 0;
    }
    void start(const char* n, int recordSize = 0) {
        name = n;
        count = 0;
        record = recordSize;
        truncated = false;
    }
    void add(float v) {
        if (count < capacity)
            values[count++] = v;
        else
            truncated = true;
    }
    // Whether n more values fit.
    bool fits(long n) const { return n >= 0 && long(count) + n <= long(capacity); }
};

// A query's answer as the lines of a record each (record > 0) or one line: f(first, n)
// for values [first, first + n) (the NRT printout of bin/mss-pmpd --control).
template <typename F> void forEachAnswerLine(const Reply& r, F&& f) {
    if (!r.name)
        return;
    const int size = r.record > 0 ? r.record : r.count;
    for (int first = 0; first < r.count || (first == 0 && r.count == 0); first += size > 0 ? size : 1) {
        f(first, size < r.count - first ? size : r.count - first);
        if (size <= 0)
            break;
    }
}

// The node replies of the structure protocol:
//   /mss_done nodeID ugenIndex command record index values...  (command: its row in kCommands;
//     record: mss::format::Record, values: that record as the Buffer holds it; record -1,
//     index -1: the model was emptied (reset))
//   /mss_refused nodeID ugenIndex command reason
//   /mss_dropped nodeID ugenIndex replies posts notApplied  (what the per-period budget
//     dropped since its last report, at most once a second: query answers and posts, and
//     the commands not run because the reply queue had no room for their replies:
//     mss_message_budget.hpp. Done and refused replies are never dropped.)
inline constexpr const char* kDoneReply = "/mss_done";
inline constexpr const char* kRefusedReply = "/mss_refused";
inline constexpr const char* kDroppedReply = "/mss_dropped";

// The floats of the largest state reply: a done reply's command, record, index and an
// xlink's record (3 + format::kXLinkSize; mss_commands.hpp checks it).
constexpr int kMaxStateReplyFloats = 30;

} // namespace mss
