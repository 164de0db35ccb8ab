//! The landing simulations of the pulse-width search ([`OcularPlant::pulse_step_between`]): where the
//! eye stops after the pulse for a trial width, cheaply.
//!
//! Since issue 14 the rule has a slide after the pulse, and the eye stops where the pulse brought it
//! instead of creeping on: the landing error is then the eye's first stop after the pulse (its velocity
//! falling through zero within the 50 ms of nonlinear flight, located by cubic Hermite interpolation in
//! that integrator step) minus the target, which is the largest excursion (the former criterion, which
//! the tests still hold the root against with full simulations). Where the eye has not stopped within
//! those 50 ms (a creeping approach: a width far too short, or a rule without slide) the error is as
//! before, the position at the window's end, with the slide's decay a further state of the linearised
//! tail. What follows describes that fallback.
//!
//! The rule's pulse width lands the eye on the target: the largest excursion in the saccade's
//! direction over the pulse and the 150 ms after it equals the target (the eye starts at rest at t = 0,
//! the pulse runs from 0 to `w`, then the step). Below that width the eye creeps onto the target on the
//! plant's slow mode (at the root width it is still 0.3 deg short 30 ms after the pulse) and the
//! largest excursion is the position at the end of the window, 150 ms after the pulse; above it the
//! eye has crossed the target before the end. So the position at the window's end minus the target,
//! [`Landings::error`], has the same sign and the same root as the excursion error (the former
//! search's function), and is smooth through the root where the excursion error has a kink (the slope
//! is 2.6 times steeper above the root than below for 10 deg), which lets a secant converge in a few
//! trials. It is computed with a fraction of the work of a full simulation per trial:
//!
//! * **one pulse phase for all trials**: the innervation during the pulse does not depend on the
//!   width, so the trajectory from rest up to the longest width tried is integrated once and kept
//!   (its accepted steps); a trial continues from the kept step before its width;
//! * **the nonlinear flight for 50 ms after the pulse** ([`NONLINEAR_AFTER_PULSE`]), integrated by a
//!   Dormand-Prince 5(4) written out for the plant (the method, tableau, error norm and tolerances of
//!   `crate::ode`'s Dopri5, with Hairer's step control, but no solver object and no restart per
//!   output sample: the former search restarted the integrator every 0.1 ms). The tolerances are
//!   `OcularParams::ode`'s; its method is the simulation's, the search is always this explicit one;
//! * **the last 100 ms on the plant linearised about the target's equilibrium**: the deviation from
//!   it then is small (0.06 deg and 2.5 deg/s for a 10 deg saccade), so the end position is a fixed
//!   linear function of the deviation at 50 ms, `θ* + r·δ` with `r` the θ row of exp(A · 100 ms)
//!   (A the Jacobian at the equilibrium, one-sided in the deviation's direction where the
//!   activation's two time constants meet), computed once per search.
//!
//! Against a full nonlinear simulation the end position moves by 3e-5 deg for a 10 deg saccade (the
//! linearised tail; 1e-4 deg if it started 30 ms after the pulse, 3e-6 deg at 80 ms), which moves the
//! root width by about 6e-7 s (0.003 % of 18 ms). The tests hold it against the full simulation.

use nalgebra::SMatrix;

use super::count;
use super::neural::PulseStep;
use super::plant::{OcularPlant, OcularState, N_STATES};
use super::OcularError;

type X = [f64; N_STATES];

/// How long after the pulse the landing simulation follows the nonlinear plant [s]; the rest of the
/// window (to [`WINDOW_AFTER_PULSE`]) is the linearised plant.
pub(crate) const NONLINEAR_AFTER_PULSE: f64 = 0.05;
/// The landing window after the pulse [s].
pub(crate) const WINDOW_AFTER_PULSE: f64 = 0.15;
/// Largest deviation from the target's equilibrium, position [deg] and speed [deg/s], at which the
/// tail is left to the linearised plant (the default plant's trials are at most 0.17 deg and 9.2 deg/s
/// from it, at 1 to 30 deg). Beyond it (a plant far slower than the default, the eye still far from the
/// target 50 ms after the pulse) the nonlinear flight goes on to the window's end.
const TAIL_MAX_DEVIATION: f64 = 0.5;
const TAIL_MAX_SPEED: f64 = 20.0;

// Dormand-Prince 5(4) (Hairer, Nørsett & Wanner, Solving ODE I, table 5.2; the coefficients of
// `differential-equations`' Dopri5 and of Hairer's DOPRI5).
/// The nodes c_i (the innervation after the pulse depends on time: the slide).
const C: [f64; 6] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0];
const A2: [f64; 1] = [1.0 / 5.0];
const A3: [f64; 2] = [3.0 / 40.0, 9.0 / 40.0];
const A4: [f64; 3] = [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0];
const A5: [f64; 4] = [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0];
const A6: [f64; 5] = [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0];
/// The fifth-order weights (also the seventh stage's row: first same as last).
const B: [f64; 6] = [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0];
/// Fifth minus fourth order weights: the error estimate.
const E: [f64; 7] = [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];
/// An accepted step: from `t0` over `h` to `y1` (whose derivative is `k7`), and the trial step
/// proposed after it.
struct Step {
    t0: f64,
    h: f64,
    h_next: f64,
    y1: X,
    k7: X,
}

/// Integrator steps a landing simulation may still take, and those it took.
pub(crate) struct Steps {
    pub left: usize,
    pub used: usize,
}

/// The innervation of a landing simulation's phase: held (the pulse) or the slide after the pulse.
#[derive(Clone, Copy)]
enum Input<'p> {
    Held([f64; 2]),
    /// The pulse-slide-step, whose pulse ended at `end`: `after_pulse(t - end)`.
    Slide {
        ps: &'p PulseStep,
        end: f64,
    },
}

impl Input<'_> {
    #[inline(always)]
    fn at(&self, t: f64) -> [f64; 2] {
        match self {
            Input::Held(n) => *n,
            Input::Slide { ps, end } => ps.after_pulse(t - end),
        }
    }
}

/// The explicit integrator of the landing simulations (see the module docs).
struct Dp5<'a> {
    plant: &'a OcularPlant,
    rtol: f64,
    atol: f64,
    /// Right-hand sides evaluated.
    rhs: usize,
}

impl Dp5<'_> {
    #[inline(always)]
    fn f(&mut self, t: f64, y: &X, n: &Input<'_>, dy: &mut X) {
        self.rhs += 1;
        self.plant.rhs(y, n.at(t), dy);
    }

    /// Integrates from `t` (state `y`, its derivative `k1` under `n`, trial step `h`) to `t_end`,
    /// handing every accepted step to `on_step`; on return `y`, `k1` are at `t_end` and `h` is the
    /// next trial step. Step control as Hairer's (safety 0.9, factors in [0.2, 10], no growth right
    /// after a rejection).
    #[allow(clippy::too_many_arguments)]
    fn integrate(
        &mut self,
        n: Input<'_>,
        mut t: f64,
        y: &mut X,
        k1: &mut X,
        h: &mut f64,
        t_end: f64,
        steps: &mut Steps,
        mut on_step: impl FnMut(&Step),
    ) -> Result<(), OcularError> {
        let tiny = 10.0 * f64::EPSILON * t_end.abs().max(1.0);
        let mut rejected_last = false;
        while t_end - t > tiny {
            if steps.left == 0 {
                return Err(OcularError::BudgetExceeded {
                    what: format!("more than {} integrator steps", steps.used),
                    likely_cause: self.plant.likely_stiffness_cause(),
                });
            }
            steps.left -= 1;
            steps.used += 1;
            // a step that would leave a sliver of the interval ends at t_end
            let hs = if t + h.max(0.0) / 0.9 >= t_end { t_end - t } else { *h };
            let mut k = [[0.0; N_STATES]; 7];
            k[0] = *k1;
            // the stages, written out (loops over the state with fixed coefficients)
            let mut ys = [0.0; N_STATES];
            for i in 0..N_STATES {
                ys[i] = y[i] + hs * (A2[0] * k[0][i]);
            }
            self.f(t + C[1] * hs, &ys, &n, &mut k[1]);
            for i in 0..N_STATES {
                ys[i] = y[i] + hs * (A3[0] * k[0][i] + A3[1] * k[1][i]);
            }
            self.f(t + C[2] * hs, &ys, &n, &mut k[2]);
            for i in 0..N_STATES {
                ys[i] = y[i] + hs * (A4[0] * k[0][i] + A4[1] * k[1][i] + A4[2] * k[2][i]);
            }
            self.f(t + C[3] * hs, &ys, &n, &mut k[3]);
            for i in 0..N_STATES {
                ys[i] = y[i] + hs * (A5[0] * k[0][i] + A5[1] * k[1][i] + A5[2] * k[2][i] + A5[3] * k[3][i]);
            }
            self.f(t + C[4] * hs, &ys, &n, &mut k[4]);
            for i in 0..N_STATES {
                ys[i] = y[i] + hs * (A6[0] * k[0][i] + A6[1] * k[1][i] + A6[2] * k[2][i] + A6[3] * k[3][i] + A6[4] * k[4][i]);
            }
            self.f(t + C[5] * hs, &ys, &n, &mut k[5]);
            let mut y1 = [0.0; N_STATES];
            for i in 0..N_STATES {
                y1[i] = y[i] + hs * (B[0] * k[0][i] + B[2] * k[2][i] + B[3] * k[3][i] + B[4] * k[4][i] + B[5] * k[5][i]);
            }
            self.f(t + hs, &y1, &n, &mut k[6]);
            let mut sum = 0.0;
            for i in 0..N_STATES {
                let e = hs * (E[0] * k[0][i] + E[2] * k[2][i] + E[3] * k[3][i] + E[4] * k[4][i] + E[5] * k[5][i] + E[6] * k[6][i]);
                let sk = self.atol + self.rtol * y[i].abs().max(y1[i].abs());
                sum += (e / sk) * (e / sk);
            }
            let err = (sum / N_STATES as f64).sqrt();
            if !err.is_finite() || y1.iter().any(|v| !v.is_finite()) {
                return Err(OcularError::NonFiniteState { why: format!("the landing simulation left the finite numbers at t = {t} s") });
            }
            // err^(-1/5) in single precision (the step factor needs no more; a double pow is a tenth of a step)
            let fac = (0.9 * ((err as f32).powf(-0.2) as f64)).clamp(0.2, 10.0);
            if err <= 1.0 {
                let h_next = hs * if rejected_last { fac.min(1.0) } else { fac };
                on_step(&Step { t0: t, h: hs, h_next, y1, k7: k[6] });
                t = if hs == t_end - t { t_end } else { t + hs };
                *y = y1;
                *k1 = k[6];
                *h = h_next;
                rejected_last = false;
            } else {
                *h = hs * fac.min(1.0);
                rejected_last = true;
            }
        }
        Ok(())
    }
}

/// θ where the velocity falls through zero within a step of length `h` from (`y0`, derivative `k0`) to
/// (`y1`, `k1`): the root of the velocity's cubic Hermite interpolant (θ' and θ'' at both ends), and θ
/// there from the position's (θ and θ'), both O(h⁴).
fn hermite_stop(y0: &X, k0: &X, y1: &X, k1: &X, h: f64) -> f64 {
    let (v0, v1, a0, a1) = (y0[1], y1[1], k0[1] * h, k1[1] * h);
    let (p0, p1, d0, d1) = (y0[0], y1[0], y0[1] * h, y1[1] * h);
    let herm = |s: f64, f0: f64, f1: f64, m0: f64, m1: f64| {
        let (s2, s3) = (s * s, s * s * s);
        (2.0 * s3 - 3.0 * s2 + 1.0) * f0 + (s3 - 2.0 * s2 + s) * m0 + (-2.0 * s3 + 3.0 * s2) * f1 + (s3 - s2) * m1
    };
    // the velocity's sign change in [0, 1] (the caller's step has dir v0 > 0 >= dir v1, either sign of the
    // saccade; were it not so, the step's end)
    let s = crate::roots::bracketed(|s| herm(s, v0, v1, a0, a1), 0.0, 1.0, 1e-15).unwrap_or(1.0);
    herm(s, p0, p1, d0, d1)
}

/// The trajectory of the pulse phase, kept for every trial: the state after each accepted step.
struct Checkpoint {
    t: f64,
    y: X,
    k1: X,
    /// The trial step proposed after it.
    h: f64,
}

/// The linearised plant at the target (see the module docs): θ at the window's end is
/// `θ* + row · δ + row_slide · σ`, with σ the agonist's slide left at the start of the tail (its decay is
/// a further state of the linear system).
struct Tail {
    /// Which side of its innervation each activation is on (the Jacobian's one-sided derivatives
    /// there: deactivating when true).
    side: [bool; 2],
    row: X,
    row_slide: f64,
}

/// One pulse-width search's landing simulations.
pub(crate) struct Landings<'a> {
    plant: &'a OcularPlant,
    pulse: [f64; 2],
    /// The pulse-slide-step (width and onset not used: the pulse starts at 0 and ends at the trial width).
    template: PulseStep,
    /// The muscle whose innervation slides (the agonist), if any.
    sliding: Option<usize>,
    dir: f64,
    target: f64,
    /// The equilibrium at the target under the step.
    x_star: X,
    pulse_phase: Vec<Checkpoint>,
    tails: Vec<Tail>,
    /// Right-hand sides evaluated in all (for the work report and the counting tests).
    pub rhs: usize,
}

impl<'a> Landings<'a> {
    /// From rest at `x0` (t = 0) under `pulse` innervation, then `step`, towards `target` (whose
    /// equilibrium under `step` is `x_star`).
    pub fn new(plant: &'a OcularPlant, x0: &OcularState, template: &PulseStep, target: f64, x_star: &OcularState) -> Self {
        let dir = (target - x0.theta()).signum();
        let pulse = template.pulse;
        let mut k1 = [0.0; N_STATES];
        plant.rhs(&x0.x, pulse, &mut k1);
        // first trial step: the sample interval (the plant's fast mode is ~0.05 ms; rejected if too long)
        let start = Checkpoint { t: 0.0, y: x0.x, k1, h: 1e-4 };
        let sliding = (0..2).find(|&i| template.slide[i] != 0.0);
        Landings {
            plant,
            pulse,
            template: *template,
            sliding,
            dir,
            target,
            x_star: x_star.x,
            pulse_phase: vec![start],
            tails: vec![],
            rhs: 1,
        }
    }

    fn dp5(&self) -> Dp5<'a> {
        let o = &self.plant.params().ode;
        Dp5 { plant: self.plant, rtol: o.rtol, atol: o.atol, rhs: 0 }
    }

    /// Extends the kept pulse phase until it covers `w`.
    fn extend_pulse_phase(&mut self, w: f64, steps: &mut Steps) -> Result<(), OcularError> {
        let mut dp = self.dp5();
        let last = self.pulse_phase.last().expect("the start");
        if last.t >= w {
            return Ok(());
        }
        let (mut t, mut y, mut k1, mut h) = (last.t, last.y, last.k1, last.h);
        let mut kept = Vec::new();
        // In pieces of a millisecond from t = 0, so that the steps are those of one run whatever widths the
        // trials asked for and in which order (a run to each width would end its last step there).
        while t < w {
            let t_end = t + 1e-3;
            let r = dp.integrate(Input::Held(self.pulse), t, &mut y, &mut k1, &mut h, t_end, steps, |s| {
                kept.push(Checkpoint { t: s.t0 + s.h, y: s.y1, k1: s.k7, h: s.h_next });
            });
            self.rhs += dp.rhs;
            dp.rhs = 0;
            r?;
            t = t_end;
            if let Some(c) = kept.last_mut() {
                c.t = t_end;
            }
            self.pulse_phase.append(&mut kept);
        }
        Ok(())
    }

    /// Where the eye is at the end of the landing window of pulse width `w`, minus the target, in the
    /// saccade's direction [deg] (positive: beyond the target), within `steps`.
    pub fn error(&mut self, w: f64, steps: &mut Steps) -> Result<f64, OcularError> {
        self.extend_pulse_phase(w, steps)?;
        // the kept step before w, and on from it to w
        let k = self.pulse_phase.partition_point(|c| c.t <= w) - 1;
        let c = &self.pulse_phase[k];
        let (mut y, mut k1, mut h) = (c.y, c.k1, c.h);
        let mut dp = self.dp5();
        let r = dp.integrate(Input::Held(self.pulse), c.t, &mut y, &mut k1, &mut h, w, steps, |_| {});
        r.inspect_err(|_| self.rhs += dp.rhs)?;
        self.plant.check_state(&OcularState { x: y })?;
        // the slide and step: the nonlinear flight
        let template = self.template;
        let after = Input::Slide { ps: &template, end: w };
        dp.f(w, &y, &after, &mut k1);
        // the eye's first stop after the pulse (its velocity falling through zero): where the largest
        // excursion is when the eye stops at or beyond the target
        let dir = self.dir;
        let mut prev = (y, k1);
        let mut peak: Option<f64> = None;
        let r = dp.integrate(after, w, &mut y, &mut k1, &mut h, w + NONLINEAR_AFTER_PULSE, steps, |st| {
            if peak.is_none() && dir * st.y1[1] <= 0.0 && dir * prev.0[1] > 0.0 {
                peak = Some(dir * hermite_stop(&prev.0, &prev.1, &st.y1, &st.k7, st.h));
            }
            prev = (st.y1, st.k7);
        });
        self.rhs += dp.rhs;
        r?;
        self.plant.check_state(&OcularState { x: y })?;
        if let Some(p) = peak {
            return Ok(p - dir * self.target);
        }
        let delta: X = std::array::from_fn(|i| y[i] - self.x_star[i]);
        if delta[0].abs() > TAIL_MAX_DEVIATION || delta[1].abs() > TAIL_MAX_SPEED {
            // too far from the target for the linearised plant: the whole window nonlinear
            count::add(&count::FULL_WINDOWS, 1);
            let mut dp = self.dp5();
            let t0 = w + NONLINEAR_AFTER_PULSE;
            let r = dp.integrate(after, t0, &mut y, &mut k1, &mut h, w + WINDOW_AFTER_PULSE, steps, |_| {});
            self.rhs += dp.rhs;
            r?;
            self.plant.check_state(&OcularState { x: y })?;
            return Ok(self.dir * (y[0] - self.target));
        }
        // the linearised tail: the slide left (innervation minus step) and the activations' sides of it
        let n_left = template.after_pulse(NONLINEAR_AFTER_PULSE);
        let sigma = [n_left[0] - template.step[0], n_left[1] - template.step[1]];
        let side = [delta[8] - sigma[0] >= 0.0, delta[9] - sigma[1] >= 0.0];
        let ti = match self.tails.iter().position(|t| t.side == side) {
            Some(i) => i,
            None => {
                let tail = self.tail(side);
                self.tails.push(tail);
                self.tails.len() - 1
            }
        };
        let tail = &self.tails[ti];
        let mut d: f64 = tail.row.iter().zip(&delta).map(|(a, b)| a * b).sum();
        if let Some(i) = self.sliding {
            d += tail.row_slide * sigma[i];
        }
        Ok(self.dir * (self.x_star[0] + d - self.target))
    }

    /// The linearised plant at the target with the activations' one-sided derivatives of `side`.
    fn tail(&mut self, side: [bool; 2]) -> Tail {
        let xs = self.x_star;
        let step = self.template.step;
        let mut f0 = [0.0; N_STATES];
        self.plant.rhs(&xs, step, &mut f0);
        // forward differences, steps of 1e-6 of a typical magnitude of each state
        const SCALE: X = [1.0, 100.0, 1.0, 10.0, 1.0, 10.0, 10.0, 10.0, 0.1, 0.1];
        let mut a = SMatrix::<f64, N_STATES, N_STATES>::zeros();
        for j in 0..N_STATES {
            let up = j < 8 || side[j - 8];
            let hj = 1e-6 * SCALE[j] * if up { 1.0 } else { -1.0 };
            let mut xp = xs;
            xp[j] += hj;
            let mut fp = [0.0; N_STATES];
            self.plant.rhs(&xp, step, &mut fp);
            for i in 0..N_STATES {
                a[(i, j)] = (fp[i] - f0[i]) / hj;
            }
        }
        self.rhs += N_STATES + 1;
        // the agonist's slide as an eleventh state: it decays with the slide's time constant and drives
        // that muscle's activation, a_i' = (n_i - a_i)/tau, tau the branch of `side`
        const N_AUG: usize = N_STATES + 1;
        let mut aug = SMatrix::<f64, N_AUG, N_AUG>::zeros();
        for i in 0..N_STATES {
            for j in 0..N_STATES {
                aug[(i, j)] = a[(i, j)];
            }
        }
        if let Some(m) = self.sliding {
            let p = self.plant.params();
            let tau = if side[m] { p.tau_deact } else { p.tau_act };
            aug[(8 + m, N_STATES)] = 1.0 / tau;
            aug[(N_STATES, N_STATES)] = -1.0 / self.template.slide_tau;
        }
        let phi = (aug * (WINDOW_AFTER_PULSE - NONLINEAR_AFTER_PULSE)).exp();
        count::add(&count::TAIL_MODELS, 1);
        Tail { side, row: std::array::from_fn(|j| phi[(0, j)]), row_slide: phi[(0, N_STATES)] }
    }
}
