#!/usr/bin/env python3
"""Millard et al. (2013) benchmark: our Musculotendon FMU (both contraction models) vs OpenSim.

Runs the 1 s sinusoidal path l_mt(t) = l0 cos(alpha0) + l_ts + 0.5 l0 sin(2 pi t) at constant
activation through
  * our FMU via FMPy (tests/support.py run_millard), contraction = massless and with_mass,
  * OpenSim 4.6 Thelen2003Muscle (scripts/opensim_millard.py run_millard),
all at 1 ms communication / reporting steps, and writes
  out/muscle_vs_opensim.png  top row: a panel per model (F_t vs t, a line per activation);
                             bottom row: the three models overlaid for a = 0, 0.5, 1
  out/muscle_vs_opensim.csv  time, activation, l_mt, F_t of each model
and prints the max |F_t difference| per activation.

Why the curves differ (expected, not a bug): both are the same *generic* muscle (F0, l0, alpha0,
l_ts, vmax = 10 l0/s), but the curves are different.  The FMU (biomech/src/muscle/curves.rs) uses
natural cubic splines through the SIMM generic data (Delp 1990) for active force-length and
force-velocity (eccentric plateau ~1.77 F0, rising to 1.48 F0 already at 0.05 vmax lengthening),
an exponential-linear passive force-length fitted to the SIMM passive data (slack at 1.13 l0) and
the chapter's exponential-linear tendon (strain 0.034 at F0).  Thelen (2003) as in OpenSim 4.6
uses analytic curves: a Gaussian active force-length (KshapeActive 0.45), an exponential passive
force-length starting at l0 (KshapePassive 5, F0 at strain 0.6), an exponential-then-linear tendon
with strain 0.04 at F0 (more compliant) and his own force-velocity (Af 0.25, eccentric limit
Flen 1.4 F0, much lower and less steep than SIMM's).  So the FMU pulls harder while the fibre
lengthens and Thelen's passive force appears at shorter fibre lengths.  Also: Thelen's activation
floor 0.01 makes OpenSim's a = 0 run at a = 0.01 (the FMU's a_min = 0.01 floor plays the same
role), and the with-mass model adds fibre mass and a 0.1 F0/v0 damper, which Thelen has not.

Usage:
    .venv/bin/python scripts/muscle_vs_opensim.py [--all] [--activations 0,0.5,1] [--out out]
"""
from __future__ import annotations

import csv
import math
import os
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
from movesim.cli import Parser, activation_list  # noqa: E402

PROG = "muscle_vs_opensim.py"
MODELS = ("ours_massless", "ours_with_mass", "opensim_thelen")
TITLES = {
    "ours_massless": "ours, massless (SIMM splines)",
    "ours_with_mass": "ours, with fibre mass (SIMM splines)",
    "opensim_thelen": "OpenSim 4.6 Thelen2003Muscle",
}
STYLE = {"ours_massless": "-", "ours_with_mass": "--", "opensim_thelen": ":"}
COLOUR = {"ours_massless": "tab:blue", "ours_with_mass": "tab:orange", "opensim_thelen": "tab:green"}


def run_ours(contraction: str, a: float, step: float):
    from movesim.slave import Slave
    from movesim.millard import run_millard

    s = Slave("Musculotendon", instance_name=f"ours_{contraction}")
    try:
        out = run_millard(s, a, h=step, contraction=contraction)
    finally:
        s.close()
    return out["time"], out["F_t"]


def run_theirs(a: float, step: float):
    from movesim.opensim_millard import run_millard as osim_run

    series, _ = osim_run(a, step=step)
    return series["time"], series["tendon_force"], series["l_mt"]




def plot(path, acts, traces, time):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    overlay = [a for a in (0.0, 0.5, 1.0) if a in acts] or acts[:3]
    fig, axes = plt.subplots(2, 3, figsize=(15, 8.5), constrained_layout=True)
    cmap = matplotlib.colormaps["viridis"]
    fmax = max(float(np.max(traces[(m, a)])) for m in MODELS for a in acts) * 1.05
    for ax, m in zip(axes[0], MODELS):
        for a in acts:
            ax.plot(time, traces[(m, a)], color=cmap(a), lw=1.3, label=f"a = {a:g}")
        ax.set_title(TITLES[m])
        ax.set_xlabel("time [s]")
        ax.set_ylim(0, fmax)
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("tendon force F_t [N]  (F0 = 1 N)")
    axes[0][2].legend(fontsize=8, ncol=2 if len(acts) > 4 else 1, loc="upper right")
    for ax, a in zip(axes[1], overlay):
        for m in MODELS:
            ax.plot(time, traces[(m, a)], STYLE[m], color=COLOUR[m], lw=1.6, label=TITLES[m])
        ax.set_title(f"a = {a:g}" + ("  (OpenSim runs at its floor 0.01)" if a == 0 else ""))
        ax.set_xlabel("time [s]")
        ax.grid(alpha=0.3)
    for ax in axes[1][len(overlay):]:
        ax.axis("off")
    axes[1][0].set_ylabel("tendon force F_t [N]")
    axes[1][0].legend(fontsize=8, loc="upper left")
    fig.suptitle("Millard 2013 benchmark: l_mt = l0 cos(alpha0) + l_ts + 0.5 l0 sin(2 pi t), constant activation")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    ap = Parser(prog=PROG, description=__doc__.split("\n")[0])
    ap.add_argument("--activations", type=activation_list, default=[0.0, 0.5, 1.0],
                    help="comma-separated activations (default 0,0.5,1)")
    ap.add_argument("--all", action="store_true", help="all 11 activations 0, 0.1, ..., 1")
    ap.add_argument("--step", type=float, default=1e-3, help="communication/reporting step [s] (default 0.001)")
    ap.add_argument("--out", default=str(ROOT / "out"), help="output directory (default out/)")
    args = ap.parse_args(argv)
    if not (args.step > 0 and math.isfinite(args.step) and args.step <= 1.0):
        ap.error("--step must be in (0, 1]")
    acts = [round(0.1 * i, 1) for i in range(11)] if args.all else args.activations

    try:
        try:
            import opensim
            import matplotlib  # noqa: F401
            from movesim.slave import fmu_path
        except ImportError as e:
            raise RuntimeError(f"{e} (use the project venv: .venv/bin/python)")
        opensim.Logger.setLevelString("warn")
        fmu_path("Musculotendon")
        os.makedirs(args.out, exist_ok=True)
        traces, time, l_mt = {}, None, None
        for a in acts:
            t0, f0 = run_ours("massless", a, args.step)
            t1, f1 = run_ours("with_mass", a, args.step)
            t2, f2, l2 = run_theirs(a, args.step)
            if not (np.allclose(t0, t1) and np.allclose(t0, t2, atol=1e-9)):
                raise RuntimeError("the runners' sample times differ")
            time, l_mt = t0, l2
            traces[("ours_massless", a)] = f0
            traces[("ours_with_mass", a)] = f1
            traces[("opensim_thelen", a)] = f2
    except Exception as e:
        sys.stderr.write(f"{PROG}: error: {type(e).__name__}: {' '.join(str(e).split())}\n")
        return 1

    csv_path = os.path.join(args.out, "muscle_vs_opensim.csv")
    with open(csv_path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time", "activation", "l_mt"] + [f"F_t_{m}" for m in MODELS])
        for a in acts:
            for k in range(len(time)):
                w.writerow([f"{time[k]:.6f}", f"{a:g}", f"{l_mt[k]:.9g}"]
                           + [f"{traces[(m, a)][k]:.9g}" for m in MODELS])
    png_path = os.path.join(args.out, "muscle_vs_opensim.png")
    plot(png_path, acts, traces, time)

    print("max |F_t difference| [N] per activation (F0 = 1 N):")
    print(f"{'a':>5} {'massless-OpenSim':>17} {'with_mass-OpenSim':>18} {'massless-with_mass':>19} "
          f"{'peak ours/OpenSim':>18}")
    for a in acts:
        m, wm, os_ = (traces[(k, a)] for k in MODELS)
        print(f"{a:>5.1f} {np.max(np.abs(m - os_)):>17.4f} {np.max(np.abs(wm - os_)):>18.4f} "
              f"{np.max(np.abs(m - wm)):>19.4f} {m.max():>8.3f}/{os_.max():.3f}")
    print(f"wrote {png_path}\nwrote {csv_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
