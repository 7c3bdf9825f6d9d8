#!/usr/bin/env python3
"""Writes the seed corpus of the fuzz harnesses (tests/fuzz/corpus/<harness>/seed-*):
small valid inputs that reach deep into each harness, written field by field from the
layouts in plugins/engine/mss_model_format.hpp and mss_commands.hpp (independently of
MSSModel.sc). The fuzzer then mutates them. Run it again after a layout change.
usage: make_corpus.py [CORPUS_DIR]
"""
import os
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
COMMANDS = ["mass", "link", "NLlink", "inPos", "inPosX", "inPosY", "inPosZ", "inForce", "inForceX",
            "inForceY", "inForceZ", "outPos", "outPosX", "outPosY", "outPosZ", "outSpeed", "outSpeedX",
            "outSpeedY", "outSpeedZ", "pos", "posX", "posY", "posZ", "force", "forceX", "forceY", "forceZ",
            "float", "setK", "setD", "setL", "setLCurrent", "setM", "setDEnv", "setDEnvOffset", "setNLK",
            "setNLKPow", "setNLD", "setNLL", "setNLLMin", "setNLLMax", "setNLLCurrent", "min", "max", "minX",
            "maxX", "minY", "maxY", "minZ", "maxZ", "reset",
            "tabLink", "pmpdLink", "tLink", "hinge", "setXK", "setXD", "setXPow", "setXL", "setXLMin", "setXLMax",
            "setMorph", "setLKTab", "setLDTab", "setDOffset", "setFMax", "setCreep", "setPlastic", "setXLCurrent",
            "setActive", "setInactive", "setEnd1", "setEnd2", "setEnd", "setBreak", "setSpeedLimit", "setOverdamp",
            "gravity", "iAmbient", "iCircle", "iLine", "iSeg", "iSphere", "iPlane", "iCylinder", "iMatrix",
            "setInter", "closestMass", "grabMass", "testMass", "testLink", "massPosMean", "massPosStd",
            "massSpeedMean", "massSpeedStd", "massForceMean", "massForceStd", "linkLengthMean",
            "linkLengthStd", "massMin", "massMax", "testMassL", "testMassN", "testMassNumber", "testLinkL",
            "testLinkN", "testLinkNumber", "closestMassN", "massInfo", "linkInfo",
            "setPos", "setPosX", "setPosY", "setPosZ", "addPos", "addPosX", "addPosY", "addPosZ", "setSpeed",
            "setSpeedX", "setSpeedY", "setSpeedZ", "setForce", "setForceX", "setForceY", "setForceZ", "setFixed",
            "setMobile", "setPow", "Xmin", "Xmax", "Ymin", "Ymax", "Zmin", "Zmax",
            "delMass", "delLink", "addL", "setPosSpherical"]  # mss::kCommands, in order
BLOCK = 255  # any byte >= len(COMMANDS): one block of processing
FLOOD = 254  # then repeats / 4, a command and its arguments: that command 1 + 4 x byte times


def floats(values):
    return b"".join(struct.pack("<f", v) for v in values)


def value(v):
    """mss_fuzz::Input::value's encoding of v: a small integer or a 1/64 step."""
    if float(v).is_integer() and -16 <= v <= 111:
        return bytes([int(v) + 16])
    return bytes([128, int(round(v * 64)) + 128])


def model(dim, masses, links=(), nls=(), ins=(), outs=(), params=(), pbs=(), inlets=1, outlets=1, sections=(),
          scheme=0, substeps=0, precision=0, diverge=0):
    header = [7335, 1, dim, len(masses), len(links), len(nls), len(ins), len(outs), len(params), len(pbs),
              inlets, outlets, scheme, substeps, precision, diverge]
    body = [-1e6] * 3 + [1e6] * 3
    for M, x in masses:  # M, x[dim], v[dim], f[dim], DEnv, DEnvOffset
        body += [M] + list(x) + [0] * dim + [0] * dim + [0, 0]
    for r in list(links) + list(nls) + list(ins) + list(outs):
        body += list(r)
    body += list(params)
    for r in pbs:
        body += list(r)
    for kind, payload in sections:  # marker 7336 + kind, size, payload
        body += [7336 + kind, len(payload)] + list(payload)
    return floats(header + body)


def records(size, recs):
    """A record section's payload: the record size, then the records."""
    out = [size]
    for rec in recs:
        assert len(rec) == size
        out += list(rec)
    return out


def xlink(law, m1, m2, K, D, L0, lprev, dim, m3=-1, **kw):
    """An xlink record (mss_model_format.hpp field order) with pmpd's defaults."""
    r = [law, m1, m2, m3, K, D, 1, L0, -1e6 if dim == 1 else 0, 1e6, lprev, 1, 1, 0, 0] + [0] * 11 + [1]
    names = {"pow": 6, "lmin": 8, "lmax": 9, "p0": 11, "p1": 12, "doff": 15, "fmax": 16, "creep": 17,
             "plastic": 18, "blen": 19, "bforce": 20, "morph": 21, "kt": 22, "kc": 23, "dt": 24, "dc": 25}
    for k, v in kw.items():
        r[names[k]] = v
    return r


def interactor(kind, first, count, params, tx=-1, ty=-1):
    return [kind, first, count, tx, ty] + list(params) + [0] * (16 - len(params))


def readout_records(n_masses, n_links):
    """Readout records (mss_readout.hpp): a selection of every mass and one of every link,
    probes into outlets and slots, statistics (one over a test) and a test with a mask."""
    sel_m = [1, 4 + n_masses, 0, n_masses] + list(range(n_masses))
    sel_l = [1, 4 + n_links, 1, n_links] + list(range(n_links))
    probe = lambda sel, q, axis, outlet, slots: [2, 11, sel, q, axis, outlet, 1, 0, 0, 0, slots]
    stat = lambda sel, q, axis, outlet, kind, test, slots: [3, 13, sel, q, axis, outlet, 1, 0.5, 0, 0, kind, test,
                                                            slots]
    test = [4, 5 + 7, 0, 1, 1, 1, 3, 0, 0.001, 0, 0, 0]  # speed norm >= 0.001, as a mask
    return (sel_m + sel_l + probe(0, 0, 0, -1, 1) + probe(0, 3, 3, -1, 1) + probe(1, 19, 0, -1, 1) + test
            + stat(0, 5, 0, -1, 2, -1, 1) + stat(0, 4, 3, -1, 1, 0, 1) + stat(1, 20, 0, -1, 4, -1, 1))


def model_seeds():
    yield "string1d", bytes([0, 1, 1, 2]) + model(
        1, [(0, [0]), (1, [0.1]), (1, [0]), (0, [0])],
        links=[(0, 1, 0.1, 0.01, 0, 0), (1, 2, 0.1, 0.01, 0, 0), (2, 3, 0.1, 0.01, 0, 0)],
        ins=[(1, 0, 0, 1, 1)], outs=[(0, 0, 0, 2, 1), (1, 0, 1, 1, 1)], inlets=1, outlets=2)
    yield "nl2d_params", bytes([1, 2, 2, 2]) + model(
        2, [(0, [0, 0]), (1, [1, 0.5]), (2, [0.5, 1])],
        links=[(0, 1, 0.2, 0.01, 1, 1)],
        nls=[(1, 2, 0.1, 0.01, 1.5, 0.5, 0, 10, 0.7)],
        ins=[(0, 1, 1, 1, 0.5), (1, 0, 0, 2, 1)], outs=[(0, 0, 0, 1, 1), (2, 0, 1, 2, 1)],
        params=[0.3, 2], pbs=[(0, 3, 0, 1), (1, 0, 1, 0.5), (0, 6, 0, 2)], inlets=2, outlets=2)
    yield "mesh3d", bytes([2, 0, 1, 1]) + model(
        3, [(0, [0, 0, 0]), (1, [1, 0, 0]), (1, [0, 1, 0]), (1, [0, 0, 1])],
        links=[(0, 1, 0.1, 0.0, 1, 1), (1, 2, 0.1, 0.0, 1.4, 1.4), (2, 3, 0.1, 0, 1.4, 1.4),
               (3, 0, 0.1, 0.01, 1, 1)],
        nls=[(1, 3, 0.05, 0.001, 2, 1.4, 0.5, 3, 1.4)],
        ins=[(1, 2, 0, 3, 1)], outs=[(2, 0, 0, 1, 1)], params=[1], pbs=[(0, 11, 0, 3)])
    # sections: tables, xlinks (table with morph, power with a gate, hinge), mass extras,
    # options, interactors with their mass list, a readout
    yield "sections2d", bytes([1, 1, 1, 2]) + model(
        2, [(0, [0, 0]), (1, [0.3, 0.4]), (1, [-0.5, 0.2])],
        outs=[(0, 0, 0, 1, 1), (0, 1, 1, 2, 1)], params=[0.5], pbs=[(0, 18, 0, 1)], inlets=1, outlets=2,
        sections=[(1, records(1, [[0], [1], [2]])),
                  (2, records(27, [xlink(0, 0, 1, 0.7, 0.2, 0, 0.5, 2, morph=0.5, kt=0, kc=2, dt=2, dc=1),
                                   xlink(1, 1, 2, 0.05, 0.01, 0.3, 0.8, 2, lmax=2, creep=0.01, blen=5),
                                   xlink(3, 0, 1, 0.02, 0, 1, 1, 2, m3=2, lmin=-4, lmax=4)])),
                  (3, records(2, [[0, 0], [0.5, 0.1], [0, 0]])),
                  (4, records(4, [[0, -0.001, 0, 0]])),
                  (5, records(21, [interactor(0, 0, -1, [0, 0, 0.001, 0.001, 0, 0, 0.01, -1e6, -1e6, 0, 1e6, 1e6]),
                                   interactor(1, 0, 2, [0, 0, 1, 0.01, 1, 0, 0, 0, 1e6]),
                                   interactor(7, 0, 1, [0.01, -1, 1, -1, 1, 2, 2], tx=0, ty=1)])),
                  (6, records(1, [[1], [2]])),
                  (0, [1, 6, 0, 2, 1, 2, 2, 11, 0, 0, 0, -1, 1, 0, 0, 0, 1])])
    yield "contact1d_control", bytes([0, 2, 1, 1]) + model(
        1, [(0, [0]), (1, [0.5]), (1, [1])],
        links=[(0, 1, 0.01, 0, 0.5, 0.5)], outs=[(0, 0, 0, 2, 1)],
        sections=[(2, records(27, [xlink(1, 2, 1, 0.1, 0.01, 0.2, 0.5, 1, lmax=0.2, pow=1.5),
                                   xlink(4, 1, 2, 0.1, 0, 0, 0.5, 1, p0=0.2),
                                   xlink(5, 1, 2, 0, 0.1, 0, 0.5, 1, p0=0.1)])),
                  (4, records(4, [[-0.0001, 0, 0, 1]]))])
    yield "fields3d", bytes([2, 1, 0, 1]) + model(
        3, [(1, [0.1, 0, 0]), (1, [0, 0.2, 0]), (1, [0, 0, 0.3])], outs=[(2, 0, 0, 0, 1)],
        sections=[(5, records(21, [interactor(4, 0, -1, [0, 0, 0, 1, 0.01, 1, 0, 1e6]),
                                   interactor(5, 0, -1, [0, 0, 1, 0, 0, -0.5, 0.01, 1, -1e6, 1e6]),
                                   interactor(6, 0, -1, [0, 0, 1, 0, 0, 0, 0.5, 0.01, 1, 0.001, 1, -1, 1e6])])),
                  (2, records(27, [xlink(7, 0, 1, 0.1, 0.01, 0, 0.2, 3, fmax=0.01),
                                   xlink(6, 1, 2, 0.1, 0, 0, 0.3, 3, p0=1, p1=0.5),
                                   xlink(2, 0, 2, 0.1, 0, 0.2, 0.3, 3, p0=1, p1=0, bforce=0.5)]))])

    # double state (header field 14: 64), every scheme and divergence choice, with readout
    string = [(0, [0]), (1, [0.1]), (1, [0]), (1, [-0.05]), (0, [0])]
    string_links = [(i, i + 1, 0.1, 0.01, 0, 0) for i in range(4)]
    for scheme, diverge in ((0, 0), (1, 2), (2, 5)):
        yield "double1d_scheme%d_readout" % scheme, bytes([0, 1, 1, 2]) + model(
            1, string, links=string_links, nls=[(1, 3, 0.05, 0.001, 1.5, 0.1, -1, 1, 0)],
            ins=[(1, 0, 0, 1, 1)], outs=[(0, 0, 0, 2, 1)], inlets=1, outlets=2, scheme=scheme, substeps=2,
            precision=64, diverge=diverge, sections=[(0, readout_records(5, 4))])
    yield "double2d_readout", bytes([1, 0, 1, 1]) + model(
        2, [(0, [0, 0]), (1, [1, 0.5]), (1, [2, 0])], links=[(0, 1, 0.2, 0.01, 1, 1), (1, 2, 0.2, 0.01, 1, 1)],
        ins=[(1, 1, 0, 1, 1)], outs=[(0, 1, 0, 1, 1)], precision=64, sections=[(0, readout_records(3, 2))])
    yield "float3d_readout", bytes([2, 0, 1, 1]) + model(
        3, [(0, [0, 0, 0]), (1, [1, 0.5, 0.25]), (1, [0, 1, 0])],
        links=[(0, 1, 0.1, 0.01, 1, 1), (1, 2, 0.1, 0.01, 1, 1)],
        outs=[(0, 2, 0, 1, 1)], precision=32, sections=[(0, readout_records(3, 2))])


def commands(dim, cap, ctx, ops, double=False):
    out = bytes([dim - 1] + list(cap) + list(ctx) + [0x80 if double else 0])  # loops 1 (high bit: double)
    for op in ops:
        if op == "block":
            out += bytes([BLOCK]) + b"".join(value(v) for v in [0.5, -0.25, 1, 0, 0.125, 0, -1, 0.5])
            continue
        name, *args = op
        if name == "flood":
            quarter, name, *args = args
            out += bytes([FLOOD, quarter])
        out += bytes([COMMANDS.index(name), len(args)]) + b"".join(value(a) for a in args)
    return out


def command_seeds():
    axes = {1: ["X"], 2: ["X", "Y"], 3: ["X", "Y", "Z"]}
    for dim in (1, 2, 3):
        xs = [0.5] * dim
        ops = [("mass", 0, *xs, 0), ("mass", 1, *[0] * dim, 0), ("mass", 1, *[1] * dim, 0.01),
               ("link", 0, 1, 0.1, 0.01, 1), ("link", 1, 2, 0.2, 0, 0.5),
               ("NLlink", 0, 2, 0.1, 0.01, 2, 1, 0, 5), ("inForce", 0, 1, 1), ("inPos", 1, 0, 1),
               ("outPos", 0, 2, 1), ("outSpeed", 1, 1, 1), "block",
               ("setK", 0, 0.3), ("setD", 1, 0.02), ("setL", 0, 1.5), ("setLCurrent", 1, 0.5),
               ("setM", 2, 2), ("setNLK", 0, 0.2, 1.5), ("setNLKPow", 0, 3), ("setNLD", 0, 0.1),
               ("setNLL", 0, 0.5), ("setNLLMin", 0, 0.1), ("setNLLMax", 0, 4), ("setNLLCurrent", 0, 1),
               ("min", *[-2] * dim), ("max", *[2] * dim), "block"]
        for a in axes[dim]:
            ops += [("pos" + a, 1, 0.25), ("force" + a, 2, -0.5), ("min" + a, -1), ("max" + a, 1)]
        if dim == 1:
            ops += [("float", 0.125)]
        else:
            ops += [("setDEnv", 1, 0.01), ("setDEnvOffset", 1, 0.5)]
        ops += ["block", ("reset",), ("mass", 1, *xs, 0), "block"]
        yield "cmds%dd" % dim, commands(dim, [8, 8, 4, 4, 4], [2, 3], ops)
        yield "cmds%dd_double" % dim, commands(dim, [8, 8, 4, 4, 4], [2, 3], ops, double=True)
        # xlinks and their life, interactors, queries (capacities: xlinks as links, tables
        # and interactors as NLlinks)
        nl = [("mass", 0, *xs, 0), ("mass", 1, *[0] * dim, 0), ("mass", 1, *[1] * dim, 0.01),
              ("mass", 1, *[0.5] * dim, 0), ("link", 0, 1, 0.1, 0.01, 1),
              ("pmpdLink", 1, 2, 0.1, 0.01, 1.5, 0, 4), ("tabLink", 2, 3, 5, 1, -1, 1),
              ("tLink", 0, 3, 0.1, 0.01, 1), "block",
              ("setXK", 0, 0.2), ("setXD", 0, 0.02), ("setXPow", 0, 2), ("setXL", 0, 0.5), ("setXLMin", 0, -2),
              ("setXLMax", 0, 2), ("setMorph", 1, 0.5), ("setDOffset", 0, 0.1), ("setFMax", 0, 1),
              ("setCreep", 0, 0.01), ("setPlastic", 0, 0.5), ("setXLCurrent", 0), ("setBreak", 0, 3),
              ("setInactive", 2), ("setActive", 2), ("setEnd", 0, 1, 3), "block",
              ("setSpeedLimit", 1, 2), ("setOverdamp", 2, 0.1), ("gravity", *[-0.001] * dim),
              ("iAmbient", *[0.001] * dim), ("iCircle", 1, 0, 0, 1, 0.1), ("iLine", 2, 0, 0, 1, 0, 0.1),
              ("iSeg", 3, 0, 0, 1, 1, 0.1), ("iSphere", 1, 0, 0, 0, 1, 0.1), ("iPlane", 2, 0, 0, 0, 0, 1, 0, 0.1),
              ("iCylinder", 3, 0, 0, 1, 0, 0, 0, 0.5, 0.1), ("iMatrix", 1, 5, 1, 0, 1, 2, 2),
              ("setInter", 0, 2, 0.5), "block",
              ("closestMass", *[0.25] * dim), ("grabMass", *[0.5] * dim, 1), ("testMass", 0, 0, 0.1),
              ("testLink", 0, 0, 0.5), ("massPosMean",), ("massPosStd",), ("massSpeedMean",), ("massSpeedStd",),
              ("massForceMean",), ("massForceStd",), ("linkLengthMean",), ("linkLengthStd",), "block",
              ("testMassL", 1, 0, 1), ("testMassN", 2, 3, 1, 0), ("testMassNumber", 3, 0, 0),
              ("testLinkL", 4, 0, 1), ("testLinkN", 5, 1, 0, 1), ("testLinkNumber", 6, 5, 0),
              ("closestMassN", 3, *[0.25] * dim), ("massInfo", 2), ("massInfo",), ("linkInfo", 1), ("linkInfo",), "block",
              ("setPos", 1, *[0.25] * dim), ("setPosX", 2, 0.5), ("addPos", 3, *[0.125] * dim), ("addPosX", 1, -0.25),
              ("setSpeed", 2, *[0.01] * dim), ("setSpeedX", 3, -0.01), ("setForce", 1, *[0.01] * dim),
              ("setForceX", 2, 0.02), ("setFixed", 1), ("setMobile", 0), ("setMobile", 1), ("setPow", 0, 1.5),
              ("Xmin", -4), ("Xmax", 4), "block",
              # pmpd's structure: addL, then deletions (the later indices move down)
              ("addL", 0, 0.1), ("addL", 1), ("setPosSpherical", 1, 0.5, 0.25, 1), ("delLink", 3), ("delMass", 3),
              "block", ("delMass", 0), ("delLink", 0), "block", "block"]
        for double in (False, True):
            yield "nonlinear%dd%s" % (dim, "_double" if double else ""), commands(
                dim, [8, 8, 4, 4, 4], [2, 3], nl, double=double)
        # command floods: queries (101 massInfo, 1,021 testMass), refused commands, a reload-sized
        # burst of creation, between blocks (the UGen's reply and post budget)
        flood = nl[:9] + [("flood", 25, "massInfo"), "block", ("flood", 255, "testMass", 0, 0, 0.1), "block",
                          ("flood", 50, "mass", 99, 99), ("flood", 10, "closestMassN", 3, *[0.25] * dim), "block",
                          ("massInfo",), "block", "block"]
        yield "flood%dd" % dim, commands(dim, [8, 8, 4, 4, 4], [2, 3], flood)


def regular_seeds():
    # membrane byte, sizes, borders, loops, physical, bounded, numEx, numPk, exciter and
    # pickup types, then blocks: 16-reset byte, 4 params, exciters (signal, pos..., gate),
    # pickups (pos...); each signal: moving flag, then 1 or 16 values
    def sig(*vals):
        return (bytes([1]) if len(vals) > 1 else bytes([0])) + b"".join(value(v) for v in vals)
    for dim, physical, borders in ((1, 1, [0, 0]), (1, 0, [1, 2]), (1, 1, [2, 2]), (2, 1, [0, 0, 1, 1]),
                                   (2, 0, [2, 2, 0, 1])):
        head = bytes([dim - 1, 14, 6]) + bytes(borders) + bytes([1, physical, 1, 2, 2, 0, 1, 0, 1])
        params = [1, 2, 0, 0.5] if physical else [0.25, 0.01, -0.01, 0.001]
        blocks = b""
        for b in range(4):
            blocks += bytes([1]) + b"".join(value(p) for p in params)
            for e in range(2):
                blocks += sig(*([1, -1] * 8 if b == 0 else [0])) + b"".join(sig(0.25 + 0.5 * e) for _ in range(dim))
                blocks += sig(1)
            for p in range(2):
                blocks += b"".join(sig(0.75 - 0.5 * p) for _ in range(dim))
        yield "regular%dd_%s_%s" % (dim, "phys" if physical else "step", "".join(map(str, borders))), head + blocks


def ring_model(n=16, links=True):
    """A 1D ring of n masses (rest positions a cosine), or a string between fixed ends."""
    import math
    masses = [(1, [0.1 * math.cos(2 * math.pi * i / n)]) for i in range(n)]
    ring = [(i, (i + 1) % n, 0.05, 0.001, 0, 0) for i in range(n)] if links else []
    return model(1, masses, links=ring, outlets=0, inlets=0)


def scan_seeds():
    # init bytes: scanners, interp, excite, writer kind + 1, shape format, trajectory
    # frames, per scanner (quantity, table, read); the model (2 bytes: floats); ops
    def block(n, vals):
        return bytes([0, n - 1]) + b"".join(value(v) for v in vals)

    def buffer(op, frames, channels, vals, extra=b""):
        return bytes([op, frames, channels - 1]) + b"".join(value(v) for v in vals) + extra

    def with_len(m):
        n = len(m) // 4
        return bytes([n & 255, n >> 8]) + m

    ring = ring_model()
    # signals: rate, trig, excite pos, width, amp, force, force pos, width, stiff, damp, mass, centre, scanners
    sig = lambda trig: [111, trig, 0.5, 0.25, 0.5, 0.125, 0.5, 0.25, 1, 0.015625, 1, 0.015625, 55, 110, -0.5, 0.5]
    ops = block(64, sig(1)) + block(64, sig(0)) + block(17, sig(1))
    ops += buffer(1, 16, 1, [15 - i for i in range(16)]) + block(64, sig(0))
    ops += buffer(2, 8, 1, [0, 0.25, 0.5, 1, 1, 0.5, 0.25, 0], bytes([1])) + block(64, sig(1))
    ops += buffer(3, 32, 1, [0] * 32) + block(64, sig(0)) + block(64, sig(1))
    ops += bytes([4]) + with_len(ring) + block(64, sig(0))
    specs = {
        "shape_fwd": (2, [(0, 0, 0), (1, 0, 1)]),
        "ordered_backforth": (2, [(0, 1, 1), (2, 1, 2)]),
        "spectrum_links": (3, [(0, 2, 0), (3, 0, 0), (3, 2, 2)]),
        "all_quantities": (4, [(0, 0, 2), (1, 1, 0), (2, 2, 1), (3, 1, 0)]),
    }
    for name, (n, sc) in specs.items():
        for writer, fmt in ((0, 0), (3, 1), (12, 2)):  # writer kind + 1 (0: none)
            head = bytes([n, 1, writer % 2, writer, fmt, 16]) + b"".join(bytes(s) for s in sc)
            yield "scan_%s_w%d" % (name, writer), head + with_len(ring) + ops
    # MSSShapeWriter (no scanner), every table it can write; a reload of another size (refused)
    for writer in (1, 2, 3, 10, 11, 12):
        head = bytes([0, writer % 2, 1, writer, writer % 3, 0])
        yield "writer_%d" % writer, head + with_len(ring) + ops + bytes([4]) + with_len(ring_model(12)) + block(
            64, sig(1))


def modal_seeds():
    # mode 0 (the BufGen): mode, inlets, outputs, maxHz, minDb, steps per sample, the model
    string = [(0, [0])] + [(1, [0.01 * i]) for i in range(1, 7)] + [(0, [0])]
    links = [(i, i + 1, 0.2, 0.001, 0, 0) for i in range(7)]
    yield "bufgen_string1d", bytes([0, 1, 2]) + floats([0, -200, 1]) + model(
        1, string, links=links, ins=[(1, 0, 0, 2, 1)], outs=[(0, 0, 0, 3, 1), (1, 0, 1, 5, 1)], inlets=1,
        outlets=2)
    yield "bufgen_truncated2d", bytes([0, 2, 1]) + floats([5000, -60, 2]) + model(
        2, [(0, [0, 0]), (1, [1, 0.1]), (1, [2, 0]), (0, [3, 0])],
        links=[(0, 1, 0.1, 0.01, 1, 1), (1, 2, 0.1, 0.01, 1, 1), (2, 3, 0.1, 0.01, 1, 1)],
        nls=[(0, 2, 0.05, 0.001, 1, 2, -10, 10, 0)],
        ins=[(1, 0, 0, 1, 1), (1, 1, 1, 2, 0.5)], outs=[(0, 1, 0, 1, 1)], inlets=2, outlets=1)
    yield "bufgen_3d", bytes([0, 1, 1]) + floats([0, -120, 1]) + model(
        3, [(0, [0, 0, 0]), (1, [1, 0, 0]), (1, [1, 1, 0]), (0, [0, 1, 0])],
        links=[(0, 1, 0.1, 0.01, 1, 1), (1, 2, 0.1, 0.01, 1, 1), (2, 3, 0.1, 0.01, 1, 1)],
        ins=[(1, 2, 0, 1, 1)], outs=[(1, 0, 0, 2, 1)], inlets=1, outlets=1)
    # mode 1 (MSSModal): a modes Buffer (mss_modal.hpp layout) of two modes, 1 inlet, 2 outlets
    import math
    modes = [7337, 1, 2, 1, 2, 4, 1, 0, 0.0, 0.1]  # header, offsets
    for hz, r in ((440.0, 0.9999), (1200.0, 0.999)):
        w = 2 * math.pi * hz / 48000
        modes += [r * math.cos(w), 0, r * math.sin(w), 0, 1, 0, 2, 0.01, 0, 0.001, 0.002, 1, 0, 0.5, -0.5, hz]
    values = b"".join(value(v) for v in [1, 0, 0.5, -1] * 40)
    yield "modes_two", bytes([1, 1, 2]) + floats(modes) + values


def with_double_state(seeds, names=("sections2d", "contact1d_control", "fields3d")):
    """The seeds, and the ones named again on a double state (header field 14 set to 64)."""
    for name, data in seeds:
        yield name, data
        if name in names:
            at = 4 + 4 * 14  # 4 bytes of host facts, then the header's floats
            yield name + "_double", data[:at] + floats([64]) + data[at + 4:]


def ports_seeds():
    """fuzz_ports: each UGen's correct declaration (classes/*.sc), at audio rate: ugen, rate,
    input and output counts (2 bytes each), then the input values."""
    net = [0, 1, 2, 1, 0, 0, 0, 0, 0, -1, 0, 0.5, 0.25, 0.5]  # 2 inlets, 1 parameter
    string = [16, 1, 0, 0, 0, 1, 2, -1, 100, 1, 0, 0, 0, 0.25, 0.5, 1, 0, 0.75, 1, 0.25]
    membrane = [6, 5, 1, 0, 0, 0, 0, 0, 1, 1, -1, 100, 1, 0, 0, 0, 0.25, 0.5, 0.5, 1, 0, 0.75, 0.5]
    signals = [100, 0, 0.5, 0.25, 0.125, 0, 0.5, 0.25, 1, 0, 1, 0]
    scan = [0, 2, 1, -1, 0, -1, -1, 0, 0, 0] + signals + [0, 0, 0, 100, 1, 2, 1, 50]
    writer = [0, 0, 1, -1, 0, -1, 4, 1, 0, 0] + signals
    modal = [0, 3, 0.5, 0.5, 0.5]
    for name, ugen, inputs, outputs in (("network", 0, net, 3), ("string", 1, string, 2), ("membrane", 2, membrane, 1),
                                        ("scan", 3, scan, 2), ("writer", 3, writer, 1), ("modal", 4, modal, 2)):
        yield name, bytes([ugen, 2]) + struct.pack("<HH", len(inputs), outputs) + b"".join(value(v) for v in inputs)


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "corpus")
    for harness, seeds in (("model", with_double_state(model_seeds())), ("commands", command_seeds()),
                           ("regular", regular_seeds()), ("scan", scan_seeds()), ("modal", modal_seeds()),
                           ("ports", ports_seeds())):
        folder = os.path.join(root, harness)
        os.makedirs(folder, exist_ok=True)
        for name, data in seeds:
            with open(os.path.join(folder, "seed-" + name), "wb") as f:
                f.write(data)


if __name__ == "__main__":
    main()
