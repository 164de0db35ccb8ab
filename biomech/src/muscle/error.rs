//! Errors of the musculotendon model. Every message says what was wrong and why it matters.
//!
//! The variants fall in three groups, so a caller (e.g. the FMI layer) can tell a bad model
//! set-up (`InvalidParameter`, `InvalidCurve`) from a bad input or a physically impossible
//! situation at run time (`InvalidInput`, `PathTooShort`, `TendonRupture`, `NoEquilibrium`,
//! `NonFiniteState`) and from a solver failure (`Integration`).

use std::fmt;

/// Error of the musculotendon model.
#[derive(Debug, Clone, PartialEq)]
pub enum MuscleError {
    /// A model parameter is outside its physical range (set-up error).
    InvalidParameter { name: &'static str, value: f64, why: String },
    /// Curve data cannot be fitted or inverted (set-up error).
    InvalidCurve { curve: String, why: String },
    /// An input (excitation, path length or speed, activation, step size, state) is not
    /// acceptable (run-time error of the caller).
    InvalidInput { name: &'static str, value: f64, why: String },
    /// The musculotendon path is shorter than slack tendon plus the shortest fibre at maximum
    /// pennation: no geometry exists.
    PathTooShort { l_mt: f64, min_l_mt: f64 },
    /// Tendon strain reached the rupture strain 0.1 (chapter 2.1.4).
    TendonRupture { strain: f64 },
    /// The static equilibrium solver found no force balance.
    NoEquilibrium { why: String },
    /// The integrated state became non-finite or left its physical range.
    NonFiniteState { why: String },
    /// The ODE solver failed.
    Integration { why: crate::ode::OdeError },
}

impl fmt::Display for MuscleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MuscleError::InvalidParameter { name, value, why } => {
                write!(f, "invalid muscle parameter {name} = {value}: {why}")
            }
            MuscleError::InvalidCurve { curve, why } => {
                write!(f, "invalid muscle curve '{curve}': {why}")
            }
            MuscleError::InvalidInput { name, value, why } => {
                write!(f, "invalid muscle input {name} = {value}: {why}")
            }
            MuscleError::PathTooShort { l_mt, min_l_mt } => write!(
                f,
                "musculotendon path length l_mt = {l_mt} m is shorter than {min_l_mt} m, the slack \
                 tendon plus the shortest fibre at maximum pennation: no geometry exists"
            ),
            MuscleError::TendonRupture { strain } => write!(
                f,
                "tendon strain {strain} reached the rupture strain 0.1 (chapter eq. 2.1.4): the \
                 tendon model is not valid there"
            ),
            MuscleError::NoEquilibrium { why } => {
                write!(f, "no static musculotendon equilibrium: {why}")
            }
            MuscleError::NonFiniteState { why } => write!(f, "invalid muscle state: {why}"),
            MuscleError::Integration { why } => write!(f, "muscle ODE integration failed: {why}"),
        }
    }
}

impl std::error::Error for MuscleError {}

impl MuscleError {
    /// True for errors of the model set-up (parameters, curves), false for run-time errors.
    pub fn is_parameter_error(&self) -> bool {
        matches!(self, MuscleError::InvalidParameter { .. } | MuscleError::InvalidCurve { .. })
    }
}
