#!/usr/bin/env python3
"""Benchmark (not a test, no timing assertions): the gait model in-process, through FMPy, and OpenSim 4.6.

One run, three runners, every measurement the median of --repeats:

(a) in-process: `cargo run --release -p biomech --example gait_bench` (biomech/examples/gait_bench.rs,
    the code behind the GaitSkeleton FMU's doStep): one right-hand side of the skeleton and of the
    monolithic model, and --t-end s at 1 ms communication steps of the passive skeleton
    (muscles = external, zero tendon forces) and of the monolithic model (ten massless
    musculotendons inside, constant excitation --excitation), from the 14 % state;
(b) FMPy: target/fmu/GaitSkeleton.fmu, the same two runs, doStep at 1 ms + getReal(q) per step;
(c) OpenSim 4.6: gait10dof18musc (data/opensim_gait10dof18musc.osim; 10 coordinates,
    18 Millard2012EquilibriumMuscles, 56 states), all excitations constant (PrescribedController,
    Constant --excitation), activations set to it, model.equilibrateMuscles, then
    opensim.Manager (RungeKuttaMerson, accuracy --opensim-accuracy) integrate over --opensim-t-end
    s, timed with perf_counter around integrate only; its "one right-hand side" is one
    realizeAcceleration of the start state (after invalidating it with setTime).
    Start (--opensim-start): `ik` = the IK file's coordinates and speeds at 14 % of the right-leg
    cycle (t = 0.7912 s of opensim_subject01_walk_IK.mot, the instant the in-process model starts
    from), or `default` = the model's default pose at rest. The model has no ground contact, so
    it falls freely; the simulated time reached is reported and times are per simulated second.

Printed: a table of wall time per simulated second and the ratios OpenSim/in-process,
OpenSim/FMPy, and OpenSim RHS / our RHS.

    .venv/bin/python scripts/bench_gait.py [--repeats 5] [--t-end 0.55] [--opensim-t-end 0.5]
        [--opensim-accuracy 1e-4] [--excitation 0.1] [--rtol R] [--build-fmu]
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
from movesim.cli import Parser, positive, positive_int  # noqa: E402
from movesim.bench import Fail, last_line  # noqa: E402
from movesim.opensim_gait import OSIM, opensim_runs  # noqa: E402
from movesim.gait.names import MUSCLES  # noqa: E402

PROG = "bench_gait.py"
H = 1e-3

med = statistics.median


# --- (a) in-process --------------------------------------------------------------------------
def in_process(t_end: float, u: float, repeats: int, rtol: float | None) -> dict:
    b = subprocess.run(["cargo", "build", "--release", "-q", "-p", "biomech", "--example", "gait_bench"],
                       cwd=ROOT, capture_output=True, text=True)
    if b.returncode != 0:
        raise Fail(f"cargo build --example gait_bench failed: {last_line(b.stderr)}")
    exe = ROOT / "target" / "release" / "examples" / "gait_bench"
    cmd = [str(exe), "--t-end", str(t_end), "--step", str(H), "--excitation", str(u),
           "--repeats", str(max(repeats, 5))]
    if rtol is not None:
        cmd += ["--rtol", str(rtol)]
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if p.returncode != 0:
        raise Fail(f"gait_bench failed: {last_line(p.stderr)}")
    out = {}
    for line in p.stdout.splitlines():
        if line.startswith("{"):
            d = json.loads(line)
            out[d["case"]] = d
    missing = {"skeleton_rhs", "monolithic_rhs", "skeleton_sim", "monolithic_sim"} - out.keys()
    if missing:
        raise Fail(f"gait_bench printed no {', '.join(sorted(missing))}")
    return out


# --- (b) FMPy --------------------------------------------------------------------------------
def fmpy_runs(internal: bool, t_end: float, u: float, repeats: int, rtol: float | None) -> dict:
    from movesim.slave import Slave

    n = int(round(t_end / H))
    times, inits, reached, error = [], [], 0.0, ""
    for _ in range(repeats):
        s = Slave("GaitSkeleton")
        values = {"muscles": 2 if internal else 1}
        if internal:
            values.update({f"u_{m}": u for m in MUSCLES})
        if rtol is not None:
            values["rtol"] = rtol
        t0 = time.perf_counter()
        s.init(start=0.0, stop=t_end, **values)
        inits.append(time.perf_counter() - t0)
        vr = [s.vr(f"q[{i}]") for i in range(1, 9)]
        do_step, get = s.fmu.doStep, s.fmu.getReal
        done = n
        t0 = time.perf_counter()
        try:
            for i in range(n):
                do_step(currentCommunicationPoint=i * H, communicationStepSize=H)
                get(vr)
        except Exception as e:  # an FMU discard/error ends the run; report how far it got
            done, error = i, f"{type(e).__name__}: {e}"
        times.append(time.perf_counter() - t0)
        reached = done * H
        s.close()
    return {"median_s": med(times), "init_s": med(inits), "t_reached": reached, "error": error}


# --- report ----------------------------------------------------------------------------------
def per_sim(d: dict) -> float:
    return d["median_s"] / d["t_reached"] if d["t_reached"] > 0 else float("nan")


def main() -> int:
    ap = Parser(prog=PROG, description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=positive_int, default=5, help="timed runs of each case (median reported)")
    ap.add_argument("--t-end", type=positive, default=0.55, help="simulated time of our model [s]")
    ap.add_argument("--opensim-t-end", type=positive, default=0.5, help="simulated time of OpenSim [s]")
    ap.add_argument("--opensim-accuracy", type=positive, default=1e-4, help="OpenSim integrator accuracy")
    ap.add_argument("--opensim-start", choices=["ik", "default"], default="ik")
    ap.add_argument("--excitation", type=float, default=0.1, help="constant excitation of every muscle")
    ap.add_argument("--rtol", type=positive, default=None, help="our integrator's rtol (default: the FMU's 1e-6)")
    ap.add_argument("--build-fmu", action="store_true", help="run `cargo xtask fmu` first")
    args = ap.parse_args()
    if not 0.0 <= args.excitation <= 1.0:
        raise Fail("--excitation must be in [0, 1]")
    if not OSIM.exists():
        raise Fail(f"{OSIM} is missing")
    if args.build_fmu:
        b = subprocess.run(["cargo", "xtask", "fmu"], cwd=ROOT, capture_output=True, text=True)
        if b.returncode != 0:
            raise Fail(f"cargo xtask fmu failed: {last_line(b.stderr)}")
    load0 = os.getloadavg()
    print(f"gait: {args.t_end:g} s at {H * 1e3:g} ms steps (ours), {args.opensim_t_end:g} s (OpenSim), "
          f"excitation {args.excitation:g}, medians of {args.repeats} runs; load average {load0[0]:.2f} on "
          f"{os.cpu_count()} cores")

    ip = in_process(args.t_end, args.excitation, args.repeats, args.rtol)
    fe = fmpy_runs(False, args.t_end, args.excitation, args.repeats, args.rtol)
    fi = fmpy_runs(True, args.t_end, args.excitation, args.repeats, args.rtol)
    os_ = opensim_runs(args.opensim_t_end, args.excitation, args.opensim_accuracy, args.opensim_start, args.repeats)

    rtol = ip["skeleton_sim"]["rtol"]
    print(f"\nours: Dopri5 rtol {rtol:g}, atol {ip['skeleton_sim']['atol']:g}, restarted every 1 ms step; "
          f"OpenSim: RungeKuttaMerson accuracy {args.opensim_accuracy:g}, variable steps "
          f"({os_['steps']} steps, states recorded each step), start = {args.opensim_start}, {os_['n_states']} states;"
          f"\n  no ground contact in gait10dof18musc: pelvis_ty {os_['pelvis_ty'][0]:.3f} -> {os_['pelvis_ty'][1]:.3f} m (free fall)")
    rows = [
        ("(a) in-process skeleton (passive)", ip["skeleton_sim"]),
        ("(a) in-process bare SkeletonOde", ip.get("skeleton_bare_sim")),
        ("(a) in-process monolithic", ip["monolithic_sim"]),
        ("(b) FMPy skeleton (passive)", fe),
        ("(b) FMPy monolithic", fi),
        ("(c) OpenSim gait10dof18musc", os_),
    ]
    w_os = per_sim(os_)
    print(f"\n{'runner':36s} {'wall [ms]':>10s} {'sim [s]':>8s} {'ms / sim s':>11s} {'OpenSim / it':>13s}")
    for name, d in rows:
        if d is None:
            continue
        w = per_sim(d)
        print(f"{name:36s} {d['median_s'] * 1e3:10.2f} {d['t_reached']:8.3f} {w * 1e3:11.2f} {w_os / w:12.1f}x"
              + (f"   [stopped: {d['error']}]" if d.get("error") else ""))
    print(f"\nright-hand side: OpenSim realizeAcceleration {os_['rhs_s'] * 1e6:8.2f} us")
    for name, key in (("skeleton (16 states)", "skeleton_rhs"), ("monolithic (36 states)", "monolithic_rhs")):
        t = ip[key]["median_s"]
        print(f"                 ours, {name:24s} {t * 1e6:6.2f} us   OpenSim RHS / ours = {os_['rhs_s'] / t:6.1f}x")
    sk = ip.get("skeleton_bare_sim", {})
    if "f_evals" in sk:
        print(f"\nours, bare skeleton over {sk['t_reached']:g} s: {sk['accepted']} accepted + {sk['rejected']} rejected "
              f"steps, {sk['f_evals']} RHS ({sk['f_evals'] / max(sk['t_reached'] / H, 1):.1f} per 1 ms step)")
    print(f"setup (not timed above): FMPy init {fe['init_s'] * 1e3:.1f} / {fi['init_s'] * 1e3:.1f} ms, "
          f"OpenSim load+init+equilibrate {os_['setup_s'] * 1e3:.1f} ms")
    aim = w_os / per_sim(ip["monolithic_sim"])
    print(f"aim (>= 100x faster per simulated second, monolithic in-process vs OpenSim): {aim:.1f}x")
    load1 = os.getloadavg()
    print(f"load average at the end {load1[0]:.2f}")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except Exception as e:  # one line, non-zero exit
        msg = str(e).strip().splitlines()[0] if str(e).strip() else ""
        kind = "" if isinstance(e, Fail) else f"{type(e).__name__}: "
        print(f"{PROG}: error: {kind}{msg}", file=sys.stderr)
        sys.exit(1)
