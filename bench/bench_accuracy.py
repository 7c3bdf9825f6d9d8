#!/usr/bin/env python3
"""Speed versus accuracy of MSS's stepping schemes: see bench/REPORT_accuracy.md.

bench/bench_accuracy.py [--seconds 60] [--out bench/out/accuracy] [--quick] [--drift]

Builds bench/mss_accuracy_driver.cpp (the engine headers, as the UGens compile them),
runs every scene x scheme x sub-steps x precision, and writes results.json, a markdown
table (results.md, also printed) and front.png: the error-versus-cost front. The plot
needs python3-matplotlib (installed with apt-get when missing and run as root).
--drift: only the energy drift without damping, for a subset (DRIFT_ROWS: the linear
strings, the membrane and the nonlinear network, every scheme x precision at 1 and 4
sub-steps), into drift.json and drift.md.
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
SCENES = ["string32", "string256", "membrane", "pinned32", "nonlinear"]
SCHEMES = ["pmpd", "verlet", "forestRuth", "implicit"]
SUBSTEPS = [1, 2, 4]
BITS = [32, 64]
DRIFT_ROWS = [(scene, scheme, n, bits) for scene in ("string32", "string256", "membrane", "nonlinear")
              for scheme in SCHEMES for n in (1, 4) for bits in BITS]


def build(out):
    exe = os.path.join(out, "mss_accuracy_driver")
    subprocess.run([os.environ.get("CXX", "g++"), "-O3", "-DNDEBUG", "-std=c++17", "-ffp-contract=off",
                    "-fno-math-errno", "-Wall", "-Wextra", "-Wno-psabi", "-I", os.path.join(REPO, "plugins", "engine"), "-isystem", "/usr/include/eigen3",
                    os.path.join(HERE, "mss_accuracy_driver.cpp"), "-o", exe], check=True)
    return exe


def run(exe, scene, scheme, n, bits, seconds, extra=()):
    out = subprocess.run([exe, scene, scheme, str(n), str(bits), str(seconds), *extra],
                         check=True, capture_output=True, text=True).stdout
    line = out.strip().splitlines()[-1].replace("-nan", "NaN").replace("nan", "NaN").replace("-inf", "-Infinity")
    return json.loads(line.replace(" inf", " Infinity"))


def fmt(v, spec):
    return "unstable" if v is None or v != v else format(v, spec)


def plot(rows, path):
    try:
        import matplotlib
    except ImportError:
        # Debian's python3-matplotlib serves Debian's python3 (this one may be another)
        if os.geteuid() == 0 and not os.path.exists("/usr/lib/python3/dist-packages/matplotlib"):
            subprocess.run(["apt-get", "install", "-y", "-q", "python3-matplotlib"], check=False,
                           stdout=subprocess.DEVNULL)
        if sys.executable != "/usr/bin/python3" and os.path.exists("/usr/bin/python3"):
            return subprocess.run(["/usr/bin/python3", __file__, "--plot", path + ".json", path]).returncode == 0
        print("bench_accuracy: no matplotlib, no plot", file=sys.stderr)
        return False
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(SCENES), figsize=(4.2 * len(SCENES), 4.2))
    marks = {"pmpd": "o", "verlet": "s", "forestRuth": "^", "implicit": "D"}
    for ax, scene in zip(axes, SCENES):
        for scheme in SCHEMES:
            for bits, fill in ((32, "none"), (64, None)):
                pts = [(r["ns"], 10 ** (r["wave_db"] / 20)) for r in rows
                       if r["scene"] == scene and r["scheme"] == scheme and r["bits"] == bits
                       and r["wave_db"] == r["wave_db"] and r["stable"]]
                if not pts:
                    continue
                xs, ys = zip(*pts)
                ax.plot(xs, ys, marker=marks[scheme], linestyle="-", fillstyle="full" if fill is None else "none",
                        label="%s %d-bit" % (scheme, bits))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(scene)
        ax.set_xlabel("CPU ns per sample")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("waveform error (RMS ratio, first second)")
    axes[0].legend(fontsize=7)
    fig.suptitle("MSS stepping schemes: error versus cost (points: 1, 2, 4 sub-steps; pinned32: 1, 4, 16)")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    return True


def drift_only(exe, args):
    rows = []
    for scene, scheme, n, bits in DRIFT_ROWS:
        r = run(exe, scene, scheme, n, bits, args.seconds)
        r.update(scene=scene, scheme=scheme, substeps=n, bits=bits)
        rows.append(r)
        print("%s %s x%d %d-bit: drift %g" % (scene, scheme, n, bits, r["drift"]), file=sys.stderr)
    with open(os.path.join(args.out, "drift.json"), "w") as f:
        json.dump({"seconds": args.seconds, "rows": rows}, f, indent=1)
    lines = ["| scene | scheme | sub-steps | bits | energy drift over %g s | CPU ns/sample |" % args.seconds,
             "|---|---|---|---|---|---|"]
    for r in rows:
        lines.append("| %s | %s | %d | %d | %s | %.0f |" % (r["scene"], r["scheme"], r["substeps"], r["bits"],
                                                         fmt(r["drift"] if r["stable"] else None, ".1e"), r["ns"]))
    table = "\n".join(lines) + "\n"
    with open(os.path.join(args.out, "drift.md"), "w") as f:
        f.write(table)
    print(table)
    return 0


def main():
    if len(sys.argv) == 4 and sys.argv[1] == "--plot":
        with open(sys.argv[2]) as f:
            return 0 if plot(json.load(f), sys.argv[3]) else 1
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--out", default=os.path.join(HERE, "out", "accuracy"))
    ap.add_argument("--quick", action="store_true", help="1 s runs, for a smoke test")
    ap.add_argument("--drift", action="store_true", help="only the energy drift of DRIFT_ROWS")
    args = ap.parse_args()
    if args.quick:
        args.seconds = 1.0
    os.makedirs(args.out, exist_ok=True)
    exe = build(args.out)
    if args.drift:
        return drift_only(exe, args)
    ref = os.path.join(args.out, "nonlinear_reference.f64")
    run(exe, "nonlinear", "forestRuth", 32, 64, 1.0, ("--write-wave", ref))
    rows = []
    for scene in SCENES:
        for scheme in SCHEMES:
            # pinned32's stiff pin needs 11 sub-steps or more with the explicit schemes
            for n in ([1, 4, 16] if scene == "pinned32" else SUBSTEPS):
                for bits in BITS:
                    extra = ("--reference", ref) if scene == "nonlinear" else ()
                    r = run(exe, scene, scheme, n, bits, args.seconds, extra)
                    r.update(scene=scene, scheme=scheme, substeps=n, bits=bits)
                    rows.append(r)
                    print("%s %s x%d %d-bit: %s" % (scene, scheme, n, bits, json.dumps(r)), file=sys.stderr)
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump({"seconds": args.seconds, "rows": rows}, f, indent=1)
    lines = ["| scene | scheme | sub-steps | bits | max mode error (cents) | f1 error (cents) | waveform error (dB) "
             "| energy drift over %g s | CPU ns/sample |" % args.seconds,
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        ok = r["stable"]
        lines.append("| %s | %s | %d | %d | %s | %s | %s | %s | %.0f |" % (
            r["scene"], r["scheme"], r["substeps"], r["bits"],
            fmt(r["cents_max"] if ok else None, ".3g") if r["scene"] != "nonlinear" else "n/a",
            fmt(r["cents_f1"] if ok else None, ".3g") if r["scene"] != "nonlinear" else "n/a",
            fmt(r["wave_db"] if ok else None, ".1f"), fmt(r["drift"] if ok else None, ".1e"), r["ns"]))
    table = "\n".join(lines) + "\n"
    with open(os.path.join(args.out, "results.md"), "w") as f:
        f.write(table)
    # A decayed model must cost no more than a moving one: the last second of a damped
    # string (silent by then) against its first, without and with FTZ/DAZ (the servers set them).
    lines = ["| scheme | sub-steps | FTZ/DAZ | ns/sample first second (moving) | last second (decayed) |",
             "|---|---|---|---|---|"]
    for scheme, n in (("pmpd", 1), ("verlet", 1), ("forestRuth", 2)):
        for ftz in (0, 1):
            r = run(exe, "decay32", scheme, n, 32, args.seconds, ("--ftz", str(ftz)))
            lines.append("| %s | %d | %s | %.0f | %.0f |" % (scheme, n, "on" if ftz else "off", r["ns_first"],
                                                          r["ns_last"]))
    decay = "\n".join(lines) + "\n"
    with open(os.path.join(args.out, "results.md"), "a") as f:
        f.write("\n" + decay)
    print(table + "\n" + decay)
    png = os.path.join(args.out, "front.png")
    with open(png + ".json", "w") as f:
        json.dump(rows, f)
    plot(rows, png)
    return 0


if __name__ == "__main__":
    sys.exit(main())
