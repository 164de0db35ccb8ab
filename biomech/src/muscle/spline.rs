//! Natural cubic spline, as the chapter uses for the SIMM muscle curves (section 2.1).
//!
//! Hand-written on purpose: no well-kept crate offers a *natural* cubic spline (second
//! derivative zero at both ends) with linear extrapolation and an allocation-free evaluator
//! cheaply, and the whole thing is one tridiagonal (Thomas) solve at construction plus a
//! binary search at evaluation, about 60 lines.

use serde::{Deserialize, Serialize};

use super::MuscleError;

/// A natural cubic spline through `(x_i, y_i)`, fitted once at construction.
///
/// Outside `[x_0, x_{n-1}]` it is extended linearly with the slope of the spline at that
/// end, so value and first derivative stay continuous everywhere.
///
/// Serialised as its knots and second derivatives only; the evaluation tables (polynomial
/// coefficients, knot slopes, uniform-grid lookup) are derived from them on construction and
/// on deserialisation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(from = "SplineData", into = "SplineData")]
pub struct NaturalCubicSpline {
    x: Vec<f64>,
    y: Vec<f64>,
    /// Second derivatives at the knots (`m_0 = m_{n-1} = 0`: natural boundary).
    m: Vec<f64>,
    /// Per interval i, the same cubic in power form of `s = t - x_i`:
    /// `y_i + s (b_i + s (c_i + s d_i))`, `[b_i, c_i, d_i]`. Why: evaluating it costs 3
    /// multiply-adds and no division, against ~20 operations and 2 divisions for the
    /// textbook form in `(x_{i+1} - t)/h`, `(t - x_i)/h`; the right-hand sides of the muscle
    /// models evaluate these splines several times each (a hot spot in callgrind).
    poly: Vec<[f64; 3]>,
    /// Slope of the spline at each knot (for the inverse's initial guess).
    slope: Vec<f64>,
    /// `1/h` when the knots are equally spaced (the SIMM force-velocity data, spacing 0.05),
    /// else 0: then the interval is found by one multiplication instead of a binary search.
    inv_h_uniform: f64,
}

/// The serialised form of a [`NaturalCubicSpline`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct SplineData {
    x: Vec<f64>,
    y: Vec<f64>,
    m: Vec<f64>,
}

impl From<SplineData> for NaturalCubicSpline {
    fn from(d: SplineData) -> Self {
        Self::with_tables(d.x, d.y, d.m)
    }
}

impl From<NaturalCubicSpline> for SplineData {
    fn from(s: NaturalCubicSpline) -> Self {
        SplineData { x: s.x, y: s.y, m: s.m }
    }
}

impl NaturalCubicSpline {
    /// Fits the spline. `name` names the curve in error messages.
    ///
    /// Errors if fewer than two points, lengths differ, a value is not finite, or the
    /// abscissae are not strictly increasing.
    pub fn new(name: &str, x: &[f64], y: &[f64]) -> Result<Self, MuscleError> {
        let bad = |why: String| MuscleError::InvalidCurve { curve: name.to_string(), why };
        let n = x.len();
        if n != y.len() {
            return Err(bad(format!("{} abscissae but {} ordinates", n, y.len())));
        }
        if n < 2 {
            return Err(bad(format!("a spline needs at least 2 points, got {n}")));
        }
        if let Some(i) = (0..n).find(|&i| !x[i].is_finite() || !y[i].is_finite()) {
            return Err(bad(format!("point {i} is not finite ({}, {})", x[i], y[i])));
        }
        if let Some(i) = (1..n).find(|&i| x[i] <= x[i - 1]) {
            return Err(bad(format!("abscissae must be strictly increasing, but x[{}] = {} <= x[{}] = {}", i, x[i], i - 1, x[i - 1])));
        }
        // Interior equations (i = 1..n-2):
        //   h_{i-1} m_{i-1} + 2 (h_{i-1} + h_i) m_i + h_i m_{i+1}
        //     = 6 [(y_{i+1} - y_i)/h_i - (y_i - y_{i-1})/h_{i-1}],   m_0 = m_{n-1} = 0.
        // The matrix is symmetric, strictly diagonally dominant: Thomas' algorithm is stable.
        let mut m = vec![0.0; n];
        if n > 2 {
            let k = n - 2;
            let mut diag = vec![0.0; k];
            let mut rhs = vec![0.0; k];
            for j in 0..k {
                let i = j + 1;
                let h0 = x[i] - x[i - 1];
                let h1 = x[i + 1] - x[i];
                diag[j] = 2.0 * (h0 + h1);
                rhs[j] = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
            }
            // Forward elimination; the off-diagonal of row j (to row j+1) is h_{j+1}.
            for j in 1..k {
                let off = x[j + 1] - x[j];
                let w = off / diag[j - 1];
                diag[j] -= w * off;
                rhs[j] -= w * rhs[j - 1];
            }
            // Back substitution.
            m[k] = rhs[k - 1] / diag[k - 1];
            for j in (0..k - 1).rev() {
                let off = x[j + 2] - x[j + 1];
                m[j + 1] = (rhs[j] - off * m[j + 2]) / diag[j];
            }
        }
        Ok(Self::with_tables(x.to_vec(), y.to_vec(), m))
    }

    /// The spline with its evaluation tables derived from knots and second derivatives.
    fn with_tables(x: Vec<f64>, y: Vec<f64>, m: Vec<f64>) -> Self {
        let n = x.len();
        let mut poly = Vec::with_capacity(n.saturating_sub(1));
        let mut slope = vec![0.0; n];
        for i in 0..n.saturating_sub(1) {
            let h = x[i + 1] - x[i];
            let b = (y[i + 1] - y[i]) / h - h * (2.0 * m[i] + m[i + 1]) / 6.0;
            poly.push([b, 0.5 * m[i], (m[i + 1] - m[i]) / (6.0 * h)]);
            slope[i] = b;
        }
        if n >= 2 {
            let i = n - 2;
            let h = x[i + 1] - x[i];
            slope[n - 1] = (y[i + 1] - y[i]) / h + h * (2.0 * m[i + 1] + m[i]) / 6.0;
        }
        let mut inv_h_uniform = 0.0;
        if n >= 3 {
            let h = (x[n - 1] - x[0]) / (n - 1) as f64;
            let uniform = (0..n).all(|i| (x[i] - (x[0] + i as f64 * h)).abs() <= 1e-9 * h);
            if uniform {
                inv_h_uniform = 1.0 / h;
            }
        }
        Self { x, y, m, poly, slope, inv_h_uniform }
    }

    /// Knot abscissae.
    pub fn knots(&self) -> &[f64] {
        &self.x
    }

    /// Knot ordinates.
    pub fn values(&self) -> &[f64] {
        &self.y
    }

    /// Index `i` of the interval `[x_i, x_{i+1}]` holding `t` (clamped to the end intervals):
    /// the last knot `<= t`, as a binary search would give it.
    #[inline]
    fn interval(&self, t: f64) -> usize {
        let n = self.x.len();
        if self.inv_h_uniform > 0.0 {
            // Equally spaced knots: the index from the spacing, then corrected by one where
            // rounding put it next to the right one (so the result is the binary search's).
            let g = ((t - self.x[0]) * self.inv_h_uniform).floor();
            let mut i = if g > 0.0 { (g as usize).min(n - 2) } else { 0 };
            if i > 0 && t < self.x[i] {
                i -= 1;
            } else if i + 2 < n && t >= self.x[i + 1] {
                i += 1;
            }
            return i;
        }
        // partition_point: first index whose knot is > t; binary search, no allocation.
        let p = self.x.partition_point(|&xi| xi <= t);
        p.saturating_sub(1).min(n - 2)
    }

    /// Slope at the first (`end = false`) or last knot.
    #[inline]
    fn end_slope(&self, last: bool) -> f64 {
        if last {
            self.slope[self.x.len() - 1]
        } else {
            self.slope[0]
        }
    }

    /// Value and first derivative of the cubic of interval `i` at `t`.
    #[inline]
    fn eval_in(&self, i: usize, t: f64) -> (f64, f64) {
        let [b, c, d] = self.poly[i];
        let s = t - self.x[i];
        (self.y[i] + s * (b + s * (c + s * d)), b + s * (2.0 * c + 3.0 * d * s))
    }

    /// Value and first derivative at `t`.
    #[inline]
    pub fn eval_with_derivative(&self, t: f64) -> (f64, f64) {
        let n = self.x.len();
        if t < self.x[0] {
            let s = self.end_slope(false);
            return (self.y[0] + s * (t - self.x[0]), s);
        }
        if t > self.x[n - 1] {
            let s = self.end_slope(true);
            return (self.y[n - 1] + s * (t - self.x[n - 1]), s);
        }
        self.eval_in(self.interval(t), t)
    }

    /// Value at `t`.
    #[inline]
    pub fn eval(&self, t: f64) -> f64 {
        self.eval_with_derivative(t).0
    }

    /// First derivative at `t`.
    pub fn derivative(&self, t: f64) -> f64 {
        self.eval_with_derivative(t).1
    }

    /// Second derivative at `t` (zero outside the knots, where the extension is linear).
    pub fn second_derivative(&self, t: f64) -> f64 {
        let n = self.x.len();
        if t < self.x[0] || t > self.x[n - 1] {
            return 0.0;
        }
        let i = self.interval(t);
        let h = self.x[i + 1] - self.x[i];
        let b = (t - self.x[i]) / h;
        (1.0 - b) * self.m[i] + b * self.m[i + 1]
    }

    /// Whether the spline is non-decreasing (`strict`: increasing) over its knot range,
    /// checked by the sign of its derivative: within each interval the derivative is a
    /// quadratic, so its minimum is at an end or at its vertex.
    pub fn is_monotone_increasing(&self, strict: bool) -> bool {
        let ok = |d: f64| if strict { d > 0.0 } else { d >= 0.0 };
        for i in 0..self.x.len() - 1 {
            let h = self.x[i + 1] - self.x[i];
            let (m0, m1) = (self.m[i], self.m[i + 1]);
            let mut candidates = [self.x[i], self.x[i + 1], self.x[i]];
            // d'(t) = second derivative, linear: zero where (1-b) m0 + b m1 = 0.
            if (m0 > 0.0) != (m1 > 0.0) && m0 != m1 {
                let b = m0 / (m0 - m1);
                candidates[2] = self.x[i] + b * h;
            }
            // Evaluate inside the interval (nudge the right end inward so interval() is i).
            for &c in &candidates {
                let c = c.min(self.x[i + 1]);
                let d = self.derivative_in(i, c);
                if !ok(d) {
                    return false;
                }
            }
        }
        true
    }

    fn derivative_in(&self, i: usize, t: f64) -> f64 {
        self.eval_in(i, t).1
    }

    /// Inverse on a strictly increasing spline: the `t` with `eval(t) = value`, for any real
    /// `value` (the linear extensions cover the rest of the line). Requires that
    /// [`Self::is_monotone_increasing`]`(true)` holds and both end slopes are positive; the
    /// caller checks that once at construction. Bracketing on the knot values, then a
    /// safeguarded Newton iteration inside the interval (bisection whenever Newton leaves
    /// the bracket), so it always converges.
    pub fn inverse_increasing(&self, value: f64) -> f64 {
        let n = self.x.len();
        if value <= self.y[0] {
            let s = self.end_slope(false);
            return self.x[0] + (value - self.y[0]) / s;
        }
        if value >= self.y[n - 1] {
            let s = self.end_slope(true);
            return self.x[n - 1] + (value - self.y[n - 1]) / s;
        }
        let p = self.y.partition_point(|&yi| yi <= value);
        let i = p.saturating_sub(1).min(n - 2);
        let (x0, x1) = (self.x[i], self.x[i + 1]);
        let (y0, y1) = (self.y[i], self.y[i + 1]);
        let h = x1 - x0;
        let dy = y1 - y0;
        // Initial guess: the cubic Hermite interpolant of the *inverse* over this interval
        // (end values and end slopes 1/f'), accurate to O(h^4), so that one or two Newton
        // steps on the spline's own cubic finish the job.
        let (sl, sr) = (self.slope[i], self.slope[i + 1]);
        let s = (value - y0) / dy;
        let (m0, m1) = (dy / (h * sl), dy / (h * sr));
        let (s2, s3) = (s * s, s * s * s);
        let mut tau = (s3 - 2.0 * s2 + s) * m0 + (-2.0 * s3 + 3.0 * s2) + (s3 - s2) * m1;
        if !(tau > 0.0 && tau < 1.0) {
            tau = s;
        }
        let (mut lo, mut hi) = (x0, x1);
        let mut t = x0 + tau * h;
        let r_tol = 4.0 * f64::EPSILON * (value.abs() + 1.0);
        // Newton converges quadratically here (f' > 0 and bounded on the interval): once a
        // step is below 1e-8 of the interval, the error left after it is ~|f''/f'| step^2,
        // at round-off, so that step is taken and returned without checking the residual
        // again (saves one cubic evaluation of the usual three).
        let done = 1e-8 * h;
        for _ in 0..60 {
            // Local evaluation in interval i (no search).
            let (v, d) = self.eval_in(i, t);
            let r = v - value;
            if r.abs() <= r_tol {
                return t;
            }
            if r > 0.0 {
                hi = t;
            } else {
                lo = t;
            }
            let mut next = t - r / d;
            if !(next > lo && next < hi && next.is_finite()) {
                next = 0.5 * (lo + hi);
            } else if (next - t).abs() <= done {
                return next;
            }
            if (next - t).abs() <= 1e-15 * (1.0 + t.abs()) {
                return next;
            }
            t = next;
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> NaturalCubicSpline {
        let x = [0.0, 0.3, 1.0, 1.7, 2.0, 3.5];
        let y = [0.0, 0.5, 0.2, 1.5, 1.4, -0.3];
        NaturalCubicSpline::new("sample", &x, &y).unwrap()
    }

    #[test]
    fn passes_through_data() {
        let s = sample();
        for (&x, &y) in s.knots().iter().zip(s.values()) {
            assert!((s.eval(x) - y).abs() < 1e-14, "at {x}: {} vs {y}", s.eval(x));
        }
    }

    #[test]
    fn c1_c2_continuous_at_knots_and_natural_ends() {
        let s = sample();
        let e = 1e-7;
        for &x in &s.knots()[1..s.knots().len() - 1] {
            let (dl, dr) = (s.derivative(x - e), s.derivative(x + e));
            assert!((dl - dr).abs() < 1e-5, "C1 at {x}: {dl} vs {dr}");
            let (cl, cr) = (s.second_derivative(x - e), s.second_derivative(x + e));
            assert!((cl - cr).abs() < 1e-4, "C2 at {x}: {cl} vs {cr}");
        }
        let n = s.knots().len();
        assert!(s.second_derivative(s.knots()[0]).abs() < 1e-14);
        assert!(s.second_derivative(s.knots()[n - 1]).abs() < 1e-14);
        // Derivative agrees with a central difference inside an interval.
        let (t, h) = (1.3, 1e-6);
        let fd = (s.eval(t + h) - s.eval(t - h)) / (2.0 * h);
        assert!((fd - s.derivative(t)).abs() < 1e-7);
    }

    #[test]
    fn linear_extrapolation_with_end_slope() {
        let s = sample();
        let d0 = s.derivative(0.0);
        assert!((s.eval(-2.0) - (0.0 - 2.0 * d0)).abs() < 1e-12);
        let d1 = s.derivative(3.5);
        assert!((s.eval(5.0) - (-0.3 + 1.5 * d1)).abs() < 1e-12);
        // continuity of the slope across the ends
        assert!((s.derivative(3.5 + 1e-9) - s.derivative(3.5 - 1e-9)).abs() < 1e-6);
    }

    #[test]
    fn reproduces_a_cubic_with_zero_end_curvature_exactly_for_a_line() {
        let x = [0.0, 1.0, 2.5, 4.0];
        let y: Vec<f64> = x.iter().map(|t| 2.0 * t - 1.0).collect();
        let s = NaturalCubicSpline::new("line", &x, &y).unwrap();
        for t in [-1.0, 0.5, 1.7, 3.9, 6.0] {
            assert!((s.eval(t) - (2.0 * t - 1.0)).abs() < 1e-13);
        }
    }

    #[test]
    fn inverse_of_increasing_spline() {
        let x = [0.0, 1.0, 2.0, 3.0];
        let y = [0.0, 1.0, 3.0, 4.0];
        let s = NaturalCubicSpline::new("inc", &x, &y).unwrap();
        assert!(s.is_monotone_increasing(true));
        for t in [-3.0, 0.0, 0.2, 1.0, 1.5, 2.9, 3.0, 10.0] {
            let v = s.eval(t);
            assert!((s.inverse_increasing(v) - t).abs() < 1e-12, "at {t}");
        }
        assert!(!sample().is_monotone_increasing(false));
    }

    #[test]
    fn rejects_bad_data() {
        assert!(NaturalCubicSpline::new("c", &[0.0], &[1.0]).is_err());
        assert!(NaturalCubicSpline::new("c", &[0.0, 1.0], &[1.0]).is_err());
        assert!(NaturalCubicSpline::new("c", &[0.0, 0.0], &[1.0, 2.0]).is_err());
        assert!(NaturalCubicSpline::new("c", &[0.0, f64::NAN], &[1.0, 2.0]).is_err());
        let e = NaturalCubicSpline::new("c", &[1.0, 0.0], &[1.0, 2.0]).unwrap_err();
        assert!(e.to_string().contains("strictly increasing"), "{e}");
    }
}
