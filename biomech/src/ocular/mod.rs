//! Horizontal saccadic eye plant of chapter section 3 ("Ocular Dynamics"): globe with
//! lateral (agonist of abduction, muscle 1) and medial (muscle 2) recti, each a Hill-type
//! muscle with mass in series with a nonlinear tendon, driven by pulse-step innervation.
//!
//! The curves are the `crate::muscle` building blocks: [`crate::muscle::ExpLinearSpring`]
//! for the passive elasticity (2.1.1) and the tendon's K_t(F_t) = k_te F_t + k_tl (2.1.2),
//! the chapter's parabola f_l (`ActiveForceLength::Parabola`), Hill's hyperbola
//! [`crate::muscle::HillForceVelocity`] (used forward: the with-mass model has no f_v⁻¹),
//! the fibre-mass rule `MuscleParams::default_mass`; integration by [`crate::ode`].
//!
//! Units and conventions: see [`params`]. State: [`OcularState`].

mod error;
pub mod neural;
pub mod params;
pub mod plant;
pub mod sim;
#[cfg(test)]
mod tests;

pub use error::OcularError;
pub use neural::{NeuralDrive, PulseStep, MAX_PULSE_WIDTH};
pub use params::{OcularParams, PulseStepRule, RectusParams};
pub use plant::{activation_rate_two_tau, MuscleForces, OcularPlant, OcularState, N_STATES};
pub use sim::{simulate, SaccadeMetrics, Trajectory};
