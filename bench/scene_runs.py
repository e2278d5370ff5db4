"""Shared by the scene benches (bench/glass_at_rest.py, bench/cocktail_turnover.py): their
command line (--exe, --threads, --work) and one meniscus run of a scene given as a dict."""
import argparse, json, os, subprocess, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def arguments(doc, prefix):
    """The bench's arguments; a.work is a folder that exists (a new temporary one by default)."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "pipeline", "meniscus"))
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--work", default="")
    a = ap.parse_args()
    a.work = a.work or tempfile.mkdtemp(prefix=prefix)
    os.makedirs(a.work, exist_ok=True)
    return a


def load_scene(name):
    return json.load(open(os.path.join(ROOT, "scenes", name + ".json")))


def run_scene(a, scene, name):
    """Writes scene to WORK/NAME.json and runs it into WORK/NAME: the output folder, and the
    run's error text ("" when it succeeded)."""
    path = os.path.join(a.work, name + ".json")
    json.dump(scene, open(path, "w"))
    out = os.path.join(a.work, name)
    r = subprocess.run([a.exe, "run", path, "-o", out, "-q", "--threads", str(a.threads)], capture_output=True,
                       text=True)
    return out, ("" if r.returncode == 0 else r.stderr.strip() or "exit %d" % r.returncode)
