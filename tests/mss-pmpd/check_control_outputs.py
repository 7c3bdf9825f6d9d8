#!/usr/bin/env python3
"""bin/mss-pmpd --control: pmpd's output families recorded with pmpd's outlet and
selector (issue 17 items 2 and 5), in 1D, 2D and 3D. Expected values from closed forms:
two fixed masses of Id a at P0, P1 and a mobile mass b (M 4) at P2 pushed by a force of 1
on the last axis, sent at STEP 0 and after every bang (pmpd's bang: v += F/M, x += v, then
the force restarts), so after bang k: v = k/4, x = P2 + k (k + 1) / 8 on that axis, the
force read back 1 (0 after the last bang). Two control links (K 0: no force): a 0 -> 1 and
r 2 -> 0. Each recorded output is computed here from these (pmpd_list.c: linkLengthL is
m2 - m1, linkPos the middle; pmpd_get.c: massForce i -> Id i f..; get massesSpeeds i ->
massesSpeedsNo i v..; pmpd_stat.c: means per axis then of the norm; massDistance i j ->
i j xi - xj.. |xi - xj|).
usage: check_control_outputs.py   (MSS_BUILD_DIR: the CMake build folder)
"""
import json
import math
import os
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
TMP = tempfile.mkdtemp(prefix="mss-pmpd-outputs-")
OBJECTS = {1: "pmpd", 2: "pmpd2d", 3: "pmpd3d"}
AXES = "XYZ"
failures = []


def render(name, scene):
    path = os.path.join(TMP, name + ".json")
    json.dump(scene, open(path, "w"))
    out = os.path.join(TMP, name + ".out.json")
    r = subprocess.run([os.path.join(SOURCE, "bin", "mss-pmpd"), "--control", path, out],
                       capture_output=True, text=True)
    if r.returncode != 0:
        return r.returncode, r.stdout + r.stderr, None
    return 0, "", json.load(open(out))["steps"]


def same(got, want):
    """Outlet and selector equal, atoms equal (numbers within 1e-6 relative)."""
    if len(got) != len(want):
        return False
    for g, w in zip(got, want):
        if isinstance(w, str) or isinstance(g, str):
            if g != w:
                return False
        elif abs(g - w) > 1e-6 * max(1.0, abs(w)):
            return False
    return True


def norm(v):
    return math.sqrt(sum(x * x for x in v))


def outputs(dim):
    name = "outputs_%dd" % dim
    n, force, mass = 6, 1.0, 4.0
    last = dim - 1
    A = AXES[last]
    P = [[1.0, 2.0, -3.0][:dim], [3.0, -1.0, 0.5][:dim], [5.0, 5.0, 2.0][:dim]]
    script = [[0, ["mass", "a", 0, 1] + P[0]], [0, ["mass", "a", 0, 1] + P[1]], [0, ["mass", "b", 1, mass] + P[2]],
              [0, ["link", "l", 0, 1, 0, 0]], [0, ["link", "r", 2, 0, 0, 0]], [0, ["force" + A, "b", force]]]
    script += [[s, ["force" + A, 2, force]] for s in range(1, n)]
    record = [["massPosXL"], ["massPos%sL" % A, "b"], ["massSpeedL"], ["linkLengthL"], ["massesPosMean"],
              ["massNumber", "a"], ["massForce", 2], ["get", "massesSpeeds", 2], ["massDistance", 2, 0],
              ["linkPos", "r"], ["massDistance", 2, "a"]]
    if dim > 1:
        record.append(["linkPosSpeedNormL"])
    rc, log, steps = render(name, {"object": OBJECTS[dim], "steps": n, "script": script, "record": record})
    if rc:
        failures.append("%s: exit %d\n%s" % (name, rc, log[-2000:]))
        return
    if len(steps) != n:
        failures.append("%s: %d steps, not %d" % (name, len(steps), n))
        return
    a = force / mass
    for k, lines in enumerate(steps, start=1):
        pos = [list(p) for p in P]
        pos[2][last] += a * k * (k + 1) / 2
        vel = [[0.0] * dim for _ in range(3)]
        vel[2][last] = a * k
        frc = [0.0] * dim
        frc[last] = force if k < n else 0.0
        length = [[pos[1][i] - pos[0][i] for i in range(dim)], [pos[0][i] - pos[2][i] for i in range(dim)]]
        mean = [sum(p[i] for p in pos) / 3 for i in range(dim)]
        if dim > 1:
            mean.append(sum(norm(p) for p in pos) / 3)
        d = [pos[2][i] - pos[0][i] for i in range(dim)]
        want = [
            [0, "massPosXL"] + [p[0] for p in pos],
            [0, "massPos%sL" % A, pos[2][last]],
            [0, "massSpeedL"] + [x for v in vel for x in v],
            [0, "linkLengthL"] + [x for v in length for x in v],
            [0, "massesPosMean"] + mean,
            [0, "massNumber", 2],
            [0, "massForce", "b", 2] + frc,
            [0, "massesSpeedsNo", 2] + vel[2],
            [0, "pmpd2d_distance" if dim == 2 else "distance", 2, 0] + d + ([norm(d)] if dim > 1 else []),
            [0, "linkPos", "r", 1] + [(pos[2][i] + pos[0][i]) / 2 for i in range(dim)],
        ]
        # massDistance 2 a: mass 2 with every mass of a (pmpd2d_various.c's float-Id form)
        sel = "pmpd2d_distance" if dim == 2 else "distance"
        for j in (0, 1):
            dj = [pos[2][i] - pos[j][i] for i in range(dim)]
            want.append([0, sel, 2, j] + dj + ([norm(dj)] if dim > 1 else []))
        if dim > 1:
            mids = [[(vel[0][i] + vel[1][i]) / 2 for i in range(dim)], [(vel[2][i] + vel[0][i]) / 2 for i in range(dim)]]
            want.append([0, "linkPosSpeedNormL"] + [norm(m) for m in mids])
        if len(lines) != len(want):
            failures.append("%s step %d: %d outputs, expected %d: %r" % (name, k, len(lines), len(want), lines))
            continue
        for g, w in zip(lines, want):
            if not same(g, w):
                failures.append("%s step %d: got %r, expected %r" % (name, k, g, w))
    print("%s: %d steps checked" % (name, n))


def split_list():
    # 700 masses: massPosXL is 700 values, more than one reply (254): put back together
    name = "split_list"
    script = [[0, ["mass", "m", 0, 1, i * 0.5]] for i in range(700)]
    rc, log, steps = render(name, {"object": "pmpd", "steps": 1, "script": script, "record": [["massPosXL"]]})
    if rc:
        failures.append("%s: exit %d\n%s" % (name, rc, log[-2000:]))
        return
    want = [[0, "massPosXL"] + [i * 0.5 for i in range(700)]]
    if steps != [want]:
        failures.append("%s: got %d outputs of %r values" % (name, len(steps[0]), [len(l) for l in steps[0]]))
    print("%s: checked" % name)


def main():
    for dim in (1, 2, 3):
        outputs(dim)
    split_list()
    if failures:
        raise SystemExit("FAILED:\n" + "\n".join(failures))
    print("all passed")


if __name__ == "__main__":
    main()
