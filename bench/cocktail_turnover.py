#!/usr/bin/env python3
"""A two-layer cocktail turning over in a glass (issue "Liquids in containers behave ...",
part 2): runs scenes/cocktail_turnover.json (grenadine over curacao, tracker 80, fluid 40,
48 frames = 2 s) and prints per frame each liquid's volume drift from frame 0 and the area of
the free surface at the top: the liquids' surface against the air (as the exporter's
"interfaces" mode writes it) above the initial top less 2 h, triangles clipped at that height,
so the top disc and the top of the thin air gap at the glass wall, where a crown of spikes at
the contact line would grow it, with what of it touches the glass ("top"; where the gap closes
the liquid's side becomes a contact with the glass, which leaves the sum as it was, while
spikes grow it), and against the air alone ("top air"). "still" marks the frames before the light liquid reaches the
top (none of its surface against the air above the initial top less 3 h): the area must stay
within 2% of frame 0's there, and every liquid's drift within 0.5% over the run. The whole
liquid-air area (the wall gap's full height too, which grows as the layers mix along the wall)
is printed beside it.

  bench/cocktail_turnover.py [--exe build/pipeline/meniscus] [--threads N] [--work DIR]
"""

import json, math, os, struct, sys

from scene_runs import arguments, load_scene, run_scene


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


def area_above(p, y):
    """The area of the part of triangle p (three points) above the height y."""
    poly = []
    for i in range(3):
        a, b = p[i], p[(i + 1) % 3]
        if a[1] >= y:
            poly.append(a)
        if (a[1] >= y) != (b[1] >= y):
            t = (y - a[1]) / (b[1] - a[1])
            poly.append(tuple(a[k] + t * (b[k] - a[k]) for k in range(3)))
    return sum(area(poly[0], poly[k], poly[k + 1]) for k in range(1, len(poly) - 1))


def interface_area(out, liquid, other, frame, cut):
    """The area of one exported interface (<liquid>__<other>) above the height cut, its whole
    area, and its highest point."""
    path = os.path.join(out, "mesh", "interfaces", "%s__%s_%04d.ply" % (liquid, other, frame))
    v, t = read_ply(path) if os.path.exists(path) else ([], [])
    above, total = 0.0, 0.0
    for tri in t:
        p = [v[i] for i in tri]
        total += area(*p)
        if max(q[1] for q in p) > cut:
            above += area_above(p, cut)
    return above, total, max((p[1] for p in v), default=-1e30)


def free_surface(out, liquids, solids, frame, cut):
    """The liquids' surface against the air in one frame (the exporter's interfaces): its area
    above the height cut with what touches the glass there (where the thin gap at the wall
    closes, the liquid's side becomes a contact with the glass; spikes grow the sum, a closing
    gap leaves it), the same against the air alone, its whole area against the air, and the
    highest point of each liquid's surface against the air."""
    above, above_air, total, top = 0.0, 0.0, 0.0, {}
    for n in liquids:
        a, t, top[n] = interface_area(out, n, "air", frame, cut)
        above += a
        above_air += a
        total += t
        for s in solids:
            above += interface_area(out, n, s, frame, cut)[0]
    return above, above_air, total, top


def main():
    a = arguments(__doc__, "cocktail_turnover_")
    scene = load_scene("cocktail_turnover")
    scene["output"] = {"preview": False, "meshes": True, "export": {"interface": "interfaces"}}
    out, error = run_scene(a, scene, "cocktail_turnover")
    if error:
        sys.exit("meniscus failed: " + error)
    rows = [json.loads(line) for line in open(os.path.join(out, "stats.jsonl"))]
    liquids = [m["name"] for m in scene["materials"] if m["kind"] == "liquid"]
    solids = [m["name"] for m in scene["materials"] if m["kind"] == "solid"]
    light = min(liquids, key=lambda n: next(m["density"] for m in scene["materials"] if m["name"] == n))
    h = (scene["domain"]["max"][0] - scene["domain"]["min"][0]) / scene["resolution"]
    top0 = max(b["center"][1] + b["height"] for b in scene["bodies"] if b["material"] in liquids)
    v0 = {n: rows[0]["materials"][n]["volume"] for n in liquids}
    a0 = b0 = t0 = None
    worst_drift, worst_still_area, still_frames = 0.0, 0.0, 0
    print("%5s %6s %10s %10s %10s %s" % ("frame", "still", "top", "top air", "all air",
                                         " ".join("%12s" % n for n in liquids)))
    for row in rows:
        f = row["frame"]
        above, above_air, total, top = free_surface(out, liquids, solids, f, top0 - 2 * h)
        a0 = a0 if a0 is not None else above
        b0 = b0 if b0 is not None else above_air
        t0 = t0 if t0 is not None else total
        still = top[light] < top0 - 3 * h
        drift = {n: row["materials"][n]["volume"] / v0[n] - 1 for n in liquids}
        worst_drift = max([worst_drift] + [abs(d) for d in drift.values()])
        if still:
            still_frames += 1
            worst_still_area = max(worst_still_area, abs(above / a0 - 1))
        print("%5d %6s %+9.3f%% %+9.3f%% %+9.3f%% %s" % (f, "yes" if still else "no", 100 * (above / a0 - 1),
                                                         100 * (above_air / b0 - 1), 100 * (total / t0 - 1),
                                                " ".join("%+11.3f%%" % (100 * drift[n]) for n in liquids)))
    print("still for %d frames: top free-surface area within %.2f%% (target 2%%); largest volume drift %.2f%% "
          "(target 0.5%%)" % (still_frames, 100 * worst_still_area, 100 * worst_drift))


if __name__ == "__main__":
    main()
