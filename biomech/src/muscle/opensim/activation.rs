//! First-order activation dynamics of OpenSim's Thelen2003Muscle and Millard2012EquilibriumMuscle,
//! after OpenSim 4.6 `OpenSim/Actuators/MuscleFirstOrderActivationDynamicModel.cpp` (class
//! `MuscleFirstOrderActivationDynamicModel`), which is Thelen (2003)'s eq. (1)-(2):
//!
//! ```text
//! da/dt = (u - a)/tau,  tau = tau_act (0.5 + 1.5 a)   if u > a
//!                           = tau_deact/(0.5 + 1.5 a) otherwise
//! ```
//!
//! with the activation clamped to [a_min, 1] wherever it is used, also inside tau.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct FirstOrderActivation {
    /// activation_time_constant [s].
    pub tau_act: f64,
    /// deactivation_time_constant [s].
    pub tau_deact: f64,
    /// minimum_activation [1].
    pub a_min: f64,
}

impl FirstOrderActivation {
    /// The activation the fibre sees (the class's `clampActivation`).
    #[inline]
    pub fn clamp(&self, a: f64) -> f64 {
        a.clamp(self.a_min, 1.0)
    }

    /// da/dt [1/s] (the class's `calcDerivative`). The excitation is taken at least a_min: OpenSim
    /// requires min_control >= minimum_activation of these muscles, so a master keeping to that
    /// never sees the difference, and below it OpenSim's activation state would drift below a_min
    /// without bound (the rate is computed from the clamped activation) while the force stays at
    /// a_min's.
    #[inline]
    pub fn rate(&self, u: f64, a: f64) -> f64 {
        let u = u.clamp(self.a_min, 1.0);
        let a = self.clamp(a);
        let tau = if u > a { self.tau_act * (0.5 + 1.5 * a) } else { self.tau_deact / (0.5 + 1.5 * a) };
        (u - a) / tau
    }

    /// (∂/∂u, ∂/∂a) of [`Self::rate`] in closed form (the side of u = a that `rate` takes; 0 where a clamp holds the
    /// argument; at a clamp's end half the inside's slope, the mean of the two one-sided ones, as a central difference).
    #[inline]
    pub fn rate_slopes(&self, u: f64, a: f64) -> (f64, f64) {
        let weight = |x: f64| {
            if x > self.a_min && x < 1.0 {
                1.0
            } else if x == self.a_min || x == 1.0 {
                0.5
            } else {
                0.0
            }
        };
        let (u_free, a_free) = (weight(u), weight(a));
        let (u, a) = (u.clamp(self.a_min, 1.0), self.clamp(a));
        let s = 0.5 + 1.5 * a;
        let (d_du, d_da) = if u > a {
            // (u - a)/(tau_act s)
            let tau = self.tau_act * s;
            (1.0 / tau, (-s - 1.5 * (u - a)) / (tau * s))
        } else {
            // (u - a) s/tau_deact
            (s / self.tau_deact, (1.5 * (u - a) - s) / self.tau_deact)
        };
        (u_free * d_du, a_free * d_da)
    }

    /// The fastest rate constant |d(da/dt)/da| over [a_min, 1] [1/s], for the integrator's choice.
    pub fn max_rate(&self) -> f64 {
        (1.0 / (self.tau_act * (0.5 + 1.5 * self.a_min))).max(2.0 / self.tau_deact)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed-form slopes against central differences of the rate, on both sides of u = a and inside the clamps.
    #[test]
    fn rate_slopes_match_central_differences() {
        let f = FirstOrderActivation { tau_act: 0.015, tau_deact: 0.05, a_min: 0.01 };
        for &(u, a) in &[(0.8, 0.3), (0.2, 0.6), (0.5, 0.05), (0.05, 0.9), (1.0, 0.4)] {
            let (du, da) = f.rate_slopes(u, a);
            let h = 1e-7;
            let num_du = (f.rate(u + h, a) - f.rate(u - h, a)) / (2.0 * h);
            let num_da = (f.rate(u, a + h) - f.rate(u, a - h)) / (2.0 * h);
            assert!((da - num_da).abs() < 1e-6 * num_da.abs().max(1.0), "u {u} a {a}: {da} vs {num_da}");
            if u + h < 1.0 {
                assert!((du - num_du).abs() < 1e-6 * num_du.abs().max(1.0), "u {u} a {a}: {du} vs {num_du}");
            }
        }
        // held by the clamps: no slope; at a clamp's end half the inside's
        assert_eq!(f.rate_slopes(0.5, 0.0).1, 0.0);
        assert_eq!(f.rate_slopes(0.0, 0.5).0, 0.0);
        assert_eq!(f.rate_slopes(1.0, 0.4).0, 0.5 * f.rate_slopes(1.0 - 1e-12, 0.4).0);
    }
}
