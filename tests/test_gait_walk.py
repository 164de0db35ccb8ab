"""The walk under the committed controls data/gait_controls.json (movesim.gait.walk, scripts/gait_walk.py).

What the chapter's half cycle (14 % to 62 % of the right leg's cycle) must do, each a check that can fail:

* tracking: RMS of simulated minus reference hip, knee and ankle flexion of both legs <= 5 deg each;
* the swing (left) heel strikes at 50 +- 4 % of the cycle (the reference trial: 50.9 %);
* mean total vertical ground reaction over the half cycle within 10 % of body weight (76 kg): the body neither
  sinks nor is thrown up on average;
* no FMU step fails in the walk (the monolithic run every figure comes from), nor in the monolithic and the
  co-simulated run at 1 ms: each reaches the end of the half cycle (the runs at 2 and 0.5 ms are other walks,
  which may fall over once they have left this one: test_no_fmu_step_fails);
* every fibre stays within 0.5-1.5 l0 (where the SIMM active force-length curve has force);
* at heel strike and at flat foot the largest |sigma_zeta| on the tibia with the muscle forces (the contact
  reading of the joint loads) exceeds the NM one (the net joint moments): the chapter's claim, not reproduced with
  these balanced loads (strict xfails, KNOWN_SHORT);
* the contact and net-joint-moment readings of the tibia's loads leave on it only the shank's weight and inertia,
  the chapter's reading the muscles' torques too;
* stress magnitudes: printed against the in-vivo range of REFERENCE-DATA section 4 (about 5-15 MPa in walking,
  tens of MPa at most) and asserted below 100 MPa anywhere over the half cycle: cortical bone's tensile
  strength is about 130 MPa (Reilly & Burstein 1975, longitudinal), so a walking stress above 100 MPa means a
  unit or load error, not bone;
* the co-simulation (the SSP gait system: ten Musculotendon FMUs + GaitSkeleton external + two TibiaStress,
  the contact and the net reading, Gauss-Seidel, input order 1) agrees with the monolithic GaitSkeleton at the same
  step within the tolerances below and converges at second order; its tibias are the walk's with-muscles and NM
  cases (the monolithic system's are the walk's to the bit), and at the two instants its peaks are the walk's within
  the tolerances below.

Convergence study behind the co-simulation tolerances (these controls; largest |co-sim - monolithic| against the
monolithic FMU run at the same step, over the first walk.COSIM_WINDOW = 0.25 s; scripts/gait_walk.py prints it):
  h = 2 ms    0.0220 deg (stance knee), F_t/F0 2.6e-4 (stance soleus)
  h = 1 ms    0.0037 deg,               F_t/F0 4.5e-5
  h = 0.5 ms  0.0007 deg,               F_t/F0 9.1e-6
  per halving x0.17-0.19 (angles), x0.17-0.20 (forces): second order.
Tolerances: the 1 ms values with a 40 % margin; the ratio per halving in 0.1-0.4.
Over the whole half cycle the differences are larger, 0.27, 0.64 and 0.067 deg (F_t/F0 0.017, 0.0048, 0.0008)
at 2, 1, 0.5 ms, and not ordered in h: the optimised walk is open-loop unstable (a difference grows by e every
~54 ms from 0.15 s), so after 0.25 s what is compared is an amplified round-off of two correct integrations. The
monolithic walk is as sensitive to the sampling of its own excitations: at 0.5 ms it is 32 deg from the 1 ms run
at 0.5 s (walk.py, COSIM_WINDOW), and both runs at 0.5 ms stop at 0.5915 s, 1.3 ms before the end (the stance
ankle at -49 deg, the soleus path below its tendon and shortest fibre). With values only (input order 0) the co-simulation was 2.14, 1.20, 0.63 deg
from the monolithic model in the window, and every run stopped at 0.566-0.574 s (the stance soleus path too
short for its tendon).

The tibias (the same study; TibiaStress extremes contact_max / contact_min, with muscles, and net_max / net_min, NM,
largest |co-sim - monolithic| of the four, MPa; the monolithic system's TibiaStress instances see the walk's loads):
  h          window 0-0.25 s   whole half cycle   heel strike (0.459 s)   flat foot (0.572 s)
  2 ms       0.033             3.2                0.26                    0.054
  1 ms       0.0056            0.37               0.084                   0.29
  0.5 ms     0.0011            0.40               0.052                   0.0056
  in the window x0.17-0.23 per halving; at the instants, past the window, not ordered in h, like the angles. (2 and
  0.5 ms co-simulate other walks: at flat foot the 0.5 ms monolithic walk's peaks are 27 MPa, the 1 ms walk's 13.)
At 1 ms, against the walk's peaks (16.96 / 65.18 MPa with muscles / NM at heel strike, 13.25 / 13.47 at flat
foot), the co-simulation's are 16.98 / 65.21 and 12.97 / 13.19 MPa. Tolerances: at 1 ms, each instant's measured
difference with a 40 % margin; at every step, the largest measured at an instant (0.29 MPa) with 40 %; in the
window, the 1 ms value with 40 % and each ratio per halving in 0.1-0.65.
"""

from __future__ import annotations

import csv
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from movesim.gait import figures, walk
from movesim.gait.controls import Controls
from movesim.gait.names import JOINTS, L_M_NORM, MUSCLES

ROOT = Path(__file__).resolve().parents[1]

# GAIT_CONTROLS may point at another controls file (development); by default the committed one, and a missing
# file is an error, not a skip.
CONTROLS = Path(os.environ.get("GAIT_CONTROLS", ROOT / "data" / "gait_controls.json"))
RMS_MAX_DEG = 5.0
HEEL_STRIKE_PERCENT, HEEL_STRIKE_TOL = 50.0, 4.0
GRF_TOL = 0.10
FIBRE_RANGE = (0.5, 1.5)
STRESS_CEILING_MPA = 100.0
IN_VIVO_MPA = (5.0, 15.0)
# What the shank's own weight and inertia can leave on the tibia (the balanced readings' bound): 3.53 kg under g and
# accelerations up to about 1.5 g give well under 100 N; that force at the shank's centre of mass, 0.19 m below the
# knee, and I alpha (0.063 kg m^2 at up to ~50 rad/s^2) well under 25 N m about the knee.
SHANK_INERTIAL_N, SHANK_INERTIAL_NM = 100.0, 25.0
COSIM_FULL_DEG = 1.5  # the whole half cycle, every step (measured 0.27, 0.64, 0.067 deg at 2, 1, 0.5 ms)
# measured on data/gait_controls.json (2026-12-15), input order 1, worst angle the stance knee, worst force the
# stance soleus
MEASURED_COSIM = {2e-3: (0.0220, 2.6e-4), 1e-3: (0.00365, 4.45e-5), 5e-4: (0.00071, 9.1e-6)}
TOL_COSIM_ANGLE_DEG = 1.4 * MEASURED_COSIM[1e-3][0]
TOL_COSIM_F_NORM = 1.4 * MEASURED_COSIM[1e-3][1]
# the tibias' four extremes (MPa), measured on data/gait_controls.json (2026-12-15), input order 1: the largest
# |co-sim - monolithic| at each instant at 1 ms, at an instant at any step (1 ms, flat foot), in the window at 1 ms
MEASURED_COSIM_TIBIA = {"heel_strike": 0.0839, "flat_foot": 0.287}
MEASURED_COSIM_TIBIA_ANY_STEP = 0.287
MEASURED_COSIM_TIBIA_WINDOW = 0.0056
# A run of the study at a step other than the walk's samples the excitations differently: it is another walk of this
# open-loop unstable motion (module docstring), which may fall over before the end. Such a stop counts as that walk's,
# not as a failure of the FMUs or the master, only once the run is this far (deg, any joint angle) from the 1 ms walk.
OTHER_WALK_DEG = 5.0


@pytest.fixture(scope="module")
def res():
    controls = Controls.load(CONTROLS)
    return walk.analyse(controls)


def test_controls_cover_the_half_cycle():
    c = Controls.load(CONTROLS)
    assert c.duration == pytest.approx((0.62 - 0.14) * walk.CYCLE, abs=1e-3)


# Aims the committed controls do not meet yet, with the measured value: a strict xfail, so the test still runs
# and the suite fails (XPASS) the day the aim is met and the entry is stale. README "Walking" says why.
KNOWN_SHORT = {
    "stress_heel_strike": "with balanced loads the muscles lower the peak at the swing heel strike (17 against 65 MPa): "
                          "the plantarflexors' torque, a couple at the ankle in the NM case, bends the whole bone, "
                          "while their forces mostly compress it (README, Walking)",
    "stress_flat_foot": "with balanced loads the muscles leave the peak at flat foot where NM has it (13.3 against "
                        "13.5 MPa): the chapter's order of magnitude is not there (README, Walking)",
}


@pytest.mark.parametrize("angle", [pytest.param(j, marks=pytest.mark.xfail(strict=True, reason=KNOWN_SHORT[j]))
                                   if j in KNOWN_SHORT else j for j, _, _ in walk.ANGLES6])
def test_tracking_rms(res, angle):
    print("\ntracking RMS (deg): " + ", ".join(f"{j} {v:.2f}" for j, v in res.rms_deg.items()))
    assert set(res.rms_deg) == {j for j, _, _ in walk.ANGLES6}
    assert res.rms_deg[angle] <= RMS_MAX_DEG, f"{angle}: RMS {res.rms_deg[angle]:.2f} deg above {RMS_MAX_DEG} deg"


def test_reference_is_the_fmu_reference(res):
    """The tracked reference comes from the FMU's q_ref through the same joint-angle formulas that reproduce the
    FMU's own joint outputs from q; it starts at the simulated start state (q_start = reference at 14 %)."""
    assert res.angle_formula_dev <= 1e-9
    ref = walk.reference_angles(res.rec)
    for j in JOINTS:
        assert abs(ref[j][0] - res.rec[j][0]) < math.radians(0.5), j
    assert res.rec["cycle_percent"][0] == pytest.approx(14.0, abs=1e-6)
    assert res.rec["cycle_percent"][-1] == pytest.approx(62.0, abs=1e-6)


def test_swing_heel_strikes_then_the_foot_gets_flat(res):
    ev = res.events
    print(f"\nswing heel strike at {ev['heel_strike_percent']:.1f} % (t = {ev['heel_strike_time']:.3f} s); flat foot at "
          f"{ev['flat_foot_percent']:.1f} % ({ev['flat_foot_rule']})")
    assert ev["flat_foot_time"] >= ev["heel_strike_time"]
    # before heel strike the swing heel is off the ground, at it below
    z = res.rec["z_heel_sw"]
    assert z[ev["heel_strike_index"]] < 0.0 and z[ev["heel_strike_index"] - 1] >= 0.0


def test_swing_heel_strike_at_half_cycle(res):
    ev = res.events
    print(f"\nswing heel strike at {ev['heel_strike_percent']:.1f} %, aim {HEEL_STRIKE_PERCENT:g} +- {HEEL_STRIKE_TOL:g} %")
    assert abs(ev["heel_strike_percent"] - HEEL_STRIKE_PERCENT) <= HEEL_STRIKE_TOL


def test_mean_vertical_ground_reaction_is_body_weight(res):
    print(f"\nmean total vertical GRF {res.grf_mean_bw:.3f} BW")
    assert abs(res.grf_mean_bw - 1.0) <= GRF_TOL


def test_no_fmu_step_fails(res):
    """The walk (the monolithic run at 1 ms that every figure comes from) reaches the end of the half cycle with
    no failed step (a failed step raises SimulationFailed), and so do the monolithic and the co-simulated runs at
    1 ms of the co-simulation study; those at 2 and 0.5 ms reach the end too, or stop only where they have become
    another walk (OTHER_WALK_DEG from the 1 ms one; measured: at 0.5 ms both stop at 0.5915 s, 1.3 ms before the end,
    32 deg from the 1 ms walk at 0.5 s, the stance ankle at -49 deg putting the soleus path below its tendon and
    shortest fibre)."""
    T = res.controls.duration
    assert res.rec["time"][-1] == pytest.approx(T, abs=1e-12)
    assert len(res.rec["time"]) == int(np.ceil(T / walk.H - 1e-9)) + 1
    assert np.all(np.isfinite(np.column_stack([res.rec[k] for k in res.rec])))
    assert set(res.cosim) == set(walk.COSIM_STEPS)
    for h, v in res.cosim.items():
        # how far this step's monolithic walk is from the 1 ms one (the co-simulation at this step follows it: below)
        growth = v["mono_vs_1ms"][1]
        for run in ("co", "mono"):
            failed = v[f"{run}_failed"]
            if failed is None or h == walk.H:
                assert failed is None, (h, run, failed)
                assert v[run]["time"][-1] == pytest.approx(T, abs=1e-12), (h, run)
            else:
                print(f"\nh = {h * 1e3:g} ms, {run}: stopped at {failed[0]:.4f} s, {growth[-1]:.1f} deg from the 1 ms walk")
                assert growth[-1] > OTHER_WALK_DEG, (h, run, failed)
                assert failed[0] > walk.COSIM_WINDOW
                # the co-simulation of that other walk stops where that walk does, not on its own (a master's fault)
                assert v["mono_failed"] is not None and abs(failed[0] - v["mono_failed"][0]) <= 2 * h, (h, run, failed)
            assert np.all(np.isfinite(np.column_stack([v[run][k] for k in v[run]]))), (h, run)


def test_cosim_over_the_whole_half_cycle(res):
    """Past the window (module docstring) the two runs part by an amplified round-off, but stay within
    COSIM_FULL_DEG of each other to the end of the half cycle."""
    for h, v in sorted(res.cosim.items(), reverse=True):
        full = max(v["diff_full"][j] for j in JOINTS)
        print(f"\nh = {h * 1e3:g} ms: co-simulation reached {v['co']['time'][-1]:.4f} s, largest joint-angle "
              f"difference over the half cycle {full:.3f} deg", end="")
        assert full < COSIM_FULL_DEG, h


def test_fibres_stay_within_half_and_one_and_a_half_l0(res):
    print("\nl_m/l0: " + ", ".join(f"{m} {lo:.2f}..{hi:.2f}" for m, (lo, hi) in res.fibres.items()))
    lo, hi = FIBRE_RANGE
    bad = {m: r for m, r in res.fibres.items() if not (lo <= r[0] and r[1] <= hi)}
    assert not bad, f"fibres outside {FIBRE_RANGE} l0: {bad}"
    assert len(res.fibres) == 10 and all(f"l_m_norm_{m}" in L_M_NORM for m in MUSCLES)


@pytest.mark.parametrize("instant", [pytest.param(i, marks=pytest.mark.xfail(strict=True, reason=KNOWN_SHORT[f"stress_{i}"]))
                                     for i in ("heel_strike", "flat_foot")])
def test_muscles_raise_the_peak_stress(res, instant):
    """With muscles (the contact reading) against NM, the net joint moments: the one NM load case that balances the
    bone as the with-muscles case does (the chapter's own NM, the reaction forces alone, is printed: it leaves the
    muscles' torques unbalanced and its peak depends on where they are put, test_the_chapters_nm_depends_on_its_rule)."""
    p = res.instants[instant]
    pk = {c: walk.peak_abs(p, c) for c in walk.CASES}
    print(f"\n{instant}: peak |sigma| {pk['with']:.1f} MPa with muscles, {pk['nm']:.1f} MPa NM (net joint moments), "
          f"ratio {pk['with'] / pk['nm']:.2f} (the chapter: NM underestimates by about an order of magnitude); the "
          f"chapter's NM {pk['nm_chapter']:.1f} MPa (with muscles over it {pk['with'] / pk['nm_chapter']:.2f}), its "
          f"reactions {pk['chapter']:.1f} MPa (over its NM {pk['chapter'] / pk['nm_chapter']:.2f})")
    assert pk["with"] > pk["nm"]


@pytest.mark.parametrize("instant", ["heel_strike", "flat_foot"])
def test_with_muscles_and_nm_differ_along_the_bone(res, instant):
    """The two load cases of test_muscles_raise_the_peak_stress are different loads: their stresses differ along the
    bone, not just at one section (kept apart from that strict xfail, so that it cannot be what fails there)."""
    p = res.instants[instant]
    assert max(np.abs(p[f"contact_{c}"] - p[f"net_{c}"]).max() for c in walk.CORTICES) > 1.0


def test_the_chapters_nm_depends_on_its_rule(res):
    """The chapter's NM (joint reaction forces and passive moments alone) leaves the muscles' torques on the shank
    unbalanced; TibiaStress must put them somewhere (residual = uniform, distribute or ankle), and the peak |sigma|
    at the two instants then changes several-fold: no one NM peak follows from these loads."""
    from movesim.slave import Slave

    links = walk.reading_links("chapter")
    peaks = {}
    for instant, p in res.instants.items():
        for rule in ("uniform", "distribute", "ankle"):
            s = Slave("TibiaStress", f"nm-{rule}")
            try:
                s.fmu.setupExperiment(startTime=0.0)
                s.set(reactions="chapter", residual=rule)
                s.fmu.setReal([s.vr(a) for a, _ in links], [float(res.rec[b][p["index"]]) for _, b in links])
                s.fmu.enterInitializationMode()
                s.fmu.exitInitializationMode()
                peaks[instant, rule] = max(abs(v) for v in s.get("sigma_nm_max", "sigma_nm_min"))
            finally:
                s.close()
        spread = [peaks[instant, r] for r in ("uniform", "distribute", "ankle")]
        print(f"\n{instant}: the chapter's NM peak |sigma| {spread[0]:.1f} / {spread[1]:.1f} / {spread[2]:.1f} MPa with "
              f"residual = uniform / distribute / ankle; with muscles {walk.peak_abs(p):.1f} MPa", end="")
        assert peaks[instant, "uniform"] == pytest.approx(walk.peak_abs(p, "nm_chapter"), rel=1e-12)
        assert max(spread) > 3 * min(spread)


def _net_loads_on_tibia(rec: dict, force: str, moment: str, muscles: bool) -> tuple[np.ndarray, np.ndarray]:
    """|net force| (N) and |net moment about the knee centre| (N m) of a reading's recorded loads on the stance tibia,
    summed here from the GaitSkeleton's outputs (independently of the Rust that built them and of TibiaStress)."""
    comp = ("zeta", "eta", "xi")
    vec = lambda name: np.stack([rec[f"{name}_{c}"] for c in comp], axis=1)  # noqa: E731
    from fmpy import read_model_description

    from movesim.slave import fmu_path

    length = next(v for v in read_model_description(str(fmu_path("TibiaStress"))).modelVariables if v.name == "length")
    ankle = np.array([float(length.start), 0.0, 0.0])  # the ankle centre on the zeta axis (the tibia frame)
    a = vec(f"{force}F_ankle")
    f = vec(f"{force}F_knee") + a
    m = vec(f"{moment}M_knee") + vec(f"{moment}M_ankle") + np.cross(ankle, a)
    if muscles:
        for k in range(1, 5):
            fk, rk = vec(f"tibia_muscle[{k}].F"), vec(f"tibia_muscle[{k}].r")
            f, m = f + fk, m + np.cross(rk, fk)
    return np.linalg.norm(f, axis=1), np.linalg.norm(m, axis=1)


def test_contact_and_net_loads_balance_the_tibia(res):
    """The two balanced readings leave on the bone only its own weight and inertia, over the whole walk; the chapter's
    reading (reaction forces and passive moments) lacks the muscles' torques on the shank."""
    out = {}
    for name, force, moment, muscles in (("contact", "tibia_contact_", "tibia_contact_", True),
                                         ("net", "tibia_", "tibia_net_", False), ("chapter", "tibia_", "tibia_", False)):
        out[name] = _net_loads_on_tibia(res.rec, force, moment, muscles)
        print(f"\n{name}: net force on the tibia up to {out[name][0].max():.1f} N, net moment about the knee up to "
              f"{out[name][1].max():.1f} N m (median {np.median(out[name][1]):.1f})", end="")
    for name in ("contact", "net"):
        f, m = out[name]
        assert f.max() < SHANK_INERTIAL_N and m.max() < SHANK_INERTIAL_NM, name
    assert np.median(out["chapter"][1]) > 2 * SHANK_INERTIAL_NM


def test_tension_is_greater_at_flat_foot(res):
    """The chapter: "generally greater tension at flat foot" (than at heel strike), with muscles (the contact reading).
    Measured 12.5 against 6.6 MPa (with the chapter's swing ankle it was 12.3 against 19.2: not held then)."""
    tm = {k: walk.peak_tension(p) for k, p in res.instants.items()}
    print(f"\npeak tension with muscles: flat foot {tm['flat_foot']:.1f}, heel strike {tm['heel_strike']:.1f} MPa")
    assert tm["flat_foot"] > tm["heel_strike"] > 0.0


def test_stress_magnitudes_are_bone_like(res):
    s = res.stress_series
    peak = max(float(np.abs(s[k]).max()) for k in (*walk.STRESS_PEAKS, "contact_max", "contact_min", "net_max", "net_min"))
    inst = {k: walk.peak_abs(p) for k, p in res.instants.items()}
    tm = {k: walk.peak_tension(p) for k, p in res.instants.items()}
    print(f"\npeak |sigma| over the half cycle {peak:.1f} MPa; heel strike {inst['heel_strike']:.1f}, flat foot "
          f"{inst['flat_foot']:.1f} MPa; tension at flat foot {tm['flat_foot']:.1f} vs heel strike "
          f"{tm['heel_strike']:.1f} MPa; in vivo (REFERENCE-DATA 4): {IN_VIVO_MPA[0]:g}-{IN_VIVO_MPA[1]:g} MPa "
          f"typical, tens of MPa at most")
    assert np.all(np.isfinite([s[k] for k in walk.STRESS_PEAKS]))
    for pre in ("sigma_", "sigma_nm_", "contact_", "net_"):
        assert np.all(s[pre + "max"] >= s[pre + "min"]), pre
    assert peak < STRESS_CEILING_MPA
    # loaded bone: well above zero somewhere (a load that never reached the FMU would leave about 0)
    assert max(inst.values()) > 1.0
    # the series holds both instants
    for p in res.instants.values():
        k = int(np.argmin(np.abs(s["time"] - p["time"])))
        assert s["time"][k] == pytest.approx(p["time"], abs=1e-12)
        assert s["sigma_max"][k] == pytest.approx(max(p[f"sigma_{c}"].max() for c in walk.CORTICES), abs=1e-9)
        assert s["contact_min"][k] == pytest.approx(min(p[f"contact_{c}"].min() for c in walk.CORTICES), abs=1e-9)


def test_cosim_agrees_with_monolithic(res):
    study = res.cosim
    for h in sorted(study, reverse=True):
        v = study[h]
        print(f"\nh = {h * 1e3:g} ms: {v['max_angle_deg']:.3f} deg ({v['worst_angle']}), F_t/F0 {v['max_F_norm']:.4f} "
              f"({v['worst_muscle']})", end="")
    v = study[1e-3]
    assert v["max_angle_deg"] < TOL_COSIM_ANGLE_DEG
    assert v["max_F_norm"] < TOL_COSIM_F_NORM
    # the two monolithic runs (movesim.gait.cosim.monolithic on the master, movesim.gait.simulate) are the same run
    assert res.mono_vs_simulate <= 1e-12


def test_cosim_tibias_are_the_walks_cases(res):
    """The SSP system wires its TibiaStress instances by the walk's rule (movesim.gait.tibia): at 1 ms the monolithic
    system (the same FMU run as the walk) gives at both instants exactly the walk's extremes with muscles (contact)
    and NM (net joint moments), which the walk computed from its recorded loads with instances of its own."""
    ct = res.cosim_tibia
    for name in res.instants:
        p, w = ct[1e-3][name], ct["walk"][name]
        assert p["mono"]["time"] == pytest.approx(w["time"], abs=1e-12), name
        print(f"\n{name}: the monolithic system's tibias {p['mono']['with']:.2f} / {p['mono']['nm']:.2f} MPa, the walk's "
              f"{w['with']:.2f} / {w['nm']:.2f} MPa (with muscles / NM)", end="")
        assert p["mono_vs_walk"] <= 1e-9, name
        assert w["with"] == pytest.approx(walk.peak_abs(res.instants[name], "with"), rel=1e-15)
        assert w["nm"] == pytest.approx(walk.peak_abs(res.instants[name], "nm"), rel=1e-15)


@pytest.mark.parametrize("instant", ["heel_strike", "flat_foot"])
def test_cosim_tibia_peaks_at_the_instants(res, instant):
    """The co-simulation's tibia extremes at each instant against the monolithic walk's (module docstring): at 1 ms
    within MEASURED_COSIM_TIBIA with 40 % (so the peaks with muscles and NM, and their ratio, are the walk's to
    that); at every step of the study within
    the largest measured difference with 40 % of the monolithic system at that step."""
    ct = res.cosim_tibia
    w = ct["walk"][instant]
    for h in sorted(walk.COSIM_STEPS, reverse=True):
        p = ct[h][instant]
        print(f"\n{instant}, h = {h * 1e3:g} ms: co-sim {p['co']['with']:.2f} / {p['co']['nm']:.2f} MPa (with muscles / "
              f"NM), {p['co_vs_mono']:.3g} MPa from the monolithic system at that step", end="")
        assert p["co_vs_mono"] < 1.4 * MEASURED_COSIM_TIBIA_ANY_STEP, h
    p = ct[1e-3][instant]
    print(f"\n{instant}, 1 ms: co-sim vs the walk {p['co_vs_walk']:.3g} MPa (walk {w['with']:.2f} / {w['nm']:.2f} MPa)")
    assert p["co"]["time"] == pytest.approx(w["time"], abs=1e-12)
    print(f"{instant}: with muscles over NM {p['co']['with'] / p['co']['nm']:.3f} co-simulated, "
          f"{w['with'] / w['nm']:.3f} in the walk", end="")
    assert 0.0 < p["co_vs_walk"] < 1.4 * MEASURED_COSIM_TIBIA[instant]  # a co-simulation, not the walk's own run


def test_cosim_tibias_converge_in_the_window(res):
    """Over the window the tibias' difference is the coupling error: within 40 % of the 1 ms value measured, and
    smaller at every halving of h (x0.16-0.53 measured)."""
    hs = sorted(walk.COSIM_STEPS, reverse=True)
    e = {h: max(res.cosim[h]["stress_diff"].values()) for h in hs}
    print("\ntibias in the window: " + ", ".join(f"h = {h * 1e3:g} ms {e[h]:.2g} MPa" for h in hs), end="")
    assert e[1e-3] < 1.4 * MEASURED_COSIM_TIBIA_WINDOW
    for a, b in zip(hs, hs[1:]):
        for k in res.cosim[a]["stress_diff"]:
            r = res.cosim[b]["stress_diff"][k] / res.cosim[a]["stress_diff"][k]
            assert 0.1 < r < 0.65, (a, b, k, r)


def test_cosim_converges_at_second_order(res):
    for (a, b), r in walk.convergence_ratios(res.cosim).items():
        assert 0.1 < r["angle"] < 0.4, (a, b, r)
        assert 0.1 < r["F_norm"] < 0.4, (a, b, r)


# the EMG table and its use ----------------------------------------------------------------------------------
def test_emg_table():
    rows = figures.load_emg()
    groups = {r["muscle_group"] for r in rows}
    assert groups == set(figures.EMG_GROUP.values())
    for r in rows:
        assert 0.0 <= r["on"] < r["off"] <= 100.0, r
        assert r["timing"] in ("primary", "alternate")
    with open(figures.EMG_FILE, newline="") as f:
        assert next(csv.reader(f)) == ["muscle_group", "perry_abbr", "muscle", "burst", "on_percent_gc",
                                       "off_percent_gc", "timing"]


def test_swing_emg_is_shifted_half_a_cycle():
    """Perry's iliacus fires at 60-72 % of its own leg's cycle: the stance (right) iliopsoas there, the swing
    (left) one at 10-22 % of the right leg's cycle; tibialis anterior's 54-100 % + 0-9 % becomes 4-59 %."""
    emg = figures.load_emg()
    assert figures.emg_bursts(emg, "st_iliopsoas") == {"IL": [(60.0, 72.0)]}
    assert figures.emg_bursts(emg, "sw_iliopsoas") == {"IL": [(10.0, 22.0)]}
    pct = np.array([3.0, 5.0, 30.0, 58.0, 60.0])
    assert figures.emg_on(emg, "sw_dorsiflexors", pct).tolist() == [False, True, True, True, True]  # EDL to 61
    ta = figures.emg_bursts(emg, "sw_dorsiflexors")["TA"]
    assert sorted(ta) == [(4.0, 50.0), (50.0, 59.0)]


# the script -----------------------------------------------------------------------------------------------------
def test_script_writes_figures_and_csvs(tmp_path):
    script = ROOT / "scripts" / "gait_walk.py"
    r = subprocess.run([sys.executable, str(script), "--controls", str(CONTROLS), "--out", str(tmp_path), "--no-cosim"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert "tracking RMS" in r.stdout and "swing heel strike" in r.stdout
    for stem in ("gait_fig10_excitations", "gait_fig12_joint_angles", "gait_fig13_tendon_forces",
                 "gait_fig15_tibia_stress_heel_strike", "gait_fig16_tibia_stress_flat_foot", "gait_tibia_peak_stress"):
        assert (tmp_path / f"{stem}.png").stat().st_size > 10_000, stem
        with open(tmp_path / f"{stem}.csv") as f:
            rows = list(csv.reader(f))
        assert len(rows) > 2 and all(len(x) == len(rows[0]) for x in rows), stem
    with open(tmp_path / "gait_fig15_tibia_stress_heel_strike.csv") as f:
        rows = list(csv.reader(f))
    assert rows[0][:2] == ["zeta_m", "with_medial_MPa"] and len(rows) == 1 + 51


def test_script_errors_are_one_line(tmp_path):
    script = ROOT / "scripts" / "gait_walk.py"
    r = subprocess.run([sys.executable, str(script), "--controls", str(tmp_path / "none.json"), "--out", str(tmp_path)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode != 0
    assert len(r.stderr.strip().splitlines()) == 1 and "gait_walk: error" in r.stderr


def test_the_chapters_swing_ankle_gives_its_walk_back():
    """swing_ankle_passive = chapter is the model of before the swing ankle's moment changed: the controls optimised
    for it (data/gait_controls_chapter.json) give the cost the optimiser recorded for them, and their heel strike
    comes as early as the README says (the shortfall that led to Riener & Edrich's moment)."""
    from movesim.gait.cost import COST_OUTPUTS, CostWeights, cost_terms
    from movesim.gait.simulate import GaitSimulator, ModelMismatch

    c = Controls.load(ROOT / "data" / "gait_controls_chapter.json")
    assert c.model["parameters"] == {"swing_ankle_passive": "chapter"}
    names = list(dict.fromkeys([*COST_OUTPUTS, "cycle_percent", "q[4]", "q[8]"]))
    with GaitSimulator(names, step=c.provenance["step"]) as sim:  # the controls' own parameters apply
        rec = sim.run(c)
    with GaitSimulator(names, parameters={"swing_ankle_passive": "riener_edrich"}) as other:
        with pytest.raises(ModelMismatch, match="swing_ankle_passive"):
            other.run(c)
    with pytest.raises(ValueError, match="swing_ankle_passive"):  # the SSP system runs the defaults
        walk.cosim_study(c, steps=(1e-3,), duration=0.01)
    j = cost_terms(rec, CostWeights(**c.cost["weights"]))["total"]
    assert j == pytest.approx(c.cost["J"], rel=1e-12, abs=0.0)
    ev = walk.events(rec)
    print(f"\nthe chapter's swing ankle, its own controls: J {j:.4f}, heel strike at {ev['heel_strike_percent']:.1f} %")
    assert 44.0 < ev["heel_strike_percent"] < 45.5
