#!/usr/bin/env python3
"""Nine liquids in curl noise (issue "Interconversion, wrapping mode and particles", tried as a new
user would): scenes/nine_spheres_curl.json, nine spheres of nine liquids (radius 10 cells at 96^3)
in curl noise (scale 0.5, amplitude 0.35) for 3 s, a topology pass every frame. Runs the scene as
it is and with volume restoration (tracker.topology.restore_volume and restore_drift), and prints
per run each liquid's volume at the end (mesh, regions and particles, in percent of frame 0), the
largest change one frame's topology pass made to any liquid, the largest net change of one frame's
topology stages (pass, cleanup, rupture, conversion and restoration together), and the seconds
per frame. The issue asks for every liquid within 3% at the end and no pass over 1%.

  bench/nine_spheres.py [--exe build/pipeline/meniscus] [--threads 2] [--work DIR] [--set KEY=JSON]
"""
import json
import os

import scene_runs

PASS_STAGES = ("topology", "cleanup", "rupture", "conversion", "restoration")


def report(label, out):
    rows = [json.loads(line) for line in open(os.path.join(out, "stats.jsonl"))]
    held = lambda m: m["volume"] + m.get("particle_volume", 0.0)
    v0 = {k: held(m) for k, m in rows[0]["materials"].items()}
    worst_pass, worst_net = (0.0, "", 0), (0.0, "", 0)
    for r in rows[1:]:
        for k, m in r["materials"].items():
            vc = m.get("volume_change", {})
            p = 100 * vc.get("topology", 0.0) / v0[k]
            n = 100 * sum(vc.get(s, 0.0) for s in PASS_STAGES) / v0[k]
            if abs(p) > abs(worst_pass[0]):
                worst_pass = (p, k, r["frame"])
            if abs(n) > abs(worst_net[0]):
                worst_net = (n, k, r["frame"])
    end = {k: 100 * held(m) / v0[k] for k, m in rows[-1]["materials"].items()}
    seconds = sum(sum(r.get("seconds", {}).values()) for r in rows) / max(1, len(rows) - 1)
    print("%s: %d frames, %.2f s per frame" % (label, len(rows) - 1, seconds))
    print("  end: " + ", ".join("%s %.1f%%" % (k, v) for k, v in end.items()))
    print("  farthest from 100%% at the end: %.2f%%" % max(abs(v - 100) for v in end.values()))
    print("  largest topology pass change: %+.2f%% (%s, frame %d)" % worst_pass)
    print("  largest net change of a frame's topology stages: %+.2f%% (%s, frame %d)" % worst_net)


def main():
    a = scene_runs.arguments(__doc__, "nine_spheres_")
    for label, topology in (("as it is", {}), ("restore_volume", {"restore_volume": True, "restore_drift": True})):
        scene = scene_runs.load_scene("nine_spheres_curl")
        scene.setdefault("tracker", {}).setdefault("topology", {}).update(topology)
        out, error = scene_runs.run_scene(a, scene, label.replace(" ", "_"))
        if error:
            print("%s: failed: %s" % (label, error))
            continue
        report(label, out)


if __name__ == "__main__":
    main()
