#!/usr/bin/env python3
"""bin/mss-pmpd --control: pmpd / pmpd2d / pmpd3d scenes rendered step by step (issue 17
item 5), checked against values derived from pmpd's source and from closed forms, not
from MSS:

  - a free mass under a constant force, pmpd's bang (pmpd_core.c, pmpd2d_core.c: masses
    first, v += F/M, x += v, then the force accumulator restarts): a `force` message after
    bang k acts at bang k + 1, so with F sent at STEP 0 and after every bang,
    v_n = n F/M and x_n = x0 + F/M n (n + 1) / 2, exactly (F/M a power of 2); the force
    read after bang n is F (the script's message of that step) and 0 after the last;
  - a released spring pair (a fixed mass, a mobile one at distance 1, a control link with
    rest length 0): the mobile mass's position after bang k is pmpd~'s output sample
    k - 2 (docs/pmpd-scenarios.md §S13), cos(w (k - 1) + w/2) / cos(w/2) with
    cos w = 1 - K/2M (§S1); bang 1 moves nothing;
  - the form of the outputs: massInfo as pmpd writes it (i Id mobile M D2 x.. v.. f..),
    testMass one message per passing mass (pmpd2d: from the last index down), the script
    messages' own outputs not recorded, an Id and group names in the script;
  - a bad scene fails with a message (exit status not 0).
in 1D, 2D and 3D. usage: check_control.py   (MSS_BUILD_DIR: the CMake build folder)
"""
import json
import math
import os
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
TMP = tempfile.mkdtemp(prefix="mss-pmpd-control-")
failures = []
OBJECTS = {1: "pmpd", 2: "pmpd2d", 3: "pmpd3d"}
AXES = "XYZ"


def render(name, scene):
    path = os.path.join(TMP, name + ".json")
    json.dump(scene, open(path, "w"))
    out = os.path.join(TMP, name + ".out.json")
    r = subprocess.run([os.path.join(SOURCE, "bin", "mss-pmpd"), "--control", path, out],
                       capture_output=True, text=True)
    log = r.stdout + r.stderr
    if r.returncode != 0:
        return r.returncode, log, None
    return 0, log, json.load(open(out))["steps"]


def check(name, ok, text):
    if not ok:
        failures.append("%s: %s" % (name, text))


def near(a, b, tol):
    return abs(a - b) <= tol


def free_mass(dim):
    name = "free_mass_%dd" % dim
    n, mass, force, axis = 12, 4.0, 1.0, dim - 1
    x0 = [0.5] * dim
    sel = "force" + AXES[axis]
    script = [[0, ["mass", "ball", 1, mass] + x0], [0, [sel, "ball", force]]]
    script += [[s, [sel, 0, force]] for s in range(1, n)]
    rc, log, steps = render(name, {"object": OBJECTS[dim], "steps": n, "script": script,
                                   "record": [["massInfo", 0]]})
    if rc:
        failures.append("%s: exit %d\n%s" % (name, rc, log[-1500:]))
        return
    check(name, len(steps) == n, "%d steps, not %d" % (len(steps), n))
    worst = 0.0
    for k, lines in enumerate(steps, start=1):
        check(name, len(lines) == 1, "step %d: %d outputs" % (k, len(lines)))
        out = lines[0]
        check(name, out[:7] == [0, "massInfo", 0, "ball", 1, mass, 0], "step %d: %r" % (k, out[:7]))
        pos, vel, frc = out[7:7 + dim], out[7 + dim:7 + 2 * dim], out[7 + 2 * dim:7 + 3 * dim]
        a = force / mass
        want_x = [x0[i] + (a * k * (k + 1) / 2 if i == axis else 0) for i in range(dim)]
        want_v = [a * k if i == axis else 0 for i in range(dim)]
        want_f = [(force if k < n else 0) if i == axis else 0 for i in range(dim)]
        for got, want in ((pos, want_x), (vel, want_v), (frc, want_f)):
            for g, w in zip(got, want):
                worst = max(worst, abs(g - w))
    check(name, worst == 0, "max error %g (exact expected)" % worst)
    print("%s: %d steps, max error %g" % (name, n, worst))


def spring_pair(dim):
    name = "spring_pair_%dd" % dim
    n, k_stiff = 300, 0.1
    w = math.acos(1 - k_stiff / 2)
    axis = dim - 1
    at = [0.0] * dim
    one = [1.0 if i == axis else 0.0 for i in range(dim)]
    script = [[0, ["mass", "fix", 0, 1] + at], [0, ["mass", "bob", 1, 1] + one],
              [0, ["link", "spring", 1, 0, k_stiff, 0]], [0, ["setXL", "spring", 0]]]
    rc, log, steps = render(name, {"object": OBJECTS[dim], "steps": n, "script": script,
                                   "record": [["massInfo", 1]]})
    if rc:
        failures.append("%s: exit %d\n%s" % (name, rc, log[-1500:]))
        return
    worst = 0.0
    for k, lines in enumerate(steps, start=1):
        got = lines[0][7 + axis]
        want = 1.0 if k == 1 else math.cos(w * (k - 1) + w / 2) / math.cos(w / 2)
        worst = max(worst, abs(got - want))
    check(name, worst < 2e-5, "max error %g" % worst)
    print("%s: %d steps, max error %.3g" % (name, n, worst))


def state_setters(dim):
    # pmpd's state setters through the server, step by step (pmpd_set.c, pmpd_various.c):
    # setSpeed sets v; setFixed stops the mass keeping v and M; setMobile frees it; setPos
    # sets x and zeroes v and f; addPos adds to x; setForce replaces the force
    name = "state_setters_%dd" % dim
    A = AXES[dim - 1]
    script = [[0, ["mass", "m", 1, 2] + [0.0] * dim], [0, ["setSpeed" + A, 0, 1]],
              [2, ["setFixed", "m"]], [3, ["setMobile", 0]], [4, ["setPos" + A, "m", 10]],
              [5, ["addPos" + A, 0, -1]], [5, ["setForce" + A, 0, 4]]]
    rc, log, steps = render(name, {"object": OBJECTS[dim], "steps": 6, "script": script,
                                   "record": [["massInfo", 0]]})
    if rc:
        failures.append("%s: exit %d\n%s" % (name, rc, log[-1500:]))
        return
    # (mobile, x, v, f) on the last axis after each step's bang and script
    want = [(1, 1, 1, 0), (0, 2, 1, 0), (1, 2, 1, 0), (1, 10, 0, 0), (1, 9, 0, 4), (1, 11, 2, 0)]
    for k, (lines, w) in enumerate(zip(steps, want), start=1):
        out = lines[0]
        got = (out[4], out[7 + dim - 1], out[7 + 2 * dim - 1], out[7 + 3 * dim - 1])
        check(name, got == w and out[5] == 2, "step %d: (mobile, x, v, f) %r, M %r, expected %r" % (k, got, out[5], w))
    print("%s: checked" % name)


def outputs_form():
    name = "outputs_form"
    for dim in (1, 2, 3):
        script = [[0, ["mass", "a", 1, 1] + [0.0] * dim], [0, ["mass", "a", 1, 1] + [2.0] * dim],
                  [0, ["mass", "b", 0, 3] + [5.0] * dim],
                  [1, ["massPosMean"]], [2, ["posX", "a", 7]]]
        rc, log, steps = render("%s_%dd" % (name, dim), {
            "object": OBJECTS[dim], "steps": 2, "script": script,
            "record": [["testMass", "t", "posXSup", 1], ["massInfo", 2]]})
        if rc:
            failures.append("%s %dD: exit %d\n%s" % (name, dim, rc, log[-1500:]))
            continue
        # step 1: masses 1 and 2 have x >= 1 (pmpd2d reports from the last index down);
        # the script's massPosMean is not recorded
        order = [2, 1] if dim == 2 else [1, 2]
        want = [[0, "testMass", "t", i] for i in order]
        check(name, steps[0][:2] == want, "%dD step 1: %r" % (dim, steps[0]))
        info = steps[0][2]
        check(name, info[:7] == [0, "massInfo", 2, "b", 0, 3, 0] and info[7] == 5,
              "%dD massInfo of a fixed mass: %r" % (dim, info))
        # step 2: posX a 7 moved masses 0 and 1: all three pass
        check(name, sorted(l[3] for l in steps[1][:3]) == [0, 1, 2], "%dD step 2: %r" % (dim, steps[1]))
    print("%s: checked" % name)


def id_records():
    # massInfo Id: one output per mass of the Id, in index order (pmpd_massInfo's Id form)
    name = "massinfo_id"
    script = [[0, ["mass", "a", 1, 1, 0]], [0, ["mass", "b", 1, 1, 5]], [0, ["mass", "a", 0, 3, 2]]]
    rc, log, steps = render(name, {"object": "pmpd", "steps": 1, "script": script, "record": [["massInfo", "a"]]})
    if rc:
        failures.append("%s: exit %d\n%s" % (name, rc, log[-1500:]))
        return
    want = [[0, "massInfo", 0, "a", 1, 1, 0, 0, 0, 0], [0, "massInfo", 2, "a", 0, 3, 0, 2, 0, 0]]
    check(name, steps == [want], "got %r" % steps)
    print("%s: checked" % name)


def structure(dim):
    # pmpd's delMass / delLink through the server, step by step (pmpd2d_core.c,
    # pmpd3d_core.c: the links with an end at the mass go, the later masses and links move
    # down one place, in order). Fixed masses, so nothing moves; expected (x, Id) per mass
    # and (m1, m2, K) per link after each step, worked out by hand from pmpd's code.
    name = "structure_%dd" % dim
    ids = ["a", "a", "b", "b", "c"]
    script = [[0, ["mass", ids[i], 0, 1, float(i)] + [0.0] * (dim - 1)] for i in range(5)]
    script += [[0, ["link", "l", i, i + 1, 0.125 * (i + 1)]] for i in range(4)]
    script += [[0, ["link", "l2", 0, 4, 0.75]], [2, ["delMass", 2]], [3, ["delLink", 0]], [4, ["delMass", "b"]]]
    rc, log, steps = render(name, {"object": OBJECTS[dim], "steps": 4, "script": script,
                                   "record": [["massInfo"], ["linkInfo"]]})
    if rc:
        failures.append("%s: exit %d\n%s" % (name, rc, log[-1500:]))
        return
    want = [([(0, "a"), (1, "a"), (2, "b"), (3, "b"), (4, "c")],
             [(0, 1, 0.125), (1, 2, 0.25), (2, 3, 0.375), (3, 4, 0.5), (0, 4, 0.75)]),
            ([(0, "a"), (1, "a"), (3, "b"), (4, "c")], [(0, 1, 0.125), (2, 3, 0.5), (0, 3, 0.75)]),
            ([(0, "a"), (1, "a"), (3, "b"), (4, "c")], [(2, 3, 0.5), (0, 3, 0.75)]),
            ([(0, "a"), (1, "a"), (4, "c")], [(0, 2, 0.75)])]
    for k, (lines, (masses, links)) in enumerate(zip(steps, want), start=1):
        got_m = [(l[7], l[3]) for l in lines if l[1] == "massInfo"]
        got_l = [(l[6], l[7], l[8]) for l in lines if l[1] == "linkInfo"]
        check(name, [l[2] for l in lines if l[1] == "massInfo"] == list(range(len(masses))),
              "step %d: mass indices %r" % (k, [l[2] for l in lines if l[1] == "massInfo"]))
        check(name, got_m == masses, "step %d: masses (x, Id) %r, expected %r" % (k, got_m, masses))
        check(name, got_l == links, "step %d: links (m1, m2, K) %r, expected %r" % (k, got_l, links))
    print("%s: checked" % name)


def addl_table(dim):
    # pmpd's table form of addL (pmpd_addL, pmpd2d_addL, pmpd3d_addL): `addL Id array K`:
    # the links of the Id in index order, the n-th L += K * array[n], until the array ends;
    # `addL offset array` (pmpd2d's): links offset, offset + 1 ... L += array[i], until the
    # array or the links end. Fixed masses (nothing moves): L0 (linkInfo's 12th atom)
    # after step 2 minus after step 1 is what the table added.
    name = "addl_table_%dd" % dim
    ids = ["l", "m", "l", "l", "m"]
    script = [[0, ["mass", "a", 0, 1, float(i)] + [0.0] * (dim - 1)] for i in range(6)]
    script += [[0, ["link", ids[i], i, i + 1, 0.5, 0]] for i in range(5)]
    script += [[2, ["addL", "l", [0.5, 0.25], 2]], [3, ["addL", 3, [0.125, 0.375, 7]]]]
    rc, log, steps = render(name, {"object": OBJECTS[dim], "steps": 3, "script": script, "record": [["linkInfo"]]})
    if rc:
        failures.append("%s: exit %d\n%s" % (name, rc, log[-1500:]))
        return
    l0 = [[l[11] for l in lines if l[1] == "linkInfo"] for lines in steps]
    added = [[b - a for a, b in zip(l0[k], l0[k + 1])] for k in (0, 1)]
    check(name, added[0] == [1.0, 0.0, 0.5, 0.0, 0.0], "addL l [0.5, 0.25] 2 added %r" % added[0])
    check(name, added[1] == [0.0, 0.0, 0.0, 0.125, 0.375], "addL 3 [0.125, 0.375, 7] added %r" % added[1])
    print("%s: checked" % name)


def refusals():
    cases = [("bad_object", {"object": "pmpd4d", "steps": 1}, "object"),
             ("bad_number", {"object": "pmpd", "steps": 1, "script": [[0, ["mass", "a", 1, "lourd", 0]]]},
              "argument 3 (M)"),
             ("not_recordable", {"object": "pmpd", "steps": 1, "script": [[0, ["mass", "a", 1, 1, 0]]],
                                 "record": [["setK", 0, 1]]}, "setK"),
             ("step_beyond", {"object": "pmpd", "steps": 1, "script": [[2, ["mass", "a", 1, 1, 0]]]}, "STEP")]
    for name, scene, word in cases:
        rc, log, _ = render(name, scene)
        line = next((l for l in log.splitlines() if l.startswith("mss-pmpd:")), "")
        print("%s: exit %d: %s" % (name, rc, line))
        check(name, rc != 0, "exit status 0")
        check(name, word in line, "no %r in %r" % (word, line))


def main():
    for dim in (1, 2, 3):
        free_mass(dim)
        spring_pair(dim)
        state_setters(dim)
        structure(dim)
        addl_table(dim)
    outputs_form()
    id_records()
    refusals()
    if failures:
        raise SystemExit("FAILED:\n" + "\n".join(failures))
    print("all passed")


if __name__ == "__main__":
    main()
