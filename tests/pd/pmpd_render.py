#!/usr/bin/env python3
"""Render a mass-spring scene with Pd's pmpd~ (reference renderer for MSS tests).

usage: pmpd_render.py SCENE.json OUT.wav

SCENE.json:
  {"dim": 1, "loops": 1, "samples": 48000, "rate": 48000,
   "inlets": 1, "outlets": 1,
   "messages": [["mass", 0, 0], ["mass", 1, 1], ["link", 0, 1, 0.1, 0.001],
                ["inForce", 0, 1, 1], ["outPos", 0, 1, 1]],
   "input": "in.wav"}            # optional, relative to the scene file

OUT.wav is float32, one channel per pmpd~ outlet, exactly `samples` frames.
Frame 0 is the first sample pmpd~ computes after DSP starts; input frame 0 is
fed to pmpd~ in that same sample (see README.md for how this is guaranteed).

Environment: PD (Pd binary, default "pd"), PMPD_PATH (default
/usr/lib/pd/extra/pmpd), MSS_PD_TIMEOUT (seconds, default scales with length).
Standard library only.
"""

import json
import math
import os
import re
import shutil
import signal
import struct
import subprocess
import sys
import tempfile

PD = os.environ.get("PD", "pd")
PMPD_PATH = os.environ.get("PMPD_PATH", "/usr/lib/pd/extra/pmpd")

# Limits of Debian's pmpd~ 0.9 (hard-coded arrays there).
MAX_IO = 20

# Messages Debian's 0.9 pmpd~ understands (docs/pmpd-behaviour.md §differences).
# Anything else would only print "no method" in Pd and silently render a different scene.
KNOWN_MESSAGES = {
    "mass", "link", "NLlink", "inPos", "inForce", "outPos", "outSpeed",
    "posX", "forceX", "reset", "float", "bang",
}

# Pd console lines that mean the scene was not rendered as written.
PD_ERROR_RE = re.compile(
    r"couldn't create|no method for|wrong argument number|error:|"
    r"can't open|bad header|unknown flag|usage:",
    re.IGNORECASE)

# Harmless Pd console chatter (soundfiler write reports the peak).
PD_NOISE_RE = re.compile(r"biggest amplitude = ")

WAVE_FORMAT_PCM = 1
WAVE_FORMAT_IEEE_FLOAT = 3
WAVE_FORMAT_EXTENSIBLE = 0xFFFE


class RenderError(Exception):
    pass


# ----------------------------------------------------------------------------
# Minimal WAV I/O (the wave module cannot do IEEE float).

def read_wav_header(path):
    """Return dict(fmt, channels, rate, bits, frames, data_offset)."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise RenderError(f"cannot read {path}: {e}")
    if len(data) < 12 or data[0:4] != b"RIFF" or data[8:12] != b"WAVE":
        raise RenderError(f"{path}: not a RIFF/WAVE file")
    pos = 12
    fmt = None
    while pos + 8 <= len(data):
        cid = data[pos:pos + 4]
        size = struct.unpack_from("<I", data, pos + 4)[0]
        body = pos + 8
        if cid == b"fmt ":
            tag, ch, rate, _, block, bits = struct.unpack_from("<HHIIHH", data, body)
            if tag == WAVE_FORMAT_EXTENSIBLE and size >= 40:
                tag = struct.unpack_from("<H", data, body + 24)[0]
            fmt = dict(fmt=tag, channels=ch, rate=rate, bits=bits, block=block)
        elif cid == b"data":
            if fmt is None:
                raise RenderError(f"{path}: data chunk before fmt chunk")
            # Some writers leave size 0/garbage when streaming; clamp to file.
            size = min(size, len(data) - body)
            fmt["frames"] = size // fmt["block"] if fmt["block"] else 0
            fmt["data_offset"] = body
            fmt["raw"] = data
            return fmt
        pos = body + size + (size & 1)
    raise RenderError(f"{path}: no fmt/data chunk")


def read_wav_float32(path):
    """Read a float32 WAV; return (channels, rate, list of per-channel lists)."""
    h = read_wav_header(path)
    if h["fmt"] != WAVE_FORMAT_IEEE_FLOAT or h["bits"] != 32:
        raise RenderError(f"{path}: expected float32 WAV, got format {h['fmt']}/{h['bits']} bit")
    ch, n = h["channels"], h["frames"]
    vals = struct.unpack_from(f"<{ch * n}f", h["raw"], h["data_offset"])
    return ch, h["rate"], [list(vals[c::ch]) for c in range(ch)]


def write_wav_float32(path, rate, channels):
    """Write per-channel float lists as a plain WAVE_FORMAT_IEEE_FLOAT file."""
    nch = len(channels)
    frames = len(channels[0]) if nch else 0
    inter = [channels[c][i] for i in range(frames) for c in range(nch)]
    payload = struct.pack(f"<{len(inter)}f", *inter)
    fmt = struct.pack("<HHIIHH", WAVE_FORMAT_IEEE_FLOAT, nch, rate,
                      rate * nch * 4, nch * 4, 32)
    fact = struct.pack("<I", frames)  # required for non-PCM formats
    body = (b"WAVE" + b"fmt " + struct.pack("<I", len(fmt)) + fmt
            + b"fact" + struct.pack("<I", 4) + fact
            + b"data" + struct.pack("<I", len(payload)) + payload)
    with open(path, "wb") as f:
        f.write(b"RIFF" + struct.pack("<I", len(body)) + body)


# ----------------------------------------------------------------------------
# Scene validation and patch generation.

def pd_atom(x):
    """Format one message atom for a .pd file.

    Floats use repr (shortest round-trip double); Pd parses it with strtod and
    rounds to 32-bit float, which is exactly the rounding the SC side does.
    """
    if isinstance(x, bool):
        raise RenderError(f"boolean {x!r} is not a valid Pd atom")
    if isinstance(x, int):
        return str(x)
    if isinstance(x, float):
        if not math.isfinite(x):
            raise RenderError(f"non-finite number {x!r} cannot be sent to Pd")
        return repr(x)
    if isinstance(x, str) and re.fullmatch(r"[A-Za-z_][A-Za-z0-9_.~-]*", x):
        return x
    raise RenderError(f"unsupported message atom {x!r}")


def load_scene(path):
    try:
        with open(path) as f:
            scene = json.load(f)
    except (OSError, ValueError) as e:
        raise RenderError(f"cannot load scene {path}: {e}")

    def intfield(name, default, lo, hi):
        v = scene.get(name, default)
        if isinstance(v, float) and v.is_integer():
            v = int(v)
        if not isinstance(v, int) or isinstance(v, bool) or not lo <= v <= hi:
            raise RenderError(f"scene field '{name}' must be an integer in [{lo}, {hi}], got {v!r}")
        return v

    dim = scene.get("dim", 1)
    if dim != 1:
        raise RenderError(f"dim={dim!r} not supported: Debian's pmpd 0.9 only has pmpd~ (1D); "
                          "pmpd2d~/pmpd3d~ need pmpd >= 0.10")
    s = dict(
        loops=intfield("loops", 1, 1, 1 << 16),
        samples=intfield("samples", None, 1, 1 << 28),
        rate=intfield("rate", 48000, 1, 1 << 24),
        inlets=intfield("inlets", 1, 1, MAX_IO),
        outlets=intfield("outlets", 1, 1, MAX_IO),
    )
    msgs = scene.get("messages", [])
    if not isinstance(msgs, list):
        raise RenderError("scene field 'messages' must be a list")
    s["messages"] = []
    for m in msgs:
        if not isinstance(m, list) or not m or not isinstance(m[0], str):
            raise RenderError(f"bad message {m!r}: expected [selector, args...]")
        if m[0] not in KNOWN_MESSAGES:
            raise RenderError(f"message '{m[0]}' is not understood by pmpd~ 0.9 "
                              f"(known: {', '.join(sorted(KNOWN_MESSAGES))})")
        if m[0] == "NLlink" and len(m) != 9:
            raise RenderError(f"NLlink needs exactly 8 args in pmpd~ 0.9: {m!r}")
        s["messages"].append([pd_atom(a) for a in m])
    inp = scene.get("input")
    s["input"] = None
    if inp is not None:
        if not isinstance(inp, str):
            raise RenderError("scene field 'input' must be a path string")
        s["input"] = os.path.join(os.path.dirname(os.path.abspath(path)), inp)
    return s


def build_patch(s, have_input):
    """Return the text of the render patch.

    At loadbang, in this order (a [trigger] fires right to left):
      read input into tables -> model messages -> dsp 1 -> bang tabplay~s and
      tabwrite~s -> start the end-of-render delay.
    The bangs happen at the same logical time as "dsp 1", before the first
    DSP tick, so tabplay~, pmpd~ and tabwrite~ all start on sample 0 of block 0.
    """
    objs = []   # lines without the "#X " prefix and trailing ";"
    conns = []

    def add(text):
        objs.append(text)
        return len(objs) - 1

    def conn(a, outlet, b, inlet):
        conns.append(f"connect {a} {outlet} {b} {inlet}")

    nin, nout, n = s["inlets"], s["outlets"], s["samples"]
    # Wait for the whole recording plus a few blocks of slack (logical time).
    wait_ms = (n + 64 * 8) * 1000.0 / s["rate"]

    lb = add("obj 10 10 loadbang")
    trig = add("obj 10 40 t b b b b b")
    conn(lb, 0, trig, 0)

    pmpd = add(f"obj 10 300 pmpd~ {nin} {nout} {s['loops']}")

    # 1. input
    players = []
    if have_input:
        names = " ".join(f"mssin{i}" for i in range(nin))
        maxsize = max(n, s["input_frames"]) + 1024
        rd = add(f"msg 400 70 read -resize -maxsize {maxsize} in.wav {names}")
        sf = add("obj 400 100 soundfiler")
        conn(trig, 4, rd, 0)
        conn(rd, 0, sf, 0)
        for i in range(nin):
            add(f"obj 400 {130 + 30 * i} table mssin{i}")
            p = add(f"obj {10 + 120 * i} 250 tabplay~ mssin{i}")
            conn(p, 0, pmpd, i)
            players.append(p)

    # 2. model messages, one message box, comma-separated, wrapped for readability
    if s["messages"]:
        body = " \\,\n".join(" ".join(m) for m in s["messages"])
        mb = add(f"msg 10 70 {body}")
        conn(trig, 3, mb, 0)
        conn(mb, 0, pmpd, 0)

    # 3. dsp on
    dsp = add("msg 10 100 \\; pd dsp 1")
    conn(trig, 2, dsp, 0)

    # 4. start players and recorders (bang outlet 1)
    for p in players:
        conn(trig, 1, p, 0)
    outnames = []
    for j in range(nout):
        name = f"mssout{j}"
        outnames.append(name)
        add(f"obj 600 {130 + 30 * j} table {name} {n}")
        w = add(f"obj {10 + 120 * j} 350 tabwrite~ {name}")
        conn(pmpd, j, w, 0)
        conn(trig, 1, w, 0)

    # 5. after the recording: write, then quit
    dl = add(f"obj 200 40 delay {wait_ms!r}")
    conn(trig, 0, dl, 0)
    wr = add(f"msg 200 130 write -wave -bytes 4 -rate {s['rate']} out.wav {' '.join(outnames)}")
    sfw = add("obj 200 160 soundfiler")
    # [t b b] so "write" finishes before "pd quit" (right outlet first).
    t2 = add("obj 200 70 t b b")
    quit_ = add("msg 200 190 \\; pd dsp 0 \\; pd quit")
    conn(dl, 0, t2, 0)
    conn(t2, 1, wr, 0)
    conn(wr, 0, sfw, 0)
    conn(t2, 0, quit_, 0)

    lines = ["#N canvas 0 0 900 600 12;"]
    lines += [f"#X {o};" for o in objs]
    lines += [f"#X {c};" for c in conns]
    return "\n".join(lines) + "\n"


def check_input(s):
    """Validate the input WAV against the scene before anything is started."""
    h = read_wav_header(s["input"])
    if h["fmt"] != WAVE_FORMAT_IEEE_FLOAT or h["bits"] != 32:
        raise RenderError(f"input {s['input']} must be float32 WAV "
                          f"(got format tag {h['fmt']}, {h['bits']} bit)")
    if h["channels"] != s["inlets"]:
        raise RenderError(f"input {s['input']} has {h['channels']} channels, "
                          f"scene has {s['inlets']} inlets")
    if h["rate"] != s["rate"]:
        warn(f"input rate {h['rate']} != scene rate {s['rate']}")
    if h["frames"] < s["samples"]:
        warn(f"input has {h['frames']} frames < {s['samples']} samples; the rest is zero")
    s["input_frames"] = h["frames"]


def warn_quirks(s):
    """Warn about scenes that hit known pmpd~ 0.9 bugs (docs/pmpd-behaviour.md
    §differences)."""
    count = 0
    for m in s["messages"]:
        if m[0] == "reset":
            count = 0
        elif m[0] == "mass":
            if count == 0 and len(m) > 1 and _num(m[1]) > 0:
                warn("mass 0 has M > 0 but never moves in pmpd~ 0.9 "
                     "(use a fixed dummy 'mass 0 0' first)")
            count += 1


def run_pd(tmp, s, out_path):
    """Write the patch into tmp, run Pd on it, convert its output to out_path."""
    have_input = s["input"] is not None
    if have_input:
        # Copy next to the patch so no path ever needs Pd escaping.
        shutil.copyfile(s["input"], os.path.join(tmp, "in.wav"))
    patch = os.path.join(tmp, "render.pd")
    with open(patch, "w") as f:
        f.write(build_patch(s, have_input))

    # -batch: no audio device, the scheduler runs DSP as fast as it can and
    # logical time advances by one block per tick. -nrt avoids the realtime
    # watchdog, -noprefs keeps user settings (paths, audio API) out.
    cmd = [PD, "-nogui", "-batch", "-noprefs", "-nrt", "-stderr", "-noaudio", "-nomidi",
           "-r", str(s["rate"]), "-path", PMPD_PATH, "-open", patch]
    # Cost ~ samples * loops * model size; Pd does ~1e8 element-steps/s.
    work = s["samples"] * s["loops"] * (len(s["messages"]) + 1)
    timeout = float(os.environ.get("MSS_PD_TIMEOUT", 60 + work / 1e7))
    try:
        # Own session, so a hung Pd is killed together with anything it spawned
        # (e.g. pd-watchdog) and nothing is left running.
        proc = subprocess.Popen(cmd, cwd=tmp, stdin=subprocess.DEVNULL,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True, start_new_session=True)
    except OSError as e:
        raise RenderError(f"cannot run Pd ({PD}): {e}")
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        raise RenderError(f"Pd did not finish within {timeout:.0f} s "
                          f"(set MSS_PD_TIMEOUT to change); command: {' '.join(cmd)}")

    log = [ln for ln in (out + err).splitlines()
           if ln.strip() and not PD_NOISE_RE.search(ln)]
    if proc.returncode != 0 or any(PD_ERROR_RE.search(ln) for ln in log):
        raise RenderError(f"Pd failed (rc={proc.returncode}):\n" + "\n".join(log))
    for ln in log:
        print(f"pd: {ln}", file=sys.stderr)

    out_tmp = os.path.join(tmp, "out.wav")
    if not os.path.exists(out_tmp):
        raise RenderError("Pd exited without writing out.wav")
    ch, _, data = read_wav_float32(out_tmp)
    if ch != s["outlets"] or any(len(c) != s["samples"] for c in data):
        raise RenderError(f"Pd output has {ch} channels x {len(data[0]) if data else 0} "
                          f"frames, expected {s['outlets']} x {s['samples']}")
    # Rewrite as a canonical float WAV (Pd's header layout is not our contract).
    write_wav_float32(out_path, s["rate"], data)


def render(scene_path, out_path):
    s = load_scene(scene_path)
    if s["input"] is not None:
        check_input(s)
    warn_quirks(s)
    tmp = tempfile.mkdtemp(prefix="pmpd_render_")
    try:
        run_pd(tmp, s, out_path)
    except RenderError as e:
        # Keep the generated patch for debugging (open it in Pd to inspect).
        raise RenderError(f"{e}\n(patch kept in {tmp})")
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    shutil.rmtree(tmp, ignore_errors=True)


def _num(atom):
    try:
        return float(atom)
    except ValueError:
        return 0.0


def warn(msg):
    print(f"pmpd_render: warning: {msg}", file=sys.stderr)


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip().split("\n\n")[1], file=sys.stderr)
        return 2
    try:
        render(argv[1], argv[2])
    except RenderError as e:
        print(f"pmpd_render: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
