"""Phase 1 of the gait controls (the chapter's section 4): the coarse excitations.

1. Inverse dynamics of the reference motion through the skeleton (Rust, ``gait_coarse inverse``): the
   generalized forces Q(t) the muscles must supply, each actuator's generalized force per newton R(t)
   (virtual work, -dl_mt/dq) and the force F_max(t) it can give at full activation on its path there.
2. Static optimisation per instant (here): minimise sum_l (F_t,l / A_l)^3 (the chapter's muscle term of
   (4.0.2), A_l = F0,l / specific tension) plus a heavily weighted residual |R F - Q|^2, subject to
   0 <= F_t <= F_max. The residual stands in for what no muscle of the model can supply (the pinned toe
   and the heel spring carry the stance foot, q1; the swing hip has no adductor): it is reported, not
   hidden, and the dynamic optimisation (phase 2) then works on the motion the muscles can make.
3. The musculotendon dynamics (2.2.8) and activation (2.1) inverted (Rust, ``gait_coarse excitations``)
   for the excitations u(t), averaged onto the nodes of a Controls.
"""

from __future__ import annotations

import io
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import minimize
from scipy.signal import savgol_filter

from .controls import U_MAX, U_MIN
from .names import MUSCLES

ROOT = Path(__file__).resolve().parents[2]
BINARY = ROOT / "target" / "release" / "gait_coarse"
NQ = 8
# A_l = F0,l / sigma in the static optimisation: the dynamic optimisation's specific tension, so both phases
# minimise the same muscle term.
from .cost import SPECIFIC_TENSION_MPA  # noqa: E402


class CoarseError(RuntimeError):
    """The Rust tool failed (its one-line message) or its output could not be read."""


def _run(args: list[str]) -> str:
    if not BINARY.exists():
        subprocess.run(["cargo", "build", "--release", "--quiet", "-p", "biomech", "--bin", "gait_coarse"],
                       cwd=ROOT, check=True)
    r = subprocess.run([str(BINARY), *args], capture_output=True, text=True)
    if r.returncode != 0:
        raise CoarseError(r.stderr.strip() or f"gait_coarse {' '.join(args)} failed with exit code {r.returncode}")
    return r.stdout


def _table(text: str) -> dict[str, np.ndarray]:
    data = np.genfromtxt(io.StringIO(text), delimiter=",", names=True)
    return {n: np.asarray(data[n], dtype=float) for n in data.dtype.names}


@dataclass
class InverseData:
    t: np.ndarray             # s, from the 14 % start
    percent: np.ndarray       # % of the gait cycle
    Q: np.ndarray             # (n, 8) generalized forces required, N m
    R: np.ndarray             # (n, 10, 8) generalized force per newton of tendon force, m
    F0: np.ndarray            # (10,) N
    F_min: np.ndarray         # (n, 10) N: the passive fibre's force (activation at its floor)
    F_max: np.ndarray         # (n, 10) N: full activation
    J: np.ndarray             # (n, 4, 8): generalized force per newton at the stance heel (x, z), swing heel (x, z)
    l_mt: np.ndarray          # (n, 10) m
    z_heel: np.ndarray        # (n, 2) m


def inverse_dynamics(step: float = 0.005, swing_ankle: str | None = None) -> InverseData:
    """The reference through the skeleton; swing_ankle: the GaitSkeleton's swing_ankle_passive (None: its default)."""
    d = _table(_run(["inverse", f"{step}", *(["--swing-ankle", swing_ankle] if swing_ankle else [])]))
    n = len(d["t"])
    Q = np.column_stack([d[f"Q{i}"] for i in range(1, NQ + 1)])
    R = np.stack([np.column_stack([d[f"R_{m}_{i}"] for i in range(1, NQ + 1)]) for m in MUSCLES], axis=1)
    F0 = np.array([d[f"F0_{m}"][0] for m in MUSCLES])
    F_min = np.column_stack([d[f"F_min_{m}"] for m in MUSCLES])
    F_max = np.column_stack([d[f"F_max_{m}"] for m in MUSCLES])
    J = np.stack([np.column_stack([d[f"J_{h}_{a}_{i}"] for i in range(1, NQ + 1)])
                  for h in ("st", "sw") for a in ("x", "z")], axis=1)
    l_mt = np.column_stack([d[f"l_mt_{m}"] for m in MUSCLES])
    z = np.column_stack([d["z_heel_st"], d["z_heel_sw"]])
    assert R.shape == (n, len(MUSCLES), NQ)
    return InverseData(d["t"], d["cycle_percent"], Q, R, F0, F_min, F_max, J, l_mt, z)


@dataclass
class StaticSolution:
    F_t: np.ndarray           # (n, 10) N
    ground: np.ndarray        # (n, 3) N: stance heel z, swing heel x, swing heel z
    residual: np.ndarray      # (n, 8) Q - R^T F - J^T F_ground, N m


BODY_WEIGHT = 76.0 * 9.81  # N, the model's 76 kg
# The ground may push on a heel whose reference height is below this: the model's segments are not the
# subject's, so along the recorded angles a heel that was on the ground floats a few millimetres above
# the model's ground or sinks into it (the stance heel reaches 10 mm at about 33 % of the cycle, about
# the heel rise of normal gait, Perry's terminal stance from 31 %).
CONTACT_HEIGHT = 0.010  # m
FRICTION = 0.5          # the swing heel's friction coefficient (the chapter's)


def static_optimisation(inv: InverseData, residual_weight: float = 1e3) -> StaticSolution:
    """Per instant: min sum (sigma F/F0)^3 + w_r |R^T F + J^T G - Q|^2 (N m) + 1e-9 |G|^2
    over F_min <= F <= F_max (the passive fibre's force to full activation) and the ground forces G
    (stance heel up, swing heel fore-aft and up; each only while its heel is in contact, see
    CONTACT_HEIGHT; up to 2 body weights; friction bounded by mu times the largest normal force).

    The muscle term in MPa^3 is O(0.01-1) for physiological forces; w_r = 1e3 per (N m)^2 makes a
    residual of 1 N m cost as much as a muscle at about sigma F/F0 = 10 MPa (far beyond its capacity),
    so muscles and ground carry every moment they can and the residual keeps only what they cannot.
    The tiny cost on G only makes the ground forces unique where the muscles leave them free.
    """
    sigma = SPECIFIC_TENSION_MPA
    n, nm = len(inv.t), len(MUSCLES)
    F = np.zeros((n, nm))
    G = np.zeros((n, 3))
    res = np.zeros((n, NQ))
    x = np.zeros(nm + 3)
    c = sigma / inv.F0
    for i in range(n):
        A = np.column_stack([inv.R[i].T, inv.J[i, 1], inv.J[i, 2], inv.J[i, 3]])  # (8, 13)
        Q = inv.Q[i]

        def f(x_, A=A, Q=Q):
            s = c * x_[:nm]
            r = A @ x_ - Q
            g = x_[nm:]
            val = np.sum(s ** 3) + residual_weight * r @ r + 1e-9 * g @ g
            grad = 2 * residual_weight * (A.T @ r)
            grad[:nm] += 3 * c * s ** 2
            grad[nm:] += 2e-9 * g
            return float(val), grad

        st_on = inv.z_heel[i, 0] < CONTACT_HEIGHT
        sw_on = inv.z_heel[i, 1] < CONTACT_HEIGHT
        gmax = 2.0 * BODY_WEIGHT
        lo = np.concatenate([inv.F_min[i], [0.0, -FRICTION * gmax * sw_on, 0.0]])
        hi = np.concatenate([np.maximum(inv.F_max[i], inv.F_min[i]), [gmax * st_on, FRICTION * gmax * sw_on, gmax * sw_on]])
        x = np.clip(x, lo, hi)
        sol = minimize(f, x, jac=True, method="L-BFGS-B", bounds=list(zip(lo, hi)),
                       options={"maxiter": 5000, "ftol": 1e-15, "gtol": 1e-9})
        x = sol.x
        F[i], G[i] = x[:nm], x[nm:]
        res[i] = Q - A @ x
    return StaticSolution(F, G, res)


def invert_muscles(t: np.ndarray, F_t: np.ndarray, smooth_window: int = 9) -> dict[str, np.ndarray]:
    """Activation and excitation histories for the tendon forces (smoothed first: the static optimisation
    is solved instant by instant and its forces would carry that noise into dF_t/dt)."""
    Fs = F_t.copy()
    if len(t) > smooth_window:
        Fs = np.maximum(savgol_filter(F_t, smooth_window, 3, axis=0), 0.0)
    lines = ["t," + ",".join(f"F_t_{m}" for m in MUSCLES)]
    lines += [",".join(f"{v:.9e}" for v in [ti, *row]) for ti, row in zip(t, Fs)]
    with tempfile.TemporaryDirectory(prefix="movesim-coarse-") as tmpdir:  # removed, failed runs included
        tmp = Path(tmpdir) / "forces.csv"
        tmp.write_text("\n".join(lines) + "\n")
        d = _table(_run(["excitations", str(tmp)]))
    return {"t": d["t"], "F_t": Fs,
            "a": np.column_stack([d[f"a_{m}"] for m in MUSCLES]),
            "u": np.column_stack([d[f"u_{m}"] for m in MUSCLES]),
            "l_m_norm": np.column_stack([d[f"l_m_norm_{m}"] for m in MUSCLES]),
            "feasible": np.column_stack([d[f"feasible_{m}"] for m in MUSCLES]).astype(bool)}


def node_values(t: np.ndarray, u: np.ndarray, duration: float, n_nodes: int) -> np.ndarray:
    """(10, n_nodes) excitations at equally spaced nodes over [0, duration]: the mean of u over each
    node's share of the time axis (a local average, so one noisy sample does not set a node), clipped to
    the controls' bounds."""
    nodes = np.linspace(0.0, duration, n_nodes)
    half = 0.5 * duration / (n_nodes - 1)
    out = np.zeros((len(MUSCLES), n_nodes))
    for j, tn in enumerate(nodes):
        sel = np.abs(t - tn) <= half + 1e-12
        out[:, j] = np.mean(u[sel], axis=0)
    return np.clip(out, U_MIN, U_MAX)


def coarse_controls(n_nodes: int = 12, step: float = 0.005, residual_weight: float = 1e3):
    """The whole of phase 1: (Controls, report dict). The report has the static optimisation's forces and
    residuals and the inverted activations, for the figures and for the user to see where the muscles of
    this model cannot supply the reference motion."""
    from .controls import Controls

    inv = inverse_dynamics(step)
    so = static_optimisation(inv, residual_weight)
    mus = invert_muscles(inv.t, so.F_t)
    duration = float(inv.t[-1])
    nodes = node_values(mus["t"], mus["u"], duration, n_nodes)
    rms_res = np.sqrt(np.mean(so.residual ** 2, axis=0))
    rms_q = np.sqrt(np.mean(inv.Q ** 2, axis=0))
    provenance = {"phase": "coarse: inverse dynamics, static optimisation, inverted musculotendon dynamics",
                  "step": step, "residual_weight": residual_weight,
                  "residual_rms_Nm": [float(v) for v in rms_res]}
    controls = Controls(nodes, duration, provenance=provenance)
    report = {"inverse": inv, "static": so, "muscles": mus, "residual_rms": rms_res, "Q_rms": rms_q}
    return controls, report
