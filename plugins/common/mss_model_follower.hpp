// The model Buffer of a UGen that follows it (MSS1D/2D/3D, with the engine's network
// host, mss_host.hpp): parsed once under its shared lock whenever it is read, taken by
// the host (loaded in place when the new model fits the memory held), and followed: when
// the server counts a whole write to it (MSSDef's redefinition, b_alloc, b_gen), the new
// model is taken at the next control block. What it did is told: a model that does not
// fit (posted; /mss_outgrown, so that the language makes the synth again) or failed to
// load (posted; the old one plays on), and what attaching the implicit solver did (a post
// within the period's budget). A UGen that could not start waits for a model it can
// start with, and replies /mss_outgrown when one arrives.
//
// Host: parse(data, samples, m, err), take(parsed, m, err, implicit, implicitErr),
// instance() (attachImplicit), and its static attachNote, followNote; and its types Take,
// Parsed, ParsedModel, Attach (named through Host, so that plugins/common does not include
// the network header: portability.headers checks it).
//
// Include after SC_PlugIn.hpp and after the plugin's `static InterfaceTable* ft;`.
#pragma once

#include "mss_node_replies.hpp"
#include "mss_unit_base.hpp"

namespace mss::unit {

template <typename Host> class ModelFollower {
public:
    using Take = typename Host::Take;
    using Parsed = typename Host::Parsed;
    using ParsedModel = typename Host::ParsedModel;
    using Attach = typename Host::Attach;

    // At construction, once the declaration is checked (the Buffer input is init-time):
    // the unit, its name and its replies (the posts' budget, /mss_outgrown).
    void bind(Unit* unit, const char* name, NodeReplies& replies, float bufnum) {
        mUnit = unit;
        mName = name;
        mReplies = &replies;
        mBuffer.bind(unit, bufnum);
    }
    const BoundBuffer& buffer() const { return mBuffer; }

    // Parses the Buffer once, under its lock, and hands f what it holds: f(parsed, m, err)
    // (no data: Parsed::NoModel, err says why; m.data is valid only inside f). Returns
    // what f returns.
    template <typename F> bool withModel(const Host& host, F&& f) const {
        Error err;
        ParsedModel m;
        return mBuffer.withData(mUnit, err, [&](const float* d, long n) { return f(host.parse(d, n, m, err), m, err); });
    }

    // The Buffer taken by the host: loaded in place when it fits (what attaching the
    // implicit solver did, told), else why says why not.
    Take take(Host& host, Error& why) {
        Take take = Take::NotAModel;
        withModel(host, [&](Parsed p, const ParsedModel& m, Error& err) {
            Attach implicit;
            Error implicitErr;
            take = host.take(p, m, err, implicit, implicitErr);
            why = err;
            if (take == Take::Loaded)
                reportAttach(implicit, implicitErr);
            return true;
        });
        return take;
    }

    // Each control block: a new model in the Buffer (a whole write since the last look)
    // is taken; one that did not load is posted (the old one plays on), one outgrown also
    // replied (/mss_outgrown). True: loaded (the UGen runs again).
    bool follow(Host& host) {
        if (!mBuffer.rewritten(mUnit))
            return false;
        Error err;
        const Take take = this->take(host, err);
        Note n;
        if (Host::followNote(take, err, mBuffer.number(), n))
            Print("%s: %s\n", mName, n.text());
        if (take == Take::Outgrown)
            replyOutgrown();
        return take == Take::Loaded;
    }

    // Each block of a UGen that could not start (bound: its declaration fits): a model
    // arriving in its Buffer is replied (/mss_outgrown), so that MSSDef makes the synth
    // again, now that it can start.
    void wait(const Host& host) {
        if (mUnit && mBuffer.rewritten(mUnit)
            && withModel(host, [](Parsed p, const ParsedModel&, Error&) { return p != Parsed::NoModel; }))
            replyOutgrown();
    }

    // The implicit solver attached again to the Buffer's factor (none: pmpd's step), told.
    void reattach(Host& host) {
        withModel(host, [&](Parsed p, const ParsedModel& m, Error&) {
            Error err;
            reportAttach(host.instance()->attachImplicit(p != Parsed::NoModel ? &m : nullptr, err), err);
            return true;
        });
    }

    // What attaching the implicit solver did, told: pmpd's step runs without a valid factor.
    void reportAttach(Attach a, const Error& err) {
        Note n;
        if (Host::attachNote(a, err, mBuffer.number(), n))
            mReplies->post("%s: %s\n", mName, n.text());
    }

private:
    void replyOutgrown() {
        float bufnum = mBuffer.number();
        mReplies->send("/mss_outgrown", 1, &bufnum);
    }

    Unit* mUnit = nullptr; // null until bound
    const char* mName = "";
    NodeReplies* mReplies = nullptr;
    BoundBuffer mBuffer;
};

} // namespace mss::unit
