//! The musculotendon's parameters: the contraction model and [`MuscleParams`] with their defaults and sources.

use super::*;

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
    /// or Ros3 by a stiffness estimate for the massless one; see `Muscle::choose_method`). A forced
    /// Dopri5 on the massless model is `ode::dopri5` (cut at the curves' kinks), on the with-mass
    /// model the crate's.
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
