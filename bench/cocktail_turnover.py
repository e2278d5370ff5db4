#!/usr/bin/env python3
"""A two-layer cocktail turning over in a glass (issue "Liquids in containers behave ...",
part 2): runs scenes/cocktail_turnover.json (grenadine over curacao, tracker 80, fluid 40,
48 frames = 2 s) and prints per frame each liquid's volume drift from frame 0 and the area of
the liquids' free surface (their surface against the air, as the exporter's "interfaces" mode
writes it, which counts the thin air gap at the glass wall too) against frame 0. "still" marks
the frames before the light liquid reaches the top (none of its surface against the air above
the initial top less 3 h): the free-surface area must stay within 2% there (spikes at the
contact line would grow it), and every liquid's drift within 0.5% over the run.

  bench/cocktail_turnover.py [--exe build/pipeline/meniscus] [--threads N] [--work DIR]
"""
import argparse, json, math, os, struct, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def read_ply(path):
    """Vertices and triangles of a binary little-endian PLY as the pipeline writes it."""
    data = open(path, "rb").read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().split("\n")
    nv = nf = 0
    props = 0
    for line in header:
        w = line.split()
        if w[:2] == ["element", "vertex"]:
            nv = int(w[2])
        elif w[:2] == ["element", "face"]:
            nf = int(w[2])
        elif w[:2] == ["property", "float"]:
            props += 1
    stride = 4 * props
    verts = [struct.unpack_from("<3f", data, end + i * stride) for i in range(nv)]
    tris, off = [], end + nv * stride
    for _ in range(nf):
        n = data[off]
        idx = struct.unpack_from("<%di" % n, data, off + 1)
        off += 1 + 4 * n
        tris.extend((idx[0], idx[k], idx[k + 1]) for k in range(1, n - 1))
    return verts, tris


def area(a, b, c):
    u = [b[i] - a[i] for i in range(3)]
    v = [c[i] - a[i] for i in range(3)]
    x = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    return 0.5 * math.sqrt(sum(t * t for t in x))


def free_surface(out, liquids, frame):
    """The area of the liquids' surface against the air in one frame (the exporter's
    interfaces, each liquid's <liquid>__air file), and the highest point of each liquid's."""
    total, top = 0.0, {}
    for n in liquids:
        path = os.path.join(out, "mesh", "interfaces", "%s__air_%04d.ply" % (n, frame))
        v, t = read_ply(path) if os.path.exists(path) else ([], [])
        total += sum(area(*(v[i] for i in tri)) for tri in t)
        top[n] = max((p[1] for p in v), default=-1e30)
    return total, top


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "pipeline", "meniscus"))
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--work", default="")
    a = ap.parse_args()
    scene = json.load(open(os.path.join(ROOT, "scenes", "cocktail_turnover.json")))
    scene["output"] = {"preview": False, "meshes": True, "export": {"interface": "interfaces"}}
    work = a.work or tempfile.mkdtemp(prefix="cocktail_turnover_")
    os.makedirs(work, exist_ok=True)
    path = os.path.join(work, "scene.json")
    json.dump(scene, open(path, "w"))
    out = os.path.join(work, "out")
    r = subprocess.run([a.exe, "run", path, "-o", out, "-q", "--threads", str(a.threads)], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("meniscus failed: " + r.stderr.strip())
    rows = [json.loads(line) for line in open(os.path.join(out, "stats.jsonl"))]
    liquids = [m["name"] for m in scene["materials"] if m["kind"] == "liquid"]
    light = min(liquids, key=lambda n: next(m["density"] for m in scene["materials"] if m["name"] == n))
    h = (scene["domain"]["max"][0] - scene["domain"]["min"][0]) / scene["resolution"]
    top0 = max(b["center"][1] + b["height"] for b in scene["bodies"] if b["material"] in liquids)
    v0 = {n: rows[0]["materials"][n]["volume"] for n in liquids}
    a0 = None
    worst_drift, worst_still_area, still_frames = 0.0, 0.0, 0
    print("%5s %6s %10s %s" % ("frame", "still", "free", " ".join("%12s" % n for n in liquids)))
    for row in rows:
        f = row["frame"]
        total, top = free_surface(out, liquids, f)
        a0 = a0 if a0 is not None else total
        still = top[light] < top0 - 3 * h
        drift = {n: row["materials"][n]["volume"] / v0[n] - 1 for n in liquids}
        worst_drift = max([worst_drift] + [abs(d) for d in drift.values()])
        if still:
            still_frames += 1
            worst_still_area = max(worst_still_area, abs(total / a0 - 1))
        print("%5d %6s %+9.3f%% %s" % (f, "yes" if still else "no", 100 * (total / a0 - 1),
                                       " ".join("%+11.3f%%" % (100 * drift[n]) for n in liquids)))
    print("still for %d frames: free-surface area within %.2f%% (target 2%%); largest volume drift %.2f%% (target 0.5%%)"
          % (still_frames, 100 * worst_still_area, 100 * worst_drift))


if __name__ == "__main__":
    main()
