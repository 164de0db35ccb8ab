"""The gait co-simulation (movesim.gait.cosim on the project's master, and scripts/gait_cosim.py) against the
monolithic GaitSkeleton.

Ten Musculotendon FMUs + GaitSkeleton (muscles = external) + two TibiaStress (the contact and the net-joint-moment
reading of the stance tibia's loads, movesim.gait.tibia) under the fixed-step Gauss-Seidel master,
values only (input order 0), must converge to GaitSkeleton with the same ten musculotendons inside (muscles =
internal): the only difference is the master's coupling error, first order in the communication step h.

Measured over 0.15 s at excitation 0.1 against the monolithic run at 0.5 ms (h = 2, 1, 0.5, 0.25 ms), largest
|co-sim - monolithic|:
  joint angles  1.29, 0.75, 0.40, 0.21 deg       (worst: ankle_dorsiflexion_sw)
  F_t/F0        0.044, 0.014, 0.0074, 0.0038     (worst: sw_dorsiflexors)
Every one of the 17 quantities shrinks by 0.51-0.53 from 0.5 to 0.25 ms, and Richardson extrapolation
2 x(h/2) - x(h) there leaves at most 0.40 of the h/2 error (the swing dorsiflexors; the others 0.03-0.15): the
co-simulation tends to the monolithic model, not to something else. The study's pair is 0.5 / 0.25 ms, not 1 /
0.5 ms: with Riener & Edrich's swing ankle (README, "The GaitSkeleton FMU") this run's swing foot, every muscle at
0.1, dorsiflexes into the passive moment's steep end (26 deg, knee flexed), and from 1 to 0.5 ms the dorsiflexors'
force and the contact extremes are not yet first order (Richardson left 0.74 of the error there, the contact
extremes' error fell by 0.79 and 1.02). Tolerances below: the 0.5 ms values with about 40 % margin.

The tibias' extremes (MPa) against those of the same two TibiaStress instances on the monolithic system's loads,
largest |co-sim - monolithic| over the run at h = 2, 1, 0.5, 0.25 ms:
  contact_max 1.63, 1.13, 0.90, 0.48   contact_min 0.67, 0.60, 0.61, 0.33
  net_max 1.24, 0.67, 0.35, 0.18       net_min 1.48, 0.82, 0.43, 0.22
ratios 0.51-0.54 from 0.5 to 0.25 ms: first order as the loads. (Richardson extrapolation cancels the contact
extremes' error less well, 0.20-0.21 left: each extreme is the largest over 204 section points, whose site moves,
not a smooth function.)
"""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest

from support import ROOT

from movesim.gait import cosim as gc
from movesim.gait.names import JOINTS, MUSCLES

SCRIPT = ROOT / "scripts" / "gait_cosim.py"

T_END = 0.15
H = 5e-4  # the study's step (module docstring: why not 1 ms)
U = 0.1
TOL_ANGLE_DEG = 0.57  # at h = H (measured 0.40 deg)
TOL_F_NORM = 0.0103  # at h = H (measured 0.0074)
TOL_STRESS_MPA = 1.26  # at h = H (measured 0.90, contact_max)
KEYS = JOINTS + [f"F_t_norm_{m}" for m in MUSCLES]


def err(co: dict, mono: dict, key: str, every: int = 1) -> float:
    """Largest |co-sim - monolithic| of one quantity on the monolithic run's grid (joint angles in deg)."""
    d = np.abs(co[key][::every] - mono[key]).max()
    return math.degrees(d) if key in JOINTS else float(d)


@pytest.fixture(scope="module")
def runs():
    co = gc.cosimulate(T_END, H, U, stress=True, input_order=0)
    co_half = gc.cosimulate(T_END, H / 2, U, stress=True, input_order=0)
    mono = gc.monolithic(T_END, H, U, stress=True)
    return co, co_half, mono


def test_same_grid_and_finite(runs):
    co, co_half, mono = runs
    assert len(co["time"]) == round(T_END / H) + 1 and co["time"][-1] == pytest.approx(T_END)
    assert np.array_equal(co["time"], mono["time"])
    assert np.allclose(co_half["time"][::2], co["time"], atol=1e-12)
    for run in runs:
        for k in KEYS:
            assert np.all(np.isfinite(run[k])), k


def test_starts_in_the_monolithic_state(runs):
    """Same start: the skeleton's q_start, and each muscle in static equilibrium with its path at the steady
    activation of u (the muscle FMU's a_start; the monolithic model does the same inside)."""
    co, _, mono = runs
    for k in KEYS:
        assert co[k][0] == pytest.approx(mono[k][0], abs=1e-9), k
    # the muscles pull: not the passive run with F_t = 0
    assert min(co[f"F_t_norm_{m}"][0] for m in MUSCLES) > 0.1


@pytest.mark.parametrize("key", KEYS)
def test_agrees_with_monolithic_at_h(runs, key):
    co, _, mono = runs
    tol = TOL_ANGLE_DEG if key in JOINTS else TOL_F_NORM
    assert err(co, mono, key) < tol


@pytest.mark.parametrize("key", KEYS)
def test_halving_the_step_halves_the_difference(runs, key):
    """First-order master: the error ratio for h -> h/2 is about 1/2 (measured 0.51-0.53)."""
    co, co_half, mono = runs
    e1, e2 = err(co, mono, key), err(co_half, mono, key, every=2)
    assert e1 > 0.0
    assert 0.4 < e2 / e1 < 0.7, (e1, e2)


@pytest.mark.parametrize("key", KEYS)
def test_richardson_extrapolation_approaches_the_monolithic_model(runs, key):
    """The O(h) error term cancels in 2 x(h/2) - x(h): what is left is well below the h/2 error, so the two
    set-ups differ by the coupling error only (not, say, by a muscle parameter that does not match)."""
    co, co_half, mono = runs
    x = 2.0 * co_half[key][::2] - co[key]
    extrapolated = np.abs(x - mono[key]).max()
    if key in JOINTS:
        extrapolated = math.degrees(extrapolated)
    assert extrapolated < 0.5 * err(co_half, mono, key, every=2)


@pytest.mark.parametrize("key", gc.STRESS)
def test_tibia_stresses_follow_the_monolithic_ones(runs, key):
    """Each TibiaStress extreme against the same instance on the monolithic system's loads: within TOL_STRESS_MPA at
    h = H, and the difference shrinks with h as the loads' does (first order, measured 0.51-0.54 per halving)."""
    co, co_half, mono = runs
    e1, e2 = err(co, mono, key), err(co_half, mono, key, every=2)
    assert 0.0 < e1 < TOL_STRESS_MPA
    assert 0.4 < e2 / e1 < 0.8, (e1, e2)


def test_tibia_stresses_with_muscles_and_nm(runs):
    """The two TibiaStress instances, fed every step: finite, tension and compression at every point in both cases,
    and different loads. Measured over this falling run (every excitation 0.1): with muscles (contact) 38.6 /
    -53.4 MPa (tension / compression), NM (net joint moments) 119.4 / -136.9 MPa, and at every point the NM peak
    |sigma| exceeds the with-muscles one (ratio at most 0.39): the muscles' torques as couples at the joints bend
    the whole bone, while the muscles' forces mostly compress it, as at the walk's swing heel strike (README,
    Walking). The chapter has NM underestimating the stress; these balanced loads do not show that."""
    co, _, _ = runs
    sig = {k: co[k] for k in gc.STRESS}
    for k, v in sig.items():
        assert np.all(np.isfinite(v)), k
    for r in ("contact", "net"):
        assert np.all(sig[f"{r}_max"] > 0.0) and np.all(sig[f"{r}_min"] < 0.0), r
    peak = {r: np.maximum(np.abs(sig[f"{r}_max"]), np.abs(sig[f"{r}_min"])) for r in ("contact", "net")}
    assert np.all(peak["net"] > peak["contact"])
    # the muscle forces change the stress, not a copy of the NM case
    assert np.abs(sig["contact_max"] - sig["net_max"]).max() > 5.0
    # tens of MPa, not a unit error (REFERENCE-DATA 4: walking stresses are tens of MPa at most; this run falls)
    assert max(np.abs(v).max() for v in sig.values()) < 200.0


def test_script_writes_png_and_csv(tmp_path):
    import csv
    import subprocess

    script = SCRIPT
    r = subprocess.run([sys.executable, str(script), "--out", str(tmp_path), "--t-end", "0.02"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "max joint-angle difference" in r.stdout
    assert (tmp_path / "gait_cosim.png").stat().st_size > 10_000
    with open(tmp_path / "gait_cosim.csv") as f:
        rows = list(csv.reader(f))
    assert len(rows) == 1 + 21
    assert "cosim_knee_flexion_st_deg" in rows[0] and "monolithic_F_t_norm_sw_iliopsoas" in rows[0]
    assert {f"{w}_{k}_MPa" for w in ("cosim", "monolithic") for k in gc.STRESS} <= set(rows[0])
    assert "with muscles (contact)" in r.stdout and "NM (net joint moments)" in r.stdout


def test_script_errors_are_one_line(tmp_path):
    import subprocess

    script = SCRIPT
    r = subprocess.run([sys.executable, str(script), "--out", str(tmp_path), "--t-end", "0.0105", "--step", "0.001"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode != 0
    assert len(r.stderr.strip().splitlines()) == 1 and "gait_cosim: error" in r.stderr
