#!/usr/bin/python3
"""The stability suite: every case of scenes/stability/ run with both fluid models and every coupling,
each run a `flotsam run` of its own (two at once, one thread each), and the outcome written to
docs/stability.md as a table of case x model x coupling: stable or not, when and why it stopped, and what
a user can change. A run's own health checks decide (src/simulation.cpp, check_health): a non-finite
value, a particle leaving the domain, a CFL breach, a pressure solve that does not converge, a strong
coupling that diverges, energy growing in a closed tank.

  /usr/bin/python3 tools/stability_suite.py                 # all cases, rewrites docs/stability.md's table
  /usr/bin/python3 tools/stability_suite.py --only impact   # the cases whose name contains 'impact'
  /usr/bin/python3 tools/stability_suite.py --list          # the runs it would make
"""
import argparse
import concurrent.futures
import csv
import os
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENES = os.path.join(ROOT, "scenes", "stability")
BEGIN, END = "<!-- stability-suite: begin -->", "<!-- stability-suite: end -->"

# (case, scene file, overrides by model: {"isph": [...], "wcsph": [...]}, or one list for both)
CASES = [
    ("density ratio 0.05", "density_ratio_2d.yaml", ["bodies.0.density=50"]),
    ("density ratio 0.2", "density_ratio_2d.yaml", ["bodies.0.density=200"]),
    ("density ratio 0.5", "density_ratio_2d.yaml", ["bodies.0.density=500"]),
    ("density ratio 1", "density_ratio_2d.yaml", ["bodies.0.density=1000"]),
    ("density ratio 2", "density_ratio_2d.yaml", ["bodies.0.density=2000"]),
    ("density ratio 5", "density_ratio_2d.yaml", ["bodies.0.density=5000"]),
    ("density ratio 20", "density_ratio_2d.yaml", ["bodies.0.density=20000"]),
    ("heavy body resting 10 s", "heavy_resting_2d.yaml", []),
    ("stack of five", "stack_2d.yaml", []),
    ("body two particles thick", "thin_body_2d.yaml", []),
    ("bodies touching the walls", "touching_wall_2d.yaml", []),
    ("impact at 10 m/s", "impact_2d.yaml", []),
    ("time step at the CFL limit", "cfl_2d.yaml", {"isph": ["time.cfl=1"], "wcsph": ["fluid.wcsph.cfl=1"]}),
    ("time step above the CFL limit", "cfl_2d.yaml", {"isph": ["time.cfl=1.5"], "wcsph": ["fluid.wcsph.cfl=1.5"]}),
    ("high viscosity (0.05 m²/s)", "viscous_2d.yaml", []),
    ("hydrostatic 20 s", "hydrostatic_long_2d.yaml", []),
    # the worst in 2D, in 3D
    ("3D: density ratio 0.05", "density_ratio_3d.yaml", ["bodies.0.density=50"]),
    ("3D: density ratio 20", "density_ratio_3d.yaml", ["bodies.0.density=20000"]),
    ("3D: impact at 10 m/s", "impact_3d.yaml", []),
]
MODELS = ["isph", "wcsph"]
COUPLINGS = ["bullet", "bullet-shell", "bullet-explicit", "koshizuka-oka"]

# What a user can change, by cause of the stop.
ADVICE = {
    "CFL breach": "a smaller `time.cfl` or `time.max_dt`",
    "non-finite value": "a smaller `time.cfl`; for a light body, `coupling: bullet`",
    "left the domain": "a smaller `time.cfl` (`fluid.wcsph.cfl`); more `tank.wall_layers`; ISPH for a heavy body "
                       "landing on the floor",
    "energy growth": "for a body lighter than the water it moves, ISPH with `coupling: bullet`; for one much "
                     "heavier than water landing on the floor, a Bullet coupling (the passive solid has no "
                     "contacts); a smaller `time.cfl`",
    "pressure solve": "`fluid.pressure_poisson.max_iterations`, or `solver: cholmod`",
    "coupling diverged": "`coupling: bullet-explicit` for that body, or a finer `fluid.spacing`",
    "timed out": "(the suite's time limit per run)",
}


def runs(only):
    for case, scene, sets in CASES:
        if only and only not in case:
            continue
        for model in MODELS:
            extra = sets[model] if isinstance(sets, dict) else sets
            # WCSPH hands the water's force to Bullet once a step whatever the coupling (bullet-explicit
            # is the same run), and the passive solid is ISPH's only
            for coupling in COUPLINGS if model == "isph" else ["bullet"]:
                overrides = list(extra) + [f"coupling={coupling}"]
                if model != "isph":
                    overrides.insert(0, f"fluid.model={model}")
                yield case, scene, model, coupling, overrides


def cause_of(message):
    for key, cause in [("CFL breach", "CFL breach"), ("non-finite", "non-finite value"),
                       ("left the domain", "left the domain"), ("energy grew", "energy growth"),
                       ("did not converge", "pressure solve"), ("coupling diverged", "coupling diverged")]:
        if key in message:
            return cause
    return message[:80]


def run_one(program, out_dir, timeout, k, case, scene, model, coupling, overrides):
    h5 = os.path.join(out_dir, f"run-{k:03d}.h5")
    cmd = [program, "run", os.path.join(SCENES, scene), "--threads", "1", "-o", h5, "--overwrite"]
    for o in overrides:
        cmd += ["--set", o]
    env = dict(os.environ, OMP_WAIT_POLICY="passive", HDF5_USE_FILE_LOCKING="FALSE")
    start = time.monotonic()
    row = {"run": k, "case": case, "scene": scene, "model": model, "coupling": coupling,
           "overrides": " ".join(overrides), "h5": h5}
    try:
        p = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=timeout)
        status, out, err = p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired as e:
        status, out, err = None, e.stdout or "", e.stderr or ""
        out = out.decode() if isinstance(out, bytes) else out
        err = err.decode() if isinstance(err, bytes) else err
    row["wall"] = time.monotonic() - start
    with open(os.path.join(out_dir, f"run-{k:03d}.log"), "w") as log:
        log.write(" ".join(cmd) + "\n" + out + err)
    m = re.search(r"summary: (\d+) steps to t = (\S+) s", out)
    row["steps"], row["t"] = (int(m.group(1)), float(m.group(2))) if m else ("", "")
    m = re.search(r"energy: .* rose at most (\S+) %", out)
    row["energy_gain"] = float(m.group(1)) if m else ""
    m = re.search(r"through walls: .*?, (\d+) particles at most", out)
    row["through_walls"] = int(m.group(1)) if m else 0
    m = re.search(r"strong coupling: (\d+) of (\d+) steps reached", out)
    row["coupling_shortfall"] = f"{m.group(1)}/{m.group(2)}" if m else ""
    if status is None:
        row["result"], row["cause"], row["message"] = "timed out", "timed out", f"after {timeout} s"
    elif status in (0, 4):
        row["result"], row["cause"], row["message"] = "stable", "", ""
    elif status == 3:
        m = re.search(r"run stopped: (.*)", err)
        msg = m.group(1) if m else err.strip()[-200:]
        row["result"], row["cause"], row["message"] = "unstable", cause_of(msg), msg
        m = re.search(r"t = (\S+) s", msg)
        if m:
            row["t"] = float(m.group(1).rstrip(":,"))
    else:
        row["result"], row["cause"], row["message"] = "refused", err.strip().splitlines()[-1] if err.strip() else "", ""
    if row["result"] == "stable" and scene.startswith(("hydrostatic", "heavy")):
        row.update(rest_figures(h5))
    return row


def rest_figures(h5):
    """The still tank's creep over the run: water volume lost, kinetic energy left, the body's drift."""
    import h5py
    import numpy as np
    out = {}
    with h5py.File(h5, "r", swmr=True) as f:
        v = f["stats/water_volume"][:]
        out["volume_change"] = 100 * (v[-1] - v[0]) / v[0]
        out["kinetic_end"] = float(f["stats/kinetic_energy"][-1])
        if "bodies" in f:
            for name in f["bodies"]:
                x = f[f"bodies/{name}/position"][:]
                out["drift"] = float(np.linalg.norm(x[-1] - x[0]))
    return out


def note(r):
    bits = []
    if r["result"] == "unstable":
        bits.append(f"{r['cause']}: {r['message']}")
    if r.get("through_walls"):
        bits.append(f"{r['through_walls']} water particles behind a wall at most")
    if r.get("coupling_shortfall"):
        bits.append(f"coupling limit reached in {r['coupling_shortfall']} steps")
    if "volume_change" in r:
        bits.append(f"volume {r['volume_change']:+.3f} %, kinetic energy left {r['kinetic_end']:.3g} J/m, "
                    f"body drift {1000 * r.get('drift', 0):.2f} mm")
    return "; ".join(bits).replace("|", "\\|")


def version(program):
    """The program's version and the checkout's commit (the program is taken to be built from it)."""
    try:
        v = subprocess.run([program, "--version"], capture_output=True, text=True).stdout.strip()
        c = subprocess.run(["git", "-C", ROOT, "describe", "--always", "--dirty"], capture_output=True,
                           text=True).stdout.strip()
        return f"{v} at {c}" if c else v
    except OSError:
        return "?"


def table(rows, program):
    lines = [BEGIN,
             f"Written by `tools/stability_suite.py` ({time.strftime('%Y-%m-%d')}, flotsam {version(program)}, "
             "one thread per run, two runs at once). *Energy*: the largest rise of the water's and bodies' "
             "mechanical energy above the start, in % of what they held above the floor (a run stops at 25 %). "
             "WCSPH hands the water's force to Bullet once a step (explicitly) whatever `coupling` says, and "
             "the passive solid (`koshizuka-oka`) is ISPH's only: WCSPH has one row per case.",
             "",
             "| case | model | coupling | result | t (s) | steps | wall (s) | energy (%) | cause, notes |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        t = f"{r['t']:.4g}" if isinstance(r["t"], float) else ""
        e = f"{r['energy_gain']:.3g}" if isinstance(r["energy_gain"], float) else ""
        lines.append(f"| {r['case']} | {r['model']} | {r['coupling']} | {r['result']} | {t} | {r['steps']} | "
                     f"{r['wall']:.1f} | {e} | {note(r)} |")
    causes = sorted({r["cause"] for r in rows if r["result"] in ("unstable", "timed out")})
    if causes:
        lines += ["", "What to change, by cause:", ""]
        lines += [f"- {c}: {ADVICE.get(c, 'see the message')}" for c in causes]
    lines.append(END)
    return "\n".join(lines)


def read_csv(path):
    rows = []
    for r in csv.DictReader(open(path)):
        for key in ("t", "wall", "energy_gain", "volume_change", "kinetic_end", "drift"):
            if r.get(key) not in (None, ""):
                r[key] = float(r[key])
            elif key in ("volume_change", "kinetic_end", "drift"):
                r.pop(key, None)
        r["run"] = int(r["run"])
        r["through_walls"] = int(r["through_walls"] or 0)
        rows.append(r)
    return rows


def write_doc(path, text):
    """Puts the table between its markers in the markdown file (or at its end under a heading)."""
    if not path:
        return
    doc = open(path).read()
    if BEGIN in doc and END in doc:
        doc = doc[:doc.index(BEGIN)] + text + doc[doc.index(END) + len(END):]
    else:
        doc = doc.rstrip() + "\n\n## The stability suite\n" + text + "\n"
    open(path, "w").write(doc)
    print(f"wrote {path}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--program", default=os.path.join(ROOT, "build", "src", "flotsam"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "stability"))
    ap.add_argument("--parallel", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=1800, help="seconds per run")
    ap.add_argument("--only", default="", help="run only the cases whose name contains this")
    ap.add_argument("--list", action="store_true")
    ap.add_argument("--from-csv", help="write the table from an earlier run's suite.csv instead of running")
    ap.add_argument("--doc", default=os.path.join(ROOT, "docs", "stability.md"),
                    help="the markdown file whose table is rewritten (empty: none)")
    a = ap.parse_args()
    todo = list(runs(a.only))
    if a.list:
        for k, r in enumerate(todo):
            print(k, r[0], r[2], r[3], " ".join(r[4]))
        return 0
    if a.from_csv:
        rows = read_csv(a.from_csv)
        write_doc(a.doc, table(rows, a.program))
        return 0
    os.makedirs(a.out, exist_ok=True)
    rows = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.parallel) as pool:
        futures = [pool.submit(run_one, a.program, a.out, a.timeout, k, *r) for k, r in enumerate(todo)]
        for f in concurrent.futures.as_completed(futures):
            r = f.result()
            rows.append(r)
            print(f"[{len(rows)}/{len(todo)}] {r['case']} / {r['model']} / {r['coupling']}: {r['result']} "
                  f"{r['cause']} ({r['wall']:.1f} s)", flush=True)
    rows.sort(key=lambda r: r["run"])
    with open(os.path.join(a.out, "suite.csv"), "w", newline="") as f:
        keys = ["run", "case", "scene", "model", "coupling", "overrides", "result", "t", "steps", "wall",
                "energy_gain", "through_walls", "coupling_shortfall", "cause", "message", "volume_change",
                "kinetic_end", "drift"]
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    write_doc(a.doc, table(rows, a.program))
    print(f"wrote {os.path.join(a.out, 'suite.csv')}")
    return 0 if all(r["result"] == "stable" for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
