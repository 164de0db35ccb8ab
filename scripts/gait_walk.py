"""Walking with given excitation controls (chapter section 4 and 4.1): Figures 10, 12, 13, 15, 16, the stance
tibia's peak stresses over the half cycle and the co-simulation check, PNG + CSV into the output folder.

Runs movesim.gait.walk.analyse on the controls (the monolithic GaitSkeleton at 1 ms; heel strike and flat foot;
TibiaStress at those instants and every 5 ms; the Gauss-Seidel co-simulation at 2, 1 and 0.5 ms) and
movesim.gait.figures.write_all, then prints the numbers the README quotes and writes them to
gait_walk_summary.json.

    .venv/bin/python scripts/gait_walk.py --controls data/gait_controls.json --out out [--no-cosim]
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

from movesim.cli import Parser, run_main  # noqa: E402

PROG = "gait_walk"


def report(res, timing, controls_path) -> list[str]:
    import numpy as np

    from movesim.gait.names import JOINTS, MUSCLES
    from movesim.gait.walk import ANGLES6, convergence_ratios

    s = res.summary()
    ev = res.events
    c = res.controls
    cost = c.cost.get("J") if isinstance(c.cost, dict) else c.cost
    lines = [f"controls {controls_path}: {c.n_nodes} nodes per muscle over {c.duration:g} s, J = {cost}"]
    rms = s["rms_deg"]
    lines.append("tracking RMS over 14-62 % (deg): " + ", ".join(
        f"{leg} {label.split()[0]} {rms[j]:.2f}" for j, leg, label in ANGLES6))
    lines.append(f"swing heel strike at t = {ev['heel_strike_time']:.3f} s = {ev['heel_strike_percent']:.1f} % of the "
                 f"cycle (sole {ev['sole_angle_at_heel_strike_deg']:.1f} deg toe-up); flat foot at t = "
                 f"{ev['flat_foot_time']:.3f} s = {ev['flat_foot_percent']:.1f} % ({ev['flat_foot_rule']})")
    lines.append(f"mean total vertical ground reaction over the half cycle: {s['grf_mean_bw']:.3f} body weights "
                 f"(76 kg)")
    for k, pk in s["peak_abs_MPa"].items():
        lines.append(f"tibia at {k.replace('_', ' ')}: peak |sigma| {pk['with']:.1f} MPa with muscles, {pk['nm']:.1f} MPa NM "
                     f"(net joint moments; ratio {s['stress_ratio'][k]:.2f}); the chapter's NM (reaction forces only) "
                     f"{pk['nm_chapter']:.1f} MPa (with muscles over it {s['stress_ratio_vs_chapter_nm'][k]:.2f}), its reactions "
                     f"{pk['chapter']:.1f} MPa (over its NM {s['stress_ratio_chapter_reading'][k]:.2f})")
    tm = s["tension_MPa"]
    lines.append(f"peak tensile stress with muscles: flat foot {tm['with']['flat_foot']:.1f} vs heel strike "
                 f"{tm['with']['heel_strike']:.1f} MPa (ratio {tm['with']['flat_foot'] / tm['with']['heel_strike']:.2f}); "
                 f"NM {tm['nm']['flat_foot']:.1f} vs {tm['nm']['heel_strike']:.1f} MPa")
    ss = res.stress_series
    lines.append(f"over the half cycle (every 5 ms): tension {ss['contact_max'].max():.1f} MPa with muscles, "
                 f"{ss['net_max'].max():.1f} NM, {ss['sigma_nm_max'].max():.1f} the chapter's NM; compression "
                 f"{ss['contact_min'].min():.1f} / {ss['net_min'].min():.1f} / {ss['sigma_nm_min'].min():.1f} MPa")
    lines.append("fibre length l_m/l0 (min..max): " + ", ".join(f"{m} {lo:.2f}..{hi:.2f}"
                                                               for m, (lo, hi) in s["fibres"].items()))
    lines.append("EMG timing, mean u while the EMG is on / off (agreement of on/off): " + ", ".join(
        f"{r['muscle']} {r['u_on_over_u_off']:.2f} ({100 * r['agreement']:.0f} %)" for r in timing))
    if res.cosim:
        win = s["cosim_window_s"]
        for h, (da, ja, df, mf) in sorted(s["cosim"].items(), reverse=True):
            v = res.cosim[h]
            full = v["diff_full"]
            reached = min(v["co"]["time"][-1], v["mono"]["time"][-1])
            fail = (f"co-simulation failed at {v['co_failed'][0]:.4f} s: {v['co_failed'][1]}" if v["co_failed"]
                    else "co-simulation reached the end")
            mfail = f"; the monolithic run failed at {v['mono_failed'][0]:.4f} s" if v["mono_failed"] else ""
            lines.append(f"co-sim vs monolithic at h = {h * 1e3:g} ms over 0-{win:g} s: max joint-angle difference "
                         f"{da:.3f} deg ({ja}), max F_t/F0 difference {df:.4f} ({mf}); over 0-{reached:.3f} s: "
                         f"{max(full[j] for j in JOINTS):.1f} deg, F_t/F0 {max(full[m] for m in MUSCLES):.3f}; "
                         f"{fail}{mfail}")
        lines.append("per halving of h: " + ", ".join(
            f"{a * 1e3:g}->{b * 1e3:g} ms: angle x{r['angle']:.2f}, F_t/F0 x{r['F_norm']:.2f}"
            for (a, b), r in convergence_ratios(res.cosim).items()))
        lines.append(f"open-loop growth of a difference (co-sim vs monolithic at 1 ms, 0.15-0.35 s): x e every "
                     f"{1e3 * s['efolding_s']:.0f} ms")
        for h, v in sorted(res.cosim.items(), reverse=True):
            tm, d = v["mono_vs_1ms"]
            if len(d) and abs(h - 1e-3) > 1e-12:
                at = {T: d[np.argmin(np.abs(tm - T))] for T in (0.3, 0.4, 0.5) if tm[-1] >= T - 1e-9}
                lines.append(f"monolithic at h = {h * 1e3:g} ms vs at 1 ms (excitation sampling alone): " + ", ".join(
                    f"{x:.1f} deg at {T:g} s" for T, x in at.items())
                    + (f"; fails at {v['mono_failed'][0]:.4f} s" if v["mono_failed"] else "; reaches the end"))
        lines.append(f"monolithic FMU run (movesim.gait.cosim.monolithic) vs movesim.gait.simulate at 1 ms: "
                     f"{math.degrees(res.mono_vs_simulate):.2g} deg")
        lines += tibia_report(res)
    return lines


def tibia_report(res) -> list[str]:
    """The co-simulated tibias (contact: with muscles; net: NM) at the two instants against the walk's."""
    ct = res.cosim_tibia
    if not ct:
        return []
    lines = []
    for name, w in ct["walk"].items():
        lines.append(f"tibia at {name.replace('_', ' ')} (t = {w['time']:.3f} s), the walk: peak |sigma| with muscles "
                     f"{w['with']:.2f}, NM {w['nm']:.2f} MPa")
        for h in sorted((h for h in ct if h != "walk"), reverse=True):
            p = ct[h][name]
            if p["co"] is None:
                lines.append(f"  co-sim at h = {h * 1e3:g} ms: did not get there")
                continue
            vs_walk = f", vs the walk {p['co_vs_walk']:.3g} MPa" if abs(h - 1e-3) < 1e-12 else ""
            lines.append(f"  co-sim at h = {h * 1e3:g} ms (t = {p['co']['time']:.4f} s): with muscles {p['co']['with']:.2f}, "
                         f"NM {p['co']['nm']:.2f} MPa (the monolithic system at that step, another walk where h is not "
                         f"1 ms: {p['mono']['with']:.2f}, {p['mono']['nm']:.2f}); largest difference of the four "
                         f"extremes from it {p['co_vs_mono']:.3g} MPa{vs_walk}")
    for h, v in sorted(res.cosim.items(), reverse=True):
        if "stress_diff" in v:
            lines.append(f"tibia extremes, co-sim vs monolithic at h = {h * 1e3:g} ms: over the window "
                         f"{max(v['stress_diff'].values()):.2g} MPa, over the half cycle "
                         f"{max(v['stress_diff_full'].values()):.2g} MPa")
    return lines


def _jsonable(x):
    if isinstance(x, dict):
        return {(f"{k:g}" if isinstance(k, float) else k): _jsonable(v) for k, v in x.items()}
    return x


def summary_json(res, timing) -> dict:
    from movesim.gait.walk import convergence_ratios

    s = res.summary()
    s["events"] = res.events
    s["emg_timing"] = timing
    s["stress_series_max"] = {k: float(res.stress_series[k].max())
                              for k in ("contact_max", "sigma_nm_max", "net_max", "sigma_max")}
    s["stress_series_min"] = {k: float(res.stress_series[k].min())
                              for k in ("contact_min", "sigma_nm_min", "net_min", "sigma_min")}
    if res.cosim:
        s["cosim"] = {f"{h:g}": {"max_angle_deg": v[0], "worst_angle": v[1], "max_F_norm": v[2], "worst_muscle": v[3]}
                      for h, v in s["cosim"].items()}
        s["cosim_failed_at"] = {f"{h:g}": v for h, v in s["cosim_failed_at"].items()}
        s["mono_failed_at"] = {f"{h:g}": v for h, v in s["mono_failed_at"].items()}
        s["cosim_ratios"] = {f"{a:g}->{b:g}": r for (a, b), r in convergence_ratios(res.cosim).items()}
    for k in ("cosim_tibia_MPa", "cosim_stress_diff_MPa"):
        if k in s:
            s[k] = _jsonable(s[k])
    return s


def main() -> int:
    ap = Parser(prog=PROG, description=__doc__.split("\n")[0])
    ap.add_argument("--controls", type=Path, default=ROOT / "data" / "gait_controls.json",
                    help="excitation controls (JSON, movesim.gait.controls; default data/gait_controls.json)")
    ap.add_argument("--out", type=Path, default=ROOT / "out", help="output directory (default: out/)")
    ap.add_argument("--no-cosim", action="store_true", help="skip the co-simulation study (2, 1, 0.5 ms)")
    a = ap.parse_args()
    from movesim.gait import figures
    from movesim.gait.controls import Controls
    from movesim.gait.walk import COSIM_STEPS, analyse

    controls = Controls.load(a.controls)
    t0 = time.perf_counter()
    res = analyse(controls, cosim_steps=() if a.no_cosim else COSIM_STEPS)
    t1 = time.perf_counter()
    timing = figures.write_all(res, a.out)["emg_timing"]
    with open(a.out / "gait_walk_summary.json", "w") as f:
        json.dump(summary_json(res, timing), f, indent=1)
    for line in report(res, timing, a.controls):
        print(f"{PROG}: {line}")
    print(f"{PROG}: analysis {t1 - t0:.1f} s; wrote gait_fig10/12/13/15/16, gait_tibia_peak_stress, "
          f"{'' if a.no_cosim else 'gait_walk_cosim, '}gait_walk_monolithic, gait_walk_summary.json to {a.out}/")
    return 0


if __name__ == "__main__":
    run_main(main, PROG)
