#!/usr/bin/env python3
"""Where each liquid's volume went in a run (issue "Liquids in containers behave ..."): reads a
run's stats.jsonl and prints per frame the worst growth and the least kept of any material's
volume against frame 0, and the mesh volume change of the frame by stage (advection, topology,
quality, cleanup, conversion (to and from the RLS), rupture (to droplets or the volume control), restoration (given back to free surfaces), and sampled_flux when the scene has "tracker": {"sample_flux": true}), as
percent of each material's initial volume, averaged over the materials; then the extremes.

  bench/volume_report.py OUT_DIR/stats.jsonl [--every N]

For example: build/pipeline/meniscus run scenes/nine_liquids.json -o out/nine --check, then
bench/volume_report.py out/nine/stats.jsonl.
"""
import argparse
import json
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("stats")
    ap.add_argument("--every", type=int, default=1)
    a = ap.parse_args()
    rows = [json.loads(line) for line in open(a.stats)]
    if not rows:
        sys.exit("no frames in " + a.stats)
    held = lambda m: m["volume"] + m.get("particle_volume", 0.0)  # mesh (and regions) plus particles
    v0 = {k: held(m) for k, m in rows[0]["materials"].items() if held(m) > 0}
    stages = ["advection", "topology", "quality", "cleanup", "conversion", "rupture", "restoration", "sampled_flux"]
    print("%5s %9s %9s %s" % ("frame", "max_kept", "min_kept", " ".join("%12s" % s for s in stages)))
    worst, least = 1.0, 1.0
    for r in rows[1:]:
        m = r["materials"]
        kept = [held(m[k]) / v if k in m else 0.0 for k, v in v0.items()]
        worst, least = max(worst, max(kept)), min(least, min(kept))
        if r["frame"] % a.every and r is not rows[-1]:
            continue
        by = {s: 0.0 for s in stages}
        for k, v in v0.items():
            for s in stages:
                by[s] += m.get(k, {}).get("volume_change", {}).get(s, 0.0) / v / len(v0)
        print("%5d %9.4f %9.4f %s" % (r["frame"], max(kept), min(kept), " ".join("%+11.3f%%" % (100 * by[s]) for s in stages)))
    print("over %d frames: largest volume %.2f%% of the initial, smallest %.2f%% (%d materials)" %
          (len(rows) - 1, 100 * worst, 100 * least, len(v0)))


if __name__ == "__main__":
    main()
