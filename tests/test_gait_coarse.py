"""Phase 1 of the gait controls (movesim.gait.coarse and the Rust tool gait_coarse): inverse dynamics of the
reference, static optimisation, inverted musculotendon dynamics.

The inversion's own correctness (forward (2.2.8) at the inverted state gives back the prescribed dF_t/dt) is a
Rust unit test (biomech/src/muscle/model/inverse.rs); here: the pieces as the optimiser uses them, with checks
that can fail: the static optimisation's forces respect their bounds and balance the required moments up to
its reported residual, no muscle can pitch the whole body about the pinned toe (the residual's share that only
the ground could supply), and bad input is one line and a non-zero exit.
"""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

from movesim.gait import coarse
from movesim.gait.controls import U_MAX, U_MIN, Controls

SAGITTAL = [0, 1, 2, 4, 5, 6, 7]  # q1..q3, q5..q8 (0-based): the coordinates a whole-body pitch about the toe turns


@pytest.fixture(scope="module")
def phase1():
    inv = coarse.inverse_dynamics(0.01)
    so = coarse.static_optimisation(inv)
    return inv, so


def test_inverse_dynamics_samples_the_half_cycle(phase1):
    inv, _ = phase1
    assert inv.t[0] == 0.0 and inv.t[-1] == pytest.approx(0.48 * (1.8533 - 0.6183), abs=1e-3)
    assert inv.percent[0] == pytest.approx(14.0, abs=1e-6) and inv.percent[-1] == pytest.approx(62.0, abs=1e-3)
    assert np.all(np.isfinite(inv.Q)) and np.all(np.isfinite(inv.R))
    # every actuator can pull on its path (F_max > F_min >= 0) along the fitted reference
    assert np.all(inv.F_min >= 0.0) and np.all(inv.F_max > inv.F_min)


def test_static_optimisation_respects_bounds_and_balances_up_to_its_residual(phase1):
    inv, so = phase1
    assert np.all(so.F_t >= inv.F_min - 1e-6) and np.all(so.F_t <= inv.F_max + 1e-6)
    assert np.all(so.ground[:, 0] >= -1e-9) and np.all(so.ground[:, 2] >= -1e-9)  # the ground only pushes
    for i in range(len(inv.t)):
        supplied = inv.R[i].T @ so.F_t[i] + inv.J[i, 1] * so.ground[i, 0] + inv.J[i, 2] * so.ground[i, 1] \
            + inv.J[i, 3] * so.ground[i, 2]
        assert np.allclose(supplied + so.residual[i], inv.Q[i], atol=1e-6)
    # the muscles and ground carry most of what the reference needs
    assert np.sqrt(np.mean(so.residual ** 2)) < 0.5 * np.sqrt(np.mean(inv.Q ** 2))


def test_no_muscle_can_pitch_the_whole_body_about_the_toe(phase1):
    """Turning every sagittal segment by the same angle (a rigid pitch of the whole body about the pinned toe)
    changes no path length, so every muscle's generalized forces sum to zero over those coordinates: muscles are
    internal and only the ground can supply that moment. Where neither heel is down and no muscle is at a bound,
    the static optimisation's residual is therefore exactly such a pitch moment (equal on every sagittal q)."""
    inv, so = phase1
    sums = inv.R[:, :, SAGITTAL].sum(axis=2)  # (n, 10), m
    assert np.abs(sums).max() < 1e-9, np.abs(sums).max()
    free = (inv.z_heel[:, 0] >= coarse.CONTACT_HEIGHT) & (inv.z_heel[:, 1] >= coarse.CONTACT_HEIGHT)
    tol = 1e-3 * inv.F0
    free &= np.all((so.F_t < inv.F_max - tol) & (so.F_t > inv.F_min + tol), axis=1)
    r = so.residual[free][:, SAGITTAL]
    assert len(r) >= 1
    assert np.all(r.max(axis=1) - r.min(axis=1) < 1e-3 * (1.0 + np.abs(r).max(axis=1)))


@pytest.fixture(scope="module")
def chapter_swing_ankle():
    return coarse.inverse_dynamics(0.01, swing_ankle="chapter")


def _late_swing(inv):
    """40-52 % of the cycle with the swing heel clear of the ground: Q8 there, and the percent."""
    late = (inv.percent >= 40.0) & (inv.percent <= 52.0) & (inv.z_heel[:, 1] > coarse.CONTACT_HEIGHT)
    return inv.Q[late, 7], inv.percent[late]


def test_terminal_swing_needs_a_plantarflexor_the_swing_leg_has_not(chapter_swing_ankle, phase1):
    """Why the swing ankle's passive moment is Riener & Edrich's (README, "The GaitSkeleton FMU"): with the chapter's
    single-joint set there, late in swing, the swing heel still clear of the ground, the reference needs a
    plantarflexing moment on the swing foot (Q8 > 0: the sign opposite to the dorsiflexors' R8), which no muscle of
    the chapter's swing set can give: the dorsiflexors are the only swing muscle on q8, and they pull the other way.
    With Riener & Edrich's moment (the default) what is left for the muscles there is dorsiflexing (Q8 < 0), which
    the dorsiflexors can give."""
    inv = chapter_swing_ankle
    names = coarse.MUSCLES
    df = names.index("sw_dorsiflexors")
    on_q8 = [m for k, m in enumerate(names) if np.abs(inv.R[:, k, 7]).max() > 1e-12]
    assert on_q8 == ["sw_dorsiflexors"], on_q8
    assert np.all(inv.R[:, df, 7] < 0.0)  # dorsiflexors: negative generalized force on q8
    q8, pct = _late_swing(inv)
    print(f"\nswing foot, 40-52 % with the heel clear, the chapter's swing ankle: Q8 from {q8.min():.2f} to {q8.max():.2f} "
          f"N m (> 0 at {pct[q8 > 0].min():.1f}-{pct[q8 > 0].max():.1f} %)")
    assert q8.max() > 1.0  # N m: not round-off; the foot's weight alone turns it by 0.8 N m
    assert np.count_nonzero(q8 > 0) >= 3
    q8_re, _ = _late_swing(phase1[0])
    print(f"with Riener & Edrich's: Q8 from {q8_re.min():.2f} to {q8_re.max():.2f} N m")
    assert len(q8_re) == len(q8) and q8_re.max() < 0.0


def test_coarse_controls_are_valid_controls(tmp_path):
    c, rep = coarse.coarse_controls(n_nodes=6, step=0.02)
    assert c.nodes.shape == (10, 6) and np.all((c.nodes >= U_MIN) & (c.nodes <= U_MAX))
    c.save(tmp_path / "c.json")
    assert np.array_equal(Controls.load(tmp_path / "c.json").nodes, c.nodes)
    assert len(rep["residual_rms"]) == 8


def test_bad_input_is_one_line_and_a_nonzero_exit(tmp_path):
    coarse._run(["inverse", "0.05"])  # builds the tool if needed
    bad_step = subprocess.run([str(coarse.BINARY), "inverse", "-1"], capture_output=True, text=True)
    assert bad_step.returncode == 2 and bad_step.stderr.count("\n") == 1 and "STEP" in bad_step.stderr
    f = tmp_path / "forces.csv"
    f.write_text("t,F_t_st_soleus\n0,1\n")
    r = subprocess.run([str(coarse.BINARY), "excitations", str(f)], capture_output=True, text=True)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "F_t_st_gastrocnemius" in r.stderr
    with pytest.raises(coarse.CoarseError, match="uniformly spaced"):
        cols = ["t"] + [f"F_t_{m}" for m in coarse.MUSCLES]
        f.write_text(",".join(cols) + "\n" + "\n".join(",".join([str(t)] + ["100"] * 10) for t in (0, 0.01, 0.03)) + "\n")
        coarse._run(["excitations", str(f)])
