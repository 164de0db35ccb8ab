//! Tibia stress post-processor (chapter section 4.1, "The Stress Analysis").
//!
//! The gait model is frozen at an instant; the tibia is a straight linear-elastic beam loaded by the
//! joint reactions at knee and ankle and by the muscle forces at their attachments. Internal forces
//! and moments follow from free-body equilibrium at N sections; the stresses at the anterior,
//! posterior, medial and lateral cortex follow from beam theory (axial + unsymmetric bending,
//! torsion, transverse shear by chord averages), with section properties computed numerically from a
//! parametric cross-section ([`tibia`]), or from one polygon given as data all along the bone
//! ([`tibia::SectionShape::Polygon`], e.g. an unsymmetric closed-form section whose I_ηξ is not zero), or
//! from published adult tibia data ([`published`], `SectionShape::Published`: principal axes that turn along
//! the shaft, I_ηξ ≠ 0).
//!
//! # The tibia frame (all inputs and outputs)
//!
//! * Origin at C_1, the knee joint centre (proximal end). C_n, the ankle joint centre, is at
//!   ζ = L. The ζ axis is the straight line C_1 → C_n, unit vector **ζ pointing distal**.
//!   Sections are perpendicular to ζ and their area centroids lie on the ζ axis (the parametric
//!   shape is placed that way; this is the chapter's picture, where C_i is the centre of gravity of
//!   section i and C_1, C_n are the joints).
//! * **η anterior** (perpendicular to ζ, towards the front of the shank).
//! * **ξ = ζ × η**, so (ζ, η, ξ) is right-handed. For a RIGHT tibia ξ points LATERAL; for a left
//!   tibia it points medial ([`tibia::Side`] relabels the medial/lateral cortex points; the parametric
//!   shape is symmetric about η, and the published one is mirrored, I_ηξ → −I_ηξ).
//!   In the ISB shank convention (x anterior, y superior, z to the right):
//!   ζ = −y, η = x, ξ = z. For a sagittal-plane gait model (x forward, y up), a shank load
//!   (F_x, F_y) in the shank's own frame becomes (F_ζ, F_η, F_ξ) = (−F_y, F_x, 0), and a sagittal moment
//!   M_z (counter-clockwise seen from the right, i.e. about +z) becomes M_ξ = M_z (right leg).
//! * [`TibiaFrame`] builds this frame from knee and ankle joint centres in a gait model's frame and
//!   converts loads into it.
//! * Vectors are [`Vec3`] with components `(zeta, eta, xi)`; SI units: m, N, N m.
//! * Loads are those exerted ON the tibia. Internal resultants `P`, `M` are those on the face with
//!   outward normal +ζ (what the distal piece exerts on the proximal one), moments about the section
//!   centroid: `P_ζ > 0` is tension.
//! * Stresses: σ_ζ tension positive; τ_ζη, τ_ζξ are the shear components on the +ζ face in the
//!   +η, +ξ directions. Results in MPa ([`CortexStress`]), components in Pa in
//!   [`section::PointStress`] and [`section::CrossSection::stress_at`].
//!
//! # Entry points
//!
//! [`analyse`] (one case) and [`analyse_with_and_without_muscles`] (the chapter's comparison with
//! the NM case, muscle forces left out). Reading of the chapter's equations: [`loads`] (internal
//! forces) and [`section`] (stresses; two sign/typo fixes: B = I_η I_ξ − I_ηξ², and the sign of the
//! torsional shear components).

// `!(x > 0.0)` is used on purpose throughout: it is also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod analysis;
pub mod count;
pub mod frame;
pub mod geometry;
pub mod loads;
pub mod published;
pub mod section;
pub mod tibia;
pub mod vec3;

#[cfg(test)]
mod tests;

pub use analysis::{
    analyse, analyse_with_and_without_muscles, Cortex, CortexStress, Extreme, PreparedTibia, SectionResult, StressOptions, StressResult,
    PA_PER_MPA,
};
pub use frame::TibiaFrame;
pub use loads::{AppliedLoads, DistributedLoad, MassDistribution, MuscleLoad, MuscleReactions, ResidualPolicy, TibiaLoads};
pub use section::{CrossSection, PointStress, SectionProperties, SectionResultants};
pub use tibia::{SectionShape, Side, Station, TibiaGeometry};
pub use vec3::Vec3;

use std::fmt;

/// Why a stress analysis could not be done.
#[derive(Debug, Clone, PartialEq)]
pub enum StressError {
    /// A NaN or infinite input; names the input.
    NonFinite(String),
    /// Bone length zero or negative, m.
    BadLength(f64),
    /// Fewer than 2 sections requested.
    TooFewSections(usize),
    /// A muscle attachment not on the bone.
    AttachmentOutsideBone { muscle: String, reason: String },
    /// A cross-section with no area, a hole through the wall, or a singular inertia tensor.
    DegenerateSection(String),
    /// Invalid shape parameters (stations, resolution).
    BadGeometry(String),
    /// Inputs not in equilibrium under [`ResidualPolicy::Reject`]: net force N, net moment N m.
    Unbalanced { force: f64, moment: f64 },
    /// An option out of range.
    BadOption(String),
}

impl fmt::Display for StressError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StressError::NonFinite(what) => write!(f, "tibia stress: {what} is NaN or infinite"),
            StressError::BadLength(l) => write!(f, "tibia stress: bone length {l} m must be positive"),
            StressError::TooFewSections(n) => write!(f, "tibia stress: {n} sections requested, need at least 2"),
            StressError::AttachmentOutsideBone { muscle, reason } => {
                write!(f, "tibia stress: attachment of muscle '{muscle}' is outside the bone: {reason}")
            }
            StressError::DegenerateSection(why) => write!(f, "tibia stress: degenerate cross-section: {why}"),
            StressError::BadGeometry(why) => write!(f, "tibia stress: bad tibia geometry: {why}"),
            StressError::Unbalanced { force, moment } => {
                write!(f, "tibia stress: loads are not in equilibrium (net force {force:.3} N, net moment {moment:.3} N m)")
            }
            StressError::BadOption(why) => write!(f, "tibia stress: bad option: {why}"),
        }
    }
}

impl std::error::Error for StressError {}
