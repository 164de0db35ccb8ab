#!/usr/bin/env python3
"""Work-precision diagram of the OcularPlant FMU on a 10 deg and a 30 deg saccade, with scipy's solve_ivp of the same
equations as the independent anchor.

A benchmark, not a test: nothing here asserts on time.  Each run: the default plant, the FMU's pulse-step rule
(pulse_step = rule), onset 0.1 s, simulated to --t-end (0.4 s: the saccade and at least 0.2 s of fixation after it);
the error is max |theta - theta_ref| [deg] over the run's communication points (the master's view), against a
converged reference of the same model.  Runners, all in the same run:

  in-process  the packaged FMU in the Rust runner fmu-steps (fmu-bench/src/bin/fmu-steps.rs: fmi crate, no FMU code
              linked; Instant around the stepping loop doStep + getReal(theta))
  FMPy        the same unpacked FMU through FMPy, the same loop in Python (perf_counter around the loop)
  library     biomech::ocular::OcularPlant::advance, the code behind the FMU's doStep, from the example ocular_bench
              (cargo run -p biomech --example ocular_bench): the FMU has no rtol variable (modelDescription: its
              integrator is fixed at Dopri5 rtol = atol = 1e-8, biomech/src/ocular/mod.rs), so the integrator
              tolerance is swept here, where the pulse-step is still solved with the default plant
  master ZOH  the FMU with neural_input = inputs, its innervations n1, n2 set by the master at each communication
              point from the FMU's own pulse-step (its calculated parameters, sampled and held over the step): the
              coupling error of a master that drives the eye (in-process and FMPy)
  scipy       movesim/ocular_reference.py's ChapterEyePlant (an independent Python transcription of the chapter's ten
              equations, written for that test; not the FMU's code), solve_ivp Radau and LSODA over rtol = atol,
              output every 0.1 ms, piecewise over the pulse-step's pieces; timed around solve_reference

References: ours = the library at Dopri5 rtol --ref-rtol and --ref-step steps, checked against Dop853 at the same
rtol; scipy's = LSODA at --scipy-ref-rtol, checked against Radau at 1e-10; the two references against each other (the difference of two
transcriptions of the same equations, not an error of either).  The error split: integrator error
|theta(rtol, h) - theta(--split-rtol, h)| (step fixed, rtol swept, library) and communication-step error
|theta(--split-rtol, h) - theta_ref| (rtol tight, step swept: only the integrator's restart at every step, as the
pulse-step's switching times are integrated to exactly); the FMU's own step sweep at its fixed 1e-8, and the master's
ZOH coupling error.  Each runner's curve is its Pareto front (wp_muscle.front); the ratio scipy / ours is read by
log-log interpolation at --levels (wp_muscle.time_at).

Output: out/wp_ocular.csv (one row per runner, amplitude and setting), out/wp_ocular.png, the tables on stdout.
Run time: 27 s on 2 busy cores (load ~6) with the defaults (--quick, one amplitude: 8 s).

Usage:
    .venv/bin/python scripts/wp_ocular.py [--repeats 5] [--amplitudes 10,30] [--quick] [--no-build]
"""
from __future__ import annotations

import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
from movesim.bench import Fail, every, fmu_steps, front, last_line, max_err, release_binaries, report_error, time_at, write_rows  # noqa: E402
from movesim.ocular_reference import zoh_rows  # noqa: E402
from movesim.cli import Parser, positive, positive_int  # noqa: E402

PROG = "wp_ocular.py"
STEPS = [5e-5, 1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2]
RTOLS = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10]
SCIPY_RTOLS = [1e-3, 1e-4, 1e-6, 1e-8, 1e-10]
SCIPY_STEP = 1e-4  # scipy's output points
SCIPY_CHECK_RTOL = 1e-10  # Radau's check of scipy's reference (at 1e-11 Radau takes minutes: its Newton iterations)
FMU_RTOL = 1e-8  # the FMU's fixed Dopri5 rtol = atol (biomech/src/ocular/params.rs)
QUICK = dict(steps=[1e-4, 1e-3, 1e-2], rtols=[1e-4, 1e-6, 1e-8], scipy_rtols=[1e-4, 1e-8])


# --- the runners ---------------------------------------------------------------------------------------
def build(no_build: bool):
    return release_binaries(("fmu-steps", "ocular_bench"), no_build)


def library(exe, amp, step, t_end, repeats, rtol=None, method=None):
    """ocular_bench: (median wall [s] of the stepping runs, theta at the communication points)."""
    with tempfile.TemporaryDirectory(prefix="wp-ocular-") as d:
        out = Path(d) / "theta.csv"
        cmd = [str(exe), "--amplitude", repr(amp), "--t-end", repr(t_end), "--step", repr(step),
               "--repeats", str(repeats), "--csv", str(out)]
        if rtol is not None:
            cmd += ["--rtol", repr(rtol)]
        if method is not None:
            cmd += ["--method", method]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            raise Fail(f"ocular_bench failed: {last_line(p.stderr)}")
        res = json.loads(last_line(p.stdout))
        return res["median_s"], np.genfromtxt(out, delimiter=",", skip_header=1)[:, 1]


def fmpy_run(amp, step, t_end, repeats, zoh=None):
    """The FMU through FMPy: (median wall of the loop [s], theta at the communication points). zoh: rows of (n1, n2)
    at the communication points, neural_input = inputs."""
    from movesim.slave import Slave

    n = int(round(t_end / step))
    walls, th = [], None
    for _ in range(repeats):
        s = Slave("OcularPlant", instance_name="wp")
        try:
            if zoh is None:
                s.init(amplitude=amp)
            else:
                s.init(neural_input="inputs", n1=zoh[0][0], n2=zoh[0][1])
            vr, vin = [s.vr("theta")], [s.vr("n1"), s.vr("n2")]
            do_step, get, set_ = s.fmu.doStep, s.fmu.getReal, s.fmu.setReal
            out = [0.0] * (n + 1)
            out[0] = get(vr)[0]
            t0 = time.perf_counter()
            if zoh is None:
                for i in range(n):
                    do_step(currentCommunicationPoint=i * step, communicationStepSize=step)
                    out[i + 1] = get(vr)[0]
            else:
                for i in range(n):
                    set_(vin, zoh[i])
                    do_step(currentCommunicationPoint=i * step, communicationStepSize=step)
                    out[i + 1] = get(vr)[0]
            walls.append(time.perf_counter() - t0)
        finally:
            s.close()
        th = np.array(out)
    return statistics.median(walls), th


def scipy_setup(amp):
    """The independent transcription of movesim/ocular_reference.py with the FMU's parameters, pulse-step and start state."""
    from movesim.ocular import START_OUTPUTS, run_fmu
    from movesim.ocular_reference import ChapterEyePlant, pulse_step_of, solve_reference

    r = run_fmu(amplitude=amp, t_end=1e-4)
    plant = ChapterEyePlant(r.used)
    x0 = [r.start[k] for k in START_OUTPUTS]
    ps = pulse_step_of(r)

    def solve(method, rtol, t_eval, repeats):
        walls, y = [], None
        for _ in range(repeats):
            t0 = time.perf_counter()
            y = solve_reference(plant, x0, ps, t_eval, method=method, rtol=rtol, atol=rtol)
            walls.append(time.perf_counter() - t0)
        return statistics.median(walls), y[0]

    return solve, ps


# --- the run -------------------------------------------------------------------------------------------
def main(argv=None) -> int:
    ap = Parser(prog=PROG, description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=positive_int, default=5, help="runs per point (FMU, library); median (default 5)")
    ap.add_argument("--scipy-repeats", type=positive_int, default=1, help="runs per scipy point (default 1)")
    ap.add_argument("--amplitudes", default="10,30", help="saccade amplitudes [deg], comma-separated (default 10,30)")
    ap.add_argument("--t-end", type=positive, default=0.4, help="simulated time [s] (default 0.4; onset at 0.1 s)")
    ap.add_argument("--ref-rtol", type=positive, default=1e-12, help="our reference's Dopri5 rtol = atol (default 1e-12)")
    ap.add_argument("--ref-step", type=positive, default=5e-5, help="our reference's communication step [s] (default 5e-5)")
    ap.add_argument("--scipy-ref-rtol", type=positive, default=1e-11, help="scipy's reference LSODA rtol (default 1e-11)")
    ap.add_argument("--split-rtol", type=positive, default=1e-11, help="the tight rtol of the error split (default 1e-11)")
    ap.add_argument("--levels", default="1e-3,1e-5,1e-7", help="error levels [deg] at which the ratios are read")
    ap.add_argument("--quick", action="store_true", help="3 steps, 3 rtols, 2 scipy rtols (a smoke run)")
    ap.add_argument("--no-build", action="store_true", help="do not run cargo build")
    ap.add_argument("--out", default=str(ROOT / "out"), help="output directory (default out/)")
    args = ap.parse_args(argv)
    try:
        amps = [float(x) for x in args.amplitudes.split(",")]
        levels = [float(x) for x in args.levels.split(",")]
    except ValueError:
        ap.error("--amplitudes / --levels: not a list of numbers")
    steps, rtols, srtols = (QUICK["steps"], QUICK["rtols"], QUICK["scipy_rtols"]) if args.quick else (STEPS, RTOLS, SCIPY_RTOLS)
    T = args.t_end
    t_start = time.perf_counter()
    rows, pts = [], {}

    def row(runner, amp, w, e, method="", rtol="", step="", e_int="", e_step="", **extra):
        rows.append(dict(runner=runner, amplitude_deg=amp, method=method, rtol=rtol, step_s=step, wall_per_s_s=w,
                         max_err_deg=e, err_integrator_deg=e_int, err_step_deg=e_step) | extra)
        if w != "" and e != "":
            pts.setdefault((runner, amp), []).append((max(e, 1e-16), w))

    try:
        try:
            from movesim.slave import Slave, fmu_path
        except ImportError as e:
            raise Fail(f"{e} (use the project venv: .venv/bin/python)")
        fmu_path("OcularPlant")
        steps_exe, lib_exe = build(args.no_build)
        probe = Slave("OcularPlant", instance_name="probe")
        fmu_dir = probe.unzipdir
        probe.close()
        for h in steps + [SCIPY_STEP, 2 * args.ref_step]:
            every(h, args.ref_step)
            every(T, h)
        split = {}
        for amp in amps:
            # 1. references
            _, ref = library(lib_exe, amp, args.ref_step, T, 1, rtol=args.ref_rtol)
            _, ref853 = library(lib_exe, amp, args.ref_step, T, 1, rtol=args.ref_rtol, method="dop853")
            solve, ps = scipy_setup(amp)
            t_sc = np.arange(every(T, SCIPY_STEP) + 1) * SCIPY_STEP
            _, sref = solve("LSODA", args.scipy_ref_rtol, t_sc, 1)
            _, sref2 = solve("Radau", SCIPY_CHECK_RTOL, t_sc, 1)
            k_sc = every(SCIPY_STEP, args.ref_step)
            self_us, self_sc, model = max_err(ref853, ref), max_err(sref2, sref), max_err(sref, ref[::k_sc])
            print(f"{amp:g} deg: references (max |d theta| [deg]): ours Dopri5 vs Dop853 at rtol {args.ref_rtol:g}: "
                  f"{self_us:.1e}; scipy LSODA {args.scipy_ref_rtol:g} vs Radau {SCIPY_CHECK_RTOL:g}: {self_sc:.1e}; ours vs scipy "
                  f"(two transcriptions): {model:.1e}; theta(end) {ref[-1]:.6f} deg", flush=True)
            row("reference difference", amp, "", model, e_int=self_us, e_step=self_sc)

            # 2. the FMU over the communication step, both runners; the library at the FMU's rtol (same code?)
            for h in steps:
                k = every(h, args.ref_step)
                runs, rec = fmu_steps(steps_exe, fmu_dir, {"amplitude": amp}, h, T, args.repeats)
                w = statistics.median(r["wall_s"] for r in runs) / T
                th = rec["theta"]
                _, th_lib = library(lib_exe, amp, h, T, 1, rtol=FMU_RTOL)
                row("in-process", amp, w, max_err(th, ref[::k]), method="dopri5", rtol=FMU_RTOL, step=h,
                    init_s=statistics.median(r["instantiate_s"] + r["init_s"] for r in runs), fmu_vs_library_deg=max_err(th, th_lib))
                w, thf = fmpy_run(amp, h, T, args.repeats)
                row("FMPy", amp, w / T, max_err(thf, ref[::k]), method="dopri5", rtol=FMU_RTOL, step=h,
                    fmu_vs_library_deg=max_err(thf, th_lib))
                # the master's zero-order hold of the innervation
                zoh = zoh_rows(ps, np.arange(every(T, h)) * h)
                runs, rec = fmu_steps(steps_exe, fmu_dir, {"neural_input": 2, "n1": zoh[0][0], "n2": zoh[0][1]}, h, T,
                                      args.repeats, inputs=(["n1", "n2"], zoh))
                w = statistics.median(r["wall_s"] for r in runs) / T
                row("master ZOH in-process", amp, w, max_err(rec["theta"], ref[::k]), method="dopri5", rtol=FMU_RTOL,
                    step=h)
                w, thz = fmpy_run(amp, h, T, args.repeats, zoh=zoh)
                row("master ZOH FMPy", amp, w / T, max_err(thz, ref[::k]), method="dopri5", rtol=FMU_RTOL, step=h)
            print(f"  FMU done ({time.perf_counter() - t_start:.0f} s)", flush=True)

            # 3. the library over rtol x step: the error split
            for h in steps:
                k = every(h, args.ref_step)
                _, tight = library(lib_exe, amp, h, T, 1, rtol=args.split_rtol)
                e_step = max_err(tight, ref[::k])
                split[(amp, h)] = e_step
                for r in rtols:
                    w, th = library(lib_exe, amp, h, T, args.repeats, rtol=r)
                    row("library", amp, w / T, max_err(th, ref[::k]), method="dopri5", rtol=r, step=h,
                        e_int=max_err(th, tight), e_step=e_step)
            print(f"  library done ({time.perf_counter() - t_start:.0f} s)", flush=True)

            # 4. the anchor: scipy over rtol, against its own reference
            for method in ("Radau", "LSODA"):
                for r in srtols:
                    w, th = solve(method, r, t_sc, args.scipy_repeats)
                    row(f"scipy {method}", amp, w / T, max_err(th, sref), method=method, rtol=r, step=SCIPY_STEP,
                        err_vs_our_ref_deg=max_err(th, ref[::k_sc]))
            print(f"  scipy done ({time.perf_counter() - t_start:.0f} s)", flush=True)
    except Exception as e:  # Fail, FMPy, OpenSim or scipy errors: one line
        return report_error(PROG, e)

    runners = ["in-process", "FMPy", "library", "master ZOH in-process", "master ZOH FMPy", "scipy Radau", "scipy LSODA"]
    fronts = {(rn, a): front(pts.get((rn, a), [])) for rn in runners for a in amps}
    by = {(r["runner"], r["amplitude_deg"], r["rtol"], r["step_s"]): r for r in rows}

    print()
    print(f"the FMU (Dopri5 rtol {FMU_RTOL:g}, fixed) over the communication step: wall per simulated second [ms] / "
          "max |theta error| [deg]; 'same code': max |theta_FMU - theta_library| at the same rtol and step")
    for amp in amps:
        for rn in ("in-process", "FMPy", "master ZOH in-process", "master ZOH FMPy"):
            cells = " ".join(f"{h * 1e3:g}: {by[(rn, amp, FMU_RTOL, h)]['wall_per_s_s'] * 1e3:.3g}/"
                             f"{by[(rn, amp, FMU_RTOL, h)]['max_err_deg']:.1e}" for h in steps)
            print(f"{amp:>4g} deg {rn:>22}  {cells}")
        same = max(by[(rn, amp, FMU_RTOL, h)]["fmu_vs_library_deg"] for rn in ("in-process", "FMPy") for h in steps)
        print(f"{amp:>4g} deg {'same code':>22}  {same:.1e} deg")
    print()
    print(f"error split [deg] (library): integrator |theta(rtol, h) - theta({args.split_rtol:g}, h)|, rtol swept at "
          f"steps h | communication step |theta({args.split_rtol:g}, h) - theta_ref|, step swept")
    h_show = sorted({min(steps), min(steps, key=lambda h: abs(h - 1e-3)), max(steps)})
    for amp in amps:
        for h in h_show:
            cells = " ".join(f"{r:.0e}: {by[('library', amp, r, h)]['err_integrator_deg']:.1e}" for r in rtols)
            print(f"{amp:>4g} deg integrator at {h * 1e3:g} ms  {cells}")
        print(f"{amp:>4g} deg step error  " + " ".join(f"{h * 1e3:g} ms: {split[(amp, h)]:.1e}" for h in steps))

    print()
    print("speed at equal error: wall time per simulated second [ms] on each runner's front (log-log interpolation), "
          "scipy's error against its own reference; ratios scipy / ours")
    shown = ["in-process", "FMPy", "library", "scipy Radau", "scipy LSODA"]
    hdr = (f"{'A':>4} {'err [deg]':>9} | " + " ".join(f"{rn:>11}" for rn in shown)
           + f" | {'Rad/in-p':>8} {'LSO/in-p':>8} {'LSO/FMPy':>8} | notes")
    print(hdr)
    print("-" * len(hdr))
    for amp in amps:
        for lv in levels:
            got = {rn: time_at(fronts[(rn, amp)], lv) for rn in shown}
            cell = lambda rn: f"{got[rn][0] * 1e3:>11.3f}" if got[rn][0] is not None else f"{'-':>11}"  # noqa: E731

            def ratio(num, den):
                return f"{got[num][0] / got[den][0]:>8.1f}" if got[num][0] and got[den][0] else f"{'-':>8}"

            notes = "; ".join(f"{rn}: {got[rn][1]}" for rn in shown if got[rn][1])
            print(f"{amp:>4g} {lv:>9.0e} | " + " ".join(cell(rn) for rn in shown)
                  + f" | {ratio('scipy Radau', 'in-process')} {ratio('scipy LSODA', 'in-process')} "
                  f"{ratio('scipy LSODA', 'FMPy')} | {notes}")
    print("('cheapest': every point of that runner is more accurate than the level, its cheapest time is used: an upper "
          "bound; a ratio with it in the numerator is an upper bound, in the denominator a lower bound)")

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    cols = ["runner", "amplitude_deg", "method", "rtol", "step_s", "wall_per_s_s", "max_err_deg", "err_integrator_deg",
            "err_step_deg", "err_vs_our_ref_deg", "fmu_vs_library_deg", "init_s"]
    write_rows(out / "wp_ocular.csv", cols, rows)
    plot(out / "wp_ocular.png", pts, fronts, amps, runners, by, rtols, steps, h_show, split, levels)
    print(f"\nwrote {out / 'wp_ocular.csv'}, {out / 'wp_ocular.png'}; run time {time.perf_counter() - t_start:.0f} s")
    return 0


def plot(path, pts, fronts, amps, runners, by, rtols, steps, h_show, split, levels):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colours = {"in-process": "C0", "FMPy": "C1", "library": "C2", "master ZOH in-process": "C4", "master ZOH FMPy": "C6",
               "scipy Radau": "C3", "scipy LSODA": "C5"}
    fig, ax = plt.subplots(2, len(amps), figsize=(6.0 * len(amps), 8.4), squeeze=False)
    for j, amp in enumerate(amps):
        p = ax[0][j]
        for rn in runners:
            ps = pts.get((rn, amp), [])
            if not ps:
                continue
            p.scatter([x[0] for x in ps], [x[1] * 1e3 for x in ps], s=8, alpha=0.25, color=colours[rn])
            fr = fronts[(rn, amp)]
            p.plot([x[0] for x in fr], [x[1] * 1e3 for x in fr], "o-", ms=3, color=colours[rn], label=rn)
        for lv in levels:
            p.axvline(lv, color="0.8", lw=0.8, zorder=0)
        p.set_xscale("log")
        p.set_yscale("log")
        p.set_title(f"{amp:g} deg saccade")
        p.set_xlabel("max |theta error| [deg] (scipy: vs its own reference)")
        if j == 0:
            p.set_ylabel("wall time per simulated second [ms]")
        p.legend(fontsize=7)
        q = ax[1][j]
        for i, h in enumerate(h_show):
            e = [by[("library", amp, r, h)]["err_integrator_deg"] for r in rtols]
            q.loglog(rtols, [x if x > 0 else np.nan for x in e], "s-", ms=3, color=f"C{i}",
                     label=f"integrator (library), step {h * 1e3:g} ms (x = rtol)")
        q.loglog(steps, [split[(amp, h)] or np.nan for h in steps], "^-", ms=3, color="C7",
                 label="communication step (library, tight rtol) (x = step [s])")
        q.loglog(steps, [by[("in-process", amp, FMU_RTOL, h)]["max_err_deg"] for h in steps], "o--", ms=3, color="C0",
                 label=f"the FMU at its rtol {FMU_RTOL:g} (x = step [s])")
        q.loglog(steps, [by[("master ZOH in-process", amp, FMU_RTOL, h)]["max_err_deg"] for h in steps], "v--", ms=3,
                 color="C4", label="master ZOH of the innervation (x = step [s])")
        q.set_xlabel("rtol, or communication step [s]")
        if j == 0:
            q.set_ylabel("max |theta error| [deg]")
        q.set_title(f"error split, {amp:g} deg")
        q.legend(fontsize=6)
    fig.suptitle("OcularPlant FMU: work-precision, against scipy solve_ivp of the same equations (movesim/ocular_reference.py)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
