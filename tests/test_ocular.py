"""The OcularPlant FMU (chapter section 3, horizontal saccadic eye plant) through FMPy.

What is checked, and against what:

* the FMU is valid (FMPy) and at rest before the pulse;
* a 10 deg saccade against REFERENCE-DATA.md section 2: duration by the 30 deg/s threshold in
  40-60 ms, peak velocity in 330-500 deg/s, final position within 0.5 deg of the target;
* the main sequence at 1, 2, 5, 10, 15, 20, 30, 40 deg (data/main_sequence_published.csv): peak velocity
  within +-15 % of Inchingolo 1985's 1000 A/(18 + 1.2 A) deg/s; duration onset to end at 10 % of the peak
  velocity within +-15 % of his 1.38 A + 35.5 ms, and the duration above 30 deg/s within +-15 % of his line or
  of the line 2.2 A + 21 ms (see `test_main_sequence` for 1 deg); the eye within 0.25 deg of the target where
  its speed falls below 30 deg/s;
* fixation tensions over -45..45 deg against Collins et al. 1975 (data/collins1975_fixation_tension.csv),
  and the chapter's 20 gt at primary with the "chapter" tension set;
* Figure 7 (pulse-width and pulse-height mismatch, Bahill 1975): overshoot with glissadic return
  for factors > 1, undershoot for factors < 1, and at equal overshoot the height error's peak
  velocity exceeds the width error's;
* an independent solution of the chapter's ten state equations with scipy's Radau (written here,
  not with the model's code), with the FMU's pulse-step and initial state;
* external innervation mode, rejection of bad input, state save/restore.

The reference model (`ChapterEyePlant`) is movesim/ocular_reference.py: scripts/bench_ocular.py and wp_ocular.py time it.
"""

from __future__ import annotations

import time

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from support import Slave, fmu_path

from movesim.ocular import (H, NAME, PARAMS, REC, START_OUTPUTS, THRESHOLD, USED, Run, collins_band,  # noqa: F401
                            inchingolo, main_sequence_duration, metrics, published_main_sequences, run_fmu)
from movesim.ocular_reference import ChapterEyePlant, reference_for


# ---------------------------------------------------------------------------------------------
# Tests
# ---------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def saccade10() -> Run:
    return run_fmu(amplitude=10.0)


def test_validate():
    assert validate_fmu(str(fmu_path(NAME))) == []


def test_no_drift_before_the_pulse(saccade10):
    r = saccade10
    assert r.used["onset"] == pytest.approx(0.1)
    pre = r.t < 0.1 - 1e-12
    assert np.max(np.abs(r.theta[pre])) < 1e-6, "the eye drifts before the pulse"
    assert np.max(np.abs(r.vel[pre])) < 1e-4
    assert np.allclose(r.y["n1_applied"][pre], r.start["a1"]) and np.allclose(r.y["n2_applied"][pre], r.start["a2"])


def test_saccade_10deg(saccade10):
    """REFERENCE-DATA.md section 2: a 10 deg saccade lasts 40-60 ms with peak velocity 330-500 deg/s."""
    m = metrics(saccade10.t, saccade10.theta, saccade10.vel)
    assert 0.040 <= m["duration"] <= 0.060, m
    assert 330 <= m["peak_velocity"] <= 500, m
    assert abs(m["final"] - 10.0) < 0.5, m
    assert m["start"] > 0.1, "the eye moved before the pulse onset"
    # the pulse-step in use: the rule's burst B = A/(A_half + A) raises the agonist from its step towards 1 and
    # inhibits the antagonist by the same fraction; reciprocal steps; the agonist slides below its step
    u = saccade10.used
    b = 10.0 / (u["burst_half_amplitude"] + 10.0)
    assert u["pulse_height_used"] == pytest.approx(u["step1_used"] + b * (1 - u["step1_used"]))
    assert u["antagonist_pulse_used"] == pytest.approx(u["step2_used"] * (1 - b))
    assert u["slide_used"] == pytest.approx(-u["slide_fraction"] * (u["pulse_height_used"] - u["step1_used"]))
    assert u["step1_used"] > saccade10.start["a1"] > u["step2_used"] >= 0
    assert 0.005 < u["pulse_width_used"] < 0.05


@pytest.mark.parametrize("amp", [1.0, 2.0, 5.0, 10.0, 15.0, 20.0, 30.0, 40.0])
def test_main_sequence(amp):
    """The main sequence from the published curves in data/main_sequence_published.csv, on the FMU's outputs: peak
    velocity within +-15 % of Inchingolo et al. 1985 (1000 A/(18 + 1.2 A)); duration from onset to end at 10 % of the
    peak velocity (`main_sequence_duration`) within +-15 % of Inchingolo's 1.38 A + 35.5 ms. The duration above the
    30 deg/s threshold within +-15 % of Inchingolo's line or of the line 2.2 A + 21 ms from 2 deg on; at 1 deg neither
    holds there and Inchingolo's cannot (with his own 52 deg/s peak, a saccade above 30 deg/s for 36.9 ms would cover
    more than 1.1 deg, asserted on the published lines); at 1 deg that duration is checked against the bound and
    against 0.7 of the line (the plant's is 25 % short of it). Landing:
    within 0.25 deg of A where the speed falls below 30 deg/s, no overshoot beyond 0.01 deg, within 0.05 deg of A 0.25 s
    after the onset (the slide and the slow mode still settling: within 0.005 deg at 0.5 s, biomech's test)."""
    ms = published_main_sequences()
    a_v, b_v = ms[("inchingolo", "peak_velocity")]
    a_d, b_d = ms[("inchingolo", "duration")]
    a_l, b_l = ms[("line", "duration")]
    vp, dur, line = a_v * amp / (b_v + 1.2 * amp), (a_d * amp + b_d) * 1e-3, (a_l * amp + b_l) * 1e-3
    r = run_fmu(amplitude=amp, t_end=0.35)
    m = metrics(r.t, r.theta, r.vel)
    at_end = float(np.interp(m["end"], r.t, r.theta))
    print(f"A = {amp}: V = {m['peak_velocity']:.0f} deg/s ({vp:.0f}), D = {m['duration'] * 1e3:.1f} ms "
          f"({dur * 1e3:.1f}, line {line * 1e3:.1f}), at the end {at_end:.3f} deg")
    assert abs(m["peak_velocity"] / vp - 1) <= 0.15, (amp, m["peak_velocity"], vp)
    d_rel = main_sequence_duration(r.t, r.theta, r.vel)
    print(f"  onset to end at 10 % of the peak: {d_rel * 1e3:.1f} ms ({(d_rel / dur - 1) * 100:+.0f} % against Inchingolo)")
    assert abs(d_rel / dur - 1) <= 0.15, (amp, d_rel, dur)
    if amp >= 2.0:
        assert abs(m["duration"] / dur - 1) <= 0.15 or abs(m["duration"] / line - 1) <= 0.15, (amp, m["duration"], dur, line)
    else:
        assert 0.7 * line < m["duration"] < amp / THRESHOLD, (amp, m["duration"])
    assert abs(at_end - amp) <= 0.25, (amp, at_end)
    assert m["max_excursion"] - amp <= 0.01, (amp, m["max_excursion"])
    assert abs(r.theta[-1] - amp) < 0.05, (amp, r.theta[-1])  # 0.25 s after the onset


def test_inchingolos_durations_are_not_30_deg_s_threshold_ones():
    """The published pair (data/main_sequence_published.csv) itself: above 30 deg/s a saccade covers at least 30 deg/s
    x its duration, so a 1 deg one lasts less than 1/30 s there, and Inchingolo's 1 deg duration is longer (why the
    main sequence's duration is measured onset to end at 10 % of the peak, `main_sequence_duration`)."""
    ms = published_main_sequences()
    a_d, b_d = ms[("inchingolo", "duration")]
    assert (a_d * 1.0 + b_d) * 1e-3 > 1.0 / THRESHOLD


@pytest.mark.parametrize("amp", [2.0, 10.0, 40.0])
def test_the_slide_stops_the_creep(amp):
    """Without the slide (slide_fraction = 0) the eye creeps onto the target on the plant's slow mode and is 0.19-0.25
    deg short where its speed falls below 30 deg/s (README); the rule's slide cuts that shortfall by at least a third
    (measured: by 40 % at 2 deg, 59 % at 10 deg, 53 % at 40 deg)."""
    def shortfall(**values):
        r = run_fmu(amplitude=amp, t_end=0.35, record=("theta", "theta_dot"), **values)
        m = metrics(r.t, r.theta, r.vel)
        return amp - float(np.interp(m["end"], r.t, r.theta))

    plain, slid = shortfall(slide_fraction=0.0), shortfall()
    print(f"A = {amp}: short by {plain:.3f} deg without the slide, {slid:.3f} deg with it")
    assert plain > 0.15 and 0.0 < slid < plain * 2.0 / 3.0, (plain, slid)


def test_fixation_tensions_follow_collins():
    """After a saccade from primary to theta the eye rests at theta on the rule's step; the tendon forces F_t1
    (lateral rectus: its field is theta > 0) and F_t2 (medial rectus: theta < 0) are the fixation tensions. At every
    station from -45 to 45 deg both lie in the band of Collins et al. 1975 (see collins_band)."""
    worst = []
    for th in np.arange(-45.0, 46.0, 5.0):
        if abs(th) < 0.5:
            r = run_fmu(amplitude=10.0, t_end=0.05, h=1e-3)  # before the pulse: the primary position
            f1, f2 = r.start["F_t1"], r.start["F_t2"]
        else:
            r = run_fmu(amplitude=float(th), t_end=0.8, h=1e-3, record=("theta", "theta_dot", "F_t1", "F_t2"))
            assert abs(r.theta[-1] - th) < 0.01, (th, r.theta[-1])
            f1, f2 = r.y["F_t1"][-1], r.y["F_t2"][-1]
        for f, own in ((f1, th), (f2, -th)):
            lo, hi = collins_band(own)
            worst.append((own, f, lo, hi))
            assert lo <= f <= hi, f"gaze {own} deg in the muscle's frame: {f:.2f} g outside Collins' band [{lo:.1f}, {hi:.1f}]"
    for own, f, lo, hi in sorted(worst):
        print(f"{own:+5.0f} deg: {f:6.2f} g  (Collins {lo:5.1f} - {hi:5.1f})")


def test_chapter_tension_set_gives_20_gt_at_primary():
    """The other fixation-tension set of the same plant: primary innervation 0.1246 gives the chapter's initial state
    F_t1 = F_t2 = 20 gt at l_m = 40 mm (the default, Collins', gives 11.3 gf), and still saccades to the target."""
    from movesim.ocular import TENSION_SETS

    r = run_fmu(amplitude=10.0, t_end=0.35, **TENSION_SETS["chapter"])
    assert r.start["F_t1"] == pytest.approx(20.0, abs=0.05) and r.start["F_t2"] == pytest.approx(20.0, abs=0.05)
    assert r.start["l_m1"] == pytest.approx(40.0, abs=0.4)
    d = run_fmu(amplitude=10.0, t_end=0.01)
    assert 8.0 <= d.start["F_t1"] <= 12.0, d.start["F_t1"]
    assert abs(r.theta[-1] - 10.0) < 0.05


def test_negative_amplitude_is_the_mirror_image(saccade10):
    """Both recti are identical: a -10 deg saccade is the +10 deg one mirrored (muscles swapped)."""
    r = run_fmu(amplitude=-10.0)
    assert np.max(np.abs(r.theta + saccade10.theta)) < 1e-6
    assert np.max(np.abs(r.y["F_t1"] - saccade10.y["F_t2"])) < 1e-5


def overshoot_of(**values) -> tuple[float, Run]:
    # 0.6 s: the glissadic return runs on the plant's slow mode (87 ms at primary with Collins' passive stiffness)
    r = run_fmu(t_end=0.6, **values)
    return r.theta.max() - values.get("amplitude", 10.0), r


@pytest.mark.parametrize("which", ["pulse_width_factor", "pulse_height_factor"])
def test_figure7_mismatch_glissades(which):
    """Figure 7: a too-long or too-high pulse overshoots and the eye drifts back (glissade) to the
    target, which the correct step holds; a too-short or too-low pulse undershoots and drifts on."""
    big = {"pulse_width_factor": 1.3, "pulse_height_factor": 1.2}[which]
    small = {"pulse_width_factor": 0.7, "pulse_height_factor": 0.8}[which]
    over, r = overshoot_of(amplitude=10.0, **{which: big})
    assert over > 0.3, f"{which} = {big} does not overshoot ({over} deg)"
    k = int(np.argmax(r.theta))
    assert r.theta[k] - r.theta[-1] > 0.25, "no glissadic return after the overshoot"
    assert np.min(r.vel[k:]) < 0, "the eye never moves back"
    assert abs(r.theta[-1] - 10.0) < 0.3, "the step does not hold the target after the glissade"
    r = run_fmu(amplitude=10.0, t_end=0.6, **{which: small})
    m = metrics(r.t, r.theta, r.vel)
    at_end = np.interp(m["end"], r.t, r.theta)  # where the saccade proper ends (30 deg/s)
    assert at_end < 10.0 - 0.3, f"{which} = {small} does not undershoot (theta = {at_end} deg at the saccade's end)"
    assert r.theta.max() < 10.0, "an undershooting pulse overshot"
    assert r.theta[-1] > at_end + 0.2, "no glissadic drift on towards the target"
    assert abs(r.theta[-1] - 10.0) < 0.5


def factor_for_overshoot(which: str, target_overshoot: float, hi: float, tol=2e-3) -> tuple[float, Run]:
    """Bisection on the mismatch factor in [1, hi] for the given overshoot [deg] of a 10 deg saccade."""
    lo = 1.0
    o_hi, r_hi = overshoot_of(amplitude=10.0, **{which: hi})
    if o_hi < target_overshoot:
        raise AssertionError(f"{which} = {hi} overshoots only {o_hi} deg")
    r = r_hi
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        o, r_mid = overshoot_of(amplitude=10.0, **{which: mid})
        if o < target_overshoot:
            lo = mid
        else:
            hi, r = mid, r_mid
    return hi, r


def test_figure7_height_errors_give_larger_peak_velocities():
    """Bahill 1975 / the chapter's Figure 7: at the same glissadic overshoot (here 0.5 deg, the
    mismatch factor found by bisection), the pulse-height error's peak velocity exceeds the
    pulse-width error's, which stays close to the matched saccade's."""
    fw, rw = factor_for_overshoot("pulse_width_factor", 0.5, 2.0)
    fh, rh = factor_for_overshoot("pulse_height_factor", 0.5, 1.25)
    matched = run_fmu(amplitude=10.0)
    vw, vh, v0 = rw.vel.max(), rh.vel.max(), matched.vel.max()
    print(f"width x{fw:.3f}: {vw:.1f} deg/s, height x{fh:.3f}: {vh:.1f} deg/s, matched {v0:.1f}")
    assert vh > vw + 10.0, (vh, vw)
    assert vh > 1.05 * v0
    assert abs(vw / v0 - 1) < 0.05, "a width error should leave the peak velocity near the matched one"


def test_against_independent_scipy_solution(saccade10):
    """The FMU (Rust, Dopri5 1e-8) against scipy Radau (rtol = atol = 1e-9) on the equations written
    above, same parameters, pulse-step and initial state: theta within 1e-4 deg, theta' within
    0.01 deg/s, tendon forces within 1e-4 gf, muscle lengths within 1e-5 mm, over 0.3 s (measured
    agreement is about 1e-8 deg: both solve the same model to their tolerances)."""
    r = saccade10
    ref = reference_for(r)
    # the FMU's start state is an equilibrium of the reference equations too
    x0 = np.array([r.start[k] for k in START_OUTPUTS])
    dx0 = ChapterEyePlant(r.used).rhs(0.0, x0, [r.start["a1"], r.start["a2"]])
    assert np.max(np.abs(dx0)) < 1e-6, dx0
    err_th = np.max(np.abs(ref[0] - r.theta))
    err_v = np.max(np.abs(ref[1] - r.vel))
    err_f = max(np.max(np.abs(ref[6] - r.y["F_t1"])), np.max(np.abs(ref[7] - r.y["F_t2"])))
    err_l = max(np.max(np.abs(ref[2] - r.y["l_m1"])), np.max(np.abs(ref[4] - r.y["l_m2"])))
    assert err_l < 1e-5, err_l
    print(f"max |theta_fmu - theta_scipy| = {err_th:.2e} deg, velocity {err_v:.2e} deg/s, force {err_f:.2e} gf")
    assert err_th < 1e-4
    assert err_v < 0.01
    assert err_f < 1e-4


def test_external_innervation_holds_primary_position():
    """neural_input = inputs with n1 = n2 = primary innervation: the eye stays at 0 (and inputs pass through)."""
    s = Slave(NAME)
    try:
        p = s.start("primary_innervation")
        s.init(neural_input="inputs", n1=p, n2=p)
        worst = 0.0
        for _ in range(3000):
            s.set(n1=p, n2=p)
            s.step(H)
            worst = max(worst, abs(s["theta"]), abs(s["theta_dot"]) * 1e-3)
        assert worst < 1e-6
        assert s.get("n1_applied", "n2_applied") == pytest.approx([p, p])
    finally:
        s.close()


def test_external_innervation_step_levels_hold_the_target(saccade10):
    """The rule's step levels for 10 deg, applied as inputs from t = 0, bring the eye to rest at 10 deg
    (the rule's steps are a static equilibrium at the target), and abduct (lateral rectus = muscle 1)."""
    u = saccade10.used
    s = Slave(NAME)
    try:
        s.init(neural_input="inputs", n1=s.start("primary_innervation"), n2=s.start("primary_innervation"))
        th = []
        for _ in range(200):
            s.set(n1=u["step1_used"], n2=u["step2_used"])
            s.step(0.01)
            th.append(s["theta"])
        assert min(th) >= -1e-9, "the lateral rectus' step turned the eye the wrong way"
        assert abs(th[-1] - 10.0) < 0.05, th[-1]
    finally:
        s.close()


def rejected(values: dict) -> tuple[int, str]:
    """Sets `values` and initializes; returns (status, error log) of the call that refused them."""
    s = Slave(NAME)
    try:
        s.fmu.setupExperiment(startTime=0.0)
        try:
            s.set(**values)
        except FMICallException as e:
            return e.status, s.log.text()
        try:
            s.fmu.enterInitializationMode()
            s.fmu.exitInitializationMode()
        except FMICallException as e:
            return e.status, s.log.text()
        raise AssertionError(f"{values} were accepted")
    finally:
        s.fmu.freeInstance()


@pytest.mark.parametrize(
    "values, word",
    [
        ({"pulse_width_factor": -0.5}, "pulse_width_factor"),
        ({"pulse_width_factor": float("nan")}, "pulse_width_factor"),
        ({"amplitude": float("nan")}, "amplitude"),
        ({"pulse_height_factor": 3.0}, "pulse_height_factor"),
        ({"amplitude": 0.3}, "amplitude"),
        ({"amplitude": -0.2}, "amplitude"),
        ({"pulse_step": "explicit", "pulse_width": -0.01}, "pulse_width"),
        ({"tau_act": 0.0}, "tau_act"),
    ],
)
def test_bad_input_is_an_error(values, word):
    """Bad parameters are fmi2Error (refused setReal or exitInitializationMode), never a discard
    or a silent run, with a message naming the parameter."""
    status, log = rejected(values)
    assert status == 3, f"status {status} (expected fmi2Error) for {values}: {log}"
    assert word in log, log


@pytest.mark.parametrize("amp", [50.0, -45.5])
def test_amplitude_outside_the_gaze_range_names_it(amp):
    """The plant holds gaze within +-45 deg (README): an amplitude beyond is fmi2Error, refused by fmi2SetReal with a
    message that names the bound."""
    status, log = rejected({"amplitude": amp})
    assert status == 3, log
    assert "amplitude" in log and "45" in log, log


def bound(name: str, which: str) -> float:
    """The min or max of a variable in the packaged modelDescription.xml."""
    s = Slave(NAME)
    try:
        return float(getattr(s.vars[name], which))
    finally:
        s.fmu.freeInstance()


def timed_init(values: dict) -> tuple[int, str, float, dict]:
    """Sets `values` and initializes: (status of the first call that failed, or 0; error log;
    seconds the set-up and initialization took; the used pulse-step on success)."""
    s = Slave(NAME)
    t0 = time.perf_counter()
    try:
        s.fmu.setupExperiment(startTime=0.0)
        try:
            s.set(**values)
            s.fmu.enterInitializationMode()
            s.fmu.exitInitializationMode()
        except FMICallException as e:
            return e.status, s.log.text(), time.perf_counter() - t0, {}
        dt = time.perf_counter() - t0
        return 0, s.log.text(), dt, dict(zip(USED, s.get(*USED)))
    finally:
        s.fmu.freeInstance()


def test_tiny_muscle_mass_is_refused_at_once():
    """Issue 13 (fuzz): M = 6.5e-6 g was accepted and fmi2ExitInitializationMode spent 146 s in the
    pulse-width search on the stiff plant. It is now below M's minimum: refused by fmi2SetReal with
    fmi2Error and a message naming M (the work budget behind it is tested in biomech and below)."""
    assert bound("M", "min") > 6.5e-6
    status, log, dt, _ = timed_init({"M": 6.5e-6})
    assert status == 3, f"status {status}: {log}"
    assert "'M'" in log and "below its minimum" in log, log
    assert dt < 3.0, f"{dt:.2f} s"


def test_stiffest_muscle_mass_in_range_initializes_quickly():
    """M at its minimum (the stiffest muscle mode the bounds allow): the 10 deg pulse-step is found,
    in bounded time, and the saccade still lands on the target."""
    m_min = bound("M", "min")
    status, log, dt, used = timed_init({"M": m_min, "amplitude": 10.0})
    assert status == 0, log
    assert dt < 5.0, f"{dt:.2f} s"
    r = run_fmu(t_end=0.5, M=m_min, amplitude=10.0)
    assert abs(r.theta[-1] - 10.0) < 0.05, r.theta[-1]
    assert np.max(r.theta) < 10.0 + 0.05


STIFF_CORNER = {"M": "min", "F0": "max", "B_pm": "max", "J_g": "min", "B_g": "max", "tau_act": "min", "tau_deact": "min"}


@pytest.mark.parametrize("amplitude", [10.0, -1.0])
def test_stiff_corner_of_the_bounds_ends_initialization_in_bounded_time(amplitude):
    """Every plant parameter at its stiff bound at once (globe time constant 1000 times, muscle mode
    10 times shorter than the default's): fmi2ExitInitializationMode returns within a few seconds,
    either with a pulse-step or with fmi2Error whose message says which budget ran out and which
    parameter is the likely cause (without the budget the search took 0.6-1.3 s here and more than
    a minute for M = 6.5e-6 g)."""
    values = {k: bound(k, w) for k, w in STIFF_CORNER.items()}
    status, log, dt, used = timed_init({**values, "amplitude": amplitude})
    assert dt < 5.0, f"{dt:.2f} s: {log}"
    assert status in (0, 3), f"status {status}: {log}"
    if status == 3:
        assert "work budget exceeded" in log or "no pulse width" in log, log
        if "work budget exceeded" in log:
            assert "integrator steps" in log and "likely cause" in log, log
            assert any(f"{k} = " in log for k in STIFF_CORNER), log
    else:
        assert 0.0 < used["pulse_width_used"] <= 0.5, used


def test_state_save_restore_is_bit_exact():
    s = Slave(NAME)
    try:
        s.init(amplitude=10.0)
        for _ in range(1150):  # into the pulse (onset 0.1 s)
            s.step(H)
        state = s.fmu.getFMUstate()
        t_saved = s.t
        vrs = [s.vr(k) for k in START_OUTPUTS]

        def rest():
            out = []
            for _ in range(1000):
                s.step(H)
                out.append(s.fmu.getReal(vrs))
            return np.array(out)

        first = rest()
        s.fmu.setFMUstate(state)
        s.t = t_saved
        second = rest()
        assert np.array_equal(first, second)
        # and through serialization
        blob = s.fmu.serializeFMUstate(state)
        s.fmu.freeFMUstate(state)
        state2 = s.fmu.deSerializeFMUstate(blob)
        s.fmu.setFMUstate(state2)
        s.t = t_saved
        assert np.array_equal(rest(), first)
        s.fmu.freeFMUstate(state2)
    finally:
        s.close()
