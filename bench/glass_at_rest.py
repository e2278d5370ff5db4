#!/usr/bin/env python3
"""A glass of water at rest (issue "Liquids in containers behave ..."): runs
scenes/glass_at_rest.json (tracker 48, fluid 24, t = 0..2 s) with gaps between the water and
the glass wall of 0, 0.3, 0.6 and 1 fluid cell and with a slight overlap, and prints per
variant the largest speed at 2 s against 1e-3 sqrt(g L) (L: the water's height), the change of
the water's mesh area and of its volume from frame 0.

  bench/glass_at_rest.py [--exe build/pipeline/meniscus] [--threads N] [--work DIR]
"""
import copy, json, math, os, sys

from scene_runs import arguments, load_scene, run_scene


def main():
    a = arguments(__doc__, "glass_at_rest_")
    base = load_scene("glass_at_rest")
    glass = next(b for b in base["bodies"] if b["shape"] == "glass")
    water = next(b for b in base["bodies"] if b["material"] == "water")
    inner = glass["radius"] - glass["wall"]
    dx = (base["domain"]["max"][0] - base["domain"]["min"][0]) / base["velocity"].get("resolution", base["resolution"] // 2)
    g = abs(base["velocity"]["gravity"][1])
    limit = 1e-3 * math.sqrt(g * water["height"])
    print("%-12s %10s %10s %10s %10s  %s" % ("variant", "gap_m", "speed_2s", "area", "volume", "target"))
    ok = True
    for name, gap_cells in [("gap_0", 0.0), ("gap_0.3", 0.3), ("gap_0.6", 0.6), ("gap_1", 1.0), ("overlap", -0.2)]:
        s = copy.deepcopy(base)
        s["name"] = name
        s["output"] = {"preview": False, "meshes": False}
        next(b for b in s["bodies"] if b["material"] == "water")["radius"] = inner - gap_cells * dx
        out, error = run_scene(a, s, name)
        if error:
            print("%-12s failed: %s" % (name, error[-200:]))
            ok = False
            continue
        lines = [json.loads(l) for l in open(os.path.join(out, "stats.jsonl"))]
        w0, w1 = lines[0]["materials"]["water"], lines[-1]["materials"]["water"]
        speed = lines[-1]["fluid"]["max_speed"]
        area = w1["area"] / w0["area"] - 1
        volume = w1["volume"] / w0["volume"] - 1
        good = speed < limit and abs(area) < 0.005 and abs(volume) < 0.0005
        ok &= good
        print("%-12s %10.4f %10.3g %+9.3f%% %+9.3f%%  %s" % (name, gap_cells * dx, speed, 100 * area, 100 * volume,
                                                          "met" if good else "MISSED"))
    print("targets: speed below %.3g m/s, area within 0.5%%, volume within 0.05%% (t = %.2f s)" %
          (limit, lines[-1]["time"] if lines else 0))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
