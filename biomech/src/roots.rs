//! The root finder of the muscles' and the eye's bracketed scalar equations: Illinois (modified regula
//! falsi), with a bisection step wherever the secant point leaves the bracket. (Not through it, on purpose:
//! the gait table's build-time tendon-slack bisection, which converges to the last bit and which the walk's
//! recorded cost is held to; DeGroote's equilibrium, which follows OpenSim's own bisection.)
//!
//! Written here rather than taken from a crate: the roots it serves (the muscle's force balance on a fibre
//! bracket, the eye's static equilibria) are on brackets found by the model, with residuals that fail (a
//! non-finite force) in ways the caller must hear about; the Rust crates for this (e.g. `roots`) are not
//! maintained, and the method is twenty lines. Illinois keeps regula falsi's guaranteed bracket and converges
//! superlinearly (order about 1.44) on the smooth monotone residuals here, where bisection needs ~45 halvings.

use std::fmt;

/// Why [`bracketed`] found no root.
#[derive(Debug, Clone, PartialEq)]
pub enum RootError {
    /// The residual is not finite at `x`.
    NotFinite { x: f64, f: f64 },
    /// f(lo) and f(hi) have the same sign.
    NoSignChange { lo: f64, hi: f64, f_lo: f64, f_hi: f64 },
}

impl fmt::Display for RootError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            RootError::NotFinite { x, f: y } => write!(f, "residual is not finite at {x} ({y})"),
            RootError::NoSignChange { lo, hi, f_lo, f_hi } => write!(f, "no sign change on [{lo}, {hi}]: residuals {f_lo}, {f_hi}"),
        }
    }
}

impl std::error::Error for RootError {}

/// Illinois iterations on the bracket [a, b] with residuals `fa`, `fb` of opposite sign (either order), until
/// `done(a, b)` or `max_iter` evaluations; returns the bracket end with the smaller |f| (as the iteration holds
/// it: Illinois may have halved the kept end's residual) and whether `done` held.
/// A residual `f` refuses with `Err` (passed on at once).
pub(crate) fn illinois<E>(
    mut f: impl FnMut(f64) -> Result<f64, E>,
    mut a: f64,
    mut b: f64,
    mut fa: f64,
    mut fb: f64,
    done: impl Fn(f64, f64) -> bool,
    max_iter: usize,
) -> Result<(f64, bool), E> {
    let mut side = 0i32;
    let mut converged = false;
    for _ in 0..max_iter {
        if done(a, b) {
            converged = true;
            break;
        }
        let mut c = (a * fb - b * fa) / (fb - fa);
        if !(c > a.min(b) && c < a.max(b) && c.is_finite()) {
            c = 0.5 * (a + b);
        }
        let fc = f(c)?;
        if fc == 0.0 {
            return Ok((c, true));
        }
        // Illinois: when the same end is kept twice, halve the other's residual so the secant moves it.
        if (fc < 0.0) == (fa < 0.0) {
            a = c;
            fa = fc;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            b = c;
            fb = fc;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
    }
    converged |= done(a, b);
    Ok((if fa.abs() < fb.abs() { a } else { b }, converged))
}

/// The root of `f` on the bracket [a, b], a < b, with residuals `fa`, `fb` of opposite sign, to round-off: until
/// the bracket is 1e-15 (1 + |b|) wide or 200 evaluations; the end with the smaller |f|. For residuals that are
/// finite on the bracket (the caller's scan has checked them), as the muscles' force balances.
pub(crate) fn to_round_off(f: impl Fn(f64) -> f64, a: f64, b: f64, fa: f64, fb: f64) -> f64 {
    let done = |a: f64, b: f64| (b - a).abs() <= 1e-15 * (1.0 + b.abs());
    match illinois(|x| Ok::<f64, std::convert::Infallible>(f(x)), a, b, fa, fb, done, 200) {
        Ok((x, _)) => x,
        Err(never) => match never {},
    }
}

/// The root of `f` on [lo, hi] to `xtol` (the final bracket's width), f(lo) and f(hi) of opposite sign; a
/// residual that is not finite anywhere it is evaluated is an error. At most 200 evaluations (the bracket
/// then is what they left, returned as it is: each step at least keeps the bracket).
pub fn bracketed(mut f: impl FnMut(f64) -> f64, lo: f64, hi: f64, xtol: f64) -> Result<f64, RootError> {
    let mut eval = |x: f64| {
        let y = f(x);
        if y.is_finite() {
            Ok(y)
        } else {
            Err(RootError::NotFinite { x, f: y })
        }
    };
    let (f_lo, f_hi) = (eval(lo)?, eval(hi)?);
    if f_lo == 0.0 {
        return Ok(lo);
    }
    if f_hi == 0.0 {
        return Ok(hi);
    }
    if f_lo.signum() == f_hi.signum() {
        return Err(RootError::NoSignChange { lo, hi, f_lo, f_hi });
    }
    illinois(eval, lo, hi, f_lo, f_hi, |a, b| (b - a).abs() <= xtol, 200).map(|(x, _)| x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_of_closed_forms_to_the_tolerance() {
        // sqrt(2), a root at a bracket's end, a decreasing residual, a flat-then-steep one (Illinois' hard case)
        let r = bracketed(|x| x * x - 2.0, 0.0, 2.0, 1e-14).unwrap();
        assert!((r - 2f64.sqrt()).abs() <= 1e-14, "{r}");
        assert_eq!(bracketed(|x| x - 1.0, 1.0, 3.0, 1e-12).unwrap(), 1.0);
        let r = bracketed(|x| (-x).exp() - 0.5, 0.0, 5.0, 1e-13).unwrap();
        assert!((r - 2f64.ln()).abs() <= 1e-13, "{r}");
        let r = bracketed(|x: f64| x.powi(9) - 1e-9, -1.0, 2.0, 1e-12).unwrap();
        assert!((r - 0.1).abs() <= 1e-10, "{r}");
    }

    #[test]
    fn illinois_takes_far_fewer_evaluations_than_bisection() {
        let mut n = 0;
        bracketed(
            |x| {
                n += 1;
                x.exp() - 3.0
            },
            0.0,
            2.0,
            1e-14,
        )
        .unwrap();
        assert!(n < 20, "{n} evaluations (bisection: 49)");
    }

    #[test]
    fn refusals_name_the_cause() {
        assert!(matches!(bracketed(|x| x * x + 1.0, -1.0, 1.0, 1e-9), Err(RootError::NoSignChange { .. })));
        let e = bracketed(|x| if x > 0.3 { f64::NAN } else { x - 0.5 }, 0.0, 1.0, 1e-9).unwrap_err();
        assert!(matches!(e, RootError::NotFinite { x, .. } if x == 1.0), "{e}");
        let e = bracketed(|x| if (0.2..0.6).contains(&x) { f64::INFINITY } else { x - 0.5 }, 0.0, 1.0, 1e-9).unwrap_err();
        assert!(e.to_string().contains("not finite"), "{e}");
    }
}
