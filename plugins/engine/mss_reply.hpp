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
// (capacity 0) every add() is lost (truncated). No node reply carries more than
// kReplyFloats values; how an answer becomes node replies (nodeReplies, nodeReply):
//   - one reply (the small answers: closestMass, statistics, counts);
//   - record > 0, pack false: count / record replies of record values each (the list
//     outputs, already in their replies of 256: mss_outputs.hpp);
//   - record > 0, pack true: records (massInfo, linkInfo, massPos ...: pmpd's one message
//     per element), packed: each reply is [record, then as many whole records as fit in
//     kReplyFloats] (a reply per record would be thousands of packets, more than the
//     language's socket takes at once). NRT posts them one line per record;
//   - lead >= 0: a split answer (testMass's indices, testMassL / testLinkL's flags,
//     closestMassN's pairs, up to 2 * 256 values): its
//     first `lead` values (the tag; testMass: tag, count) head every reply, then first,
//     total and up to kReplyFloats - lead - 2 values from value lead + first on: the
//     language puts them together by first (MSSController). NRT posts it whole.
// The host's budget sends as many replies per control period as it may and the rest in
// the next periods (mss_message_budget.hpp).
struct Reply {
    // The least storage a host gives (the small answers, closestMassN's 2 * 256 values).
    static constexpr int kMinFloats = 512;
    // The most values of one node reply made from a long answer (a list's, a split
    // answer's, a pack of records).
    static constexpr int kReplyFloats = 256;
    const char* name = nullptr;
    float* values = nullptr;
    int capacity = 0;
    int count = 0;
    int record = 0;
    bool pack = false;
    int lead = -1;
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
        pack = false;
        lead = -1;
        truncated = false;
    }
    // Records of `size` values, packed several to a node reply.
    void startRecords(const char* n, int size) {
        start(n, size);
        pack = true;
    }
    // A split answer whose first `leadValues` values head each of its node replies.
    void startSplit(const char* n, int leadValues) {
        start(n);
        lead = leadValues;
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

// A split answer's values per node reply (after its lead, first and total).
inline int splitChunk(const Reply& r) { return Reply::kReplyFloats - r.lead - 2; }
// Records per node reply of a packed answer (after its record-size head).
inline int recordsPerReply(const Reply& r) {
    const int k = (Reply::kReplyFloats - 1) / (r.record > 0 ? r.record : 1);
    return k > 0 ? k : 1;
}

// How many node replies an answer makes (0: none, no name).
inline int nodeReplies(const Reply& r) {
    if (!r.name)
        return 0;
    if (r.lead >= 0) {
        const int n = r.count - r.lead;
        return n > 0 ? (n + splitChunk(r) - 1) / splitChunk(r) : 1;
    }
    if (r.record <= 0)
        return 1;
    const int records = r.count / r.record;
    if (!r.pack)
        return records;
    return (records + recordsPerReply(r) - 1) / recordsPerReply(r);
}

// Node reply k of an answer (k < nodeReplies(r)): its values, n of them, either in the
// answer's storage or built in buf (kReplyFloats floats, the caller's: a split answer's
// and a pack's head).
inline const float* nodeReply(const Reply& r, int k, float* buf, int& n) {
    if (r.lead >= 0) {
        const int chunk = splitChunk(r), total = r.count > r.lead ? r.count - r.lead : 0, first = k * chunk;
        const int m = total - first < chunk ? total - first : chunk;
        int at = 0;
        for (int j = 0; j < r.lead && j < r.count; ++j)
            buf[at++] = r.values[j];
        buf[at++] = float(first);
        buf[at++] = float(total);
        for (int j = 0; j < m; ++j)
            buf[at++] = r.values[r.lead + first + j];
        n = at;
        return buf;
    }
    if (r.record <= 0) {
        n = r.count;
        return r.values;
    }
    if (!r.pack) {
        n = r.record;
        return r.values + k * r.record;
    }
    const int per = recordsPerReply(r), records = r.count / r.record;
    const int m = records - k * per < per ? records - k * per : per;
    buf[0] = float(r.record);
    for (int j = 0; j < m * r.record; ++j)
        buf[1 + j] = r.values[k * per * r.record + j];
    n = 1 + m * r.record;
    return buf;
}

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
