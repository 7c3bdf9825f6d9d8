// The mssImplicit BufGen: the implicit scheme's factor (plugins/engine/mss_implicit.hpp),
// made off the real-time thread (Eigen; mss_implicit_factor.hpp) into the model Buffer.
//
// /b_gen modelBuf "mssImplicit" [maxWork]
//   runs on the server's non-real-time thread (an asynchronous command, in order in an
//   NRT score, so the same score always makes the same factor): factors the model in
//   modelBuf for its sub-steps and writes the factor after the model (the Buffer is
//   reallocated to fit, replacing any factor it had). MSS1D/2D/3D read it when a Synth
//   starts, on reload and on reset. Posts what it factored; on an error it posts why and
//   leaves the model without a factor (its UGens then run pmpd's step, and say so).
//   A factorisation of more than maxWork multiply-adds (0 or absent:
//   implicit::kDefaultMaxWork) is refused before it is computed: a densely linked model's
//   costs the cube of its masses, and the NRT thread is the server's only one.

#include "SC_PlugIn.hpp"
#include "mss_implicit_factor.hpp"

#include <cstring>
#include <exception>

static InterfaceTable* ft;

namespace mss {

void implicitGen(World*, SndBuf* buf, sc_msg_iter* msg) {
    if (!buf->data) {
        Print("mssImplicit: the model buffer is not allocated\n");
        return;
    }
    const float maxWork = msg->getf(0.f);
    std::vector<float> out;
    implicit::FactorSummary sum;
    Error err;
    bool ok = false;
    try {
        ok = implicit::modelWithFactor(buf->data, long(buf->samples), out, sum, err,
                                      maxWork > 0.f ? double(maxWork) : implicit::kDefaultMaxWork);
    } catch (const std::exception& e) {
        err.fail("%s", e.what());
    }
    if (ok)
        Print("mssImplicit: factored %d mobile masses, %d of %d links implicit (%d entries)\n", sum.dofs, sum.links,
              sum.modelLinks, sum.nnz);
    else
        Print("mssImplicit: %s; no factor written\n", err.text());
    if (out.empty())
        return; // not a model: leave the buffer alone
    if (BufAlloc(buf, 1, int(out.size()), buf->samplerate) != 0) {
        Print("mssImplicit: cannot allocate %d floats\n", int(out.size()));
        return;
    }
    std::memcpy(buf->data, out.data(), sizeof(float) * out.size());
}

} // namespace mss

PluginLoad(MSSImplicitUGens) {
    ft = inTable;
    DefineBufGen("mssImplicit", &mss::implicitGen);
}
