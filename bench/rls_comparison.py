#!/usr/bin/env python3
"""The paper's Fig. 12 comparison (issue "The paper's results ..."): one scene run twice, as
it is (the semi-explicit tracker: meshes, with the scene's RLS bodies) and in pure-RLS mode
("tracker": {"representation": "rls"}: every liquid a region on the same SRG with the same
BFECC, interconversion off); prints each liquid's volume at the end and its extremes over the
run against frame 0, with the seconds per frame, and draws both runs' per-phase volume curves
on one chart (bench/plot_volumes.py, gnuplot).

  bench/rls_comparison.py [--scene oil_balls] [--frames N] [--resolution N] [--png volumes.png]
                          [--exe build/pipeline/meniscus] [--threads 2] [--work DIR]

The runs and the chart stay in WORK (a new temporary folder unless given).
"""

import os, sys, time

from plot_volumes import curves, plot
from scene_runs import arguments, load_scene, run_scene


def report(label, out, seconds):
    for k, series in curves(out).items():
        kept = [v for _, v in series]
        print("%-14s %-10s %9.2f%% %9.2f%% %9.2f%%   %6.2f" %
              (label, k, kept[-1], min(kept), max(kept), seconds / len(kept)))


def main():
    def extra(ap):
        ap.add_argument("--scene", default="oil_balls")
        ap.add_argument("--frames", type=int, default=0, help="frames to run (default the scene's)")
        ap.add_argument("--resolution", type=int, default=0, help="the SRG's resolution (default the scene's)")
        ap.add_argument("--png", default="", help="the chart (default WORK/volumes.png)")
    a = arguments(__doc__, "meniscus-rls-comparison-", extra)
    runs = []
    for label, pure in (("semi-explicit", False), ("pure-RLS", True)):
        scene = load_scene(a.scene)
        if a.frames:
            scene["time"]["frames"] = a.frames
        if a.resolution:
            scene["resolution"] = a.resolution
        scene["output"].pop("render", None)  # previews only: the figures are the volumes
        if pure:
            tracker = scene.setdefault("tracker", {})
            tracker["representation"] = "rls"
            tracker.pop("interconversion", None)
        start = time.monotonic()
        out, err = run_scene(a, scene, "%s_%s" % (a.scene, "rls" if pure else "semi"))
        if err:
            sys.exit("rls_comparison: %s run failed: %s" % (label, err))
        runs.append((label, out, time.monotonic() - start))
    print("%-14s %-10s %10s %10s %10s   %6s" % ("tracker", "liquid", "end", "least", "most", "s/frame"))
    for label, out, seconds in runs:
        report(label, out, seconds)
    png = a.png or os.path.join(a.work, "volumes.png")
    plot(png, [(label, curves(out)) for label, out, _ in runs], "%s: volume per liquid" % a.scene)


if __name__ == "__main__":
    main()
