//! The tibia frame built from joint-centre positions, and conversion of loads into it.
//!
//! A gait model knows the knee and ankle joint centres and the loads in its own (global or
//! segment) frame; [`TibiaFrame`] turns them into the tibia frame of [`crate::stress`]:
//! origin at the knee centre, ζ towards the ankle centre, η the component of an "anterior" hint
//! perpendicular to ζ, ξ = ζ × η.

use super::loads::{MuscleLoad, TibiaLoads};
use super::vec3::Vec3;
use super::StressError;
use crate::v3::{cross, dot, scale, sub};
use serde::{Deserialize, Serialize};

/// An orthonormal tibia frame expressed in some global frame (components `[x, y, z]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TibiaFrame {
    /// Knee joint centre C_1, global coordinates, m.
    pub origin: [f64; 3],
    /// Unit vectors ζ (distal), η (anterior), ξ = ζ × η, in global components.
    pub zeta: [f64; 3],
    pub eta: [f64; 3],
    pub xi: [f64; 3],
    /// |C_1 C_n|, m.
    pub length: f64,
}

impl TibiaFrame {
    /// Frame from the knee and ankle joint centres and an anterior direction (any vector not
    /// parallel to the shank; only its part perpendicular to ζ is used). The global frame must be
    /// right-handed.
    pub fn from_joint_centres(knee: [f64; 3], ankle: [f64; 3], anterior: [f64; 3]) -> Result<Self, StressError> {
        if !knee.iter().chain(&ankle).chain(&anterior).all(|v| v.is_finite()) {
            return Err(StressError::NonFinite("joint centre or anterior direction".into()));
        }
        let d = sub(ankle, knee);
        let length = dot(d, d).sqrt();
        if !(length > 0.0) {
            return Err(StressError::BadLength(length));
        }
        let zeta = scale(1.0 / length, d);
        let perp = sub(anterior, scale(dot(anterior, zeta), zeta));
        let n = dot(perp, perp).sqrt();
        if !(n > 1e-9 * dot(anterior, anterior).sqrt()) || !(n > 0.0) {
            return Err(StressError::BadOption("anterior direction is parallel to the shank (or zero)".into()));
        }
        let eta = scale(1.0 / n, perp);
        let xi = cross(zeta, eta);
        Ok(TibiaFrame { origin: knee, zeta, eta, xi, length })
    }

    /// The frame of a model that already holds the tibia's axes (a segment's rotation columns, orthonormal and
    /// right-handed, ξ = ζ × η): taken as they are, so the model's loads in it are exactly its own dot products.
    pub fn from_axes(origin: [f64; 3], zeta: [f64; 3], eta: [f64; 3], xi: [f64; 3], length: f64) -> Self {
        debug_assert!({
            let orthonormal = |a: [f64; 3], b: [f64; 3], d: f64| (dot(a, b) - d).abs() < 1e-9;
            let c = cross(zeta, eta);
            orthonormal(zeta, zeta, 1.0) && orthonormal(eta, eta, 1.0) && orthonormal(zeta, eta, 0.0) && orthonormal(c, xi, 1.0)
        });
        TibiaFrame { origin, zeta, eta, xi, length }
    }

    /// A sagittal-plane model with global x forward, y up (z = x × y, to the right): the shank
    /// from knee `(x, y)` to ankle `(x, y)`, η the forward normal of the shank in that plane.
    /// ξ is then +z (lateral for a right leg, medial for a left one).
    pub fn sagittal(knee: [f64; 2], ankle: [f64; 2]) -> Result<Self, StressError> {
        let d = [ankle[0] - knee[0], ankle[1] - knee[1]];
        // Forward normal: rotate the distal direction by +90° about z: (dx, dy) -> (-dy, dx).
        TibiaFrame::from_joint_centres([knee[0], knee[1], 0.0], [ankle[0], ankle[1], 0.0], [-d[1], d[0], 0.0])
    }

    /// Global vector -> tibia-frame components.
    pub fn vector(&self, v: [f64; 3]) -> Vec3 {
        Vec3::new(dot(v, self.zeta), dot(v, self.eta), dot(v, self.xi))
    }

    /// Global point -> tibia-frame coordinates.
    pub fn point(&self, p: [f64; 3]) -> Vec3 {
        self.vector(sub(p, self.origin))
    }

    /// Tibia-frame vector -> global components.
    pub fn to_global(&self, v: Vec3) -> [f64; 3] {
        std::array::from_fn(|i| v.zeta * self.zeta[i] + v.eta * self.eta[i] + v.xi * self.xi[i])
    }

    /// Loads given in global components (forces N, moments N m, attachment points m) -> [`TibiaLoads`].
    /// Each muscle is `(name, attachment point, force on the tibia)`.
    pub fn loads(
        &self,
        knee_force: [f64; 3],
        knee_moment: [f64; 3],
        ankle_force: [f64; 3],
        ankle_moment: [f64; 3],
        muscles: &[(String, [f64; 3], [f64; 3])],
    ) -> TibiaLoads {
        TibiaLoads {
            knee_force: self.vector(knee_force),
            knee_moment: self.vector(knee_moment),
            ankle_force: self.vector(ankle_force),
            ankle_moment: self.vector(ankle_moment),
            muscles: muscles
                .iter()
                .map(|(name, p, f)| MuscleLoad { name: name.clone(), attachment: self.point(*p), force: self.vector(*f) })
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stress_frame_is_orthonormal_right_handed_and_maps_the_sagittal_plane() {
        // Shank tilted forward by 20°: knee at (0.1, 0.5), ankle below and behind it.
        let th = 20f64.to_radians();
        let l = 0.4428;
        let knee = [0.1, 0.5];
        let ankle = [knee[0] - l * th.sin(), knee[1] - l * th.cos()];
        let f = TibiaFrame::sagittal(knee, ankle).unwrap();
        assert!((f.length - l).abs() < 1e-12);
        for (a, b, v) in [(f.zeta, f.zeta, 1.0), (f.eta, f.eta, 1.0), (f.xi, f.xi, 1.0), (f.zeta, f.eta, 0.0), (f.eta, f.xi, 0.0)] {
            assert!((dot(a, b) - v).abs() < 1e-12);
        }
        assert!((dot(cross(f.zeta, f.eta), f.xi) - 1.0).abs() < 1e-12);
        assert!((f.xi[2] - 1.0).abs() < 1e-12, "ξ is +z (right) in a sagittal model");
        assert!(f.eta[0] > 0.9, "η points forward");
        // The ankle is at (L, 0, 0); a vertical body-weight push down on the tibia is mostly +ζ.
        let a = f.point([ankle[0], ankle[1], 0.0]);
        assert!((a.zeta - l).abs() < 1e-12 && a.eta.abs() < 1e-12 && a.xi.abs() < 1e-12);
        let w = f.vector([0.0, -750.0, 0.0]);
        assert!((w.zeta - 750.0 * th.cos()).abs() < 1e-9 && (w.eta - 750.0 * th.sin()).abs() < 1e-9);
        // Round trip.
        let v = Vec3::new(1.0, -2.0, 3.0);
        assert!((f.vector(f.to_global(v)) - v).norm() < 1e-12);
        // A sagittal moment about +z is M_ξ.
        assert!((f.vector([0.0, 0.0, 5.0]).xi - 5.0).abs() < 1e-12);
        let loads = f.loads(
            [0.0, -750.0, 0.0],
            [0.0; 3],
            [0.0, 750.0, 0.0],
            [0.0; 3],
            &[("soleus".into(), [knee[0], knee[1] - 0.1, 0.0], [0.0, -2000.0, 0.0])],
        );
        assert!((loads.knee_force - w).norm() < 1e-9 && (loads.muscles[0].attachment.zeta - 0.1 * th.cos()).abs() < 1e-12);
    }

    #[test]
    fn stress_frame_bad_input_is_error() {
        assert!(matches!(TibiaFrame::sagittal([0.0, 0.0], [0.0, 0.0]), Err(StressError::BadLength(_))));
        assert!(matches!(TibiaFrame::sagittal([f64::NAN, 0.0], [0.0, -0.4]), Err(StressError::NonFinite(_))));
        assert!(matches!(TibiaFrame::from_joint_centres([0.0; 3], [0.0, -0.4, 0.0], [0.0, 1.0, 0.0]), Err(StressError::BadOption(_))));
    }
}
