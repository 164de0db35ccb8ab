//! Integration of the eye plant (co-simulation step and whole trajectories), saccade
//! metrics, and the pulse-step rule for an amplitude.

use differential_equations::ode::ODE;
use serde::{Deserialize, Serialize};

use crate::ode::{integrate, OdeOptions, OdeStats};

use super::count;
use super::landing::{Landings, Steps};
use super::neural::{NeuralDrive, PulseStep};
use super::params::G_MM;
use super::plant::{OcularPlant, OcularState, N_STATES};
use super::{OcularError, OcularParams};

/// Work budget of the pulse-width search ([`OcularPlant::pulse_step_between`], run by the
/// FMU's fmi2ExitInitializationMode with pulse_step = rule), in integrator steps (accepted +
/// rejected): at most [`PULSE_WIDTH_LANDING_STEP_BUDGET`] in each of its landing simulations
/// (one per trial width: the pulse, as far as the kept pulse phase does not cover it, and the
/// flight after it, see `landing`) and [`PULSE_WIDTH_STEP_BUDGET`] in all. When either is used up
/// the search stops with [`OcularError::BudgetExceeded`], naming the parameter that most likely
/// made the plant too stiff, instead of running on (a muscle mass M = 6.5e-6 g once took 146 s
/// here: its muscle mode is 4e4 times faster than the default's, and the explicit integrator's
/// steps 4e4 times shorter).
///
/// Measured (`pulse_width_search_work_is_bounded` in the tests prints it): the default plant
/// needs at most 1 181 steps in one landing simulation and 2 118 in all (45 deg, the largest
/// amplitude the FMU accepts; 574 and 1 258 for the 10 deg saccade of Figures 6 and 7), in 3
/// landing simulations (before the search of issue 11: 2 746 and 68 046 in 22-27). The budgets
/// were kept, so every plant whose search ended within them still does: they are 51 and 472 times
/// the 45 deg figures and never bind for the default plant (the same pulse-step bit for bit as
/// without them, tested). (The figures below for plants at the FMU's bounds were measured with the
/// former pulse-step rule, before issue 14.) Inside the FMU's parameter bounds one parameter at its stiff end needs at
/// most 4 638 steps per landing and 9 717 in all (M at 1/10 of its default, 30 deg), and the corner
/// with M/10, F0 x10, B_pm x10, J_g/10 and the shortest time constants together 26 817 and 113 542
/// (9 trials: the first guess is the default plant's width); corners with B_g x100 on top of those
/// (globe time constant 1000 times the default's) find no width or exceed the budget and end in the
/// error. At 0.2-0.4 µs per step (release build; a stiff plant rejects more steps) a hopeless search
/// stops within about 0.02 s (per landing simulation) to 0.4 s (in all).
pub const PULSE_WIDTH_LANDING_STEP_BUDGET: usize = 60_000;

/// See [`PULSE_WIDTH_LANDING_STEP_BUDGET`].
pub const PULSE_WIDTH_STEP_BUDGET: usize = 1_000_000;

/// What the default plant needs (see [`PULSE_WIDTH_LANDING_STEP_BUDGET`]), for the messages.
const DEFAULT_LANDING_STEPS: usize = 1_181;
const DEFAULT_SEARCH_STEPS: usize = 2_118;

/// Limits of one pulse-width search, in integrator steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct SearchLimits {
    pub per_landing: usize,
    pub total: usize,
}

impl SearchLimits {
    pub const DEFAULT: Self = Self { per_landing: PULSE_WIDTH_LANDING_STEP_BUDGET, total: PULSE_WIDTH_STEP_BUDGET };
    #[cfg(test)]
    pub const UNLIMITED: Self = Self { per_landing: usize::MAX, total: usize::MAX };
}

/// The work one pulse-width search did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct SearchWork {
    /// Integrator steps (accepted + rejected) in all.
    pub steps: usize,
    /// Landing simulations (trial widths).
    pub landings: usize,
    /// Most integrator steps of one landing simulation.
    pub max_landing_steps: usize,
    /// Right-hand sides of the plant evaluated (integration and the linearisation).
    pub rhs: usize,
}

/// Most landing simulations of one pulse-width search (the default plant needs 4 to 6); running out
/// of them is [`OcularError::BudgetExceeded`] (a landing error that is not monotone in the width).
pub const PULSE_WIDTH_MAX_TRIALS: usize = 40;

/// Pulse-width tolerance of the search [s] (the former bisection's): it stops when the secant's
/// correction is below this, and the convergence being superlinear, the width it returns is then much
/// closer to the root (about 1e-11 s for the default plant).
const PULSE_WIDTH_TOL: f64 = 1e-7;

/// Shortest and longest pulse widths the search tries [s].
const PULSE_WIDTH_MIN: f64 = 1e-3;
const PULSE_WIDTH_MAX: f64 = 0.3;

/// The default plant's pulse widths [ms] at some amplitudes [deg] (what the search finds; the test
/// `pulse_width_guess_is_the_default_plants_widths` holds them).
pub(crate) const DEFAULT_WIDTHS: [(f64, f64); 16] = [
    (1.0, 20.507732),
    (1.5, 21.102756),
    (2.0, 21.690967),
    (3.0, 22.852725),
    (5.0, 25.105423),
    (7.0, 26.988085),
    (10.0, 30.386026),
    (12.0, 32.765078),
    (15.0, 36.354309),
    (17.0, 38.782936),
    (20.0, 42.661652),
    (25.0, 49.787725),
    (30.0, 57.459721),
    (35.0, 65.883476),
    (40.0, 75.337781),
    (45.0, 86.248204),
];

/// The first trial width [s] for a saccade of `amp` degrees: the default plant's, interpolated
/// linearly in log-log between [`DEFAULT_WIDTHS`] (extrapolated beyond them). Only the number of trials
/// depends on it (3 for the default plant when it is within about 0.5 %), not the width found.
fn width_guess(amp: f64) -> f64 {
    let la = amp.abs().max(1e-3).ln();
    let k = DEFAULT_WIDTHS.windows(2).position(|p| amp.abs() <= p[1].0).unwrap_or(DEFAULT_WIDTHS.len() - 2);
    let ((a0, w0), (a1, w1)) = (DEFAULT_WIDTHS[k], DEFAULT_WIDTHS[k + 1]);
    let f = (la - a0.ln()) / (a1.ln() - a0.ln());
    ((w0.ln() + f * (w1.ln() - w0.ln())).exp() * 1e-3).clamp(PULSE_WIDTH_MIN, PULSE_WIDTH_MAX)
}

/// The root of the landing error `e`, increasing in the width: from `guess`, a secant on the last two
/// trials, which until the root is bracketed may only move towards it (at most 4 times further per
/// trial) and afterwards stays inside the bracket (regula falsi, then halving, where the secant would
/// leave it). Errors as the former bisection's: a 1 ms pulse already overshooting, a 300 ms one still
/// short, or [`PULSE_WIDTH_MAX_TRIALS`] trials without converging.
fn solve_width(e: &mut impl FnMut(f64) -> Result<f64, OcularError>, guess: f64, amp: f64) -> Result<f64, OcularError> {
    let (mut x0, mut f0) = (guess, e(guess)?);
    // the second trial 1 % towards the root
    let mut x1 = if f0 < 0.0 { (guess * 1.01).min(PULSE_WIDTH_MAX) } else { (guess / 1.01).max(PULSE_WIDTH_MIN) };
    if x1 == x0 {
        // the guess is at a bound already: try the other side of it
        x1 = if f0 < 0.0 { x0 / 1.01 } else { x0 * 1.01 };
    }
    let mut f1 = e(x1)?;
    // the bracket: the largest width known to land short, the smallest known to overshoot
    // (width, error)
    type Trial = Option<(f64, f64)>;
    let (mut lo, mut hi): (Trial, Trial) = (None, None);
    let note = |x: f64, f: f64, lo: &mut Trial, hi: &mut Trial| {
        if f < 0.0 && lo.is_none_or(|(l, _)| x > l) {
            *lo = Some((x, f));
        }
        if f > 0.0 && hi.is_none_or(|(h, _)| x < h) {
            *hi = Some((x, f));
        }
    };
    note(x0, f0, &mut lo, &mut hi);
    for _ in 2..PULSE_WIDTH_MAX_TRIALS {
        if f1 == 0.0 {
            return Ok(x1);
        }
        note(x1, f1, &mut lo, &mut hi);
        let secant = x1 - f1 * (x1 - x0) / (f1 - f0);
        let next = match (lo, hi) {
            (Some((l, fl)), Some((h, fh))) => {
                if h - l <= PULSE_WIDTH_TOL {
                    return Ok(0.5 * (l + h));
                }
                if secant > l && secant < h {
                    secant
                } else {
                    let falsi = l - fl * (h - l) / (fh - fl);
                    if falsi > l && falsi < h {
                        falsi
                    } else {
                        0.5 * (l + h)
                    }
                }
            }
            (Some((l, fl)), None) => {
                if l >= PULSE_WIDTH_MAX {
                    return Err(OcularError::NoPulseWidth {
                        amplitude: amp,
                        why: format!("even a {} ms pulse does not reach the target (error {fl} deg)", PULSE_WIDTH_MAX * 1e3),
                    });
                }
                let s = if secant.is_finite() && secant > l { secant } else { 2.0 * l };
                s.clamp((1.0 + 1e-4) * l, 4.0 * l).min(PULSE_WIDTH_MAX)
            }
            (None, Some((h, fh))) => {
                if h <= PULSE_WIDTH_MIN {
                    return Err(OcularError::NoPulseWidth {
                        amplitude: amp,
                        why: format!("a {} ms pulse already reaches the target (error {fh} deg)", PULSE_WIDTH_MIN * 1e3),
                    });
                }
                let s = if secant.is_finite() && secant < h { secant } else { 0.5 * h };
                s.clamp(0.25 * h, h / (1.0 + 1e-4)).max(PULSE_WIDTH_MIN)
            }
            (None, None) => unreachable!("f1 is not zero, so it lands short or long"),
        };
        if (next - x1).abs() <= PULSE_WIDTH_TOL && lo.is_some() && hi.is_some() {
            return Ok(next);
        }
        (x0, f0) = (x1, f1);
        x1 = next;
        f1 = e(x1)?;
    }
    Err(OcularError::BudgetExceeded {
        what: format!(
            "the pulse-width search for a {amp} deg saccade did not converge to {PULSE_WIDTH_TOL} s in {PULSE_WIDTH_MAX_TRIALS} trials"
        ),
        likely_cause: "a landing error that is not monotone in the pulse width (check the pulse-step rule)".into(),
    })
}

/// The plant with innervations held constant over one integration segment.
struct HeldOde<'a> {
    plant: &'a OcularPlant,
    n: [f64; 2],
}

impl ODE<f64, [f64; N_STATES]> for HeldOde<'_> {
    #[inline]
    fn diff(&self, _t: f64, y: &[f64; N_STATES], dy: &mut [f64; N_STATES]) {
        self.plant.rhs(y, self.n, dy);
    }
}

/// The plant after the pulse of a pulse-slide-step: the innervation `PulseStep::eval(t)` is smooth there.
struct SlideOde<'a> {
    plant: &'a OcularPlant,
    pulse: &'a PulseStep,
}

impl ODE<f64, [f64; N_STATES]> for SlideOde<'_> {
    #[inline]
    fn diff(&self, t: f64, y: &[f64; N_STATES], dy: &mut [f64; N_STATES]) {
        self.plant.rhs(y, self.pulse.eval(t), dy);
    }
}

/// A simulated trajectory sampled every `dt_out`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// Sample times [s].
    pub t: Vec<f64>,
    /// States at the sample times.
    pub x: Vec<OcularState>,
    /// Innervations (n1, n2) at the sample times.
    pub n: Vec<[f64; 2]>,
}

/// Metrics of the (first) saccade in a trajectory, in the saccade's direction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SaccadeMetrics {
    /// +1 for θ increasing (abduction), −1 for decreasing.
    pub direction: f64,
    /// Threshold [deg/s].
    pub threshold: f64,
    /// First time the speed in the saccade's direction exceeds the threshold [s].
    pub start: f64,
    /// First time after the peak that it falls below the threshold again [s].
    pub end: f64,
    /// end − start [s].
    pub duration: f64,
    /// Peak velocity in the saccade's direction [deg/s] (positive).
    pub peak_velocity: f64,
    /// Time of the peak [s].
    pub peak_time: f64,
    /// θ at the start sample of the trajectory [deg].
    pub initial_position: f64,
    /// θ at `end` [deg].
    pub position_at_end: f64,
    /// θ at the last sample [deg].
    pub final_position: f64,
    /// Largest excursion in the saccade's direction, direction · max(θ) [deg].
    pub max_excursion: f64,
}

fn lerp(t0: f64, t1: f64, y0: f64, y1: f64, y: f64) -> f64 {
    if y1 == y0 {
        t0
    } else {
        t0 + (t1 - t0) * (y - y0) / (y1 - y0)
    }
}

impl Trajectory {
    pub fn theta(&self) -> Vec<f64> {
        self.x.iter().map(|s| s.theta()).collect()
    }

    pub fn velocity(&self) -> Vec<f64> {
        self.x.iter().map(|s| s.velocity()).collect()
    }

    /// Number of complete samples (time and state; the fields are public, so a hand-made
    /// trajectory may have vectors of different lengths).
    fn len(&self) -> usize {
        self.t.len().min(self.x.len())
    }

    /// θ at time `t` by linear interpolation between samples (clamped to the ends; NaN
    /// for an empty trajectory).
    pub fn theta_at(&self, t: f64) -> f64 {
        let n = self.len();
        if n == 0 {
            return f64::NAN;
        }
        let k = self.t[..n].partition_point(|&s| s <= t);
        if k == 0 {
            return self.x[0].theta();
        }
        if k >= n {
            return self.x[n - 1].theta();
        }
        let (t0, t1) = (self.t[k - 1], self.t[k]);
        let (y0, y1) = (self.x[k - 1].theta(), self.x[k].theta());
        if t1 > t0 {
            y0 + (y1 - y0) * (t - t0) / (t1 - t0)
        } else {
            y1
        }
    }

    /// Metrics of the first saccade (velocity-threshold detection, Inchingolo 1985:
    /// 30 deg/s). Crossing times and θ at them are interpolated linearly between samples.
    /// Error if the speed never exceeds the threshold or does not fall below it again.
    pub fn saccade_metrics(&self, threshold: f64) -> Result<SaccadeMetrics, OcularError> {
        if !(threshold.is_finite() && threshold > 0.0) {
            return Err(OcularError::InvalidInput {
                name: "threshold",
                value: threshold,
                why: "velocity threshold must be positive".into(),
            });
        }
        let nsamp = self.len();
        if nsamp < 2 {
            return Err(OcularError::InvalidInput { name: "samples", value: nsamp as f64, why: "need at least two samples".into() });
        }
        let v: Vec<f64> = self.x[..nsamp].iter().map(|s| s.velocity()).collect();
        let (kmax, vmax) = v.iter().enumerate().fold((0, 0.0f64), |(k, m), (j, &x)| if x.abs() > m.abs() { (j, x) } else { (k, m) });
        let dir = if vmax >= 0.0 { 1.0 } else { -1.0 };
        if vmax.abs() < threshold {
            return Err(OcularError::InvalidInput {
                name: "peak_velocity",
                value: vmax.abs(),
                why: format!("no saccade: the speed never exceeds the {threshold} deg/s threshold"),
            });
        }
        let s = |k: usize| dir * v[k];
        // Start: last upward crossing before the peak.
        let mut ks = kmax;
        while ks > 0 && s(ks - 1) >= threshold {
            ks -= 1;
        }
        let start = if ks == 0 { self.t[0] } else { lerp(self.t[ks - 1], self.t[ks], s(ks - 1), s(ks), threshold) };
        let mut ke = kmax;
        while ke + 1 < nsamp && s(ke + 1) >= threshold {
            ke += 1;
        }
        if ke + 1 >= nsamp {
            return Err(OcularError::InvalidInput {
                name: "t_end",
                value: self.t[nsamp - 1],
                why: "the saccade had not ended (speed still above threshold) at the last sample".into(),
            });
        }
        let end = lerp(self.t[ke], self.t[ke + 1], s(ke), s(ke + 1), threshold);
        let max_excursion = self.x[..nsamp].iter().map(|x| dir * x.theta()).fold(f64::NEG_INFINITY, f64::max);
        Ok(SaccadeMetrics {
            direction: dir,
            threshold,
            start,
            end,
            duration: end - start,
            peak_velocity: vmax.abs(),
            peak_time: self.t[kmax],
            initial_position: self.x[0].theta(),
            position_at_end: self.theta_at(end),
            final_position: self.x[nsamp - 1].theta(),
            max_excursion,
        })
    }
}

/// A budget of integrator steps: `left` steps remain; [`Budget::unlimited`] never binds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Budget {
    left: usize,
    /// Steps used so far (for the report).
    used: usize,
}

impl Budget {
    fn unlimited() -> Self {
        Self { left: usize::MAX, used: 0 }
    }
}

/// A parameter value for a message: plain in [1e-3, 1e4), in exponent form otherwise.
fn num(x: f64) -> String {
    if x == 0.0 || (1e-3..1e4).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

impl OcularPlant {
    /// Integrates one segment of constant innervation within the step budget (see
    /// [`OcularPlant::integrate_budgeted`]).
    fn integrate_held(
        &self,
        x: &mut [f64; N_STATES],
        t0: f64,
        t1: f64,
        n: [f64; 2],
        opts: &OdeOptions,
        budget: &mut Budget,
    ) -> Result<OdeStats, OcularError> {
        self.integrate_budgeted(&HeldOde { plant: self, n }, x, t0, t1, opts, budget)
    }

    /// Integrates the slide after the pulse of `pulse` from `t0` to `t1` (both at or after its end) within
    /// the step budget, as [`OcularPlant::integrate_held`] does for a constant innervation.
    fn integrate_slide(
        &self,
        x: &mut [f64; N_STATES],
        t0: f64,
        t1: f64,
        pulse: &PulseStep,
        opts: &OdeOptions,
        budget: &mut Budget,
    ) -> Result<OdeStats, OcularError> {
        self.integrate_budgeted(&SlideOde { plant: self, pulse }, x, t0, t1, opts, budget)
    }

    /// Integrates `ode` within the step budget: the integrator's own step limit of the call is
    /// `min(opts.max_steps, budget.left)`, and an integration stopped by the budget (not by
    /// `opts.max_steps`) is [`OcularError::BudgetExceeded`].
    fn integrate_budgeted<O: ODE<f64, [f64; N_STATES]>>(
        &self,
        ode: &O,
        x: &mut [f64; N_STATES],
        t0: f64,
        t1: f64,
        opts: &OdeOptions,
        budget: &mut Budget,
    ) -> Result<OdeStats, OcularError> {
        let binding = budget.left < opts.max_steps;
        let exceeded = |used: usize| OcularError::BudgetExceeded {
            what: format!("more than {used} integrator steps"),
            likely_cause: self.likely_stiffness_cause(),
        };
        if budget.left == 0 {
            return Err(exceeded(budget.used));
        }
        let limited = OdeOptions { max_steps: opts.max_steps.min(budget.left), ..*opts };
        match integrate(ode, t0, t1, x, &limited) {
            Ok(st) => {
                let steps = st.accepted + st.rejected;
                budget.left = budget.left.saturating_sub(steps);
                budget.used = budget.used.saturating_add(steps);
                Ok(st)
            }
            Err(why) if binding && why.is_step_limit() => {
                budget.used = budget.used.saturating_add(budget.left);
                budget.left = 0;
                Err(exceeded(budget.used))
            }
            Err(why) => Err(OcularError::Integration { why }),
        }
    }

    /// Time constants [s] of the plant's fast modes, from its linearisation:
    /// `[muscle, globe, activation]`. Muscle: the muscle-mass mode of
    /// `(M/g) l_m'' = −(F0 (1 + 1/A)/v0 + B_pm ρ) l_m' + …` (Hill's slope at v = 0 and full
    /// activation plus the passive viscosity), `M/(g c)`, the shortest of the two muscles;
    /// globe: `min(J_g/B_g, sqrt(J_g/(K_g + 2 k_s)))` (damping and the stiffest globe-tendon
    /// oscillation); activation: `min(τ_act, τ_deact)`. The explicit integrator's step is of
    /// the order of the shortest (default plant: 4.5e-5 s, the muscle mode).
    pub fn fast_time_constants(params: &OcularParams) -> [f64; 3] {
        let rho = super::params::deg_per_mm(params.radius);
        let muscle = params
            .muscles
            .iter()
            .map(|m| m.mass / (G_MM * (m.f0 * (1.0 + 1.0 / m.hill_a) / m.v0 + m.b_pm * rho)))
            .fold(f64::INFINITY, f64::min);
        let k_t: f64 = params.muscles.iter().map(|m| m.k_s).sum();
        let damping = if params.b_g > 0.0 { params.j_g / params.b_g } else { f64::INFINITY };
        let globe = damping.min((params.j_g / (params.k_g + k_t)).sqrt());
        [muscle, globe, params.tau_act.min(params.tau_deact)]
    }

    /// Which parameter most likely makes this plant expensive to integrate: the fast mode
    /// that is shortest relative to the default plant's, and in it the parameter that moved
    /// furthest in the stiff direction (names as the FMU's variables).
    pub fn likely_stiffness_cause(&self) -> String {
        let (p, d) = (&self.params, OcularParams::default());
        let (now, def) = (Self::fast_time_constants(p), Self::fast_time_constants(&d));
        let ratio: Vec<f64> = (0..3).map(|k| def[k] / now[k]).collect();
        let k = (0..3).fold(0, |best, k| if ratio[k] > ratio[best] { k } else { best });
        if ratio[k].is_nan() || ratio[k] <= 1.0 {
            return format!(
                "no parameter makes the plant stiffer than the default (fastest time constant {:.3e} s, default {:.3e} s); \
                 check the amplitude and the pulse-step rule",
                now.iter().cloned().fold(f64::INFINITY, f64::min),
                def.iter().cloned().fold(f64::INFINITY, f64::min)
            );
        }
        let (m, md) = (&p.muscles[0], &d.muscles[0]);
        let rho = self.rho;
        // Each candidate: (how far it moved in the stiff direction, description).
        let candidates: Vec<(f64, String)> = match k {
            0 => vec![
                (md.mass / m.mass, format!("muscle mass M = {} g (default {:.4} g)", num(m.mass), md.mass)),
                (m.f0 / md.f0, format!("maximal active tension F0 = {} gf (default {:.1} gf)", num(m.f0), md.f0)),
                (
                    (m.b_pm * rho) / (md.f0 * (1.0 + 1.0 / md.hill_a) / md.v0 + md.b_pm * rho),
                    format!("passive muscle viscosity B_pm = {} gf.s/deg (default {:.4} gf.s/deg)", num(m.b_pm), md.b_pm),
                ),
            ],
            1 => vec![
                (d.j_g / p.j_g, format!("globe inertia J_g = {} gf.s2/deg (default {:.3e})", num(p.j_g), d.j_g)),
                (p.b_g / d.b_g, format!("globe viscosity B_g = {} gf.s/deg (default {:.4})", num(p.b_g), d.b_g)),
            ],
            _ => vec![
                (d.tau_act / p.tau_act, format!("activation time constant tau_act = {} s (default {} s)", num(p.tau_act), d.tau_act)),
                (
                    d.tau_deact / p.tau_deact,
                    format!("deactivation time constant tau_deact = {} s (default {} s)", num(p.tau_deact), d.tau_deact),
                ),
            ],
        };
        let which = candidates.iter().fold(&candidates[0], |best, c| if c.0 > best.0 { c } else { best });
        let mode = [
            "the muscle-mass mode M/(g (F0 (1 + 1/A)/v0 + B_pm rho))",
            "the globe mode min(J_g/B_g, sqrt(J_g/(K_g + 2 k_s)))",
            "activation min(tau_act, tau_deact)",
        ][k];
        format!(
            "{}: {mode} has time constant {:.3e} s against {:.3e} s in the default plant ({:.2e} times shorter), \
             and the explicit integrator's steps must be of that order",
            which.1, now[k], def[k], ratio[k]
        )
    }

    /// Advances `state` from `t` to `t + h` (a co-simulation doStep). With
    /// [`NeuralDrive::PulseStep`] the integration stops at the pulse's switching times
    /// inside the step; with [`NeuralDrive::Held`] the innervations are constant over the
    /// step. On error the state is left unchanged.
    pub fn advance(&self, state: &mut OcularState, t: f64, h: f64, drive: NeuralDrive<'_>) -> Result<OdeStats, OcularError> {
        self.advance_within(state, t, h, drive, &mut Budget::unlimited())
    }

    /// [`OcularPlant::advance`] within a step budget.
    fn advance_within(
        &self,
        state: &mut OcularState,
        t: f64,
        h: f64,
        drive: NeuralDrive<'_>,
        budget: &mut Budget,
    ) -> Result<OdeStats, OcularError> {
        if !t.is_finite() {
            return Err(OcularError::InvalidInput { name: "t", value: t, why: "time must be finite".into() });
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(OcularError::InvalidInput { name: "h", value: h, why: "step size must be positive and finite [s]".into() });
        }
        drive.validate()?;
        self.check_state(state)?;
        let opts = self.params.ode;
        let mut x = state.x;
        let mut total = OdeStats::default();
        let t1 = t + h;
        // A piece of the step: innervation `n` held, or (Some(pulse)) the slide after the pulse.
        let mut seg = |x: &mut [f64; N_STATES], a: f64, b: f64, n: [f64; 2], slide: Option<&PulseStep>| -> Result<(), OcularError> {
            if b > a {
                let st = match slide {
                    Some(p) => self.integrate_slide(x, a, b, p, &opts, budget)?,
                    None => self.integrate_held(x, a, b, n, &opts, budget)?,
                };
                total.accepted += st.accepted;
                total.rejected += st.rejected;
                total.f_evals += st.f_evals;
            }
            Ok(())
        };
        match drive {
            NeuralDrive::Held(n) => seg(&mut x, t, t1, n, None)?,
            NeuralDrive::PulseStep(p) => {
                let mut a = t;
                for b in p.breakpoints_in(t, t1).chain(std::iter::once(t1)) {
                    // innervation on [a, b) is the value just after a; after the pulse it may slide
                    let sliding = p.has_slide() && a >= p.offset();
                    seg(&mut x, a, b, p.eval(a), sliding.then_some(p))?;
                    a = b;
                }
            }
        }
        let new = OcularState { x };
        self.check_state(&new)?;
        *state = new;
        Ok(total)
    }

    /// Simulates from `x0` at t = 0 to `t_end` under the pulse-step, sampling every
    /// `dt_out` (the last sample is at `t_end`).
    pub fn simulate_from(&self, x0: OcularState, pulse: &PulseStep, t_end: f64, dt_out: f64) -> Result<Trajectory, OcularError> {
        self.simulate_within(x0, pulse, t_end, dt_out, &mut Budget::unlimited())
    }

    /// [`OcularPlant::simulate_from`] within a step budget.
    fn simulate_within(
        &self,
        x0: OcularState,
        pulse: &PulseStep,
        t_end: f64,
        dt_out: f64,
        budget: &mut Budget,
    ) -> Result<Trajectory, OcularError> {
        pulse.validate()?;
        if !(t_end.is_finite() && t_end > 0.0) {
            return Err(OcularError::InvalidInput { name: "t_end", value: t_end, why: "end time must be positive and finite [s]".into() });
        }
        if !(dt_out.is_finite() && dt_out > 0.0 && dt_out <= t_end) {
            return Err(OcularError::InvalidInput {
                name: "dt_out",
                value: dt_out,
                why: "output interval must be positive and <= t_end".into(),
            });
        }
        let n_out = (t_end / dt_out).ceil() as usize;
        if n_out > 10_000_000 {
            return Err(OcularError::InvalidInput { name: "dt_out", value: dt_out, why: "more than 1e7 samples".into() });
        }
        let mut traj = Trajectory { t: Vec::with_capacity(n_out + 1), x: Vec::with_capacity(n_out + 1), n: Vec::with_capacity(n_out + 1) };
        let mut s = x0;
        self.check_state(&s)?;
        traj.t.push(0.0);
        traj.x.push(s);
        traj.n.push(pulse.eval(0.0));
        let mut t = 0.0;
        for k in 1..=n_out {
            let tk = (k as f64 * dt_out).min(t_end);
            self.advance_within(&mut s, t, tk - t, NeuralDrive::PulseStep(pulse), budget)?;
            t = tk;
            traj.t.push(t);
            traj.x.push(s);
            traj.n.push(pulse.eval(t));
        }
        Ok(traj)
    }

    /// Simulates from the equilibrium of the pulse-step's initial innervation.
    pub fn simulate(&self, pulse: &PulseStep, t_end: f64, dt_out: f64) -> Result<Trajectory, OcularError> {
        let x0 = self.equilibrium(pulse.initial)?;
        self.simulate_from(x0, pulse, t_end, dt_out)
    }

    /// Pulse-step for a saccade of `amplitude_deg` from the primary position.
    pub fn pulse_step_for(&self, amplitude_deg: f64) -> Result<PulseStep, OcularError> {
        self.pulse_step_between(0.0, amplitude_deg)
    }

    /// Pulse-step for a saccade from θ = `from_deg` to `to_deg`. The rule:
    ///
    /// 1. initial and step levels are the tonic innervations that hold the eye at the two
    ///    positions exactly ([`OcularPlant::tonic_innervation`], a static-equilibrium
    ///    solve), so the final position is `to_deg` whatever the pulse;
    /// 2. the pulse is the saccadic burst, which saturates with the amplitude
    ///    ([`super::PulseStepRule::burst`], Van Gisbergen, Robinson & Gielen 1981): the agonist at
    ///    `s_ag + B (1 - s_ag)`, the antagonist inhibited to `s_ant (1 - B)`; after it the agonist
    ///    slides (dips below its step by `rule.slide_fraction` of the pulse's excess and recovers with
    ///    `rule.slide_tau`), which stops the eye on the target instead of letting it creep onto it
    ///    (see [`OcularPlant::rule_template`]);
    /// 3. the pulse width is solved so that the largest excursion of the eye over the pulse and
    ///    the 150 ms after it equals the target: a longer pulse overshoots (the eye then drifts
    ///    back, a glissade), a shorter one stops short (and drifts on), so the root is the pulse
    ///    after which the eye stops on the target with neither. The search is a safeguarded
    ///    secant on the eye's position at the window's end (the same sign and root, smooth;
    ///    `landing`), from the default plant's width for the amplitude: 3 trials for the default
    ///    plant (a bisection with a full simulation per step took 22-27).
    ///
    /// The search's work is bounded: at most [`PULSE_WIDTH_LANDING_STEP_BUDGET`] integrator
    /// steps per trial width, [`PULSE_WIDTH_STEP_BUDGET`] in all and
    /// [`PULSE_WIDTH_MAX_TRIALS`] trials, beyond which it is [`OcularError::BudgetExceeded`] (a
    /// plant too stiff for the explicit integrator).
    pub fn pulse_step_between(&self, from_deg: f64, to_deg: f64) -> Result<PulseStep, OcularError> {
        self.pulse_step_counted(from_deg, to_deg, SearchLimits::DEFAULT).map(|(p, _)| p)
    }

    /// [`OcularPlant::pulse_step_between`] within the given limits; also returns the work
    /// the search did.
    pub(crate) fn pulse_step_counted(
        &self,
        from_deg: f64,
        to_deg: f64,
        limits: SearchLimits,
    ) -> Result<(PulseStep, SearchWork), OcularError> {
        let amp = to_deg - from_deg;
        if !(amp.is_finite() && from_deg.is_finite()) {
            return Err(OcularError::InvalidInput { name: "amplitude", value: amp, why: "amplitude must be finite [deg]".into() });
        }
        if amp.abs() < 0.5 {
            return Err(OcularError::InvalidInput {
                name: "amplitude",
                value: amp,
                why: "saccades below 0.5 deg are not modelled by a pulse-step here (the eye need not exceed the velocity threshold)".into(),
            });
        }
        let (template, x0, x_star) = self.rule_template(from_deg, to_deg)?;
        let mut landings = Landings::new(self, &x0, &template, to_deg, &x_star);
        let mut wk = SearchWork::default();
        count::add(&count::PULSE_SEARCHES, 1);
        let mut landing = |w: f64| -> Result<f64, OcularError> {
            let left = limits.total.saturating_sub(wk.steps);
            let per = limits.per_landing.min(left);
            let mut steps = Steps { left: per, used: 0 };
            wk.landings += 1;
            count::add(&count::LANDINGS, 1);
            let rhs_before = landings.rhs;
            let r = template.with_width(w).and_then(|_| landings.error(w, &mut steps));
            wk.steps += steps.used;
            wk.rhs += landings.rhs - rhs_before;
            count::add(&count::RHS, (landings.rhs - rhs_before) as u64);
            wk.max_landing_steps = wk.max_landing_steps.max(steps.used);
            r.map_err(|e| match e {
                OcularError::BudgetExceeded { likely_cause, .. } => {
                    let which = if per < limits.per_landing {
                        format!("its budget of {} integrator steps in all", limits.total)
                    } else {
                        format!("its budget of {} integrator steps per landing simulation", limits.per_landing)
                    };
                    OcularError::BudgetExceeded {
                        what: format!(
                            "the pulse-width search for a {amp} deg saccade (fmi2ExitInitializationMode with pulse_step = rule) \
                             needs more than {which} (stopped in landing simulation {} at pulse width {w} s after {} steps; \
                             the default plant needs at most {DEFAULT_LANDING_STEPS} per landing simulation and \
                             {DEFAULT_SEARCH_STEPS} in all)",
                            wk.landings, wk.steps
                        ),
                        likely_cause,
                    }
                }
                other => other,
            })
        };
        let w = solve_width(&mut landing, width_guess(amp), amp)?;
        let ps = template.with_width(w)?.with_onset(self.params.rule.onset)?;
        Ok((ps, wk))
    }

    /// The rule's pulse-slide-step from `from_deg` to `to_deg` with width 0 and onset 0 (the width is
    /// solved by the caller), the rest state at `from_deg` and the equilibrium at `to_deg` under the step.
    ///
    /// Steps: the tonic innervations that hold the eye at the two positions. Pulse: the burst
    /// `B = rule.burst(A)` raises the agonist to `s_ag + B (1 - s_ag)` and inhibits the antagonist to
    /// `s_ant (1 - B)`. Slide: the agonist dips `rule.slide_fraction` of its pulse's excess below its
    /// step at the pulse's end and recovers with `rule.slide_tau`.
    pub(crate) fn rule_template(&self, from_deg: f64, to_deg: f64) -> Result<(PulseStep, OcularState, OcularState), OcularError> {
        use super::params::MAX_GAZE_DEG;
        for (name, v) in [("amplitude", to_deg), ("from", from_deg)] {
            if v.abs() > MAX_GAZE_DEG {
                return Err(OcularError::InvalidInput {
                    name,
                    value: v,
                    why: format!(
                        "the eye plant holds gaze within +-{MAX_GAZE_DEG} deg (the human horizontal range, where Collins' fixation \
                         tensions were measured); a saccade must start and end inside [-{MAX_GAZE_DEG}, {MAX_GAZE_DEG}] deg"
                    ),
                });
            }
        }
        let amp = to_deg - from_deg;
        let initial = self.tonic_innervation(from_deg)?;
        let step = self.tonic_innervation(to_deg)?;
        let rule = &self.params.rule;
        let agonist = if amp > 0.0 { 0 } else { 1 };
        let b = rule.burst(amp);
        let pulse_ag = step[agonist] + b * (1.0 - step[agonist]);
        let pulse_ant = step[1 - agonist] * (1.0 - b);
        if pulse_ag <= step[agonist] {
            return Err(OcularError::NoPulseWidth {
                amplitude: amp,
                why: format!("the burst {b} does not raise the agonist above its step {}", step[agonist]),
            });
        }
        let mut slide = [0.0; 2];
        slide[agonist] = -rule.slide_fraction * (pulse_ag - step[agonist]);
        // the dip cannot go below silence
        slide[agonist] = slide[agonist].max(-step[agonist]);
        let x0 = self.state_at(from_deg, initial)?;
        let template = PulseStep::reciprocal(agonist, 0.0, 0.0, initial, pulse_ag, pulse_ant, step)?.with_slide(slide, rule.slide_tau)?;
        let x_star = self.state_at(to_deg, step)?;
        Ok((template, x0, x_star))
    }

    /// Signed landing error [deg] of pulse width `w` by a full simulation of the window (what the search
    /// did per trial width before [`Landings`]; the tests hold the cheap one against it): the largest
    /// excursion in the saccade's direction minus the target (positive = overshoot) over the pulse and
    /// 150 ms after.
    #[cfg(test)]
    pub(crate) fn landing_error_full(&self, from_deg: f64, to_deg: f64, w: f64) -> Result<f64, OcularError> {
        let (template, x0, _) = self.rule_template(from_deg, to_deg)?;
        self.landing_error(&x0, &template, w, to_deg, &mut Budget::unlimited())
    }

    /// Signed landing error [deg] for pulse width `w`: largest excursion in the saccade's
    /// direction minus the target (positive = overshoot) over the pulse and 150 ms after.
    #[cfg(test)]
    fn landing_error(&self, x0: &OcularState, template: &PulseStep, w: f64, target: f64, budget: &mut Budget) -> Result<f64, OcularError> {
        let p = template.with_width(w)?;
        let dir = (target - x0.theta()).signum();
        let traj = self.simulate_within(*x0, &p, w + 0.15, 1e-4, budget)?;
        let max_exc = traj.x.iter().map(|x| dir * x.theta()).fold(f64::NEG_INFINITY, f64::max);
        Ok(max_exc - dir * target)
    }
}

/// Simulates the plant with `params` under `pulse_step` from the equilibrium of its
/// initial innervation, sampled every `dt_out` up to `t_end`.
pub fn simulate(params: &OcularParams, pulse_step: &PulseStep, t_end: f64, dt_out: f64) -> Result<Trajectory, OcularError> {
    OcularPlant::new(params.clone())?.simulate(pulse_step, t_end, dt_out)
}
