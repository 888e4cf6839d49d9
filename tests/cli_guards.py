#!/usr/bin/python3
"""The program's guards against lost or silently wrong data (docs/reliability.md), tried as a user would:
an output owned by one process, no file replaced that flotsam did not write, a damaged checkpoint
refused before the output is touched.

usage: cli_guards.py --program build/src/flotsam [unittest arguments, e.g. OutputOwnership]
"""
import argparse
import hashlib
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

import h5py

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "tests", "data", "resume_2d.yaml")
PROGRAM = None


def flotsam(*args, cwd=None):
    env = dict(os.environ, OMP_WAIT_POLICY="passive", OMP_NUM_THREADS="1")
    return subprocess.run([PROGRAM, *args], capture_output=True, text=True, cwd=cwd, env=env)


def digest(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


class Directory(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="flotsam_guards_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def path(self, name):
        return os.path.join(self.dir, name)

    def short_run(self, out, *extra):
        return flotsam("run", SCENE, "-o", out, "--set", "time.end=0.01", *extra)


class OutputReplacement(Directory):
    def test_a_file_flotsam_did_not_write_is_never_replaced(self):
        scene = self.path("s.yaml")
        shutil.copy(SCENE, scene)
        before = digest(scene)
        for flags in ([], ["--overwrite"]):
            r = flotsam("run", scene, "-o", scene, "--set", "time.end=0.01", *flags)
            self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
            self.assertIn("exists and is not a flotsam output (not an HDF5 file); flotsam never replaces it", r.stderr)
            self.assertEqual(digest(scene), before)
        # an HDF5 file of another program's, and an XDMF file of another's where the sidecar would go
        with h5py.File(self.path("other.h5"), "w") as f:
            f["x"] = [1, 2, 3]
        before = digest(self.path("other.h5"))
        r = self.short_run(self.path("other.h5"), "--overwrite")
        self.assertIn("an HDF5 file without a run's attributes", r.stderr)
        self.assertEqual(digest(self.path("other.h5")), before)
        with open(self.path("mine.xdmf"), "w") as f:
            f.write("my notes\n")
        r = self.short_run(self.path("mine.h5"), "--overwrite")
        self.assertIn("mine.xdmf exists and is not the XDMF sidecar of a flotsam output", r.stderr)
        self.assertFalse(os.path.exists(self.path("mine.h5")))

    def test_an_earlier_output_is_replaced_only_with_overwrite(self):
        out = self.path("run.h5")
        self.assertEqual(self.short_run(out).returncode, 0)
        before = digest(out)
        r = self.short_run(out, "--set", "fluid.viscosity=2e-6")
        self.assertEqual(r.returncode, 1)
        self.assertRegex(r.stderr, r"run.h5 exists \(a flotsam run's output\); give --overwrite to replace it, "
                                   r"--resume .*run.h5 to go on with that run")
        self.assertEqual(digest(out), before)
        # with a checkpoint: --overwrite replaces the output and removes the old run's checkpoint
        r = flotsam("run", SCENE, "-o", out, "--overwrite", "--set", "time.end=0.04", "--set", "output.checkpoint_every=0.02")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(os.path.exists(self.path("run.checkpoint.h5")))
        r = self.short_run(out, "--overwrite")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertFalse(os.path.exists(self.path("run.checkpoint.h5")))
        with h5py.File(out, "r") as f:
            self.assertIn("end: 0.01", f.attrs["scene"])


class OutputOwnership(Directory):
    def test_a_live_run_keeps_its_output(self):
        out = self.path("live.h5")
        env = dict(os.environ, OMP_WAIT_POLICY="passive", OMP_NUM_THREADS="1")
        live = subprocess.Popen([PROGRAM, "run", SCENE, "-o", out, "--set", "time.end=1",
                                 "--set", "output.checkpoint_every=0.02"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
        try:
            deadline = time.monotonic() + 60
            while not os.path.exists(self.path("live.checkpoint.h5")) and live.poll() is None and time.monotonic() < deadline:
                time.sleep(0.01)
            self.assertIsNone(live.poll(), "the run ended before the test could meet it")
            expected = f"another flotsam process is writing it (process {live.pid} on "
            for args in (["run", SCENE, "-o", out, "--overwrite", "--set", "time.end=0.01"],
                         ["run", SCENE, "--resume", out, "--set", "time.end=1", "--set", "output.checkpoint_every=0.02"],
                         ["unlock", out]):
                r = flotsam(*args)
                self.assertEqual(r.returncode, 1, args)
                self.assertIn(expected, r.stderr, args)
        finally:
            stdout, stderr = live.communicate(timeout=300)
        self.assertEqual(live.returncode, 0, stderr)
        with h5py.File(out, "r") as f:  # whole, and the live run's own
            self.assertAlmostEqual(f["frames/time"][-1], 1.0, places=6)
            self.assertEqual(len(f["stats/time"]), int(re.search(r"summary: (\d+) steps", stdout).group(1)))
        self.assertFalse(os.path.exists(self.path("live.lock")))  # let go as it ended
        self.assertEqual(flotsam("unlock", out).returncode, 0)


class DamagedCheckpoint(Directory):
    def test_a_damaged_checkpoint_is_refused_before_the_output_is_touched(self):
        out = self.path("run.h5")
        r = flotsam("run", SCENE, "-o", out, "--set", "time.end=0.1", "--set", "output.checkpoint_every=0.03")
        self.assertEqual(r.returncode, 0, r.stderr)
        checkpoint = self.path("run.checkpoint.h5")
        with h5py.File(checkpoint, "r") as f:  # one mantissa bit of a particle's position
            chunk = f["reals/particles/position"].id.get_chunk_info(0)
            rows = f["integers/output/rows"].id.get_chunk_info(0)
        for offset in (chunk.byte_offset + 8 * 500, rows.byte_offset):
            damaged = self.path("damaged.checkpoint.h5")
            shutil.copy(checkpoint, damaged)
            with open(damaged, "r+b") as f:
                f.seek(offset)
                b = f.read(1)
                f.seek(offset)
                f.write(bytes([b[0] ^ 0x01]))
            os.replace(damaged, checkpoint + ".damaged")
            shutil.copy(checkpoint, self.path("good.checkpoint.h5"))
            shutil.copy(checkpoint + ".damaged", checkpoint)
            before = digest(out)
            r = flotsam("run", SCENE, "--resume", out, "--set", "time.end=0.15", "--set", "output.checkpoint_every=0.03")
            self.assertEqual(r.returncode, 1, r.stdout)
            self.assertIn("it is damaged or not a checkpoint, and nothing was resumed", r.stderr)
            self.assertEqual(digest(out), before)
            shutil.copy(self.path("good.checkpoint.h5"), checkpoint)
        r = flotsam("run", SCENE, "--resume", out, "--set", "time.end=0.15", "--set", "output.checkpoint_every=0.03")
        self.assertEqual(r.returncode, 0, r.stderr)
        # the frame at 0.1 s came after the checkpoint at 0.09 s: the resume says it cuts it
        self.assertRegex(r.stdout, r"cut from .*run.h5, written after the checkpoint and to be written again: 1 frames "
                                   r"\(t = 0.1 to 0.1 s\), \d+ statistics rows")


class SlowRun(Directory):
    def test_statistics_reach_the_file_every_few_seconds(self):
        """Frames far apart (output.every 100 s): the statistics rows are flushed every 5 s of wall time."""
        out = self.path("slow.h5")
        env = dict(os.environ, OMP_WAIT_POLICY="passive", OMP_NUM_THREADS="1")
        run = subprocess.Popen([PROGRAM, "run", os.path.join(ROOT, "scenes", "dam_break_3d.yaml"), "-o", out,
                                "--set", "time.end=100", "--set", "output.every=100"],
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)
        try:
            deadline = time.monotonic() + 60
            while not os.path.exists(out) and time.monotonic() < deadline:
                time.sleep(0.05)
            time.sleep(8)
            with h5py.File(out, "r", swmr=True) as f:
                rows = len(f["stats/time"])
                self.assertEqual(len(f["frames/time"]), 1)
        finally:
            run.terminate()
            run.communicate(timeout=120)
        self.assertGreater(rows, 0)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--program", required=True)
    a, rest = ap.parse_known_args()
    PROGRAM = os.path.abspath(a.program)
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
