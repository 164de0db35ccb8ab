//! Errors of the ocular plant. Every message says what was wrong and why it matters.

use std::fmt;

use crate::muscle::MuscleError;

/// Error of the ocular plant, its neural input, its equilibria and its integration.
#[derive(Debug, Clone, PartialEq)]
pub enum OcularError {
    /// A plant parameter is outside its physical range (set-up error).
    InvalidParameter { name: &'static str, value: f64, why: String },
    /// A pulse-step parameter is not acceptable (NaN, negative or absurd width, height
    /// outside [0, 1], ...).
    InvalidPulseStep { name: &'static str, value: f64, why: String },
    /// A run-time input (innervation, time, step size, state, amplitude) is not acceptable.
    InvalidInput { name: &'static str, value: f64, why: String },
    /// A building block of `crate::muscle` rejected its parameters.
    Muscle(MuscleError),
    /// No static equilibrium (force balance of globe, muscles and tendons) was found.
    NoEquilibrium { why: String },
    /// The pulse width that lands the eye on the target could not be found.
    NoPulseWidth { amplitude: f64, why: String },
    /// The integrated state became non-finite or left its physical range.
    NonFiniteState { why: String },
    /// The ODE solver failed.
    Integration { why: crate::ode::OdeError },
    /// A bounded computation (the pulse-width search of `OcularPlant::pulse_step_for`) used
    /// up its fixed work budget: `what` says which budget, `likely_cause` which parameter
    /// most probably made the plant that expensive (too stiff for the explicit integrator).
    BudgetExceeded { what: String, likely_cause: String },
}

impl fmt::Display for OcularError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OcularError::InvalidParameter { name, value, why } => {
                write!(f, "invalid ocular plant parameter {name} = {value}: {why}")
            }
            OcularError::InvalidPulseStep { name, value, why } => {
                write!(f, "invalid pulse-step parameter {name} = {value}: {why}")
            }
            OcularError::InvalidInput { name, value, why } => {
                write!(f, "invalid ocular plant input {name} = {value}: {why}")
            }
            OcularError::Muscle(e) => write!(f, "musculotendon building block: {e}"),
            OcularError::NoEquilibrium { why } => {
                write!(f, "no static equilibrium of the eye plant: {why}")
            }
            OcularError::NoPulseWidth { amplitude, why } => write!(f, "no pulse width lands a {amplitude} deg saccade on target: {why}"),
            OcularError::NonFiniteState { why } => write!(f, "invalid eye plant state: {why}"),
            OcularError::Integration { why } => write!(f, "eye plant ODE integration failed: {why}"),
            OcularError::BudgetExceeded { what, likely_cause } => {
                write!(f, "eye plant work budget exceeded: {what}; likely cause: {likely_cause}")
            }
        }
    }
}

impl std::error::Error for OcularError {}

impl From<MuscleError> for OcularError {
    fn from(e: MuscleError) -> Self {
        OcularError::Muscle(e)
    }
}
