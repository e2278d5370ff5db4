#!/usr/bin/env python3
"""The render farm on a real Slurm: this test starts munged, slurmctld and slurmd on localhost
(Debian's munge and slurm-wlm, a generated config, proctrack/linuxproc, its own ports and
folders), simulates a small scene, deletes its preview frames, and lets `meniscus farm --submit`
render them again as an array job of three chunks whose dependent last job makes the video.
Then it checks the farm script of a 720-frame range in chunks of 24.

usage: slurm_farm_test.py MENISCUS_EXE SOURCE_DIR"""
import json
import os
import pwd
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(what, check, timeout):
    end = time.time() + timeout
    while time.time() < end:
        if check():
            return
        time.sleep(0.5)
    sys.exit("timed out waiting for " + what)


def start_slurm(d):
    for tool in ("munged", "slurmctld", "slurmd", "sbatch", "sinfo", "squeue"):
        if not (shutil.which(tool) or os.path.exists("/usr/sbin/" + tool)):
            sys.exit(tool + " is not installed: scripts/setup installs Debian's munge and slurm-wlm")
    sbin = lambda t: shutil.which(t) or "/usr/sbin/" + t
    user = pwd.getpwuid(os.getuid()).pw_name
    host = socket.gethostname().split(".")[0]
    for sub in ("state", "spool"):
        os.makedirs(os.path.join(d, sub))
    key = os.path.join(d, "munge.key")
    with open(key, "wb") as f:
        f.write(os.urandom(1024))
    os.chmod(key, 0o400)
    sock = os.path.join(d, "munge.socket")
    subprocess.run([sbin("munged"), "--key-file=" + key, "--socket=" + sock, "--pid-file=" + os.path.join(d, "munged.pid"),
                    "--log-file=" + os.path.join(d, "munged.log"), "--seed-file=" + os.path.join(d, "munge.seed"), "-f"],
                   check=True)
    conf = os.path.join(d, "slurm.conf")
    with open(conf, "w") as f:
        f.write("\n".join([
            # Addresses given, so that nothing depends on the host name resolving.
            "ClusterName=meniscustest", "SlurmctldHost=%s(127.0.0.1)" % host, "SlurmUser=" + user, "SlurmdUser=" + user,
            "AuthType=auth/munge", "AuthInfo=socket=" + sock, "CredType=cred/munge",
            "StateSaveLocation=" + os.path.join(d, "state"), "SlurmdSpoolDir=" + os.path.join(d, "spool"),
            "SlurmctldPidFile=" + os.path.join(d, "slurmctld.pid"), "SlurmdPidFile=" + os.path.join(d, "slurmd.pid"),
            "SlurmctldPort=%d" % free_port(), "SlurmdPort=%d" % free_port(),
            "ProctrackType=proctrack/linuxproc", "TaskPlugin=task/none", "SelectType=select/cons_tres",
            "SelectTypeParameters=CR_CPU", "ReturnToService=2", "SchedulerType=sched/backfill",
            "JobCompType=jobcomp/none", "AccountingStorageType=accounting_storage/none", "MpiDefault=none",
            "SlurmctldLogFile=" + os.path.join(d, "slurmctld.log"), "SlurmdLogFile=" + os.path.join(d, "slurmd.log"),
            "NodeName=%s NodeAddr=127.0.0.1 CPUs=%d State=UNKNOWN" % (host, os.cpu_count() or 1),
            "PartitionName=test Nodes=%s Default=YES MaxTime=INFINITE State=UP" % host, ""]))
    os.environ["SLURM_CONF"] = conf
    subprocess.run([sbin("slurmctld"), "-f", conf], check=True)
    subprocess.run([sbin("slurmd"), "-f", conf, "-N", host], check=True)
    wait_for("an idle Slurm node", lambda: subprocess.run(["sinfo", "-h", "-o", "%t"], capture_output=True, text=True)
             .stdout.strip() == "idle", 60)


def stop_slurm(d):
    subprocess.run(["scancel", "--user", pwd.getpwuid(os.getuid()).pw_name], capture_output=True)
    pids = []
    for name in ("slurmd", "slurmctld", "munged"):
        try:
            with open(os.path.join(d, name + ".pid")) as f:
                pid = int(f.read().strip())
            os.kill(pid, signal.SIGTERM)
            pids.append(pid)
        except (OSError, ValueError):
            pass

    def gone(pid):
        try:
            os.kill(pid, 0)
            return False
        except OSError:
            return True
    # Before the folder goes: the daemons write into it until they have exited.
    end = time.time() + 20
    while time.time() < end and not all(gone(p) for p in pids):
        time.sleep(0.2)


def main(exe, source):
    scene_file = os.path.join(source, "tests", "slurm", "farm_scene.json")
    failures = []
    with tempfile.TemporaryDirectory(prefix="meniscus-slurm-") as d:
        slurm = os.path.join(d, "slurm")
        os.makedirs(slurm)
        try:
            start_slurm(slurm)
            out = os.path.join(d, "out")
            subprocess.run([exe, "run", scene_file, "-o", out, "-q"], check=True)
            preview = os.path.join(out, "preview")
            for f in os.listdir(preview):
                os.remove(os.path.join(preview, f))  # the array must draw them again
            r = subprocess.run([exe, "farm", scene_file, "--frames", "0-5", "--chunk", "2", "--submit", "-o", out],
                               capture_output=True, text=True)
            if r.returncode != 0 or "submitted jobs" not in r.stdout:
                sys.exit("meniscus farm --submit failed:\n" + r.stdout + r.stderr)
            wait_for("the farm's jobs", lambda: subprocess.run(["squeue", "-h"], capture_output=True, text=True)
                     .stdout.strip() == "", 300)
            for k in range(6):
                if not os.path.isfile(os.path.join(preview, "frame_%04d.png" % k)):
                    failures.append("frame %d was not rendered by the array" % k)
            logs = [f for f in os.listdir(os.path.join(out, "farm")) if f.startswith("meniscus_render_")]
            if len(logs) != 3:
                failures.append("%d render task logs, expected 3 (chunks 0-1, 2-3, 4-5): %s" % (len(logs), logs))
            for log in logs:
                with open(os.path.join(out, "farm", log)) as f:
                    lines = [json.loads(l) for l in f if l.startswith("{")]
                if len([l for l in lines if "frame" in l]) != 2:
                    failures.append("%s: expected 2 frames' progress lines" % log)
            if not os.path.isfile(os.path.join(out, "preview.mp4")):
                failures.append("the dependent video job made no preview.mp4")
        finally:
            stop_slurm(slurm)
        # The script of a 720-frame range in chunks of 24, without submitting it.
        with open(scene_file) as f:
            long_scene = json.load(f)
        long_scene["time"]["frames"] = 720
        long_file = os.path.join(d, "long.json")
        with open(long_file, "w") as f:
            json.dump(long_scene, f)
        subprocess.run([exe, "farm", long_file, "--frames", "0-719", "--chunk", "24", "-o", os.path.join(d, "long")],
                       check=True, capture_output=True)
        with open(os.path.join(d, "long", "farm", "render.sbatch")) as f:
            script = f.read()
        for want in ("#SBATCH --array=0-29\n", "first=0 last=719 chunk=24\n", "render ", "--frames \"$a-$b\""):
            if want not in script:
                failures.append("720-frame script lacks %r" % want)
    if failures:
        sys.exit("\n".join(failures))
    print("slurm farm: 3 array tasks rendered 6 frames, the video job ran; the 720-frame script has 30 tasks")


if __name__ == "__main__":
    main(*sys.argv[1:3])
