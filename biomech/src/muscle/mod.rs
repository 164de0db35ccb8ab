//! Hill-type musculotendon actuator (chapter section 2): activation dynamics (2.1),
//! pennated fibre in series with an elastic tendon, and the two contraction models of 2.2:
//! the massless one with states (a, F_t), eq. (2.2.8), and the one with fibre mass with
//! states (a, l_m, v_m), eq. (2.2.7).
//!
//! Units are SI throughout: N, m, m/s, s, rad. Fibre velocity is **lengthening positive**.
//!
//! ```
//! use biomech::muscle::{Muscle, MuscleInputs, MuscleParams, StepInputs};
//! let m = Muscle::new(MuscleParams::default()).unwrap();
//! let p = m.params();
//! let inputs = MuscleInputs { u: 0.5, l_mt: p.l0 * p.alpha0.cos() + p.l_ts, v_mt: 0.0 };
//! let mut s = m.equilibrium(0.5, &inputs).unwrap();
//! m.advance(&mut s, None, 0.0, 0.01, &StepInputs::held(inputs)).unwrap();
//! let out = m.outputs(&s, &inputs).unwrap();
//! assert!(out.f_t > 0.0 && out.f_t < p.f0);
//! ```

pub mod curves;
mod error;
pub mod millard2013;
mod model;
pub mod opensim;
pub mod spline;

pub use curves::{
    ActiveForceLength, ActiveForceLengthCurve, ExpLinearSpring, ForceVelocity, ForceVelocityCurve, HillForceVelocity, TENDON_RUPTURE_STRAIN,
};
pub use error::MuscleError;
pub use model::{
    activation_rate, excitation_for_activation, excitation_for_activation_rate, steady_activation, Contraction, InputRates, InverseSample,
    Muscle, MuscleDerivatives, MuscleInputs, MuscleOutputs, MuscleParams, MuscleState, SecondRates, StepInputs,
};
