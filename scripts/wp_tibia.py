#!/usr/bin/env python3
"""Work-precision of the TibiaStress FMU: wall time against the error of the section discretisation (n_sections).

A benchmark, not a test: nothing here asserts on time.  TibiaStress is algebraic (no integrator): at each of its
n_sections evenly spaced cross sections it evaluates the beam formulas exactly, so its "precision" is how well N
sections represent the stress along the whole bone.  Two errors, over N in --sections:

  interpolation  max over the bone (4001 points) and the four cortex sites of |piecewise-linear interpolant of the
                 N section stresses - the stress along the bone| [MPa]
  peak           |max_k |sigma_k| - max over the bone of |sigma|| [MPa] (what sigma_max / sigma_min miss between
                 sections)
  (closed form also as the worst case over 11 attachments zeta_a in 0.20-0.30 m: the error depends on where the
  kink falls between sections, and the grids of N = 51 and 101 share every other section)

against two truths:

  closed form    a cantilever-like case with an exact answer: a square tube (polygon 30 mm with a 20 mm hole, the
                 section of tests/test_stress.py's hollow-polygon case: I = (a^4 - a_i^4)/12, I_eta_xi = 0), a
                 transverse knee force F_1 (eta), a muscle force F_2 (eta) at zeta_a = --kink off every section grid,
                 the ankle force and couple that balance them (reactions = included; residual = ankle, which takes
                 up only what the case without muscles, sigma_nm, leaves: the full case is balanced, and the check
                 at the section points below would show a load that were not).  The internal moment on the +zeta face is
                 M_xi(zeta) = F_1 zeta + F_2 (zeta - zeta_a) [zeta > zeta_a] (dM/dzeta = zeta x F, as
                 tests/test_stress.py's shear case), and sigma = -M_xi eta / I at the anterior (eta = +a/2) and
                 posterior cortex, 0 at the medial and lateral: piecewise linear with its peak at the kink.  The
                 section-point values are also compared with the formula (they have no discretisation error).
  finest N       a walk-like load sequence on the default (parametric) tibia with the default reactions = chapter
                 and residual = distribute: the stance-like instant of tests/test_stress.py (joint reactions of
                 about body weight, soleus and patellar ligament) scaled over a 0.6 s stance at 10 ms steps by
                 hand-made profiles (double hump of the joint reactions, soleus rising, patellar ligament falling);
                 the truth is the FMU at N = 101 (its maximum), its own interpolant not being exact.

Times, both runners in the same run: per communication step (set the inputs, doStep, get the 4 N section stresses
and sigma_max / sigma_min) and per instantiate + initialise (fmi2Instantiate, the parameters, setup, enter/exit
initialisation), medians of --repeats; in-process = the Rust runner fmu-steps (fmu-bench/src/bin/fmu-steps.rs),
FMPy = the same unpacked FMU through FMPy.

Output: out/wp_tibia.csv (one row per runner, case and N), out/wp_tibia.png, the table on stdout.  Run time: 15 s
on 2 busy cores (--quick: 3 s).

Usage:
    .venv/bin/python scripts/wp_tibia.py [--repeats 5] [--sections 3,5,...] [--quick] [--no-build]
"""
from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
from movesim.bench import Fail, fmu_steps, release_binaries, report_error, write_rows  # noqa: E402
from movesim.tibia_closed_form import (CORTICES, LENGTH, cantilever_loads, cantilever_sigma, interp_error,  # noqa: E402
                                       peak, tube_parameters)
from movesim.cli import Parser, positive, positive_int  # noqa: E402

PROG = "wp_tibia.py"
SECTIONS = [3, 5, 7, 11, 16, 21, 31, 41, 51, 76, 101]
QUICK_SECTIONS = [3, 11, 51, 101]
KINKS = np.linspace(0.20, 0.30, 11) + 1.234e-4  # the worst case over these attachments (off the grids' common points)
H_WALK, T_WALK = 0.01, 0.6
# the stance-like instant of tests/test_stress.py (and scripts/stress_stance.py)
STANCE = {
    "F_knee_zeta": 780.0, "F_ankle_zeta": -780.0,
    "muscle[1].F_zeta": 2000.0, "muscle[1].F_eta": -150.0, "muscle[2].F_zeta": -1400.0, "muscle[2].F_eta": 250.0,
}
ATTACH = {"muscle[1].r_zeta": 0.12, "muscle[1].r_eta": -0.012, "muscle[2].r_zeta": 0.05, "muscle[2].r_eta": 0.02}


def walk_rows():
    """The walk-like load sequence: (input names, rows at t_i = i H_WALK) over the stance."""
    u = np.arange(int(round(T_WALK / H_WALK))) * H_WALK / T_WALK
    hump = (np.sin(np.pi * u) + 0.25 * np.sin(3 * np.pi * u)) / 1.0  # double hump, 0 at both ends
    soleus, patellar = u**2, (1 - u) ** 2
    names = list(STANCE)
    scale = {"F_knee_zeta": hump, "F_ankle_zeta": hump, "muscle[1].F_zeta": soleus, "muscle[1].F_eta": soleus,
             "muscle[2].F_zeta": patellar, "muscle[2].F_eta": patellar}
    rows = np.column_stack([STANCE[k] * scale[k] for k in names])
    return names, rows.tolist()


def record_names(n: int):
    return [f"sigma_{c}[{k}]" for c in CORTICES for k in range(1, n + 1)] + ["sigma_max", "sigma_min"]


def split(n: int, vals: np.ndarray) -> dict:
    """The recorded row of record_names(n) as {site: stresses of the N sections}."""
    return {c: vals[j * n:(j + 1) * n] for j, c in enumerate(CORTICES)}


# --- the runners ---------------------------------------------------------------------------------------
def inprocess(exe, fmu_dir, n, sets, inputs, t_end, h, repeats):
    """(median per step [s], median instantiate + init [s], first instantiate + init [s], {name: array})."""
    rec = record_names(n) + [f"zeta[{k}]" for k in range(1, n + 1)]
    runs, data = fmu_steps(exe, fmu_dir, sets | {"n_sections": n}, h, t_end, repeats, record=rec, inputs=inputs)
    per_step = statistics.median(r["wall_s"] / r["steps"] for r in runs)
    inits = [r["instantiate_s"] + r["init_s"] for r in runs]
    return per_step, statistics.median(inits), inits[0], data


def fmpy_run(n, sets, inputs, t_end, h, repeats):
    from movesim.slave import Slave

    steps_n = int(round(t_end / h))
    names, rows = inputs if inputs else ([], [])
    steps_n = min(steps_n, len(rows)) if inputs else steps_n
    per_step, inits, last = [], [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        s = Slave("TibiaStress", instance_name="wp")
        try:
            s.init(**(sets | {"n_sections": n}))
            inits.append(time.perf_counter() - t0)
            vin = [s.vr(k) for k in names]
            vout = [s.vr(k) for k in record_names(n)]
            do_step, get, set_ = s.fmu.doStep, s.fmu.getReal, s.fmu.setReal
            out = []
            t0 = time.perf_counter()
            for i in range(steps_n):
                if vin:
                    set_(vin, rows[i])
                do_step(currentCommunicationPoint=i * h, communicationStepSize=h)
                out.append(get(vout))
            per_step.append((time.perf_counter() - t0) / max(steps_n, 1))
            last = np.array(out)
        finally:
            s.close()
    return statistics.median(per_step), statistics.median(inits), last


# --- the run -------------------------------------------------------------------------------------------
def main(argv=None) -> int:
    ap = Parser(prog=PROG, description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=positive_int, default=5, help="runs per point; median (default 5)")
    ap.add_argument("--sections", default=",".join(map(str, SECTIONS)), help="the n_sections swept (3..101)")
    ap.add_argument("--kink", type=positive, default=0.2468, help="the closed form's muscle attachment zeta_a [m]")
    ap.add_argument("--quick", action="store_true", help=f"N in {QUICK_SECTIONS}, 2 repeats (a smoke run)")
    ap.add_argument("--no-build", action="store_true", help="do not run cargo build")
    ap.add_argument("--out", default=str(ROOT / "out"), help="output directory (default out/)")
    args = ap.parse_args(argv)
    try:
        sections = QUICK_SECTIONS if args.quick else [int(x) for x in args.sections.split(",")]
    except ValueError:
        ap.error(f"--sections: not a list of whole numbers: {args.sections!r}")
    if any(not 3 <= n <= 101 for n in sections):
        ap.error("--sections: each N in 3..101")
    if not 0 < args.kink < LENGTH:
        ap.error(f"--kink: inside the bone (0, {LENGTH})")
    repeats = 2 if args.quick else args.repeats
    n_ref = 101
    t_start = time.perf_counter()
    rows = []
    try:
        try:
            from movesim.slave import Slave, fmu_path
        except ImportError as e:
            raise Fail(f"{e} (use the project venv: .venv/bin/python)")
        fmu_path("TibiaStress")
        exe, = release_binaries(("fmu-steps",), args.no_build)
        probe = Slave("TibiaStress", instance_name="probe")
        fmu_dir = probe.unzipdir
        probe.close()
        z_fine = np.linspace(0.0, LENGTH, 4001)

        # closed form: one step (the loads are set before initialisation)
        exact = cantilever_sigma(z_fine, args.kink)
        sets_cf = tube_parameters() | cantilever_loads(args.kink)
        for n in sections:
            per, init, init0, d = inprocess(exe, fmu_dir, n, sets_cf, None, 1e-3, 1e-3, repeats)
            z = np.array([d[f"zeta[{k}]"][-1] for k in range(1, n + 1)])
            sig = split(n, np.array([d[k][-1] for k in record_names(n)]))
            at_points = max(float(np.max(np.abs(sig[c] - cantilever_sigma(z, args.kink)[c]))) for c in CORTICES)
            e_int = interp_error(z, sig, z_fine, exact)
            e_peak = abs(peak(sig) - peak(exact))
            # the worst case over where the kink falls between sections (in-process, errors only)
            w_int, w_peak = e_int, e_peak
            for kink in KINKS:
                _, _, _, dk = inprocess(exe, fmu_dir, n, tube_parameters() | cantilever_loads(kink), None, 1e-3, 1e-3, 1)
                sk = split(n, np.array([dk[k][-1] for k in record_names(n)]))
                ex = cantilever_sigma(z_fine, kink)
                at_points = max([at_points] + [float(np.max(np.abs(sk[c] - cantilever_sigma(z, kink)[c]))) for c in CORTICES])
                w_int, w_peak = max(w_int, interp_error(z, sk, z_fine, ex)), max(w_peak, abs(peak(sk) - peak(ex)))
            fper, finit, _ = fmpy_run(n, sets_cf, None, 1e-3, 1e-3, repeats)
            for rn, p, i in (("in-process", per, init), ("FMPy", fper, finit)):
                rows.append(dict(runner=rn, case="closed form", n_sections=n, per_step_s=p, init_s=i,
                                 first_init_s=init0 if rn == "in-process" else "", err_interp_MPa=e_int,
                                 err_peak_MPa=e_peak, err_at_sections_MPa=at_points, worst_interp_MPa=w_int,
                                 worst_peak_MPa=w_peak))
        print(f"closed form done ({time.perf_counter() - t_start:.0f} s)", flush=True)

        # walk-like sequence against the finest N
        names, wrows = walk_rows()
        sets_w = ATTACH | dict(zip(names, wrows[0]))
        res = {}
        for n in sorted(set(sections) | {n_ref}):
            per, init, init0, d = inprocess(exe, fmu_dir, n, sets_w, (names, wrows), T_WALK, H_WALK, repeats)
            fper, finit, fvals = fmpy_run(n, sets_w, (names, wrows), T_WALK, H_WALK, repeats)
            z = np.array([d[f"zeta[{k}]"][-1] for k in range(1, n + 1)])
            vals = np.column_stack([d[k] for k in record_names(n)])[1:]  # after each step
            same = float(np.max(np.abs(vals - fvals)))
            res[n] = (z, vals, per, init, init0, fper, finit, same)
        z_r, v_r = res[n_ref][0], res[n_ref][1]
        for n in sections:
            z, vals, per, init, init0, fper, finit, same = res[n]
            e_int = max(interp_error(z, split(n, vals[i]), z_r, split(n_ref, v_r[i])) for i in range(len(vals)))
            e_peak = max(abs(peak(split(n, vals[i])) - peak(split(n_ref, v_r[i]))) for i in range(len(vals)))
            for rn, p, i in (("in-process", per, init), ("FMPy", fper, finit)):
                rows.append(dict(runner=rn, case="walk vs N=101", n_sections=n, per_step_s=p, init_s=i,
                                 first_init_s=init0 if rn == "in-process" else "", err_interp_MPa=e_int,
                                 err_peak_MPa=e_peak, inprocess_vs_fmpy_MPa=same))
        print(f"walk done ({time.perf_counter() - t_start:.0f} s)", flush=True)
    except Exception as e:  # Fail, FMPy, OpenSim or scipy errors: one line
        return report_error(PROG, e)

    by = {(r["runner"], r["case"], r["n_sections"]): r for r in rows}
    print()
    print("TibiaStress over n_sections: errors [MPa]; per step (set inputs, doStep, get 4N stresses) and per "
          "instantiate + initialise [ms], medians; in-process / FMPy")
    for case in ("closed form", "walk vs N=101"):
        print(f"--- {case}" + (f" (peak |sigma| {peak(cantilever_sigma(np.linspace(0, LENGTH, 4001), args.kink)):.3f} MPa "
                               f"at the kink zeta_a = {args.kink} m)" if case == "closed form" else ""))
        extra = "at sections" if case == "closed form" else "in-p vs FMPy"
        worst = "worst: interp / peak" if case == "closed form" else ""
        print(f"{'N':>4} | {'interp':>9} {'peak':>9} {worst:>20} {extra:>12} | {'step in-p':>9} {'step FMPy':>9} | "
              f"{'init in-p':>9} {'(first)':>9} {'init FMPy':>9}")
        for n in sections:
            a, b = by[("in-process", case, n)], by[("FMPy", case, n)]
            x = a.get("err_at_sections_MPa", a.get("inprocess_vs_fmpy_MPa"))
            w = f"{a['worst_interp_MPa']:.2e} / {a['worst_peak_MPa']:.2e}" if case == "closed form" else ""
            print(f"{n:>4} | {a['err_interp_MPa']:>9.2e} {a['err_peak_MPa']:>9.2e} {w:>20} {x:>12.1e} | "
                  f"{a['per_step_s'] * 1e3:>9.4f} {b['per_step_s'] * 1e3:>9.4f} | {a['init_s'] * 1e3:>9.3f} "
                  f"{a['first_init_s'] * 1e3:>9.3f} {b['init_s'] * 1e3:>9.3f}")

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    cols = ["runner", "case", "n_sections", "per_step_s", "init_s", "first_init_s", "err_interp_MPa", "err_peak_MPa",
            "err_at_sections_MPa", "worst_interp_MPa", "worst_peak_MPa", "inprocess_vs_fmpy_MPa"]
    write_rows(out / "wp_tibia.csv", cols, rows)
    plot(out / "wp_tibia.png", by, sections)
    print(f"\nwrote {out / 'wp_tibia.csv'}, {out / 'wp_tibia.png'}; run time {time.perf_counter() - t_start:.0f} s")
    return 0


def plot(path, by, sections):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 3, figsize=(15, 4.6))
    for case, mk in (("closed form", "o"), ("walk vs N=101", "s")):
        ns = [n for n in sections if by[("in-process", case, n)]["err_interp_MPa"] > 0]
        for j, (key, label) in enumerate((("per_step_s", "per step"), ("init_s", "per instantiate + initialise"))):
            p = ax[j]
            for rn, c in (("in-process", "C0"), ("FMPy", "C1")):
                p.plot([by[(rn, case, n)]["err_interp_MPa"] for n in ns], [by[(rn, case, n)][key] * 1e3 for n in ns],
                       mk + "-", ms=4, color=c, alpha=1.0 if case == "closed form" else 0.6, label=f"{rn}, {case}")
            p.set_xscale("log")
            p.set_yscale("log")
            p.set_xlabel("max interpolation error along the bone [MPa]")
            p.set_ylabel(f"wall time {label} [ms]")
            p.set_title(f"TibiaStress: {label}")
            p.legend(fontsize=7)
        q = ax[2]
        pos = lambda x: x if x > 0 else np.nan  # noqa: E731  (the walk's N = 101 is its own truth)
        q.loglog(sections, [pos(by[("in-process", case, n)]["err_interp_MPa"]) for n in sections], mk + "-",
                 ms=4, label=f"interpolation, {case}")
        q.loglog(sections, [pos(by[("in-process", case, n)]["err_peak_MPa"]) for n in sections], mk + "--",
                 ms=4, label=f"peak |sigma|, {case}")
    q.loglog(sections, [by[("in-process", "closed form", n)]["worst_interp_MPa"] for n in sections], "^:", ms=4,
             label="interpolation, closed form, worst over 11 attachments")
    q.set_xlabel("n_sections")
    q.set_ylabel("error [MPa]")
    q.set_title("discretisation error against N")
    q.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
