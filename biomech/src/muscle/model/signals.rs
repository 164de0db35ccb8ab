//! What passes in and out of a [`Muscle`]: inputs (and their rates over a step), state, derivatives, outputs.

use super::*;

/// Inputs, held over a communication step: excitation u in [0, 1], path length l_mt [m] and
/// path lengthening speed v_mt [m/s] at the step's start; l_mt is extrapolated with v_mt.
/// [`InputRates`] make them change over the step instead.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MuscleInputs {
    pub u: f64,
    pub l_mt: f64,
    pub v_mt: f64,
}

/// How the inputs change over a communication step (a co-simulation master's input derivatives, FMI
/// 2.0 `fmi2SetRealInputDerivatives`): with tau = t - t_n, the excitation is u + du tau (clamped to
/// [0, 1]) and the path is the quadratic l_mt + v_mt tau + a_mt tau^2/2 with speed v_mt + a_mt tau,
/// consistent with each other. Zero (the default) is what [`Muscle::advance`] does: u held, the path
/// extrapolated linearly with v_mt held, bit for bit.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct InputRates {
    /// du/dt [1/s].
    pub du: f64,
    /// d(v_mt)/dt, the path's acceleration [m/s^2].
    pub a_mt: f64,
}

impl InputRates {
    /// The checks every muscle's step makes of its time, step size and these rates (the chapter's muscle and the
    /// OpenSim sets alike), before its own checks of the inputs.
    pub(crate) fn check_step(&self, t: f64, h: f64) -> Result<(), MuscleError> {
        if !t.is_finite() {
            return Err(MuscleError::InvalidInput { name: "t", value: t, why: "time must be finite [s]".into() });
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(MuscleError::InvalidInput { name: "h", value: h, why: "step size must be positive and finite [s]".into() });
        }
        if !(self.du.is_finite() && self.a_mt.is_finite()) {
            let (name, value) = if self.du.is_finite() { ("a_mt", self.a_mt) } else { ("du", self.du) };
            return Err(MuscleError::InvalidInput { name, value, why: "input rates must be finite".into() });
        }
        Ok(())
    }
}

impl MuscleInputs {
    /// The inputs at `tau` into a step over which they change at `rates` (for zero rates the
    /// expressions of before rates existed, so that nothing changes in the last bit).
    #[inline]
    pub fn at(&self, rates: &InputRates, tau: f64) -> MuscleInputs {
        let u = if rates.du == 0.0 { self.u } else { (self.u + rates.du * tau).clamp(0.0, 1.0) };
        if rates.a_mt == 0.0 {
            MuscleInputs { u, l_mt: self.l_mt + self.v_mt * tau, v_mt: self.v_mt }
        } else {
            MuscleInputs { u, l_mt: self.l_mt + (self.v_mt + 0.5 * rates.a_mt * tau) * tau, v_mt: self.v_mt + rates.a_mt * tau }
        }
    }
}

/// The inputs' second derivatives over a step, beyond [`InputRates`]' first: d²u/dt² [1/s²] and the path's
/// jerk d²v_mt/dt² [m/s³] (a master's second input derivatives, FMI 2.0 section 4.2.1).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SecondRates {
    pub d2u: f64,
    pub j_mt: f64,
}

impl SecondRates {
    /// The check every muscle's step makes of these rates (the chapter's muscle and the OpenSim sets alike), after
    /// [`InputRates`]' own.
    pub(crate) fn check(&self) -> Result<(), MuscleError> {
        if !(self.d2u.is_finite() && self.j_mt.is_finite()) {
            let (name, value) = if self.d2u.is_finite() { ("j_mt", self.j_mt) } else { ("d2u", self.d2u) };
            return Err(MuscleError::InvalidInput { name, value, why: "input rates must be finite".into() });
        }
        Ok(())
    }

    /// The inputs at `tau` into a step from `start`: u + du tau + d2u tau²/2 (clamped to [0, 1]), the path
    /// l_mt + v tau + a tau²/2 + j tau³/6 with speed v + a tau + j tau²/2. With both second rates zero exactly
    /// [`MuscleInputs::at`] (its expressions, so nothing changes in the last bit).
    #[inline]
    pub fn at(&self, start: &MuscleInputs, rates: &InputRates, tau: f64) -> MuscleInputs {
        if self.d2u == 0.0 && self.j_mt == 0.0 {
            return start.at(rates, tau);
        }
        let u = (start.u + (rates.du + 0.5 * self.d2u * tau) * tau).clamp(0.0, 1.0);
        let l_mt = start.l_mt + (start.v_mt + (0.5 * rates.a_mt + self.j_mt * tau / 6.0) * tau) * tau;
        MuscleInputs { u, l_mt, v_mt: start.v_mt + (rates.a_mt + 0.5 * self.j_mt * tau) * tau }
    }
}

/// The inputs over one communication step: their values at its start and how they change over it (first and
/// second rates: a master's input derivatives). [`StepInputs::held`] is the step without input derivatives: u
/// held, the path extrapolated linearly with v_mt.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInputs {
    /// The inputs at the step's start.
    pub start: MuscleInputs,
    pub rates: InputRates,
    pub second: SecondRates,
}

impl StepInputs {
    /// `start` held over the step (the path extrapolated with v_mt).
    pub fn held(start: MuscleInputs) -> Self {
        Self { start, rates: InputRates::default(), second: SecondRates::default() }
    }

    /// `start` changing at the first `rates` only.
    pub fn with_rates(start: MuscleInputs, rates: InputRates) -> Self {
        Self { start, rates, second: SecondRates::default() }
    }
}

impl From<MuscleInputs> for StepInputs {
    fn from(start: MuscleInputs) -> Self {
        Self::held(start)
    }
}

/// State of one actuator. All four fields are always kept consistent by this module:
/// - massless: the states are `a` and `f_t`; `l_m`, `v_m` are derived (refreshed by
///   `equilibrium` and `advance`, ignored on input);
/// - with mass: the states are `a`, `l_m`, `v_m`; `f_t` is derived (ignored on input).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MuscleState {
    /// Activation a [-], in [0, 1].
    pub a: f64,
    /// Tendon force F_t [N].
    pub f_t: f64,
    /// Fibre length l_m [m].
    pub l_m: f64,
    /// Fibre velocity v_m [m/s], lengthening positive.
    pub v_m: f64,
    /// The path length l_mt [m] this state was computed for (see [`Muscle::conform`]).
    pub l_mt: f64,
}

/// Time derivatives of a [`MuscleState`]: `da` [1/s], `df_t` [N/s], `dl_m` [m/s],
/// `dv_m` [m/s^2]. For the massless model `dl_m = v_m` (derived) and `dv_m = 0` (not
/// defined by the model); for the with-mass model `df_t = K_t (v_mt - v_m/cos alpha)`
/// (derived).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MuscleDerivatives {
    pub da: f64,
    pub df_t: f64,
    pub dl_m: f64,
    pub dv_m: f64,
}

/// Outputs computed from a state and the inputs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MuscleOutputs {
    /// Tendon force F_t [N] (>= 0).
    pub f_t: f64,
    /// Activation a [-] (the state; the contractile element uses max(a, a_min)).
    pub a: f64,
    /// Fibre length l_m [m].
    pub l_m: f64,
    /// Fibre velocity v_m [m/s], lengthening positive.
    pub v_m: f64,
    /// Pennation angle alpha [rad].
    pub alpha: f64,
    /// Tendon length l_t [m].
    pub l_t: f64,
    /// Tendon strain eps = (l_t - l_ts)/l_ts [-] (0 when slack).
    pub tendon_strain: f64,
    /// F_t/F0 [-].
    pub f_t_norm: f64,
    /// Active fibre force F0 max(a, a_min) max(f_l, fl_min) f_v [N].
    pub f_active: f64,
    /// Passive fibre force F_pe (+ B_m v_m for the with-mass model) [N].
    pub f_passive: f64,
}
