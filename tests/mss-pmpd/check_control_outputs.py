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
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_control import AXES, OBJECTS, failures, render  # noqa: E402  (the scene runner)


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


def long_answers():
    # 4,500 fixed masses at x_i = i / 4 - 1000 (exact in float), a control link between
    # neighbours: massPosXL is 4,500 values (the old fixed reply held 4064), linkPosXL
    # 4,499 middles (x_i + x_i+1) / 2, massInfo one output per mass, whole and in order.
    # (scenes are read with MSSJSON: sclang's parseJSON failed on larger ones, "grey count error")
    name = "long_answers"
    n = 4500
    script = [[0, ["mass", "m", 0, 1, i / 4 - 1000]] for i in range(n)]
    script += [[0, ["link", "l", i, i + 1, 0, 0]] for i in range(n - 1)]
    rc, log, steps = render(name, {"object": "pmpd", "steps": 1, "script": script,
                                   "record": [["massPosXL"], ["linkPosXL"], ["massInfo"]]})
    if rc:
        failures.append("%s: exit %d\n%s" % (name, rc, log[-2000:]))
        return
    x = [i / 4 - 1000 for i in range(n)]
    lines = steps[0]
    if len(lines) != 2 + n:
        failures.append("%s: %d outputs, expected %d" % (name, len(lines), 2 + n))
        return
    if lines[0] != [0, "massPosXL"] + x:
        failures.append("%s: massPosXL: %d values, first difference at %r" % (
            name, len(lines[0]) - 2, next((i for i, (g, w) in enumerate(zip(lines[0][2:], x)) if g != w), None)))
    if lines[1] != [0, "linkPosXL"] + [(x[i] + x[i + 1]) / 2 for i in range(n - 1)]:
        failures.append("%s: linkPosXL: %d values, not the middles" % (name, len(lines[1]) - 2))
    info = lines[2:]
    if [l[2] for l in info] != list(range(n)) or any(l[7] != x[l[2]] for l in info):
        failures.append("%s: massInfo: not one per mass in order at its position" % name)
    print("%s: %d masses checked" % (name, n))


def main():
    for dim in (1, 2, 3):
        outputs(dim)
    split_list()
    long_answers()
    if failures:
        raise SystemExit("FAILED:\n" + "\n".join(failures))
    print("all passed")


if __name__ == "__main__":
    main()
