#!/usr/bin/env python3
"""Per-phase volume curves (issue "The paper's results ..."): each liquid's volume (mesh,
regions and particles, as stats.jsonl counts it) in percent of its frame-0 volume over scene
time, one colour per liquid and one line style per run, so two runs of a scene (the
semi-explicit tracker and pure RLS, as the paper's Fig. 12) share one chart. Drawn by gnuplot
to a PNG; the data it plots is written beside it (PNG name with .dat).

  bench/plot_volumes.py OUT.png RUN_DIR[=LABEL] [RUN_DIR[=LABEL] ...] [--title T]

RUN_DIR is a meniscus output folder (its stats.jsonl is read); LABEL defaults to its name.
"""
import argparse, json, os, shutil, subprocess, sys

COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#17becf"]


def curves(run_dir):
    """{liquid: [(time, percent of frame 0)]} from a run's stats.jsonl."""
    path = os.path.join(run_dir, "stats.jsonl")
    if not os.path.isfile(path):
        sys.exit("plot_volumes: %s: no stats.jsonl (expected a meniscus output folder)" % run_dir)
    rows = [json.loads(line) for line in open(path) if line.strip()]
    if not rows:
        sys.exit("plot_volumes: %s: no frames" % path)
    held = lambda m: m["volume"] + m.get("particle_volume", 0.0)
    v0 = {k: held(m) for k, m in rows[0]["materials"].items() if held(m) > 0}
    out = {k: [] for k in v0}
    for r in rows:
        for k in v0:
            m = r["materials"].get(k)
            out[k].append((r["time"], 100.0 * (held(m) if m else 0.0) / v0[k]))
    return out


def plot(png, runs, title):
    """Draws [(label, curves)] to png with gnuplot (the data beside it, .dat); exits with a
    message when gnuplot is missing or fails."""
    if not shutil.which("gnuplot"):
        sys.exit("plot_volumes: gnuplot not found (Debian package gnuplot-nox; scripts/setup installs it)")
    liquids = []
    for _, c in runs:
        liquids += [k for k in c if k not in liquids]
    dat = os.path.splitext(png)[0] + ".dat"
    plots = []
    with open(dat, "w") as f:
        block = 0
        for r, (label, c) in enumerate(runs):
            for k in c:
                f.write("# %s %s\n" % (label, k))
                f.write("".join("%.6g %.6f\n" % p for p in c[k]) + "\n\n")
                plots.append("'%s' index %d with lines lw 2 dt %d lc rgb '%s' title '%s: %s'" %
                             (dat, block, r + 1, COLOURS[liquids.index(k) % len(COLOURS)], label, k))
                block += 1
    script = "\n".join([
        "set terminal pngcairo size 900,540 font 'sans,11' noenhanced",
        "set output '%s'" % png,
        "set title '%s'" % title.replace("'", ""),
        "set xlabel 'time (s)'", "set ylabel 'volume (% of frame 0)'",
        "set grid", "set key outside right top",
        "plot " + ", ".join(plots)])
    r = subprocess.run(["gnuplot"], input=script, text=True, capture_output=True)
    if r.returncode != 0:
        sys.exit("plot_volumes: gnuplot failed: " + r.stderr.strip())
    print("wrote %s (data %s)" % (png, dat))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("png")
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--title", default="volume of each liquid")
    a = ap.parse_args()
    runs = []
    for spec in a.runs:
        d, _, label = spec.partition("=")
        runs.append((label or os.path.basename(os.path.normpath(d)), curves(d)))
    plot(a.png, runs, a.title)


if __name__ == "__main__":
    main()
