//! Normalised musculotendon curves of chapter section 2.1.
//!
//! Normalisation: force `F~ = F/F0`, fibre length `l~ = l_m/l0`, fibre velocity
//! `v~ = v_m/v0` with `v0 = l0/tau_c` and **lengthening positive**, tendon strain
//! `eps = (l_t - l_ts)/l_ts`.

use serde::{Deserialize, Serialize};

use super::spline::NaturalCubicSpline;
use super::MuscleError;

// ---------------------------------------------------------------------------------------------
// Exponential-linear spring (chapter 2.1.1 / 2.1.3)
// ---------------------------------------------------------------------------------------------

/// The chapter's exponential-linear spring, eqs. (2.1.1) and (2.1.3):
///
/// ```text
/// F(x) = 0                                        x <  x_s
///      = (k_l/k_e) [exp(k_e (x - x_s)) - 1]       x_s <= x < x_c
///      = k_lin (x - x_c) + F_c                    x >= x_c
/// ```
///
/// made C¹ at `x_c`: `F_c = (k_l/k_e)[exp(k_e (x_c - x_s)) - 1]` and
/// `k_lin = k_l exp(k_e (x_c - x_s))`. Its stiffness as a function of force is the
/// chapter's (2.1.2): `K(F) = k_e F + k_l` for `F < F_c`, `k_lin` beyond.
///
/// Units are the caller's (here: normalised force over normalised length or strain; the
/// ocular model uses it in its own units for F_pe and the tendon K_t(F_t) = k_te F_t + k_tl).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ExpLinearSpring {
    /// Exponential shape constant k_e [1/length unit].
    pub k_e: f64,
    /// Stiffness at slack, k_l [force/length].
    pub k_l: f64,
    /// Slack length x_s (no force below it).
    pub x_s: f64,
    /// Transition length x_c from the exponential to the linear part.
    pub x_c: f64,
    /// Linear stiffness k_lin = k_l exp(k_e (x_c - x_s)) [force/length] (C¹ by construction).
    pub k_lin: f64,
    /// Force at the transition F_c.
    pub f_c: f64,
}

impl ExpLinearSpring {
    fn check(name: &'static str, v: f64, why: &str) -> Result<(), MuscleError> {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(MuscleError::InvalidParameter { name, value: v, why: why.to_string() })
        }
    }

    /// From the transition length `x_c`; the linear stiffness follows from C¹ continuity.
    pub fn from_transition_length(k_e: f64, k_l: f64, x_s: f64, x_c: f64) -> Result<Self, MuscleError> {
        Self::check("k_e", k_e, "the exponential shape constant must be positive and finite")?;
        Self::check("k_l", k_l, "the slack stiffness must be positive and finite")?;
        if !x_s.is_finite() {
            return Err(MuscleError::InvalidParameter { name: "x_s", value: x_s, why: "slack length must be finite".into() });
        }
        if !(x_c.is_finite() && x_c >= x_s) {
            return Err(MuscleError::InvalidParameter {
                name: "x_c",
                value: x_c,
                why: format!("the transition length must be finite and >= the slack length {x_s}"),
            });
        }
        let e = (k_e * (x_c - x_s)).exp();
        let (k_lin, f_c) = (k_l * e, k_l / k_e * (e - 1.0));
        if !(k_lin.is_finite() && f_c.is_finite()) {
            return Err(MuscleError::InvalidParameter { name: "x_c", value: x_c, why: "exp(k_e (x_c - x_s)) overflows".into() });
        }
        Ok(Self { k_e, k_l, x_s, x_c, k_lin, f_c })
    }

    /// From the linear stiffness `k_lin >= k_l`; the transition is where the exponential's
    /// slope reaches it: `x_c = x_s + ln(k_lin/k_l)/k_e`, i.e. force `F_c = (k_lin - k_l)/k_e`.
    pub fn from_linear_stiffness(k_e: f64, k_l: f64, x_s: f64, k_lin: f64) -> Result<Self, MuscleError> {
        Self::check("k_e", k_e, "the exponential shape constant must be positive and finite")?;
        Self::check("k_l", k_l, "the slack stiffness must be positive and finite")?;
        if !(k_lin.is_finite() && k_lin >= k_l) {
            return Err(MuscleError::InvalidParameter {
                name: "k_lin",
                value: k_lin,
                why: format!("the linear stiffness must be finite and >= the slack stiffness k_l = {k_l}"),
            });
        }
        Self::from_transition_length(k_e, k_l, x_s, x_s + (k_lin / k_l).ln() / k_e)
    }

    /// Force at length `x`.
    #[inline]
    pub fn force(&self, x: f64) -> f64 {
        if x < self.x_s {
            0.0
        } else if x < self.x_c {
            self.k_l / self.k_e * (self.k_e * (x - self.x_s)).exp_m1()
        } else {
            self.f_c + self.k_lin * (x - self.x_c)
        }
    }

    /// Stiffness dF/dx at length `x` (0 below slack; the kink at slack is the model's).
    #[inline]
    pub fn stiffness(&self, x: f64) -> f64 {
        if x < self.x_s {
            0.0
        } else if x < self.x_c {
            self.k_l * (self.k_e * (x - self.x_s)).exp()
        } else {
            self.k_lin
        }
    }

    /// Stiffness as a function of force, the chapter's (2.1.2) `K(F) = k_e F + k_l` below
    /// `F_c`, `k_lin` above. For `F <= 0` it returns `k_l` (the stiffness at slack).
    #[inline]
    pub fn stiffness_at_force(&self, f: f64) -> f64 {
        if f < self.f_c {
            self.k_e * f.max(0.0) + self.k_l
        } else {
            self.k_lin
        }
    }

    /// Inverse: the length at force `f` (`x_s` for `f <= 0`: a slack spring is taken at its
    /// slack length).
    #[inline]
    pub fn length(&self, f: f64) -> f64 {
        if f <= 0.0 {
            self.x_s
        } else if f < self.f_c {
            self.x_s + (f * self.k_e / self.k_l).ln_1p() / self.k_e
        } else {
            self.x_c + (f - self.f_c) / self.k_lin
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Generic tendon (chapter 2.1.4, 2.1.5)
// ---------------------------------------------------------------------------------------------

/// Strain at which the tendon ruptures (chapter, after 2.1.4).
pub const TENDON_RUPTURE_STRAIN: f64 = 0.1;

/// The chapter's generic tendon force-strain curve (2.1.4), `F~_t(eps)`.
///
/// `F~ = 0.10377 (e^{91 eps} - 1)` for `0 <= eps < eps*`, linear with slope 37.526 beyond.
/// The printed constants are rounded: the printed linear piece `37.526 eps - 0.26029` and the
/// exponential differ by ~1e-4 at the printed junction 0.01516. We keep the exponential and
/// the linear *slope* 37.526 as printed (also the SIMM tendon data's slope, 37.52) and put the
/// junction where the exponential's slope equals 37.526:
/// `eps* = ln(37.526/(91 * 0.10377))/91 = 0.0151627`, at force `F~* = 37.526/91 - 0.10377 =
/// 0.308606` (the chapter's 0.3086 in 2.1.5 and 2.2.8). The linear piece is then defined by
/// continuity of value and slope, `37.526 (eps - eps*) + F~*` (intercept -0.26039 vs. the
/// printed -0.26029), so forward, stiffness (2.1.5) and inverse (2.2.8) agree exactly.
pub fn generic_tendon() -> ExpLinearSpring {
    const K_E: f64 = 91.0;
    const C: f64 = 0.10377;
    const K_LIN: f64 = 37.526;
    ExpLinearSpring::from_linear_stiffness(K_E, K_E * C, 0.0, K_LIN).expect("generic tendon constants are valid")
}

// ---------------------------------------------------------------------------------------------
// Passive force-length
// ---------------------------------------------------------------------------------------------

/// Passive fibre force-length `F~_pe(l~)` of the generic muscle, the chapter's (2.1.1) form
/// fitted to the SIMM passive data (`simm_generic_muscle_curves.json`, `passive_force_length`,
/// points 0.999..1.75; the flat clamps at 2.0 beyond 1.75 are SIMM's, not physiology).
///
/// Fitted offline by least squares (Nelder-Mead over slack, k_e, k_l and transition length,
/// linear part C¹ by construction), residual RMS 0.005 F0 over the 8 points:
/// slack 1.1345 l0, k_e = 7.1384, k_l = 0.21585 F0/l0, transition 1.6461 l0, which gives a
/// linear stiffness 8.32 F0/l0 (the data's slope between 1.65 and 1.75 is 8.3).
pub fn generic_passive_force_length() -> ExpLinearSpring {
    ExpLinearSpring::from_transition_length(7.1384, 0.21585, 1.1345, 1.6461).expect("passive force-length constants are valid")
}

// ---------------------------------------------------------------------------------------------
// SIMM data (facts from opensim-core's Schutte1993 test model wrist.osim, via
// data/simm_generic_muscle_curves.json)
// ---------------------------------------------------------------------------------------------

const SIMM_FL_X: [f64; 17] =
    [-35.0, 0.0, 0.401, 0.402, 0.4035, 0.52725, 0.62875, 0.71875, 0.86125, 1.045, 1.2175, 1.43875, 1.61875, 1.62, 1.621, 2.2, 35.0];
const SIMM_FL_Y: [f64; 17] =
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.226667, 0.636667, 0.856667, 0.95, 0.993333, 0.77, 0.246667, 0.0, 0.0, 0.0, 0.0, 0.0];
const SIMM_FV_X: [f64; 41] = [
    -1.0, -0.95, -0.9, -0.85, -0.8, -0.75, -0.7, -0.65, -0.6, -0.55, -0.5, -0.45, -0.4, -0.35, -0.3, -0.25, -0.2, -0.15, -0.1, -0.05, 0.0,
    0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0,
];
const SIMM_FV_Y: [f64; 41] = [
    0.0, 0.010417, 0.021739, 0.034091, 0.047619, 0.0625, 0.078947, 0.097222, 0.117647, 0.140625, 0.166667, 0.196429, 0.230769, 0.270833,
    0.318182, 0.375, 0.444444, 0.53125, 0.642857, 0.791667, 1.0, 1.482014, 1.601571, 1.655791, 1.686739, 1.706751, 1.720753, 1.731099,
    1.739055, 1.745365, 1.75049, 1.754736, 1.758312, 1.761364, 1.763999, 1.766298, 1.768321, 1.770115, 1.771717, 1.773155, 1.774455,
];

// ---------------------------------------------------------------------------------------------
// Active force-length
// ---------------------------------------------------------------------------------------------

/// Choice of the active force-length curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ActiveForceLength {
    /// Natural cubic spline through the SIMM data (chapter: gait muscles).
    Spline,
    /// The chapter's parabola `1 - ((l~ - 1)/0.5)^2`, zero outside [0.5, 1.5] (ocular model).
    Parabola,
}

/// Fitted active force-length curve `f_l(l~)`, never negative.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum ActiveForceLengthCurve {
    Spline(NaturalCubicSpline),
    Parabola,
}

impl ActiveForceLengthCurve {
    pub fn new(kind: ActiveForceLength) -> Result<Self, MuscleError> {
        Ok(match kind {
            ActiveForceLength::Spline => {
                ActiveForceLengthCurve::Spline(NaturalCubicSpline::new("SIMM active force-length", &SIMM_FL_X, &SIMM_FL_Y)?)
            }
            ActiveForceLength::Parabola => ActiveForceLengthCurve::Parabola,
        })
    }

    /// `f_l(l~)` and its derivative (0 where the value is clamped at 0), for an analytic Jacobian.
    #[inline]
    pub fn eval_with_derivative(&self, l: f64) -> (f64, f64) {
        let (f, d) = match self {
            ActiveForceLengthCurve::Spline(s) => s.eval_with_derivative(l),
            ActiveForceLengthCurve::Parabola => {
                let d = (l - 1.0) / 0.5;
                (1.0 - d * d, -4.0 * d)
            }
        };
        if f > 0.0 {
            (f, d)
        } else {
            (0.0, 0.0)
        }
    }

    /// `f_l(l~)`. The natural spline rings slightly below zero next to its zero-valued
    /// knots; the value is clamped at 0 (a fibre cannot push actively).
    #[inline]
    pub fn eval(&self, l: f64) -> f64 {
        match self {
            ActiveForceLengthCurve::Spline(s) => s.eval(l).max(0.0),
            ActiveForceLengthCurve::Parabola => {
                let d = (l - 1.0) / 0.5;
                (1.0 - d * d).max(0.0)
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Force-velocity
// ---------------------------------------------------------------------------------------------

/// Choice of the force-velocity curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum ForceVelocity {
    /// Natural cubic spline through the SIMM data (chapter: gait muscles), extended
    /// linearly with its end slopes beyond `v~ = ±1`.
    Spline,
    /// Hill's hyperbola for shortening and a hyperbola to the eccentric limit `f_max` for
    /// lengthening, C¹ at `v~ = 0`; see [`HillForceVelocity`].
    Hill {
        /// Hill's `a/F0` (= `b/v0`), dimensionless; 0.25 is the classic typical value
        /// (Hill 1938; Zajac 1989, "A = 0.25" for most muscles).
        a: f64,
        /// Eccentric force limit as a multiple of F0 (chapter: "approximately 1.8 F0").
        f_max: f64,
    },
}

impl ForceVelocity {
    /// Hill's curve with `A = 0.25`, `f_max = 1.8`.
    pub const HILL_DEFAULT: ForceVelocity = ForceVelocity::Hill { a: 0.25, f_max: 1.8 };
}

/// Hill-type force-velocity `f_v(v~)`, strictly increasing on the whole real line:
///
/// * shortening `-1 <= v~ <= 0`: Hill's hyperbola `(1 + v~)/(1 - v~/A)` (Hill 1938 in
///   normalised form; `f_v(-1) = 0`, slope at 0 is `1 + 1/A`);
/// * lengthening `0 <= v~ <= 1`: `(1 + c f_max v~)/(1 + c v~)`, the hyperbola rising to the
///   eccentric limit `f_max` of FitzHugh (1977) and Thelen (2003, eq. 7, as in OpenSim's
///   `Thelen2003Muscle`) written as a function of v~; Thelen sets its slope at 0 to twice
///   Hill's, here `c = (1 + 1/A)/(f_max - 1)` makes it equal to Hill's slope, so the curve is
///   C¹ at `v~ = 0` (the chapter's curve is smooth there);
/// * beyond `v~ = -1` and `v~ = 1`: linear with the end slope (as OpenSim's curves are
///   extrapolated), so `f_v` has no flat asymptote and its inverse exists for every real
///   argument, needed by the massless model (2.2.8).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HillForceVelocity {
    pub a: f64,
    pub f_max: f64,
    c: f64,
    /// Slope at v~ = -1: A/(1+A).
    slope_lo: f64,
    /// Value and slope at v~ = +1.
    f_hi: f64,
    slope_hi: f64,
}

impl HillForceVelocity {
    pub fn new(a: f64, f_max: f64) -> Result<Self, MuscleError> {
        if !(a.is_finite() && a > 0.0) {
            return Err(MuscleError::InvalidParameter {
                name: "force_velocity.a",
                value: a,
                why: "Hill's a/F0 must be positive and finite (typical 0.25)".into(),
            });
        }
        if !(f_max.is_finite() && f_max > 1.0) {
            return Err(MuscleError::InvalidParameter {
                name: "force_velocity.f_max",
                value: f_max,
                why: "the eccentric force limit must exceed the isometric force 1 (typical 1.8)".into(),
            });
        }
        let c = (1.0 + 1.0 / a) / (f_max - 1.0);
        let slope_lo = a / (1.0 + a);
        let f_hi = (1.0 + c * f_max) / (1.0 + c);
        let slope_hi = c * (f_max - 1.0) / ((1.0 + c) * (1.0 + c));
        Ok(Self { a, f_max, c, slope_lo, f_hi, slope_hi })
    }

    #[inline]
    pub fn eval_with_derivative(&self, v: f64) -> (f64, f64) {
        if v < -1.0 {
            (self.slope_lo * (v + 1.0), self.slope_lo)
        } else if v <= 0.0 {
            let den = 1.0 - v / self.a;
            ((1.0 + v) / den, (1.0 + 1.0 / self.a) / (den * den))
        } else if v <= 1.0 {
            let den = 1.0 + self.c * v;
            ((1.0 + self.c * self.f_max * v) / den, self.c * (self.f_max - 1.0) / (den * den))
        } else {
            (self.f_hi + self.slope_hi * (v - 1.0), self.slope_hi)
        }
    }

    /// `f_v^{-1}(f)` in closed form, for every real `f`.
    #[inline]
    pub fn inverse(&self, f: f64) -> f64 {
        if f < 0.0 {
            f / self.slope_lo - 1.0
        } else if f <= 1.0 {
            (f - 1.0) / (1.0 + f / self.a)
        } else if f <= self.f_hi {
            (f - 1.0) / (self.c * (self.f_max - f))
        } else {
            1.0 + (f - self.f_hi) / self.slope_hi
        }
    }
}

/// Fitted force-velocity curve `f_v(v~)`, lengthening positive, strictly increasing with
/// non-zero slope everywhere so that `f_v^{-1}` is defined for every real argument.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum ForceVelocityCurve {
    Spline(NaturalCubicSpline),
    Hill(HillForceVelocity),
}

impl ForceVelocityCurve {
    pub fn new(kind: ForceVelocity) -> Result<Self, MuscleError> {
        match kind {
            ForceVelocity::Spline => {
                let s = NaturalCubicSpline::new("SIMM force-velocity", &SIMM_FV_X, &SIMM_FV_Y)?;
                // The natural spline through the SIMM data is strictly increasing (checked
                // here, and by a test): the data's sharp knee at v~ = 0 (slope 4.2 left, 9.6
                // right) does not make it overshoot. Its inverse is then unique. Were it not,
                // construction fails rather than giving an ambiguous inverse.
                let n = SIMM_FV_X.len();
                if !s.is_monotone_increasing(true) || s.derivative(SIMM_FV_X[0]) <= 0.0 || s.derivative(SIMM_FV_X[n - 1]) <= 0.0 {
                    return Err(MuscleError::InvalidCurve {
                        curve: "SIMM force-velocity".into(),
                        why: "the natural cubic spline is not strictly increasing, so f_v^-1 \
                              would be ambiguous"
                            .into(),
                    });
                }
                Ok(ForceVelocityCurve::Spline(s))
            }
            ForceVelocity::Hill { a, f_max } => Ok(ForceVelocityCurve::Hill(HillForceVelocity::new(a, f_max)?)),
        }
    }

    /// `f_v(v~)` and its derivative.
    #[inline]
    pub fn eval_with_derivative(&self, v: f64) -> (f64, f64) {
        match self {
            ForceVelocityCurve::Spline(s) => s.eval_with_derivative(v),
            ForceVelocityCurve::Hill(h) => h.eval_with_derivative(v),
        }
    }

    /// `f_v(v~)`.
    #[inline]
    pub fn eval(&self, v: f64) -> f64 {
        self.eval_with_derivative(v).0
    }

    /// `f_v^{-1}(f)` for every real `f` (exact inverse of [`Self::eval`]).
    #[inline]
    pub fn inverse(&self, f: f64) -> f64 {
        match self {
            ForceVelocityCurve::Spline(s) => s.inverse_increasing(f),
            ForceVelocityCurve::Hill(h) => h.inverse(f),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fd(f: impl Fn(f64) -> f64, x: f64) -> f64 {
        let h = 1e-7 * (1.0 + x.abs());
        (f(x + h) - f(x - h)) / (2.0 * h)
    }

    #[test]
    fn tendon_values_at_chapter_points() {
        let t = generic_tendon();
        // Junction: the chapter's 0.01516 and 0.3086.
        assert!((t.x_c - 0.01516).abs() < 5e-6, "eps* = {}", t.x_c);
        assert!((t.f_c - 0.3086).abs() < 1e-4, "F* = {}", t.f_c);
        assert!((t.k_lin - 37.526).abs() < 1e-12);
        // F~ = 1 near eps = 0.0336 (Zajac's 0.033).
        let e1 = t.length(1.0);
        assert!((e1 - 0.0336).abs() < 1e-4, "eps(F=1) = {e1}");
        // Exponential piece is exactly the chapter's formula.
        for e in [0.0, 0.003, 0.01, 0.015] {
            assert!((t.force(e) - 0.10377 * ((91.0 * e).exp() - 1.0)).abs() < 1e-14);
        }
        // Linear piece within 1.1e-4 of the printed 37.526 eps - 0.26029.
        for e in [0.02, 0.05, 0.099] {
            assert!((t.force(e) - (37.526 * e - 0.26029)).abs() < 1.1e-4);
        }
        assert_eq!(t.force(-0.01), 0.0);
        assert_eq!(t.stiffness(-0.01), 0.0);
    }

    #[test]
    fn tendon_c1_inverse_and_stiffness() {
        let t = generic_tendon();
        let xc = t.x_c;
        let d = 1e-9;
        assert!((t.force(xc - d) - t.force(xc + d)).abs() < 1e-7);
        assert!((t.stiffness(xc - d) - t.stiffness(xc + d)).abs() < 1e-5);
        for i in 0..=200 {
            let e = 0.1 * i as f64 / 200.0;
            // (central difference only away from the kink at slack)
            let f = t.force(e);
            assert!((t.length(f) - e).abs() < 1e-13, "inverse at {e}");
            if i > 0 {
                assert!((t.stiffness(e) - fd(|x| t.force(x), e)).abs() < 1e-5 * t.stiffness(e).max(1.0));
            }
            // (2.1.5): K~(F~) = 91 (F~ + 0.10377) below the junction, 37.526 above.
            let k = if f < t.f_c { 91.0 * (f + 0.10377) } else { 37.526 };
            assert!((t.stiffness_at_force(f) - k).abs() < 1e-10);
            assert!((t.stiffness_at_force(f) - t.stiffness(e)).abs() < 1e-9);
        }
    }

    #[test]
    fn exp_linear_spring_c1_and_zero_below_slack() {
        let s = ExpLinearSpring::from_transition_length(5.0, 0.3, 1.0, 1.4).unwrap();
        assert_eq!(s.force(0.9), 0.0);
        assert_eq!(s.force(1.0), 0.0);
        let d = 1e-9;
        assert!((s.force(1.4 - d) - s.force(1.4 + d)).abs() < 1e-7);
        assert!((s.stiffness(1.4 - d) - s.stiffness(1.4 + d)).abs() < 1e-6);
        let s2 = ExpLinearSpring::from_linear_stiffness(5.0, 0.3, 1.0, s.k_lin).unwrap();
        assert!((s2.x_c - 1.4).abs() < 1e-12);
        // K(F) = k_e F + k_l is the stiffness.
        for x in [1.1, 1.3, 1.39, 1.6] {
            assert!((s.stiffness_at_force(s.force(x)) - s.stiffness(x)).abs() < 1e-9);
            assert!((s.length(s.force(x)) - x).abs() < 1e-12);
        }
        assert!(ExpLinearSpring::from_transition_length(-1.0, 0.3, 1.0, 1.4).is_err());
        assert!(ExpLinearSpring::from_transition_length(1.0, 0.3, 1.0, 0.9).is_err());
        assert!(ExpLinearSpring::from_linear_stiffness(1.0, 0.3, 1.0, 0.1).is_err());
    }

    #[test]
    fn passive_fit_matches_simm_points() {
        let p = generic_passive_force_length();
        let pts = [(1.0, 0.0), (1.25, 0.035), (1.35, 0.12), (1.45, 0.26), (1.55, 0.55), (1.65, 1.17), (1.75, 2.0)];
        for (x, y) in pts {
            assert!((p.force(x) - y).abs() < 0.011, "F_pe({x}) = {} vs {y}", p.force(x));
        }
        assert_eq!(p.force(1.1), 0.0);
    }

    #[test]
    fn active_force_length_curves() {
        let par = ActiveForceLengthCurve::new(ActiveForceLength::Parabola).unwrap();
        assert_eq!(par.eval(1.0), 1.0);
        assert!((par.eval(1.25) - 0.75).abs() < 1e-15);
        assert_eq!(par.eval(0.4), 0.0);
        assert_eq!(par.eval(1.6), 0.0);
        let sp = ActiveForceLengthCurve::new(ActiveForceLength::Spline).unwrap();
        for (&x, &y) in SIMM_FL_X.iter().zip(&SIMM_FL_Y) {
            assert!((sp.eval(x) - y).abs() < 1e-12);
        }
        for i in 0..=400 {
            let l = -1.0 + 4.0 * i as f64 / 400.0;
            let v = sp.eval(l);
            assert!((0.0..=1.01).contains(&v), "f_l({l}) = {v}");
        }
    }

    #[test]
    fn hill_force_velocity_closed_forms() {
        let h = HillForceVelocity::new(0.25, 1.8).unwrap();
        assert_eq!(h.eval_with_derivative(0.0).0, 1.0);
        assert!(h.eval_with_derivative(-1.0).0.abs() < 1e-15);
        // (1 + v)/(1 - v/A) at v = -0.5: 0.5/3
        assert!((h.eval_with_derivative(-0.5).0 - 0.5 / 3.0).abs() < 1e-15);
        assert!((h.eval_with_derivative(-0.25).0 - 0.75 / 2.0).abs() < 1e-15);
        // C¹ at 0, slope 1 + 1/A = 5.
        let (_, dl) = h.eval_with_derivative(-1e-12);
        let (_, dr) = h.eval_with_derivative(1e-12);
        assert!((dl - 5.0).abs() < 1e-9 && (dr - 5.0).abs() < 1e-9);
        // Lengthening rises towards f_max: the hyperbola part (no extension) at large v.
        let c = 5.0 / 0.8;
        let v = 1.0;
        assert!((h.eval_with_derivative(v).0 - (1.0 + c * 1.8 * v) / (1.0 + c * v)).abs() < 1e-15);
        assert!(h.eval_with_derivative(1.0).0 < 1.8 && h.eval_with_derivative(1.0).0 > 1.65);
        // C¹ at the extension joints.
        for j in [-1.0, 1.0] {
            let a = h.eval_with_derivative(j - 1e-10);
            let b = h.eval_with_derivative(j + 1e-10);
            assert!((a.0 - b.0).abs() < 1e-8 && (a.1 - b.1).abs() < 1e-7, "at {j}");
        }
        for i in 0..=100 {
            let v = -1.0 + 2.0 * i as f64 / 100.0;
            assert!((h.eval_with_derivative(v).1 - fd(|x| h.eval_with_derivative(x).0, v)).abs() < 1e-5);
        }
        assert!(HillForceVelocity::new(0.0, 1.8).is_err());
        assert!(HillForceVelocity::new(0.25, 1.0).is_err());
    }

    #[test]
    fn force_velocity_inverse_is_identity_for_both_curves() {
        for kind in [ForceVelocity::Spline, ForceVelocity::HILL_DEFAULT] {
            let fv = ForceVelocityCurve::new(kind).unwrap();
            assert!((fv.eval(0.0) - 1.0).abs() < 1e-15);
            for i in 0..=400 {
                let v = -3.0 + 6.0 * i as f64 / 400.0;
                let f = fv.eval(v);
                let back = fv.inverse(f);
                assert!((back - v).abs() < 1e-10, "{kind:?}: v = {v}, f = {f}, back = {back}");
            }
            for f in [-1e12, -1e3, -1.0, 0.0, 1.79, 1.8, 2.5, 1e3, 1e12, f64::MAX / 1e10] {
                let v = fv.inverse(f);
                assert!(v.is_finite(), "{kind:?}: f_v^-1({f}) = {v}");
            }
        }
    }

    #[test]
    fn simm_force_velocity_spline_data_and_eccentric_plateau() {
        let fv = ForceVelocityCurve::new(ForceVelocity::Spline).unwrap();
        for (&x, &y) in SIMM_FV_X.iter().zip(&SIMM_FV_Y) {
            assert!((fv.eval(x) - y).abs() < 1e-12);
        }
        assert!((fv.eval(1.0) - 1.774455).abs() < 1e-12);
        if let ForceVelocityCurve::Spline(s) = &fv {
            assert!(s.is_monotone_increasing(true));
        }
    }
}
