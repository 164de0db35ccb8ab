//! The chapter's soft ground contact: its parameters.

use serde::{Deserialize, Serialize};

/// The chapter's soft constraints (section 4).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ContactParams {
    /// Heel spring stiffness, N/m (1.5e5) and damping, N s/m (1e3):
    /// `F_normal = −k z − c ż` for `z < 0`, 0 otherwise, on both heels, along n3.
    pub k_heel: f64,
    pub c_heel: f64,
    /// Swing-heel friction coefficient (0.5): `F = −μ |F_normal| sgn(ẋ)` along n1 (the ground
    /// line of the sagittal plane) while the swing heel is below ground.
    pub mu: f64,
    /// Smoothing speed of sgn(ẋ) (not in the chapter): `sgn(v) ≈ tanh(v / v_slip)`, so the
    /// friction force is continuous in the state and the ODE well posed; 5 mm/s.
    pub v_slip: f64,
    /// Flat-foot torsional spring (5696 N m/rad) and damper (38.19 N m s/rad):
    /// `T = −k δ − c δ'` when the swing heel is down (`z ≤ 0`) and `δ < 0`, δ the angle of the
    /// swing sole line with the ground (toe up positive); `T` turns the toe up.
    pub k_flat: f64,
    pub c_flat: f64,
    /// A heel deeper than this (m) is an invalid state.
    pub max_depth: f64,
}

impl Default for ContactParams {
    fn default() -> Self {
        Self { k_heel: 1.5e5, c_heel: 1e3, mu: 0.5, v_slip: 0.005, k_flat: 5696.0, c_flat: 38.19, max_depth: 0.05 }
    }
}
