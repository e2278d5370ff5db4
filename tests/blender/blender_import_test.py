#!/usr/bin/env python3
"""Real-client test of the exports: meniscus runs a small scene, Debian's Blender imports it with
blender/import_meniscus.py, and what Blender holds is checked inside Blender (--check's report):
every liquid's object closed and manifold in every frame, the frame count, a `velocity`
attribute, each material's IOR from the scene, the solid and the VDB sequence present.

usage: blender_import_test.py MENISCUS_EXE SOURCE_DIR"""
import json
import os
import shutil
import subprocess
import sys
import tempfile


def main(exe, source):
    blender = shutil.which("blender")
    if not blender:
        sys.exit("blender is not installed: scripts/setup installs Debian's blender package")
    with open(os.path.join(source, "tests", "blender", "export_scene.json")) as f:
        scene = json.load(f)
    with tempfile.TemporaryDirectory(prefix="meniscus-blender-") as tmp:
        scene_path = os.path.join(tmp, "scene.json")
        with open(scene_path, "w") as f:
            json.dump(scene, f)
        out = os.path.join(tmp, "out")
        subprocess.run([exe, "run", scene_path, "-o", out, "-q"], check=True)
        blend = os.path.join(tmp, "scene.blend")
        # Blender's embedded Python takes its prefix from the first python3 on PATH: keep this
        # interpreter's folder (a pyenv or venv) out of it, so that Blender sees Debian's numpy.
        here = os.path.dirname(sys.executable)
        path = [p for p in os.environ.get("PATH", "").split(os.pathsep) if os.path.realpath(p) != os.path.realpath(here)]
        env = dict(os.environ, PATH=os.pathsep.join(path))
        r = subprocess.run([blender, "-b", "--factory-startup", "--python-exit-code", "1", "-P",
                            os.path.join(source, "blender", "import_meniscus.py"), "--", out, "--check",
                            "--blend", blend], capture_output=True, text=True, timeout=600, env=env)
        lines = [l for l in r.stdout.splitlines() if l.startswith("MENISCUS_CHECK ")]
        if r.returncode != 0 or len(lines) != 1:
            sys.exit("blender import failed (rc %d):\n%s\n%s" % (r.returncode, r.stdout[-3000:], r.stderr[-3000:]))
        report = json.loads(lines[0][len("MENISCUS_CHECK "):])
        if not os.path.isfile(blend):
            sys.exit("no .blend written")

    failures = []
    liquids = {m["name"]: m for m in scene["materials"] if m["kind"] == "liquid"}
    if sorted(report["objects"]) != sorted(liquids):
        failures.append("objects %s, expected one per liquid %s" % (report["objects"], sorted(liquids)))
    if len(report["frames"]) != scene["time"]["frames"]:
        failures.append("%d frames, expected %d" % (len(report["frames"]), scene["time"]["frames"]))
    for fr in report["frames"]:
        for name, o in fr["objects"].items():
            where = "frame %d, %s" % (fr["frame"], name)
            if o["mesh"] != "%s_%04d" % (name, fr["frame"]):
                failures.append("%s: shows mesh %s" % (where, o["mesh"]))
            if o["boundary_edges"] or o["nonmanifold_edges"] or o["faces"] == 0:
                failures.append("%s: not closed (%d boundary, %d non-manifold edges, %d faces)"
                                % (where, o["boundary_edges"], o["nonmanifold_edges"], o["faces"]))
            if o["volume"] <= 0:
                failures.append("%s: volume %g" % (where, o["volume"]))
            if not o["velocity"]:
                failures.append("%s: no velocity attribute" % where)
            if o["material_ior"] is None or abs(o["material_ior"] - liquids[name].get("ior", 1.33)) > 1e-6:
                failures.append("%s: material IOR %s, scene says %s" % (where, o["material_ior"], liquids[name].get("ior")))
    if report["solids"] != ["cup"]:
        failures.append("solids %s, expected ['cup']" % report["solids"])
    if report.get("volume") != "frame_0000.vdb":
        failures.append("no VDB volume sequence")
    if failures:
        sys.exit("\n".join(failures))
    print("blender import: %d liquids x %d frames closed, with velocity and IOR" % (len(liquids), len(report["frames"])))


if __name__ == "__main__":
    main(*sys.argv[1:3])
