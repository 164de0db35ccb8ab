//! The chapter's activation dynamics (2.1) and the formulas derived from it.

/// The chapter's activation dynamics (2.1): da/dt = [u - (beta + (1 - beta) u) a]/tau_act.
#[inline]
pub fn activation_rate(u: f64, a: f64, tau_act: f64, beta: f64) -> f64 {
    (u - (beta + (1.0 - beta) * u) * a) / tau_act
}

/// The excitation that makes the activation change at `da_dt` from `a` under (2.1):
/// u (1 - (1 - beta) a) = tau_act da/dt + beta a. Not clamped: the caller decides what an
/// excitation outside [0, 1] means (an unreachable rate).
pub fn excitation_for_activation_rate(a: f64, da_dt: f64, tau_act: f64, beta: f64) -> f64 {
    (tau_act * da_dt + beta * a) / (1.0 - (1.0 - beta) * a)
}

/// The steady-state activation of a constant excitation `u` under (2.1): da/dt = 0 at
/// a_ss = u/(beta + (1 - beta) u).
pub fn steady_activation(u: f64, beta: f64) -> f64 {
    u / (beta + (1.0 - beta) * u)
}

/// The constant excitation whose steady-state activation is `a` under (2.1):
/// a_ss = u/(beta + (1 - beta) u)  <=>  u = a beta/(1 - a (1 - beta)).
pub fn excitation_for_activation(a: f64, beta: f64) -> f64 {
    a * beta / (1.0 - a * (1.0 - beta))
}
