"""Reading float32 WAV files with the standard library only (for the test scripts)."""
import struct


def read_wav(path):
    """Float32 WAV -> list of channels (stdlib only)."""
    data = open(path, "rb").read()
    pos, channels, frames = 12, None, None
    while pos < len(data):
        tag, size = data[pos:pos + 4], struct.unpack("<I", data[pos + 4:pos + 8])[0]
        body = data[pos + 8:pos + 8 + size]
        if tag == b"fmt ":
            fmt, channels = struct.unpack("<HH", body[:4])
            if struct.unpack("<H", body[14:16])[0] != 32:
                raise SystemExit("%s is not a 32-bit float WAV" % path)
        elif tag == b"data":
            values = struct.unpack("<%df" % (size // 4), body)
            return [values[c::channels] for c in range(channels)]
        pos += 8 + size + (size & 1)
    raise SystemExit("%s has no data chunk" % path)
