"""Benchmark (not a test, no timing assertions): a 10 deg saccade over 0.2 s of the eye plant, three ways.

(a) in-process: biomech::ocular::OcularPlant::advance at 0.1 ms steps, the code behind the FMU's
    doStep, from `cargo run --release -p biomech --example ocular_bench` (the packaged FMU
    in-process, through fmu-bench's fmu-steps runner, is in scripts/wp_ocular.py);
(b) FMPy: the packaged target/fmu/OcularPlant.fmu, doStep at 0.1 ms + getReal(theta) per step;
(c) scipy: the independent solve of the same ten equations (movesim/ocular_reference.py, ChapterEyePlant),
    Radau and LSODA at rtol = atol = 1e-9, output every 0.1 ms, with the FMU's pulse-step and
    initial state.

Only the stepping / solving is timed (the rule's pulse-width bisection is reported separately).
Medians of --repeats runs; ratios scipy/in-process and scipy/FMPy.

    .venv/bin/python scripts/bench_ocular.py [--repeats 5] [--amplitude 10] [--t-end 0.2]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

H = 1e-4


def in_process(amp: float, t_end: float, repeats: int) -> dict:
    cmd = ["cargo", "run", "--release", "-q", "-p", "biomech", "--example", "ocular_bench", "--",
           "--amplitude", str(amp), "--t-end", str(t_end), "--step", str(H), "--repeats", str(repeats)]
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if p.returncode != 0:
        last = (p.stderr.strip().splitlines() or ["?"])[-1]
        raise RuntimeError(f"cargo example ocular_bench failed: {last}")
    return json.loads(p.stdout.strip().splitlines()[-1])


def fmpy_runs(amp: float, t_end: float, repeats: int):
    from movesim.slave import Slave

    times, inits, theta = [], [], None
    for _ in range(repeats):
        s = Slave("OcularPlant")
        t0 = time.perf_counter()
        s.init(amplitude=amp)
        inits.append(time.perf_counter() - t0)
        vr = [s.vr("theta")]
        n = int(round(t_end / H))
        do_step, get = s.fmu.doStep, s.fmu.getReal
        th = [0.0] * n
        t0 = time.perf_counter()
        for i in range(n):
            do_step(currentCommunicationPoint=i * H, communicationStepSize=H)
            th[i] = get(vr)[0]
        times.append(time.perf_counter() - t0)
        theta = th
        s.close()
    return times, inits, theta


def scipy_runs(amp: float, t_end: float, repeats: int, method: str):
    import numpy as np
    from movesim.ocular import START_OUTPUTS, run_fmu
    from movesim.ocular_reference import ChapterEyePlant, pulse_step_of, solve_reference

    r = run_fmu(amplitude=amp, t_end=H)  # the FMU's parameters, pulse-step and initial state
    plant = ChapterEyePlant(r.used)
    x0 = [r.start[k] for k in START_OUTPUTS]
    ps = pulse_step_of(r)
    t_eval = np.arange(int(round(t_end / H)) + 1) * H
    times, theta = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        y = solve_reference(plant, x0, ps, t_eval, method=method, rtol=1e-9, atol=1e-9)
        times.append(time.perf_counter() - t0)
        theta = y[0, 1:]
    return times, theta


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--amplitude", type=float, default=10.0)
    ap.add_argument("--t-end", type=float, default=0.2)
    args = ap.parse_args()
    if args.repeats < 1 or not args.t_end > 0:
        raise ValueError("--repeats must be >= 1 and --t-end > 0")
    med = statistics.median
    print(f"{args.amplitude:g} deg saccade, {args.t_end:g} s, {int(round(args.t_end / H))} steps of {H * 1e3:g} ms, "
          f"medians of {args.repeats} runs")
    ip = in_process(args.amplitude, args.t_end, max(args.repeats, 7))
    t_ip = ip["median_s"]
    print(f"(a) in-process (Rust advance, Dopri5 1e-8): {t_ip * 1e3:9.3f} ms   "
          f"[rule solve {ip['rule_s'] * 1e3:.1f} ms; {ip['accepted']} steps, {ip['f_evals']} f-evals; "
          f"theta(end) = {ip['theta_end']:.6f}]")
    import numpy as np

    tf, ti, th_f = fmpy_runs(args.amplitude, args.t_end, args.repeats)
    th_f = np.array(th_f)
    t_f = med(tf)
    print(f"(b) FMPy doStep + getReal:                  {t_f * 1e3:9.3f} ms   "
          f"[init incl. rule solve {med(ti) * 1e3:.1f} ms; theta(end) = {th_f[-1]:.6f}]")
    res = {}
    for method in ("Radau", "LSODA"):
        ts, th_s = scipy_runs(args.amplitude, args.t_end, args.repeats, method)
        res[method] = med(ts)
        print(f"(c) scipy {method:5s} rtol 1e-9:                {res[method] * 1e3:9.3f} ms   "
              f"[max |theta - theta_FMPy| = {np.max(np.abs(th_s - th_f)):.1e} deg]")
    for method, t_s in res.items():
        print(f"ratios ({method}): scipy/in-process = {t_s / t_ip:8.0f}x, scipy/FMPy = {t_s / t_f:6.1f}x, "
              f"FMPy/in-process = {t_f / t_ip:6.1f}x")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except Exception as e:  # one line, non-zero exit
        print(f"bench_ocular: error: {type(e).__name__}: {e}", file=sys.stderr)
        sys.exit(1)
