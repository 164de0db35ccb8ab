//! A thin wrapper over the `differential-equations` crate, and beside it the integrators written here (Rosenbrock,
//! RKC, the muscles' Dormand-Prince in [`dopri5`]): integrate a small fixed-size ODE
//! `y' = f(t, y)`, `y: [f64; N]`, from `t0` to `t1` in place, with a chosen method and
//! tolerances, returning only the final state and a few statistics.
//!
//! Why a wrapper and not `IVP::ode(..).solve()`: the builder stores every accepted step in a
//! `Solution` (heap vectors); a co-simulation step needs only the end state, so this drives
//! the crate's `OrdinaryNumericalMethod::{init, step}` directly, the same loop as the crate's
//! own `solve_ode` (clip the last step to `t1`) without the output vectors.
//! The crate's solvers allocate a few small buffers at construction (Jacobian, LU) but the
//! state `[f64; N]` lives on the stack.

use std::cell::{Cell, RefCell};

use differential_equations::error::Error;
use differential_equations::methods::{ExplicitRungeKutta, ImplicitRungeKutta};
use differential_equations::ode::{OrdinaryNumericalMethod, ODE};
use differential_equations::status::Status;
use serde::{Deserialize, Serialize};

/// Integration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum OdeMethod {
    /// Dormand-Prince 5(4), explicit: cheapest for non-stiff problems.
    Dopri5,
    /// Dormand-Prince 8(5,3), explicit, high order.
    Dop853,
    /// Radau IIA order 5 (Hairer & Wanner), implicit, L-stable: stiff problems.
    Radau5,
    /// Rosenbrock (linearly implicit) 3(2), ROS3 of Sandu et al. (1997): L-stable, three stages and two
    /// right-hand sides per step plus a finite-difference Jacobian (N + 1 right-hand sides: N columns
    /// and ∂f/∂t), one N x N solve per stage, no iteration, no allocation. For small stiff systems
    /// where Radau5's Newton iterations and the crate's heap matrices cost more than the stiffness.
    Ros3,
    /// Rosenbrock 3(2), RODAS3 of Sandu et al. (1997): L-stable, method and embedded method stiffly
    /// accurate; four stages, three right-hand sides plus the Jacobian per step, as `Ros3`.
    Rodas3,
}
// Not offered, after trying them on the muscle models (differential-equations 0.7.0): the
// crate's ESDIRK/Kvaerno methods (absolute Newton tolerance, finite-difference Jacobian)
// report "stiffness" and give up at the C0 kinks of the passive and tendon curves at slack
// length, and its BDF reports "step size too small" on the first steps of the with-mass
// model. Radau5 (a port of Hairer's code) handles both models.

pub(crate) mod dopri5;

/// Options of one integration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OdeOptions {
    pub method: OdeMethod,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance (in the units of the state components).
    pub atol: f64,
    /// Maximum number of steps per call.
    pub max_steps: usize,
}

impl Default for OdeOptions {
    fn default() -> Self {
        Self { method: OdeMethod::Dopri5, rtol: 1e-6, atol: 1e-9, max_steps: 100_000 }
    }
}

/// Statistics of one integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OdeStats {
    pub accepted: usize,
    pub rejected: usize,
    /// Right-hand-side evaluations counted by the method (not those of Jacobians).
    pub f_evals: usize,
    /// Jacobian evaluations (finite differences: N right-hand sides for Radau5, N + 1 with ∂f/∂t for Ros3; none
    /// with an analytic Jacobian, [`integrate_with_jacobian`]).
    pub jacobians: usize,
}

impl std::ops::Add for OdeStats {
    type Output = OdeStats;
    /// The work of two integrations together.
    fn add(self, o: OdeStats) -> OdeStats {
        OdeStats {
            accepted: self.accepted + o.accepted,
            rejected: self.rejected + o.rejected,
            f_evals: self.f_evals + o.f_evals,
            jacobians: self.jacobians + o.jacobians,
        }
    }
}

/// A right-hand side `y' = f(t, y)` that can fail (a state outside the model's domain).
pub trait TryRhs<const N: usize> {
    type Error;
    fn try_diff(&self, t: f64, y: &[f64; N]) -> Result<[f64; N], Self::Error>;
}

impl<F, E, const N: usize> TryRhs<N> for F
where
    F: Fn(f64, &[f64; N]) -> Result<[f64; N], E>,
{
    type Error = E;
    fn try_diff(&self, t: f64, y: &[f64; N]) -> Result<[f64; N], E> {
        self(t, y)
    }
}

/// A [`TryRhs`] as an [`ODE`] for [`integrate`]: an evaluation that fails sets the derivative to
/// NaN, so the integrator rejects the step (a trial stage outside the domain: retried shorter)
/// or gives up, and its error is kept (the first one) to say why.
pub struct Fallible<R: TryRhs<N>, const N: usize> {
    pub rhs: R,
    error: RefCell<Option<R::Error>>,
}

impl<R: TryRhs<N>, const N: usize> Fallible<R, N> {
    pub fn new(rhs: R) -> Self {
        Self { rhs, error: RefCell::new(None) }
    }
    /// The first error of an evaluation since the last take, if any.
    pub fn take_error(&self) -> Option<R::Error> {
        self.error.borrow_mut().take()
    }
    pub fn into_error(self) -> Option<R::Error> {
        self.error.into_inner()
    }
    /// What an integration `r` over this right-hand side came to. A failed evaluation (a trial state outside the
    /// domain: a heel too deep, say) made its trial step rejected and retried shorter, so only if the integration
    /// itself failed is that evaluation's error the reason; without one, the integrator's (`from_ode`). No accepted
    /// step has a failed stage: the caller checks the end state.
    pub fn outcome<T>(self, r: Result<T, OdeError>, from_ode: impl FnOnce(OdeError) -> R::Error) -> Result<T, R::Error> {
        r.map_err(|why| self.into_error().unwrap_or_else(|| from_ode(why)))
    }
}

impl<R: TryRhs<N>, const N: usize> ODE<f64, [f64; N]> for Fallible<R, N> {
    fn diff(&self, t: f64, y: &[f64; N], dy: &mut [f64; N]) {
        match self.rhs.try_diff(t, y) {
            Ok(d) => *dy = d,
            Err(e) => {
                self.error.borrow_mut().get_or_insert(e);
                *dy = [f64::NAN; N];
            }
        }
    }
}

/// Why an integration failed.
#[derive(Debug, Clone, PartialEq)]
pub enum OdeError {
    /// The interval is not `t0 < t1`, both finite.
    BadInterval { t0: f64, t1: f64 },
    /// A tolerance is not positive and finite.
    BadTolerances { rtol: f64, atol: f64 },
    /// The call was stopped by its step limit `OdeOptions::max_steps` (the limit of this wrapper's loop, or the
    /// crate's own, which Radau5 keeps), not by a failure of the method: callers that pass a remaining work budget as
    /// the step limit tell the two apart with [`OdeError::is_step_limit`].
    StepLimit { max_steps: usize, t0: f64, t1: f64, t: f64 },
    /// The step size became too small (`h` None, the crate's test) or zero or not finite (`h`) at `t`.
    StepSize { t: f64, h: Option<f64> },
    /// An explicit method detected stiffness at `t`.
    Stiffness { t: f64 },
    /// A linear-algebra failure of the implicit method at `t` (the crate's message).
    LinearAlgebra { t: f64, msg: String },
    /// Anything else the crate reports (its own description).
    Method(String),
}

impl OdeError {
    /// Whether the integration was stopped by its step limit (see [`OdeError::StepLimit`]).
    pub fn is_step_limit(&self) -> bool {
        matches!(self, OdeError::StepLimit { .. })
    }

    fn from_crate<const N: usize>(e: &Error<f64, [f64; N]>, max_steps: usize, t0: f64, t1: f64) -> Self {
        match e {
            Error::BadInput { msg } => OdeError::Method(format!("bad input: {msg}")),
            Error::MaxSteps { t, .. } => OdeError::StepLimit { max_steps, t0, t1, t: *t },
            Error::StepSize { t, .. } => OdeError::StepSize { t: *t, h: None },
            Error::Stiffness { t, .. } => OdeError::Stiffness { t: *t },
            Error::LinearAlgebra { t, msg, .. } => OdeError::LinearAlgebra { t: *t, msg: msg.clone() },
            other => OdeError::Method(format!("{other:?}")),
        }
    }
}

impl std::fmt::Display for OdeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OdeError::BadInterval { t0, t1 } => write!(f, "need finite t0 < t1, got t0 = {t0}, t1 = {t1}"),
            OdeError::BadTolerances { rtol, atol } => write!(f, "tolerances must be positive, got rtol = {rtol}, atol = {atol}"),
            OdeError::StepLimit { max_steps, t0, t1, t } => {
                write!(f, "more than {max_steps} steps between t = {t0} and t = {t1} (stopped at t = {t})")
            }
            OdeError::StepSize { t, h: Some(h) } => write!(f, "step size became {h} at t = {t}"),
            OdeError::StepSize { t, h: None } => write!(f, "step size became too small at t = {t}"),
            OdeError::Stiffness { t } => write!(f, "stiffness detected at t = {t}: use an implicit method"),
            OdeError::LinearAlgebra { t, msg } => write!(f, "linear algebra failure at t = {t}: {msg}"),
            OdeError::Method(msg) => f.write_str(msg),
        }
    }
}

impl std::error::Error for OdeError {}

/// Dormand-Prince 5(4) is "first same as last": its seventh stage is the right-hand side at
/// the new point, the next step's first. The crate (0.7) evaluates it as a stage and then once
/// more at its separately summed `y_new` after accepting the step, one evaluation in seven for
/// nothing. This wrapper returns the stage's value for that call when `t` is the same and `y`
/// agrees to rounding (a few ulps per component: the two sums of the same terms), as Hairer's
/// DOPRI5, which uses the one vector for both, does.
/// The last evaluation: (t, y, f(t, y)).
type LastEval<const N: usize> = Option<(f64, [f64; N], [f64; N])>;

struct Fsal<'a, F, const N: usize> {
    ode: &'a F,
    last: RefCell<LastEval<N>>,
    reused: Cell<usize>,
}

impl<F: ODE<f64, [f64; N]>, const N: usize> ODE<f64, [f64; N]> for Fsal<'_, F, N> {
    fn diff(&self, t: f64, y: &[f64; N], dy: &mut [f64; N]) {
        let mut last = self.last.borrow_mut();
        if let Some((tl, yl, dyl)) = last.as_ref() {
            let close = |a: f64, b: f64| (a - b).abs() <= 8.0 * f64::EPSILON * a.abs().max(b.abs()) + f64::MIN_POSITIVE;
            if *tl == t && y.iter().zip(yl).all(|(a, b)| close(*a, *b)) {
                *dy = *dyl;
                self.reused.set(self.reused.get() + 1);
                return;
            }
        }
        self.ode.diff(t, y, dy);
        *last = Some((t, *y, *dy));
    }
}

/// A step that would leave less than `(STRETCH − 1) h` of the interval is stretched to end
/// at `t1`. `STRETCH` = 1 / the controllers' safety factor (0.9): the proposal `h` is the step
/// whose predicted error is 0.9⁵ ≈ 0.6 of the tolerance, so up to `h / 0.9` the prediction is
/// still within it; without this a proposal just short of the interval (0.91 ms of 1 ms,
/// common on the monolithic gait model) costs a second, nearly empty, step.
const STRETCH: f64 = 1.0 / 0.9;

fn drive<const N: usize, S, F>(
    solver: &mut S,
    ode: &F,
    t0: f64,
    t1: f64,
    y: &mut [f64; N],
    max_steps: usize,
    stretch: f64,
    h_next: &mut f64,
) -> Result<OdeStats, OdeError>
where
    S: OrdinaryNumericalMethod<f64, [f64; N]>,
    F: ODE<f64, [f64; N]>,
{
    let mut stats = OdeStats::default();
    let ev = solver.init(ode, t0, t1, y).map_err(|e| OdeError::from_crate(&e, max_steps, t0, t1))?;
    stats.f_evals += ev.function;
    solver.set_status(Status::Solving);
    let tiny = 10.0 * f64::EPSILON * t0.abs().max(t1.abs()).max(1.0);
    // The controller's last proposal before a step was clipped to end at t1: the clipped step
    // is shorter than the error allows, so what it proposes next understates the step size.
    let mut h_free = solver.h();
    loop {
        let mut clipped = false;
        if solver.t() + stretch * solver.h() >= t1 {
            let h_new = t1 - solver.t();
            if h_new.abs() <= tiny {
                *h_next = h_free;
                break;
            }
            h_free = h_free.min(solver.h());
            solver.set_h(h_new);
            clipped = true;
        } else {
            h_free = solver.h();
        }
        let ev = solver.step(ode).map_err(|e| OdeError::from_crate(&e, max_steps, t0, t1))?;
        stats.f_evals += ev.function;
        stats.jacobians += ev.jacobian;
        if let Status::RejectedStep = solver.status() {
            stats.rejected += 1;
            h_free = h_free.min(solver.h());
        } else {
            stats.accepted += 1;
            if (t1 - solver.t()).abs() <= tiny {
                *h_next = if clipped { h_free.max(solver.h()) } else { solver.h() };
                break;
            }
        }
        if stats.accepted + stats.rejected > max_steps {
            return Err(OdeError::StepLimit { max_steps, t0, t1, t: solver.t() });
        }
        if !solver.h().is_finite() || solver.h() <= 0.0 {
            return Err(OdeError::StepSize { t: solver.t(), h: Some(solver.h()) });
        }
    }
    *y = *solver.y();
    Ok(stats)
}

/// Integrates `ode` from `t0` to `t1 > t0`, overwriting `y` with the state at `t1`.
/// On error `y` is left unchanged and the error says why.
/// The first trial step is the whole interval; see [`integrate_hinted`] to carry the step
/// size over from the previous interval. (Bit for bit the integration of before the hint.)
pub fn integrate<const N: usize, F: ODE<f64, [f64; N]>>(
    ode: &F,
    t0: f64,
    t1: f64,
    y: &mut [f64; N],
    opts: &OdeOptions,
) -> Result<OdeStats, OdeError> {
    integrate_with(ode, t0, t1, y, opts, &mut 0.0, 1.0, None)
}

/// An analytic Jacobian for the Rosenbrock methods: `(∂f/∂y, ∂f/∂t)` at `(t, y)`, given `f(t, y)`
/// (evaluated just before, at the same point), `J[r][c] = ∂f_r/∂y_c`.
pub type JacobianFn<'a, const N: usize> = dyn Fn(f64, &[f64; N], &[f64; N]) -> ([[f64; N]; N], [f64; N]) + 'a;

/// As [`integrate`], with an analytic Jacobian `jac` ([`JacobianFn`]) for `Ros3` and `Rodas3` in place of
/// their finite differences (N + 1 right-hand sides a Jacobian); the other methods do not use it.
pub fn integrate_with_jacobian<const N: usize, F: ODE<f64, [f64; N]>>(
    ode: &F,
    jac: &JacobianFn<'_, N>,
    t0: f64,
    t1: f64,
    y: &mut [f64; N],
    opts: &OdeOptions,
) -> Result<OdeStats, OdeError> {
    integrate_with(ode, t0, t1, y, opts, &mut 0.0, 1.0, Some(jac))
}

/// As [`integrate`], with a step-size hint carried from one call to the next: on entry
/// `h_hint` is the first trial step (clipped to `t1 − t0`; 0, negative or not finite: the whole
/// interval); a step that would leave a sliver of the interval is stretched to end at `t1`
/// (see `STRETCH`); on success it is overwritten with the step size the controller
/// proposes for what follows (the proposal before the last step was clipped to end at `t1`,
/// if that is larger). Why: with a whole-interval first trial, every interval on which the
/// error allows less starts with a rejected step (on the gait skeleton, 287 rejections per
/// 550 one-millisecond intervals). The hint is state of the caller's simulation: keep it with
/// the ODE state (an FMU's serialized state), so that saving and restoring a state, or a
/// reset, reproduces a run bit for bit. On error `h_hint` is left unchanged.
pub fn integrate_hinted<const N: usize, F: ODE<f64, [f64; N]>>(
    ode: &F,
    t0: f64,
    t1: f64,
    y: &mut [f64; N],
    opts: &OdeOptions,
    h_hint: &mut f64,
) -> Result<OdeStats, OdeError> {
    integrate_with(ode, t0, t1, y, opts, h_hint, STRETCH, None)
}

/// [`integrate_hinted`] with an analytic Jacobian, as [`integrate_with_jacobian`]: the stiff steps of the
/// chapter's massless muscle, whose first whole-interval trial is rejected on most intervals at low activation.
pub fn integrate_hinted_with_jacobian<const N: usize, F: ODE<f64, [f64; N]>>(
    ode: &F,
    jac: &JacobianFn<'_, N>,
    t0: f64,
    t1: f64,
    y: &mut [f64; N],
    opts: &OdeOptions,
    h_hint: &mut f64,
) -> Result<OdeStats, OdeError> {
    integrate_with(ode, t0, t1, y, opts, h_hint, STRETCH, Some(jac))
}

/// Switching functions of a piecewise-smooth right-hand side at `(t, y)`: it is smooth wherever none of them
/// changes sign (a tendon going slack at F_t = 0, a passive force setting in at l~_m = x_s, ...).
pub type SwitchFn<'a, const N: usize, const K: usize> = dyn Fn(f64, &[f64; N]) -> [f64; K] + 'a;

/// A switching function that moves by less than this between two points does not count as crossed: a state that
/// sits on a kink (rounding noise around it) is not a crossing at every step.
pub(crate) const SWITCH_NOISE: f64 = 1e-12;

/// Whether a switching function changes sign from `ga` to `gb` (by more than rounding noise).
pub fn crosses<const K: usize>(ga: &[f64; K], gb: &[f64; K]) -> bool {
    first_crossing(ga, gb).is_some()
}

/// The switching function that changes sign first from `ga` to `gb` (by linear interpolation), if any does.
fn first_crossing<const K: usize>(ga: &[f64; K], gb: &[f64; K]) -> Option<usize> {
    let mut first: Option<(usize, f64)> = None;
    for (k, (a, b)) in ga.iter().zip(gb).enumerate() {
        if (*a >= 0.0) != (*b >= 0.0) && (a - b).abs() > SWITCH_NOISE {
            let theta = a / (a - b);
            if first.is_none_or(|(_, f)| theta < f) {
                first = Some((k, theta));
            }
        }
    }
    first.map(|(k, _)| k)
}

/// An integration from `(t0, y)` to `t1` with [`integrate_with_jacobian`] (any method; the Rosenbrock ones use `jac`)
/// already made, ending in `y1` with the switching functions `g0` at its start and `g1` at its end, done again from `y`
/// stopping at the kinks of a piecewise-smooth right-hand side (where a switching function of `switches` changes sign)
/// and going on from each, up to `max_kinks` of them; with no crossing, `y1` itself. Why: the Rosenbrock methods' error
/// estimate takes the Jacobian at the step's start, which is wrong past a kink for the method and its embedded one
/// alike, so a step across a kink is accepted with an error that does not follow the tolerance (the chapter's muscle at
/// a = a_min: 2.0e-6 N on the Millard benchmark at every rtol from 1e-5 to 1e-9, from the two steps where the passive
/// force sets in); used for the chapter muscle's Ros3 steps. An explicit method's estimate sees a kink and shrinks its
/// steps there, but at tight tolerances its error still stops short (Dopri5 on the same muscle: 3.2e-7 N at rtol 1e-9,
/// 1.1e-8 N stopped at the kink); the muscles' explicit steps are cut at kinks inside [`dopri5`], from the step's own
/// Hermite interpolant, which needs no integrations again. The crossing of the switching function that changes sign
/// first by linear interpolation between a segment's ends is located by [`crate::roots::illinois`], each residual an
/// integration from the segment's start, to 1e-8 of the interval (at most 30 residuals; at 1e-4 the step across it
/// still left 4e-7 on the closed-form test at rtol 1e-9); the segment then ends 1e-8 of the interval past it, on the
/// far side, and the next one goes on from there. If the root finder does not converge (a switching function that is
/// noise near zero), the segment's plain end stands. Not seen: a second switching function crossing before the located
/// one within the same segment. Returns the statistics of all the work (the residuals' integrations too; on an error
/// the work done is not counted). On success `y` is the state at `t1`; on error `y` is unchanged.
#[allow(clippy::too_many_arguments)]
pub fn integrate_across_kinks<const N: usize, const K: usize, F: ODE<f64, [f64; N]>>(
    ode: &F,
    jac: &JacobianFn<'_, N>,
    t0: f64,
    t1: f64,
    y: &mut [f64; N],
    (y1, g0, g1): ([f64; N], [f64; K], [f64; K]),
    opts: &OdeOptions,
    switches: &SwitchFn<'_, N, K>,
    max_kinks: usize,
) -> Result<OdeStats, OdeError> {
    // (above ~4.5e7 steps from t = 0 a 1e-8 fraction of the step would be below the spacing of t)
    let t_tol = (1e-8 * (t1 - t0)).max(4.0 * f64::EPSILON * t1.abs());
    let mut total = OdeStats::default();
    let (mut a, mut ya, mut ga) = (t0, *y, g0);
    let (mut yb, mut gb) = (y1, g1);
    let mut kinks = 0;
    loop {
        let Some(k) = first_crossing(&ga, &gb).filter(|_| kinks < max_kinks) else {
            *y = yb;
            return Ok(total);
        };
        kinks += 1;
        let residual = |tm: f64| {
            let mut ym = ya;
            total = total + integrate_with_jacobian(ode, jac, a, tm, &mut ym, opts)?;
            Ok(switches(tm, &ym)[k])
        };
        let (root, converged) = crate::roots::illinois(residual, a, t1, ga[k], gb[k], |lo, hi| (hi - lo).abs() <= t_tol, 30)?;
        if !converged {
            *y = yb;
            return Ok(total);
        }
        let t_past = (root + t_tol).min(t1);
        total = total + integrate_with_jacobian(ode, jac, a, t_past, &mut ya, opts)?;
        if t_past >= t1 {
            *y = ya;
            return Ok(total);
        }
        a = t_past;
        ga = switches(a, &ya);
        yb = ya;
        total = total + integrate_with_jacobian(ode, jac, a, t1, &mut yb, opts)?;
        gb = switches(t1, &yb);
    }
}

fn integrate_with<const N: usize, F: ODE<f64, [f64; N]>>(
    ode: &F,
    t0: f64,
    t1: f64,
    y: &mut [f64; N],
    opts: &OdeOptions,
    h_hint: &mut f64,
    stretch: f64,
    jac: Option<&JacobianFn<'_, N>>,
) -> Result<OdeStats, OdeError> {
    if !(t0.is_finite() && t1.is_finite() && t1 > t0) {
        return Err(OdeError::BadInterval { t0, t1 });
    }
    if !(opts.rtol.is_finite() && opts.rtol > 0.0 && opts.atol.is_finite() && opts.atol > 0.0) {
        return Err(OdeError::BadTolerances { rtol: opts.rtol, atol: opts.atol });
    }
    let (r, a, n) = (opts.rtol, opts.atol, opts.max_steps);
    let h_max = t1 - t0;
    let h0 = if h_hint.is_finite() && *h_hint > 0.0 { h_hint.min(h_max) } else { h_max };
    let mut h_next = h0;
    // First trial step = the hint or the whole interval (a communication step is usually short
    // enough; the controllers reject and shrink it otherwise), never the crate's initial
    // step-size heuristic, which costs extra right-hand-side evaluations on every call.
    // The solvers are configured through their public fields rather than the by-value
    // builder chain: each builder call moves the whole solver (the Dormand-Prince one holds
    // its tableau, ~1.5 kB), and at one solver per communication step those copies showed
    // up in callgrind as ~7% of the massless model's instructions.
    let stats = match opts.method {
        OdeMethod::Dopri5 => fresh(ExplicitRungeKutta::dopri5, |s| {
            (s.rtol, s.atol, s.h_max, s.h0, s.max_steps) = (r.into(), a.into(), h_max, h0, usize::MAX);
            let fsal = Fsal { ode, last: RefCell::new(None), reused: Cell::new(0) };
            let mut st = drive(s, &fsal, t0, t1, y, n, stretch, &mut h_next);
            if let Ok(st) = &mut st {
                st.f_evals -= fsal.reused.get();
            }
            st
        }),
        OdeMethod::Dop853 => fresh(ExplicitRungeKutta::dop853, |s| {
            (s.rtol, s.atol, s.h_max, s.h0, s.max_steps) = (r.into(), a.into(), h_max, h0, usize::MAX);
            drive(s, ode, t0, t1, y, n, stretch, &mut h_next)
        }),
        OdeMethod::Radau5 => {
            // A fresh Radau5 each call: its `init` reallocates the Jacobian and iteration
            // matrices as zeros but keeps its private "Jacobian/LU still valid" flags from the
            // previous integration, so a reused one could step with a zero Jacobian.
            let mut s = ImplicitRungeKutta::radau5();
            (s.rtol, s.atol, s.h_max, s.h0, s.max_steps) = (r.into(), a.into(), h_max, h0, n);
            drive(&mut s, ode, t0, t1, y, n, stretch, &mut h_next)
        }
        OdeMethod::Ros3 => rosenbrock(&ROS3, ode, jac, t0, t1, y, opts, stretch, &mut h_next),
        OdeMethod::Rodas3 => rosenbrock(&RODAS3, ode, jac, t0, t1, y, opts, stretch, &mut h_next),
    }?;
    *h_hint = h_next;
    Ok(stats)
}

/// A Rosenbrock method in Hairer & Wanner's (transformed, "U") form with at most four stages: with
/// W = I/(h γ) − J, J = ∂f/∂y and f_t = ∂f/∂t at (t, y),
///   W k_i = f(t + α_i h, y + Σ_j a_ij k_j) + Σ_j (c_ij/h) k_j + h γ_i f_t,
///   y_new = y + Σ m_i k_i, error estimate Σ e_i k_i (order `q` + 1 in h).
/// A stage without `new_f` reuses the previous stage's right-hand side (same point).
struct Rosenbrock {
    stages: usize,
    gamma: f64,
    a: [[f64; 4]; 4],
    c: [[f64; 4]; 4],
    alpha: [f64; 4],
    gamma_i: [f64; 4],
    new_f: [bool; 4],
    m: [f64; 4],
    e: [f64; 4],
    /// 1/(order of the error estimate): the step-size exponent.
    inv_q: f64,
}

/// ROS3 of Sandu, Verwer, Blom, Spee, Carmichael & Potra (1997), "Benchmarking stiff ODE solvers for
/// atmospheric chemistry problems II: Rosenbrock solvers", Atmos. Environ. 31: order 3(2), L-stable,
/// three stages, two right-hand sides (stages 2 and 3 at the same point).
// The coefficients with the digits published (the compiler rounds each to the nearest f64).
#[allow(clippy::excessive_precision)]
const ROS3: Rosenbrock = {
    const G: f64 = 0.435_866_521_508_458_999_416_019_451_193_56;
    Rosenbrock {
        stages: 3,
        gamma: G,
        a: [[0.0; 4], [1.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], [0.0; 4]],
        c: [
            [0.0; 4],
            [-1.015_617_108_387_770_209_197_560_011_554_5, 0.0, 0.0, 0.0],
            [4.075_995_645_253_769_982_480_583_535_806_7, 9.207_679_429_833_079_124_215_681_847_400_3, 0.0, 0.0],
            [0.0; 4],
        ],
        alpha: [0.0, G, G, 0.0],
        gamma_i: [G, 0.242_919_964_548_168_043_665_922_496_833_14, 2.185_138_002_766_405_851_151_316_948_583_2, 0.0],
        new_f: [true, true, false, false],
        m: [1.0, 6.169_794_704_382_824_559_255_361_568_973_0, -0.427_722_565_432_185_733_262_383_738_065_1, 0.0],
        e: [0.5, -2.907_955_871_680_546_982_171_823_620_801_7, 0.223_540_698_978_115_696_273_609_092_761_9, 0.0],
        inv_q: 1.0 / 3.0,
    }
};

/// RODAS3 of Sandu et al. (1997): order 3(2), four stages, three right-hand sides; the method and its
/// embedded one are both stiffly accurate (the last stages at t + h, y_new = Y_4 + k_4, the estimate
/// k_4), so both damp a stiff component completely and the estimate does not see a fast transient
/// that the step has already damped (a state moved off the slow manifold at a communication point).
const RODAS3: Rosenbrock = Rosenbrock {
    stages: 4,
    gamma: 0.5,
    a: [[0.0; 4], [0.0; 4], [2.0, 0.0, 0.0, 0.0], [2.0, 0.0, 1.0, 0.0]],
    c: [[0.0; 4], [4.0, 0.0, 0.0, 0.0], [1.0, -1.0, 0.0, 0.0], [1.0, -1.0, -8.0 / 3.0, 0.0]],
    alpha: [0.0, 0.0, 1.0, 1.0],
    gamma_i: [0.5, 1.5, 0.0, 0.0],
    new_f: [true, false, true, true],
    m: [2.0, 0.0, 1.0, 1.0],
    e: [0.0, 0.0, 0.0, 1.0],
    inv_q: 1.0 / 3.0,
};

/// LU factors of a small dense matrix (partial pivoting) on the stack.
struct SmallLu<const N: usize> {
    lu: [[f64; N]; N],
    perm: [usize; N],
}

impl<const N: usize> SmallLu<N> {
    /// None if a pivot is zero or not finite.
    fn new(mut a: [[f64; N]; N]) -> Option<Self> {
        let mut perm = [0; N];
        for (i, p) in perm.iter_mut().enumerate() {
            *p = i;
        }
        for k in 0..N {
            let p = (k..N).max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs())).unwrap_or(k);
            if !(a[p][k].is_finite() && a[p][k] != 0.0) {
                return None;
            }
            a.swap(k, p);
            perm.swap(k, p);
            for i in k + 1..N {
                let l = a[i][k] / a[k][k];
                a[i][k] = l;
                for j in k + 1..N {
                    a[i][j] -= l * a[k][j];
                }
            }
        }
        Some(Self { lu: a, perm })
    }

    fn solve(&self, b: &[f64; N]) -> [f64; N] {
        let mut x = [0.0; N];
        for i in 0..N {
            x[i] = b[self.perm[i]] - (0..i).map(|j| self.lu[i][j] * x[j]).sum::<f64>();
        }
        for i in (0..N).rev() {
            x[i] = (x[i] - (i + 1..N).map(|j| self.lu[i][j] * x[j]).sum::<f64>()) / self.lu[i][i];
        }
        x
    }
}

/// A Rosenbrock method from `t0` to `t1` with the step control of Hairer & Wanner (safety 0.9, growth in [0.2, 6],
/// no growth after a rejection); the first trial step `*h_next`. The Jacobian and ∂f/∂t are
/// finite differences (forward, increments √ε max(1e-5, |y_j|), close to Hairer's RADAU5, whose are
/// √(ε max(1e-5, |y_j|)); √ε max(1e-6, |t|)),
/// made once per accepted point and kept for the retries after a rejection; or `jac`'s, if given (then
/// counted in `OdeStats::jacobians` as well, but without right-hand sides).
fn rosenbrock<const N: usize, F: ODE<f64, [f64; N]>>(
    tab: &Rosenbrock,
    ode: &F,
    jac_fn: Option<&JacobianFn<'_, N>>,
    t0: f64,
    t1: f64,
    y: &mut [f64; N],
    opts: &OdeOptions,
    stretch: f64,
    h_next: &mut f64,
) -> Result<OdeStats, OdeError> {
    let (rtol, atol, max_steps) = (opts.rtol, opts.atol, opts.max_steps);
    let mut stats = OdeStats::default();
    let eval = |t: f64, y: &[f64; N]| {
        let mut dy = [0.0; N];
        ode.diff(t, y, &mut dy);
        dy
    };
    let tiny = 10.0 * f64::EPSILON * t0.abs().max(t1.abs()).max(1.0);
    let sqrt_eps = f64::EPSILON.sqrt();
    let (mut t, mut yv, mut h) = (t0, *y, *h_next);
    let mut h_free = h;
    let mut f0 = eval(t, &yv);
    stats.f_evals += 1;
    // (J, f_t) at (t, yv), valid until a step is accepted.
    let mut jac: Option<([[f64; N]; N], [f64; N])> = None;
    let mut reject_last = false;
    loop {
        let mut clipped = false;
        if t + stretch * h >= t1 {
            let h_new = t1 - t;
            if h_new.abs() <= tiny {
                *h_next = h_free;
                break;
            }
            h_free = h_free.min(h);
            h = h_new;
            clipped = true;
        } else {
            h_free = h;
        }
        let (j, ft) = *jac.get_or_insert_with(|| {
            stats.jacobians += 1;
            if let Some(jf) = jac_fn {
                return jf(t, &yv, &f0);
            }
            let mut j = [[0.0; N]; N];
            for c in 0..N {
                let d = sqrt_eps * yv[c].abs().max(1e-5);
                let mut yp = yv;
                yp[c] += d;
                let fp = eval(t, &yp);
                for r in 0..N {
                    j[r][c] = (fp[r] - f0[r]) / d;
                }
            }
            let dt = sqrt_eps * t.abs().max(1e-6);
            let fp = eval(t + dt, &yv);
            let mut ft = [0.0; N];
            for r in 0..N {
                ft[r] = (fp[r] - f0[r]) / dt;
            }
            (j, ft)
        });
        let g = 1.0 / (h * tab.gamma);
        let mut w = [[0.0; N]; N];
        for r in 0..N {
            for c in 0..N {
                w[r][c] = if r == c { g } else { 0.0 } - j[r][c];
            }
        }
        // A singular or non-finite iteration matrix, or a non-finite stage: rejected, retried at a quarter.
        let trial = match SmallLu::new(w) {
            None => None,
            Some(lu) => {
                let mut k = [[0.0; N]; 4];
                let mut f = f0;
                for i in 0..tab.stages {
                    if i > 0 && tab.new_f[i] {
                        let mut yi = yv;
                        for (j, kj) in k.iter().enumerate().take(i) {
                            for r in 0..N {
                                yi[r] += tab.a[i][j] * kj[r];
                            }
                        }
                        f = eval(t + tab.alpha[i] * h, &yi);
                        stats.f_evals += 1;
                    }
                    let mut b = [0.0; N];
                    for r in 0..N {
                        let coupling: f64 = (0..i).map(|j| tab.c[i][j] * k[j][r]).sum();
                        b[r] = f[r] + coupling / h + h * tab.gamma_i[i] * ft[r];
                    }
                    k[i] = lu.solve(&b);
                }
                let (mut y_new, mut e) = (yv, [0.0; N]);
                for r in 0..N {
                    for (i, ki) in k.iter().enumerate().take(tab.stages) {
                        y_new[r] += tab.m[i] * ki[r];
                        e[r] += tab.e[i] * ki[r];
                    }
                }
                let mut sum = 0.0;
                for r in 0..N {
                    let sc = atol + rtol * yv[r].abs().max(y_new[r].abs());
                    sum += (e[r] / sc) * (e[r] / sc);
                }
                let err = (sum / N as f64).sqrt();
                (err.is_finite() && y_new.iter().all(|v| v.is_finite())).then_some((y_new, err))
            }
        };
        match trial {
            Some((y_new, err)) if err <= 1.0 => {
                stats.accepted += 1;
                let mut fac = (0.9 * err.max(1e-10).powf(-tab.inv_q)).clamp(0.2, 6.0);
                if reject_last {
                    fac = fac.min(1.0);
                }
                reject_last = false;
                t = if clipped { t1 } else { t + h };
                yv = y_new;
                let h_prop = h * fac;
                if (t1 - t).abs() <= tiny {
                    *h_next = if clipped { h_free.max(h_prop) } else { h_prop };
                    break;
                }
                h = h_prop;
                f0 = eval(t, &yv);
                stats.f_evals += 1;
                jac = None;
            }
            other => {
                stats.rejected += 1;
                reject_last = true;
                let fac = match other {
                    Some((_, err)) => (0.9 * err.powf(-tab.inv_q)).clamp(0.2, 1.0),
                    None => 0.25,
                };
                h *= fac;
                h_free = h_free.min(h);
            }
        }
        if stats.accepted + stats.rejected > max_steps {
            return Err(OdeError::StepLimit { max_steps, t0, t1, t });
        }
        if !(h.is_finite() && h > tiny) {
            return Err(OdeError::StepSize { t, h: Some(h) });
        }
    }
    *y = yv;
    Ok(stats)
}

/// What the RKC integrator ([`integrate_rkc`]) keeps from one call to the next: the spectral-radius
/// bound and how many steps it has been used, the power iteration's last eigenvector (its warm start)
/// and the step size to try next. State of the caller's simulation, as [`integrate_hinted`]'s hint:
/// keep it with the ODE state (an FMU's serialized state) so that a restored state reproduces a run.
/// `RkcMemory::default()` is a fresh start (the bound computed on the first step, the whole interval
/// tried first).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RkcMemory {
    /// The bound ρ on the spectral radius of ∂f/∂y used to choose the number of stages (1/s; 0: none yet).
    pub rho: f64,
    /// Accepted steps since ρ was estimated.
    pub rho_age: u32,
    /// The first trial step of the next call (0: the whole interval).
    pub h_hint: f64,
    /// The power iteration's last direction (empty: none yet, start from f(t, y)).
    pub v: Vec<f64>,
    /// The last call's end point t1, the state there (before any change the caller makes to it) and the
    /// right-hand side evaluated there (its last accepted step's f(t1, y1)); empty before the first call. A
    /// caller whose next call starts at that point can pass f (or f with the parts that depend on inputs
    /// changed at t1 recomputed) to [`integrate_rkc_from`] instead of evaluating it again.
    pub t_end: f64,
    pub y_end: Vec<f64>,
    pub f_end: Vec<f64>,
}

impl RkcMemory {
    /// The right-hand side kept from the last call (evaluated at `t_end`), if that call ended in the state `y`,
    /// bit for bit. The caller whose f depends on t checks `t_end` (or recomputes the parts that depend on it:
    /// a co-simulation step's t0 is the master's, which may differ from the last t0 + h in its last bit).
    pub fn f_at<const N: usize>(&self, y: &[f64; N]) -> Option<[f64; N]> {
        let same = self.y_end.len() == N && self.f_end.len() == N && self.y_end.iter().zip(y).all(|(a, b)| a.to_bits() == b.to_bits());
        same.then(|| std::array::from_fn(|i| self.f_end[i]))
    }
}

/// The RKC stage count that makes `h ρ` fit the stability interval of the damped second-order RKC
/// (β(s) ≈ 0.653 s², Sommeijer, Shampine & Verwer 1997: s = 1 + ⌊√(1 + 1.54 h ρ)⌋), at least 2.
pub fn rkc_stages(h_rho: f64) -> usize {
    (1.0 + (1.0 + 1.54 * h_rho.max(0.0)).sqrt()).floor().max(2.0) as usize
}

/// Most stages per step (the stages' rounding errors grow as s²); longer steps are cut to fit.
const RKC_MAX_STAGES: usize = 200;
/// Steps a spectral-radius bound is used for before it is estimated again (RKC's 25), unless a step is rejected.
const RKC_RHO_STEPS: u32 = 25;

/// The stability function R_s(z) of the damped second-order RKC with `s` stages (test equation y' = λ y,
/// z = h λ): R_s(z) = a_s + b_s T_s(w0 + w1 z). For checks of the spectrum against the method's region.
pub fn rkc_stability(s: usize, z: (f64, f64)) -> (f64, f64) {
    let (w0, w1) = rkc_w(s);
    // T_s(x), and T_s, T_s', T_s'' at w0 for b_s = T_s''/T_s'²
    let (mut t0, mut t1) = ((1.0, 0.0), (w0 + w1 * z.0, w1 * z.1));
    let x = t1;
    let (mut z0, mut z1, mut d0, mut d1, mut e0, mut e1) = (1.0, w0, 0.0, 1.0, 0.0, 0.0);
    for _ in 2..=s {
        let t2 = (2.0 * (x.0 * t1.0 - x.1 * t1.1) - t0.0, 2.0 * (x.0 * t1.1 + x.1 * t1.0) - t0.1);
        (t0, t1) = (t1, t2);
        let (z2, d2, e2) = (2.0 * w0 * z1 - z0, 2.0 * w0 * d1 - d0 + 2.0 * z1, 2.0 * w0 * e1 - e0 + 4.0 * d1);
        (z0, z1, d0, d1, e0, e1) = (z1, z2, d1, d2, e1, e2);
    }
    let b = e1 / (d1 * d1);
    let a = 1.0 - b * z1;
    (a + b * t1.0, b * t1.1)
}

/// The damped RKC's w0 = 1 + ε/s² (ε = 2/13) and w1 = T_s'(w0)/T_s''(w0).
fn rkc_w(s: usize) -> (f64, f64) {
    let sf = s as f64;
    let w0 = 1.0 + 2.0 / 13.0 / (sf * sf);
    let (t1, t2) = (w0 * w0 - 1.0, (w0 * w0 - 1.0).sqrt());
    let arg = sf * (w0 + t2).ln();
    (w0, arg.sinh() * t1 / (arg.cosh() * sf * t2 - w0 * arg.sinh()))
}

/// The spectral radius of ∂f/∂y at (t, y) by the nonlinear power iteration of the RKC code (Sommeijer et al.
/// 1997, `rkcrho`): differences f(t, y + δ v) − f(t, y) along a direction v renormalised each time, until two
/// estimates agree to 1 % (at most 50), times 1.2 for safety. `v` is the warm start and keeps the last direction.
/// Returns (ρ, right-hand sides used). Non-finite differences (a trial state outside the domain) end the
/// iteration with what was found so far.
fn rkc_spectral_radius<const N: usize, F: ODE<f64, [f64; N]>>(
    ode: &F,
    t: f64,
    y: &[f64; N],
    f0: &[f64; N],
    v: &mut Vec<f64>,
) -> (f64, usize) {
    let norm = |x: &[f64]| x.iter().map(|a| a * a).sum::<f64>().sqrt();
    let uround = f64::EPSILON;
    let sqrtu = uround.sqrt();
    let ynrm = norm(y);
    let mut dir = [0.0; N];
    if v.len() == N && norm(v) > 0.0 {
        dir.copy_from_slice(v);
    } else {
        dir.copy_from_slice(f0);
    }
    let vnrm = norm(&dir);
    let dynrm = if ynrm > 0.0 { ynrm * sqrtu } else { uround };
    let mut yv = *y;
    for i in 0..N {
        yv[i] = if vnrm > 0.0 {
            y[i] + dir[i] * (dynrm / vnrm)
        } else if ynrm > 0.0 {
            y[i] + y[i] * sqrtu
        } else {
            dynrm
        };
    }
    let (mut sigma, mut evals, mut failed) = (0.0f64, 0, false);
    let mut fv = [0.0; N];
    // After 50 iterations without agreement the last estimate is used (the Fortran code stops with an error
    // there); the step's own error test, which rejects an unstable step and then estimates again, is the guard.
    for iter in 1..=50 {
        ode.diff(t, &yv, &mut fv);
        evals += 1;
        let mut diff = [0.0; N];
        for i in 0..N {
            diff[i] = fv[i] - f0[i];
        }
        let dfnrm = norm(&diff);
        if !dfnrm.is_finite() {
            failed = true;
            break;
        }
        let sigma_last = sigma;
        sigma = dfnrm / dynrm;
        if iter >= 2 && (sigma - sigma_last).abs() <= 0.01 * sigma.max(f64::MIN_POSITIVE) {
            break;
        }
        if dfnrm > 0.0 {
            for i in 0..N {
                yv[i] = y[i] + diff[i] * (dynrm / dfnrm);
            }
        } else {
            // f does not change along this direction: flip the sign of one component of the offset (as the
            // Fortran code), which keeps its length dynrm
            let k = iter % N;
            yv[k] = y[k] - (yv[k] - y[k]);
        }
    }
    // the direction is the next estimate's warm start, unless its evaluation failed (then start from f again)
    v.clear();
    if !failed {
        v.extend((0..N).map(|i| yv[i] - y[i]));
    }
    (1.2 * sigma, evals)
}

/// Integrates `ode` from `t0` to `t1 > t0` with the second-order Runge-Kutta-Chebyshev method RKC of Sommeijer,
/// Shampine & Verwer (1997), "RKC: an explicit solver for parabolic PDEs", J. Comput. Appl. Math. 88:315-326
/// (the damped Chebyshev method of van der Houwen & Sommeijer 1980, ε = 2/13), overwriting `y` with the state at
/// `t1`; on error `y` and `mem` are left unchanged.
///
/// Why: an explicit method whose stability interval on the negative real axis grows as ~0.653 s² with its s
/// stages, so a step h with |h λ| up to β(s) costs s right-hand sides, not the |h λ|/3.3 steps of six that
/// Dormand-Prince's stability asks (the monolithic gait model's real stiff modes: single tendon-force equations
/// and the heel contact, down to -51,000 1/s). It needs no Jacobian, only a bound ρ on the spectral radius
/// (estimated by a nonlinear power iteration, [`rkc_spectral_radius`], every 25 steps and after a rejection,
/// and kept in `mem`), and it is stable only near the negative real axis (a thin strip): for problems whose
/// large eigenvalues are real. No Rust crate we use has it (differential-equations 0.7 has none), so it is
/// written here after the paper and the authors' Fortran code's algorithm (stages, the error estimate
/// 0.8 (y_n − y_n+1) + 0.4 h (f_n + f_n+1), the stage count, the power iteration); the step-size control is
/// the elementary one (safety 0.8, factors 0.1..10, no growth after a rejection), not the code's predictive one.
/// Errors are measured as the other methods here (`atol + rtol max(|y_n|, |y_n+1|)`, RMS norm).
/// Right-hand sides per step: s (s − 1 stages and f at the new point, which is the next step's first),
/// counted in `OdeStats::f_evals` with the power iterations'; `OdeStats::jacobians` counts the estimates of ρ.
/// A non-finite stage (a failing [`Fallible`] evaluation) rejects the step and retries a quarter as long.
pub fn integrate_rkc<const N: usize, F: ODE<f64, [f64; N]>>(
    ode: &F,
    t0: f64,
    t1: f64,
    y: &mut [f64; N],
    opts: &OdeOptions,
    mem: &mut RkcMemory,
) -> Result<OdeStats, OdeError> {
    integrate_rkc_from(ode, t0, t1, y, None, opts, mem)
}

/// As [`integrate_rkc`], with `f0` = f(t0, y) given by the caller (`None`: evaluated here). Why: each call's
/// first step needs f at its start, which the previous call evaluated at its end (kept in `mem.f_end`,
/// [`RkcMemory::f_at`]); a co-simulation step whose inputs changed at t0 need only recompute the parts of f
/// they enter (the gait model: the activation rates), one right-hand side fewer per call. The caller
/// guarantees `f0` is f(t0, y) bit for bit; then the result is bit for bit that of [`integrate_rkc`].
pub fn integrate_rkc_from<const N: usize, F: ODE<f64, [f64; N]>>(
    ode: &F,
    t0: f64,
    t1: f64,
    y: &mut [f64; N],
    f0: Option<[f64; N]>,
    opts: &OdeOptions,
    mem: &mut RkcMemory,
) -> Result<OdeStats, OdeError> {
    if !(t0.is_finite() && t1.is_finite() && t1 > t0) {
        return Err(OdeError::BadInterval { t0, t1 });
    }
    if !(opts.rtol.is_finite() && opts.rtol > 0.0 && opts.atol.is_finite() && opts.atol > 0.0) {
        return Err(OdeError::BadTolerances { rtol: opts.rtol, atol: opts.atol });
    }
    let (rtol, atol, max_steps) = (opts.rtol, opts.atol, opts.max_steps);
    let mut m = mem.clone();
    let mut stats = OdeStats::default();
    let eval = |t: f64, y: &[f64; N]| {
        let mut dy = [0.0; N];
        ode.diff(t, y, &mut dy);
        dy
    };
    let tiny = 10.0 * f64::EPSILON * t0.abs().max(t1.abs()).max(1.0);
    let h_max = t1 - t0;
    let mut h = if m.h_hint.is_finite() && m.h_hint > 0.0 { m.h_hint.min(h_max) } else { h_max };
    let (mut t, mut yv) = (t0, *y);
    let mut f0 = match f0 {
        Some(f) => f,
        None => {
            stats.f_evals += 1;
            eval(t, &yv)
        }
    };
    if !f0.iter().all(|v| v.is_finite()) {
        return Err(OdeError::StepSize { t, h: None });
    }
    let mut h_free = h;
    let mut reject_last = false;
    let mut fresh_rho = false;
    loop {
        if m.rho <= 0.0 || m.rho_age >= RKC_RHO_STEPS || (reject_last && !fresh_rho) {
            let (rho, n) = rkc_spectral_radius(ode, t, &yv, &f0, &mut m.v);
            stats.f_evals += n;
            stats.jacobians += 1;
            // a failed estimate (non-finite) keeps the old bound
            if rho.is_finite() && rho > 0.0 {
                m.rho = rho;
            }
            m.rho_age = 0;
            fresh_rho = true;
        }
        // the stages needed, and a step cut to what RKC_MAX_STAGES allows
        if rkc_stages(h * m.rho) > RKC_MAX_STAGES {
            let s = RKC_MAX_STAGES as f64;
            h = 0.99 * ((s - 1.0) * (s - 1.0) - 1.0) / (1.54 * m.rho);
        }
        let mut clipped = false;
        if t + STRETCH * h >= t1 {
            let h_new = t1 - t;
            if h_new.abs() <= tiny {
                break;
            }
            h_free = h_free.min(h);
            h = h_new;
            clipped = true;
        } else {
            h_free = h;
        }
        let s = rkc_stages(h * m.rho).min(RKC_MAX_STAGES);
        let y_new = rkc_step(&eval, t, &yv, &f0, h, s);
        stats.f_evals += s - 1;
        let trial = if y_new.iter().all(|v| v.is_finite()) {
            let f1 = eval(t + h, &y_new);
            stats.f_evals += 1;
            let mut sum = 0.0;
            for r in 0..N {
                let est = 0.8 * (yv[r] - y_new[r]) + 0.4 * h * (f0[r] + f1[r]);
                let sc = atol + rtol * yv[r].abs().max(y_new[r].abs());
                sum += (est / sc) * (est / sc);
            }
            let err = (sum / N as f64).sqrt();
            (err.is_finite() && f1.iter().all(|v| v.is_finite())).then_some((y_new, f1, err))
        } else {
            None
        };
        match trial {
            Some((y_new, f1, err)) if err <= 1.0 => {
                stats.accepted += 1;
                m.rho_age += 1;
                fresh_rho = false;
                let mut fac = (0.8 * err.max(1e-10).powf(-1.0 / 3.0)).clamp(0.1, 10.0);
                if reject_last {
                    fac = fac.min(1.0);
                }
                reject_last = false;
                t = if clipped { t1 } else { t + h };
                yv = y_new;
                f0 = f1;
                let h_prop = h * fac;
                if (t1 - t).abs() <= tiny {
                    m.h_hint = if clipped { h_free.max(h_prop) } else { h_prop };
                    break;
                }
                h = h_prop;
            }
            other => {
                stats.rejected += 1;
                reject_last = true;
                let fac = match other {
                    Some((_, _, err)) => (0.8 * err.powf(-1.0 / 3.0)).clamp(0.1, 1.0),
                    None => 0.25,
                };
                h *= fac;
                h_free = h_free.min(h);
            }
        }
        if stats.accepted + stats.rejected > max_steps {
            return Err(OdeError::StepLimit { max_steps, t0, t1, t });
        }
        if !(h.is_finite() && h > tiny) {
            return Err(OdeError::StepSize { t, h: Some(h) });
        }
    }
    *y = yv;
    m.t_end = t1;
    m.y_end.clear();
    m.y_end.extend_from_slice(&yv);
    m.f_end.clear();
    m.f_end.extend_from_slice(&f0);
    *mem = m;
    Ok(stats)
}

/// One RKC step of `s` ≥ 2 stages from (t, y) with f0 = f(t, y) (the three-term recursion of Sommeijer et al.
/// 1997, eq. (2.1)-(2.4), as their code evaluates it): s − 1 right-hand sides.
fn rkc_step<const N: usize>(eval: &impl Fn(f64, &[f64; N]) -> [f64; N], t: f64, y: &[f64; N], f0: &[f64; N], h: f64, s: usize) -> [f64; N] {
    let (w0, w1) = rkc_w(s);
    let mut bjm1 = 1.0 / (4.0 * w0 * w0);
    let mut bjm2 = bjm1;
    let mut yjm2 = *y;
    let mus = w1 * bjm1;
    let mut yjm1 = *y;
    for i in 0..N {
        yjm1[i] += h * mus * f0[i];
    }
    let (mut thjm2, mut thjm1) = (0.0, mus);
    let (mut zjm1, mut zjm2, mut dzjm1, mut dzjm2, mut d2zjm1, mut d2zjm2) = (w0, 1.0, 1.0, 0.0, 0.0, 0.0);
    for _ in 2..=s {
        let zj = 2.0 * w0 * zjm1 - zjm2;
        let dzj = 2.0 * w0 * dzjm1 - dzjm2 + 2.0 * zjm1;
        let d2zj = 2.0 * w0 * d2zjm1 - d2zjm2 + 4.0 * dzjm1;
        let bj = d2zj / (dzj * dzj);
        let ajm1 = 1.0 - zjm1 * bjm1;
        let mu = 2.0 * w0 * bj / bjm1;
        let nu = -bj / bjm2;
        let mus = mu * w1 / w0;
        let fj = eval(t + h * thjm1, &yjm1);
        let mut yj = [0.0; N];
        for i in 0..N {
            yj[i] = mu * yjm1[i] + nu * yjm2[i] + (1.0 - mu - nu) * y[i] + h * mus * (fj[i] - ajm1 * f0[i]);
        }
        let thj = mu * thjm1 + nu * thjm2 + mus * (1.0 - ajm1);
        (yjm2, yjm1) = (yjm1, yj);
        (thjm2, thjm1) = (thjm1, thj);
        (bjm2, bjm1) = (bjm1, bj);
        (zjm2, zjm1, dzjm2, dzjm1, d2zjm2, d2zjm1) = (zjm1, zj, dzjm1, dzj, d2zjm1, d2zj);
    }
    yjm1
}

#[cfg(test)]
mod rkc_tests {
    use super::*;

    /// y' = -k (y - cos t) - sin t: y = cos t + (y0 - 1) e^(-k t).
    struct Forced(f64);
    impl ODE<f64, [f64; 1]> for Forced {
        fn diff(&self, t: f64, y: &[f64; 1], dy: &mut [f64; 1]) {
            dy[0] = -self.0 * (y[0] - t.cos()) - t.sin();
        }
    }

    /// The step of the code is the method of the paper: on y' = λ y one step is R_s(h λ) (the closed form
    /// a_s + b_s T_s(w0 + w1 h λ)); |R_s| ≤ 1 over [-β(s), 0] with β(s) from the stage rule, R_s(z) agrees
    /// with e^z to second order (|R_s(z) - e^z| falls 8x when z halves) and R_s(0) = 1.
    #[test]
    fn the_rkc_step_is_stable_on_the_real_axis_and_second_order() {
        for s in [2usize, 3, 5, 8, 13, 40, 200] {
            // the longest h ρ the stage rule gives s stages for: s = 1 + floor(sqrt(1 + 1.54 x)), x < (s² - 1)/1.54
            let x_max = ((s as f64).powi(2) - 1.0) / 1.54;
            assert_eq!(rkc_stages(x_max * (1.0 - 1e-9)), s);
            let mut worst: f64 = 0.0;
            for i in 1..=2000 {
                let z = -x_max * i as f64 / 2000.0;
                let (re, im) = rkc_stability(s, (z, 0.0));
                let mut y = [1.0];
                let step = rkc_step(&|_t: f64, y: &[f64; 1]| [z * y[0]], 0.0, &y, &[z], 1.0, s);
                assert!((step[0] - re).abs() < 1e-9 * (1.0 + re.abs()) && im == 0.0, "s = {s}, z = {z}: {} vs {re}", step[0]);
                y[0] = step[0];
                worst = worst.max(y[0].abs());
            }
            assert!(worst <= 1.0, "s = {s}: |R| = {worst}");
            // second order: R(z) - e^z = O(z^3)
            let d = |z: f64| (rkc_stability(s, (z, 0.0)).0 - z.exp()).abs();
            assert_eq!(rkc_stability(s, (0.0, 0.0)).0, 1.0);
            let (e1, e2) = (d(-0.02), d(-0.01));
            assert!(e1 / e2 > 7.0 && e1 / e2 < 9.0, "s = {s}: {e1:e} / {e2:e}");
        }
    }

    /// At fixed steps far beyond an explicit method's limit (|h λ| = 12.5-100; Dopri5's interval ends at 3.3)
    /// the forced stiff problem stays on its smooth solution: the error is that of the slow component, damped
    /// by the stiff one (measured 1.4e-8 at |h λ| = 100, 2-4e-9 below; not a clean order, the stiff error
    /// constant of Chebyshev methods on this Prothero-Robinson problem; the order is checked on a non-stiff
    /// problem below).
    #[test]
    fn rkc_at_large_h_lambda_stays_on_the_smooth_solution() {
        let k = 1e4;
        let ode = Forced(k);
        let eval = |t: f64, y: &[f64; 1]| {
            let mut d = [0.0];
            ode.diff(t, y, &mut d);
            d
        };
        let mut errs = vec![];
        for n in [100usize, 200, 400, 800] {
            let h = 1.0 / n as f64;
            let s = rkc_stages(1.2 * k * h);
            let mut y = [1.0];
            for i in 0..n {
                let t = i as f64 * h;
                y = rkc_step(&eval, t, &y, &eval(t, &y), h, s);
            }
            errs.push((y[0] - 1f64.cos()).abs());
        }
        eprintln!("fixed-step errors at |h lambda| = 100, 50, 25, 12.5: {errs:?}");
        assert!(errs.iter().all(|e| *e < 1e-7), "{errs:?}");
    }

    /// A non-stiff nonlinear problem (a pendulum with a van der Pol term) at fixed steps against Dop853 at
    /// rtol 1e-12: second order (the error falls ~4x per halving of the step).
    #[test]
    fn rkc_is_second_order_on_a_non_stiff_problem() {
        struct Osc;
        impl ODE<f64, [f64; 2]> for Osc {
            fn diff(&self, t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
                dy[0] = y[1];
                dy[1] = -4.0 * y[0].sin() + 0.5 * (1.0 - y[0] * y[0]) * y[1] + 0.3 * t.cos();
            }
        }
        let mut r = [0.8, 0.0];
        integrate(&Osc, 0.0, 2.0, &mut r, &OdeOptions { method: OdeMethod::Dop853, rtol: 1e-12, atol: 1e-12, max_steps: 1_000_000 })
            .unwrap();
        let eval = |t: f64, y: &[f64; 2]| {
            let mut d = [0.0; 2];
            Osc.diff(t, y, &mut d);
            d
        };
        let mut errs = vec![];
        for n in [50usize, 100, 200, 400] {
            let h = 2.0 / n as f64;
            let mut y = [0.8, 0.0];
            for i in 0..n {
                let t = i as f64 * h;
                y = rkc_step(&eval, t, &y, &eval(t, &y), h, 3);
            }
            errs.push((y[0] - r[0]).abs().max((y[1] - r[1]).abs()));
        }
        eprintln!("fixed-step errors, 3 stages: {errs:?}");
        for w in errs.windows(2) {
            assert!(w[0] / w[1] > 3.5 && w[0] / w[1] < 4.5, "{errs:?}");
        }
    }

    /// The adaptive integrator in 0.1 communication steps, its memory carried: within 0.5 rtol^(2/3) (a second
    /// order method's tolerance proportionality) of the closed form at k = 1 to 1e5, converging as rtol falls; the spectral radius bound
    /// found is 1.2 k within 1 %; and the run is reproducible bit for bit from a copy of the memory.
    #[test]
    fn integrate_rkc_meets_its_tolerance_and_finds_the_spectral_radius() {
        for k in [1.0, 1e2, 1e5] {
            let mut last = f64::INFINITY;
            for rtol in [1e-3, 1e-5, 1e-7] {
                let opts = OdeOptions { rtol, atol: rtol, ..Default::default() };
                let (mut y, mut mem, mut st) = ([2.0], RkcMemory::default(), OdeStats::default());
                let mut copy = None;
                for i in 0..20 {
                    if i == 10 {
                        copy = Some((y, mem.clone()));
                    }
                    let s = integrate_rkc(&Forced(k), i as f64 * 0.1, (i + 1) as f64 * 0.1, &mut y, &opts, &mut mem).unwrap();
                    (st.accepted, st.rejected, st.f_evals) = (st.accepted + s.accepted, st.rejected + s.rejected, st.f_evals + s.f_evals);
                }
                let err = (y[0] - (2f64.cos() + (-k * 2.0).exp())).abs();
                // A second-order method whose local error per step is held to the tolerance has a global error
                // proportional to rtol^(2/3); measured 0.046-0.17 rtol^(2/3) at k = 1 (the binding case), so 0.5
                // leaves a margin of 3 and still fails an error estimate 10x too lax (its steps 10^(1/3) longer:
                // 4.6x the error).
                assert!(err < 0.5 * rtol.powf(2.0 / 3.0) && err <= last, "k = {k} rtol = {rtol}: error {err:e}, {st:?}");
                assert!((mem.rho / (1.2 * k) - 1.0).abs() < 0.01, "k = {k}: rho {}", mem.rho);
                last = err;
                // from the copy at t = 1 the same end, bit for bit
                let (mut y2, mut mem2) = copy.unwrap();
                for i in 10..20 {
                    integrate_rkc(&Forced(k), i as f64 * 0.1, (i + 1) as f64 * 0.1, &mut y2, &opts, &mut mem2).unwrap();
                }
                assert_eq!((y2, &mem2), (y, &mem));
            }
        }
    }

    /// A failing evaluation rejects the step (retried shorter); the state and memory are untouched on failure.
    #[test]
    fn integrate_rkc_retries_past_a_failing_stage_and_leaves_the_state_on_failure() {
        let bounded = Fallible::new(|_t: f64, y: &[f64; 1]| if y[0] < 0.6 { Ok([1.0 - y[0]]) } else { Err(y[0]) });
        let (mut y, mut mem) = ([0.0], RkcMemory::default());
        let st =
            integrate_rkc(&bounded, 0.0, 0.9, &mut y, &OdeOptions { rtol: 1e-8, atol: 1e-10, ..Default::default() }, &mut mem).unwrap();
        assert!((y[0] - (1.0 - (-0.9f64).exp())).abs() < 1e-6, "{y:?} {st:?}");
        let (mut y, mem0) = ([0.0], RkcMemory::default());
        let mut mem = mem0.clone();
        assert!(integrate_rkc(&bounded, 0.0, 1.0, &mut y, &OdeOptions::default(), &mut mem).is_err());
        assert_eq!((y, mem), ([0.0], mem0));
        let e = integrate_rkc(&Forced(1.0), 1.0, 1.0, &mut [1.0], &OdeOptions::default(), &mut RkcMemory::default()).unwrap_err();
        assert_eq!(e, OdeError::BadInterval { t0: 1.0, t1: 1.0 });
    }
}

// A fresh explicit solver for every call. A per-thread cache of solvers (it saved ~1.4k
// instructions, ~15% of a massless muscle step) was removed: (1) the crate's `init` does not
// reset everything, so one instance's failed integration changed the next instance's first
// step ("step size became too small" after a 1e300 s step); (2) a thread-local with a
// destructor makes glibc keep the FMU's library loaded until the thread exits, so `dlclose`
// never unloaded it. A solver owned by the caller's model would give the speed back without
// either (issue 11).
fn fresh<S, R>(make: fn() -> S, f: impl FnOnce(&mut S) -> R) -> R {
    f(&mut make())
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Decay(f64);
    impl ODE<f64, [f64; 2]> for Decay {
        fn diff(&self, _t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
            dy[0] = -self.0 * y[0];
            dy[1] = -y[1] + (y[0] - 1.0);
        }
    }

    #[test]
    fn every_method_solves_a_stiff_linear_system() {
        for method in [OdeMethod::Dopri5, OdeMethod::Dop853, OdeMethod::Radau5, OdeMethod::Ros3, OdeMethod::Rodas3] {
            let k = 50.0;
            let mut y = [1.0, 0.0];
            let opts = OdeOptions { method, rtol: 1e-8, atol: 1e-10, ..Default::default() };
            integrate(&Decay(k), 0.0, 0.7, &mut y, &opts).unwrap();
            assert!((y[0] - (-k * 0.7f64).exp()).abs() < 1e-6, "{method:?}: {y:?}");
        }
    }

    /// y' = -k (y - cos t) - sin t: y = cos t + (y0 - 1) e^(-k t), non-autonomous (∂f/∂t acts).
    struct Forced(f64);
    impl ODE<f64, [f64; 1]> for Forced {
        fn diff(&self, t: f64, y: &[f64; 1], dy: &mut [f64; 1]) {
            dy[0] = -self.0 * (y[0] - t.cos()) - t.sin();
        }
    }

    #[test]
    fn the_rosenbrock_methods_meet_their_tolerance_on_a_forced_problem() {
        for method in [OdeMethod::Ros3, OdeMethod::Rodas3] {
            for k in [1.0, 1e2, 1e5] {
                let mut last = f64::INFINITY;
                for rtol in [1e-4, 1e-6, 1e-8] {
                    let (mut y, t1) = ([2.0], 2.0f64);
                    let opts = OdeOptions { method, rtol, atol: rtol, ..Default::default() };
                    // in 0.1 steps, as communication steps
                    let mut st = OdeStats::default();
                    for i in 0..20 {
                        let s = integrate(&Forced(k), i as f64 * 0.1, (i + 1) as f64 * 0.1, &mut y, &opts).unwrap();
                        (st.accepted, st.rejected) = (st.accepted + s.accepted, st.rejected + s.rejected);
                    }
                    let exact = t1.cos() + (-k * t1).exp();
                    let err = (y[0] - exact).abs();
                    // global error within a few hundred tolerances, and not growing as the tolerance falls
                    assert!(err < 300.0 * rtol && err <= last, "{method:?} k = {k} rtol = {rtol}: error {err:e}, {st:?}");
                    last = err;
                }
            }
        }
    }

    /// y' = 1 + k max(y - 1, 0), y(0) = 0: y = t up to t = 1, then 1 + (e^(k (t - 1)) - 1)/k; the slope of f jumps at
    /// y = 1 (the Jacobian 0 below, k above). A Rosenbrock integration across it (its Jacobian taken before the kink)
    /// is accepted with an error that does not fall with rtol; stopped at the kink (`integrate_across_kinks`, the
    /// switching function y - 1) the error follows rtol. An integration that crosses nothing is the plain one, bit for bit.
    #[test]
    fn rosenbrock_steps_stop_at_a_kink_of_the_right_hand_side() {
        let k = 5.0;
        let ode = |_t: f64, y: &[f64; 1], dy: &mut [f64; 1]| dy[0] = 1.0 + k * (y[0] - 1.0).max(0.0);
        struct Kinked<F>(F);
        impl<F: Fn(f64, &[f64; 1], &mut [f64; 1])> ODE<f64, [f64; 1]> for Kinked<F> {
            fn diff(&self, t: f64, y: &[f64; 1], dy: &mut [f64; 1]) {
                (self.0)(t, y, dy)
            }
        }
        let ode = Kinked(ode);
        let jac = |_t: f64, y: &[f64; 1], _f: &[f64; 1]| ([[if y[0] > 1.0 { k } else { 0.0 }]], [0.0]);
        let switches = |_t: f64, y: &[f64; 1]| [y[0] - 1.0];
        let (t0, t1) = (0.37, 1.5);
        let exact = 1.0 + ((k * (t1 - 1.0)).exp() - 1.0) / k;
        for method in [OdeMethod::Ros3, OdeMethod::Rodas3] {
            let mut last = f64::INFINITY;
            for rtol in [1e-5, 1e-7, 1e-9] {
                let opts = OdeOptions { method, rtol, atol: rtol, ..Default::default() };
                let (mut plain, mut stopped) = ([t0], [t0]);
                integrate_with_jacobian(&ode, &jac, t0, t1, &mut plain, &opts).unwrap();
                let first = (plain, switches(t0, &stopped), switches(t1, &plain));
                let st = integrate_across_kinks(&ode, &jac, t0, t1, &mut stopped, first, &opts, &switches, 4).unwrap();
                let (e_plain, e_stop) = ((plain[0] - exact).abs(), (stopped[0] - exact).abs());
                eprintln!("{method:?} rtol {rtol:e}: across the kink {e_plain:e}, stopped at it {e_stop:e} ({st:?})");
                assert!(e_stop < 20.0 * rtol * exact && e_stop < last, "{method:?} rtol {rtol}: {e_stop:e}");
                // (Ros3's own estimate does not see this kink at all; Rodas3's does)
                assert!(method != OdeMethod::Ros3 || e_plain > 100.0 * e_stop, "{e_plain:e}");
                last = e_stop;
            }
        }
        // no switching function changes sign (y stays below 1): the integration given, as it is
        let opts = OdeOptions { method: OdeMethod::Ros3, rtol: 1e-7, atol: 1e-7, ..Default::default() };
        let (mut plain, mut stopped) = ([0.0], [0.0]);
        integrate_with_jacobian(&ode, &jac, 0.0, 0.9, &mut plain, &opts).unwrap();
        let first = (plain, switches(0.0, &stopped), switches(0.9, &plain));
        integrate_across_kinks(&ode, &jac, 0.0, 0.9, &mut stopped, first, &opts, &switches, 4).unwrap();
        assert_eq!(plain[0].to_bits(), stopped[0].to_bits());
    }

    #[test]
    fn a_hinted_run_is_reproducible_and_needs_fewer_steps() {
        let opts = OdeOptions { rtol: 1e-8, atol: 1e-10, ..Default::default() };
        let run = || {
            let (mut y, mut hint, mut steps) = ([1.0, 0.0], 0.0, 0);
            for i in 0..100 {
                let s = integrate_hinted(&Decay(50.0), i as f64 * 0.05, (i + 1) as f64 * 0.05, &mut y, &opts, &mut hint).unwrap();
                steps += s.accepted + s.rejected;
            }
            (y, hint, steps)
        };
        let (a, b) = (run(), run());
        assert_eq!(a, b);
        let (mut y, mut steps) = ([1.0, 0.0], 0);
        for i in 0..100 {
            let s = integrate(&Decay(50.0), i as f64 * 0.05, (i + 1) as f64 * 0.05, &mut y, &opts).unwrap();
            steps += s.accepted + s.rejected;
        }
        assert!(a.2 < steps, "hinted {} steps, unhinted {steps}", a.2);
        assert!((a.0[1] - y[1]).abs() < 1e-6, "{:?} vs {y:?}", a.0);
    }

    #[test]
    fn the_step_limit_is_told_apart_from_other_failures() {
        for method in [OdeMethod::Dopri5, OdeMethod::Dop853, OdeMethod::Radau5, OdeMethod::Ros3, OdeMethod::Rodas3] {
            let mut y = [1.0, 0.0];
            let opts = OdeOptions { method, rtol: 1e-10, atol: 1e-12, max_steps: 3 };
            let e = integrate(&Decay(50.0), 0.0, 10.0, &mut y, &opts).unwrap_err();
            assert!(e.is_step_limit(), "{method:?}: {e}");
        }
        let e = integrate(&Decay(1.0), 1.0, 1.0, &mut [1.0, 0.0], &OdeOptions::default()).unwrap_err();
        assert!(!e.is_step_limit(), "{e}");
        assert_eq!(e, OdeError::BadInterval { t0: 1.0, t1: 1.0 });
    }

    /// A failing evaluation: a rejected trial step if a shorter one succeeds, the kept first error if none does.
    #[test]
    fn a_fallible_rhs_keeps_its_first_error() {
        // y' = 1 - y defined for y < 0.6 only; y(0.9) = 0.593: the whole-interval trial step's stages reach past
        // 0.6 (y + 0.9 sum(a k), k ~ 1), so it is rejected and retried shorter, and the error is kept.
        let bounded = Fallible::new(|_t: f64, y: &[f64; 1]| if y[0] < 0.6 { Ok([1.0 - y[0]]) } else { Err(y[0]) });
        let mut y = [0.0];
        let st = integrate(&bounded, 0.0, 0.9, &mut y, &OdeOptions { rtol: 1e-10, atol: 1e-12, ..Default::default() }).unwrap();
        assert!((y[0] - (1.0 - (-0.9f64).exp())).abs() < 1e-8, "{y:?}");
        assert!(st.rejected > 0 && bounded.take_error().is_some(), "{st:?}");
        // the solution reaches 0.6 at t = ln 2.5 = 0.92: past that no step can succeed
        let mut y = [0.0];
        assert!(integrate(&bounded, 0.0, 1.0, &mut y, &OdeOptions::default()).is_err());
        assert!(bounded.into_error().is_some_and(|y| y >= 0.6));
        // an Ok everywhere leaves no error
        let decay = Fallible::new(|_t: f64, y: &[f64; 1]| Ok::<_, ()>([-y[0]]));
        integrate(&decay, 0.0, 1.0, &mut [1.0], &OdeOptions::default()).unwrap();
        assert_eq!(decay.take_error(), None);
    }

    #[test]
    fn bad_interval_is_an_error() {
        let mut y = [1.0, 0.0];
        assert!(integrate(&Decay(1.0), 1.0, 1.0, &mut y, &OdeOptions::default()).is_err());
        assert!(integrate(&Decay(1.0), 0.0, f64::NAN, &mut y, &OdeOptions::default()).is_err());
        assert_eq!(y, [1.0, 0.0]);
    }
}
