#!/usr/bin/env python3
"""Nine liquids stirred, then dropped, in the double bulb (issue "Liquids in containers behave
...", part 3; the paper's Fig. 15): runs scenes/nine_liquids.json (or --scene) with --check and prints per
frame the liquids' surface area and triangles, each liquid's volume (mesh plus particles)
against frame 0 (the smallest and the largest), what the frame's topology pass took from the
liquids' meshes and what the volume control's flow gave back (advection), the cells the pass
remeshed and the regions it refused, and the frame's seconds. The targets: the run reaches its
last frame, no liquid ever grows by more than 1%, every liquid keeps at least 95%.

  bench/nine_liquids.py [--exe build/pipeline/meniscus] [--threads N] [--work DIR]
                        [--set KEY=JSON ...] [--resolution N] [--frames A-B] [--budget SECONDS]
                        [--scene nine_liquids|nine_bulb]

--scene nine_bulb runs the paper-length scene (96 frames; 256^3 unless --resolution says less).
The last lines give the seconds per frame over the run: the median, the slowest frame, the total.

--budget stops the run once a frame has taken that many seconds (the mesh growing without
bound shows as frame times that double), and counts as missing the target.
"""
import json, os, subprocess, sys, time

from scene_runs import apply_sets, arguments, load_scene


def main():
    def extra(ap):
        ap.add_argument("--resolution", type=int, default=0)
        ap.add_argument("--frames", default="")
        ap.add_argument("--budget", type=float, default=120.0)
        ap.add_argument("--scene", default="nine_liquids", choices=["nine_liquids", "nine_bulb"])

    a = arguments(__doc__, "nine_liquids_", extra)
    work = a.work
    scene = load_scene(a.scene)
    scene["output"] = {"preview": True, "meshes": False, "image_size": [160, 200]}
    apply_sets(scene, a.set)
    path, out = os.path.join(work, a.scene + ".json"), os.path.join(work, a.scene)
    json.dump(scene, open(path, "w"))
    cmd = [a.exe, "run", path, "-o", out, "-q", "--check", "--threads", str(a.threads)]
    if a.resolution:
        cmd += ["--resolution", str(a.resolution)]
    if a.frames:
        cmd += ["--frames", a.frames]
    proc = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True)
    stats = os.path.join(out, "stats.jsonl")
    print("%5s %7s %9s %8s %8s %8s %8s %7s %7s %7s" % ("frame", "area", "triangles", "min_vol", "max_vol",
                                                     "topology", "advect", "cells", "refused", "seconds"))
    seen, first, worst_min, worst_max, over_budget, last = 0, None, 1.0, 1.0, False, -1
    frame_seconds = []
    while True:
        done = proc.poll() is not None
        lines = open(stats).read().splitlines() if os.path.exists(stats) else []
        for line in lines[seen:]:
            s = json.loads(line)
            last = s["frame"]
            m = s["materials"]
            vol = {k: v["volume"] + v.get("particle_volume", 0.0) for k, v in m.items()}
            if first is None:
                first = vol
            rel = [vol.get(k, 0.0) / v0 for k, v0 in first.items()]
            worst_min, worst_max = min(worst_min, min(rel)), max(worst_max, max(rel))
            total0 = sum(first.values())
            change = lambda stage: sum(v.get("volume_change", {}).get(stage, 0.0) for v in m.values()) / total0
            top = s.get("topology", {})
            seconds = sum(s.get("seconds", {}).values())
            frame_seconds.append((seconds, s["frame"]))
            print("%5d %7.3f %9d %8.4f %8.4f %+7.2f%% %+7.2f%% %7d %7d %7.1f" % (
                s["frame"], sum(v["area"] for v in m.values()), sum(v["triangles"] for v in m.values()), min(rel),
                max(rel), 100 * change("topology"), 100 * change("advection"), top.get("cells_remeshed", 0),
                top.get("refused_regions", 0), seconds), flush=True)
            if seconds > a.budget and not done:
                over_budget = True
                proc.kill()
        seen = len(lines)
        if done or over_budget:
            break
        time.sleep(1.0)
    err = proc.stderr.read().strip()
    proc.wait()
    finished = proc.returncode == 0 and not over_budget
    if not finished:
        print("stopped: " + ("a frame took more than %.0f s" % a.budget if over_budget else err[-300:]))
    ok = finished and worst_min >= 0.95 and worst_max <= 1.01
    print("smallest liquid %.2f%%, largest %.2f%% of frame 0 (targets >= 95%%, <= 101%%), %s at frame %d: %s" % (
        100 * worst_min, 100 * worst_max, "finished" if finished else "stopped", last, "met" if ok else "MISSED"))
    simulated = sorted(x for x in frame_seconds if x[1] != 0)  # frame 0 only writes its outputs
    if simulated:
        slowest = simulated[-1]
        print("seconds per frame over %d frames: median %.2f, slowest %.2f (frame %d), total %.0f" % (
            len(simulated), simulated[len(simulated) // 2][0], slowest[0], slowest[1], sum(t for t, _ in simulated)))
    print("frames in " + out)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
