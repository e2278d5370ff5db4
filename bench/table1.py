#!/usr/bin/env python3
"""The paper's Table 1 (issue "The paper's results ..."): the two-phase cocktail turning over
(scenes/cocktail_rt_80.json, SRG 80x64x64, and scenes/cocktail_rt.json, 128^3), run with
previews, timed, and split into projection (fluid_project), advection (the velocity's,
fluid_advect and fluid_forces), tracking (the tracker's advection, topology passes, quality
pass and the cell materials the solver reads from it) and the rest (previews, exports,
checkpoints, start-up: the wall time less the three), next to the paper's figures (720 frames,
one 3.6 GHz core). Also prints the faces over the run, and the frame with the most.

  bench/table1.py [--exe build/pipeline/meniscus] [--threads 2] [--frames 720]
                  [--scenes cocktail_rt_80,cocktail_rt] [--stats DIR ...] [--work DIR]

--frames N runs the first N frames and scales the total to 720 (said in the table). --stats
reads runs made before (an output folder with stats.jsonl and the wall time in wall_seconds)
instead of running.
"""

import json, os, sys, time

from scene_runs import arguments, load_scene, run_scene

PAPER = {"cocktail_rt": ("128^3", "5h20m", 35, 25, 35, 5), "cocktail_rt_80": ("80x64x64", "2h00m", 40, 20, 33, 7)}
TRACK = ("advect", "topology", "improve", "cell_materials")


def hms(seconds):
    s = int(round(seconds))
    return "%dh%02dm%02ds" % (s // 3600, s % 3600 // 60, s % 60)


def summarise(out):
    """Sums of the stage seconds, the frame count, the wall time and the faces per frame."""
    stages, faces = {}, []
    for line in open(os.path.join(out, "stats.jsonl")):
        j = json.loads(line)
        for k, v in j["seconds"].items():
            stages[k] = stages.get(k, 0.0) + v
        faces.append(sum(m["triangles"] for m in j["materials"].values()))
    wall = float(open(os.path.join(out, "wall_seconds")).read())
    return stages, faces, wall


def row(name, out):
    stages, faces, wall = summarise(out)
    proj = stages.get("fluid_project", 0.0)
    advec = stages.get("fluid_advect", 0.0) + stages.get("fluid_forces", 0.0)
    track = sum(stages.get(k, 0.0) for k in TRACK)
    other = max(0.0, wall - proj - advec - track)
    frames = len(faces)
    pct = lambda x: 100.0 * x / wall if wall > 0 else 0.0
    peak = max(range(frames), key=lambda i: faces[i])
    print("%-16s %6d %10s %11s %6.1f%% %6.1f%% %6.1f%% %6.1f%%   %7.3f   %dk -> %dk (frame %d)" %
          (name, frames, hms(wall), hms(wall * 720.0 / frames), pct(proj), pct(advec), pct(track), pct(other),
           wall / frames, faces[0] // 1000, faces[peak] // 1000, peak))
    if name in PAPER:
        res, total, p, a, t, o = PAPER[name]
        print("%-16s %6d %10s %11s %6d%% %6d%% %6d%% %6d%%   (paper, %s, one core)" %
              ("  paper", 720, total, total, p, a, t, o, res))


def main():
    def extra(ap):
        ap.add_argument("--frames", type=int, default=720)
        ap.add_argument("--scenes", default="cocktail_rt_80,cocktail_rt")
        ap.add_argument("--stats", nargs="*", default=[])
    a = arguments(__doc__, "meniscus-table1-", extra)
    outs = []
    if a.stats:
        outs = [(os.path.basename(os.path.normpath(d)), d) for d in a.stats]
    else:
        for name in a.scenes.split(","):
            scene = load_scene(name)
            scene["time"]["frames"] = a.frames
            scene["output"].pop("render", None)  # simulation and tracking with previews, as the issue times it
            start = time.monotonic()
            out, err = run_scene(a, scene, name)
            if err:
                sys.exit("table1: %s failed: %s" % (name, err))
            open(os.path.join(out, "wall_seconds"), "w").write("%.3f\n" % (time.monotonic() - start))
            outs.append((name, out))
    print("threads %d; 'to 720' scales the run's wall time to 720 frames" % a.threads)
    print("%-16s %6s %10s %11s %7s %7s %7s %7s   %7s   %s" %
          ("scene", "frames", "wall", "to 720", "proj", "advec", "track", "other", "s/frame", "faces"))
    for name, out in outs:
        row(name, out)


if __name__ == "__main__":
    main()
