//! The massless musculotendon (2.2.8) run backwards: the activation and excitation that make the
//! tendon force follow a given history along a given path. This is the inversion step of the
//! chapter's coarse controls (section 4): the static optimisation gives F_t(t), the path gives
//! l_mt(t) and v_mt(t), and (2.2.8) with (2.1) solved for a and u gives the starting controls.
//!
//! Given F~_t = F_t/F0 and its rate, the tendon strain gives the fibre's projection and so l_m and
//! alpha; (2.2.8)'s tendon equation dF~_t/dt = K~_t(F~_t)/l_ts (v_mt - v_m/cos alpha) gives v_m;
//! the fibre's force balance F~_t/cos alpha - F~_pe = a f_l f_v(v_m/v0) gives a; and (2.1)
//! da/dt = [u - (beta + (1 - beta) u) a]/tau_act gives u = (tau_act da/dt + beta a)/(1 - (1 - beta) a).

use super::{Contraction, Muscle, MuscleError};

/// What the fibre must do to carry a tendon force along a path at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InverseSample {
    /// Activation that gives the force; may exceed 1 (the force is beyond the fibre) or fall
    /// below a_min (the passive fibre alone carries more), see `feasible`.
    pub a: f64,
    /// Fibre length [m] and lengthening velocity [m/s].
    pub l_m: f64,
    pub v_m: f64,
    /// cos(alpha).
    pub cos_alpha: f64,
    /// Normalised passive fibre force.
    pub f_pe: f64,
    /// Whether a lies in [a_min, 1].
    pub feasible: bool,
}

impl Muscle {
    /// The fibre state and activation that give tendon force `f_t` [N] rising at `df_t` [N/s] on
    /// a path of length `l_mt` [m] lengthening at `v_mt` [m/s] (massless model only).
    pub fn inverse_massless(&self, f_t: f64, df_t: f64, l_mt: f64, v_mt: f64) -> Result<InverseSample, MuscleError> {
        let p = &self.params;
        if p.contraction != Contraction::Massless {
            return Err(MuscleError::InvalidParameter {
                name: "contraction",
                value: 2.0,
                why: "the inversion is written for the massless model (2.2.8)".into(),
            });
        }
        for (name, v) in [("f_t", f_t), ("df_t", df_t), ("l_mt", l_mt), ("v_mt", v_mt)] {
            if !v.is_finite() {
                return Err(MuscleError::InvalidInput { name, value: v, why: "must be finite".into() });
            }
        }
        if f_t < 0.0 {
            return Err(MuscleError::InvalidInput { name: "f_t", value: f_t, why: "a tendon pulls: F_t >= 0".into() });
        }
        self.check_path(l_mt)?;
        let ft = f_t / p.f0;
        let eps = self.tendon.length(ft);
        if eps >= super::TENDON_RUPTURE_STRAIN {
            return Err(MuscleError::TendonRupture { strain: eps });
        }
        let (l_m, cos_a, _) = self.fibre_from_projection(l_mt - p.l_ts * (1.0 + eps));
        let k = self.tendon.stiffness_at_force(ft);
        // The tendon equation solved for the fibre speed (a slack tendon, k = 0 at F_t = 0 on
        // the exponential toe's limit, leaves the fibre to follow the path).
        let v_m = if k > 0.0 { cos_a * (v_mt - (df_t / p.f0) * p.l_ts / k) } else { cos_a * v_mt };
        let ln = l_m / p.l0;
        let f_pe = self.passive.force(ln);
        let fv = self.fv.eval(v_m / self.v0);
        let fl = self.fl_eff(ln);
        let a = (ft / cos_a - f_pe) / (fl * fv);
        Ok(InverseSample { a, l_m, v_m, cos_alpha: cos_a, f_pe, feasible: (p.a_min..=1.0).contains(&a) })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::muscle::{activation_rate, excitation_for_activation_rate, MuscleInputs, MuscleParams, MuscleState};

    /// Forward (2.2.8) at the inverted state gives back the prescribed dF_t/dt: the inversion is
    /// the model's own force balance and tendon equation read the other way.
    #[test]
    fn inversion_reproduces_the_forward_rate() {
        let m = Muscle::new(MuscleParams { f0: 3000.0, l0: 0.05, alpha0: 0.4, l_ts: 0.25, ..MuscleParams::default() }).unwrap();
        let p = m.params().clone();
        for &(ft, dft, dl, v_mt) in &[(0.3, 2.0, 0.0, 0.0), (0.6, -3.0, 0.005, 0.1), (0.1, 0.5, -0.004, -0.2)] {
            let l_mt = p.l0 * p.alpha0.cos() + p.l_ts * 1.02 + dl;
            let s = m.inverse_massless(ft * p.f0, dft * p.f0, l_mt, v_mt).unwrap();
            assert!(s.feasible, "{s:?}");
            let state = MuscleState { a: s.a, f_t: ft * p.f0, l_m: 0.0, v_m: 0.0, l_mt };
            let d = m.derivatives(&state, &MuscleInputs { u: 0.5, l_mt, v_mt }).unwrap();
            assert!((d.df_t - dft * p.f0).abs() < 1e-6 * p.f0, "dF_t/dt {} vs {}", d.df_t, dft * p.f0);
        }
    }

    /// (2.1) solved for u gives back the activation rate it was solved for.
    #[test]
    fn excitation_for_a_rate_inverts_the_activation_dynamics() {
        let (tau, beta) = (0.015, 0.25);
        for &(a, da) in &[(0.2, 5.0), (0.7, -10.0), (0.05, 0.0)] {
            let u = excitation_for_activation_rate(a, da, tau, beta);
            assert!((activation_rate(u, a, tau, beta) - da).abs() < 1e-9, "a {a} da {da} u {u}");
        }
    }

    #[test]
    fn the_with_mass_model_is_refused() {
        let m = Muscle::new(MuscleParams { contraction: Contraction::WithMass, ..MuscleParams::default() }).unwrap();
        assert!(m.inverse_massless(0.5, 0.0, 0.2273, 0.0).is_err());
    }
}
