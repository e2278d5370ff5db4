#!/usr/bin/env python3
"""Mesh/RLS coupling over a scene (issue "Semi-explicit coupling"): runs a scene three times:
as it is (regions that meet S stay in the RLS with their S+, type-2 remeshing on the h cells),
with those regions contoured into S ("tracker": {"topology": {"keep_regions": false}}), and
contoured on the 2h cells ("type2_on_h": false too), each with --check, and prints for each run:
every material's volume over the scene (mesh, regions and particles against frame 0), its jump
in the frames where regions were contoured into S, how many passes kept regions in contact with
S, the share of the remeshed cells that type-2 contoured, and the topology pass's seconds by
stage.

  bench/coupling.py [--exe build/pipeline/meniscus] [--scene rls_drops] [--work DIR]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

STAGES = ["voxelize_seconds", "distance_seconds", "estimate_seconds", "cell_test_seconds", "remesh_seconds",
          "bookkeeping_seconds"]


def held(m):
    return m["volume"] + m.get("particle_volume", 0.0)


def report(label, rows):
    names = [k for k, m in rows[0]["materials"].items() if held(m) > 0]
    v0 = {k: held(rows[0]["materials"][k]) for k in names}
    print("%s (%d frames)" % (label, len(rows)))
    for k in names:
        kept = [held(r["materials"][k]) / v0[k] for r in rows if k in r["materials"]]
        print("  %-8s end %7.2f%%  min %7.2f%%  max %7.2f%%" % (k, 100 * kept[-1], 100 * min(kept), 100 * max(kept)))
    for prev, r in zip(rows, rows[1:]):
        t = r.get("topology", {})
        if not t.get("absorbed_regions"):
            continue
        jumps = ", ".join("%s %+.2f%%" % (k, 100 * (held(r["materials"][k]) / held(prev["materials"][k]) - 1))
                          for k in names if k in r["materials"] and k in prev["materials"])
        print("  frame %3d: %d region(s) contoured into S, %d of %d remeshed 2h cells by type-2; volume %s" %
              (r["frame"], t["absorbed_regions"], t.get("type2_cells", 0), t["cells_remeshed"], jumps))
    staying = [r.get("topology", {}).get("staying_regions", 0) for r in rows]
    print("  regions staying in contact with S: in %d passes, at most %d at once" %
          (sum(1 for n in staying if n > 0), max(staying)))
    sums = {s: sum(r.get("topology", {}).get(s, 0.0) for r in rows) for s in STAGES}
    cells = sum(r.get("topology", {}).get("cells_remeshed", 0) for r in rows)
    type2 = sum(r.get("topology", {}).get("type2_cells", 0) for r in rows)
    passes = sum(1 for r in rows if "topology" in r)
    print("  remeshed 2h cells: %d, of them type-2 %d (%.1f%%), type-1 %d" %
          (cells, type2, 100.0 * type2 / cells if cells else 0.0, cells - type2))
    print("  topology pass seconds over %d passes: %s; total %.2f s" %
          (passes, ", ".join("%s %.2f" % (s[:-8], v) for s, v in sums.items()), sum(sums.values())))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default="build/pipeline/meniscus")
    ap.add_argument("--scene", default="rls_drops")
    ap.add_argument("--work", default=None, help="folder for the runs (default: a temporary one)")
    a = ap.parse_args()
    work = a.work or tempfile.mkdtemp(prefix="coupling-")
    os.makedirs(work, exist_ok=True)
    scene = json.load(open(os.path.join("scenes", a.scene + ".json")))
    runs = (("regions stay, with S+ (type-2 on the h cells)", True, True, "stay"),
            ("regions contoured into S on the h cells", False, True, "h"),
            ("regions contoured into S on the 2h cells", False, False, "2h"))
    for label, keep, on_h, tag in runs:
        topology = scene.setdefault("tracker", {}).setdefault("topology", {})
        topology["keep_regions"] = keep
        topology["type2_on_h"] = on_h
        path = os.path.join(work, "%s_%s.json" % (a.scene, tag))
        json.dump(scene, open(path, "w"))
        out = path[:-5]
        done = subprocess.run([a.exe, "run", path, "-o", out, "--check", "--quiet"], capture_output=True, text=True)
        if done.returncode != 0:
            sys.exit("%s failed: %s" % (a.exe, (done.stderr or done.stdout).strip().splitlines()[-1:]))
        report(label, [json.loads(line) for line in open(os.path.join(out, "stats.jsonl"))])


if __name__ == "__main__":
    main()
