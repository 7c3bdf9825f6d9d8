"""SynthDef files and NRT scores written byte by byte, without sclang: what any client
may send a server (the SynthDef file format version 2 and OSC, as SuperCollider's
reference documents them), so that tests can declare what sclang's classes never would.

    d = SynthDef("name")
    sig = d.ugen("SinOsc", AR, [440.0, 0.0], outputs=1)   # inputs: numbers or (ugen, output)
    d.ugen("Out", AR, [0.0, (sig, 0)], outputs=0)
    score = [(0.0, ["/d_recv", d.bytes()]), (0.0, ["/s_new", "name", 1000, 0, 0]), (1.0, ["/c_set", 0, 0])]
    write_score(path, score); render(server, path, wav, channels)
"""
import os
import struct
import subprocess

IR, KR, AR = 0, 1, 2


def _pstring(s):
    b = s.encode()
    return bytes([len(b)]) + b


class SynthDef:
    def __init__(self, name):
        self.name = name
        self.constants = []
        self.ugens = []  # (class, rate, inputs [(ugen index | -1, output | constant index)], outputs, special)

    def constant(self, v):
        v = float(v)
        for i, c in enumerate(self.constants):
            if struct.pack(">f", c) == struct.pack(">f", v):
                return i
        self.constants.append(v)
        return len(self.constants) - 1

    def ugen(self, cls, rate, inputs, outputs=1, special=0, output_rate=None):
        """Adds a UGen; inputs are numbers (constants) or (ugen index, output index). Returns its index."""
        spec = []
        for x in inputs:
            spec.append(x if isinstance(x, tuple) else (-1, self.constant(x)))
        self.ugens.append((cls, rate, spec, outputs, special, rate if output_rate is None else output_rate))
        return len(self.ugens) - 1

    def bytes(self):
        out = b"SCgf" + struct.pack(">ih", 2, 1) + _pstring(self.name)
        out += struct.pack(">i", len(self.constants)) + b"".join(struct.pack(">f", c) for c in self.constants)
        out += struct.pack(">ii", 0, 0)  # no parameters, no parameter names
        out += struct.pack(">i", len(self.ugens))
        for cls, rate, inputs, outputs, special, orate in self.ugens:
            out += _pstring(cls) + struct.pack(">biih", rate, len(inputs), outputs, special)
            out += b"".join(struct.pack(">ii", u, k) for u, k in inputs)
            out += bytes([orate]) * outputs
        return out + struct.pack(">h", 0)  # no variants


def _osc_string(s):
    b = s.encode() + b"\0"
    return b + b"\0" * (-len(b) % 4)


def osc_message(address, *args):
    tags, data = ",", b""
    for a in args:
        if isinstance(a, (bytes, bytearray)):
            tags += "b"
            data += struct.pack(">i", len(a)) + bytes(a) + b"\0" * (-len(a) % 4)
        elif isinstance(a, str):
            tags += "s"
            data += _osc_string(a)
        elif isinstance(a, int):
            tags += "i"
            data += struct.pack(">i", a)
        else:
            tags += "f"
            data += struct.pack(">f", a)
    return _osc_string(address) + _osc_string(tags) + data


def write_score(path, events):
    """events: (time in seconds, [address, args...]) in time order; one bundle each."""
    with open(path, "wb") as f:
        for t, msg in events:
            m = osc_message(*msg)
            secs = int(t)
            frac = int(round((t - secs) * 2 ** 32)) & 0xFFFFFFFF
            bundle = b"#bundle\0" + struct.pack(">II", secs, frac) + struct.pack(">i", len(m)) + m
            f.write(struct.pack(">i", len(bundle)) + bundle)


def set_buffer(bufnum, values, chunk=256):
    """b_setn messages filling a Buffer from its start."""
    return [["/b_setn", bufnum, start, len(values[start:start + chunk])] + [float(v) for v in
                                                                             values[start:start + chunk]]
            for start in range(0, len(values), chunk)]


def render(server, score, out, channels, build, rate=48000, env=None, timeout=300, extra=()):
    """Renders an NRT score; returns (returncode, log). The WAV is 32-bit float."""
    plugins = os.path.join(build, "plugins") + ":/usr/lib/SuperCollider/plugins"
    cmd = [server, "-N", score, "_", out, str(rate), "WAV", "float", "-o", str(channels), "-i", "0",
           "-m", "8192", "-D", "0", "-U", plugins] + list(extra)
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
    return r.returncode, r.stdout + r.stderr
