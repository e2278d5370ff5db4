"""Shared by the scene benches (bench/glass_at_rest.py, bench/cocktail_turnover.py): their
command line (--exe, --threads, --work, --set) and one meniscus run of a scene given as a dict."""
import argparse, json, os, shutil, subprocess, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def arguments(doc, prefix, extra=None):
    """The bench's arguments (and those `extra` adds to the parser); a.work is a folder that
    exists (a new temporary one by default)."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "pipeline", "meniscus"))
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--work", default="")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=JSON",
                    help="override a scene key in every run, e.g. velocity.surface_layers=0 (repeatable)")
    if extra:
        extra(ap)
    a = ap.parse_args()
    a.work = a.work or tempfile.mkdtemp(prefix=prefix)
    os.makedirs(a.work, exist_ok=True)
    return a


def load_scene(name):
    return json.load(open(os.path.join(ROOT, "scenes", name + ".json")))


def apply_sets(scene, sets):
    """Sets each KEY=JSON of --set in the scene (KEY a dotted path; objects made as needed)."""
    for item in sets:
        key, _, value = item.partition("=")
        node = scene
        *parents, last = key.split(".")
        for k in parents:
            node = node.setdefault(k, {})
        node[last] = json.loads(value)


def run_scene(a, scene, name):
    """Writes scene to WORK/NAME.json and runs it into WORK/NAME: the output folder, and the
    run's error text ("" when it succeeded). WORK/NAME is emptied first: files an earlier run
    left there (an interface mesh of a frame this run does not write) would be read as this
    run's."""
    apply_sets(scene, a.set)
    path = os.path.join(a.work, name + ".json")
    json.dump(scene, open(path, "w"))
    out = os.path.join(a.work, name)
    if os.path.isdir(out):
        shutil.rmtree(out)
    r = subprocess.run([a.exe, "run", path, "-o", out, "-q", "--threads", str(a.threads)], capture_output=True,
                       text=True)
    return out, ("" if r.returncode == 0 else r.stderr.strip() or "exit %d" % r.returncode)
