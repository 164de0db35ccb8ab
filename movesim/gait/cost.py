"""The chapter's cost (4.0.2) of a gait run, its least-squares residual form, and the penalty of a failed run.

(4.0.2) is an integrand: at each instant the tracking error of the 16 states plus a muscle term,

    L(t) = sum_l w_x,l (x_l - x_l,des)^2 + sum_l w_u,l (F_t,l / A_l)^3,

x = (q1..q8, dq1..dq8) (the FMU outputs q[i], qd[i]), x_des the reference state at the same time (outputs
q_ref[i], qd_ref[i]: normal walking, the chapter's [28]), F_t,l / A_l the tendon stress of muscle l. Here J is
its time integral over the run, J = sum_n c_n L(t_n) over the communication points with trapezoidal weights
c_n (h/2 at the two ends, h inside; the last step may be shorter), so J does not depend on the step.

Muscle stress: A_l is the physiological cross-sectional area, F0_l = sigma A_l with sigma the specific
tension, so F_t,l / A_l = sigma F_t,l / F0_l = sigma * F_t_norm_l (the FMU's output) and no A_l need be
tabulated. sigma = 0.25 MPa (25 N/cm^2): the mean stress of the four human knee extensors measured in vivo
from MRI cross-sections and MVC strength, 250 (SD 19) kN/m^2 (Narici, Landoni & Minetti 1992, Eur J Appl
Physiol 65:438-444). The cubed-stress term is Crowninshield & Brand's endurance criterion (1981, J Biomech
14:793-801, the chapter's [8]).

Beyond (4.0.2): the heights of the two heels against their reference heights (outputs z_heel_st/sw and
z_heel_st/sw_ref, the heel of this model's segments in the reference pose), the reference clipped at the ground
(where this model's legs, shorter than the subject's, would put the swing heel below it in double support).
Tracking the angles to about a degree leaves the swing heel's 15-20 mm clearance in late swing undecided, and
whether the heel touches down at 42 % or at 60 % decides the rest of the half cycle (measured: runs of equal
angle tracking up to 40 % struck at 42 % and at 61 %). The heel height is a function of the same q, so the term
asks for nothing the states do not already hold; it makes the heel-strike timing part of what is tracked.

Units: J is in "degree-equivalents": the weights are scaled so that 1 deg of error of one joint coordinate held
for 1 s costs 1 (see CostWeights).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np

from movesim.gait.names import F_T_NORM, MUSCLES, N_Q, Q, Q_REF, QD, QD_REF

SPECIFIC_TENSION_MPA = 0.25  # Narici, Landoni & Minetti 1992 (see the module docstring)
HEELS = ["z_heel_st", "z_heel_sw"]
HEELS_REF = ["z_heel_st_ref", "z_heel_sw_ref"]
# what a run must record for cost() and residuals()
COST_OUTPUTS = Q + QD + Q_REF + QD_REF + HEELS + HEELS_REF + F_T_NORM
STATE_NAMES = Q + QD
TRACKED = STATE_NAMES + HEELS
DEG = math.pi / 180.0

# A failed run (the FMU discards) costs PENALTY_BASE + PENALTY_SLOPE * (1 - t_fail / T). The base is far above
# the cost of any completed run (a run that falls over, 90 deg off in every angle and 20 rad/s off in every
# rate for the whole 0.6 s half cycle, costs about 1e5), so every completed run ranks before every failed one;
# the slope ranks failed runs by how far they got (a run failing later is cheaper), which gives CMA-ES a
# direction out of a failing region instead of a flat plateau.
PENALTY_BASE = 1.0e7
PENALTY_SLOPE = 1.0e7


def _default_w_q() -> tuple:
    return (1.0 / DEG ** 2,) * N_Q


def _default_w_qd() -> tuple:
    return (1.0 / (10.0 * DEG) ** 2,) * N_Q


def _default_w_heel() -> tuple:
    return (1.0 / 0.005 ** 2,) * 2


def _default_w_u() -> tuple:
    return (25.0 / SPECIFIC_TENSION_MPA ** 3,) * len(MUSCLES)


@dataclass(frozen=True)
class CostWeights:
    """Weights of (4.0.2), per second of the run.

    w_q (rad^-2 s^-1), one per q1..q8: 1 / (1 deg)^2, so that 1 deg of error held for 1 s costs 1. q4 (pelvic
    list) too, although the 2-D IK does not measure it (its reference is 0): the reference's foot clearance and
    heel-strike timing are those of a level pelvis, and a cheap list (a tenth of the weight was tried) let the
    optimiser drop the swing side 2-4 deg, the swing heel 6-10 mm, and touch down at 42-45 % of the cycle.

    w_qd ((rad/s)^-2 s^-1), one per dq1..dq8: 1 / (10 deg/s)^2, so that a rate error of 10 deg/s costs as much as
    1 deg of angle error (walking's joint rates reach 200-400 deg/s, its angles 20-60 deg: about this ratio);
    dq4 likewise.

    w_heel (m^-2 s^-1), stance and swing heel height: 1 / (5 mm)^2, so that 5 mm of heel-height error costs as
    much as 1 deg (5 mm is the heel's rise for about 1.5 deg of the 0.2 m foot or 0.4 deg of the whole leg).

    w_u (MPa^-3 s^-1), one per muscle in MUSCLES order: 25 / sigma^3, so that a muscle at its full isometric
    force (F_t = F0, stress sigma) costs as much as a 5 deg error of one angle. The cube makes the term small
    at walking's moderate forces (a muscle at 0.3 F0 costs 0.7, less than 1 deg of one coordinate) and steep
    near and above F0 (at 1.5 F0: 84, a 9 deg error): it spreads force over synergists and keeps co-contraction
    down where tracking does not need it, but gives way to tracking wherever the force buys degrees.
    """

    w_q: tuple = field(default_factory=_default_w_q)
    w_qd: tuple = field(default_factory=_default_w_qd)
    w_u: tuple = field(default_factory=_default_w_u)
    w_heel: tuple = field(default_factory=_default_w_heel)

    def __post_init__(self):
        for name, n in (("w_q", N_Q), ("w_qd", N_Q), ("w_u", len(MUSCLES)), ("w_heel", 2)):
            v = tuple(float(x) for x in getattr(self, name))
            if len(v) != n or not all(math.isfinite(x) and x >= 0 for x in v):
                raise ValueError(f"CostWeights.{name} must be {n} finite values >= 0, got {v}")
            object.__setattr__(self, name, v)

    @property
    def w_x(self) -> np.ndarray:
        """Weights of the tracked quantities, TRACKED order (16 states, 2 heels)."""
        return np.array(self.w_q + self.w_qd + self.w_heel)

    def to_dict(self) -> dict:
        return asdict(self)


DEFAULT_WEIGHTS = CostWeights()


def quadrature_weights(time) -> np.ndarray:
    """Trapezoidal weights c_n of the communication points: sum_n c_n f(t_n) approximates the time integral."""
    t = np.asarray(time, dtype=float)
    c = np.zeros_like(t)
    if len(t) > 1:
        dt = np.diff(t)
        c[:-1] += dt / 2
        c[1:] += dt / 2
    return c


def _arrays(result: dict):
    try:
        x = np.column_stack([result[n] for n in TRACKED])
        xdes = np.column_stack([result[n] for n in Q_REF + QD_REF]
                               + [np.maximum(result[n], 0.0) for n in HEELS_REF])
        fn = np.column_stack([result[n] for n in F_T_NORM])
    except KeyError as e:
        raise KeyError(f"the run did not record {e.args[0]}: record cost.COST_OUTPUTS") from None
    return x, xdes, fn


def muscle_stress(result: dict, specific_tension: float = SPECIFIC_TENSION_MPA) -> np.ndarray:
    """F_t / A (MPa) of the ten muscles at every point: sigma * F_t_norm (F_t >= 0, so clipped at 0)."""
    return specific_tension * np.clip(np.column_stack([result[n] for n in F_T_NORM]), 0.0, None)


def cost_terms(result: dict, weights: CostWeights = DEFAULT_WEIGHTS,
               specific_tension: float = SPECIFIC_TENSION_MPA) -> dict:
    """J split into its parts: total, tracking, muscle, and per state / per muscle integrals."""
    x, xdes, _ = _arrays(result)
    c = quadrature_weights(result["time"])
    e2 = (x - xdes) ** 2 * weights.w_x
    s3 = muscle_stress(result, specific_tension) ** 3 * np.array(weights.w_u)
    per_state = c @ e2
    per_muscle = c @ s3
    tracking, muscle = float(per_state.sum()), float(per_muscle.sum())
    return {"total": tracking + muscle, "tracking": tracking, "muscle": muscle,
            "per_state": dict(zip(TRACKED, per_state.tolist())),
            "per_muscle": dict(zip(MUSCLES, per_muscle.tolist()))}


def cost(result: dict, weights: CostWeights = DEFAULT_WEIGHTS, specific_tension: float = SPECIFIC_TENSION_MPA) -> float:
    """J (4.0.2) integrated over the run."""
    return cost_terms(result, weights, specific_tension)["total"]


def penalty(t_fail: float, duration: float) -> float:
    """Cost of a run that failed at t_fail of [0, duration] (see PENALTY_BASE)."""
    frac = min(max(t_fail / duration, 0.0), 1.0) if duration > 0 else 0.0
    return PENALTY_BASE + PENALTY_SLOPE * (1.0 - frac)


def n_residuals(n_points: int) -> int:
    """Length of the residual vector of a run with n_points communication points."""
    return n_points * (len(TRACKED) + len(MUSCLES)) + 1


def residuals(result: dict, weights: CostWeights = DEFAULT_WEIGHTS, specific_tension: float = SPECIFIC_TENSION_MPA,
              n_points: int | None = None, failed_at: float | None = None, duration: float | None = None) -> np.ndarray:
    """Residuals r with sum(r^2) = J, for least squares.

    Per point n: sqrt(c_n w_x,l) (x_l - x_l,des) for the 16 states and the 2 heels, then sqrt(c_n w_u,l) (F_t,l/A_l)^1.5 for the
    ten muscles; the rows point after point; one last element for failures. For a run that failed
    (failed_at = its failure time, result = the rows it recorded, n_points = those of a full run, duration given)
    the missing points are 0 and the last element is sqrt(penalty(failed_at, duration)), so sum(r^2) is the
    partial J plus the penalty and the vector keeps its length.
    """
    x, xdes, _ = _arrays(result)
    t = np.asarray(result["time"], dtype=float)
    m = len(t)
    n = m if n_points is None else int(n_points)
    if m > n:
        raise ValueError(f"{m} recorded points, more than n_points = {n}")
    if failed_at is None and m != n:
        raise ValueError(f"a completed run has {n} points, this one {m} (pass failed_at for a failed run)")
    c = quadrature_weights(t)
    rs = np.sqrt(c[:, None] * weights.w_x) * (x - xdes)
    ru = np.sqrt(c[:, None] * np.array(weights.w_u)) * muscle_stress(result, specific_tension) ** 1.5
    rows = np.zeros((n, len(TRACKED) + len(MUSCLES)))
    rows[:m] = np.hstack([rs, ru])
    last = 0.0
    if failed_at is not None:
        if duration is None:
            raise ValueError("a failed run's residuals need the duration for its penalty")
        last = math.sqrt(penalty(failed_at, duration))
    return np.concatenate([rows.ravel(), [last]])
