//! Dormand & Prince's 5(4) pair for the muscles' communication steps (the OpenSim sets' and the chapter's
//! explicit steps), written out for a fixed small state: the same method as `OdeMethod::Dopri5` (the `differential_equations` crate through
//! `crate::ode::integrate`), without the crate's per-call solver construction (its tableau and
//! buffers, built anew for every communication step) and per-step bookkeeping, which profiled at ~1.9 k
//! of the FMU's ~8.9 k instructions per 1 ms step against ~1.8 k for the six right-hand sides themselves
//! (callgrind, thelen2003, a = 0.5, rtol 1e-6). Coefficients and the step-size controller: Hairer,
//! Nørsett & Wanner, Solving ODEs I (2nd ed.), table 5.2 and section II.4 (FSAL; the error in the
//! scaled RMS norm with sc = atol + rtol max(|y|, |y_new|); h_new = h min(10, max(0.2, 0.9 err^(-1/5))),
//! no growth right after a rejection). Beside `crate::ode`'s functions, which stay as they are (the gait's
//! Dopri5 is the crate's). Beyond the crate's: a step across a kink of the right-hand side is cut at it ([`Kinks`]).

use differential_equations::ode::ODE;

use super::{OdeError, OdeStats};

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// The fifth-order weights (also the last stage's row: first same as last).
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// b - b_hat (the embedded fourth-order weights).
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// How many kink functions a right-hand side reports ([`Kinks`]).
pub(crate) const KINKS: usize = 5;

/// A right-hand side whose slope jumps where one of a few functions of the point changes sign (a kink of the model's
/// curves). Why: a step across a kink loses the method's order, and its embedded error estimate, of the same low
/// order there, lets it pass; on Thelen2003's isometric point (dv/dF halves) a 10 ms communication step at rtol 1e-8
/// left 1.5-2e-6 F0 there, 100x the tolerance. A step whose ends lie on different sides is cut at the crossing
/// (located on the step's cubic Hermite interpolant by the Illinois method), so that every step is smooth.
pub(crate) trait Kinks<const N: usize>: ODE<f64, [f64; N]> {
    /// The kink functions at the point of the last `diff` call; `None`: no kinks (the plain Dormand-Prince step).
    fn kinks(&self) -> Option<[f64; KINKS]>;
}

/// A crossing located in the first 1e-4 of a step is left inside it, so that a step started just short of a kink does
/// not cut again to nothing (a kink a fraction d into a step costs ~b1 d h² times the slope's jump: the first stage
/// alone lies before it).
const MIN_CUT: f64 = 1e-4;
/// The crossing located to this fraction of the step.
const CUT_TOL: f64 = 1e-4;

/// Integrates `ode` from `t0` to `t1 > t0` with `f0` = f(t0, y) given (FSAL from the caller's own
/// evaluation), first trial step the whole interval, at most `max_steps` trial steps. On success `y` is the
/// state at `t1`; on error `y` is unchanged. A trial with a non-finite stage is rejected and retried at a
/// quarter of the step.
#[allow(clippy::too_many_arguments)]
pub(crate) fn integrate<const N: usize, F: Kinks<N>>(
    ode: &F,
    t0: f64,
    t1: f64,
    y: &mut [f64; N],
    f0: [f64; N],
    rtol: f64,
    atol: f64,
    max_steps: usize,
) -> Result<OdeStats, OdeError> {
    integrate_with(ode, t0, t1, y, f0, rtol, atol, max_steps, &mut 0.0, 1.0)
}

/// A step that would leave less than `(STRETCH - 1) h` of the interval is stretched to end at `t1`: the
/// controller's proposal has its predicted error at 0.9^5 of the tolerance, so up to h/0.9 it is still within it
/// (as `crate::ode`'s hinted integrators).
const STRETCH: f64 = 1.0 / 0.9;

/// [`integrate`] with a step-size hint carried from one call to the next (`crate::ode::integrate_hinted`'s
/// rule): on entry `h_hint` is the first trial step (clipped to the interval; 0, negative or not finite: the
/// whole interval), a step that would leave a sliver is stretched to end at `t1`, and on success `h_hint` is
/// the step the controller proposes next (the proposal before the last step was clipped to end at `t1`, if
/// larger). Why: a whole-interval first trial is rejected wherever the tolerance allows less (10 ms
/// communication steps at rtol 1e-9: 1.2-1.9 rejections a step, one right-hand side in six wasted). On error
/// `h_hint` is left unchanged.
#[allow(clippy::too_many_arguments)]
pub(crate) fn integrate_hinted<const N: usize, F: Kinks<N>>(
    ode: &F,
    t0: f64,
    t1: f64,
    y: &mut [f64; N],
    f0: [f64; N],
    rtol: f64,
    atol: f64,
    max_steps: usize,
    h_hint: &mut f64,
) -> Result<OdeStats, OdeError> {
    integrate_with(ode, t0, t1, y, f0, rtol, atol, max_steps, h_hint, STRETCH)
}

#[allow(clippy::too_many_arguments)]
fn integrate_with<const N: usize, F: Kinks<N>>(
    ode: &F,
    t0: f64,
    t1: f64,
    y: &mut [f64; N],
    f0: [f64; N],
    rtol: f64,
    atol: f64,
    max_steps: usize,
    h_hint: &mut f64,
    stretch: f64,
) -> Result<OdeStats, OdeError> {
    if !(t0.is_finite() && t1.is_finite() && t1 > t0) {
        return Err(OdeError::BadInterval { t0, t1 });
    }
    if !(rtol.is_finite() && rtol > 0.0 && atol.is_finite() && atol > 0.0) {
        return Err(OdeError::BadTolerances { rtol, atol });
    }
    let f = |t: f64, y: &[f64; N]| {
        let mut dy = [0.0; N];
        ode.diff(t, y, &mut dy);
        dy
    };
    let comb = |y: &[f64; N], h: f64, terms: &[(f64, &[f64; N])]| {
        let mut out = *y;
        for (i, o) in out.iter_mut().enumerate() {
            let mut s = 0.0;
            for (c, k) in terms {
                s += c * k[i];
            }
            *o += h * s;
        }
        out
    };
    let mut stats = OdeStats::default();
    let (mut t, mut yv, mut k1) = (t0, *y, f0);
    let h_max = t1 - t0;
    let mut h = if h_hint.is_finite() && *h_hint > 0.0 { h_hint.min(h_max) } else { h_max };
    // the proposal before a step was clipped to end at t1 (the clipped step understates what the error allows)
    let mut h_free = h;
    let mut rejected_last = false;
    let tiny = 10.0 * f64::EPSILON * t0.abs().max(t1.abs()).max(1.0);
    // the kink functions at the step's start (a memo of the caller's evaluation, if it keeps one)
    let mut g_a = ode.kinks().and_then(|_| {
        ode.diff(t0, y, &mut [0.0; N]);
        ode.kinks()
    });
    // Some(step after it): the trial is a step cut to end at a kink
    let mut cut: Option<f64> = None;
    for _ in 0..max_steps {
        if cut.is_some() {
            // (ends before t1: the step it was cut from did not pass t1)
        } else if t + stretch * h >= t1 {
            h_free = h_free.min(h);
            h = t1 - t;
        } else {
            h_free = h;
        }
        let k2 = f(t + C2 * h, &comb(&yv, h, &[(A21, &k1)]));
        let k3 = f(t + C3 * h, &comb(&yv, h, &[(A31, &k1), (A32, &k2)]));
        let k4 = f(t + C4 * h, &comb(&yv, h, &[(A41, &k1), (A42, &k2), (A43, &k3)]));
        let k5 = f(t + C5 * h, &comb(&yv, h, &[(A51, &k1), (A52, &k2), (A53, &k3), (A54, &k4)]));
        let k6 = f(t + h, &comb(&yv, h, &[(A61, &k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)]));
        let y_new = comb(&yv, h, &[(B1, &k1), (B3, &k3), (B4, &k4), (B5, &k5), (B6, &k6)]);
        let k7 = f(t + h, &y_new);
        stats.f_evals += 6;
        let mut err2 = 0.0;
        for i in 0..N {
            let e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            let sc = atol + rtol * yv[i].abs().max(y_new[i].abs());
            err2 += (e / sc) * (e / sc);
        }
        let err = (err2 / N as f64).sqrt();
        if !(err.is_finite() && y_new.iter().chain(&k7).all(|x| x.is_finite())) {
            stats.rejected += 1;
            rejected_last = true;
            cut = None;
            h *= 0.25;
        } else if err <= 1.0 {
            let grow = if rejected_last { 1.0 } else { 10.0 };
            let proposal = |h: f64| h * (0.9 * err.powf(-0.2)).clamp(0.2, grow);
            let g_b = g_a.and_then(|_| ode.kinks());
            let crossed = matches!((&g_a, &g_b), (Some(ga), Some(gb)) if sides(ga) != sides(gb) && moved(ga, gb));
            if let (true, Some(ga), Some(gb), None) = (crossed, g_a, g_b, cut) {
                let (th, evals) = locate(ode, t, h, &yv, &k1, &y_new, &k7, &ga, &gb);
                stats.f_evals += evals;
                if th > MIN_CUT {
                    // again from t to the crossing; then on with the step the crossing one would have proposed
                    stats.rejected += 1;
                    cut = Some(proposal(h));
                    h *= th;
                    continue;
                }
            }
            stats.accepted += 1;
            let last = t + h >= t1;
            (t, yv, k1) = (if last { t1 } else { t + h }, y_new, k7);
            g_a = g_b;
            if last {
                *y = yv;
                // (without a hint, stretch = 1, no proposal: bit for bit and instruction for instruction as before)
                if stretch > 1.0 {
                    *h_hint = proposal(h).max(h_free);
                }
                return Ok(stats);
            }
            h = cut.take().unwrap_or_else(|| proposal(h));
            rejected_last = false;
        } else {
            stats.rejected += 1;
            rejected_last = true;
            cut = None;
            h *= (0.9 * err.powf(-0.2)).max(0.2);
        }
        if !(h.is_finite() && h > tiny) {
            return Err(OdeError::StepSize { t, h: Some(h) });
        }
    }
    Err(OdeError::StepLimit { max_steps, t0, t1, t })
}

/// [`first_crossing`] on the step from (t, y, f) to (t + h, y_new, f_new), the state between on the cubic through
/// its ends (out of the main loop: a step that crosses a kink is rare).
#[cold]
#[inline(never)]
#[allow(clippy::too_many_arguments)]
fn locate<const N: usize, F: Kinks<N>>(
    ode: &F,
    t: f64,
    h: f64,
    y: &[f64; N],
    f: &[f64; N],
    y_new: &[f64; N],
    f_new: &[f64; N],
    ga: &[f64; KINKS],
    gb: &[f64; KINKS],
) -> (f64, usize) {
    let hermite = |th: f64| {
        let (h00, h10) = ((1.0 + 2.0 * th) * (1.0 - th) * (1.0 - th), th * (1.0 - th) * (1.0 - th));
        let (h01, h11) = (th * th * (3.0 - 2.0 * th), th * th * (th - 1.0));
        let mut out = [0.0; N];
        for i in 0..N {
            out[i] = h00 * y[i] + h10 * h * f[i] + h01 * y_new[i] + h11 * h * f_new[i];
        }
        out
    };
    first_crossing(ga, gb, |th, j| {
        ode.diff(t + th * h, &hermite(th), &mut [0.0; N]);
        ode.kinks().map_or(f64::NAN, |g| g[j])
    })
    .unwrap_or((1.0, 0))
}

/// Whether a kink function whose side differs between `ga` and `gb` moved by more than rounding noise: a state that
/// sits on a kink (an activation held at its floor, a = a_min exactly up to the last bits) is no crossing at every
/// step (`ode::crosses` counts the same way).
#[inline]
fn moved(ga: &[f64; KINKS], gb: &[f64; KINKS]) -> bool {
    ga.iter().zip(gb).any(|(a, b)| (*a > 0.0) != (*b > 0.0) && (a - b).abs() > super::SWITCH_NOISE)
}

/// Which kink functions are positive, as bits.
#[inline]
fn sides(g: &[f64; KINKS]) -> u32 {
    g.iter().enumerate().fold(0, |m, (j, &x)| m | (u32::from(x > 0.0) << j))
}

/// Where on a step (a fraction in (0, 1]) the first kink function to change sign between its ends (`ga`, `gb`) crosses
/// zero, by the Illinois method on `g(fraction, which)`, to [`CUT_TOL`] (the end on the far side: a cut there has
/// crossed); `None` if none changes sign. Also the evaluations spent.
fn first_crossing(ga: &[f64; KINKS], gb: &[f64; KINKS], mut g: impl FnMut(f64, usize) -> f64) -> Option<(f64, usize)> {
    let side = |x: f64| x > 0.0;
    // the one whose straight-line crossing comes first
    let (j, _) = (0..KINKS)
        .filter(|&j| ga[j].is_finite() && gb[j].is_finite() && side(ga[j]) != side(gb[j]))
        .map(|j| (j, ga[j] / (ga[j] - gb[j])))
        .min_by(|x, y| x.1.total_cmp(&y.1))?;
    let (mut lo, mut hi, mut g_lo, mut g_hi) = (0.0, 1.0, ga[j], gb[j]);
    let (mut evals, mut last) = (0, 0);
    while hi - lo > CUT_TOL && evals < 12 {
        // the secant, kept off the bracket's ends
        let th = ((lo * g_hi - hi * g_lo) / (g_hi - g_lo)).clamp(lo + 0.1 * CUT_TOL, hi - 0.1 * CUT_TOL);
        let v = g(th, j);
        evals += 1;
        if !v.is_finite() {
            break;
        }
        if side(v) == side(g_lo) {
            (lo, g_lo) = (th, v);
            if last == -1 {
                g_hi *= 0.5;
            }
            last = -1;
        } else {
            (hi, g_hi) = (th, v);
            if last == 1 {
                g_lo *= 0.5;
            }
            last = 1;
        }
    }
    Some((hi, evals))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y' = lambda y + cos t, exact solution known.
    struct Forced(f64);

    impl ODE<f64, [f64; 1]> for Forced {
        fn diff(&self, t: f64, y: &[f64; 1], dy: &mut [f64; 1]) {
            dy[0] = self.0 * y[0] + t.cos();
        }
    }

    impl Kinks<1> for Forced {
        fn kinks(&self) -> Option<[f64; KINKS]> {
            None
        }
    }

    fn exact(l: f64, t: f64) -> f64 {
        // y(0) = 1: y = C e^{lt} + (sin t - l cos t)/(1 + l^2), C = 1 + l/(1 + l^2)
        let p = |t: f64| (t.sin() - l * t.cos()) / (1.0 + l * l);
        (1.0 - p(0.0)) * (l * t).exp() + p(t)
    }

    #[test]
    fn converges_at_fifth_order_and_to_the_tolerance() {
        for &l in &[-1.0, -50.0] {
            for &rtol in &[1e-6, 1e-9, 1e-12] {
                let ode = Forced(l);
                let mut y = [1.0];
                let f0 = [l + 1.0];
                let st = integrate(&ode, 0.0, 2.0, &mut y, f0, rtol, rtol, 100_000).unwrap();
                let e = (y[0] - exact(l, 2.0)).abs();
                // the global error of a tolerance-controlled step, within a few times the tolerance
                assert!(e < 50.0 * rtol, "lambda {l} rtol {rtol}: error {e:e} ({st:?})");
                assert!(st.accepted > 0 && st.f_evals == 6 * (st.accepted + st.rejected));
            }
        }
        // fifth order: the steps a tolerance needs grow as rtol^(-1/5), 10x over five decades
        let ode = Forced(-1.0);
        let n = |rtol: f64| {
            let mut y = [1.0];
            integrate(&ode, 0.0, 20.0, &mut y, [0.0], rtol, rtol, 100_000).unwrap().accepted as f64
        };
        let ratio = n(1e-11) / n(1e-6);
        assert!((ratio - 1e5f64.powf(0.2)).abs() < 0.35 * 1e5f64.powf(0.2), "steps ratio {ratio}");
    }

    /// Over many short intervals the hint saves the rejected whole-interval first trials and keeps the tolerance;
    /// a run restarted from a saved (state, hint) pair repeats it bit for bit.
    #[test]
    fn the_hint_saves_the_rejected_first_trials() {
        let ode = Forced(-50.0);
        let (h, n, rtol) = (0.01, 200, 1e-9);
        let run = |hinted: bool, y0: f64, hint0: f64, k0: usize| {
            let (mut y, mut hint, mut st) = ([y0], hint0, OdeStats::default());
            for k in k0..n {
                let (t0, t1) = (k as f64 * h, (k + 1) as f64 * h);
                let f0 = [ode.0 * y[0] + t0.cos()];
                let s = if hinted {
                    integrate_hinted(&ode, t0, t1, &mut y, f0, rtol, rtol, 100_000, &mut hint).unwrap()
                } else {
                    integrate(&ode, t0, t1, &mut y, f0, rtol, rtol, 100_000).unwrap()
                };
                (st.accepted, st.rejected, st.f_evals) = (st.accepted + s.accepted, st.rejected + s.rejected, st.f_evals + s.f_evals);
            }
            (y[0], hint, st)
        };
        let (y_plain, _, plain) = run(false, 1.0, 0.0, 0);
        let (y_hint, _, hinted) = run(true, 1.0, 0.0, 0);
        let exact = exact(-50.0, h * n as f64);
        eprintln!("whole-interval first trials {plain:?}, hinted {hinted:?}");
        assert!((y_plain - exact).abs() < 50.0 * rtol && (y_hint - exact).abs() < 50.0 * rtol, "{y_plain} {y_hint} {exact}");
        // (here 25 rejected whole-interval trials against 2 with the hint, 1734 against 1578 right-hand sides)
        assert!(plain.rejected > 10 && 5 * hinted.rejected < plain.rejected && hinted.f_evals < plain.f_evals, "{plain:?} {hinted:?}");
        // restart half way from the state and hint of the full run
        let (mut y, mut hint) = ([1.0], 0.0);
        for k in 0..n / 2 {
            let (t0, t1) = (k as f64 * h, (k + 1) as f64 * h);
            let f0 = [ode.0 * y[0] + t0.cos()];
            integrate_hinted(&ode, t0, t1, &mut y, f0, rtol, rtol, 100_000, &mut hint).unwrap();
        }
        assert_eq!(run(true, y[0], hint, n / 2).0, y_hint);
    }

    /// y' = 1 - k(y) y with k = k_neg below y = 0 and k_pos above, y(0) = -1: y = (1 - (1 + k_neg) e^{-k_neg t})/k_neg
    /// up to t* = ln(1 + k_neg)/k_neg, then (1 - e^{-k_pos (t - t*)})/k_pos; the right-hand side's slope in y jumps
    /// from -k_neg to -k_pos at y = 0 (its kink function y). `cut`: whether the kink is reported.
    struct Kinked {
        k_neg: f64,
        k_pos: f64,
        cut: bool,
        last: std::cell::Cell<f64>,
    }

    impl ODE<f64, [f64; 1]> for Kinked {
        fn diff(&self, _t: f64, y: &[f64; 1], dy: &mut [f64; 1]) {
            dy[0] = 1.0 - if y[0] > 0.0 { self.k_pos } else { self.k_neg } * y[0];
            self.last.set(y[0]);
        }
    }

    impl Kinks<1> for Kinked {
        fn kinks(&self) -> Option<[f64; KINKS]> {
            self.cut.then(|| [self.last.get(), 1.0, 1.0, 1.0, 1.0])
        }
    }

    #[test]
    fn a_step_across_a_kink_is_cut_there() {
        for &(k_neg, k_pos) in &[(2.0, 4.0), (4.0, 2.0), (1.0, 20.0)] {
            let t_star = (1.0f64 + k_neg).ln() / k_neg;
            let exact = |t: f64| {
                if t <= t_star {
                    (1.0 - (1.0 + k_neg) * (-k_neg * t).exp()) / k_neg
                } else {
                    (1.0 - (-k_pos * (t - t_star)).exp()) / k_pos
                }
            };
            for &rtol in &[1e-6, 1e-8] {
                let run = |cut: bool| {
                    let ode = Kinked { k_neg, k_pos, cut, last: std::cell::Cell::new(0.0) };
                    let (mut y, mut hint, mut err, mut evals) = ([-1.0], 0.0, 0.0f64, 0);
                    for i in 0..10 {
                        let (t0, t1) = (0.2 * i as f64, 0.2 * (i + 1) as f64);
                        let mut f0 = [0.0];
                        ode.diff(t0, &y, &mut f0);
                        evals += integrate_hinted(&ode, t0, t1, &mut y, f0, rtol, rtol, 10_000, &mut hint).unwrap().f_evals;
                        err = err.max((y[0] - exact(t1)).abs());
                    }
                    (err, evals)
                };
                let ((e_cut, n_cut), (e_plain, n_plain)) = (run(true), run(false));
                eprintln!(
                    "k {k_neg}/{k_pos} rtol {rtol:e}: cut at the kink {e_cut:e} ({n_cut} evaluations), not cut {e_plain:e} ({n_plain})"
                );
                // cut: within the tolerance (here 0.2-0.9 rtol); not cut, with the slope doubling as Thelen's f_v
                // inverse's halves: 19-70x that (the step across the kink accepted on an estimate of the same low order)
                assert!(e_cut < 2.0 * rtol, "k {k_neg}/{k_pos}, rtol {rtol}: {e_cut}");
                if k_pos == 2.0 * k_neg {
                    assert!(e_plain > 10.0 * e_cut, "k {k_neg}/{k_pos}, rtol {rtol}: {e_plain} against {e_cut}");
                }
                // the cut's price: a few evaluations to locate the crossing and the step taken again
                assert!(n_cut < n_plain + 25, "{n_cut} against {n_plain}");
            }
        }
    }

    #[test]
    fn errors_leave_the_state_alone() {
        let ode = Forced(-1.0);
        let mut y = [1.0];
        assert!(matches!(integrate(&ode, 0.0, 0.0, &mut y, [0.0], 1e-6, 1e-6, 10), Err(OdeError::BadInterval { .. })));
        assert!(matches!(integrate(&ode, 0.0, 1.0, &mut y, [0.0], 0.0, 1e-6, 10), Err(OdeError::BadTolerances { .. })));
        assert!(matches!(integrate(&Forced(-1e6), 0.0, 100.0, &mut y, [-1e6 + 1.0], 1e-6, 1e-6, 3), Err(OdeError::StepLimit { .. })));
        let mut hint = 0.125;
        let r = integrate_hinted(&Forced(-1e6), 0.0, 100.0, &mut y, [-1e6 + 1.0], 1e-6, 1e-6, 3, &mut hint);
        assert!(matches!(r, Err(OdeError::StepLimit { .. })));
        assert_eq!((y, hint), ([1.0], 0.125));
    }
}
