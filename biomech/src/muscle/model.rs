//! The musculotendon model: the [`Muscle`] (its curves fitted once from the parameters), the right-hand
//! sides of both contraction models, the checks of inputs and states, the outputs. Apart: the parameters
//! (`params`), inputs, state and outputs (`signals`), the activation dynamics (`activation`), the
//! equilibrium (`equilibrium`), one communication step and its integrators (`step`).

use std::cell::Cell;

use differential_equations::ode::ODE;
use serde::{Deserialize, Serialize};

use super::curves::{
    generic_passive_force_length, generic_tendon, ActiveForceLength, ActiveForceLengthCurve, ExpLinearSpring, ForceVelocity,
    ForceVelocityCurve, TENDON_RUPTURE_STRAIN,
};
use super::MuscleError;
use crate::ode::{
    dopri5, integrate, integrate_across_kinks, integrate_hinted_with_jacobian, integrate_with_jacobian, OdeError, OdeMethod, OdeOptions,
    OdeStats,
};

/// Tolerance on excitation outside [0, 1] that is treated as rounding and clamped.
const U_TOL: f64 = 1e-9;
/// Tolerance on an activation state outside [0, 1] (solver round-off) that is clamped.
const A_TOL: f64 = 1e-6;

/// A musculotendon actuator: validated parameters and the curves fitted once from them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Muscle {
    params: MuscleParams,
    /// Generic tendon F~_t(eps) (2.1.4).
    tendon: ExpLinearSpring,
    /// Passive fibre force-length F~_pe(l~) (2.1.1 form).
    passive: ExpLinearSpring,
    fl: ActiveForceLengthCurve,
    fv: ForceVelocityCurve,
    /// v0 = l0/tau_c [m/s].
    v0: f64,
    /// Fibre width l_w = l0 sin(alpha0) [m] (constant: constant-volume fibre).
    l_w: f64,
    /// Minimum fibre length [m] and its projection on the tendon line [m].
    l_m_min: f64,
    x_min: f64,
    /// Shortest admissible path: l_ts + x_min [m].
    l_mt_min: f64,
    /// Normalised tendon force at the rupture strain.
    f_rupture: f64,
}

/// Everything the massless right-hand side computes (normalised where marked).
#[derive(Debug, Clone, Copy)]
struct MasslessEval {
    da: f64,
    /// dF~_t/dt [1/s].
    dft: f64,
    eps: f64,
    l_t: f64,
    l_m: f64,
    cos_a: f64,
    v_m: f64,
    /// Normalised passive fibre force.
    f_pe: f64,
}

/// Everything the with-mass right-hand side computes.
#[derive(Debug, Clone, Copy)]
struct MassEval {
    da: f64,
    /// d(l_m/l0)/dt and d(v_m/v0)/dt [1/s].
    dl: f64,
    dv: f64,
    eps: f64,
    l_t: f64,
    l_m: f64,
    cos_a: f64,
    /// Normalised tendon, active, passive (+ damping) forces.
    ft: f64,
    f_act: f64,
    f_pe: f64,
    /// dF~_t/dt (derived) [1/s].
    dft: f64,
}

fn param(name: &'static str, value: f64, ok: bool, why: &str) -> Result<(), MuscleError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(MuscleError::InvalidParameter { name, value, why: why.to_string() })
    }
}

impl Muscle {
    /// Validates the parameters and fits the curves.
    pub fn new(params: MuscleParams) -> Result<Self, MuscleError> {
        let p = &params;
        param("f0", p.f0, p.f0 > 0.0, "maximal isometric force must be positive [N]")?;
        param("l0", p.l0, p.l0 > 0.0, "optimal fibre length must be positive [m]")?;
        param("l_ts", p.l_ts, p.l_ts > 0.0, "tendon slack length must be positive [m]")?;
        param(
            "alpha0",
            p.alpha0,
            p.alpha0 >= 0.0 && p.alpha0 < std::f64::consts::FRAC_PI_2,
            "pennation angle at optimal length must be in [0, pi/2) rad",
        )?;
        param("tau_c", p.tau_c, p.tau_c > 0.0, "contraction time scale must be positive [s]")?;
        param("tau_act", p.tau_act, p.tau_act > 0.0, "activation time constant must be positive [s]")?;
        param("beta", p.beta, p.beta > 0.0 && p.beta < 1.0, "deactivation ratio must be in (0, 1) (chapter 2.1)")?;
        param(
            "cos_alpha_min",
            p.cos_alpha_min,
            p.cos_alpha_min > 0.0 && p.cos_alpha_min < 1.0,
            "minimum cos(pennation) must be in (0, 1)",
        )?;
        param(
            "cos_alpha_min",
            p.cos_alpha_min,
            p.cos_alpha_min < p.alpha0.cos(),
            "maximum pennation must exceed the pennation at optimal length",
        )?;
        let massless = p.contraction == Contraction::Massless;
        if massless {
            param(
                "a_min",
                p.a_min,
                p.a_min > 0.0 && p.a_min < 1.0,
                "the massless model divides by activation: the activation floor must be in (0, 1)",
            )?;
            param(
                "fl_min",
                p.fl_min,
                p.fl_min > 0.0 && p.fl_min <= 1.0,
                "the massless model divides by f_l: the force-length floor must be in (0, 1]",
            )?;
        } else {
            param("a_min", p.a_min, (0.0..1.0).contains(&p.a_min), "activation floor must be in [0, 1)")?;
            param("fl_min", p.fl_min, (0.0..=1.0).contains(&p.fl_min), "force-length floor must be in [0, 1]")?;
            param("mass", p.mass, p.mass > 0.0, "the with-mass model needs a positive fibre mass [kg]")?;
            param("b_m", p.b_m, p.b_m >= 0.0, "fibre damping must be non-negative [N s/m]")?;
        }
        param("rtol", p.rtol, p.rtol > 0.0 && p.rtol < 1.0, "relative tolerance must be in (0, 1)")?;
        param("atol", p.atol, p.atol > 0.0, "absolute tolerance must be positive")?;
        if p.max_steps == 0 {
            return Err(MuscleError::InvalidParameter { name: "max_steps", value: 0.0, why: "need at least one step".into() });
        }

        let fv = ForceVelocityCurve::new(p.force_velocity)?;
        let fl = ActiveForceLengthCurve::new(p.active_fl)?;
        let tendon = generic_tendon();
        let passive = generic_passive_force_length();
        let v0 = p.l0 / p.tau_c;
        let l_w = p.l0 * p.alpha0.sin();
        let sin_max = (1.0 - p.cos_alpha_min * p.cos_alpha_min).sqrt();
        let l_m_min = (l_w / sin_max).max(0.01 * p.l0);
        let x_min = (l_m_min * l_m_min - l_w * l_w).max(0.0).sqrt();
        let l_mt_min = p.l_ts + x_min;
        let f_rupture = tendon.force(TENDON_RUPTURE_STRAIN);
        Ok(Self { params, tendon, passive, fl, fv, v0, l_w, l_m_min, x_min, l_mt_min, f_rupture })
    }

    /// The parameters.
    pub fn params(&self) -> &MuscleParams {
        &self.params
    }

    /// Maximal shortening speed v0 = l0/tau_c [m/s].
    pub fn v0(&self) -> f64 {
        self.v0
    }

    /// Constant fibre width l_w = l0 sin(alpha0) [m].
    pub fn fibre_width(&self) -> f64 {
        self.l_w
    }

    /// Minimum fibre length (maximum pennation) [m].
    pub fn min_fibre_length(&self) -> f64 {
        self.l_m_min
    }

    /// Shortest admissible path length: slack tendon plus shortest fibre at maximum
    /// pennation [m].
    pub fn min_path_length(&self) -> f64 {
        self.l_mt_min
    }

    /// The generic tendon curve F~_t(eps).
    pub fn tendon_curve(&self) -> &ExpLinearSpring {
        &self.tendon
    }

    /// The passive fibre curve F~_pe(l~).
    pub fn passive_curve(&self) -> &ExpLinearSpring {
        &self.passive
    }

    /// The active force-length curve f_l(l~).
    pub fn active_force_length_curve(&self) -> &ActiveForceLengthCurve {
        &self.fl
    }

    /// The force-velocity curve f_v(v~).
    pub fn force_velocity_curve(&self) -> &ForceVelocityCurve {
        &self.fv
    }

    // ----------------------------------------------------------------------------------
    // Geometry
    // ----------------------------------------------------------------------------------

    /// Fibre from its projection x = l_m cos(alpha) on the line of the tendon:
    /// (l_m, cos alpha, at_min). Below the minimum projection the fibre is held at its
    /// minimum length and maximum pennation.
    #[inline]
    fn fibre_from_projection(&self, x: f64) -> (f64, f64, bool) {
        if x <= self.x_min {
            (self.l_m_min, self.x_min / self.l_m_min, true)
        } else {
            // sqrt(x^2 + l_w^2) rather than hypot (libm's hypot guards against overflow at a
            // cost of ~4x; it is only needed for |x| beyond ~1e150 m, never a muscle's).
            let l_m = if x < 1e150 { (x * x + self.l_w * self.l_w).sqrt() } else { x.hypot(self.l_w) };
            (l_m, x / l_m, false)
        }
    }

    /// Fibre from its length: (l_m held >= minimum, cos alpha, projection x).
    #[inline]
    fn fibre_from_length(&self, l_m: f64) -> (f64, f64, f64) {
        let l = l_m.max(self.l_m_min);
        let x = (l * l - self.l_w * self.l_w).max(0.0).sqrt();
        (l, x / l, x)
    }

    /// The massless right-hand side's switching functions at the state (a, F~_t) on path length `l_mt`
    /// ([`crate::ode::SwitchFn`]), all dimensionless: the right-hand side is smooth wherever none changes sign. The
    /// end of the tendon's toe (F~_c: its curvature jumps), the passive fibre curve's slack and toe end (x_s: its slope
    /// jumps; x_c), the fibre's shortest projection (x_min, over l0) and the activation floor a_eff = max(a, a_min)
    /// (crossed when u drops: a held at a_min is no crossing, `SWITCH_NOISE`). Left out on purpose: the slack tendon
    /// (F~_t = 0, where the rate is projected and the force clamped, so that the function is the integrator's
    /// overshoot, noise around 0: locating it cost 14x the right-hand sides on a path that slackens the tendon, for
    /// the same error), the clamps f_l >= fl_min and cos(alpha) >= cos_alpha_min (not reached by the benchmarks) and
    /// the curvature jump at v_m = 0 of the Hill force-velocity option (the default SIMM spline is C²). Without the
    /// force-velocity inverse, so cheaper than a right-hand side.
    fn massless_switches(&self, l_mt: f64, a: f64, ft: f64) -> [f64; 5] {
        let l_t = self.params.l_ts * (1.0 + self.tendon.length(ft.max(0.0)));
        let (l_m, _, _) = self.fibre_from_projection(l_mt - l_t);
        self.switches_of(l_mt, a, ft, l_t, l_m)
    }

    /// [`Self::massless_switches`] from the tendon and fibre lengths (those of an evaluation made at that state).
    fn switches_of(&self, l_mt: f64, a: f64, ft: f64, l_t: f64, l_m: f64) -> [f64; 5] {
        let p = &self.params;
        let ln = l_m / p.l0;
        [ft - self.tendon.f_c, ln - self.passive.x_s, ln - self.passive.x_c, (l_mt - l_t - self.x_min) / p.l0, a - p.a_min]
    }

    #[inline]
    fn a_eff(&self, a: f64) -> f64 {
        a.clamp(self.params.a_min, 1.0)
    }

    #[inline]
    fn fl_eff(&self, l_norm: f64) -> f64 {
        self.fl.eval(l_norm).max(self.params.fl_min)
    }

    // ----------------------------------------------------------------------------------
    // Right-hand sides (total functions: finite for every finite state; validity is
    // checked on accepted states)
    // ----------------------------------------------------------------------------------

    /// Massless model (2.2.8) with normalised tendon force `ft = F_t/F0`.
    ///
    /// Slack tendon: forces use max(F_t, 0), the tendon is then at slack length and the
    /// fibre takes up the rest of the path; F_t is kept >= 0 by projecting its rate:
    /// dF_t/dt = max(0, .) while F_t <= 0. At the minimum fibre length the fibre cannot
    /// shorten further (v_m >= 0 there).
    #[inline]
    fn massless_eval(&self, u: f64, l_mt: f64, v_mt: f64, a: f64, ft: f64) -> MasslessEval {
        let p = &self.params;
        let ftp = ft.max(0.0);
        let eps = self.tendon.length(ftp);
        let l_t = p.l_ts * (1.0 + eps);
        let (l_m, cos_a, at_min) = self.fibre_from_projection(l_mt - l_t);
        let ln = l_m / p.l0;
        let act = self.a_eff(a) * self.fl_eff(ln);
        let f_pe = self.passive.force(ln);
        let mut v_m = self.v0 * self.fv.inverse((ftp / cos_a - f_pe) / act);
        if at_min && v_m < 0.0 {
            v_m = 0.0;
        }
        let mut dft = self.tendon.stiffness_at_force(ftp) / p.l_ts * (v_mt - v_m / cos_a);
        if ft <= 0.0 && dft < 0.0 {
            dft = 0.0;
        }
        MasslessEval { da: activation_rate(u, a, p.tau_act, p.beta), dft, eps, l_t, l_m, cos_a, v_m, f_pe }
    }

    /// The massless model's Jacobian at the evaluation `e = massless_eval(u, l_mt, v_mt, a, ft)`:
    /// `J[r][c] = ∂(da/dt, dF~_t/dt)_r/∂(a, F~_t)_c` and the partial derivatives in time through the inputs,
    /// `du` = du/dt and `a_mt` = dv_mt/dt (dl_mt/dt = v_mt), all at the time of the evaluation (over a step with
    /// second rates du + d2u tau and a_mt + j tau: `MasslessOde::jacobian`). By the chain rule through the same pieces as
    /// (2.2.8) (tendon strain from F~_t, fibre projection x = l_mt − l_t, l_m = √(x² + l_w²), f_v⁻¹ with
    /// slope 1/f_v'), each clamp of the right-hand side taken as constant on its clamped side. Costs two
    /// spline evaluations (f_l and f_v with their slopes) and an exponential instead of the Rosenbrock
    /// methods' three further right-hand sides by finite differences (issue 11).
    fn massless_jacobian(
        &self,
        u: f64,
        du: f64,
        l_mt: f64,
        v_mt: f64,
        a_mt: f64,
        a: f64,
        ft: f64,
        e: &MasslessEval,
    ) -> ([[f64; 2]; 2], [f64; 2]) {
        let p = &self.params;
        let (tau, beta) = (p.tau_act, p.beta);
        let row_a = [-(beta + (1.0 - beta) * u) / tau, 0.0];
        let da_dt = (1.0 - (1.0 - beta) * a) / tau * du;
        // A slack tendon whose rate is projected to 0: the rate is constant there.
        if ft <= 0.0 && e.dft == 0.0 {
            return ([row_a, [0.0, 0.0]], [da_dt, 0.0]);
        }
        let ftp = ft.max(0.0);
        let t = &self.tendon;
        let k = t.stiffness_at_force(ftp);
        let dk = if ftp > 0.0 && ftp < t.f_c { t.k_e } else { 0.0 };
        let cos_a = e.cos_a;
        let at_min = l_mt - e.l_t <= self.x_min;
        // d(l~)/dx and d(cos alpha)/dx; both 0 with the fibre held at its minimum length.
        let (dln_dx, dcos_dx) = if at_min { (0.0, 0.0) } else { (cos_a / p.l0, (1.0 - cos_a * cos_a) / e.l_m) };
        let ln = e.l_m / p.l0;
        let a_eff = self.a_eff(a);
        let da_eff = if a > p.a_min && a < 1.0 { 1.0 } else { 0.0 };
        let (fl, dfl) = self.fl.eval_with_derivative(ln);
        let (fl_eff, dfl_eff) = if fl > p.fl_min { (fl, dfl) } else { (p.fl_min, 0.0) };
        let act = a_eff * fl_eff;
        // f_v's argument g and its partial derivatives (in F~_t with the geometry held, in x, in a)
        let g = (ftp / cos_a - e.f_pe) / act;
        let dg_df = 1.0 / (cos_a * act);
        let dg_dx = (-ftp / (cos_a * cos_a) * dcos_dx - self.passive.stiffness(ln) * dln_dx - g * a_eff * dfl_eff * dln_dx) / act;
        let dg_da = -g * da_eff * fl_eff / act;
        // dv_m/dg = v0/f_v'(v~); 0 where v_m is held at 0 (minimum length, not shortening)
        let dvm_dg = if at_min && e.v_m == 0.0 { 0.0 } else { self.v0 / self.fv.eval_with_derivative(e.v_m / self.v0).1 };
        // w = v_mt − v_m/cos(alpha): its partial derivatives
        let dw_dx = -dvm_dg * dg_dx / cos_a + e.v_m / (cos_a * cos_a) * dcos_dx;
        let dw_df = -dvm_dg * dg_df / cos_a;
        let dw_da = -dvm_dg * dg_da / cos_a;
        let w = v_mt - e.v_m / cos_a;
        let dx_df = -p.l_ts / k;
        let kl = k / p.l_ts;
        let dft_df = if ft > 0.0 { dk / p.l_ts * w + kl * (dw_df + dw_dx * dx_df) } else { 0.0 };
        ([row_a, [kl * dw_da, dft_df]], [da_dt, kl * (dw_dx * v_mt + a_mt)])
    }

    /// With-mass model (2.2.7) in normalised states `ln = l_m/l0`, `vn = v_m/v0`; the
    /// tendon force is algebraic, F_t = F0 F~_t((l_mt - l_m cos alpha)/l_ts - 1), which is
    /// exact where integrating (2.2.6) alongside would drift from the geometry.
    #[inline]
    fn mass_eval(&self, u: f64, l_mt: f64, v_mt: f64, a: f64, ln: f64, vn: f64) -> MassEval {
        let p = &self.params;
        let (l_m, cos_a, x) = self.fibre_from_length(ln * p.l0);
        let l_t = l_mt - x;
        let eps = l_t / p.l_ts - 1.0;
        let ft = self.tendon.force(eps);
        let lnn = l_m / p.l0;
        let f_act = self.a_eff(a) * self.fl_eff(lnn) * self.fv.eval(vn);
        let v_m = vn * self.v0;
        let f_pe = self.passive.force(lnn) + p.b_m * v_m / p.f0;
        let tan2 = (1.0 - cos_a * cos_a) / (cos_a * cos_a);
        let acc = p.f0 * (ft * cos_a - cos_a * cos_a * (f_act + f_pe)) / p.mass + v_m * v_m * tan2 / l_m;
        let dft = self.tendon.stiffness(eps) / p.l_ts * (v_mt - v_m / cos_a);
        MassEval {
            da: activation_rate(u, a, p.tau_act, p.beta),
            dl: vn / p.tau_c,
            dv: acc / self.v0,
            eps,
            l_t,
            l_m,
            cos_a,
            ft,
            f_act,
            f_pe,
            dft,
        }
    }

    // ----------------------------------------------------------------------------------
    // Validation
    // ----------------------------------------------------------------------------------

    /// Checks inputs; returns the excitation clamped to [0, 1] (within 1e-9).
    fn check_inputs(&self, inputs: &MuscleInputs) -> Result<f64, MuscleError> {
        let MuscleInputs { u, l_mt, v_mt } = *inputs;
        if !u.is_finite() || !(-U_TOL..=1.0 + U_TOL).contains(&u) {
            return Err(MuscleError::InvalidInput { name: "u", value: u, why: "excitation must be a finite number in [0, 1]".into() });
        }
        if !l_mt.is_finite() {
            return Err(MuscleError::InvalidInput { name: "l_mt", value: l_mt, why: "path length must be finite [m]".into() });
        }
        if !v_mt.is_finite() {
            return Err(MuscleError::InvalidInput { name: "v_mt", value: v_mt, why: "path speed must be finite [m/s]".into() });
        }
        self.check_path(l_mt)?;
        Ok(u.clamp(0.0, 1.0))
    }

    fn check_path(&self, l_mt: f64) -> Result<(), MuscleError> {
        if l_mt < self.l_mt_min {
            Err(MuscleError::PathTooShort { l_mt, min_l_mt: self.l_mt_min })
        } else {
            Ok(())
        }
    }

    fn check_activation(a: f64) -> Result<f64, MuscleError> {
        if !a.is_finite() || !(-A_TOL..=1.0 + A_TOL).contains(&a) {
            return Err(MuscleError::InvalidInput { name: "a", value: a, why: "activation must be a finite number in [0, 1]".into() });
        }
        Ok(a.clamp(0.0, 1.0))
    }

    /// Checks a state for the current model; returns the normalised state vector
    /// (massless: [a, F_t/F0, -]; with mass: [a, l_m/l0, v_m/v0]).
    fn check_state(&self, s: &MuscleState) -> Result<[f64; 3], MuscleError> {
        let a = Self::check_activation(s.a)?;
        let p = &self.params;
        match p.contraction {
            Contraction::Massless => {
                if !s.f_t.is_finite() {
                    return Err(MuscleError::InvalidInput { name: "f_t", value: s.f_t, why: "tendon force must be finite [N]".into() });
                }
                let ft = s.f_t / p.f0;
                let eps = self.tendon.length(ft.max(0.0));
                if eps >= TENDON_RUPTURE_STRAIN {
                    return Err(MuscleError::TendonRupture { strain: eps });
                }
                Ok([a, ft, 0.0])
            }
            Contraction::WithMass => {
                if !(s.l_m.is_finite() && s.l_m > 0.0) {
                    return Err(MuscleError::InvalidInput {
                        name: "l_m",
                        value: s.l_m,
                        why: "fibre length must be finite and positive [m]".into(),
                    });
                }
                if !s.v_m.is_finite() {
                    return Err(MuscleError::InvalidInput { name: "v_m", value: s.v_m, why: "fibre velocity must be finite [m/s]".into() });
                }
                Ok([a, s.l_m / p.l0, s.v_m / self.v0])
            }
        }
    }

    /// The consistent full state from a normalised state vector (fills derived fields) and
    /// checks its physical validity (tendon rupture, minimum fibre length).
    ///
    /// `last` is the right-hand side the integrator evaluated last, at (path length, state):
    /// it is reused when it was at this state and path length (the explicit and Radau
    /// methods both evaluate the derivative at the accepted end point), saving an evaluation.
    fn complete_state(&self, y: [f64; 3], u: f64, l_mt: f64, v_mt: f64, last: Option<LastEval>) -> Result<MuscleState, MuscleError> {
        if !y.iter().all(|v| v.is_finite()) {
            return Err(MuscleError::NonFiniteState { why: format!("state became non-finite: {y:?}") });
        }
        let p = &self.params;
        let a = y[0].clamp(0.0, 1.0);
        // The integrator's path length at t + h is l_mt0 + v_mt ((t + h) - t), which may
        // differ from l_mt = l_mt0 + v_mt h in the last bits.
        let same_path = |l: f64| (l - l_mt).abs() <= 4.0 * f64::EPSILON * l_mt.abs();
        match p.contraction {
            Contraction::Massless => {
                let ft = y[1].max(0.0);
                let e = match last {
                    Some(LastEval::Massless(l, z, e)) if same_path(l) && z == [a, ft] => e,
                    _ => self.massless_eval(u, l_mt, v_mt, a, ft),
                };
                if e.eps >= TENDON_RUPTURE_STRAIN {
                    return Err(MuscleError::TendonRupture { strain: e.eps });
                }
                Ok(MuscleState { a, f_t: ft * p.f0, l_m: e.l_m, v_m: e.v_m, l_mt })
            }
            Contraction::WithMass => {
                let e = match last {
                    Some(LastEval::Mass(l, z, e)) if same_path(l) && z == [a, y[1], y[2]] => e,
                    _ => self.mass_eval(u, l_mt, v_mt, a, y[1], y[2]),
                };
                if e.eps >= TENDON_RUPTURE_STRAIN {
                    return Err(MuscleError::TendonRupture { strain: e.eps });
                }
                let l_m = y[1] * p.l0;
                if l_m < self.l_m_min * (1.0 - 1e-9) {
                    return Err(MuscleError::NonFiniteState {
                        why: format!("fibre length {l_m} m fell below its minimum {} m (maximum pennation)", self.l_m_min),
                    });
                }
                Ok(MuscleState { a, f_t: e.ft * p.f0, l_m, v_m: y[2] * self.v0, l_mt })
            }
        }
    }

    // ----------------------------------------------------------------------------------
    // Public physics
    // ----------------------------------------------------------------------------------

    /// Time derivatives of the state at the given inputs (validated). For models that
    /// integrate muscles inside their own ODE (ocular, gait).
    pub fn derivatives(&self, state: &MuscleState, inputs: &MuscleInputs) -> Result<MuscleDerivatives, MuscleError> {
        let u = self.check_inputs(inputs)?;
        let y = self.check_state(state)?;
        Ok(self.derivatives_unchecked(state, u, inputs.l_mt, inputs.v_mt, y))
    }

    /// Time derivatives without validation, for a model that integrates muscles inside its own
    /// ODE: finite for every finite state and input (an integrator's trial stage may probe a
    /// state outside the physical range, e.g. past tendon rupture, and must get a finite rate
    /// there so it can reject the step). Check accepted states with [`Self::derivatives`].
    pub fn derivatives_total(&self, state: &MuscleState, inputs: &MuscleInputs) -> MuscleDerivatives {
        let p = &self.params;
        let a = state.a.clamp(0.0, 1.0);
        let y = match p.contraction {
            Contraction::Massless => [a, state.f_t / p.f0, 0.0],
            Contraction::WithMass => [a, state.l_m / p.l0, state.v_m / self.v0],
        };
        self.derivatives_unchecked(state, inputs.u.clamp(0.0, 1.0), inputs.l_mt, inputs.v_mt, y)
    }

    fn derivatives_unchecked(&self, _s: &MuscleState, u: f64, l_mt: f64, v_mt: f64, y: [f64; 3]) -> MuscleDerivatives {
        let p = &self.params;
        match p.contraction {
            Contraction::Massless => {
                let e = self.massless_eval(u, l_mt, v_mt, y[0], y[1]);
                MuscleDerivatives { da: e.da, df_t: e.dft * p.f0, dl_m: e.v_m, dv_m: 0.0 }
            }
            Contraction::WithMass => {
                let e = self.mass_eval(u, l_mt, v_mt, y[0], y[1], y[2]);
                MuscleDerivatives { da: e.da, df_t: e.dft * p.f0, dl_m: e.dl * p.l0, dv_m: e.dv * self.v0 }
            }
        }
    }

    /// The state moved to the path length `l_mt` with the fibre held: the path's change goes
    /// into the tendon. A massless fibre shortens and lengthens at a finite speed (f_v⁻¹ is
    /// finite), so its length is continuous in time and a path length that differs from the one
    /// the state was computed for (a master's input at a communication point, against the
    /// extrapolation of the last step) must be taken up by the tendon. Without this the error of
    /// the linear extrapolation over each step would go into the fibre and accumulate in F_t
    /// (first order in the step size); with it F_t is second order. With fibre mass the tendon
    /// force is algebraic in l_mt and nothing needs doing.
    pub fn conform(&self, state: &MuscleState, l_mt: f64) -> Result<MuscleState, MuscleError> {
        let p = &self.params;
        if p.contraction == Contraction::WithMass || state.l_mt == l_mt {
            return Ok(*state);
        }
        if !(state.f_t.is_finite() && state.l_mt.is_finite() && l_mt.is_finite()) {
            return Err(MuscleError::InvalidInput {
                name: "f_t",
                value: state.f_t,
                why: format!("tendon force and path lengths ({} m, {l_mt} m) must be finite", state.l_mt),
            });
        }
        // The fibre's projection on the tendon line at the state's own path length, held.
        let x = state.l_mt - p.l_ts * (1.0 + self.tendon.length((state.f_t / p.f0).max(0.0)));
        let eps = (l_mt - x) / p.l_ts - 1.0;
        if eps >= TENDON_RUPTURE_STRAIN {
            return Err(MuscleError::TendonRupture { strain: eps });
        }
        Ok(MuscleState { f_t: self.tendon.force(eps) * p.f0, l_mt, ..*state })
    }

    /// Outputs of a state at the given inputs (the state first conformed to `inputs.l_mt`,
    /// see [`Self::conform`]).
    pub fn outputs(&self, state: &MuscleState, inputs: &MuscleInputs) -> Result<MuscleOutputs, MuscleError> {
        let u = self.check_inputs(inputs)?;
        let state = &self.conform(state, inputs.l_mt)?;
        let y = self.check_state(state)?;
        let p = &self.params;
        let (l_mt, v_mt) = (inputs.l_mt, inputs.v_mt);
        Ok(match p.contraction {
            Contraction::Massless => {
                let e = self.massless_eval(u, l_mt, v_mt, y[0], y[1]);
                let ft = y[1].max(0.0);
                // Active force from the same curves the dynamics used:
                // a_eff f_l,eff f_v(v~) = F~_t/cos(alpha) - F~_pe except at the limits.
                let act = self.a_eff(y[0]) * self.fl_eff(e.l_m / p.l0) * self.fv.eval(e.v_m / self.v0);
                MuscleOutputs {
                    f_t: ft * p.f0,
                    a: y[0],
                    l_m: e.l_m,
                    v_m: e.v_m,
                    alpha: e.cos_a.clamp(-1.0, 1.0).acos(),
                    l_t: e.l_t,
                    tendon_strain: e.eps,
                    f_t_norm: ft,
                    f_active: act * p.f0,
                    f_passive: e.f_pe * p.f0,
                }
            }
            Contraction::WithMass => {
                let e = self.mass_eval(u, l_mt, v_mt, y[0], y[1], y[2]);
                MuscleOutputs {
                    f_t: e.ft * p.f0,
                    a: y[0],
                    l_m: e.l_m,
                    v_m: y[2] * self.v0,
                    alpha: e.cos_a.clamp(-1.0, 1.0).acos(),
                    l_t: e.l_t,
                    tendon_strain: e.eps.max(0.0),
                    f_t_norm: e.ft,
                    f_active: e.f_act * p.f0,
                    f_passive: e.f_pe * p.f0,
                }
            }
        })
    }
}

mod activation;
mod equilibrium;
mod inverse;
mod params;
mod signals;
mod step;
pub use activation::{activation_rate, excitation_for_activation, excitation_for_activation_rate, steady_activation};
pub use inverse::InverseSample;
pub use params::{Contraction, MuscleParams};
pub use signals::{InputRates, MuscleDerivatives, MuscleInputs, MuscleOutputs, MuscleState, SecondRates, StepInputs};
use step::LastEval;

#[cfg(test)]
mod tests;
