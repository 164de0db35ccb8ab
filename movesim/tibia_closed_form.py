"""A closed-form load case of the TibiaStress FMU for its work-precision benchmark (scripts/wp_tibia.py): a square tube
(polygon 30 mm with a 20 mm hole, I = (a^4 - a_i^4)/12, I_eta_xi = 0) under a transverse knee force F1 and a muscle
force F2 at zeta = kink, both along eta, balanced by the ankle force and couple. The internal moment on the +zeta face
is M_xi(zeta) = F1 zeta + F2 (zeta - kink) [zeta > kink], and sigma = -M_xi eta / I at the anterior (eta = +a/2) and
posterior cortex, 0 at the medial and lateral: piecewise linear with its peak at the kink."""

from __future__ import annotations

import numpy as np

CORTICES = ("anterior", "posterior", "medial", "lateral")
MM = 1e-3
LENGTH = 0.40  # the closed-form bone's length [m]
TUBE = (30 * MM, 20 * MM)  # outer, inner side of the square tube [m]
F1, F2 = 400.0, -1000.0  # knee and muscle forces along eta [N]: the moment peaks at the muscle's attachment


def square(h):
    return [(-h / 2, -h / 2), (h / 2, -h / 2), (h / 2, h / 2), (-h / 2, h / 2)]


def tube_parameters() -> dict:
    """section = polygon (2), the square tube, as FMU variables (integers for the enumerations)."""
    ao, ai = TUBE
    v = {"section": 2, "polygon_n": 4, "hole_n": 4, "length": LENGTH, "reactions": 2, "residual": 2}
    for k, (e, x) in enumerate(square(ao), start=1):
        v[f"polygon[{k}].eta"], v[f"polygon[{k}].xi"] = e, x
    for k, (e, x) in enumerate(reversed(square(ai)), start=1):
        v[f"hole[{k}].eta"], v[f"hole[{k}].xi"] = e, x
    return v


def cantilever_loads(kink: float) -> dict:
    """Knee force F1 and a muscle force F2 at zeta = kink (on the axis), both along eta; the ankle force and couple
    that balance them (moments about the knee centre: zeta x F along xi)."""
    return {"F_knee_eta": F1, "muscle[1].F_eta": F2, "muscle[1].r_zeta": kink, "muscle[1].r_eta": 0.0,
            "muscle[1].r_xi": 0.0, "F_ankle_eta": -(F1 + F2), "M_ankle_xi": LENGTH * (F1 + F2) - kink * F2}


def cantilever_sigma(zeta, kink: float) -> dict:
    """The closed-form normal stress [MPa] at the four cortex sites along the bone (see the module docstring)."""
    ao, ai = TUBE
    i = (ao**4 - ai**4) / 12
    z = np.asarray(zeta, dtype=float)
    m_xi = F1 * z + F2 * np.clip(z - kink, 0.0, None)
    ant = -m_xi * (ao / 2) / i / 1e6
    return {"anterior": ant, "posterior": -ant, "medial": 0 * z, "lateral": 0 * z}


def interp_error(z_sec, sig_sec: dict, z_fine, sig_fine: dict) -> float:
    """max over the fine points and the sites of |interpolant of the section values - the fine values|."""
    return max(float(np.max(np.abs(np.interp(z_fine, z_sec, sig_sec[c]) - sig_fine[c]))) for c in CORTICES)


def peak(sig: dict) -> float:
    return max(float(np.max(np.abs(sig[c]))) for c in CORTICES)
