//! A minimal 3-vector in tibia-frame components `(ζ, η, ξ)`.
//!
//! Hand-written rather than taken from nalgebra: the stress code needs only sums, scaling, dot and
//! cross products, named components read better against the chapter's symbols (`P_ζ`, `M_η`, ...),
//! and it keeps `biomech/Cargo.toml` (shared with the muscle work) untouched.

use serde::{Deserialize, Serialize};
use std::ops::{Add, AddAssign, Mul, Neg, Sub};

/// A vector in the tibia frame: `zeta` along the bone (distal positive), `eta` anterior,
/// `xi = ζ × η` (lateral for a right tibia). SI units of whatever it holds (m, N, N m).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Vec3 {
    pub zeta: f64,
    pub eta: f64,
    pub xi: f64,
}

impl Vec3 {
    pub const ZERO: Vec3 = Vec3 { zeta: 0.0, eta: 0.0, xi: 0.0 };
    /// Unit vector along the bone axis (proximal to distal).
    pub const ZETA: Vec3 = Vec3 { zeta: 1.0, eta: 0.0, xi: 0.0 };

    pub const fn new(zeta: f64, eta: f64, xi: f64) -> Self {
        Vec3 { zeta, eta, xi }
    }
    pub fn dot(self, o: Vec3) -> f64 {
        self.zeta * o.zeta + self.eta * o.eta + self.xi * o.xi
    }
    /// Right-handed cross product in the ordered basis (ζ, η, ξ): ζ × η = ξ, η × ξ = ζ, ξ × ζ = η.
    pub fn cross(self, o: Vec3) -> Vec3 {
        Vec3 {
            zeta: self.eta * o.xi - self.xi * o.eta,
            eta: self.xi * o.zeta - self.zeta * o.xi,
            xi: self.zeta * o.eta - self.eta * o.zeta,
        }
    }
    pub fn norm(self) -> f64 {
        self.dot(self).sqrt()
    }
    pub fn is_finite(self) -> bool {
        self.zeta.is_finite() && self.eta.is_finite() && self.xi.is_finite()
    }
}

impl Add for Vec3 {
    type Output = Vec3;
    fn add(self, o: Vec3) -> Vec3 {
        Vec3::new(self.zeta + o.zeta, self.eta + o.eta, self.xi + o.xi)
    }
}
impl AddAssign for Vec3 {
    fn add_assign(&mut self, o: Vec3) {
        *self = *self + o;
    }
}
impl Sub for Vec3 {
    type Output = Vec3;
    fn sub(self, o: Vec3) -> Vec3 {
        Vec3::new(self.zeta - o.zeta, self.eta - o.eta, self.xi - o.xi)
    }
}
impl Neg for Vec3 {
    type Output = Vec3;
    fn neg(self) -> Vec3 {
        Vec3::new(-self.zeta, -self.eta, -self.xi)
    }
}
impl Mul<f64> for Vec3 {
    type Output = Vec3;
    fn mul(self, s: f64) -> Vec3 {
        Vec3::new(self.zeta * s, self.eta * s, self.xi * s)
    }
}
impl Mul<Vec3> for f64 {
    type Output = Vec3;
    fn mul(self, v: Vec3) -> Vec3 {
        v * self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stress_vec3_basis_is_right_handed() {
        let e = Vec3::new(0.0, 1.0, 0.0);
        let x = Vec3::new(0.0, 0.0, 1.0);
        assert_eq!(Vec3::ZETA.cross(e), x);
        assert_eq!(e.cross(x), Vec3::ZETA);
        assert_eq!(x.cross(Vec3::ZETA), e);
    }
}
