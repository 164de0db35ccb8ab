"""The pure helpers of the work-precision benchmarks scripts/wp_ocular.py and scripts/wp_tibia.py (movesim.ocular_reference.zoh_rows,
movesim.tibia_closed_form; no FMU, no timing)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from movesim.ocular_reference import zoh_rows
from movesim.tibia_closed_form import F1, F2, LENGTH, TUBE, cantilever_loads, cantilever_sigma, interp_error

# onset, width, initial, pulse (agonist, antagonist), step, slide, slide_tau
PS = (0.1, 0.03, [0.06, 0.06], [1.0, 0.0], [0.2, 0.01], [-0.05, 0.0], 0.02)


def test_zoh_samples_the_pulse_step_right_continuously():
    rows = zoh_rows(PS, [0.0, 0.0999, 0.1, 0.1299, 0.13, 0.15])
    assert rows[0] == rows[1] == [0.06, 0.06]
    assert rows[2] == rows[3] == [1.0, 0.0]  # from the onset on: the pulse
    assert rows[4] == pytest.approx([0.2 - 0.05, 0.01])  # the pulse's end: the step plus the full slide
    assert rows[5] == pytest.approx([0.2 - 0.05 * math.exp(-0.02 / 0.02), 0.01])


def test_zoh_clips_to_the_innervation_range():
    ps = (0.0, 0.01, [0.0, 0.0], [1.3, -0.2], [0.5, 0.5], [0.0, 0.0], 0.0)
    assert zoh_rows(ps, [0.005]) == [[1.0, 0.0]]
    assert zoh_rows(ps, [0.02]) == [[0.5, 0.5]]  # slide_tau 0: no slide


def test_cantilever_loads_balance_and_the_moment_is_continuous_with_a_kink():
    kink = 0.2468
    ld = cantilever_loads(kink)
    assert ld["F_knee_eta"] + ld["muscle[1].F_eta"] + ld["F_ankle_eta"] == 0.0
    # moments about the knee centre along xi: zeta x F_eta
    assert kink * ld["muscle[1].F_eta"] + LENGTH * ld["F_ankle_eta"] + ld["M_ankle_xi"] == pytest.approx(0.0, abs=1e-12)
    ao, ai = TUBE
    c_over_i = (ao / 2) / ((ao**4 - ai**4) / 12) / 1e6
    z = np.array([0.0, kink - 1e-9, kink, kink + 1e-9, LENGTH])
    s = cantilever_sigma(z, kink)["anterior"]
    assert s[0] == 0.0  # no moment at the free knee end
    assert s[2] == pytest.approx(-F1 * kink * c_over_i, rel=1e-12)
    assert s[1] == pytest.approx(s[2], abs=1e-6) and s[3] == pytest.approx(s[2], abs=1e-6)
    # at the ankle the internal moment is what the ankle couple balances: M_xi(L) = F1 L + F2 (L - kink)
    assert s[4] == pytest.approx(-(F1 * LENGTH + F2 * (LENGTH - kink)) * c_over_i, rel=1e-12)
    assert np.array_equal(cantilever_sigma(z, kink)["posterior"], -s)


def test_interp_error_is_zero_for_a_linear_field_and_sees_a_kink():
    z_sec, z_fine = np.linspace(0, 1, 5), np.linspace(0, 1, 201)  # 0.375 among the fine points
    lin = {c: 2.0 * z_sec + 1 for c in ("anterior", "posterior", "medial", "lateral")}
    fine = {c: 2.0 * z_fine + 1 for c in lin}
    assert interp_error(z_sec, lin, z_fine, fine) == pytest.approx(0.0, abs=1e-12)
    kinked = {c: np.abs(z_fine - 0.375) for c in lin}  # the kink halfway between sections 0.25 and 0.5
    sec = {c: np.abs(z_sec - 0.375) for c in lin}
    assert interp_error(z_sec, sec, z_fine, kinked) == pytest.approx(0.125, abs=1e-12)
