//! OpenSim 4.6's muscle models as curve sets of the musculotendon, so that the Musculotendon FMU
//! can stand in for the muscle a user already has in OpenSim.
//!
//! Each set is written from OpenSim's sources (opensim-core, `OpenSim/Actuators/`; the files and
//! classes are cited where each piece is used), not copied: the same curves, constants, defaults,
//! clamps and state equations, so that a model built with the same parameters gives the same
//! tendon force. What the sets share:
//! - OpenSim's equilibrium formulation: the states are activation and fibre length (OpenSim's
//!   `activation` and `fiber_length`); the fibre velocity follows from the force balance
//!   F_t = (a f_l f_v + f_pe) F0 cos(alpha) solved for it. The tendon force is algebraic in the
//!   state and the path length (so a path given at a communication point needs no state change).
//! - The constant-height pennation (`MuscleFixedWidthPennationModel`, [`pennation`]).
//! - OpenSim's initial equilibrium (`computeInitialFiberEquilibrium`), which splits the path
//!   speed between fibre and tendon by their stiffnesses.
//!
//! Units are SI; the curves are normalised as OpenSim's (fibre velocity over vmax l0).

mod activation;
pub mod bezier;
pub mod degroote;
pub mod millard;
mod pennation;
pub mod thelen;

use std::cell::Cell;

use differential_equations::ode::ODE;
use serde::{Deserialize, Serialize};

use self::activation::FirstOrderActivation;
pub use self::degroote::{DeGroote2016Constants, DeGroote2016Curves};
use self::degroote::{DeGrooteActivation, MAX_NORM_TENDON_FORCE};
pub use self::millard::{Millard2012Constants, Millard2012Curves};
use self::pennation::FixedWidthPennation;
pub use self::thelen::{Thelen2003Constants, Thelen2003Curves};
use super::SecondRates;
use super::{InputRates, MuscleDerivatives, MuscleError, MuscleInputs, MuscleOutputs, MuscleState, StepInputs};
use crate::ode::{dopri5, integrate, integrate_hinted, integrate_hinted_with_jacobian, integrate_with_jacobian, OdeMethod, OdeOptions};

/// The smallest rtol at which Thelen2003's stiff steps run Ros3 (below: Dormand-Prince, see `choose_method`).
const THELEN_ROS3_DOWN_TO: f64 = 1e-6;
/// The smallest rtol at which the other sets' stiff steps run Ros3 (below: Dormand-Prince). Ros3 (order 3) needs no
/// Newton iteration and no heap matrices, so per step it costs a fraction of the crate's Radau5, but its steps shrink
/// as rtol^(1/3) against an order-5 method's rtol^(1/5): callgrind on the Millard benchmark at a = a_min (issue 11),
/// Thelen2003 at 5 ms steps (measured on Thelen's set before it got its own `THELEN_ROS3_DOWN_TO`, carried over to
/// Millard2012 and DeGroote2016 unmeasured), Ros3 / Radau5 instructions 0.58 at rtol 1e-6, 0.96 at 1e-7, 1.52 at 1e-8. Below, not the
/// crate's Radau5 but Dormand-Prince: Radau5 left an error floor of ~3.4e-6 F0 that rtol did not move (5 ms steps,
/// a = 0.5, cubic path; Dopri5 2.4e-8 at rtol 1e-11), and Dormand-Prince's steps there, set by accuracy, are inside
/// its stability interval.
const ROS3_DOWN_TO: f64 = 1e-7;
/// Tolerance on excitation outside [0, 1] treated as rounding (as the chapter's model).
const U_TOL: f64 = 1e-9;
/// Tolerance on an activation state outside [0, 1] treated as rounding.
const A_TOL: f64 = 1e-6;
/// `SimTK::SignificantReal` (Eps^(7/8)), OpenSim's threshold for a vanishing stiffness sum.
const SIGNIFICANT_REAL: f64 = 1.7763568394002505e-14;

/// Which OpenSim muscle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum CurveSet {
    /// `Thelen2003Muscle` (OpenSim/Actuators/Thelen2003Muscle.cpp).
    Thelen2003,
    /// `Millard2012EquilibriumMuscle` (OpenSim/Actuators/Millard2012EquilibriumMuscle.cpp) with its
    /// default curve objects, damped (fiber_damping >= 0.001) or not.
    Millard2012,
    /// `DeGrooteFregly2016Muscle` (OpenSim/Actuators/DeGrooteFregly2016Muscle.cpp), explicit tendon
    /// dynamics.
    DeGroote2016,
}

impl CurveSet {
    /// OpenSim's class name.
    pub fn class_name(self) -> &'static str {
        match self {
            CurveSet::Thelen2003 => "Thelen2003Muscle",
            CurveSet::Millard2012 => "Millard2012EquilibriumMuscle",
            CurveSet::DeGroote2016 => "DeGrooteFregly2016Muscle",
        }
    }
}

/// Parameters of an OpenSim-style musculotendon. SI units; names after OpenSim's properties.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OpenSimParams {
    pub set: CurveSet,
    /// `max_isometric_force` F0 [N].
    pub f0: f64,
    /// `optimal_fiber_length` l0 [m].
    pub l0: f64,
    /// `pennation_angle_at_optimal` alpha0 [rad].
    pub alpha0: f64,
    /// `tendon_slack_length` l_ts [m].
    pub l_ts: f64,
    /// `max_contraction_velocity` vmax [l0/s] (OpenSim's default 10).
    pub vmax: f64,
    /// `maximum_pennation_angle` [rad] (default acos(0.1)).
    pub maximum_pennation_angle: f64,
    /// `activation_time_constant` [s].
    pub activation_time_constant: f64,
    /// `deactivation_time_constant` [s].
    pub deactivation_time_constant: f64,
    /// `minimum_activation` [1].
    pub minimum_activation: f64,
    /// Thelen2003Muscle's curve constants (used by [`CurveSet::Thelen2003`] only).
    pub thelen: Thelen2003Constants,
    /// Millard2012EquilibriumMuscle's damping and curve properties ([`CurveSet::Millard2012`] only).
    pub millard: Millard2012Constants,
    /// DeGrooteFregly2016Muscle's curve and activation properties ([`CurveSet::DeGroote2016`] only).
    pub degroote: DeGroote2016Constants,
    /// Relative tolerance of the integrator; absolute tolerance on the states (a, l_m/l0);
    /// maximum integrator steps per `advance`.
    pub rtol: f64,
    pub atol: f64,
    pub max_steps: usize,
}

impl OpenSimParams {
    /// The set's OpenSim defaults, on the generic muscle of the Millard et al. (2013) benchmark
    /// (F0 = 1 N, l0 = 0.02 m, alpha0 = 30 deg, l_ts = 0.2 m, vmax = 10 l0/s).
    pub fn new(set: CurveSet) -> Self {
        let (tau_act, tau_deact, a_min) = Self::activation_defaults(set);
        Self {
            set,
            f0: 1.0,
            l0: 0.02,
            alpha0: 30f64.to_radians(),
            l_ts: 0.2,
            vmax: 10.0,
            maximum_pennation_angle: 0.1f64.acos(),
            activation_time_constant: tau_act,
            deactivation_time_constant: tau_deact,
            minimum_activation: a_min,
            thelen: Thelen2003Constants::default(),
            millard: Millard2012Constants::default(),
            degroote: DeGroote2016Constants::default(),
            rtol: 1e-6,
            atol: 1e-8,
            max_steps: 100_000,
        }
    }

    /// (activation_time_constant, deactivation_time_constant, minimum_activation) of the set's
    /// OpenSim class: Thelen2003Muscle 0.015 s, 0.050 s, 0.01; Millard2012EquilibriumMuscle 0.010 s,
    /// 0.040 s, 0.01; DeGrooteFregly2016Muscle 0.015 s, 0.060 s and no minimum (0.01 here: see
    /// [`OpenSimMuscle`]).
    pub fn activation_defaults(set: CurveSet) -> (f64, f64, f64) {
        match set {
            CurveSet::Thelen2003 => (0.015, 0.050, 0.01),
            CurveSet::Millard2012 => (0.010, 0.040, 0.01),
            CurveSet::DeGroote2016 => (0.015, 0.060, 0.01),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
enum Curves {
    Thelen(Thelen2003Curves),
    // Boxed: its Bézier control points are ten times Thelen's constants.
    Millard(Box<Millard2012Curves>),
    DeGroote(DeGroote2016Curves),
}

/// The activation dynamics of the set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
enum Activation {
    /// Thelen2003Muscle's and Millard2012EquilibriumMuscle's.
    FirstOrder(FirstOrderActivation),
    /// DeGrooteFregly2016Muscle's, with the floor `a_min` seen by the fibre only.
    DeGroote(DeGrooteActivation, f64),
}

impl Activation {
    /// The activation the fibre sees.
    #[inline]
    fn fibre(&self, a: f64) -> f64 {
        match self {
            Activation::FirstOrder(f) => f.clamp(a),
            Activation::DeGroote(_, a_min) => a.max(*a_min),
        }
    }

    #[inline]
    fn rate(&self, u: f64, a: f64) -> f64 {
        match self {
            Activation::FirstOrder(f) => f.rate(u, a),
            Activation::DeGroote(d, _) => d.rate(u, a),
        }
    }

    fn max_rate(&self) -> f64 {
        match self {
            Activation::FirstOrder(f) => f.max_rate(),
            Activation::DeGroote(d, _) => d.max_rate(),
        }
    }
}

/// An OpenSim-style musculotendon: validated parameters, its curves, pennation and activation.
///
/// DeGrooteFregly2016Muscle in OpenSim has the normalised tendon force as its state and no minimum
/// activation or maximum pennation. Here its state is the fibre length, as for the other sets: the
/// same state equation in other coordinates (the geometry maps one to the other exactly), except
/// that a path length given at a communication point is taken up by the tendon, as by the other
/// sets (OpenSim's path is continuous, so there is nothing to take up). Its fibre sees at least
/// `minimum_activation` (OpenSim's divides by the activation: a = 0 is singular there), and a fibre
/// beyond `maximum_pennation_angle` ends the run with an error (OpenSim's curves are not meant
/// for it: "force computations outside this range may be incorrect").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OpenSimMuscle {
    params: OpenSimParams,
    curves: Curves,
    pen: FixedWidthPennation,
    act: Activation,
}

/// The right-hand side and everything it computed (forces over F0).
#[derive(Debug, Clone, Copy)]
struct Eval {
    da: f64,
    /// d(l_m/l0)/dt [1/s].
    dl: f64,
    /// Fibre length (clamped to its minimum) [m], cos and sin of the pennation angle.
    l_m: f64,
    cos: f64,
    sin: f64,
    /// Tendon length [m] and strain.
    l_t: f64,
    eps: f64,
    /// Tendon force and d/d(strain).
    fse: f64,
    dfse: f64,
    /// Passive fibre force (with the damping force, if any); active fibre force a f_l f_v.
    fpe: f64,
    f_act: f64,
    /// Fibre velocity [m/s], lengthening positive.
    v_m: f64,
    /// a f_l (Thelen2003; 0 for the other sets), for [`Self::piece`].
    afl: f64,
}

fn param(name: &'static str, value: f64, ok: bool, why: &str) -> Result<(), MuscleError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(MuscleError::InvalidParameter { name, value, why: why.to_string() })
    }
}

impl OpenSimMuscle {
    /// Validates the parameters (OpenSim's checks of the class, and bounds where OpenSim's would
    /// let the model divide by zero) and fits the curves.
    pub fn new(params: OpenSimParams) -> Result<Self, MuscleError> {
        let p = &params;
        let half_pi = std::f64::consts::FRAC_PI_2;
        param("f0", p.f0, p.f0 > 0.0, "maximal isometric force must be positive [N]")?;
        param("l0", p.l0, p.l0 > 0.0, "optimal fibre length must be positive [m]")?;
        param("l_ts", p.l_ts, p.l_ts > 0.0, "tendon slack length must be positive [m]")?;
        param("alpha0", p.alpha0, (0.0..half_pi).contains(&p.alpha0), "pennation angle at optimal length must be in [0, pi/2) rad")?;
        param("vmax", p.vmax, p.vmax > 0.0, "maximum contraction velocity must be positive [l0/s]")?;
        param(
            "maximum_pennation_angle",
            p.maximum_pennation_angle,
            p.maximum_pennation_angle > p.alpha0 && p.maximum_pennation_angle < half_pi,
            "must exceed the pennation angle at optimal length and be below pi/2 rad (cos(alpha) divides the tendon force)",
        )?;
        param("activation_time_constant", p.activation_time_constant, p.activation_time_constant > 0.0, "must be positive [s]")?;
        param("deactivation_time_constant", p.deactivation_time_constant, p.deactivation_time_constant > 0.0, "must be positive [s]")?;
        let curves = match p.set {
            CurveSet::Thelen2003 => {
                param(
                    "minimum_activation",
                    p.minimum_activation,
                    (0.01..1.0).contains(&p.minimum_activation),
                    "Thelen2003Muscle needs minimum_activation in [0.01, 1) (its force-velocity inverse divides by activation)",
                )?;
                Curves::Thelen(Thelen2003Curves::new(p.thelen)?)
            }
            CurveSet::Millard2012 => {
                param(
                    "minimum_activation",
                    p.minimum_activation,
                    (0.0..1.0).contains(&p.minimum_activation),
                    "Millard2012EquilibriumMuscle needs minimum_activation in [0, 1) ([0.01, 1) undamped)",
                )?;
                Curves::Millard(Box::new(Millard2012Curves::new(p.millard, p.minimum_activation)?))
            }
            CurveSet::DeGroote2016 => {
                param(
                    "minimum_activation",
                    p.minimum_activation,
                    (0.0..1.0).contains(&p.minimum_activation),
                    "must be in [0, 1) (DeGrooteFregly2016Muscle has none; 0 makes a = 0 singular, as there)",
                )?;
                Curves::DeGroote(DeGroote2016Curves::new(p.degroote)?)
            }
        };
        param("rtol", p.rtol, p.rtol > 0.0 && p.rtol < 1.0, "relative tolerance must be in (0, 1)")?;
        param("atol", p.atol, p.atol > 0.0, "absolute tolerance must be positive")?;
        if p.max_steps == 0 {
            return Err(MuscleError::InvalidParameter { name: "max_steps", value: 0.0, why: "need at least one step".into() });
        }
        // Millard2012's shortest fibre is also the shortest active one (and never 0).
        let floor = match &curves {
            Curves::Thelen(_) | Curves::DeGroote(_) => 0.0,
            Curves::Millard(m) => (m.min_active_length * p.l0).max(SIGNIFICANT_REAL),
        };
        let pen = FixedWidthPennation::new(p.l0, p.alpha0, p.maximum_pennation_angle, floor);
        let (tau_act, tau_deact) = (p.activation_time_constant, p.deactivation_time_constant);
        let act = match &curves {
            Curves::DeGroote(d) => Activation::DeGroote(
                DeGrooteActivation { tau_act, tau_deact, smoothing: d.c.activation_dynamics_smoothing },
                p.minimum_activation,
            ),
            _ => Activation::FirstOrder(FirstOrderActivation { tau_act, tau_deact, a_min: p.minimum_activation }),
        };
        Ok(Self { params, curves, pen, act })
    }

    pub fn params(&self) -> &OpenSimParams {
        &self.params
    }

    /// Shortest fibre [m] (OpenSim's `getMinimumFiberLength`).
    pub fn min_fibre_length(&self) -> f64 {
        self.pen.l_min
    }

    // ----------------------------------------------------------------------------------------
    // Right-hand side
    // ----------------------------------------------------------------------------------------

    /// The state equations at excitation `u`, path (l_mt, v_mt), activation state `a` and
    /// fibre-length state `ln` = l_m/l0. Total: finite for every finite argument.
    #[inline(always)]
    fn eval(&self, u: f64, l_mt: f64, _v_mt: f64, a: f64, ln: f64) -> Eval {
        let p = &self.params;
        let l_state = ln * p.l0;
        // calcMuscleLengthInfo: the fibre length clamped to its minimum, the tendon the rest.
        let l_m = l_state.max(self.pen.l_min);
        let (cos, sin) = self.pen.cos_sin(l_m);
        let l_t = l_mt - l_m * cos;
        let eps = l_t / p.l_ts - 1.0;
        let lnc = l_m / p.l0;
        let a_c = self.act.fibre(a);
        let mut afl = 0.0;
        let (fse, dfse, f_pas, f_act, vn) = match &self.curves {
            Curves::Thelen(t) => {
                // Thelen2003Muscle::calcFiberVelocityInfo: a f_l f_v from the force balance, the
                // velocity from Thelen's eqs. (6)-(7), held at 0 when the fibre is at its minimum
                // and would shorten (isFiberStateClamped; the active force is then 0).
                let (fse, dfse) = t.tendon(eps);
                let (fal, _) = t.active(lnc);
                let (fpe, _) = t.passive(lnc);
                let afalfv = fse / cos - fpe;
                let (vn, _) = t.velocity(a_c, fal, afalfv);
                afl = a_c * fal;
                if l_state <= self.pen.l_min && vn <= 0.0 {
                    (fse, dfse, fpe, 0.0, 0.0)
                } else {
                    (fse, dfse, fpe, afalfv, vn)
                }
            }
            Curves::Millard(m) => {
                // Millard2012EquilibriumMuscle::calcFiberVelocityInfo and calcMuscleDynamicsInfo: the
                // velocity of eq. (6) or (8), held at 0 at the shortest fibre when it would shorten
                // (isFiberStateClamped; the fibre's forces are then 0).
                let (fse, dfse) = m.fse.eval(l_t / p.l_ts);
                let (fal, _) = m.fal.eval(lnc);
                let (fpe, _) = m.fpe.eval(lnc);
                let (vn, fv) = m.velocity(a_c, fal, fpe, fse, cos);
                if l_m <= self.pen.l_min && vn <= 0.0 {
                    (fse, dfse, 0.0, 0.0, 0.0)
                } else {
                    (fse, dfse, fpe + m.damping * vn, a_c * fal * fv, vn)
                }
            }
            Curves::DeGroote(d) => {
                // DeGrooteFregly2016Muscle::calcFiberVelocityInfoHelper, explicit mode: f_v from the
                // force balance (no damping in it), the velocity from the analytic inverse.
                let (fse, dfse) = d.tendon(l_t / p.l_ts);
                let (fal, fpe) = (d.active(lnc), d.passive(lnc));
                let afv = fse / cos - fpe;
                (fse, dfse, fpe, afv, DeGroote2016Curves::fv_inverse(afv / (a_c * fal)))
            }
        };
        Eval {
            da: self.act.rate(u, a),
            dl: vn * p.vmax,
            l_m,
            cos,
            sin,
            l_t,
            eps,
            fse,
            dfse,
            fpe: f_pas,
            f_act,
            v_m: vn * p.vmax * p.l0,
            afl,
        }
    }

    /// Thelen2003's state Jacobian J[r][c] = ∂f_r/∂y_c of (da/dt, d(l_m/l0)/dt) in (a, l_m/l0) and ∂f/∂t, at
    /// inputs `i` changing at du/dt = `du` and dl_mt/dt = i.v_mt: the chain rule through the curves' closed-form
    /// slopes (tendon, active and passive force-length, the pennation's d cos/dl_m, Thelen's dv/dF, the activation
    /// rate's); the velocity's slopes in a and f_l in closed form too (`Thelen2003Curves::velocity_slopes`), by central
    /// differences of that cheap function alone in its linear extensions (no curve evaluated again). Where the fibre is held at its shortest the
    /// velocity row is 0, as the right-hand side. `None` for the other sets.
    fn thelen_jacobian(&self, i: &MuscleInputs, du: f64, a: f64, ln: f64) -> Option<([[f64; 2]; 2], [f64; 2])> {
        let Curves::Thelen(t) = &self.curves else { return None };
        let Activation::FirstOrder(act) = &self.act else { return None };
        let p = &self.params;
        let l_state = ln * p.l0;
        let clamped = l_state < self.pen.l_min;
        let l_m = l_state.max(self.pen.l_min);
        let (cos, sin) = self.pen.cos_sin(l_m);
        // d cos/dl_m where the angle moves with the fibre (not at the maximum angle, not unpennated)
        let moving = l_m > self.pen.l_min && sin < self.pen.sin_max() && sin > 0.0;
        let dcos = if moving { self.pen.dcos_dl(l_m) } else { 0.0 };
        let l_t = i.l_mt - l_m * cos;
        let (fse, dfse) = t.tendon(l_t / p.l_ts - 1.0);
        let lnc = l_m / p.l0;
        let (fal, dfal) = t.active(lnc);
        let (fpe, dfpe) = t.passive(lnc);
        let f = fse / cos - fpe;
        let a_c = act.clamp(a);
        let (vn, dv_df) = t.velocity(a_c, fal, f);
        // d F/dl_m and dF/dt (through l_t: dl_t/dl_m = -(cos + l_m dcos), dl_t/dt = v_mt)
        let df_dl = -dfse * (cos + l_m * dcos) / (p.l_ts * cos) - fse * dcos / (cos * cos) - dfpe / p.l0;
        let df_dt = dfse * i.v_mt / (p.l_ts * cos);
        let central = |g: &dyn Fn(f64) -> f64, x: f64| {
            let d = 1e-6 * x.abs().max(1e-3);
            (g(x + d) - g(x - d)) / (2.0 * d)
        };
        let in_range = a > act.a_min && a < 1.0;
        let (dv_dfal, dv_da) = match t.velocity_slopes(a_c, fal, f) {
            Some((d_fal, d_a)) => (d_fal, if in_range { d_a } else { 0.0 }),
            // beyond the linear extension's start (or below F = 0): central differences
            None => (central(&|x| t.velocity(a_c, x, f).0, fal), if in_range { central(&|x| t.velocity(x, fal, f).0, a_c) } else { 0.0 }),
        };
        let (dl_dln, dl_da, dl_dt) = if l_state <= self.pen.l_min && vn <= 0.0 {
            (0.0, 0.0, 0.0)
        } else {
            let dlm_dln = if clamped { 0.0 } else { p.l0 };
            (p.vmax * (dv_df * df_dl + dv_dfal * dfal / p.l0) * dlm_dln, p.vmax * dv_da, p.vmax * dv_df * df_dt)
        };
        let (da_du, da_da) = act.rate_slopes(i.u, a);
        Some(([[da_da, 0.0], [dl_da, dl_dln]], [da_du * du, dl_dt]))
    }

    // ----------------------------------------------------------------------------------------
    // Validation
    // ----------------------------------------------------------------------------------------

    fn check_inputs(&self, inputs: &MuscleInputs) -> Result<f64, MuscleError> {
        let MuscleInputs { u, l_mt, v_mt } = *inputs;
        if !u.is_finite() || !(-U_TOL..=1.0 + U_TOL).contains(&u) {
            return Err(MuscleError::InvalidInput { name: "u", value: u, why: "excitation must be a finite number in [0, 1]".into() });
        }
        if !(l_mt.is_finite() && l_mt > 0.0) {
            return Err(MuscleError::InvalidInput { name: "l_mt", value: l_mt, why: "path length must be finite and positive [m]".into() });
        }
        if !v_mt.is_finite() {
            return Err(MuscleError::InvalidInput { name: "v_mt", value: v_mt, why: "path speed must be finite [m/s]".into() });
        }
        Ok(u.clamp(0.0, 1.0))
    }

    fn check_activation(a: f64) -> Result<f64, MuscleError> {
        if !a.is_finite() || !(-A_TOL..=1.0 + A_TOL).contains(&a) {
            return Err(MuscleError::InvalidInput { name: "a", value: a, why: "activation must be a finite number in [0, 1]".into() });
        }
        Ok(a.clamp(0.0, 1.0))
    }

    /// The normalised state vector [a, l_m/l0] of a state.
    fn check_state(&self, s: &MuscleState) -> Result<[f64; 2], MuscleError> {
        let a = Self::check_activation(s.a)?;
        if !s.l_m.is_finite() {
            return Err(MuscleError::InvalidInput { name: "l_m", value: s.l_m, why: "fibre length must be finite [m]".into() });
        }
        Ok([a, s.l_m / self.params.l0])
    }

    /// The full state from the state vector at the given inputs.
    fn complete(&self, y: [f64; 2], u: f64, l_mt: f64, v_mt: f64) -> Result<MuscleState, MuscleError> {
        self.complete_eval(y, u, l_mt, v_mt).map(|(s, _)| s)
    }

    /// [`Self::complete`] and the evaluation it made (for the outputs at the same point).
    fn complete_eval(&self, y: [f64; 2], u: f64, l_mt: f64, v_mt: f64) -> Result<(MuscleState, Eval), MuscleError> {
        if !y.iter().all(|v| v.is_finite()) {
            return Err(MuscleError::NonFiniteState { why: format!("state became non-finite: {y:?}") });
        }
        let a = y[0].clamp(0.0, 1.0);
        if matches!(self.curves, Curves::DeGroote(_)) && y[1] * self.params.l0 < self.pen.l_min * (1.0 - 1e-9) {
            return Err(MuscleError::NonFiniteState {
                why: format!(
                    "fibre length {} m fell below {} m, where it reaches maximum_pennation_angle (DeGrooteFregly2016Muscle has \
                     no maximum: its curves are not meant for such fibres)",
                    y[1] * self.params.l0,
                    self.pen.l_min
                ),
            });
        }
        let e = self.eval(u, l_mt, v_mt, a, y[1]);
        // The fibre-length state itself, not the clamped length: OpenSim keeps it so.
        Ok((MuscleState { a, f_t: e.fse * self.params.f0, l_m: y[1] * self.params.l0, v_m: e.v_m, l_mt }, e))
    }

    /// The outputs of an evaluation at activation state `a`.
    fn outputs_of(&self, a: f64, e: &Eval) -> MuscleOutputs {
        let f0 = self.params.f0;
        MuscleOutputs {
            f_t: e.fse * f0,
            a,
            l_m: e.l_m,
            v_m: e.v_m,
            alpha: e.sin.atan2(e.cos),
            l_t: e.l_t,
            tendon_strain: e.eps.max(0.0),
            f_t_norm: e.fse,
            f_active: e.f_act * f0,
            f_passive: e.fpe * f0,
        }
    }

    // ----------------------------------------------------------------------------------------
    // Public physics (the same calls as the chapter's `Muscle`)
    // ----------------------------------------------------------------------------------------

    /// The state moved to path length `l_mt`: the fibre-length state is kept (it is continuous in
    /// time) and the tendon force follows from the geometry.
    pub fn conform(&self, state: &MuscleState, l_mt: f64) -> Result<MuscleState, MuscleError> {
        if state.l_mt == l_mt {
            return Ok(*state);
        }
        let y = self.check_state(state)?;
        if !l_mt.is_finite() {
            return Err(MuscleError::InvalidInput { name: "l_mt", value: l_mt, why: "path length must be finite [m]".into() });
        }
        let e = self.eval(0.0, l_mt, 0.0, y[0], y[1]);
        Ok(MuscleState { f_t: e.fse * self.params.f0, l_mt, ..*state })
    }

    /// Outputs of a state at the given inputs.
    pub fn outputs(&self, state: &MuscleState, inputs: &MuscleInputs) -> Result<MuscleOutputs, MuscleError> {
        let u = self.check_inputs(inputs)?;
        let y = self.check_state(state)?;
        let e = self.eval(u, inputs.l_mt, inputs.v_mt, y[0], y[1]);
        Ok(self.outputs_of(y[0], &e))
    }

    /// Time derivatives of the state: da/dt, dF_t/dt = F0 f_se'(eps) (v_mt - v_m/cos alpha)/l_ts
    /// (the constant-height pennation's tendon velocity), dl_m/dt = v_m; dv_m/dt is not defined
    /// (0).
    pub fn derivatives(&self, state: &MuscleState, inputs: &MuscleInputs) -> Result<MuscleDerivatives, MuscleError> {
        let u = self.check_inputs(inputs)?;
        let y = self.check_state(state)?;
        let e = self.eval(u, inputs.l_mt, inputs.v_mt, y[0], y[1]);
        let dtl = inputs.v_mt - e.v_m / e.cos;
        Ok(MuscleDerivatives { da: e.da, df_t: self.params.f0 * e.dfse * dtl / self.params.l_ts, dl_m: e.v_m, dv_m: 0.0 })
    }

    // ----------------------------------------------------------------------------------------
    // Initial equilibrium
    // ----------------------------------------------------------------------------------------

    /// The force-balance residual (a f_l f_v + f_pe + beta v) cos(alpha) - f_se (over F0) at fibre
    /// length `l` [m] of the initial equilibrium (Thelen2003Muscle's `initMuscleState`,
    /// Millard2012EquilibriumMuscle's `estimateMuscleFiberState`, which OpenSim calls with zero path
    /// speed for the initial state): the path speed is shared between
    /// fibre and tendon in proportion to their stiffnesses, dl_t/dt = k_m/(k_m + k_t) v_mt (the whole
    /// speed to the tendon when it is slack or the stiffnesses cancel), k_m the fibre's stiffness
    /// along the tendon as both write it (dF_m,AT/dl_m cos alpha), and f_v from the fibre velocity
    /// this leaves (Thelen: its inverse of eqs. 6-7; Millard: the ForceVelocityCurve). OpenSim lags
    /// f_v by one Newton iteration; here (f_v, v) is iterated to its fixed point at each length,
    /// which is where OpenSim's iteration ends.
    fn partition_residual(&self, a: f64, l_mt: f64, v_mt: f64, l: f64) -> f64 {
        let p = &self.params;
        let (cos, _) = self.pen.cos_sin(l);
        let l_t = l_mt - l * cos;
        let ln = l / p.l0;
        // (f_se, its slope, f_l, slope, f_pe, slope, damping), normalised.
        let (fse, dfse, fal, dfal, fpe, dfpe, beta) = match &self.curves {
            Curves::Thelen(t) => {
                let ((fse, dfse), (fal, dfal), (fpe, dfpe)) = (t.tendon(l_t / p.l_ts - 1.0), t.active(ln), t.passive(ln));
                (fse, dfse, fal, dfal, fpe, dfpe, 0.0)
            }
            Curves::Millard(m) => {
                let ((fse, dfse), (fal, dfal), (fpe, dfpe)) = (m.fse.eval(l_t / p.l_ts), m.fal.eval(ln), m.fpe.eval(ln));
                (fse, dfse, fal, dfal, fpe, dfpe, m.damping)
            }
            Curves::DeGroote(_) => unreachable!("DeGrooteFregly2016Muscle's initial equilibrium is degroote_equilibrium"),
        };
        let fv_of = |vn: f64| match &self.curves {
            Curves::Thelen(t) => t.fv_inverse(a, fal, vn),
            Curves::Millard(m) => m.fv.eval(vn).0,
            Curves::DeGroote(_) => unreachable!(),
        };
        // Millard2012EquilibriumMuscle's computeInitialFiberEquilibrium calls computeFiberEquilibrium(s,
        // false): the static solution (f_v = 1, no fibre velocity) whatever the path speed.
        let moving = match &self.curves {
            Curves::Thelen(_) => v_mt != 0.0,
            Curves::Millard(_) | Curves::DeGroote(_) => false,
        };
        let (mut fv, mut vn) = (1.0, 0.0);
        if moving {
            let k_t = dfse * p.f0 / p.l_ts;
            for _ in 0..100 {
                let fm = (a * fal * fv + fpe + beta * vn) * p.f0;
                let dfm_dl = (a * fv * dfal + dfpe) * p.f0 / p.l0;
                let k_m = (dfm_dl * cos + fm * self.pen.dcos_dl(l)) * cos;
                let dtl = if (k_m + k_t).abs() > SIGNIFICANT_REAL && l_t > p.l_ts { k_m / (k_m + k_t) * v_mt } else { v_mt };
                let v_next = (v_mt - dtl) * cos / (p.vmax * p.l0);
                let next = fv_of(v_next);
                let done = (next - fv).abs() <= 1e-15 * fv.abs().max(1.0) && (v_next - vn).abs() <= 1e-15 * vn.abs().max(1.0);
                (fv, vn) = (next, v_next);
                if done {
                    break;
                }
            }
        }
        (a * fal * fv + fpe + beta * vn) * cos - fse
    }

    /// The initial state at activation `a` and the inputs: OpenSim's `computeInitialFiberEquilibrium`
    /// of the set (see [`Self::partition_residual`]). The root nearest the slack tendon (where OpenSim's
    /// Newton iteration starts, at l_t = 1.01 l_ts) is found by a scan from there and refined by a
    /// bracketed solver; with none above the shortest fibre the fibre is at its shortest (OpenSim
    /// warns so, "is at its minimum fiber length").
    pub fn equilibrium(&self, a: f64, inputs: &MuscleInputs) -> Result<MuscleState, MuscleError> {
        let u = self.check_inputs(inputs)?;
        let a = Self::check_activation(a)?;
        let p = &self.params;
        let (l_mt, v_mt) = (inputs.l_mt, inputs.v_mt);
        let a_c = self.act.fibre(a);
        if let Curves::DeGroote(d) = &self.curves {
            let l_m = self.degroote_equilibrium(d, a_c, l_mt, v_mt)?;
            return self.complete([a, l_m / p.l0], u, l_mt, v_mt);
        }
        let resid = |l: f64| self.partition_residual(a_c, l_mt, v_mt, l);
        let l_hi = self.pen.fibre_from_projection(l_mt - p.l_ts);
        let l_lo = self.pen.l_min;
        let mut l_m = l_lo;
        if l_hi > l_lo {
            const N: usize = 400;
            let mut hi = (l_hi, resid(l_hi));
            for k in 1..=N {
                let l = l_hi - (l_hi - l_lo) * k as f64 / N as f64;
                let r = resid(l);
                if !r.is_finite() {
                    return Err(MuscleError::NoEquilibrium { why: format!("non-finite force balance at l_m = {l} m") });
                }
                if r < 0.0 && hi.1 >= 0.0 {
                    l_m = crate::roots::to_round_off(resid, l, hi.0, r, hi.1);
                    break;
                }
                hi = (l, r);
            }
        }
        self.complete([a, l_m / p.l0], u, l_mt, v_mt)
    }

    /// DeGrooteFregly2016Muscle's `computeInitialFiberEquilibrium`: its implicit residual
    /// f_t - (a f_l f_v + f_pe) cos(alpha) at zero tendon-force rate (the tendon keeps its length, the
    /// fibre takes the path speed, v_m = v_mt cos alpha), solved for f_t by bisection on [0, 5] to 1e-10
    /// (OpenSim's `solveBisection`, the same steps); the fibre length that gives it.
    fn degroote_equilibrium(&self, d: &DeGroote2016Curves, a: f64, l_mt: f64, v_mt: f64) -> Result<f64, MuscleError> {
        let p = &self.params;
        let w2 = self.pen.h * self.pen.h;
        let fibre = |ft: f64| {
            let x = l_mt - p.l_ts * d.tendon_length(ft);
            let l = (x * x + w2).sqrt();
            (l, x / l)
        };
        let resid = |ft: f64| {
            let (l, cos) = fibre(ft);
            let ln = l / p.l0;
            let fv = DeGroote2016Curves::fv(v_mt * cos / (p.vmax * p.l0));
            ft - (a * d.active(ln) * fv + d.passive(ln)) * cos
        };
        let (mut lo, mut hi) = (0.0, MAX_NORM_TENDON_FORCE);
        let mut r_lo = resid(lo);
        if r_lo * resid(hi) >= 0.0 {
            return Err(MuscleError::NoEquilibrium {
                why: format!(
                    "DeGrooteFregly2016Muscle's force balance has the same sign at F_t = 0 and 5 F0 (l_mt = {l_mt} m, \
                     v_mt = {v_mt} m/s, a = {a}); OpenSim refuses it too"
                ),
            });
        }
        let mut mid = lo;
        for _ in 0..100 {
            if hi - lo <= 1e-10 {
                break;
            }
            mid = 0.5 * (lo + hi);
            let r = resid(mid);
            if r * r_lo < 0.0 {
                hi = mid;
            } else {
                lo = mid;
                r_lo = r;
            }
        }
        let (l, cos) = fibre(mid);
        if !(cos > 0.0 && l >= self.pen.l_min) {
            return Err(MuscleError::NoEquilibrium {
                why: format!("the equilibrium fibre ({l} m) is beyond maximum_pennation_angle (shortest fibre {} m)", self.pen.l_min),
            });
        }
        Ok(l)
    }

    // ----------------------------------------------------------------------------------------
    // Time stepping
    // ----------------------------------------------------------------------------------------

    /// Integrates one communication step from `t` to `t + h` under `step`'s inputs ([`StepInputs`]: held, the
    /// excitation constant and the path extrapolated with v_mt; with rates and second rates u linear or quadratic,
    /// the path quadratic or cubic; zero rates are the held step exactly), and returns the outputs at the step's end
    /// with the inputs as the step extrapolated them (`step.second.at(&step.start, &step.rates, h)`), from the
    /// evaluation that completes the state (one evaluation fewer than [`Self::outputs`] after the step; the same
    /// values but for the fibre length's last bit: here the state l_m/l0 itself, there l_m/l0 recomputed from l_m).
    ///
    /// `h_hint`: a step-size hint carried from one communication step to the next (`crate::ode::integrate_hinted`'s
    /// rule, for the explicit and the Ros3 steps alike): on entry the first trial step (0: the whole interval), on
    /// success the step the controller proposes next; `None`: every step tries its whole interval first. Why: with
    /// the whole interval as first trial, a communication step longer than the tolerance allows starts with a
    /// rejected trial (10 ms at rtol 1e-9: 1.2-1.9 rejections per step, a = 1..0). State of the simulation: keep it
    /// with the muscle's state (an FMU's serialized state), so that a restored state repeats a run bit for bit.
    ///
    /// On error the state and the hint are left unchanged.
    pub fn advance(
        &self,
        state: &mut MuscleState,
        hint: Option<&mut f64>,
        t: f64,
        h: f64,
        step: &StepInputs,
    ) -> Result<MuscleOutputs, MuscleError> {
        let (inputs, rates, second) = (&step.start, &step.rates, &step.second);
        rates.check_step(t, h)?;
        second.check()?;
        let u = self.check_inputs(inputs)?;
        let start = MuscleInputs { u, ..*inputs };
        let end = second.at(&start, rates, h);
        if !(end.l_mt.is_finite() && end.l_mt > 0.0 && end.v_mt.is_finite()) {
            return Err(MuscleError::InvalidInput {
                name: "l_mt",
                value: end.l_mt,
                why: format!("the path extrapolated over the step of {h} s is not finite and positive (speed {} m/s)", end.v_mt),
            });
        }
        let y0 = self.check_state(state)?;
        let p = &self.params;
        let (method, e0) = self.choose_method(&start, y0, h);
        let opts = OdeOptions { method, rtol: p.rtol, atol: p.atol, max_steps: p.max_steps };
        // As the chapter's model: one retry with Radau5 at 100x tighter tolerances.
        let retry = OdeOptions { method: OdeMethod::Radau5, rtol: opts.rtol * 1e-2, atol: opts.atol * 1e-2, ..opts };
        let thelen = match &self.curves {
            Curves::Thelen(c) => Some(c),
            _ => None,
        };
        let start_last = [e0.eps, e0.l_m, e0.afl, e0.f_act];
        let ode = Rhs {
            m: self,
            inputs: start,
            rates: *rates,
            second: *second,
            t0: t,
            start: (y0, [e0.da, e0.dl]),
            thelen,
            last: Cell::new(start_last),
            start_last,
        };
        let mut y = y0;
        // the hint is updated only when the first attempt succeeds (the retry's Radau5 steps say nothing of these)
        let mut h_try = hint.as_deref().copied().unwrap_or(0.0);
        let hinted = hint.is_some();
        let first = match method {
            OdeMethod::Dopri5 if !hinted => {
                dopri5::integrate(&ode, t, t + h, &mut y, [e0.da, e0.dl], opts.rtol, opts.atol, opts.max_steps).map(|_| ())
            }
            OdeMethod::Dopri5 => {
                dopri5::integrate_hinted(&ode, t, t + h, &mut y, [e0.da, e0.dl], opts.rtol, opts.atol, opts.max_steps, &mut h_try)
                    .map(|_| ())
            }
            OdeMethod::Ros3 if matches!(self.curves, Curves::Thelen(_)) => {
                // Thelen2003's Jacobian in closed form (one evaluation of the curves instead of three right-hand sides)
                let jac = |tt: f64, yy: &[f64; 2], _f: &[f64; 2]| {
                    let tau = tt - t;
                    let i = second.at(&start, rates, tau);
                    // du/dt where the excitation is not clamped (strictly inside [0, 1] before clamping)
                    let raw = start.u + (rates.du + 0.5 * second.d2u * tau) * tau;
                    let u_free = raw > 0.0 && raw < 1.0;
                    let du = if u_free { rates.du + second.d2u * tau } else { 0.0 };
                    self.thelen_jacobian(&i, du, yy[0].clamp(0.0, 1.0), yy[1]).expect("Thelen2003")
                };
                let r = if hinted {
                    integrate_hinted_with_jacobian(&ode, &jac, t, t + h, &mut y, &opts, &mut h_try).map(|_| ())
                } else {
                    integrate_with_jacobian(&ode, &jac, t, t + h, &mut y, &opts).map(|_| ())
                };
                // A step whose ends lie on different sides of a kink crossed it, which Ros3's error estimate does not
                // see: again in halves, down to an eighth of the step around the kink. (Not at the curves' C1 joints,
                // toe to linear, F = 0, the linear extension: halving there cost 5 % of the instructions at the 1e-4 F0
                // front, 10 ms steps; without it 9 of 120 benchmark settings' errors moved, the most 7.7e-4 -> 1.4e-3
                // F0 at 20 ms, rtol 1e-3, a = 0, none on the front.)
                if r.is_ok() {
                    let sides_at = |tt: f64, yy: &[f64; 2]| {
                        let i = second.at(&start, rates, tt - t);
                        self.kink_sides(&self.eval(i.u, i.l_mt, i.v_mt, yy[0], yy[1]))
                    };
                    if sides_at(t + h, &y) != self.kink_sides(&e0) {
                        let halves = |y: &mut [f64; 2]| {
                            *y = y0;
                            self.ros3_halves(&ode, &jac, t, t + h, y, self.kink_sides(&e0), 3, &opts, &sides_at)
                        };
                        let mut y2 = y0;
                        if halves(&mut y2).is_ok() {
                            y = y2;
                        }
                    }
                }
                r
            }
            _ if hinted => integrate_hinted(&ode, t, t + h, &mut y, &opts, &mut h_try).map(|_| ()),
            _ => integrate(&ode, t, t + h, &mut y, &opts).map(|_| ()),
        };
        let ok = first.is_ok();
        if !ok {
            y = y0;
            integrate(&ode, t, t + h, &mut y, &retry).map_err(|why| MuscleError::Integration { why })?;
        }
        let (s, e) = self.complete_eval(y, end.u, end.l_mt, end.v_mt)?;
        *state = s;
        if let (true, Some(hint)) = (ok, hint) {
            *hint = h_try;
        }
        Ok(self.outputs_of(s.a, &e))
    }

    /// On which side of each kink of the curves an evaluation is, as bits (Thelen2003: the signs of
    /// [`Thelen2003Curves::kinks`], and the fibre held at its shortest); 0 for the other sets. Where it differs between a
    /// Ros3 step's ends, the step crossed a kink.
    fn kink_sides(&self, e: &Eval) -> u8 {
        let Curves::Thelen(t) = &self.curves else { return 0 };
        let held = if e.l_m <= self.pen.l_min && e.v_m == 0.0 { 128 } else { 0 };
        let g = t.kinks(e.eps, e.l_m / self.params.l0, e.afl, e.f_act);
        g.iter().enumerate().fold(held, |m, (j, &x)| m | (u8::from(x > 0.0) << j))
    }

    /// Which smooth piece of the curves an evaluation is on (Thelen2003: [`Thelen2003Curves::piece`], and the fibre held
    /// at its shortest); 0 for the other sets.
    #[cfg(test)]
    fn piece(&self, e: &Eval) -> u8 {
        let Curves::Thelen(t) = &self.curves else { return 0 };
        let held = if e.l_m <= self.pen.l_min && e.v_m == 0.0 { 128 } else { 0 };
        t.piece(e.eps, e.l_m / self.params.l0, e.afl, e.f_act) | held
    }

    /// Ros3 from `ta` to `tb` in two halves, each again in halves (`depth` times) while its ends lie on different
    /// sides of a kink (`piece_at`: [`Self::kink_sides`]; `piece_a` at `ta`).
    #[allow(clippy::too_many_arguments)]
    fn ros3_halves(
        &self,
        ode: &Rhs<'_>,
        jac: &crate::ode::JacobianFn<'_, 2>,
        ta: f64,
        tb: f64,
        y: &mut [f64; 2],
        piece_a: u8,
        depth: u32,
        opts: &OdeOptions,
        piece_at: &dyn Fn(f64, &[f64; 2]) -> u8,
    ) -> Result<(), crate::ode::OdeError> {
        let mid = 0.5 * (ta + tb);
        for (a, b) in [(ta, mid), (mid, tb)] {
            let (ya, pa) = (*y, if a == ta { piece_a } else { piece_at(a, y) });
            integrate_with_jacobian(ode, jac, a, b, y, opts)?;
            if depth > 1 && piece_at(b, y) != pa {
                *y = ya;
                self.ros3_halves(ode, jac, a, b, y, pa, depth - 1, opts, piece_at)?;
            }
        }
        Ok(())
    }

    /// Thelen2003 below rtol 1e-6: Dormand-Prince 5(4) on every step. Otherwise Dormand-Prince when the step is well
    /// inside its stability interval, the Rosenbrock method ROS3 otherwise down to rtol 1e-7 (L-stable; for two states
    /// cheaper than Radau5 there, see `ROS3_DOWN_TO`), Dormand-Prince again below: the fibre's rate constant
    /// |d(dl/dt)/dl| (a finite difference at the step's start)
    /// grows as 1/(a f_l) for these force-velocity inverses (~1e3 1/s at minimum activation).
    /// Also returns the evaluation at the step's start, which the integrator's first call reuses.
    fn choose_method(&self, i: &MuscleInputs, y: [f64; 2], h: f64) -> (OdeMethod, Eval) {
        let d = 1e-6;
        let e0 = self.eval(i.u, i.l_mt, i.v_mt, y[0], y[1]);
        // Thelen2003 below rtol 1e-6: Dormand-Prince whatever the stiffness (so no probe). Its steps cut at the curves'
        // kinks (`dopri5::Kinks`), its error follows rtol; Ros3's third order needs more right-hand sides there, and
        // where the fibre is stiff (a near 0) Dormand-Prince's stability-bound steps cost less than Ros3's (Millard 2013
        // benchmark, 10 ms steps, a = 0, rtol 1e-7: 1.74 M instructions per simulated second against 3.86 M).
        if matches!(self.curves, Curves::Thelen(_)) && self.params.rtol < THELEN_ROS3_DOWN_TO {
            return (OdeMethod::Dopri5, e0);
        }
        // Below Ros3's range every step is Dormand-Prince: no probe.
        if self.params.rtol < ROS3_DOWN_TO {
            return (OdeMethod::Dopri5, e0);
        }
        // The activation's rate constant alone decides a step longer than 1/max_rate (7.7 ms for Thelen2003's
        // defaults): no probe of the fibre's then (`f64::max` drops a NaN, so the choice is the one the probe made).
        let lam = if self.act.max_rate() * h > 1.0 {
            self.act.max_rate()
        } else {
            let e1 = self.eval(i.u, i.l_mt, i.v_mt, y[0], y[1] + d);
            ((e1.dl - e0.dl) / d).abs().max(self.act.max_rate())
        };
        if lam.is_finite() && lam * h <= 1.0 {
            (OdeMethod::Dopri5, e0)
        } else {
            (OdeMethod::Ros3, e0)
        }
    }
}

/// The state equations over one communication step.
struct Rhs<'a> {
    m: &'a OpenSimMuscle,
    inputs: MuscleInputs,
    rates: InputRates,
    second: SecondRates,
    t0: f64,
    /// (y0, f(t0, y0)), already evaluated by `choose_method` (a pure function: the memo returns what
    /// evaluating again would).
    start: ([f64; 2], [f64; 2]),
    /// Thelen2003's curves, for the explicit steps' cuts at their kinks ([`dopri5::Kinks`]); `None` for the other sets.
    thelen: Option<&'a Thelen2003Curves>,
    /// (strain, fibre length [m], a f_l, active fibre force) at the point evaluated last (Thelen2003 only).
    last: Cell<[f64; 4]>,
    /// The same at y0.
    start_last: [f64; 4],
}

impl dopri5::Kinks<2> for Rhs<'_> {
    #[inline]
    fn kinks(&self) -> Option<[f64; dopri5::KINKS]> {
        let [eps, l_m, afl, f] = self.last.get();
        // (Thelen2003's three; the rest never change sign)
        self.thelen.map(|t| {
            let [g0, g1, g2] = t.kinks(eps, l_m / self.m.params.l0, afl, f);
            [g0, g1, g2, 1.0, 1.0]
        })
    }
}

impl ODE<f64, [f64; 2]> for Rhs<'_> {
    #[inline]
    fn diff(&self, t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
        if t == self.t0 && *y == self.start.0 {
            *dy = self.start.1;
            if self.thelen.is_some() {
                self.last.set(self.start_last);
            }
            return;
        }
        let i = self.second.at(&self.inputs, &self.rates, t - self.t0);
        let e = self.m.eval(i.u, i.l_mt, i.v_mt, y[0], y[1]);
        dy[0] = e.da;
        dy[1] = e.dl;
        if self.thelen.is_some() {
            self.last.set([e.eps, e.l_m, e.afl, e.f_act]);
        }
    }
}

#[cfg(test)]
mod tests;
