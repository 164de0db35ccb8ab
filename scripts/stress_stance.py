"""Normal stress along the tibia for a stance-like load case, with and without muscle forces (the layout of the
chapter's Figures 15-16), through the TibiaStress FMU.

The loads are a hand-made instant, not the gait co-simulation's (that comes with the gait issue): collinear knee
and ankle reactions of about body weight, soleus and the patellar ligament (vasti) on the stance tibia.

    .venv/bin/python scripts/stress_stance.py [--out out] [--section parametric|polygon|published]
    .venv/bin/python scripts/stress_stance.py --compare [--walk]

--compare prints the peak stresses of this load case with the parametric and the published section (issue 14), and
with --walk also at the walk's swing heel strike and flat foot (the committed controls, run forward; the tibia as in
movesim.gait.walk: the chapter's reading, reactions = chapter, residual = uniform, and the contact reading, reactions =
included, residual = distribute; in the contact reading the NM columns are the contact forces without the muscles,
not a load case of the walk).
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

CORTICES = ("anterior", "posterior", "medial", "lateral")
LOADS = {
    "F_knee_zeta": 780.0, "F_ankle_zeta": -780.0,  # about 1.05 body weights of a 76 kg subject, along the bone
    # soleus: 2 kN from the posterior proximal shaft towards the calcaneus
    "muscle[1].F_zeta": 2000.0, "muscle[1].F_eta": -150.0, "muscle[1].r_zeta": 0.12, "muscle[1].r_eta": -0.012,
    # patellar ligament (vasti): 1.4 kN at the tibial tuberosity, pulling proximally
    "muscle[2].F_zeta": -1400.0, "muscle[2].F_eta": 250.0, "muscle[2].r_zeta": 0.05, "muscle[2].r_eta": 0.02,
}


PEAKS = ("sigma_max", "sigma_min", "sigma_nm_max", "sigma_nm_min")
SHAFT = PEAKS  # the same peaks, over 20-80 % of L


def peaks(section: str, loads: dict, side: str = "right", **params) -> dict:
    """The peak stresses (MPa) and where (zeta, m) of one instant of loads with the given section."""
    from movesim.slave import Slave

    s = Slave("TibiaStress")
    try:
        s.init(section=section, side=side, **params, **loads)
        out = {k: s[k] for k in PEAKS} | {f"zeta_{k}": s[f"zeta_{k}"] for k in PEAKS}
        # the same within 20-80 % of the length, where the published data are (outside: the nearest station's section)
        n = int(s.vars["n_sections"].start) if "n_sections" not in params else int(params["n_sections"])
        zeta = np.array(s.get(*[f"zeta[{k}]" for k in range(1, n + 1)]))
        inside = (zeta >= 0.2 * zeta[-1] - 1e-12) & (zeta <= 0.8 * zeta[-1] + 1e-12)
        for pre, key in (("sigma_", "sigma"), ("sigma_nm_", "sigma_nm")):
            prof = np.array([s.get(*[f"{pre}{c}[{k}]" for k in range(1, n + 1)]) for c in CORTICES])[:, inside]
            out[f"{key}_max_shaft"], out[f"{key}_min_shaft"] = float(prof.max()), float(prof.min())
        return out
    finally:
        s.close()


def walk_instants() -> dict:
    """The walk's tibia loads at swing heel strike and flat foot (the committed controls, run forward), in the
    chapter's reading and as contact (movesim.gait.tibia.READINGS), with the TibiaStress set-up of each."""
    from movesim.gait.controls import Controls
    from movesim.gait.tibia import reading_links, reading_parameters
    from movesim.gait.walk import events, forward

    rec = forward(Controls.load(ROOT / "data" / "gait_controls.json"))
    ev = events(rec)
    return {f"{name} {r}": ({a: float(rec[b][ev[f"{name}_index"]]) for a, b in reading_links(r)},
                            reading_parameters(r))
            for name in ("heel_strike", "flat_foot") for r in ("chapter", "contact")}


def compare(walk: bool) -> int:
    cases = {"stance": (LOADS, {})}
    if walk:
        for name, (loads, params) in walk_instants().items():
            cases[f"walk {name}"] = (loads, params)
    print("peak sigma_zeta, MPa (zeta from the knee, m): with muscles max / min, NM max / min; then the same within 20-80 % of L")
    for case, (loads, params) in cases.items():
        base = peaks("parametric", loads, **params)
        for section, side in (("parametric", "right"), ("published", "right"), ("published", "left")):
            p = base if section == "parametric" else peaks(section, loads, side, **params)
            label = section if section == "parametric" else f"published ({'theta > 0' if side == 'right' else 'mirrored, theta < 0'})"
            cells = "  ".join(f"{p[k]:7.2f} ({p['zeta_' + k]:.3f})" for k in PEAKS)
            cells += " | " + " ".join(f"{p[k + '_shaft']:7.2f}" for k in SHAFT)
            change = "" if section == "parametric" else "   change: " + " ".join(f"{p[k] - base[k]:+.2f}" for k in PEAKS) + \
                " | " + " ".join(f"{p[k + '_shaft'] - base[k + '_shaft']:+.2f}" for k in SHAFT)
            print(f"{case:20s} {label:34s} {cells}{change}")
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out", help="output directory")
    ap.add_argument("--sections", type=int, default=51)
    ap.add_argument("--section", default="parametric", choices=("parametric", "polygon", "published"))
    ap.add_argument("--compare", action="store_true", help="print the peaks with the parametric and the published section")
    ap.add_argument("--walk", action="store_true", help="with --compare: also the walk's heel strike and flat foot")
    args = ap.parse_args()
    if args.compare:
        return compare(args.walk)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from movesim.slave import Slave

    s = Slave("TibiaStress")
    s.init(n_sections=args.sections, section=args.section, **LOADS)
    n = args.sections
    zeta = s.get(*[f"zeta[{k}]" for k in range(1, n + 1)])
    full = {c: s.get(*[f"sigma_{c}[{k}]" for k in range(1, n + 1)]) for c in CORTICES}
    nm = {c: s.get(*[f"sigma_nm_{c}[{k}]" for k in range(1, n + 1)]) for c in CORTICES}
    pk = {k: s[k] for k in PEAKS}
    s.close()

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    stem = "tibia_stress_stance" + ("" if args.section == "parametric" else f"_{args.section}")
    with open(out / f"{stem}.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["zeta_m"] + [f"sigma_{c}_MPa" for c in CORTICES] + [f"sigma_nm_{c}_MPa" for c in CORTICES])
        for k in range(n):
            w.writerow([zeta[k]] + [full[c][k] for c in CORTICES] + [nm[c][k] for c in CORTICES])

    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    for ax, c in zip(axes.flat, CORTICES):
        ax.plot(zeta, full[c], label="with muscles")
        ax.plot(zeta, nm[c], "--", label="NM (joint reactions only)")
        ax.axhline(0, color="0.7", lw=0.8)
        ax.set_title(f"{c} cortex")
        ax.set_ylabel("sigma_zeta [MPa]")
    for ax in axes[1]:
        ax.set_xlabel("distance from the knee centre [m] (proximal to distal)")
    axes[0, 0].legend()
    fig.suptitle(f"Tibia axial stress, stance-like load case, section = {args.section} (tension positive)")
    fig.tight_layout()
    fig.savefig(out / f"{stem}.png", dpi=120)
    print(f"stress_stance: peak tension {pk['sigma_max']:.1f} MPa, compression {pk['sigma_min']:.1f} MPa; "
          f"NM {pk['sigma_nm_max']:.1f} / {pk['sigma_nm_min']:.1f} MPa -> {out}/{stem}.png")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except Exception as e:  # one line, non-zero exit
        print(f"stress_stance: {e}", file=sys.stderr)
        sys.exit(1)
