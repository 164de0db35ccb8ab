"""The gait co-simulation converging to the monolithic model: coupling error against communication step.

The SSP gait system (movesim.ssp: ten Musculotendon FMUs + GaitSkeleton + two TibiaStress) run by the project's master
(movesim.master) at h = 4, 2, 1, 0.5 ms, Gauss-Seidel and Jacobi, input order 0 (values only) and 1 (first
derivatives where the FMUs declare them), each against GaitSkeleton with the same ten muscles inside (muscles =
internal) on the same grid, all excitations 0.1. The error is the largest joint-angle difference (deg) and the
largest F_t/F0 difference over the run; the observed order of each halving is log2(e(h) / e(h/2)).

Writes out/cosim_convergence.png and out/cosim_convergence.csv.

    .venv/bin/python scripts/cosim_convergence.py [--out out] [--t-end 0.3]
"""

from __future__ import annotations

import csv
import math
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

from movesim.cli import Parser, positive, run_main  # noqa: E402

PROG = "cosim_convergence"
STEPS = (4e-3, 2e-3, 1e-3, 5e-4)
EXCITATION = 0.1


def study(t_end: float, steps=STEPS, schemes=("gauss-seidel", "jacobi"), orders=(0, 1)) -> list[dict]:
    """One row per (scheme, input order, h): the largest joint-angle (deg) and F_t/F0 errors and their worst
    quantities, the co-simulation's wall time."""
    from movesim.gait import cosim
    from movesim.gait.names import JOINTS, MUSCLES

    rows = []
    mono = {h: cosim.monolithic(t_end, h, EXCITATION) for h in steps}
    for scheme in schemes:
        for order in orders:
            for h in steps:
                t0 = time.perf_counter()
                failed = ""
                try:
                    co = cosim.cosimulate(t_end, h, EXCITATION, stress=False, scheme=scheme, input_order=order)
                except cosim.StepFailed as e:  # keep the study going: compare what was reached, say where it stopped
                    if not e.rows or len(e.rows["time"]) < 2:
                        raise
                    co, failed = e.rows, str(e)
                wall = time.perf_counter() - t0
                n = len(co["time"])
                d = cosim.differences(co, {k: v[:n] for k, v in mono[h].items()})
                ja = max(JOINTS, key=d.get)
                mf = max(MUSCLES, key=d.get)
                rows.append({"scheme": scheme, "input_order": order, "h_s": h, "angle_err_deg": d[ja], "worst_angle": ja,
                             "F_norm_err": d[mf], "worst_muscle": mf, "reached_s": float(co["time"][-1]),
                             "failed": failed, "wall_s": wall})
                print(f"{PROG}: {scheme:12s} order {order} h = {h * 1e3:4g} ms: {d[ja]:.4g} deg ({ja}), F_t/F0 "
                      f"{d[mf]:.4g} ({mf}), {wall:.2f} s" + (f"; STOPPED at {co['time'][-1]:.3f} s: {failed}" if failed
                                                              else ""), flush=True)
    return rows


def orders_of(rows: list[dict], key: str) -> dict:
    """{(scheme, input order): [observed order of each halving]} (nan where a run of the pair stopped early)"""
    out = {}
    for r in rows:
        out.setdefault((r["scheme"], r["input_order"]), []).append((r["h_s"], r[key] if not r["failed"] else math.nan))
    return {k: [math.log2(a[1] / b[1]) if b[1] > 0 else math.nan for a, b in zip(v, v[1:])] for k, v in out.items()}


def plot(path: Path, rows: list[dict], t_end: float) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 5), layout="constrained")
    style = {("gauss-seidel", 0): ("tab:blue", "o", "-"), ("gauss-seidel", 1): ("tab:blue", "s", "--"),
             ("jacobi", 0): ("tab:orange", "o", "-"), ("jacobi", 1): ("tab:orange", "s", "--")}
    for ax, key, label in ((axes[0], "angle_err_deg", "largest joint-angle error (deg)"),
                           (axes[1], "F_norm_err", "largest F_t/F0 error")):
        groups = {}
        for r in rows:
            groups.setdefault((r["scheme"], r["input_order"]), []).append(r)
        for (scheme, order), rs in groups.items():
            c, m, ls = style.get((scheme, order), ("k", "x", ":"))
            h = [r["h_s"] * 1e3 for r in rs]
            e = [r[key] for r in rs]
            ax.loglog(h, e, color=c, marker=m, ls=ls, label=f"{scheme}, input order {order}")
            for r in rs:
                if r["failed"]:  # hollow: the run stopped early, the error is over the part it reached
                    ax.loglog([r["h_s"] * 1e3], [r[key]], marker="o", ms=11, mfc="none", mec="red", ls="none")
        h_ref = [r["h_s"] * 1e3 for r in rows[:len(STEPS)]]
        e0 = max(r[key] for r in rows)
        for p, txt in ((1, "slope 1"), (2, "slope 2")):
            ax.loglog(h_ref, [e0 * (x / h_ref[0]) ** p for x in h_ref], color="0.6", lw=0.8, ls=":")
            ax.annotate(txt, (h_ref[-1], e0 * (h_ref[-1] / h_ref[0]) ** p), fontsize=8, color="0.4")
        ax.set_xlabel("communication step h (ms)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3, which="both")
        if any(r["failed"] for r in rows):
            ax.plot([], [], marker="o", ms=11, mfc="none", mec="red", ls="none", label="stopped early (FMU discarded)")
        ax.legend(fontsize=8)
    fig.suptitle(f"Gait co-simulation (10 Musculotendon FMUs + GaitSkeleton) against the monolithic GaitSkeleton, "
                 f"{t_end:g} s, excitations {EXCITATION:g}", fontsize=11)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> int:
    ap = Parser(prog=PROG, description=__doc__.split("\n")[0])
    ap.add_argument("--out", type=Path, default=ROOT / "out", help="output directory (default: out/)")
    ap.add_argument("--t-end", type=positive, default=0.3, help="simulated time, s (default 0.3)")
    a = ap.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    rows = study(a.t_end)
    with open(a.out / "cosim_convergence.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    plot(a.out / "cosim_convergence.png", rows, a.t_end)
    for (scheme, order), p in orders_of(rows, "angle_err_deg").items():
        print(f"{PROG}: {scheme}, input order {order}: observed orders (joint angles) "
              + ", ".join(f"{x:.2f}" for x in p))
    print(f"{PROG}: wrote cosim_convergence.png, cosim_convergence.csv to {a.out}/")
    return 0


if __name__ == "__main__":
    run_main(main, PROG)
