"""Gait co-simulation: GaitSkeleton (external muscles) + ten Musculotendon FMUs + two TibiaStress, against the monolithic model.

Both runs are the project's master (movesim.master, docs/master.md) on systems described by movesim.ssp, as
movesim.gait.cosim runs them: the co-simulation is the SSP gait system (the same .ssd that scripts/make_ssp.py
packages as target/ssp/Gait.ssp), Gauss-Seidel (muscles, skeleton, tibia) or Jacobi; the monolithic reference is
GaitSkeleton with muscles = internal (the same ten massless musculotendons inside the skeleton's own ODE). The
excitations are one constant for all ten muscles (--excitation), sampled at each communication point. The two
TibiaStress instances read the stance tibia's loads as the walk does (movesim.gait.tibia): with muscles, the joint
contact forces and the muscle forces (tibia_contact); NM, the net joint moments with the joint reaction forces
(tibia_net); both reactions = included, residual = distribute, in both systems.

With --input-order 0 the coupling error is first order in h; with 1 (the default) the masters pass first-order
input polynomials (docs/master.md) and it is second order.

Writes out/gait_cosim.png and out/gait_cosim.csv and prints the largest co-sim vs monolithic differences.

    .venv/bin/python scripts/gait_cosim.py [--out out] [--t-end 0.3] [--step 0.001] [--excitation 0.1]
                                           [--scheme gauss-seidel|jacobi] [--input-order 0|1]
"""

from __future__ import annotations

import argparse
import csv
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

from movesim.cli import Parser, positive, run_main  # noqa: E402

from movesim.gait.cosim import STRESS, cosimulate, differences, monolithic  # noqa: E402
from movesim.gait.names import JOINTS, MUSCLES, STANCE_J, SWING_J  # noqa: E402
from movesim.master import SCHEMES  # noqa: E402

PROG = "gait_cosim"


def unit(text: str) -> float:
    v = positive(text)
    if v > 1.0:
        raise argparse.ArgumentTypeError(f"an excitation must be in (0, 1]: {text!r}")
    return v


def write_csv(path: Path, co: dict, mono: dict) -> None:
    header = ["time_s"]
    cols = [co["time"]]
    for j in JOINTS:
        header += [f"cosim_{j}_deg", f"monolithic_{j}_deg"]
        cols += [np.degrees(co[j]), np.degrees(mono[j])]
    for m in MUSCLES:
        header += [f"cosim_F_t_norm_{m}", f"monolithic_F_t_norm_{m}"]
        cols += [co[f"F_t_norm_{m}"], mono[f"F_t_norm_{m}"]]
    for s in STRESS:
        header += [f"cosim_{s}_MPa"] + ([f"monolithic_{s}_MPa"] if s in mono else [])
        cols += [co[s]] + ([mono[s]] if s in mono else [])
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(np.column_stack(cols).tolist())


def plot(path: Path, co: dict, mono: dict, h: float, excitation, diff: dict, scheme: str = "gauss-seidel",
         input_order: int = 1) -> None:
    """The comparison figure; `excitation` is the constant of all ten muscles or a text naming the controls."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = co["time"]
    fig = plt.figure(figsize=(12, 15), layout="constrained")
    gs = fig.add_gridspec(8, 2, height_ratios=[1.7, 0.85, 0.85, 0.85, 0.85, 0.85, 0.15, 1.5])
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for c, (joints, leg) in enumerate(((STANCE_J, "stance (right) leg"), (SWING_J, "swing (left) leg"))):
        ax = fig.add_subplot(gs[0, c])
        for k, (j, label) in enumerate(joints):
            ax.plot(t, np.degrees(mono[j]), color=colors[k], lw=3.0, alpha=0.35)
            ax.plot(t, np.degrees(co[j]), color=colors[k], lw=1.1, ls="--",
                    label=f"{label} (max diff {diff[j]:.2g} deg)")
        ax.plot([], [], color="0.4", lw=3.0, alpha=0.35, label="monolithic (wide, light)")
        ax.plot([], [], color="0.2", lw=1.1, ls="--", label="co-simulation (dashed)")
        ax.set_title(f"Joint angles, {leg}")
        ax.set_ylabel("deg (flexion, dorsiflexion, abduction +)")
        ax.legend(fontsize=7.5, loc="best")
        ax.grid(alpha=0.3)
    for k, m in enumerate(MUSCLES):
        r, c = k % 5, k // 5
        ax = fig.add_subplot(gs[1 + r, c])
        key = f"F_t_norm_{m}"
        ax.plot(t, mono[key], color="tab:green", lw=3.0, alpha=0.35, label="monolithic")
        ax.plot(t, co[key], color="k", lw=1.0, ls="--", label="co-simulation")
        ax.set_ylabel("F_t / F0", fontsize=8)
        ax.set_title(f"{m.replace('st_', 'stance ').replace('sw_', 'swing ')} (max diff {diff[m]:.2g})", fontsize=9)
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
        if k == 0:
            ax.legend(fontsize=7.5, loc="best")
    ax = fig.add_subplot(gs[7, :])
    style = [("contact_max", "tab:red", "-", "peak tension, with muscles (contact)"),
             ("net_max", "tab:red", ":", "peak tension, NM (net joint moments)"),
             ("contact_min", "tab:blue", "-", "peak compression, with muscles (contact)"),
             ("net_min", "tab:blue", ":", "peak compression, NM (net joint moments)")]
    for s, col, ls, label in style:
        ax.plot(t, co[s], color=col, ls=ls, lw=1.4, label=label)
    if "contact_max" in mono:
        ax.plot(t, mono["contact_max"], color="0.3", lw=0.8, ls="--", label="with muscles, monolithic")
        ax.plot(t, mono["contact_min"], color="0.3", lw=0.8, ls="--")
    ax.axhline(0, color="0.6", lw=0.6)
    ax.set_title("Stance tibia (two TibiaStress, reactions = included, residual = distribute): largest tension and "
                 "compression over the 51 sections and 4 cortices", fontsize=10)
    ax.set_ylabel("sigma_zeta (MPa)")
    ax.set_xlabel("time from 14 % of the gait cycle (s)")
    ax.legend(fontsize=8, ncol=3, loc="best")
    ax.grid(alpha=0.3)
    jmax = max(diff[j] for j in JOINTS)
    fmax = max(diff[m] for m in MUSCLES)
    fig.suptitle(f"Gait co-simulation: 10 Musculotendon FMUs + GaitSkeleton + 2 TibiaStress, {scheme}, input order "
                 f"{input_order}, h = {h * 1e3:g} ms, "
                 f"{excitation if isinstance(excitation, str) else f'all excitations {excitation:g}'}\nvs the monolithic GaitSkeleton (muscles inside): "
                 f"max |diff| {jmax:.2g} deg (joint angles), {fmax:.2g} (F_t/F0)", fontsize=11)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> int:
    ap = Parser(prog=PROG, description=__doc__.split("\n")[0])
    ap.add_argument("--out", type=Path, default=ROOT / "out", help="output directory (default: out/)")
    ap.add_argument("--t-end", type=positive, default=0.3, help="simulated time, s (default 0.3)")
    ap.add_argument("--step", type=positive, default=1e-3, help="communication step, s (default 0.001)")
    ap.add_argument("--excitation", type=unit, default=0.1, help="constant excitation of all ten muscles (default 0.1)")
    ap.add_argument("--scheme", choices=SCHEMES, default="gauss-seidel", help="coupling scheme (default gauss-seidel)")
    ap.add_argument("--input-order", type=int, choices=(0, 1), default=1,
                    help="1: first-order input polynomials (default, docs/master.md); 0: values only")
    a = ap.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    co = cosimulate(a.t_end, a.step, a.excitation, scheme=a.scheme, input_order=a.input_order)
    t1 = time.perf_counter()
    mono = monolithic(a.t_end, a.step, a.excitation, stress=True)
    t2 = time.perf_counter()
    diff = differences(co, mono)
    write_csv(a.out / "gait_cosim.csv", co, mono)
    plot(a.out / "gait_cosim.png", co, mono, a.step, a.excitation, diff, a.scheme, a.input_order)
    jw = max(JOINTS, key=diff.get)
    mw = max(MUSCLES, key=diff.get)
    print(f"{PROG}: t = 0..{a.t_end:g} s, h = {a.step * 1e3:g} ms: max joint-angle difference co-sim vs monolithic "
          f"{diff[jw]:.3g} deg ({jw}); max F_t/F0 difference {diff[mw]:.3g} ({mw}); "
          f"co-sim {t1 - t0:.2f} s, monolithic {t2 - t1:.2f} s")
    dmax = max(float(np.abs(co[s] - mono[s]).max()) for s in STRESS)
    print(f"{PROG}: tibia peak stress over the run (tension / compression), co-sim: with muscles (contact) "
          f"{co['contact_max'].max():.1f} / {co['contact_min'].min():.1f} MPa, NM (net joint moments) "
          f"{co['net_max'].max():.1f} / {co['net_min'].min():.1f} MPa; monolithic {mono['contact_max'].max():.1f} / "
          f"{mono['contact_min'].min():.1f} and {mono['net_max'].max():.1f} / {mono['net_min'].min():.1f} MPa; "
          f"largest co-sim - monolithic difference {dmax:.3g} MPa")
    print(f"{PROG}: wrote gait_cosim.png, gait_cosim.csv to {a.out}/")
    return 0


if __name__ == "__main__":
    run_main(main, PROG)
