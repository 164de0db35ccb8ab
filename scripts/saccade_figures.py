"""The chapter's Figures 6 and 7 and the main sequence, through the OcularPlant FMU (FMPy).

* out/fig6_saccade.png/.csv: a 10 deg saccade, theta(t), theta'(t), tendon forces F_t1, F_t2 [gf];
* out/fig7_glissades.png/.csv: pulse-width and pulse-height mismatches (factors 0.7/1.3 and 0.8/1.2)
  against the matched pulse: position and velocity;
* out/main_sequence.png/.csv: peak velocity, duration (above 30 deg/s, and from onset to end at 10 % of the peak velocity) and landing error of 1..40 deg
  saccades over Inchingolo et al. (1985), the duration line 2.2 A + 21 ms and the 20 deg peak velocities of
  normal subjects (data/main_sequence_published.csv);
* out/fixation_tension.png/.csv: the tendon forces at rest over -45..45 deg against Collins et al. (1975)
  (data/collins1975_fixation_tension.csv), for the default (Collins) and the chapter's tension sets.

    .venv/bin/python scripts/saccade_figures.py [--out out]
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

AMPLITUDES = (1.0, 2.0, 3.0, 5.0, 7.5, 10.0, 12.5, 15.0, 17.5, 20.0, 25.0, 30.0, 35.0, 40.0)
MISMATCH = [  # (label, parameter, factor, colour, line style)
    ("matched", None, 1.0, "k", "-"),
    ("width x1.3", "pulse_width_factor", 1.3, "tab:blue", "-"),
    ("width x0.7", "pulse_width_factor", 0.7, "tab:blue", "--"),
    ("height x1.2", "pulse_height_factor", 1.2, "tab:red", "-"),
    ("height x0.8", "pulse_height_factor", 0.8, "tab:red", "--"),
]


def write_csv(path: Path, header: list[str], rows) -> None:
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out", help="output directory")
    args = ap.parse_args()
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from movesim.ocular import TENSION_SETS, collins_band, inchingolo, line_duration, main_sequence_duration, metrics, run_fmu

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t_ms = lambda r: (r.t - 0.1) * 1e3  # time from the pulse onset (0.1 s) in ms

    # Figure 6 ---------------------------------------------------------------------------------
    r = run_fmu(amplitude=10.0, t_end=0.3)
    m = metrics(r.t, r.theta, r.vel)
    write_csv(out / "fig6_saccade.csv", ["t_s", "theta_deg", "theta_dot_deg_s", "F_t1_gf", "F_t2_gf", "a1", "a2", "n1", "n2"],
              zip(r.t, r.theta, r.vel, r.y["F_t1"], r.y["F_t2"], r.y["a1"], r.y["a2"], r.y["n1_applied"], r.y["n2_applied"]))
    fig, ax = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    tt = t_ms(r)
    ax[0].plot(tt, r.theta, "k")
    ax[0].axhline(10.0, color="0.7", lw=0.8, ls=":")
    ax[0].set_ylabel("position θ [deg]")
    ax[0].set_title(f"10° saccade (Figure 6): duration {m['duration'] * 1e3:.1f} ms (30°/s), "
                    f"peak {m['peak_velocity']:.0f}°/s, θ(0.3 s) = {r.theta[-1]:.3f}°", fontsize=10)
    ax[1].plot(tt, r.vel, "k")
    ax[1].axhline(30.0, color="0.6", lw=0.8, ls=":")
    ax[1].axvspan((m["start"] - 0.1) * 1e3, (m["end"] - 0.1) * 1e3, color="0.9", zorder=0, label="above 30°/s")
    ax[1].set_ylabel("velocity θ' [deg/s]")
    ax[1].legend(loc="upper right", fontsize=8)
    ax[2].plot(tt, r.y["F_t1"], "tab:red", label="F_t1 lateral rectus (agonist)")
    ax[2].plot(tt, r.y["F_t2"], "tab:blue", label="F_t2 medial rectus (antagonist)")
    ax[2].set_ylabel("tendon force [gf]")
    ax[2].set_xlabel("time from pulse onset [ms]")
    ax[2].legend(loc="upper right", fontsize=8)
    w = r.used["pulse_width_used"] * 1e3
    for a in ax:
        a.axvspan(0, w, color="tab:orange", alpha=0.12, zorder=0)
        a.grid(alpha=0.3)
    ax[2].text(w / 2, ax[2].get_ylim()[0], f" pulse {w:.1f} ms", ha="center", va="bottom", fontsize=8, color="tab:orange")
    ax[2].set_xlim(-20, 180)
    fig.tight_layout()
    fig.savefig(out / "fig6_saccade.png", dpi=120)
    plt.close(fig)

    # Figure 7 ---------------------------------------------------------------------------------
    runs = []
    for label, par, f, c, ls in MISMATCH:
        rr = run_fmu(amplitude=10.0, t_end=0.6, **({par: f} if par else {}))
        runs.append((label, c, ls, rr, metrics(rr.t, rr.theta, rr.vel)))
    base = runs[0][3]
    header = ["t_s"] + [f"{lab.replace(' ', '_')}_{q}" for lab, *_ in runs for q in ("theta_deg", "theta_dot_deg_s")]
    cols = [base.t] + [x for _, _, _, rr, _ in runs for x in (rr.theta, rr.vel)]
    write_csv(out / "fig7_glissades.csv", header, zip(*cols))
    fig, ax = plt.subplots(2, 1, figsize=(7, 7), sharex=True)
    for label, c, ls, rr, mm in runs:
        lab = f"{label}: peak {mm['peak_velocity']:.0f}°/s, max {mm['max_excursion']:.2f}°"
        ax[0].plot(t_ms(rr), rr.theta, color=c, ls=ls, label=lab)
        ax[1].plot(t_ms(rr), rr.vel, color=c, ls=ls)
    ax[0].axhline(10.0, color="0.7", lw=0.8, ls=":")
    ax[0].set_ylabel("position θ [deg]")
    ax[0].set_ylim(0, 13.5)
    ax[0].legend(fontsize=8, loc="lower right")
    ax[0].set_title("Glissades from pulse-width (blue) and pulse-height (red) mismatch (Figure 7);\n"
                    "steps correct, so every trajectory returns to 10°", fontsize=10)
    ax[1].set_ylabel("velocity θ' [deg/s]")
    ax[1].set_xlabel("time from pulse onset [ms]")
    ax[1].set_xlim(-10, 450)
    for a in ax:
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "fig7_glissades.png", dpi=120)
    plt.close(fig)

    # Main sequence ----------------------------------------------------------------------------
    rows = []
    for a in AMPLITUDES:
        rr = run_fmu(amplitude=a, t_end=0.35)
        mm = metrics(rr.t, rr.theta, rr.vel)
        vp, d = inchingolo(a)
        rows.append((a, mm["peak_velocity"], mm["duration"] * 1e3, float(np.interp(mm["end"], rr.t, rr.theta)) - a,
                     float(np.interp(0.3, rr.t, rr.theta)), rr.used["pulse_width_used"] * 1e3, rr.used["pulse_height_used"],
                     float(vp), float(d) * 1e3, float(line_duration(a)) * 1e3,
                     main_sequence_duration(rr.t, rr.theta, rr.vel) * 1e3))
    write_csv(out / "main_sequence.csv", ["amplitude_deg", "peak_velocity_deg_s", "duration_ms", "landing_error_deg",
                                          "theta_at_0.3s_deg", "pulse_width_ms", "pulse_height", "inchingolo_peak_velocity_deg_s",
                                          "inchingolo_duration_ms", "line_duration_ms", "duration_10pct_peak_ms"], rows)
    arr = np.array(rows)
    aa = np.linspace(0.5, 42, 200)
    vp, d = inchingolo(aa)
    fig, ax = plt.subplots(1, 3, figsize=(14, 4))
    ax[0].fill_between(aa, 0.85 * vp, 1.15 * vp, color="0.9", label="±15 % (test band)")
    ax[0].plot(aa, vp, "k-", label="Inchingolo 1985: 1000A/(18+1.2A)")
    ax[0].errorbar([20.0], [393.0], yerr=[[393.0 - 281.0], [541.0 - 393.0]], fmt="D", color="tab:green", capsize=3,
                   label="20° saccades, 20 normal subjects (393 ± 50, range)")
    ax[0].plot(arr[:, 0], arr[:, 1], "o", color="tab:red", label="OcularPlant FMU")
    ax[0].set_ylabel("peak velocity [deg/s]")
    ax[1].fill_between(aa, 0.85 * d * 1e3, 1.15 * d * 1e3, color="0.9", label="±15 %")
    ax[1].plot(aa, d * 1e3, "k-", label="Inchingolo 1985: 1.38A + 35.5 ms")
    ax[1].plot(aa, line_duration(aa) * 1e3, "k--", label="line 2.2A + 21 ms (normal data)")
    ax[1].plot(aa, aa / 30.0 * 1e3, ":", color="0.5", label="A/(30°/s): longest possible above 30°/s")
    ax[1].plot(arr[:, 0], arr[:, 2], "s", color="tab:red", mfc="none", label="FMU (30°/s threshold)")
    ax[1].plot(arr[:, 0], arr[:, 10], "s", color="tab:red", label="FMU (onset to end at 10 % of the peak)")
    ax[1].set_ylabel("duration [ms]")
    ax[1].set_ylim(0, 130)
    ax[2].axhspan(-0.25, 0.25, color="0.9", label="±0.25° (test band)")
    ax[2].plot(arr[:, 0], arr[:, 3], "^", color="tab:red", label="θ − A where the speed falls below 30°/s")
    ax[2].set_ylabel("landing error [deg]")
    ax[2].set_ylim(-0.5, 0.5)
    for a in ax:
        a.set_xlabel("amplitude A [deg]")
        a.legend(fontsize=7, loc="lower right" if a is not ax[2] else "upper right")
        a.grid(alpha=0.3)
        a.set_xlim(0, 42)
    ax[0].set_ylim(0, None)
    fig.suptitle("Main sequence of the eye plant (pulse-slide-step: burst A/(25°+A), agonist slide, width to land on target)",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(out / "main_sequence.png", dpi=120)
    plt.close(fig)

    # Fixation tensions ------------------------------------------------------------------------
    stations = np.arange(-45.0, 46.0, 5.0)
    sets = {"collins (default)": {}, "chapter (20 gt at primary)": TENSION_SETS["chapter"]}
    trows, curves = [], {}
    for label, extra in sets.items():
        f1s = []
        for th in stations:
            if abs(th) < 0.5:
                rr = run_fmu(amplitude=10.0, t_end=0.01, h=1e-3, **extra)
                f1 = rr.start["F_t1"]
            else:
                rr = run_fmu(amplitude=float(th), t_end=0.8, h=1e-3, record=("theta", "theta_dot", "F_t1", "F_t2"), **extra)
                f1 = float(rr.y["F_t1"][-1])
            f1s.append(f1)
            trows.append((label, th, f1))
        curves[label] = np.array(f1s)
    write_csv(out / "fixation_tension.csv", ["set", "gaze_deg_lateral_rectus_frame", "F_t1_gf"], trows)
    band = np.array([collins_band(th) for th in stations])
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.fill_between(stations, band[:, 0], band[:, 1], color="0.85", label="Collins et al. 1975 (band from data/)")
    for (label, c), col in zip(curves.items(), ("tab:red", "tab:blue")):
        ax.plot(stations, c, "o-", color=col, label=f"FMU, {label}")
    ax.set_xlabel("gaze [deg] in the muscle's frame (+: into the lateral rectus' field, abduction)")
    ax.set_ylabel("fixation tension F_t1 [gf]")
    ax.set_title("Fixation tension of a horizontal rectus against gaze (the medial rectus is its mirror image)", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "fixation_tension.png", dpi=120)
    plt.close(fig)
    for row in rows:
        print(f"A = {row[0]:5.1f} deg: peak {row[1]:6.1f} deg/s (Inchingolo {row[7]:6.1f}), duration {row[2]:5.1f} ms "
              f"(Inchingolo {row[8]:5.1f}, line {row[9]:5.1f}), landing {row[3]:+.3f} deg, pulse {row[5]:.2f} ms x {row[6]:.3f}")
    print(f"saccade_figures: wrote fig6_saccade, fig7_glissades, main_sequence, fixation_tension (.png, .csv) to {out}/")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except Exception as e:  # one line, non-zero exit
        print(f"saccade_figures: error: {type(e).__name__}: {e}", file=sys.stderr)
        sys.exit(1)
