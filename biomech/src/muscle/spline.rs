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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NaturalCubicSpline {
    x: Vec<f64>,
    y: Vec<f64>,
    /// Second derivatives at the knots (`m_0 = m_{n-1} = 0`: natural boundary).
    m: Vec<f64>,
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
            return Err(bad(format!(
                "abscissae must be strictly increasing, but x[{}] = {} <= x[{}] = {}",
                i,
                x[i],
                i - 1,
                x[i - 1]
            )));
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
        Ok(Self { x: x.to_vec(), y: y.to_vec(), m })
    }

    /// Knot abscissae.
    pub fn knots(&self) -> &[f64] {
        &self.x
    }

    /// Knot ordinates.
    pub fn values(&self) -> &[f64] {
        &self.y
    }

    /// Index `i` of the interval `[x_i, x_{i+1}]` holding `t` (clamped to the end intervals).
    fn interval(&self, t: f64) -> usize {
        let n = self.x.len();
        // partition_point: first index whose knot is > t; binary search, no allocation.
        let p = self.x.partition_point(|&xi| xi <= t);
        p.saturating_sub(1).min(n - 2)
    }

    /// Slope at the first (`end = false`) or last knot.
    fn end_slope(&self, last: bool) -> f64 {
        let n = self.x.len();
        let i = if last { n - 2 } else { 0 };
        let h = self.x[i + 1] - self.x[i];
        let s = (self.y[i + 1] - self.y[i]) / h;
        if last {
            s + h * (2.0 * self.m[i + 1] + self.m[i]) / 6.0
        } else {
            s - h * (2.0 * self.m[i] + self.m[i + 1]) / 6.0
        }
    }

    /// Value and first derivative at `t`.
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
        let i = self.interval(t);
        let h = self.x[i + 1] - self.x[i];
        let a = (self.x[i + 1] - t) / h;
        let b = (t - self.x[i]) / h;
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let v = a * self.y[i]
            + b * self.y[i + 1]
            + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
        let d = (self.y[i + 1] - self.y[i]) / h
            + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
        (v, d)
    }

    /// Value at `t`.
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
        let h = self.x[i + 1] - self.x[i];
        let a = (self.x[i + 1] - t) / h;
        let b = (t - self.x[i]) / h;
        (self.y[i + 1] - self.y[i]) / h
            + ((1.0 - 3.0 * a * a) * self.m[i] + (3.0 * b * b - 1.0) * self.m[i + 1]) * h / 6.0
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
        let sl = self.derivative_in(i, x0);
        let sr = self.derivative_in(i, x1);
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
        for _ in 0..60 {
            // Local evaluation in interval i (no search).
            let a = (x1 - t) / h;
            let b = (t - x0) / h;
            let (c0, c1) = (self.m[i], self.m[i + 1]);
            let v = a * y0 + b * y1 + ((a * a * a - a) * c0 + (b * b * b - b) * c1) * h * h / 6.0;
            let d = dy / h + ((1.0 - 3.0 * a * a) * c0 + (3.0 * b * b - 1.0) * c1) * h / 6.0;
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
            if !(next > lo && next < hi) || !next.is_finite() {
                next = 0.5 * (lo + hi);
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
