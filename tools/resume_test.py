#!/usr/bin/python3
"""Stops flotsam runs at random moments, resumes each from its last checkpoint and compares the resumed
run's file with the uninterrupted run's (docs/reliability.md).

    /usr/bin/python3 tools/resume_test.py --program build/src/flotsam --scene SCENE --runs 10 \
        [--signal kill|term|int] [--threads 1] [--set output.checkpoint_every=0.05]

The uninterrupted run is made first. Each trial then starts the same run, sends it the signal a random
moment after its first checkpoint (SIGKILL: the run writes nothing more; SIGTERM, SIGINT: it writes a
checkpoint where it stops), resumes it with `flotsam run SCENE --resume RUN.h5` and compares every dataset
of the two files, the wall times aside. On one thread they must be equal bit for bit. On more, the
threads' reductions add in an order of their own, and two uninterrupted runs differ already: the
resumed run must then be as near the uninterrupted one as a second uninterrupted run is (--slack times
that, or 1e-9 of each dataset's scale where the two runs agree exactly).
"""
import argparse
import os
import random
import re
import signal
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def datasets(path):
    """Every dataset's values by name, the wall times left out (h5py reads a killed run's file with swmr)."""
    out = {}
    with h5py.File(path, "r", swmr=True) as f:
        def take(name, obj):
            if isinstance(obj, h5py.Dataset) and not name.endswith("wall_time"):
                out[name] = obj[()]
        f.visititems(take)
    return out


def differences(a, b):
    """name -> largest absolute difference (0: equal bit for bit; inf: different shapes or names)."""
    d = {}
    for name in sorted(set(a) | set(b)):
        if name not in a or name not in b or np.shape(a[name]) != np.shape(b[name]):
            d[name] = np.inf
            continue
        x, y = a[name], b[name]
        if x.dtype.kind in "fiu":
            same = np.array_equal(x, y, equal_nan=True) if x.dtype.kind == "f" else np.array_equal(x, y)
            d[name] = 0.0 if same else float(np.nanmax(np.abs(x.astype(float) - y.astype(float))))
        else:
            d[name] = 0.0 if np.array_equal(x, y) else np.inf
    return d


def run(cmd, env):
    return subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--program", required=True)
    ap.add_argument("--scene", required=True)
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--signal", choices=["kill", "term", "int"], default="kill")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--slack", type=float, default=100.0)
    ap.add_argument("--set", action="append", default=[], help="a scene override for every run")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    env = dict(os.environ, OMP_WAIT_POLICY="passive")
    sets = [x for s in a.set for x in ("--set", s)]
    base = [a.program, "run", a.scene, "--threads", str(a.threads)] + sets
    failures = ended = 0
    with tempfile.TemporaryDirectory(prefix="flotsam_resume_") as tmp:
        ref = os.path.join(tmp, "uninterrupted.h5")
        t0 = time.monotonic()
        r = run(base + ["-o", ref, "--overwrite"], env)
        duration = time.monotonic() - t0
        # 4: a validation entry failed (a shortened run's window), which the resumed run must say too
        if r.returncode not in (0, 4):
            print(r.stdout)
            raise SystemExit(f"the uninterrupted run failed with status {r.returncode}")
        status = r.returncode
        reference = datasets(ref)
        noise = {}
        if a.threads > 1:  # what a second uninterrupted run differs by
            second = os.path.join(tmp, "second.h5")
            run(base + ["-o", second, "--overwrite"], env)
            noise = differences(reference, datasets(second))
        scale = {n: float(np.nanmax(np.abs(v))) if v.dtype.kind in "fiu" and v.size else 0.0 for n, v in reference.items()}
        print(f"uninterrupted: {duration:.2f} s; {len(reference)} datasets"
              + (f"; a second run differs in {sum(v > 0 for v in noise.values())} of them" if noise else ""))
        sig = {"kill": signal.SIGKILL, "term": signal.SIGTERM, "int": signal.SIGINT}[a.signal]
        for trial in range(a.runs):
            out = os.path.join(tmp, "trial.h5")
            checkpoint = os.path.join(tmp, "trial.checkpoint.h5")
            for stale in (out, checkpoint):
                if os.path.exists(stale):
                    os.remove(stale)
            p = subprocess.Popen(base + ["-o", out, "--overwrite"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)
            started = time.monotonic()
            while not os.path.exists(checkpoint) and p.poll() is None and time.monotonic() < started + 120:
                time.sleep(0.005)
            since = time.monotonic() - started
            wait = rng.uniform(0.0, max(0.8 * (duration - since), 0.05))  # within the run, on a busier machine too
            time.sleep(wait)
            p.send_signal(sig)
            _, stderr = p.communicate()
            rc = p.returncode
            try:
                if rc == status:
                    ended += 1
                    print(f"run {trial + 1}: it ended before the signal; not counted")
                    continue
                if a.signal != "kill" and rc != 128 + sig:
                    raise RuntimeError(f"exit status {rc}, not {128 + sig}")
                if a.signal != "kill" and not re.search(r"Resume it with:\n  \S+ run .* --resume " + re.escape(out), stderr):
                    raise RuntimeError(f"its message does not say how to resume it: {stderr[-500:]}")
                r = run(base[:2] + [a.scene, "--threads", str(a.threads)] + sets + ["--resume", out], env)
                if r.returncode != status:
                    raise RuntimeError(f"the resume exited with status {r.returncode}, the uninterrupted run with "
                                       f"{status}: {r.stdout[-2000:]}")
                m = re.search(r"resumed from .* at step (\d+), t = (\S+) s", r.stdout)
                at = f"step {m.group(1)}, t = {m.group(2)} s" if m else "?"
                d = differences(reference, datasets(out))
                if a.threads == 1:
                    bad = {n: v for n, v in d.items() if v != 0}
                else:
                    bad = {n: v for n, v in d.items()
                           if not v <= max(a.slack * noise.get(n, np.inf), 1e-9 * scale.get(n, 0.0))}
                if bad:
                    worst = sorted(bad.items(), key=lambda kv: -kv[1])[:5]
                    raise RuntimeError(f"resumed from {at}: {len(bad)} datasets differ: " +
                                       ", ".join(f"{n} by {v:.3g}" for n, v in worst))
                largest = max(d.values())
                print(f"run {trial + 1}: SIG{a.signal.upper()} {since + wait:.2f} s after the start; resumed from {at}; "
                      + ("all datasets equal bit for bit" if largest == 0 else f"largest difference {largest:.3g}"))
            except Exception as e:  # noqa: BLE001 - any failure is the finding
                failures += 1
                print(f"run {trial + 1}: SIG{a.signal.upper()} after {since + wait:.2f} s: FAILED: {e}")
    stopped = a.runs - ended
    print(f"{stopped - failures} of {stopped} runs stopped by SIG{a.signal.upper()} and resumed reproduced the "
          f"uninterrupted run ({a.threads} thread{'s' if a.threads > 1 else ''})"
          + (f"; {ended} ended before the signal" if ended else ""))
    return 1 if failures or stopped == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
