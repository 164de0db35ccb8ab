"""The walking analysis of given excitation Controls: the chapter's half gait cycle (14 % to 62 % of the right
leg's cycle) run forward, its events, the stance tibia's stresses and the co-simulation check.

analyse(controls) does, in order:

(a) the monolithic forward run (movesim.gait.simulate: GaitSkeleton with the ten musculotendons inside, u(t_n)
    held over each step) at a 1 ms communication step, recording record_names(): q, qd, q_ref, qd_ref, the
    Figure-11 joint angles, the heel heights (and those of the reference pose), the ground reactions, F_t/F0,
    l_m/l0, the activations, cycle_percent and every tibia_* output (the stance tibia's loads in the
    TibiaStress frame);
(b) the events (events()): the swing heel strike, the first recorded point with z_heel_sw < 0 after the swing
    heel has been above the ground, and the flat-foot instant, the first point at or after heel strike where the
    swing sole is flat (its angle with the ground delta = asin(-sin q8 cos q4), toe up positive, reaches 0) --
    or, if the sole never gets flat, the end of the run (62 %); `flat_foot_rule` says which one was used;
(c) three TibiaStress instances, one per reading of the stance tibia's joint loads (READINGS: contact, net,
    chapter; movesim.gait.tibia.reading_links: TibiaStress input <- GaitSkeleton output), at the two instants, giving
    sigma_zeta at the four cortices along the bone in the CASES with muscles (joint contact forces and muscle
    forces), NM (the joint reaction forces alone, the chapter's) and, for comparison, net joint moments and the
    chapter's own reading with muscles; and every STRESS_EVERY (5 ms) the largest tensile and compressive stress of
    each case over the half cycle;
(d) the co-simulation of the same controls (movesim.gait.cosim: the SSP gait system, ten Musculotendon FMUs +
    GaitSkeleton with external muscles + two TibiaStress, the contact and the net reading wired as in (c), Gauss-Seidel,
    input order 1) at COSIM_STEPS = 2, 1 and 0.5 ms, each against the
    monolithic FMU run at the same step (the same excitation samples), so that the differences are the
    master's coupling error alone: max joint-angle (deg) and F_t/F0 differences per step over the first
    COSIM_WINDOW s (see there why not the whole half cycle), and, over the whole half cycle, how far each run
    got and how the difference grew; also each monolithic run against the 1 ms one (what the sampling of the
    excitations alone does); and the tibias' extremes, over the window and at the two instants of (b), against the
    monolithic system's at the same step and against the walk's of (c) (cosim_tibia).

Body weight: the chapter's 76 kg male, BW = 76 * 9.81 N.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from movesim.gait import cosim
from movesim.gait.controls import Controls
from movesim.gait.cosim import StepFailed
from movesim.gait.names import (ACTIVATIONS, EXCITATIONS, F_T_NORM, JOINTS, L_M_NORM, MUSCLES, Q, Q_REF, QD,
                                QD_REF)
from movesim.gait.tibia import READINGS, reading_links, reading_parameters

ROOT = Path(__file__).resolve().parents[2]
H = 1e-3  # communication step of the monolithic run, s
STRESS_EVERY = 5e-3  # spacing of the peak-stress series, s
COSIM_STEPS = (2e-3, 1e-3, 5e-4)  # the co-simulation's convergence study, s
# The co-simulation is compared over the first COSIM_WINDOW s of the half cycle. The optimised walk is open-loop
# unstable: a difference between two correct integrations grows by e about every 45 ms from ~0.15 s on. Measured
# on data/gait_controls.json with values only (input order 0; largest joint-angle difference, co-sim vs
# monolithic at the same step):
#   t          0.20   0.25   0.30   0.35   0.40   0.50 s
#   h = 2 ms   0.69   2.14   5.57   15.9   35.6   63.7 deg
#   h = 1 ms   0.39   1.20   3.11   8.56   22.0   47.2
#   h = 0.5    0.21   0.63   1.64   4.42   11.3   17.5
#   h = 0.25   0.11   0.33   0.84   2.25   5.83   8.15
# first order in h up to ~0.35 s, then the runs part, and every such run stopped at 0.566-0.576 s (stance soleus
# path too short). With input order 1 (the default, second order) the window's differences are 0.024, 0.0040,
# 0.0009 deg at 2, 1, 0.5 ms, every run reaches the end, and over the whole half cycle they stay below 0.7 deg.
# The monolithic run is as sensitive to the sampling of its excitations (u(t_n) held over each step): at 0.5 ms
# it differs from the 1 ms run by 1.0 deg at 0.30 s, 7.9 at 0.40 s and 26 at 0.50 s, and at 0.25 ms it fails at
# 0.586 s; the integrator's tolerance does not matter (rtol 1e-6 vs 1e-10: 0.04 deg at the end). So the
# optimised walk is that of the 1 ms samples; within the window the master's error is ordered in h, which is
# what checks the master.
COSIM_WINDOW = 0.25
BODY_MASS = 76.0
G = 9.81
BW = BODY_MASS * G
START_PERCENT, END_PERCENT = 14.0, 62.0
CYCLE = 1.235  # s, the reference trial's right-leg cycle (biomech/src/gait/reference.rs)
CORTICES = ("medial", "lateral", "anterior", "posterior")
GRF = ["grf_st_x", "grf_st_y", "grf_st_z", "grf_sw_x", "grf_sw_y", "grf_sw_z"]
# The six tracked angles of the chapter's Figure 12: (joint output, leg, label)
ANGLES6 = [("hip_flexion_st", "stance", "hip flexion"), ("knee_flexion_st", "stance", "knee flexion"),
           ("ankle_dorsiflexion_st", "stance", "ankle dorsiflexion"),
           ("hip_flexion_sw", "swing", "hip flexion"), ("knee_flexion_sw", "swing", "knee flexion"),
           ("ankle_dorsiflexion_sw", "swing", "ankle dorsiflexion")]
STRESS_PEAKS = ["sigma_max", "sigma_min", "sigma_nm_max", "sigma_nm_min"]
STRESS_WHERE = ["zeta_sigma_max", "zeta_sigma_min", "zeta_sigma_nm_max", "zeta_sigma_nm_min"]
STRESS_SITES = ["site_sigma_max", "site_sigma_min", "site_sigma_nm_max", "site_sigma_nm_min"]
SITE_NAMES = {1: "anterior", 2: "posterior", 3: "medial", 4: "lateral"}  # TibiaStress's site_* codes


TIBIA_R = [f"tibia_R[{i},{j}]" for i in range(1, 4) for j in range(1, 4)]


def record_names() -> list[str]:
    """Every output the monolithic run records."""
    return [*Q, *QD, *Q_REF, *QD_REF, *JOINTS, "z_heel_st", "z_heel_sw", "z_heel_st_ref", "z_heel_sw_ref", *GRF,
            *F_T_NORM, *L_M_NORM, *ACTIVATIONS, "cycle_percent",
            *dict.fromkeys(b for r in READINGS for _, b in reading_links(r)), *TIBIA_R]


# (a) the monolithic run ---------------------------------------------------------------------------------------
def forward(controls: Controls, h: float = H, duration: float | None = None) -> dict:
    """The monolithic forward run; adds u_<m> (the excitations handed to the FMU at each point) to the record."""
    from movesim.gait.simulate import GaitSimulator

    with GaitSimulator(record_names(), step=h) as sim:
        rec = sim.run(controls, duration=duration)
    rec.update({e: col for e, col in zip(EXCITATIONS, controls.u(rec["time"]).T)})
    return rec


def joint_angles_from_q(q: dict | np.ndarray) -> dict:
    """The Figure-11 joint angles (rad) from generalized coordinates (biomech/src/gait/mod.rs, "Joint angles"):
    ankle st q2 - q1 - pi/2, sw q7 - q8 - pi/2; knee st q2 - q3, sw q7 - q6; hip st q5 - q3, sw q5 - q6;
    hip abduction q4. `q`: array (..., 8) or a sequence of 8 arrays."""
    q = [np.asarray(x) for x in (q if not isinstance(q, np.ndarray) else np.moveaxis(q, -1, 0))]
    q1, q2, q3, q4, q5, q6, q7, q8 = q
    return {"ankle_dorsiflexion_st": q2 - q1 - math.pi / 2, "knee_flexion_st": q2 - q3, "hip_flexion_st": q5 - q3,
            "hip_abduction_st": q4, "ankle_dorsiflexion_sw": q7 - q8 - math.pi / 2, "knee_flexion_sw": q7 - q6,
            "hip_flexion_sw": q5 - q6}


def reference_angles(rec: dict) -> dict:
    """The joint angles of the reference state q_ref at each recorded time (rad)."""
    return joint_angles_from_q([rec[n] for n in Q_REF])


def check_angle_formulas(rec: dict, tol: float = 1e-9) -> float:
    """The joint-angle formulas applied to the simulated q must give the FMU's own joint outputs (so the same
    formulas may be used on q_ref); returns the largest deviation (rad), raising above tol."""
    mine = joint_angles_from_q([rec[n] for n in Q])
    dev = max(float(np.max(np.abs(mine[j] - rec[j]))) for j in JOINTS)
    if dev > tol:
        raise AssertionError(f"the joint-angle formulas differ from the FMU's outputs by {dev:.3g} rad")
    return dev


def tracking_rms(rec: dict) -> dict:
    """RMS (deg) over the run of simulated minus reference joint angle, the six angles of ANGLES6."""
    ref = reference_angles(rec)
    return {j: float(np.degrees(np.sqrt(np.mean((rec[j] - ref[j]) ** 2)))) for j, _, _ in ANGLES6}


# (b) events -----------------------------------------------------------------------------------------------------
def sole_angle(rec: dict) -> np.ndarray:
    """Swing sole angle with the ground, rad, toe up positive: asin(F2.x . N.z) = asin(-sin q8 cos q4)
    (scripts/gen_gait_eom.py, the flat-foot spring's delta)."""
    return np.arcsin(-np.sin(rec["q[8]"]) * np.cos(rec["q[4]"]))


def events(rec: dict) -> dict:
    """Swing heel strike and flat foot: times (s), percent of the right-leg cycle and sample indices."""
    t, pct, z = rec["time"], rec["cycle_percent"], rec["z_heel_sw"]
    above = np.flatnonzero(z > 0.0)
    if above.size == 0:
        raise ValueError("the swing heel is never above the ground: no swing")
    after = np.flatnonzero((z < 0.0) & (np.arange(len(z)) > above[0]))
    if after.size == 0:
        raise ValueError(f"no swing heel strike: z_heel_sw stays >= 0 until t = {t[-1]:.4f} s "
                         f"(min {1e3 * z[above[0]:].min():.1f} mm)")
    i_hs = int(after[0])
    delta = sole_angle(rec)
    flat = np.flatnonzero((delta <= 0.0) & (np.arange(len(t)) >= i_hs))
    if flat.size:
        i_ff, rule = int(flat[0]), "first point at or after heel strike with the swing sole flat (delta <= 0)"
    else:
        i_ff, rule = len(t) - 1, "the end of the run (62 %): the swing sole never got flat"
    return {"heel_strike_index": i_hs, "heel_strike_time": float(t[i_hs]), "heel_strike_percent": float(pct[i_hs]),
            "flat_foot_index": i_ff, "flat_foot_time": float(t[i_ff]), "flat_foot_percent": float(pct[i_ff]),
            "flat_foot_rule": rule, "flat_foot_by_sole": bool(flat.size), "sole_angle_at_heel_strike_deg":
            float(np.degrees(delta[i_hs]))}


def mean_vertical_grf_bw(rec: dict) -> float:
    """Time average over the run of the total vertical ground reaction (stance + swing), in body weights
    (trapezoidal rule, so a shortened last step counts for what it is)."""
    fz = (rec["grf_st_z"] + rec["grf_sw_z"]) / BW
    t = rec["time"]
    return float(np.trapezoid(fz, t) / (t[-1] - t[0]))


def fibre_ranges(rec: dict) -> dict:
    """(min, max) of l_m/l0 per muscle over the run."""
    return {m: (float(rec[n].min()), float(rec[n].max())) for m, n in zip(MUSCLES, L_M_NORM)}


# (c) the tibia stresses -----------------------------------------------------------------------------------------
# The three readings of the stance tibia's joint loads (READINGS: contact, net, chapter), their links and their
# TibiaStress set-ups are movesim.gait.tibia's (reading_links, reading_parameters): the co-simulated system
# (movesim.ssp) wires its TibiaStress instances by the same rule. contact is the with-muscles case of Figures 15 and
# 16, net the NM case; the chapter's reading (residual = uniform) gives its NM and with-muscles cases for comparison
# (CASES nm_chapter, chapter).


class _Tibia:
    """One TibiaStress instance for one reading of the joint loads (READINGS), moved from recorded instant to recorded
    instant: it has no state, so each fmi2DoStep to the next instant only moves its clock and its outputs follow the
    inputs."""

    def __init__(self, rec: dict, t0: float, i0: int, reading: str = "chapter"):
        from movesim.slave import Slave

        self.rec = rec
        self.links = reading_links(reading)
        self.s = Slave("TibiaStress", f"walk-tibia-{reading}")
        self.n = int(self.s.vars["n_sections"].start)
        self.s.fmu.setupExperiment(startTime=t0, stopTime=float(rec["time"][-1]) + 1.0)
        self.s.set(**reading_parameters(reading))  # net: the muscle forces stay at their zero start values
        self.vin = [self.s.vr(a) for a, _ in self.links]
        self._set(i0)
        self.s.fmu.enterInitializationMode()
        self.s.fmu.exitInitializationMode()
        self.s.t = t0
        self.zeta = np.array(self.s.get(*[f"zeta[{k}]" for k in range(1, self.n + 1)]))
        self._peak_vr = [self.s.vr(n) for n in STRESS_PEAKS + STRESS_WHERE]
        self._site_vr = [self.s.vr(n) for n in STRESS_SITES]
        self._prof = {f"sigma_{c}": [self.s.vr(f"sigma_{c}[{k}]") for k in range(1, self.n + 1)] for c in CORTICES}
        self._prof.update({f"sigma_nm_{c}": [self.s.vr(f"sigma_nm_{c}[{k}]") for k in range(1, self.n + 1)]
                           for c in CORTICES})

    def _set(self, i: int) -> None:
        self.s.fmu.setReal(self.vin, [float(self.rec[b][i]) for _, b in self.links])

    def goto(self, i: int) -> None:
        t = float(self.rec["time"][i])
        self._set(i)
        if t > self.s.t:
            try:
                self.s.step(t - self.s.t)
            except Exception as e:
                msgs = self.s.log.messages(2)
                raise StepFailed(f"TibiaStress failed its step at t = {self.s.t:.4f} s: {(msgs or [str(e)])[-1]}",
                                 time=self.s.t) from None
        elif t < self.s.t:
            raise ValueError("the tibia instants must come in time order")

    def peaks(self) -> list[float]:
        return self.s.fmu.getReal(self._peak_vr) + [float(x) for x in self.s.fmu.getInteger(self._site_vr)]

    def profiles(self) -> dict:
        return {k: np.array(self.s.fmu.getReal(v)) for k, v in self._prof.items()}

    def close(self) -> None:
        self.s.close()


def tibia_stress(rec: dict, instants: dict, every: float = STRESS_EVERY) -> tuple[dict, dict]:
    """Profiles at the named instants {name: index} and the peak series every `every` seconds (plus the
    instants), in the three readings (READINGS). Returns (instants: {name: {time, percent, zeta, sigma_<c>,
    sigma_nm_<c> (chapter), contact_<c>, net_<c>, peaks...}}, series: {time, cycle_percent, sigma_max, ...,
    zeta_*, site_* (chapter), contact_max, contact_min, net_max, net_min})."""
    t = rec["time"]
    grid = set(int(i) for i in np.unique(np.searchsorted(t, np.arange(0.0, t[-1] + 1e-12, every) - 1e-9)))
    grid |= {len(t) - 1, *instants.values()}
    order = sorted(grid)
    tibs: dict = {}
    rows, prof = [], {}
    try:
        for r in READINGS:
            tibs[r] = _Tibia(rec, float(t[order[0]]), order[0], r)
        for i in order:
            for tib in tibs.values():
                tib.goto(i)
            balanced = [x for r in ("contact", "net") for x in tibs[r].peaks()[:2]]
            rows.append([float(t[i]), float(rec["cycle_percent"][i]), *tibs["chapter"].peaks(), *balanced])
            for name, j in instants.items():
                if j == i:
                    p = tibs["chapter"].profiles()
                    for r in ("contact", "net"):
                        p.update({f"{r}_{c}": v for c, v in ((c, tibs[r].profiles()[f"sigma_{c}"]) for c in CORTICES)})
                    pk = dict(zip(STRESS_PEAKS + STRESS_WHERE + STRESS_SITES, rows[-1][2:]))
                    prof[name] = {"time": float(t[i]), "percent": float(rec["cycle_percent"][i]), "index": i,
                                  "zeta": tibs["chapter"].zeta.copy(), **p, **pk}
    finally:
        for tib in tibs.values():
            tib.close()
    arr = np.array(rows)
    keys = ["time", "cycle_percent", *STRESS_PEAKS, *STRESS_WHERE, *STRESS_SITES,
            "contact_max", "contact_min", "net_max", "net_min"]
    series = {k: arr[:, j] for j, k in enumerate(keys)}
    return prof, series


# The stress cases at an instant (profile keys <prefix><cortex>): with muscles, the contact reading; NM, the net joint
# moments (the muscles as torques at the joints: without muscle forces, the one NM load case that balances the bone);
# and, for comparison, the chapter's own NM (the joint reaction forces alone: what it leaves unbalanced, the muscles'
# torques, spread by residual = uniform; its peak depends on that rule, see the README) and its reading with muscles.
CASES = {"with": "contact_", "nm": "net_", "nm_chapter": "sigma_nm_", "chapter": "sigma_"}
CASE_LABELS = {"with": "with muscles (joint contact forces and muscle forces)",
               "nm": "NM: net joint moments (muscles as joint torques)",
               "nm_chapter": "NM, the chapter's: joint reaction forces only",
               "chapter": "with muscles, the chapter's reactions R_k1, R_k2"}


def peak_abs(profile: dict, case: str = "with") -> float:
    """Largest |sigma_zeta| over the sections and the four cortices (MPa) of one of CASES."""
    return float(max(np.abs(profile[CASES[case] + c]).max() for c in CORTICES))


def peak_tension(profile: dict, case: str = "with") -> float:
    return float(max(profile[CASES[case] + c].max() for c in CORTICES))


# (d) the co-simulation -------------------------------------------------------------------------------------------
def _run_to_failure(fn, T: float, h: float, controls, **kw):
    """A co-simulated or monolithic run over [0, T]; a failed step gives the points reached and the failure time."""
    try:
        return fn(T, h, controls, shorten_last=True, **kw), None
    except StepFailed as e:
        if e.rows is None:
            raise
        return e.rows, (e.time, str(e))


def _upto(run: dict, n: int) -> dict:
    return {k: v[:n] for k, v in run.items()}


def _max_angle(a: dict, b: dict) -> np.ndarray:
    return np.max([np.abs(np.degrees(a[j] - b[j])) for j in JOINTS], axis=0)


def cosim_study(controls: Controls, steps=COSIM_STEPS, duration: float | None = None, window: float = COSIM_WINDOW,
                stress: bool = True) -> dict:
    """Co-simulation against the monolithic FMU run at each step h, over the whole duration (both end exactly
    at it, or where a step fails). Returns {h: {...}} with "co", "mono" (the runs, up to where they got),
    "diff" (max |co - mono| per quantity over [0, window]: joint angles in deg, F_t/F0), "max_angle_deg",
    "worst_angle", "max_F_norm", "worst_muscle" (of "diff"), "diff_full" (the same up to where both got),
    "co_failed" / "mono_failed" (None, or (time, message)), "angle_growth" (t, largest joint-angle
    difference over time) and "mono_vs_1ms" (largest joint-angle difference of this step's monolithic run
    from the 1 ms one, over time, on the common points). With `stress` both systems carry the two TibiaStress
    instances of the SSP gait system (contact and net reading, cosim.STRESS) at every h, and "stress_diff" /
    "stress_diff_full" are the largest |co - mono| of each extreme (MPa) over the window / up to where both got."""
    from movesim.gait.simulate import controls_parameters, parameter_defaults

    # the SSP system runs GaitSkeleton at its defaults: controls made for other parameters are another model there
    wanted = controls_parameters(controls)
    defaults = parameter_defaults(list(wanted)) if wanted else {}
    other = {k: v for k, v in wanted.items() if defaults.get(k) != v}
    if other:
        raise ValueError(f"the co-simulated system runs GaitSkeleton's defaults {defaults}; these controls belong to {other}")
    T = float(controls.duration if duration is None else duration)
    out = {}
    for h in steps:
        co, co_failed = _run_to_failure(cosim.cosimulate, T, h, controls, stress=stress)
        mono, mono_failed = _run_to_failure(cosim.monolithic, T, h, controls, stress=stress)
        n = min(len(co["time"]), len(mono["time"]))
        co_n, mono_n = _upto(co, n), _upto(mono, n)
        win = int(np.searchsorted(co_n["time"], window + 1e-12))
        if win < 2 or co_n["time"][win - 1] < window - 1e-12:
            raise RuntimeError(f"h = {h:g} s: the runs did not reach the comparison window's end {window:g} s "
                               f"(co-simulation: {co_failed}, monolithic: {mono_failed})")
        d = cosim.differences(_upto(co_n, win), _upto(mono_n, win))
        jw = max(JOINTS, key=d.get)
        mw = max(MUSCLES, key=d.get)
        out[h] = {"co": co, "mono": mono, "diff": d, "max_angle_deg": d[jw], "worst_angle": jw,
                  "max_F_norm": d[mw], "worst_muscle": mw, "diff_full": cosim.differences(co_n, mono_n),
                  "co_failed": co_failed, "mono_failed": mono_failed,
                  "angle_growth": (co_n["time"], _max_angle(co_n, mono_n))}
        if stress:
            out[h]["stress_diff"] = {k: float(np.max(np.abs(co_n[k][:win] - mono_n[k][:win]))) for k in cosim.STRESS}
            out[h]["stress_diff_full"] = {k: float(np.max(np.abs(co_n[k] - mono_n[k]))) for k in cosim.STRESS}
    h1 = min(out, key=lambda h: abs(h - H))
    ref = out[h1]["mono"]
    for h, v in out.items():
        tm = v["mono"]["time"]
        ia = np.flatnonzero(np.isin(np.round(tm, 9), np.round(ref["time"], 9)))
        ib = np.searchsorted(np.round(ref["time"], 9), np.round(tm[ia], 9))
        v["mono_vs_1ms"] = (tm[ia], _max_angle(_pick(v["mono"], ia), _pick(ref, ib)))
    return out


# The tibia's extremes at the two instants in a run (cosim.STRESS; MPa): with muscles the contact reading, NM the net
# joint moments, as the walk's CASES "with" and "nm".
TIBIA_CASES = {"with": "contact", "nm": "net"}


def run_tibia_peaks(run: dict, t: float) -> dict | None:
    """The recorded TibiaStress extremes of a run (cosimulate / monolithic with stress) at the first point at or after
    time t: {"time", "<reading>_max", "<reading>_min", and per case of TIBIA_CASES its peak |sigma|}; None if the run
    did not get there."""
    k = int(np.searchsorted(run["time"], t - 1e-9))
    if k >= len(run["time"]):
        return None
    out = {"time": float(run["time"][k]), **{s: float(run[s][k]) for s in cosim.STRESS}}
    out.update({c: max(abs(out[f"{r}_max"]), abs(out[f"{r}_min"])) for c, r in TIBIA_CASES.items()})
    return out


def walk_tibia_peaks(profile: dict) -> dict:
    """The same extremes from the monolithic walk's profiles at an instant (tibia_stress(); over the sections and the
    four cortices, which is what TibiaStress's sigma_max / sigma_min are)."""
    out = {"time": profile["time"]}
    for c, r in TIBIA_CASES.items():
        pre = CASES[c]
        out[f"{r}_max"] = float(max(profile[pre + x].max() for x in CORTICES))
        out[f"{r}_min"] = float(min(profile[pre + x].min() for x in CORTICES))
        out[c] = peak_abs(profile, c)
    return out


def cosim_tibia(study: dict, instants: dict) -> dict:
    """The co-simulated and the monolithic systems' tibia extremes at the walk's instants, at every step of the study,
    against the monolithic walk's (tibia_stress() on the 1 ms run): {"walk": {instant: peaks}, h: {instant: {"co",
    "mono": peaks, "co_vs_mono", "co_vs_walk", "mono_vs_walk": largest |difference| of the four extremes (MPa)}}}.
    At 1 ms the monolithic system's TibiaStress instances see the walk's loads (the same FMU run), so "mono_vs_walk"
    there checks that the system wires its tibias as the walk does; "co_vs_mono" is the master's coupling error."""
    out = {"walk": {name: walk_tibia_peaks(p) for name, p in instants.items()}}
    for h, v in study.items():
        if "stress_diff" not in v:
            continue
        per = {}
        for name, p in instants.items():
            co, mono, wk = run_tibia_peaks(v["co"], p["time"]), run_tibia_peaks(v["mono"], p["time"]), out["walk"][name]
            d = lambda a, b: (max(abs(a[s] - b[s]) for s in cosim.STRESS) if a and b else None)  # noqa: E731
            per[name] = {"co": co, "mono": mono, "co_vs_mono": d(co, mono), "co_vs_walk": d(co, wk),
                         "mono_vs_walk": d(mono, wk)}
        out[h] = per
    return out


def _pick(run: dict, idx) -> dict:
    return {k: v[idx] for k, v in run.items()}


def efolding_time(t: np.ndarray, d: np.ndarray, t0: float = 0.15, t1: float = 0.35) -> float:
    """Time (s) in which a difference d(t) > 0 grows by e, from a straight-line fit of ln d over [t0, t1]."""
    k = (t >= t0) & (t <= t1) & (d > 0)
    return float(1.0 / np.polyfit(t[k], np.log(d[k]), 1)[0])


def convergence_ratios(study: dict) -> dict:
    """Error ratio per halving of h (e(h/2)/e(h)) for the largest angle and force differences."""
    hs = sorted(study, reverse=True)
    r = {}
    for a, b in zip(hs, hs[1:]):
        r[(a, b)] = {"angle": study[b]["max_angle_deg"] / study[a]["max_angle_deg"],
                     "F_norm": study[b]["max_F_norm"] / study[a]["max_F_norm"]}
    return r


# everything -----------------------------------------------------------------------------------------------------
@dataclass
class WalkResult:
    controls: Controls
    rec: dict
    events: dict
    rms_deg: dict
    grf_mean_bw: float
    fibres: dict
    instants: dict
    stress_series: dict
    cosim: dict = field(default_factory=dict)
    cosim_tibia: dict = field(default_factory=dict)
    angle_formula_dev: float = 0.0
    mono_vs_simulate: float = float("nan")

    def stress_ratios(self, against: str = "nm", case: str = "with") -> dict:
        """Peak |sigma| of `case` over that of `against` at each instant (default: with muscles over NM)."""
        return {k: peak_abs(p, case) / peak_abs(p, against) for k, p in self.instants.items()}

    def summary(self) -> dict:
        """The numbers the main job prints and the README quotes."""
        s = {"rms_deg": self.rms_deg, "heel_strike_percent": self.events["heel_strike_percent"],
             "flat_foot_percent": self.events["flat_foot_percent"], "flat_foot_rule": self.events["flat_foot_rule"],
             "grf_mean_bw": self.grf_mean_bw, "stress_ratio": self.stress_ratios(),
             "stress_ratio_vs_chapter_nm": self.stress_ratios("nm_chapter"),
             "stress_ratio_chapter_reading": self.stress_ratios("nm_chapter", "chapter"),
             "peak_abs_MPa": {k: {c: peak_abs(p, c) for c in CASES} for k, p in self.instants.items()},
             "tension_MPa": {c: {k: peak_tension(p, c) for k, p in self.instants.items()} for c in CASES},
             "fibres": self.fibres}
        if self.cosim:
            s["cosim"] = {h: (v["max_angle_deg"], v["worst_angle"], v["max_F_norm"], v["worst_muscle"])
                          for h, v in self.cosim.items()}
            s["cosim_window_s"] = COSIM_WINDOW
            s["cosim_failed_at"] = {h: (v["co_failed"][0] if v["co_failed"] else None) for h, v in self.cosim.items()}
            s["mono_failed_at"] = {h: (v["mono_failed"][0] if v["mono_failed"] else None)
                                   for h, v in self.cosim.items()}
            h1 = min(self.cosim, key=lambda h: abs(h - H))
            s["efolding_s"] = efolding_time(*self.cosim[h1]["angle_growth"])
        if self.cosim_tibia:
            ct = self.cosim_tibia
            s["cosim_tibia_MPa"] = {
                "walk": {k: {c: p[c] for c in TIBIA_CASES} for k, p in ct["walk"].items()},
                **{h: {k: {"co": {c: p["co"][c] for c in TIBIA_CASES} if p["co"] else None,
                           "co_vs_mono": p["co_vs_mono"], "co_vs_walk": p["co_vs_walk"]} for k, p in v.items()}
                   for h, v in ct.items() if h != "walk"}}
            s["cosim_stress_diff_MPa"] = {h: {"window": v["stress_diff"], "full": v["stress_diff_full"]}
                                          for h, v in self.cosim.items() if "stress_diff" in v}
        return s


def analyse(controls: Controls, h: float = H, cosim_steps=COSIM_STEPS, every: float = STRESS_EVERY) -> WalkResult:
    rec = forward(controls, h)
    dev = check_angle_formulas(rec)
    ev = events(rec)
    inst, series = tibia_stress(rec, {"heel_strike": ev["heel_strike_index"], "flat_foot": ev["flat_foot_index"]},
                                every)
    res = WalkResult(controls, rec, ev, tracking_rms(rec), mean_vertical_grf_bw(rec), fibre_ranges(rec), inst,
                     series, angle_formula_dev=dev)
    if cosim_steps:
        res.cosim = cosim_study(controls, cosim_steps)
        res.cosim_tibia = cosim_tibia(res.cosim, inst)
        if h in res.cosim:  # the same FMU, inputs and grid: the two monolithic runs must agree
            mono = res.cosim[h]["mono"]
            n = len(mono["time"])
            res.mono_vs_simulate = max(float(np.max(np.abs(mono[j] - rec[j][:n]))) for j in JOINTS)
    return res
