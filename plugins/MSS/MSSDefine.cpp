// The mssDefine BufGen (MSSDef's whole write of a model Buffer; what UGens do: mss_host.hpp):
//   /b_gen modelBuf "mssDefine" sourceBuf
// copies the model in sourceBuf into modelBuf, in new memory of the larger of the two
// sizes (zeros after the model), swapped in between two blocks: a playing UGen never
// reads a half-written model. Runs on the non-real-time thread.

#include "SC_PlugIn.hpp"
#include "mss_model_format.hpp"

#include <cstring>

static InterfaceTable* ft;

namespace mss {

namespace {

void defineGen(World* world, SndBuf* buf, sc_msg_iter* msg) {
    const float source = msg->getf(-1.f);
    if (!(source >= 0.f) || source >= float(world->mNumSndBufs)) {
        Print("mssDefine: source buffer %g does not exist\n", double(source));
        return;
    }
    const SndBuf* from = world->mSndBufsNonRealTimeMirror + uint32(source);
    ModelHeader h;
    Error err;
    if (!from->data || !readHeader(from->data, long(from->samples), h, err)) {
        Print("mssDefine: buffer %g: %s\n", double(source), from->data ? err.text() : "not allocated");
        return;
    }
    const long size = h.totalSize;
    const long frames = buf->data && buf->samples > size ? long(buf->samples) : size;
    const float* data = from->data; // BufAlloc below replaces buf's data, never from's
    if (BufAlloc(buf, 1, int(frames), world->mSampleRate) != 0) {
        Print("mssDefine: cannot allocate %ld floats\n", frames);
        return;
    }
    std::memcpy(buf->data, data, sizeof(float) * std::size_t(size));
    std::memset(buf->data + size, 0, sizeof(float) * std::size_t(frames - size));
}

} // namespace

// Called from MSS.cpp's PluginLoad.
void registerDefine(InterfaceTable* table) {
    ft = table;
    DefineBufGen("mssDefine", &defineGen);
}

} // namespace mss
