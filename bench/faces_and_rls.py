#!/usr/bin/env python3
"""Faces over time and the share of the surface held by RLS isosurfaces (issue "The paper's
results ...": the paper reports 166K -> 991K faces and about 14% of the area in RLS at the most
tangled moment). Runs a scene (scenes/NAME.json, default oil_balls_small) and prints every
N-th frame the liquids' faces, their area and the share of it contoured from RLS regions
(stats.jsonl's per-material "rls_area": regions and the cavities they carve), then the first and
the largest face counts and the frame with the largest RLS share.

  bench/faces_and_rls.py [--scene NAME] [--every N] [--exe build/pipeline/meniscus] [--threads 2]
                         [--work DIR] [--set KEY=JSON ...]
"""
import json
import os
import sys

from scene_runs import arguments, load_scene, run_scene


def main():
    def extra(ap):
        ap.add_argument("--scene", default="oil_balls_small")
        ap.add_argument("--every", type=int, default=4)
    a = arguments(__doc__, "faces_and_rls_", extra)
    scene = load_scene(a.scene)
    scene["output"] = {"preview": False, "meshes": False}
    out, error = run_scene(a, scene, a.scene)
    if error:
        sys.exit("meniscus failed: " + error)
    rows = [json.loads(line) for line in open(os.path.join(out, "stats.jsonl"))]
    print("%5s %9s %9s %8s" % ("frame", "faces", "area", "RLS"))
    faces, share = [], []
    for r in rows:
        mats = r["materials"].values()
        f = sum(m["triangles"] for m in mats)
        area = sum(m["area"] for m in mats)
        s = sum(m.get("rls_area", 0.0) for m in mats) / area if area > 0 else 0.0
        faces.append(f)
        share.append(s)
        if r["frame"] % a.every == 0 or r is rows[-1]:
            print("%5d %9d %9.4f %7.1f%%" % (r["frame"], f, area, 100 * s))
    top = max(range(len(rows)), key=lambda i: share[i])
    print("faces: %d at frame 0, at most %d (frame %d); the largest RLS share %.1f%% at frame %d (%d faces)" %
          (faces[0], max(faces), rows[faces.index(max(faces))]["frame"], 100 * share[top], rows[top]["frame"],
           faces[top]))


if __name__ == "__main__":
    main()
