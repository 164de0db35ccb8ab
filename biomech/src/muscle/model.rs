//! The musculotendon model: parameters, state, right-hand sides of both contraction models,
//! static equilibrium, one communication step, outputs.

use std::cell::Cell;

use differential_equations::ode::ODE;
use serde::{Deserialize, Serialize};

use super::curves::{
    generic_passive_force_length, generic_tendon, ActiveForceLength, ActiveForceLengthCurve, ExpLinearSpring, ForceVelocity,
    ForceVelocityCurve, TENDON_RUPTURE_STRAIN,
};
use super::MuscleError;
use crate::ode::{integrate, OdeError, OdeMethod, OdeOptions, OdeStats};

/// Tolerance on excitation outside [0, 1] that is treated as rounding and clamped.
const U_TOL: f64 = 1e-9;
/// Tolerance on an activation state outside [0, 1] (solver round-off) that is clamped.
const A_TOL: f64 = 1e-6;

/// Contraction model (chapter 2.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Contraction {
    /// Eq. (2.2.8): no fibre mass, states (a, F_t); the fibre velocity follows from the
    /// inverse force-velocity curve. Fibre damping B_m is neglected, as the chapter does
    /// ("if it is assumed that the passive muscle viscosity effect is small").
    Massless,
    /// Eq. (2.2.7): fibre mass M_m, states (a, l_m, v_m); uses the forward force-velocity
    /// curve, so it has no singularity at zero activation. Stiff (small mass, stiff tendon).
    WithMass,
}

/// Parameters of one musculotendon actuator. SI units.
///
/// `Default` is the generic muscle of the Millard et al. (2013) benchmark
/// (REFERENCE-DATA.md section 1): F0 = 1 N, l0 = 0.02 m, alpha0 = 30 deg, l_ts = 0.20 m,
/// tau_c = 0.1 s (v0 = 10 l0/s); see the field docs for the sources of the others.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MuscleParams {
    /// Maximal isometric force F0 [N].
    pub f0: f64,
    /// Optimal fibre length l0 [m].
    pub l0: f64,
    /// Pennation angle at optimal fibre length alpha0 [rad], in [0, pi/2).
    pub alpha0: f64,
    /// Tendon slack length l_ts [m].
    pub l_ts: f64,
    /// Contraction time scale tau_c [s]: v0 = l0/tau_c is the maximal shortening speed.
    /// Default 0.1 s (chapter; OpenSim Schutte1993 `time_scale`).
    pub tau_c: f64,
    /// Activation time constant tau_act [s] of (2.1). Default 0.010957 s = tau_c/(7.667 +
    /// 1.46): Schutte (1993)'s da/dt = (u - a)(7.667 u + 1.46)/tau_c has at u = 1 the rate
    /// 9.127/tau_c, which the chapter's form gives as 1/tau_act (~11 ms activation).
    pub tau_act: f64,
    /// Deactivation ratio beta of (2.1), 0 < beta < 1: deactivation time constant is
    /// tau_act/beta. Default 1.46/9.127 = 0.15997, so tau_act/beta = tau_c/1.46 = 68.5 ms,
    /// Schutte's rate at u = 0.
    pub beta: f64,
    /// Fibre mass M_m [kg] (with-mass model only). Default 7.07e-5 kg = density 1060 kg/m^3
    /// (Mendez & Keys 1960) x PCSA (F0/sigma0 with specific tension sigma0 = 0.3 MPa, middle
    /// of the 0.25-0.35 MPa range) x l0. See [`MuscleParams::default_mass`].
    pub mass: f64,
    /// Fibre damping B_m [N s/m] (with-mass model only). Default 0.5 N s/m = 0.1 F0/v0, the
    /// normalised fibre damping 0.1 of Millard et al. (2013)'s damped equilibrium model.
    pub b_m: f64,
    /// Activation floor a_min: the contractile element sees max(a, a_min). Default 0.01 as
    /// OpenSim's Thelen2003Muscle `minimum_activation` (REFERENCE-DATA.md). Must be > 0 for
    /// the massless model (the argument of f_v^-1 is divided by a). The with-mass model does
    /// not need it but applies it too, like `fl_min`, so that both describe the same muscle
    /// (at a = 0 both carry a_min F0 f_l f_v of active force); 0 drops it there.
    pub a_min: f64,
    /// Floor of the active force-length value: the contractile element sees
    /// max(f_l, fl_min). Default 0.1, the default `minimum_value` of OpenSim's
    /// ActiveForceLengthCurve (Millard 2012), there chosen for the same singularity of
    /// equilibrium models. Must be > 0 for the massless model; applied to both models so
    /// they describe the same muscle (set 0 for the with-mass model to drop it).
    pub fl_min: f64,
    /// Minimum cos(alpha) (maximum pennation), in (0, 1). Default 0.1 (alpha_max = 84.3
    /// deg) as OpenSim's fixed-width pennation model. Gives the minimum fibre length
    /// l_w/sin(alpha_max) (at least 0.01 l0 for parallel fibres).
    pub cos_alpha_min: f64,
    /// Active force-length curve.
    pub active_fl: ActiveForceLength,
    /// Force-velocity curve.
    pub force_velocity: ForceVelocity,
    /// Contraction model.
    pub contraction: Contraction,
    /// Integration method; `None` chooses per step (Radau5 for the with-mass model, Dopri5
    /// or Radau5 by a stiffness estimate for the massless one; see `Muscle::choose_method`).
    pub method: Option<OdeMethod>,
    /// Relative tolerance of the integrator. Default 1e-6.
    pub rtol: f64,
    /// Absolute tolerance on the normalised states (a, F_t/F0, l_m/l0, v_m/v0). Default 1e-8.
    pub atol: f64,
    /// Maximum integrator steps per `advance`. Default 100 000.
    pub max_steps: usize,
}

impl MuscleParams {
    /// Fibre mass from density 1060 kg/m^3 x PCSA (F0/0.3 MPa) x l0 [kg].
    pub fn default_mass(f0: f64, l0: f64) -> f64 {
        1060.0 * (f0 / 0.3e6) * l0
    }

    /// Fibre damping 0.1 F0/v0 (Millard et al. 2013) [N s/m].
    pub fn default_damping(f0: f64, l0: f64, tau_c: f64) -> f64 {
        0.1 * f0 / (l0 / tau_c)
    }
}

impl Default for MuscleParams {
    fn default() -> Self {
        let (f0, l0, tau_c) = (1.0, 0.02, 0.1);
        let schutte_rate = 7.667 + 1.46;
        Self {
            f0,
            l0,
            alpha0: 30f64.to_radians(),
            l_ts: 0.20,
            tau_c,
            tau_act: tau_c / schutte_rate,
            beta: 1.46 / schutte_rate,
            mass: Self::default_mass(f0, l0),
            b_m: Self::default_damping(f0, l0, tau_c),
            a_min: 0.01,
            fl_min: 0.1,
            cos_alpha_min: 0.1,
            active_fl: ActiveForceLength::Spline,
            force_velocity: ForceVelocity::Spline,
            contraction: Contraction::Massless,
            method: None,
            rtol: 1e-6,
            atol: 1e-8,
            max_steps: 100_000,
        }
    }
}

/// Inputs, held over a communication step: excitation u in [0, 1], path length l_mt [m] and
/// path lengthening speed v_mt [m/s] at the step's start; l_mt is extrapolated with v_mt.
/// [`InputRates`] make them change over the step instead.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MuscleInputs {
    pub u: f64,
    pub l_mt: f64,
    pub v_mt: f64,
}

/// How the inputs change over a communication step (a co-simulation master's input derivatives, FMI
/// 2.0 `fmi2SetRealInputDerivatives`): with tau = t - t_n, the excitation is u + du tau (clamped to
/// [0, 1]) and the path is the quadratic l_mt + v_mt tau + a_mt tau^2/2 with speed v_mt + a_mt tau,
/// consistent with each other. Zero (the default) is what [`Muscle::advance`] does: u held, the path
/// extrapolated linearly with v_mt held, bit for bit.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct InputRates {
    /// du/dt [1/s].
    pub du: f64,
    /// d(v_mt)/dt, the path's acceleration [m/s^2].
    pub a_mt: f64,
}

impl MuscleInputs {
    /// The inputs at `tau` into a step over which they change at `rates` (for zero rates the
    /// expressions of before rates existed, so that nothing changes in the last bit).
    #[inline]
    pub fn at(&self, rates: &InputRates, tau: f64) -> MuscleInputs {
        let u = if rates.du == 0.0 { self.u } else { (self.u + rates.du * tau).clamp(0.0, 1.0) };
        if rates.a_mt == 0.0 {
            MuscleInputs { u, l_mt: self.l_mt + self.v_mt * tau, v_mt: self.v_mt }
        } else {
            MuscleInputs { u, l_mt: self.l_mt + (self.v_mt + 0.5 * rates.a_mt * tau) * tau, v_mt: self.v_mt + rates.a_mt * tau }
        }
    }
}

/// State of one actuator. All four fields are always kept consistent by this module:
/// - massless: the states are `a` and `f_t`; `l_m`, `v_m` are derived (refreshed by
///   `equilibrium` and `advance`, ignored on input);
/// - with mass: the states are `a`, `l_m`, `v_m`; `f_t` is derived (ignored on input).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MuscleState {
    /// Activation a [-], in [0, 1].
    pub a: f64,
    /// Tendon force F_t [N].
    pub f_t: f64,
    /// Fibre length l_m [m].
    pub l_m: f64,
    /// Fibre velocity v_m [m/s], lengthening positive.
    pub v_m: f64,
    /// The path length l_mt [m] this state was computed for (see [`Muscle::conform`]).
    pub l_mt: f64,
}

/// Time derivatives of a [`MuscleState`]: `da` [1/s], `df_t` [N/s], `dl_m` [m/s],
/// `dv_m` [m/s^2]. For the massless model `dl_m = v_m` (derived) and `dv_m = 0` (not
/// defined by the model); for the with-mass model `df_t = K_t (v_mt - v_m/cos alpha)`
/// (derived).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MuscleDerivatives {
    pub da: f64,
    pub df_t: f64,
    pub dl_m: f64,
    pub dv_m: f64,
}

/// Outputs computed from a state and the inputs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MuscleOutputs {
    /// Tendon force F_t [N] (>= 0).
    pub f_t: f64,
    /// Activation a [-] (the state; the contractile element uses max(a, a_min)).
    pub a: f64,
    /// Fibre length l_m [m].
    pub l_m: f64,
    /// Fibre velocity v_m [m/s], lengthening positive.
    pub v_m: f64,
    /// Pennation angle alpha [rad].
    pub alpha: f64,
    /// Tendon length l_t [m].
    pub l_t: f64,
    /// Tendon strain eps = (l_t - l_ts)/l_ts [-] (0 when slack).
    pub tendon_strain: f64,
    /// F_t/F0 [-].
    pub f_t_norm: f64,
    /// Active fibre force F0 max(a, a_min) max(f_l, fl_min) f_v [N].
    pub f_active: f64,
    /// Passive fibre force F_pe (+ B_m v_m for the with-mass model) [N].
    pub f_passive: f64,
}

/// The chapter's activation dynamics (2.1): da/dt = [u - (beta + (1 - beta) u) a]/tau_act.
#[inline]
pub fn activation_rate(u: f64, a: f64, tau_act: f64, beta: f64) -> f64 {
    (u - (beta + (1.0 - beta) * u) * a) / tau_act
}

/// The excitation that makes the activation change at `da_dt` from `a` under (2.1):
/// u (1 - (1 - beta) a) = tau_act da/dt + beta a. Not clamped: the caller decides what an
/// excitation outside [0, 1] means (an unreachable rate).
pub fn excitation_for_activation_rate(a: f64, da_dt: f64, tau_act: f64, beta: f64) -> f64 {
    (tau_act * da_dt + beta * a) / (1.0 - (1.0 - beta) * a)
}

/// The steady-state activation of a constant excitation `u` under (2.1): da/dt = 0 at
/// a_ss = u/(beta + (1 - beta) u).
pub fn steady_activation(u: f64, beta: f64) -> f64 {
    u / (beta + (1.0 - beta) * u)
}

/// The constant excitation whose steady-state activation is `a` under (2.1):
/// a_ss = u/(beta + (1 - beta) u)  <=>  u = a beta/(1 - a (1 - beta)).
pub fn excitation_for_activation(a: f64, beta: f64) -> f64 {
    a * beta / (1.0 - a * (1.0 - beta))
}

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

    /// Integration method for a step of length `h` from normalised state `y`.
    ///
    /// `params.method = Some(m)` forces `m`. Otherwise (automatic):
    /// - with mass: Radau5 always. The fibre has a fast eigenvalue
    ///   ~ -(B_m + F0 a f_l f_v'/v0) cos^2(alpha)/M_m, ~ -1e5..-1e6 1/s for the default muscle,
    ///   next to the slow tendon one: stiff; Radau5 is L-stable, order 5, and for 3 states
    ///   its dense linear algebra costs little.
    /// - massless: the eigenvalue of dF_t/dt, ~ -K_t v0/(l_ts cos^2 a f_l f_v'), is modest at
    ///   high activation but reaches ~ -1e5 1/s at a = a_min on the eccentric plateau of
    ///   the SIMM curve. It is estimated from that formula at the step's start, together
    ///   with the activation rate; if |lambda| h <= 1 (well inside the stability interval
    ///   of Dormand-Prince 5(4), about [-3.3, 0], so one or two steps suffice) the explicit
    ///   Dopri5 is used (cheapest: no Jacobian, no LU), otherwise Radau5.
    ///   Not the Rosenbrock method Ros3, which the OpenSim sets use for their stiff steps
    ///   (issue 11, measured on the Millard benchmark at a = a_min): here it takes ~16
    ///   right-hand sides per 1 ms step against Radau5's ~14 and, although ~30 % fewer
    ///   instructions (no Newton iteration, no heap matrices), 3-10 % more wall time at 1 and 5
    ///   ms steps: this model's right-hand side (spline inverse of f_v) is dear, so the count of
    ///   evaluations decides. (The OpenSim sets' right-hand side is several times cheaper, and
    ///   there Ros3 is 1.2-2.9x faster.) Why a = a_min costs more than high activations at all: each
    ///   communication point moves the path (the master's l_mt against the extrapolated one),
    ///   `conform` puts that into the tendon force, and the stiff fibre relaxes it in ~0.1-0.3
    ///   ms, a transient an honest error estimate resolves with 2-3 steps.
    ///
    /// For the massless model it also returns the right-hand side at the step's start that
    /// the estimate needed, so that the integrator's first evaluation reuses it.
    fn choose_method(&self, u: f64, l_mt: f64, v_mt: f64, y: [f64; 3], h: f64) -> (OdeMethod, Option<MasslessEval>) {
        let p = &self.params;
        match p.contraction {
            Contraction::WithMass => (p.method.unwrap_or(OdeMethod::Radau5), None),
            Contraction::Massless => {
                let e = self.massless_eval(u, l_mt, v_mt, y[0], y[1]);
                if let Some(m) = p.method {
                    return (m, Some(e));
                }
                let lam_f = self.massless_stiffness(&e, y[0], y[1]);
                let lam_a = (p.beta + (1.0 - p.beta) * u) / p.tau_act;
                if lam_f.is_finite() && lam_f.max(lam_a) * h <= 1.0 {
                    (OdeMethod::Dopri5, Some(e))
                } else {
                    (OdeMethod::Radau5, Some(e))
                }
            }
        }
    }

    /// |d(dF~_t/dt)/dF~_t| of the massless model, from the dominant term
    /// K~_t v0/(l_ts cos^2(alpha) a f_l f_v'(v~)) (geometry terms neglected), from the
    /// right-hand side `e` at (a, ft).
    fn massless_stiffness(&self, e: &MasslessEval, a: f64, ft: f64) -> f64 {
        let p = &self.params;
        let (_, dfv) = self.fv.eval_with_derivative(e.v_m / self.v0);
        let act = self.a_eff(a) * self.fl_eff(e.l_m / p.l0);
        self.tendon.stiffness_at_force(ft.max(0.0)) * self.v0 / (p.l_ts * e.cos_a * e.cos_a * act * dfv)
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

    /// Static equilibrium at activation `a`, path length and speed: the state in which fibre
    /// and tendon forces balance.
    ///
    /// The path speed is split by the rigid-tendon partition v_m = v_mt cos(alpha) (the
    /// fibre takes all of the path's motion; from l_m^2 = x^2 + l_w^2, dl_m/dt = cos(alpha)
    /// dx/dt). Then the tendon length rate v_mt - v_m/cos(alpha) is zero, so for the
    /// massless model dF_t/dt = 0 exactly, and for the with-mass model l''_m = 0 exactly;
    /// at v_mt = 0 this is exact static equilibrium.
    ///
    /// Unknown F~_t in [0, F~_t(rupture)]: the residual F~_t - cos(alpha) F~_fibre (with
    /// mass: plus the inertial term) is scanned on a grid for the first sign change from
    /// below, then refined to round-off by the crate's root finder ([`crate::roots`]). A non-positive residual at
    /// zero force means the fibre pushes (shortening faster than v0): the tendon is slack,
    /// F_t = 0. No sign change up to rupture is an error.
    pub fn equilibrium(&self, a: f64, inputs: &MuscleInputs) -> Result<MuscleState, MuscleError> {
        let u = self.check_inputs(inputs)?;
        let a = Self::check_activation(a)?;
        let p = &self.params;
        let (l_mt, v_mt) = (inputs.l_mt, inputs.v_mt);
        let with_mass = p.contraction == Contraction::WithMass;
        let a_eff = self.a_eff(a);
        // Residual in F~_t and the fibre it implies.
        let resid = |ft: f64| -> (f64, f64, f64) {
            let eps = self.tendon.length(ft);
            let x = l_mt - p.l_ts * (1.0 + eps);
            let (l_m, cos_a, _) = self.fibre_from_projection(x);
            let v_m = v_mt * cos_a;
            let ln = l_m / p.l0;
            let mut fm = a_eff * self.fl_eff(ln) * self.fv.eval(v_m / self.v0) + self.passive.force(ln);
            let mut r = ft - cos_a * fm;
            if with_mass {
                fm += p.b_m * v_m / p.f0;
                let tan2 = (1.0 - cos_a * cos_a) / (cos_a * cos_a);
                r = ft - cos_a * fm + p.mass * v_m * v_m * tan2 / (l_m * cos_a * p.f0);
            }
            (r, l_m, v_m)
        };
        let ft_max = self.f_rupture * (1.0 - 1e-12);
        let (r0, _, _) = resid(0.0);
        let ft = if r0 >= 0.0 {
            0.0
        } else {
            const N: usize = 200;
            let mut lo = (0.0, r0);
            let mut bracket = None;
            for i in 1..=N {
                let f = ft_max * i as f64 / N as f64;
                let (r, _, _) = resid(f);
                if !r.is_finite() {
                    return Err(MuscleError::NoEquilibrium { why: format!("non-finite force balance at F_t/F0 = {f}") });
                }
                if r >= 0.0 {
                    bracket = Some((lo, (f, r)));
                    break;
                }
                lo = (f, r);
            }
            let Some(((a0, ra), (b0, rb))) = bracket else {
                return Err(MuscleError::NoEquilibrium {
                    why: format!(
                        "the fibre force exceeds the tendon force up to the rupture strain 0.1 \
                         (F_t = {} N) at l_mt = {l_mt} m, v_mt = {v_mt} m/s, a = {a}",
                        self.f_rupture * p.f0
                    ),
                });
            };
            crate::roots::to_round_off(|f| resid(f).0, a0, b0, ra, rb)
        };
        let (_, l_m, v_m) = resid(ft);
        match p.contraction {
            Contraction::Massless => {
                let e = self.massless_eval(u, l_mt, v_mt, a, ft);
                if e.eps >= TENDON_RUPTURE_STRAIN {
                    return Err(MuscleError::TendonRupture { strain: e.eps });
                }
                Ok(MuscleState { a, f_t: ft * p.f0, l_m: e.l_m, v_m: e.v_m, l_mt })
            }
            Contraction::WithMass => Ok(MuscleState { a, f_t: ft * p.f0, l_m, v_m, l_mt }),
        }
    }

    /// Integrates one communication step from `t` to `t + h` with the excitation held and
    /// the path length extrapolated linearly, l_mt(tau) = l_mt + v_mt (tau - t). On error the
    /// state is left unchanged.
    pub fn advance(&self, state: &mut MuscleState, t: f64, h: f64, inputs: &MuscleInputs) -> Result<(), MuscleError> {
        self.advance_with_stats(state, t, h, inputs).map(|_| ())
    }

    /// [`Self::advance`] with inputs that change over the step at `rates` ([`InputRates`]: the
    /// excitation linear, the path quadratic). Zero rates are [`Self::advance`] exactly.
    pub fn advance_interpolated(
        &self,
        state: &mut MuscleState,
        t: f64,
        h: f64,
        inputs: &MuscleInputs,
        rates: &InputRates,
    ) -> Result<(), MuscleError> {
        self.advance_with_rates(state, t, h, inputs, rates).map(|_| ())
    }

    /// [`Self::advance`], returning the integrator's method and statistics (for benchmarks).
    pub fn advance_with_stats(
        &self,
        state: &mut MuscleState,
        t: f64,
        h: f64,
        inputs: &MuscleInputs,
    ) -> Result<(OdeMethod, OdeStats), MuscleError> {
        self.advance_with_rates(state, t, h, inputs, &InputRates::default())
    }

    fn advance_with_rates(
        &self,
        state: &mut MuscleState,
        t: f64,
        h: f64,
        inputs: &MuscleInputs,
        rates: &InputRates,
    ) -> Result<(OdeMethod, OdeStats), MuscleError> {
        if !t.is_finite() {
            return Err(MuscleError::InvalidInput { name: "t", value: t, why: "time must be finite [s]".into() });
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(MuscleError::InvalidInput { name: "h", value: h, why: "step size must be positive and finite [s]".into() });
        }
        let u = self.check_inputs(inputs)?;
        if !(rates.du.is_finite() && rates.a_mt.is_finite()) {
            let (name, value) = if rates.du.is_finite() { ("a_mt", rates.a_mt) } else { ("du", rates.du) };
            return Err(MuscleError::InvalidInput { name, value, why: "input rates must be finite".into() });
        }
        let start = MuscleInputs { u, ..*inputs };
        let end = start.at(rates, h);
        if !(end.l_mt.is_finite() && end.v_mt.is_finite()) {
            return Err(MuscleError::InvalidInput {
                name: "l_mt",
                value: end.l_mt,
                why: format!("the path extrapolated over the step of {h} s is not finite (speed {} m/s)", end.v_mt),
            });
        }
        let l_end = end.l_mt;
        self.check_path(l_end)?;
        let y = self.check_state(&self.conform(state, inputs.l_mt)?)?;
        let p = &self.params;
        let (method, first) = self.choose_method(u, inputs.l_mt, inputs.v_mt, y, h);
        let opts = OdeOptions { method, rtol: p.rtol, atol: p.atol, max_steps: p.max_steps };
        // On a solver failure, retry once with Radau5 at 100x tighter tolerances: the one
        // failure seen (Radau5 step-size collapse where v_m crosses 0 on the Hill curve,
        // whose curvature jumps there, in an undamped light fibre) is cured by that, and an
        // explicit method that met unexpected stiffness is replaced by the implicit one.
        let retry = OdeOptions { method: OdeMethod::Radau5, rtol: opts.rtol * 1e-2, atol: opts.atol * 1e-2, ..opts };
        let fail = |why: OdeError| MuscleError::Integration { why };
        let (y_end, used, stats, last) = match p.contraction {
            Contraction::Massless => {
                let y0 = [y[0], y[1]];
                let ode =
                    MasslessOde { m: self, inputs: start, rates: *rates, t0: t, start: first.map(|e| (y0, e)), last: Cell::new(None) };
                let mut z = y0;
                let (used, stats) = match integrate(&ode, t, t + h, &mut z, &opts) {
                    Ok(st) => (method, st),
                    Err(_) => (OdeMethod::Radau5, integrate(&ode, t, t + h, &mut z, &retry).map_err(fail)?),
                };
                let last = ode.last.get().map(|(l, z, e)| LastEval::Massless(l, z, e));
                ([z[0], z[1], 0.0], used, stats, last)
            }
            Contraction::WithMass => {
                let ode = MassOde { m: self, inputs: start, rates: *rates, t0: t, last: Cell::new(None) };
                let mut z = y;
                let (used, stats) = match integrate(&ode, t, t + h, &mut z, &opts) {
                    Ok(st) => (method, st),
                    Err(_) => (OdeMethod::Radau5, integrate(&ode, t, t + h, &mut z, &retry).map_err(fail)?),
                };
                let last = ode.last.get().map(|(l, z, e)| LastEval::Mass(l, z, e));
                (z, used, stats, last)
            }
        };
        *state = self.complete_state(y_end, end.u, l_end, end.v_mt, last)?;
        Ok((used, stats))
    }
}

/// The right-hand side an integrator evaluated last: (path length, state, evaluation).
#[derive(Debug, Clone, Copy)]
enum LastEval {
    Massless(f64, [f64; 2], MasslessEval),
    Mass(f64, [f64; 3], MassEval),
}

/// The massless model's right-hand side over one communication step.
///
/// Both memos exist because each communication step is a fresh integration (the crate's
/// `init` evaluates at the start, and both methods evaluate at the accepted end point): the
/// evaluation at the start was already made by `choose_method`, and the one at the end is
/// what `complete_state` needs. The right-hand side is a pure function, so a memo hit
/// returns exactly what evaluating again would.
struct MasslessOde<'a> {
    m: &'a Muscle,
    /// The inputs at t0 (excitation clamped) and how they change from there.
    inputs: MuscleInputs,
    rates: InputRates,
    t0: f64,
    /// The evaluation at (t0, y0), if already made.
    start: Option<([f64; 2], MasslessEval)>,
    /// The last evaluation made.
    last: Cell<Option<(f64, [f64; 2], MasslessEval)>>,
}

impl ODE<f64, [f64; 2]> for MasslessOde<'_> {
    #[inline]
    fn diff(&self, t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
        let e = match self.start {
            Some((y0, e)) if t == self.t0 && *y == y0 => e,
            _ => {
                let i = self.inputs.at(&self.rates, t - self.t0);
                let e = self.m.massless_eval(i.u, i.l_mt, i.v_mt, y[0], y[1]);
                self.last.set(Some((i.l_mt, *y, e)));
                e
            }
        };
        dy[0] = e.da;
        dy[1] = e.dft;
    }
}

/// The with-mass model's right-hand side over one communication step (the last evaluation
/// memoised for `complete_state`, as for [`MasslessOde`]).
struct MassOde<'a> {
    m: &'a Muscle,
    inputs: MuscleInputs,
    rates: InputRates,
    t0: f64,
    last: Cell<Option<(f64, [f64; 3], MassEval)>>,
}

impl ODE<f64, [f64; 3]> for MassOde<'_> {
    #[inline]
    fn diff(&self, t: f64, y: &[f64; 3], dy: &mut [f64; 3]) {
        let i = self.inputs.at(&self.rates, t - self.t0);
        let e = self.m.mass_eval(i.u, i.l_mt, i.v_mt, y[0], y[1], y[2]);
        self.last.set(Some((i.l_mt, *y, e)));
        dy[0] = e.da;
        dy[1] = e.dl;
        dy[2] = e.dv;
    }
}

mod inverse;
pub use inverse::InverseSample;

#[cfg(test)]
mod tests;
