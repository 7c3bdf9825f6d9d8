#!/usr/bin/env python3
"""Server-level faults in NRT (tests/faults/faults_score.scd writes the two scores).
The faulty score plays a sine and a valid MSS1D beside synths fed malformed, wrong-size,
out-of-range, missing, freed and replaced Buffers, models too big for the real-time
pool, infinite and NaN inputs (a NaN made at run time on a bus, controls set to NaN or
1e30), bad unit commands, for every UGen family (MSSScan, MSSShapeWriter and MSSModal with
their trajectory, excitation, shape and modes Buffers, and the mssModes BufGen given bad
models and absurd arguments, included). Checks:
  - the server renders the whole score (it keeps running) and posts each clear error,
    once per fault (no per-sample flood);
  - channel 0 (the sine plus every muted faulty synth) is sample-exact the clean score's
    channel 0, which is the sine (compared with sin() computed here);
  - channel 1 (the valid MSS1D given bad unit commands, its model Buffer freed while it
    plays) is sample-exact the clean score's channel 1, and sounds;
  - channel 2 (synths whose Buffers are freed and replaced while they play, and a synth
    made after every failure) is finite and sounds after the failures.
usage: check_faults.py [--server scsynth|supernova] [--valgrind]
  --valgrind runs the faulty score under valgrind memcheck; any error fails the test. No
  suppression is needed (Debian's scsynth 3.13 and libc run clean). Memcheck sees the
  plugins' heap use and every read of uninitialised or freed memory outside the server's
  real-time pool; inside the pool (one block to valgrind) overruns are the fuzzers' and
  ASan's job (tests/fuzz).
"""
import argparse
import math
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools"))
from wavio import read_wav  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
BUILD = os.environ.get("MSS_BUILD_DIR", os.path.join(SOURCE, "build"))
RATE = 48000

# (what, substring of the server's post, how many times)
EXPECTED = [
    ("malformed Buffer", "MSS1D: buffer 1: buffer does not hold an MSS model (bad magic number 1234)", 1),
    ("wrong-size Buffer", "buffer 2: model needs 105 floats but the buffer holds only 30", 1),
    ("out-of-range index in a Buffer", "link 0 connects masses 99 and 1, but the model has 2 masses", 1),
    ("model of another dimension", "MSS2D: buffer 0 holds a 1D model; play it with MSS1D", 1),
    ("unallocated Buffer", "MSS3D: buffer 900: not allocated", 1),
    ("no such Buffer", "MSS1D: model buffer 5000 does not exist", 1),
    ("negative Buffer number", "MSS1D: model buffer -1 does not exist", 1),
    ("infinite input, NaN on a bus, NaN control", "MSS1D: the model diverged (non-finite state); output muted", 3),
    ("command index out of range", "setK: no link at index 999 (the model has 6)", 1),
    ("negative command index", "setK: no link at index -1", 1),
    ("fractional command index", "setK: no link at index 0.5", 1),
    ("non-finite command arguments", "arguments must be finite numbers", 5),  # 4 + setFixed below
    ("mass index out of range", "setM: no mass at index 1e+09", 1),
    ("axis the model lacks", "posY: a 1D model has no Y axis", 1),
    ("link to a missing mass", "link: masses 0 and 99 must be < 7", 1),
    ("missing outlet", "outPos: no outlet 7", 1),
    ("missing inlet", "inForce: no inlet 0", 1),
    ("missing NLlink", "setNLK: no NLlink at index 0", 1),
    ("too few arguments", "min: needs 1 value(s), one per axis", 1),
    ("symbol argument", "setK ignored: arguments must be numbers", 1),
    ("command to a synth without a model", "setK ignored: no model is loaded", 1),
    ("reload without memory", "reload ignored: the UGen has no memory", 1),
    ("reload of a freed Buffer", "MSS2D: reload failed: model buffer 4 is not allocated", 1),
    ("reload of a replaced, too small Buffer", "MSS2D: reload failed: model buffer too small (4 floats)", 1),
    ("reload of a replaced Buffer of another dimension", "MSS3D: reload failed: model is 1D but this UGen is 3D", 1),
    # xlinks, interactors, queries (bad unit commands to the valid MSS1D; a table freed while playing)
    ("xlink: a table that is no buffer number", "MSS1D: tabLink: 0.5 is not a buffer number", 1),
    ("a refused tabLink adds no table", "table buffer 5 ", 0),
    ("xlink: a missing mass", "MSS1D: pmpdLink: masses 0 and 99 must be distinct", 1),
    ("xlink: no such xlink", "MSS1D: setXK: no xlink at index 9", 1),
    ("interactor: no such interactor", "MSS1D: setInter: no interactor 5", 1),
    ("interactor: a missing mass", "MSS1D: iAmbient: no mass at index 7", 1),
    ("query: a condition code beyond int", "MSS1D: testMass: unknown condition code 1e+30", 1),
    ("query: an unknown condition", "MSS1D: testLink: unknown condition code 99", 1),
    ("state setter: a missing mass", "MSS1D: setPosX: no mass at index 7", 1),
    ("state setter: NaN (one of the 5 above)", "MSS1D: setFixed: arguments must be finite numbers", 1),
    ("state setter: too few values", "MSS1D: setSpeed: needs the mass and 1 value(s)", 1),
    ("setPow: no such xlink", "MSS1D: setPow: no xlink at index 9", 1),
    ("old bound spelling: an axis the model lacks", "MSS1D: Ymin: a 1D model has no Y axis", 1),
    ("table Buffer freed while playing", "MSS1D: table buffer 24 is missing or empty: its table link reads the "
     "identity", 1),
    # MSSScan, MSSShapeWriter
    ("scan: malformed Buffer", "MSSScan: buffer 1: buffer does not hold an MSS model (bad magic number 1234); "
     "the UGen plays silence", 1),
    ("scan: a 2D model", "MSSScan: buffer 4 holds a 2D model; scanning reads 1D models", 1),
    ("scan: unallocated Buffer", "MSSScan: model buffer 900 is not allocated; the UGen plays silence", 1),
    ("scan: no such Buffer", "MSSScan: model buffer 5000 does not exist; the UGen plays silence", 1),
    ("scan: no trajectory Buffer", "MSSScan: trajectory buffer 901 does not exist or holds fewer than 2 frames", 1),
    ("scan: trajectory indices out of range", "MSSScan: trajectory buffer 22 holds an index that is not an element", 1),
    ("scan: trajectory Buffer freed while playing", "MSSScan: trajectory buffer 17 holds an index that is not an "
     "element of the model (or is gone)", 1),
    ("scan: reload of a freed Buffer", "MSSScan: reload failed: model buffer 10 is not allocated", 1),
    ("scan: reload of a model of another size", "MSSScan: reload failed: the model has 8 masses and 8 links, the "
     "UGen was built for 16 and 16; rebuild the Synth", 1),
    ("shape writer without its Buffer", "MSSShapeWriter: shape buffer 902 does not exist or is not allocated", 1),
    ("shape Buffer freed while writing", "MSSShapeWriter: shape buffer 19 does not exist or is not allocated", 1),
    # MSSModal, mssModes
    ("modal: a Buffer without modes", "MSSModal: buffer 1: buffer does not hold MSS modes", 1),
    ("modal: no such Buffer", "MSSModal: modes buffer 5000 does not exist", 1),
    ("modal: NaN input", "MSSModal: the model diverged (non-finite state); output muted", 1),
    ("mssModes: malformed model", "mssModes: buffer does not hold an MSS model (bad magic number 1234); "
     "no modes written", 1),
    ("mssModes: no model Buffer", "mssModes: model buffer 5000 does not exist or is not allocated; no modes written", 1),
    ("mssModes: steps per sample Inf, NaN", "mssModes: steps per sample must be a finite number >= 1", 2),
    ("mssModes: the good ones", "modes kept", 2),
    ("mssModes: beyond the size cap for non-classical damping",
     "mssModes: the model has 301 mobile degrees of freedom; the cap is 300 for non-classical damping ", 1),
    ("mssModes: a cap lowered by its argument", "mssModes: the model has 5 mobile degrees of freedom; the cap is 2 ", 1),
    ("mssImplicit: a factorisation beyond its cap", "mssImplicit: the implicit factorisation would take 4 "
     "multiply-adds (4 factor entries, 5 mobile masses, 6 linear links); the cap is 1 ", 1),
    ("implicit model without its refused factor", "MSS1D: buffer 29: the model has no implicit factor", 1),
]
# Not on supernova, which does not refuse an allocation beyond its -m pool (faults_score.scd).
POOL = [
    ("network beyond the real-time pool", "MSS1D: not enough real-time memory for the model", 2),
    ("string beyond the real-time pool", "MSSString: not enough real-time memory for 3000000 masses", 1),
    ("membrane beyond the real-time pool", "MSSMembrane: not enough real-time memory for 4000000 masses", 1),
]


# The server's own posts, cut out before matching. (supernova prints its own errors from
# another thread than the plugins' posts, into the middle of ours: its score leaves out the
# two commands it refuses itself, faults_score.scd.)
SERVER_POSTS = re.compile(r"  Next OSC bundle: [0-9.]+\n|nextOSCPacket [0-9.]+\n|can't find unit command: \w+\n"
                          r"|unit index \d+ out of range!\n|FAILURE IN SERVER /u_cmd [a-z ]+\n")


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def render(server, score, out, wrapper=(), channels=3):
    plugins = os.path.join(BUILD, "plugins") + ":/usr/lib/SuperCollider/plugins"
    cmd = list(wrapper) + [server, "-N", score, "_", out, str(RATE), "WAV", "float",
                           "-o", str(channels), "-i", "0", "-m", "8192", "-D", "0", "-U", plugins]
    result = run(cmd, timeout=900)
    log = result.stdout + result.stderr
    if result.returncode != 0 or not os.path.exists(out):
        sys.stdout.write(log[-6000:])
        raise SystemExit("FAILED: %s exited %d on %s" % (server, result.returncode, score))
    return read_wav(out), log


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--server", default=os.environ.get("MSS_SERVER", "scsynth"))
    parser.add_argument("--valgrind", action="store_true")
    args = parser.parse_args()
    tmp = tempfile.mkdtemp(prefix="mss-faults-")
    supernova = os.path.basename(args.server) == "supernova"
    made = run([os.path.join(SOURCE, "scripts", "sclang-run"), os.path.join(HERE, "faults_score.scd"), tmp]
               + (["supernova"] if supernova else []))
    expected = EXPECTED + ([] if supernova else POOL)
    if "scores written" not in made.stdout:
        sys.stdout.write(made.stdout[-4000:])
        raise SystemExit("FAILED: faults_score.scd wrote no scores")

    clean, _ = render(args.server, os.path.join(tmp, "clean.osc"), os.path.join(tmp, "clean.wav"))
    wrapper = ()
    if args.valgrind:
        # no leak check: scsynth exits without freeing what lives until the end
        wrapper = ("valgrind", "--tool=memcheck", "--error-exitcode=99", "--leak-check=no",
                   "--track-origins=yes", "--gen-suppressions=all")
    faults, log = render(args.server, os.path.join(tmp, "faults.osc"), os.path.join(tmp, "faults.wav"), wrapper)
    if args.valgrind:
        tail = [l for l in log.splitlines() if l.startswith("==")][-12:]
        print("\n".join(tail))

    failures = []
    frames = int(0.24 * RATE)  # supernova stops at the last event, scsynth a block later
    for channels, name in ((clean, "clean"), (faults, "faults")):
        if len(channels) != 3 or len(channels[0]) < frames:
            raise SystemExit("FAILED: the %s render is %d channels of %d frames, not 3 of >= %d"
                             % (name, len(channels), len(channels[0]), frames))
    sine_error = max(abs(clean[0][n] - 0.25 * math.sin(2 * math.pi * 440 * n / RATE)) for n in range(frames))
    if sine_error > 1e-4:
        failures.append("the clean channel 0 is not the sine (max error %g)" % sine_error)
    for ch, what in ((0, "the sine beside the faulty synths"), (1, "the valid MSS1D given bad commands")):
        diff = [n for n in range(frames) if faults[ch][n] != clean[ch][n]]
        if diff:
            n = diff[0]
            failures.append("%s differs from the clean score in %d samples (first %d: %r vs %r)"
                            % (what, len(diff), n, faults[ch][n], clean[ch][n]))
    if max(abs(x) for x in clean[1][:frames]) < 0.01:
        failures.append("the valid MSS1D is silent")
    if any(x != x or abs(x) == float("inf") for x in faults[2]):
        failures.append("channel 2 has non-finite samples")
    late = faults[2][int(0.17 * RATE):frames]
    if max(abs(x) for x in faults[2][:int(0.05 * RATE)]) < 1e-4 or max(abs(x) for x in late) < 1e-4:
        failures.append("channel 2 is silent where synths sound (before the faults, or after them)")
    ours = SERVER_POSTS.sub("", log)
    for what, text, count in expected:
        n = ours.count(text)
        if n != count:
            failures.append("%s: expected %d post(s) of %r, got %d" % (what, count, text, n))
    if failures:
        sys.stdout.write(log[-6000:])
        for f in failures:
            print("FAILED:", f)
        raise SystemExit(1)
    print("%s%s: survived %d faults, sine and valid synth sample-exact (sine error %.2g), every error posted once"
          % (args.server, " under valgrind" if args.valgrind else "", len(expected), sine_error))


if __name__ == "__main__":
    main()
