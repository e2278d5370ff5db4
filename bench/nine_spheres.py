#!/usr/bin/env python3
"""Nine liquids in curl noise (issue "Interconversion, wrapping mode and particles", tried as a new
user would): scenes/nine_spheres_curl.json, nine spheres of nine liquids (radius 10 cells at 96^3)
in curl noise (scale 0.5, amplitude 0.35) for 3 s, a topology pass every frame. Runs the scene as
it is and with volume restoration (tracker.topology.restore_volume and restore_drift), and prints
per run each liquid's volume at the end (mesh, regions and particles, in percent of frame 0) and
what particles hold of it, the largest change one frame's topology pass made to any liquid (its
droplets counted: topology.shed_erased turns what a pass erases into droplets), the largest
share of a liquid that became droplets in a frame, the largest net change of one frame's
topology stages to the mesh (pass, cleanup, rupture, conversion and restoration together), and
the seconds per frame. The issue asks for every liquid within 3% at the end and no pass over 1%.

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
    measures = {"pass": lambda vc: vc.get("topology", 0.0),  # percent of the liquid, per frame
                "shed": lambda vc: -vc.get("rupture", 0.0),
                "net": lambda vc: sum(vc.get(s, 0.0) for s in PASS_STAGES)}
    worst = {name: (0.0, "", 0) for name in measures}
    for r in rows[1:]:
        for k, m in r["materials"].items():
            for name, f in measures.items():
                value = 100 * f(m.get("volume_change", {})) / v0[k]
                if abs(value) > abs(worst[name][0]):
                    worst[name] = (value, k, r["frame"])
    last = rows[-1]["materials"]
    end = {k: 100 * held(m) / v0[k] for k, m in last.items()}
    drops = {k: 100 * m.get("particle_volume", 0.0) / v0[k] for k, m in last.items()}
    seconds = sum(sum(r.get("seconds", {}).values()) for r in rows) / max(1, len(rows) - 1)
    print("%s: %d frames, %.2f s per frame" % (label, len(rows) - 1, seconds))
    print("  end (mesh, regions and particles): " + ", ".join("%s %.1f%%" % (k, v) for k, v in end.items()))
    print("  farthest from 100%% at the end: %.2f%%" % max(abs(v - 100) for v in end.values()))
    print("  held by particles at the end: " + ", ".join("%s %.1f%%" % (k, v) for k, v in drops.items()))
    print("  largest change of a topology pass (droplets counted): %+.2f%% (%s, frame %d)" % worst["pass"])
    print("  largest share of a liquid turned into droplets in a frame: %.2f%% (%s, frame %d)" % worst["shed"])
    print("  largest net change of a frame's topology stages to the mesh: %+.2f%% (%s, frame %d)" % worst["net"])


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
