"""Figures 10, 12, 13, 15 and 16 of the chapter, the tibia's peak stresses over the half cycle and the
co-simulation check, from a movesim.gait.walk.WalkResult: each a PNG and a CSV in the output folder.

Percent of the gait cycle is the right (stance) leg's throughout, 14 to 62 %. The swing leg is the left leg,
half a cycle out of phase (the chapter's bilateral symmetry): a left-leg event at p % of the left leg's own
cycle falls at p - 50 % (mod 100) of the right leg's, so the published EMG timing (data/
emg_onoff_perry_burnfield.csv, percent of each leg's own cycle) is shifted by 50 % for the swing muscles.

EMG timing against the excitations (emg_timing()): for each actuator, the EMG group's primary bursts (any
muscle of the group on counts as on) over the half cycle, and two numbers: the mean excitation while the EMG is
on over the mean while it is off (threshold-free; > 1 when the excitation is larger where the muscle is
active), and the fraction of the half cycle where "on" agrees, the excitation taken as on where it is above
the midpoint of its own range over the half cycle.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from movesim.gait.names import EXCITATIONS, F_T_NORM, JOINTS, L_M_NORM, MUSCLES
from movesim.gait.walk import (ANGLES6, CASE_LABELS, CASES, CORTICES, CYCLE, END_PERCENT, START_PERCENT, peak_abs,
                               reference_angles)

ROOT = Path(__file__).resolve().parents[2]
EMG_FILE = ROOT / "data" / "emg_onoff_perry_burnfield.csv"
SWING_SHIFT = 50.0  # % of the cycle between the legs
EMG_GROUP = {"st_soleus": "soleus", "st_gastrocnemius": "gastrocnemius", "st_vasti": "vasti",
             "st_gluteus": "gluteus_medius_minimus", "st_iliopsoas": "iliopsoas", "sw_dorsiflexors": "dorsiflexors",
             "sw_hamstrings": "hamstrings", "sw_vasti": "vasti", "sw_gluteus": "gluteus_medius_minimus",
             "sw_iliopsoas": "iliopsoas"}
LABEL = {m: m.replace("st_", "stance ").replace("sw_", "swing ") for m in MUSCLES}
STANCE_M, SWING_M = MUSCLES[:5], MUSCLES[5:]


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _write_csv(path: Path, header, cols) -> None:
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(np.column_stack([np.asarray(c, dtype=float) for c in cols]).tolist())


def _xaxis(ax, label=True):
    ax.set_xlim(START_PERCENT, END_PERCENT)
    ax.grid(alpha=0.3)
    if label:
        ax.set_xlabel("% of the gait cycle (right = stance leg)")


# EMG timing ------------------------------------------------------------------------------------------------------
def load_emg(path: Path = EMG_FILE) -> list[dict]:
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        r["on"], r["off"] = float(r["on_percent_gc"]), float(r["off_percent_gc"])
    return rows


def emg_bursts(emg: list[dict], muscle: str, timing: str = "primary") -> dict:
    """{Perry abbreviation: [(on, off), ...]} for an actuator, in % of the RIGHT leg's cycle (swing muscles
    shifted by 50 %), bursts split where they cross 0/100."""
    shift = SWING_SHIFT if muscle.startswith("sw_") else 0.0
    out: dict[str, list] = {}
    for r in emg:
        if r["muscle_group"] != EMG_GROUP[muscle] or r["timing"] != timing:
            continue
        a, length = (r["on"] - shift) % 100.0, r["off"] - r["on"]
        spans = [(a, a + length)] if a + length <= 100.0 else [(a, 100.0), (0.0, a + length - 100.0)]
        out.setdefault(r["perry_abbr"], []).extend(spans)
    return out


def emg_on(emg: list[dict], muscle: str, pct: np.ndarray) -> np.ndarray:
    """True where any muscle of the actuator's EMG group is on (primary timing), at right-leg cycle % pct."""
    on = np.zeros(len(pct), dtype=bool)
    for spans in emg_bursts(emg, muscle).values():
        for a, b in spans:
            on |= (pct >= a) & (pct <= b)
    return on


def emg_timing(res, emg: list[dict]) -> list[dict]:
    """Per actuator: EMG-on fraction of the half cycle, mean u (EMG on) / mean u (EMG off), and the fraction of
    the half cycle where the excitation (above the midpoint of its range) and the EMG agree on on/off."""
    pct = res.rec["cycle_percent"]
    rows = []
    for m, e in zip(MUSCLES, EXCITATIONS):
        u = res.rec[e]
        on = emg_on(emg, m, pct)
        lo, hi = float(u.min()), float(u.max())
        sim_on = u > 0.5 * (lo + hi) if hi - lo > 1e-6 else np.zeros(len(u), dtype=bool)
        ratio = (float(u[on].mean()) / float(u[~on].mean())) if on.any() and (~on).any() else float("nan")
        rows.append({"muscle": m, "emg_group": EMG_GROUP[m], "emg_on_fraction": float(on.mean()),
                     "u_min": lo, "u_max": hi, "u_on_over_u_off": ratio,
                     "u_on_fraction": float(sim_on.mean()), "agreement": float((sim_on == on).mean())})
    return rows


# Figure 10 ------------------------------------------------------------------------------------------------------
def figure10(res, out: Path, emg: list[dict]) -> list[dict]:
    plt = _plt()
    rec = res.rec
    pct = rec["cycle_percent"]
    timing = emg_timing(res, emg)
    tmap = {r["muscle"]: r for r in timing}
    fig, axes = plt.subplots(5, 2, figsize=(11, 12.5), sharex=True, layout="constrained")
    for c, group in enumerate((STANCE_M, SWING_M)):
        for r, m in enumerate(group):
            ax = axes[r, c]
            u = rec[f"u_{m}"]
            ax.plot(pct, u, color="k", lw=1.5, label="excitation u")
            ax.plot(pct, rec[f"a_{m}"], color="tab:green", lw=1.0, ls="--", label="activation a")
            top = max(0.05, float(max(u.max(), rec[f"a_{m}"].max()))) * 1.15
            bursts = emg_bursts(emg, m)
            alt = emg_bursts(emg, m, "alternate")
            bar_h = 0.07 * top
            for k, (abbr, spans) in enumerate(bursts.items()):
                y0 = -(k + 1) * 1.3 * bar_h
                for a, b in alt.get(abbr, []):  # under the primary bars: visible where it differs
                    ax.fill_between([a, b], y0, y0 + bar_h, facecolor="none", edgecolor="tab:red", hatch="///",
                                    lw=0.5)
                for a, b in spans:
                    ax.fill_between([a, b], y0, y0 + bar_h, color="tab:red", alpha=0.75, lw=0)
                ax.text(END_PERCENT + 0.3, y0 + 0.5 * bar_h, abbr, fontsize=6.5, va="center", clip_on=False)
            ax.set_ylim(-(len(bursts) + 0.3) * 1.3 * bar_h, top)
            ax.axhline(0, color="0.6", lw=0.5)
            t = tmap[m]
            ax.set_title(f"{LABEL[m]}   (u during EMG-on / EMG-off {t['u_on_over_u_off']:.2f}, "
                         f"on/off agreement {100 * t['agreement']:.0f} %)", fontsize=8.5)
            ax.set_ylabel("u, a", fontsize=8)
            _xaxis(ax, label=(r == 4))
            if r == 0 and c == 0:
                ax.fill_between([], [], [], color="tab:red", alpha=0.75, label="EMG on (Perry 1992)")
                ax.fill_between([], [], [], facecolor="none", edgecolor="tab:red", hatch="///",
                                label="alternate pattern")
                ax.legend(fontsize=7, loc="upper right")
    from matplotlib.ticker import FuncFormatter

    top_ax = axes[0, 1].secondary_xaxis("top", functions=(lambda p: p + SWING_SHIFT, lambda p: p - SWING_SHIFT))
    top_ax.xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x % 100:g}"))
    top_ax.set_xlabel("% of the left (swing) leg's own cycle", fontsize=8)
    fig.suptitle("Figure 10: excitations of the ten musculotendons (stance muscles left, swing right), with the "
                 "normal EMG on-times of Perry (1992)\n(swing muscles: left-leg timing shifted by half a cycle)",
                 fontsize=10.5)
    fig.savefig(out / "gait_fig10_excitations.png", dpi=110)
    plt.close(fig)
    _write_csv(out / "gait_fig10_excitations.csv",
               ["time_s", "cycle_percent", *EXCITATIONS, *[f"a_{m}" for m in MUSCLES],
                *[f"emg_on_{m}" for m in MUSCLES]],
               [rec["time"], pct, *[rec[e] for e in EXCITATIONS], *[rec[f"a_{m}"] for m in MUSCLES],
                *[emg_on(emg, m, pct).astype(float) for m in MUSCLES]])
    with open(out / "gait_fig10_emg_timing.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(timing[0]))
        w.writeheader()
        w.writerows(timing)
    return timing


# Figure 12 ------------------------------------------------------------------------------------------------------
def figure12(res, out: Path) -> None:
    plt = _plt()
    rec = res.rec
    pct = rec["cycle_percent"]
    ref = reference_angles(rec)
    fig, axes = plt.subplots(3, 2, figsize=(11, 9), sharex=True, layout="constrained")
    for k, (j, leg, label) in enumerate(ANGLES6):
        ax = axes[k % 3, 0 if leg == "stance" else 1]
        ax.plot(pct, np.degrees(ref[j]), color="0.45", lw=2.5, alpha=0.6, label="reference (subject01 IK)")
        ax.plot(pct, np.degrees(rec[j]), color="tab:blue", lw=1.4, label="simulation")
        ax.set_title(f"{leg} ({'right' if leg == 'stance' else 'left'}) {label}: RMS {res.rms_deg[j]:.1f} deg",
                     fontsize=9.5)
        ax.set_ylabel("deg")
        for ev, ls in (("heel_strike_percent", ":"), ("flat_foot_percent", "--")):
            ax.axvline(res.events[ev], color="tab:red", lw=0.8, ls=ls)
        _xaxis(ax, label=(k % 3 == 2))
        if k == 0:
            ax.plot([], [], color="tab:red", ls=":", lw=0.8, label="swing heel strike")
            ax.plot([], [], color="tab:red", ls="--", lw=0.8, label="flat foot")
            ax.legend(fontsize=7.5)
    fig.suptitle("Figure 12: joint trajectories, simulated vs reference (flexion and dorsiflexion positive)",
                 fontsize=11)
    fig.savefig(out / "gait_fig12_joint_angles.png", dpi=110)
    plt.close(fig)
    _write_csv(out / "gait_fig12_joint_angles.csv",
               ["time_s", "cycle_percent", *[f"{j}_deg" for j in JOINTS], *[f"{j}_ref_deg" for j in JOINTS]],
               [rec["time"], pct, *[np.degrees(rec[j]) for j in JOINTS], *[np.degrees(ref[j]) for j in JOINTS]])


# Figure 13 ------------------------------------------------------------------------------------------------------
def figure13(res, out: Path) -> None:
    plt = _plt()
    rec = res.rec
    pct = rec["cycle_percent"]
    fig, axes = plt.subplots(5, 2, figsize=(10, 11), sharex=True, layout="constrained")
    for c, group in enumerate((STANCE_M, SWING_M)):
        for r, m in enumerate(group):
            ax = axes[r, c]
            ax.plot(pct, rec[f"F_t_norm_{m}"], color="tab:green")
            lo, hi = res.fibres[m]
            ax.set_title(f"{LABEL[m]}  (l_m/l0 {lo:.2f}..{hi:.2f})", fontsize=9)
            ax.set_ylabel("F_t / F0", fontsize=8)
            ax.set_ylim(bottom=0)
            _xaxis(ax, label=(r == 4))
    fig.suptitle("Figure 13: normalized tendon forces (stance muscles left, swing right)", fontsize=11)
    fig.savefig(out / "gait_fig13_tendon_forces.png", dpi=110)
    plt.close(fig)
    _write_csv(out / "gait_fig13_tendon_forces.csv",
               ["time_s", "cycle_percent", *F_T_NORM, *L_M_NORM],
               [rec["time"], pct, *[rec[n] for n in F_T_NORM], *[rec[n] for n in L_M_NORM]])


# Figures 15 and 16 ----------------------------------------------------------------------------------------------
def figure_stress(res, out: Path, instant: str, number: int) -> None:
    plt = _plt()
    p = res.instants[instant]
    z = p["zeta"]
    what = "heel strike" if instant == "heel_strike" else "flat foot"
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True, layout="constrained")
    styles = {"with": dict(color="k", lw=1.6), "nm": dict(color="k", lw=1.2, ls="--"),
              "nm_chapter": dict(color="tab:blue", lw=1.0, ls=":"), "chapter": dict(color="0.55", lw=1.0)}
    for ax, c in zip(axes.flat, CORTICES):
        for case, st in styles.items():
            ax.plot(z, p[CASES[case] + c], label=CASE_LABELS[case], **st)
        ax.axhline(0, color="0.7", lw=0.6)
        ax.set_title(f"{c} cortex", fontsize=10)
        ax.set_ylabel("sigma_zeta (MPa, tension +)")
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("distance from the knee centre along the tibia (m), proximal to distal")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(f"Figure {number}: axial normal stress along the stance tibia at {what} "
                 f"(t = {p['time']:.3f} s, {p['percent']:.1f} % of the cycle)\n"
                 f"peak |sigma| {peak_abs(p, 'with'):.1f} MPa with muscles, {peak_abs(p, 'nm'):.1f} MPa NM (net joint "
                 f"moments); the chapter's NM {peak_abs(p, 'nm_chapter'):.1f}, its reactions {peak_abs(p, 'chapter'):.1f} MPa",
                 fontsize=10)
    stem = f"gait_fig{number}_tibia_stress_{instant}"
    fig.savefig(out / f"{stem}.png", dpi=110)
    plt.close(fig)
    cols = [(f"{case}_{c}_MPa", p[CASES[case] + c]) for case in CASES for c in CORTICES]
    _write_csv(out / f"{stem}.csv", ["zeta_m", *[n for n, _ in cols]], [z, *[v for _, v in cols]])


def figure_peak_stress(res, out: Path) -> None:
    plt = _plt()
    s = res.stress_series
    pct = s["cycle_percent"]
    fig, ax = plt.subplots(figsize=(10, 5), layout="constrained")
    series = {"with": "contact_", "nm": "net_", "nm_chapter": "sigma_nm_"}
    styles = {"with": dict(lw=1.5), "nm": dict(lw=1.2, ls="--"), "nm_chapter": dict(lw=1.0, ls=":")}
    for case, pre in series.items():
        ax.plot(pct, s[pre + "max"], color="tab:red", label=f"peak tension, {CASE_LABELS[case]}", **styles[case])
        ax.plot(pct, s[pre + "min"], color="tab:blue", label=f"peak compression, {CASE_LABELS[case]}", **styles[case])
    ax.axhline(0, color="0.6", lw=0.6)
    for ev, ls, lab in (("heel_strike_percent", ":", "swing heel strike"), ("flat_foot_percent", "-.", "flat foot")):
        ax.axvline(res.events[ev], color="0.3", lw=0.9, ls=ls, label=lab)
    ax.set_ylabel("sigma_zeta (MPa)")
    ax.set_title("Stance tibia: largest tensile and compressive axial stress over the sections and the four "
                 "cortices, every 5 ms (TibiaStress)", fontsize=10)
    _xaxis(ax)
    ax.legend(fontsize=8, ncol=2)
    fig.savefig(out / "gait_tibia_peak_stress.png", dpi=110)
    plt.close(fig)
    keys = [k for k in s if k not in ("time", "cycle_percent")]
    _write_csv(out / "gait_tibia_peak_stress.csv", ["time_s", "cycle_percent", *keys],
               [s["time"], pct, *[s[k] for k in keys]])


# co-simulation --------------------------------------------------------------------------------------------------
def figure_cosim(res, out: Path) -> None:
    from movesim.gait.walk import COSIM_WINDOW, H

    plt = _plt()
    study = res.cosim
    hs = sorted(study, reverse=True)
    fig = plt.figure(figsize=(12, 13), layout="constrained")
    gs = fig.add_gridspec(4, 2)
    h1 = min(hs, key=lambda h: abs(h - H))
    co, mono = study[h1]["co"], study[h1]["mono"]
    pc = lambda t: START_PERCENT + 100.0 * t / CYCLE  # noqa: E731
    for c, joints in enumerate((["ankle_dorsiflexion_st", "knee_flexion_st", "hip_flexion_st", "hip_abduction_st"],
                                ["ankle_dorsiflexion_sw", "knee_flexion_sw", "hip_flexion_sw"])):
        ax = fig.add_subplot(gs[0, c])
        for k, j in enumerate(joints):
            col = f"C{k}"
            ax.plot(pc(mono["time"]), np.degrees(mono[j]), color=col, lw=3, alpha=0.35)
            ax.plot(pc(co["time"]), np.degrees(co[j]), color=col, lw=1.0, ls="--", label=j)
        ax.axvline(pc(COSIM_WINDOW), color="0.4", lw=0.8, ls=":")
        ax.set_title(f"joint angles at h = {h1 * 1e3:g} ms: monolithic (wide) vs co-simulation (dashed)", fontsize=9)
        ax.set_ylabel("deg")
        ax.legend(fontsize=7)
        _xaxis(ax)
    for c, (keys, unit, scale) in enumerate(((JOINTS, "deg", np.degrees), ([f"F_t_norm_{m}" for m in MUSCLES],
                                                                          "F_t/F0", lambda x: x))):
        ax = fig.add_subplot(gs[1, c])
        for h in hs:
            cc, mm = study[h]["co"], study[h]["mono"]
            n = min(len(cc["time"]), len(mm["time"]))
            d = np.max([np.abs(scale(cc[k][:n] - mm[k][:n])) for k in keys], axis=0)
            line, = ax.semilogy(pc(cc["time"][:n]), np.maximum(d, 1e-6), lw=1.0, label=f"h = {h * 1e3:g} ms")
            if study[h]["co_failed"]:
                ax.plot(pc(study[h]["co_failed"][0]), d[-1], "x", color=line.get_color(), ms=7)
        ax.axvline(pc(COSIM_WINDOW), color="0.4", lw=0.8, ls=":", label=f"comparison window ({COSIM_WINDOW:g} s)")
        ax.set_title(f"largest |co-sim - monolithic| over the {'7 joint angles' if c == 0 else '10 muscles'} "
                     "(x: the co-simulation's failed step)", fontsize=9)
        ax.set_ylabel(unit)
        ax.legend(fontsize=7.5)
        _xaxis(ax)
    ax = fig.add_subplot(gs[2, :])
    for h in hs:
        if abs(h - h1) < 1e-12:
            continue
        tm, d = study[h]["mono_vs_1ms"]
        ax.semilogy(pc(tm), np.maximum(d, 1e-6), lw=1.0, label=f"monolithic at h = {h * 1e3:g} ms vs at 1 ms"
                    + (f" (fails at {study[h]['mono_failed'][0]:.3f} s)" if study[h]["mono_failed"] else ""))
    ax.set_title("the monolithic walk's own sensitivity to the sampling of its excitations (u(t_n) held over each "
                 "step): largest joint-angle difference", fontsize=9)
    ax.set_ylabel("deg")
    ax.legend(fontsize=8)
    _xaxis(ax)
    ax = fig.add_subplot(gs[3, :])
    hh = np.array(hs)
    ea = np.array([study[h]["max_angle_deg"] for h in hs])
    ef = np.array([study[h]["max_F_norm"] for h in hs])
    ax.loglog(hh * 1e3, ea, "o-", label="max joint-angle difference (deg)")
    ax.loglog(hh * 1e3, ef, "s-", label="max F_t/F0 difference")
    ax.loglog(hh * 1e3, ea[0] * hh / hh[0], "k:", lw=0.8, label="first order (slope 1)")
    ax.set_xlabel("communication step h (ms)")
    ax.set_title(f"convergence of the Gauss-Seidel co-simulation to the monolithic model over the first "
                 f"{COSIM_WINDOW:g} s", fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.suptitle("GaitSkeleton (external muscles) + 10 Musculotendon FMUs + two TibiaStress, Gauss-Seidel, under the "
                 "walking controls, vs the monolithic GaitSkeleton at the same step", fontsize=10.5)
    fig.savefig(out / "gait_walk_cosim.png", dpi=110)
    plt.close(fig)
    with open(out / "gait_walk_cosim.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["step_s", "span", "quantity", "max_abs_difference", "unit"])
        for h in hs:
            reached = min(study[h]["co"]["time"][-1], study[h]["mono"]["time"][-1])
            for span, diff, sd in ((f"0-{COSIM_WINDOW:g} s", study[h]["diff"], study[h].get("stress_diff", {})),
                                   (f"0-{reached:.4f} s", study[h]["diff_full"], study[h].get("stress_diff_full", {}))):
                for k, v in diff.items():
                    w.writerow([h, span, k, v, "deg" if k in JOINTS else "F_t/F0"])
                for k, v in sd.items():  # the tibias' extremes (contact: with muscles, net: NM)
                    w.writerow([h, span, k, v, "MPa"])
    with open(out / "gait_walk_cosim_growth.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["step_s", "time_s", "max_joint_angle_difference_deg", "monolithic_vs_1ms_deg"])
        for h in hs:
            t, d = study[h]["angle_growth"]
            tm, dm = study[h]["mono_vs_1ms"]
            dmap = dict(zip(np.round(tm, 9), dm))
            for ti, di in zip(t, d):
                w.writerow([h, ti, di, dmap.get(round(float(ti), 9), "")])


def write_all(res, out: Path, emg_path: Path = EMG_FILE) -> dict:
    """Every figure and CSV; returns {"emg_timing": rows}."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    emg = load_emg(emg_path)
    timing = figure10(res, out, emg)
    figure12(res, out)
    figure13(res, out)
    figure_stress(res, out, "heel_strike", 15)
    figure_stress(res, out, "flat_foot", 16)
    figure_peak_stress(res, out)
    if res.cosim:
        figure_cosim(res, out)
    rec = res.rec
    names = [k for k in rec if k != "time"]
    _write_csv(out / "gait_walk_monolithic.csv", ["time_s", *names], [rec["time"], *[rec[k] for k in names]])
    return {"emg_timing": timing}
