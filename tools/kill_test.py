#!/usr/bin/python3
"""Kills flotsam runs with SIGKILL at random moments and opens each one's file: it must open, and every frame
it lists must hold its rows, finite (docs/reliability.md). Then `flotsam unlock` must make it open for an
ordinary reader too. With --signal term (or int) the runs are asked to stop instead: each must exit with
128 + the signal's number, its file closed (an ordinary reader opens it) and its last frame at the time
of its last step.

    /usr/bin/python3 tools/kill_test.py --program build/src/flotsam --runs 20 [--seed 1] [--signal kill|term|int]

By default the runs write a frame every step of the 2D dam break, so that most kills land in a write.
Each is killed up to --latest seconds after it has made its file.
"""
import argparse
import os
import random
import signal
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def check(path):
    """The frames and statistics a killed run's file holds; raises if it does not open or a frame is broken."""
    with h5py.File(path, "r", swmr=True) as f:
        fr = f["frames"]
        times, offset, count = fr["time"][:], fr["offset"][:], fr["count"][:]
        frames = len(times)
        if len(offset) < frames or len(count) < frames:
            raise RuntimeError(f"{frames} frame times but {len(offset)} offsets and {len(count)} counts")
        for k in range(frames):
            rows = slice(int(offset[k]), int(offset[k] + count[k]))
            for field in ("position", "velocity", "pressure"):
                v = fr[field][rows]
                if len(v) != count[k] or not np.isfinite(v).all():
                    raise RuntimeError(f"frame {k}: {field} has {len(v)} rows of {count[k]}, or a non-finite value")
        if frames and (np.diff(times) <= 0).any():
            raise RuntimeError("the frames' times do not increase")
        # every group's `time` counts its whole rows: the group's other datasets hold at least as many
        groups = [f["stats"]] + [f[g][n] for g in ("bodies", "probes") if g in f for n in f[g]]
        for g in groups:
            rows = len(g["time"])
            short = [n for n in g if len(g[n]) < rows]
            if short:
                raise RuntimeError(f"{g.name}: {short} hold fewer rows than its time's {rows}")
        return frames, len(f["stats"]["time"])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--program", required=True)
    ap.add_argument("--scene", default=os.path.join(HERE, "..", "scenes", "dam_break_2d.yaml"))
    ap.add_argument("--runs", type=int, default=20)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--every", default="1e-5", help="output.every (s): the default writes every step")
    ap.add_argument("--latest", type=float, default=1.5, help="the latest kill, s of wall time after the file is made")
    ap.add_argument("--signal", choices=["kill", "term", "int"], default="kill")
    ap.add_argument("--end", help="time.end (s); default: the scene's")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    failures = 0
    frames_seen = []
    with tempfile.TemporaryDirectory(prefix="flotsam_kill_") as tmp:
        out = os.path.join(tmp, "killed.h5")
        for run in range(a.runs):
            for stale in (out, os.path.splitext(out)[0] + ".xdmf"):
                if os.path.exists(stale):
                    os.remove(stale)
            env = dict(os.environ, OMP_WAIT_POLICY="passive")
            end = ["--set", f"time.end={a.end}"] if a.end else []
            p = subprocess.Popen([a.program, "run", a.scene, "--threads", "1", "-o", out, "--overwrite",
                                  "--set", f"output.every={a.every}"] + end,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
            # the clock starts when the run has made its file (building a scene takes longer on a busy machine)
            made = time.monotonic() + 60
            while not os.path.exists(out) and p.poll() is None and time.monotonic() < made:
                time.sleep(0.01)
            wait = rng.uniform(0.0, a.latest)
            time.sleep(wait)
            sig = {"kill": signal.SIGKILL, "term": signal.SIGTERM, "int": signal.SIGINT}[a.signal]
            p.send_signal(sig)
            rc = p.wait()
            try:
                if not os.path.exists(out):
                    raise RuntimeError(f"no file (the run exited with status {rc} before making it)")
                frames, stats = check(out)
                if a.signal == "kill":
                    subprocess.run([a.program, "unlock", out], check=True, stdout=subprocess.DEVNULL)
                elif rc != 128 + sig:
                    raise RuntimeError(f"exit status {rc}, not {128 + sig}")
                with h5py.File(out, "r") as f:  # an ordinary reader (after unlock, for a killed run)
                    if len(f["frames"]["time"]) != frames:
                        raise RuntimeError("unlock changed the frames")
                    if a.signal != "kill" and f["frames"]["time"][-1] != f["stats"]["time"][-1]:
                        raise RuntimeError(f"the last frame at {f['frames']['time'][-1]} s, the last step at "
                                           f"{f['stats']['time'][-1]} s")
                frames_seen.append(frames)
                what = "unlocked" if a.signal == "kill" else f"exit status {rc}, closed, last frame at the last step"
                print(f"run {run + 1}: {a.signal} after {wait:.2f} s: {frames} frames, {stats} statistics rows; {what}")
            except Exception as e:  # noqa: BLE001 - any failure to read is the finding
                failures += 1
                print(f"run {run + 1}: {a.signal} after {wait:.2f} s: FAILED: {type(e).__name__}: {e}")
    print(f"{a.runs - failures} of {a.runs} runs sent SIG{a.signal.upper()} left a file that opens with all its frames"
          + (f" ({min(frames_seen)}-{max(frames_seen)} frames)" if frames_seen else ""))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
