#!/usr/bin/env python3
"""Benchmark (not a test, no timing assertions): one half cycle of the gait system through every master, and
OpenSim, in one run, as ratios.

Runners, each --repeats times (median), all on the same package (target/ssp/Gait.ssp, rebuilt from target/fmu
into a temporary folder unless --ssp is given), 0.55 s at 1 ms, constant excitations 0.1:

(a) the Rust master (target/release/ssp-master, crate ssp-master: the fmi crate), Gauss-Seidel, as a process:
    its wall time including start-up, loading and initialisation;
(b) libcosim through libcosimpy (its own fixed-step algorithm, Jacobi-like), in a child process: from_ssp_file
    (load + instantiate) and the stepping timed apart;
(c) the Python master (movesim.master on FMPy), Gauss-Seidel: the whole run() (unpack, load, instantiate, step);
(d) the monolithic GaitSkeleton (muscles inside) through the Python master: the model itself, one FMU;
(e) OpenSim 4.6's gait10dof18musc forward run (movesim.opensim_gait, scripts/bench_gait.py's runner: 18 muscles, no ground contact,
    RungeKuttaMerson at accuracy 1e-4; it falls freely and reaches --opensim-t-end).

Printed: wall time per simulated second and OpenSim's time over each runner's (above 1: faster than OpenSim).
Note that (a)-(d) are not at OpenSim's accuracy: the co-simulation's coupling error (docs/master.md, 1 deg at
1 ms) is not an integrator tolerance; issue 11 asks for equal-accuracy comparisons.

    .venv/bin/python scripts/bench_cosim.py [--repeats 3] [--ssp target/ssp/Gait.ssp] [--no-opensim]
"""

from __future__ import annotations

import json
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

from movesim.cli import Parser, positive, positive_int, run_main  # noqa: E402
from movesim.bench import Fail  # noqa: E402

PROG = "bench_cosim"
T_END, H, U = 0.55, 1e-3, 0.1
RUST = ROOT / "target" / "release" / "ssp-master"
med = statistics.median


def rust(ssp: Path, repeats: int, tmp: Path) -> dict:
    if not RUST.exists():
        b = subprocess.run(["cargo", "build", "--release", "-q", "-p", "ssp-master"], cwd=ROOT, capture_output=True,
                           text=True)
        if b.returncode != 0:
            return {"error": f"cargo build -p ssp-master failed: {(b.stderr.strip().splitlines() or ['?'])[-1]}"}
    times, loops, reached, error = [], [], 0.0, ""
    for k in range(repeats):
        out = tmp / f"rust-{k}.csv"
        t0 = time.perf_counter()
        p = subprocess.run([str(RUST), "run", str(ssp), "--stop", str(T_END), "--step", str(H), "--out", str(out)],
                           capture_output=True, text=True)
        times.append(time.perf_counter() - t0)
        if p.returncode != 0:
            error = (p.stderr.strip().splitlines() or ["?"])[-1]
        m = re.search(r"stepping loop ([0-9.eE+-]+) s", p.stdout)
        if m:
            loops.append(float(m.group(1)))
        rows = out.read_text().splitlines() if out.exists() else []
        reached = float(rows[-1].split(",")[0]) if len(rows) > 1 else 0.0
    return {"median_s": med(times), "step_s": med(loops) if loops else float("nan"), "t_reached": reached,
            "error": error}


LIBCOSIM = """
import json, sys, time
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
log_output_level(CosimLogLevel.ERROR)
t0 = time.perf_counter()
ex = CosimExecution.from_ssp_file(ssp_path=sys.argv[1], step_size=int(sys.argv[2]))
t1 = time.perf_counter()
ok = ex.step(step_count=int(sys.argv[3]))
t2 = time.perf_counter()
print("result", json.dumps({"ok": ok, "load_s": t1 - t0, "step_s": t2 - t1, "time_ns": ex.status().current_time}))
"""


def libcosim(ssp: Path, repeats: int) -> dict:
    loads, steps, reached, error = [], [], 0.0, ""
    n = round(T_END / H)
    for _ in range(repeats):
        p = subprocess.run([sys.executable, "-c", LIBCOSIM, str(ssp), str(round(H * 1e9)), str(n)],
                           capture_output=True, text=True, timeout=600)
        line = next((x for x in p.stdout.splitlines() if x.startswith("result ")), None)
        if p.returncode != 0 or line is None:
            return {"error": f"libcosim failed: {(p.stderr.strip().splitlines() or ['?'])[-1]}"}
        r = json.loads(line[7:])
        loads.append(r["load_s"])
        steps.append(r["step_s"])
        reached = r["time_ns"] * 1e-9
        error = "" if r["ok"] else "a step failed"
    return {"median_s": med(loads) + med(steps), "setup_s": med(loads), "step_s": med(steps), "t_reached": reached,
            "error": error}


def python_master(ssp: Path, repeats: int) -> dict:
    from movesim import master

    times, reached, error = [], 0.0, ""
    for _ in range(repeats):
        t0 = time.perf_counter()
        try:
            res = master.run(ssp, H, stop=T_END)
            reached = float(res["time"][-1])
        except master.RunFailed as e:
            error, reached = str(e), float(e.rows["time"][-1]) if e.rows is not None and len(e.rows) else 0.0
        times.append(time.perf_counter() - t0)
    return {"median_s": med(times), "t_reached": reached, "error": error}


def monolithic(repeats: int) -> dict:
    from movesim.gait import cosim

    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        res = cosim.monolithic(T_END, H, U)
        times.append(time.perf_counter() - t0)
    return {"median_s": med(times), "t_reached": float(res["time"][-1]), "error": ""}


def opensim(t_end: float, repeats: int) -> dict:
    from movesim.opensim_gait import opensim_runs

    return opensim_runs(t_end, U, 1e-4, "ik", repeats)


def main() -> int:
    ap = Parser(prog=PROG, description=__doc__.splitlines()[1])
    ap.add_argument("--repeats", type=positive_int, default=3, help="timed runs of each case (median reported)")
    ap.add_argument("--ssp", type=Path, default=None, help="the package (default: built from target/fmu)")
    ap.add_argument("--opensim-t-end", type=positive, default=0.5, help="simulated time of OpenSim [s]")
    ap.add_argument("--no-opensim", action="store_true", help="leave OpenSim out")
    a = ap.parse_args()
    from movesim import ssp as ssp_mod

    with tempfile.TemporaryDirectory(prefix="bench-cosim-") as d:
        tmp = Path(d)
        pkg = a.ssp or ssp_mod.write_ssp(tmp / "Gait.ssp")
        if not Path(pkg).exists():
            raise Fail(f"{pkg} is missing")
        res = {}
        for name, fn in (("Rust master (ssp-master)", lambda: rust(pkg, a.repeats, tmp)),
                         ("libcosim (libcosimpy)", lambda: libcosim(pkg, a.repeats)),
                         ("Python master (FMPy)", lambda: python_master(pkg, a.repeats)),
                         ("monolithic GaitSkeleton FMU", lambda: monolithic(a.repeats))):
            print(f"{PROG}: {name} ...", flush=True)
            res[name] = fn()
        if not a.no_opensim:
            print(f"{PROG}: OpenSim gait10dof18musc ...", flush=True)
            res["OpenSim 4.6 gait10dof18musc"] = opensim(a.opensim_t_end, a.repeats)
    ref = res.get("OpenSim 4.6 gait10dof18musc")
    ref_per = ref["median_s"] / ref["t_reached"] if ref and ref.get("t_reached") else float("nan")
    print(f"\n{PROG}: {len(ssp_mod.components())}-FMU gait system, {T_END:g} s at {H * 1e3:g} ms, median of {a.repeats}; 'whole' includes "
          "start-up, loading and initialisation, 'stepping' the step loop alone (OpenSim: integrate() alone)")
    print(f"{'runner':30s} {'reached s':>9s} {'whole ms/sim s':>14s} {'OpenSim/whole':>13s} {'stepping ms/sim s':>17s} "
          f"{'OpenSim/stepping':>16s}")
    for name, r in res.items():
        if "median_s" not in r:
            print(f"{name:30s} {r['error']}")
            continue
        tr = r["t_reached"] or float("nan")
        whole = r["median_s"] / tr
        step = r.get("step_s", r["median_s"] if name.startswith("OpenSim") else float("nan")) / tr
        print(f"{name:30s} {r['t_reached']:9.3f} {whole * 1e3:14.1f} {ref_per / whole:13.2f} {step * 1e3:17.1f} "
              f"{ref_per / step:16.2f}" + (f"  ({r['error']})" if r.get("error") else ""))
    return 0


if __name__ == "__main__":
    run_main(main, PROG)
