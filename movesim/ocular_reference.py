"""An independent reference for the OcularPlant FMU: the chapter's eye-plant state equations (section 3) written again
in Python from the chapter and the cited sources, integrated with scipy, for tests/test_ocular.py and the benchmarks
(scripts/bench_ocular.py, scripts/wp_ocular.py). It shares no code with biomech/src/ocular/: where the two agree,
both read the chapter the same way.

Parameter values not exposed by the FMU are the defaults of biomech/src/ocular/params.rs (RectusParams::default_rectus
and OcularParams::default), each restated below with its source.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from movesim.ocular import START_OUTPUTS, Run

G_MM = 9806.65  # mm/s^2: (M/9806.65) l_m'' is gf with M in g, l_m in mm (params.rs G_MM)
GF_PER_N = 1000 / 9.80665
R_GLOBE = 11.0  # mm, Enderle & Zhou 2010 / Bahill 1980 (params.rs GLOBE_RADIUS_MM)
RHO = 180 / (math.pi * R_GLOBE)  # deg/mm, the chapter's 180/(pi r)


def si_to_gf_per_deg(v):
    """N/m (or N s/m) of globe-surface displacement to gf/deg at r = 11 mm (params.rs si_to_gf_per_deg)."""
    return v * GF_PER_N * (R_GLOBE * 1e-3) * math.pi / 180


@dataclass
class RectusConstants:
    """params.rs defaults that the FMU does not expose (both recti identical)."""

    l0: float = 40.84  # mm, UPAT medial rectus
    k_ml_chosen: float = 0.2  # gf/deg, passive stiffness at slack (chosen, capped at k_pm)
    k_me: float = 0.2  # 1/deg, passive exponential constant (chosen)
    l_ms: float = 40.0 - 5.0 / RHO  # mm, passive slack 5 deg short of the primary 40 mm (chosen)
    k_passive: float = 1.0  # gf/deg, Collins 1981 passive orbit (0.94-1.05), from which k_pm follows
    k_s_default: float = si_to_gf_per_deg(125.0)  # gf/deg, Enderle series elasticity 125 N/m
    f_tc: float = 5.0  # gf, tendon transition force (chosen)
    hill_a: float = 0.25  # Hill 1938
    f_ecc: float = 1.8  # eccentric limit / F0 (chapter)
    b_ag: float = si_to_gf_per_deg(5.6)  # Enderle agonist viscosity (defines v0)
    b_ant: float = si_to_gf_per_deg(0.5)  # Enderle antagonist viscosity
    f0_default: float = 1.471 * GF_PER_N  # gf, UPAT (v0 is derived from the default F0)
    primary_length: float = 40.0  # mm, chapter's initial state
    primary_tension: float = 20.0  # gf, chapter's initial state

    @property
    def k_ml(self):
        return min(self.k_ml_chosen, self.k_pm)

    @property
    def k_pm(self):
        # K_g + 2 (k_pm k_s/(k_pm + k_s)) = k_passive, with Bahill's K_g = 25 N/m
        series = 0.5 * (self.k_passive - si_to_gf_per_deg(25.0))
        return series * self.k_s_default / (self.k_s_default - series)

    @property
    def k_tl(self):
        # generic tendon's slack-to-linear stiffness ratio (2.1.5), applied to the default k_s
        return self.k_s_default * (91.0 * 0.10377 / 37.526)

    @property
    def v0(self):
        # mm/s: F0 (1 + 1/A)/v0 = B_ag - B_ant (in deg), converted to mm
        return self.f0_default * (1 + 1 / self.hill_a) / (self.b_ag - self.b_ant) / RHO


class ChapterEyePlant:
    """x = [theta, theta', l_m1, l_m1', l_m2, l_m2', F_t1, F_t2, a1, a2] (deg, deg/s, mm, mm/s, gf, -):

        theta''  = (F_t1 - F_t2 - B_g theta' - K_g theta)/J_g
        l_mi''   = (9806.65/M)(F_ti - a_i F0 f_l(l_mi/l0) f_v(l_mi'/v0) - F_pe(l_mi) - B_pm rho l_mi')
        F_t1'    = K_t(F_t1)(-theta' - rho l_m1'),   F_t2' = K_t(F_t2)(theta' - rho l_m2')
        a_i'     = (n_i - a_i)/tau,  tau = tau_act if n_i > a_i else tau_deact

    F_pe: the chapter's (2.1.1) exponential-linear form in rho l_m; K_t(F) = k_te F + k_tl below F_tc,
    k_s above (2.1.2); f_l = 1 - ((l - 1)/0.5)^2 (>= 0); f_v Hill's (1 + v)/(1 - v/A) shortening,
    (1 + c f_ecc v)/(1 + c v) lengthening with c = (1 + 1/A)/(f_ecc - 1), linear beyond |v| = 1.
    """

    def __init__(self, p: dict, c: RectusConstants | None = None):
        c = c or RectusConstants()
        self.c = c
        self.j_g, self.b_g, self.k_g = p["J_g"], p["B_g"], p["K_g"]
        self.f0, self.mass, self.b_pm = p["F0"], p["M"], p["B_pm"]
        self.k_s = c.k_s_default  # not an FMU parameter: the tendon geometry is derived from it
        self.tau_act, self.tau_deact = p["tau_act"], p["tau_deact"]
        self.k_tl = c.k_tl
        self.k_te = (self.k_s - self.k_tl) / c.f_tc
        self.v0 = c.v0
        # passive spring in x = rho l_m: slack x_s, transition where the slope reaches k_pm
        self.pe_xs = RHO * c.l_ms
        self.pe_xc = self.pe_xs + math.log(c.k_pm / c.k_ml) / c.k_me
        self.pe_fc = (c.k_pm - c.k_ml) / c.k_me
        a, fe = c.hill_a, c.f_ecc
        self.hc = (1 + 1 / a) / (fe - 1)
        self.fv_slope_lo = a / (1 + a)
        self.fv_hi = (1 + self.hc * fe) / (1 + self.hc)
        self.fv_slope_hi = self.hc * (fe - 1) / (1 + self.hc) ** 2

    # constitutive curves -------------------------------------------------------------------
    def f_pe(self, l_m):
        x, c = RHO * l_m, self.c
        if x < self.pe_xs:
            return 0.0
        if x < self.pe_xc:
            return c.k_ml / c.k_me * math.expm1(c.k_me * (x - self.pe_xs))
        return self.pe_fc + c.k_pm * (x - self.pe_xc)

    def k_t(self, f):
        return self.k_te * max(f, 0.0) + self.k_tl if f < self.c.f_tc else self.k_s

    @staticmethod
    def f_l(l):
        d = (l - 1) / 0.5
        return max(1 - d * d, 0.0)

    def f_v(self, v):
        a = self.c.hill_a
        if v < -1:
            return self.fv_slope_lo * (v + 1)
        if v <= 0:
            return (1 + v) / (1 - v / a)
        if v <= 1:
            return (1 + self.hc * self.c.f_ecc * v) / (1 + self.hc * v)
        return self.fv_hi + self.fv_slope_hi * (v - 1)

    # right-hand side -----------------------------------------------------------------------
    def rhs(self, t, x, n):
        th, om = x[0], x[1]
        ft = (max(x[6], 0.0), max(x[7], 0.0))
        dx = np.empty(10)
        dx[0] = om
        dx[1] = (ft[0] - ft[1] - self.b_g * om - self.k_g * th) / self.j_g
        for i, sign in ((0, 1.0), (1, -1.0)):
            l, v, a = x[2 + 2 * i], x[3 + 2 * i], x[8 + i]
            active = min(max(a, 0.0), 1.0) * self.f0 * self.f_l(l / self.c.l0) * self.f_v(v / self.v0)
            dx[2 + 2 * i] = v
            dx[3 + 2 * i] = G_MM / self.mass * (ft[i] - active - self.f_pe(l) - self.b_pm * RHO * v)
            dft = self.k_t(ft[i]) * (-sign * om - RHO * v)
            dx[6 + i] = 0.0 if (x[6 + i] <= 0 and dft < 0) else dft
            d = n[i] - a
            dx[8 + i] = d / (self.tau_act if d > 0 else self.tau_deact)
        return dx


def pulse_step_of(run: Run):
    """The FMU's pulse-slide-step as (onset, width, initial, pulse, step, slide, slide_tau), from its calculated
    parameters. The innervation before the pulse is the initial activation (the FMU starts in equilibrium)."""
    u = run.used
    ag = 0 if u["step1_used"] >= u["step2_used"] else 1
    pulse = [0.0, 0.0]
    pulse[ag], pulse[1 - ag] = u["pulse_height_used"], u["antagonist_pulse_used"]
    slide = [0.0, 0.0]
    slide[ag] = u["slide_used"]
    initial = [run.start["a1"], run.start["a2"]]
    return u["onset"], u["pulse_width_used"], initial, pulse, [u["step1_used"], u["step2_used"]], slide, u["slide_tau"]


def solve_reference(plant: ChapterEyePlant, x0, pulse_step, t_eval, method="Radau", rtol=1e-9, atol=1e-9):
    """Integrates the plant piecewise over the pulse-step's pieces (constant before and during the pulse, the slide
    step + slide exp(-(t - t_off)/slide_tau) after it); returns states at t_eval (10 x N)."""
    onset, width, initial, pulse, step, slide, slide_tau = pulse_step
    t_end = float(t_eval[-1])
    t_off = onset + width

    def after(t):
        e = math.exp(-(t - t_off) / slide_tau) if slide_tau > 0 else 0.0
        return [min(max(step[i] + slide[i] * e, 0.0), 1.0) for i in range(2)]

    pieces = [(0.0, onset, initial), (onset, t_off, pulse), (t_off, t_end, after)]
    x = np.asarray(x0, dtype=float)
    out = np.empty((10, len(t_eval)))
    for a, b, n in pieces:
        b = min(b, t_end)
        if b <= a:
            continue
        last = b == t_end
        mask = (t_eval >= a) & ((t_eval <= b) if last else (t_eval < b))
        te = t_eval[mask]
        extra = len(te) == 0 or te[-1] != b
        if extra:
            te = np.append(te, b)  # to hand the end state of this piece to the next
        fun = (lambda t, y, f=n: plant.rhs(t, y, f(t))) if callable(n) else (lambda t, y, f=n: plant.rhs(t, y, f))
        sol = solve_ivp(fun, (a, b), x, method=method, rtol=rtol, atol=atol, t_eval=te)
        if not sol.success:
            raise RuntimeError(f"scipy {method} failed on [{a}, {b}]: {sol.message}")
        out[:, mask] = sol.y[:, :-1] if extra else sol.y
        x = sol.y[:, -1]
    return out


def reference_for(run: Run, t_eval=None, method="Radau", rtol=1e-9):
    """The scipy solution for the FMU run `run` (its parameters, pulse-step, initial state)."""
    plant = ChapterEyePlant(run.used)
    x0 = [run.start[k] for k in START_OUTPUTS]
    return solve_reference(plant, x0, pulse_step_of(run), run.t if t_eval is None else t_eval, method=method, rtol=rtol)


def zoh_rows(pulse_step, t_points):
    """The master's innervations (n1, n2) at the communication points t_points, to be held over each step: the
    pulse-step (onset, width, initial, pulse, step, slide, slide_tau) of pulse_step_of sampled
    right-continuously (the value just after t), the slide step + slide exp(-(t - t_off)/slide_tau) after the pulse,
    clipped to [0, 1] as the FMU does."""
    onset, width, initial, pulse, step, slide, slide_tau = pulse_step
    t_off = onset + width
    rows = []
    for t in t_points:
        if t < onset:
            n = initial
        elif t < t_off:
            n = pulse
        else:
            e = math.exp(-(t - t_off) / slide_tau) if slide_tau > 0 else 0.0
            n = [step[i] + slide[i] * e for i in range(2)]
        rows.append([min(max(float(x), 0.0), 1.0) for x in n])
    return rows
