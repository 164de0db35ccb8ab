//! One communication step: the integration method chosen per step, the integrators' right-hand sides.

use super::*;

impl Muscle {
    /// Integration method for a step of length `h` from normalised state `y`.
    ///
    /// `params.method = Some(m)` forces `m`. Otherwise (automatic):
    /// - with mass: Radau5 always. The fibre has a fast eigenvalue
    ///   ~ -(B_m + F0 a f_l f_v'/v0) cos^2(alpha)/M_m, ~ -1e5..-1e6 1/s for the default muscle,
    ///   next to the slow tendon one: stiff; Radau5 is L-stable, order 5, and for 3 states
    ///   its dense linear algebra costs little.
    /// - massless: the eigenvalue of dF_t/dt, ~ -K_t v0/(l_ts cos^2 a f_l f_v'), is modest at
    ///   high activation but reaches ~ -1e5 1/s at a = a_min on the eccentric plateau of
    ///   the SIMM curve. It is estimated from that formula at the step's start, together
    ///   with the activation rate; if |lambda| h <= 1 (well inside the stability interval
    ///   of Dormand-Prince 5(4), about [-3.3, 0], so one or two steps suffice) the explicit
    ///   Dopri5 is used (cheapest: no Jacobian, no LU), otherwise the Rosenbrock method Ros3 at every rtol (until issue
    ///   11's kink stops, Radau5 below rtol 1e-7); Ros3's steps stopped at the curves' kinks by
    ///   `crate::ode::integrate_across_kinks`, Dopri5's cut at them inside `crate::ode::dopri5` ([`MasslessOde`]'s
    ///   `Kinks`). Ros3 gets the analytic Jacobian and ∂f/∂t ([`Muscle::massless_jacobian`]), no finite differences
    ///   (issue 11, Millard benchmark at a = a_min, 1 ms steps, rtol 1e-6: 8.0 right-hand sides and 2.7 Jacobians per
    ///   step against Radau5's 14.4 right-hand sides with its finite-difference Jacobians, which were more than half of
    ///   Ros3's evaluations before, when it took as much wall time as Radau5 or 3-10 % more; now 13.9 M against 26.3 M
    ///   instructions per simulated second, 2.55 against 3.4 ms, integrator error 2.0e-6 against 6.8e-6 N; 1.5e-6 N since
    ///   the kink stops). At 1e-8 the two take the same time (3.3 / 3.2 ms), at 1e-7 Ros3 still less (3.0 / 3.4 ms). a =
    ///   a_min still costs ~1.4x the high activations (10.3 M, 1.75 ms on the crate's Dopri5 then; 8.2 M on `ode::dopri5`
    ///   since, so 1.6x): Ros3 takes ~4.5 trial steps per 1 ms (the
    ///   tolerance on the small F_t there is ~40x tighter in newtons than at a = 1, and the first trial,
    ///   the whole interval, is rejected), and neither the 4th-order ROS4 (same trial count, 3.3 ms) nor
    ///   splitting the rest of the interval evenly after a rejection (more accepted steps, 2.7 ms) helped.
    ///   The step-size hint ([`Self::advance`]'s `h_stiff`, as the FMU steps) takes it to 3.8 trials,
    ///   7.4 right-hand sides and 13.2 M instructions (1.3x the high activations): what is left is accuracy, ~2.7
    ///   accepted steps of order 3 per 1 ms at the absolute tolerance on the small force.
    ///
    /// For the massless model it also returns the right-hand side at the step's start that
    /// the estimate needed, so that the integrator's first evaluation reuses it.
    fn choose_method(&self, u: f64, l_mt: f64, v_mt: f64, y: [f64; 3], h: f64) -> (OdeMethod, Option<MasslessEval>) {
        let p = &self.params;
        match p.contraction {
            Contraction::WithMass => (p.method.unwrap_or(OdeMethod::Radau5), None),
            Contraction::Massless => {
                let e = self.massless_eval(u, l_mt, v_mt, y[0], y[1]);
                if let Some(m) = p.method {
                    return (m, Some(e));
                }
                let lam_f = self.massless_stiffness(&e, y[0], y[1]);
                let lam_a = (p.beta + (1.0 - p.beta) * u) / p.tau_act;
                if lam_f.is_finite() && lam_f.max(lam_a) * h <= 1.0 {
                    (OdeMethod::Dopri5, Some(e))
                } else {
                    // Ros3 at every rtol, not Radau5 below 1e-7 as before: with its steps stopped at the
                    // curves' kinks its error follows rtol down to the atol floor (a = a_min, Millard benchmark, 1 ms,
                    // hint carried: 2.1e-8 / 2.0e-8 / 2.0e-8 N at rtol 1e-7 / 1e-8 / 1e-9, atol 1e-8 F0 on F~_t ~ 3e-3),
                    // where the crate's Radau5 stopped at 6.8e-6 N at rtol 1e-8 and 1e-9.
                    (OdeMethod::Ros3, Some(e))
                }
            }
        }
    }

    /// |d(dF~_t/dt)/dF~_t| of the massless model, from the dominant term
    /// K~_t v0/(l_ts cos^2(alpha) a f_l f_v'(v~)) (geometry terms neglected), from the
    /// right-hand side `e` at (a, ft).
    fn massless_stiffness(&self, e: &MasslessEval, a: f64, ft: f64) -> f64 {
        let p = &self.params;
        let (_, dfv) = self.fv.eval_with_derivative(e.v_m / self.v0);
        let act = self.a_eff(a) * self.fl_eff(e.l_m / p.l0);
        self.tendon.stiffness_at_force(ft.max(0.0)) * self.v0 / (p.l_ts * e.cos_a * e.cos_a * act * dfv)
    }

    /// Integrates one communication step from `t` to `t + h` under `step`'s inputs ([`StepInputs`]: held, the
    /// excitation constant and the path extrapolated linearly with v_mt; with rates, u linear and the path quadratic;
    /// with second rates as well, u quadratic and the path cubic), and returns the method used and the integrator's
    /// statistics. Zero rates are the held step exactly (the expressions of before rates existed).
    ///
    /// `h_stiff`: a step-size hint [s] carried from one communication step to the next, for the stiff steps only
    /// ([`crate::ode::integrate_hinted`]): on a stiff step it is the first trial step and is overwritten with the
    /// controller's proposal for what follows; a non-stiff step sets it to 0 (the next stiff step then tries its
    /// whole interval first, as a step without a hint, `None`, always does). Why: at a = a_min Ros3 needs ~4.5
    /// trials per 1 ms step and the first, the whole interval, is rejected on most of them. The hint is part of the
    /// simulation's state (an FMU keeps it in its serialized state). Non-stiff steps are bit for bit those
    /// without it.
    ///
    /// On error the state and the hint are left unchanged.
    pub fn advance(
        &self,
        state: &mut MuscleState,
        h_stiff: Option<&mut f64>,
        t: f64,
        h: f64,
        step: &StepInputs,
    ) -> Result<(OdeMethod, OdeStats), MuscleError> {
        let (inputs, rates, second) = (&step.start, &step.rates, &step.second);
        rates.check_step(t, h)?;
        second.check()?;
        let u = self.check_inputs(inputs)?;
        let start = MuscleInputs { u, ..*inputs };
        let end = second.at(&start, rates, h);
        if !(end.l_mt.is_finite() && end.v_mt.is_finite()) {
            return Err(MuscleError::InvalidInput {
                name: "l_mt",
                value: end.l_mt,
                why: format!("the path extrapolated over the step of {h} s is not finite (speed {} m/s)", end.v_mt),
            });
        }
        let l_end = end.l_mt;
        self.check_path(l_end)?;
        let y = self.check_state(&self.conform(state, inputs.l_mt)?)?;
        let p = &self.params;
        let (method, first) = self.choose_method(u, inputs.l_mt, inputs.v_mt, y, h);
        let opts = OdeOptions { method, rtol: p.rtol, atol: p.atol, max_steps: p.max_steps };
        // On a solver failure, retry once with Radau5 at 100x tighter tolerances: the one
        // failure seen (Radau5 step-size collapse where v_m crosses 0 on the Hill curve,
        // whose curvature jumps there, in an undamped light fibre) is cured by that, and an
        // explicit method that met unexpected stiffness is replaced by the implicit one.
        let retry = OdeOptions { method: OdeMethod::Radau5, rtol: opts.rtol * 1e-2, atol: opts.atol * 1e-2, ..opts };
        let fail = |why: OdeError| MuscleError::Integration { why };
        let (y_end, used, stats, last, hint) = match p.contraction {
            Contraction::Massless => {
                let y0 = [y[0], y[1]];
                let ode = MasslessOde {
                    m: self,
                    inputs: start,
                    rates: *rates,
                    second: *second,
                    t0: t,
                    start: first.map(|e| (y0, e)),
                    last: Cell::new(None),
                    last_t: Cell::new(f64::NAN),
                };
                let jac = |t: f64, y: &[f64; 2], _: &[f64; 2]| ode.jacobian(t, y);
                let mut z = y0;
                let stiff = method != OdeMethod::Dopri5;
                // The hint's new value, committed only when the whole step succeeds.
                let mut hint = h_stiff.as_deref().copied().filter(|_| stiff).unwrap_or(0.0);
                let first = match (&h_stiff, stiff) {
                    // the explicit steps on the Dormand-Prince written out for small states (`ode::dopri5`: no solver
                    // built per communication step; its steps cut at the curves' kinks, `MasslessOde::kinks`), FSAL
                    // from the evaluation at the start that chose the method
                    (_, false) => {
                        let f0 = match &ode.start {
                            Some((_, e)) => [e.da, e.dft],
                            None => {
                                let mut d = [0.0; 2];
                                ode.diff(t, &y0, &mut d);
                                d
                            }
                        };
                        dopri5::integrate(&ode, t, t + h, &mut z, f0, opts.rtol, opts.atol, opts.max_steps)
                    }
                    (Some(_), true) => integrate_hinted_with_jacobian(&ode, &jac, t, t + h, &mut z, &opts, &mut hint),
                    _ => integrate_with_jacobian(&ode, &jac, t, t + h, &mut z, &opts),
                };
                let (used, stats) = match first {
                    Ok(mut st) => {
                        // A Ros3 step whose ends lie on different sides of a kink of the curves crossed it unseen
                        // (`integrate_across_kinks`; at a = a_min the passive force setting in, on the Millard benchmark:
                        // 2.0e-6 N of error at every rtol from 1e-5 to 1e-9, all of it from the two steps that cross
                        // l~_m = x_s): again, stopping at the kink. If that fails, the first result stands (and its work
                        // goes uncounted). Dopri5's steps are cut at kinks inside `dopri5::integrate`; not for a forced
                        // Dop853 or Radau5 (the references) nor Rodas3, whose own estimate sees a kink (stopping made
                        // it slightly worse on the closed-form test).
                        if method == OdeMethod::Ros3 {
                            let switches =
                                |tt: f64, yy: &[f64; 2]| self.massless_switches(second.at(&start, rates, tt - t).l_mt, yy[0], yy[1]);
                            // at the start from the evaluation made there; at the end computed (Ros3 evaluates nowhere
                            // at its end)
                            let g0 = match &ode.start {
                                Some((_, e)) => self.switches_of(start.l_mt, y0[0], y0[1], e.l_t, e.l_m),
                                None => switches(t, &y0),
                            };
                            let g1 = switches(t + h, &z);
                            if crate::ode::crosses(&g0, &g1) {
                                let mut z2 = y0;
                                let first = (z, g0, g1);
                                if let Ok(more) = integrate_across_kinks(&ode, &jac, t, t + h, &mut z2, first, &opts, &switches, 4) {
                                    z = z2;
                                    st = st + more;
                                }
                            }
                        }
                        (method, st)
                    }
                    Err(_) => {
                        hint = 0.0;
                        (OdeMethod::Radau5, integrate(&ode, t, t + h, &mut z, &retry).map_err(fail)?)
                    }
                };
                if !stiff {
                    hint = 0.0;
                }
                let last = ode.last.get().map(|(l, z, e)| LastEval::Massless(l, z, e));
                ([z[0], z[1], 0.0], used, stats, last, Some(hint))
            }
            Contraction::WithMass => {
                let ode = MassOde { m: self, inputs: start, rates: *rates, second: *second, t0: t, last: Cell::new(None) };
                let mut z = y;
                let (used, stats) = match integrate(&ode, t, t + h, &mut z, &opts) {
                    Ok(st) => (method, st),
                    Err(_) => (OdeMethod::Radau5, integrate(&ode, t, t + h, &mut z, &retry).map_err(fail)?),
                };
                let last = ode.last.get().map(|(l, z, e)| LastEval::Mass(l, z, e));
                // (Radau5 with mass unless a method is forced, the crate's then: no hint, no kink cuts.)
                (z, used, stats, last, None)
            }
        };
        *state = self.complete_state(y_end, end.u, l_end, end.v_mt, last)?;
        if let (Some(h_stiff), Some(hint)) = (h_stiff, hint) {
            *h_stiff = hint;
        }
        Ok((used, stats))
    }
}

/// The right-hand side an integrator evaluated last: (path length, state, evaluation).
#[derive(Debug, Clone, Copy)]
pub(super) enum LastEval {
    Massless(f64, [f64; 2], MasslessEval),
    Mass(f64, [f64; 3], MassEval),
}

/// The massless model's right-hand side over one communication step.
///
/// Both memos exist because each communication step is a fresh integration: the evaluation at the
/// start was already made by `choose_method` (it gives Dopri5's FSAL f0 and its first `kinks`, and
/// Ros3's first stage), and the last one made is kept for `kinks` and for `complete_state`, which
/// uses it only if it is at the end state (Dopri5's last stage mostly is). The right-hand side is a
/// pure function, so a memo hit returns exactly what evaluating again would.
pub(super) struct MasslessOde<'a> {
    pub(super) m: &'a Muscle,
    /// The inputs at t0 (excitation clamped) and how they change from there.
    pub(super) inputs: MuscleInputs,
    pub(super) rates: InputRates,
    pub(super) second: SecondRates,
    pub(super) t0: f64,
    /// The evaluation at (t0, y0), if already made.
    pub(super) start: Option<([f64; 2], MasslessEval)>,
    /// The last evaluation made, and its time.
    pub(super) last: Cell<Option<(f64, [f64; 2], MasslessEval)>>,
    pub(super) last_t: Cell<f64>,
}

impl MasslessOde<'_> {
    /// The analytic Jacobian and ∂f/∂t at (t, y) ([`Muscle::massless_jacobian`]), from the evaluation the
    /// Rosenbrock method has just made there (the memo at the start, or the last one).
    pub(super) fn jacobian(&self, t: f64, y: &[f64; 2]) -> ([[f64; 2]; 2], [f64; 2]) {
        let tau = t - self.t0;
        let i = self.second.at(&self.inputs, &self.rates, tau);
        let e = match (self.start, self.last.get()) {
            (Some((y0, e)), _) if t == self.t0 && *y == y0 => e,
            (_, Some((_, z, e))) if self.last_t.get() == t && z == *y => e,
            _ => self.m.massless_eval(i.u, i.l_mt, i.v_mt, y[0], y[1]),
        };
        // du/dt = du + d2u tau where the excitation is not clamped, dv_mt/dt = a_mt + j tau (dl_mt/dt = i.v_mt)
        let (r, s) = (&self.rates, &self.second);
        let (du, a_mt) = if *s == SecondRates::default() {
            // (the expressions of before second rates existed, so that nothing changes in the last bit)
            let u_free = self.inputs.u + r.du * tau;
            (if r.du != 0.0 && u_free > 0.0 && u_free < 1.0 { r.du } else { 0.0 }, r.a_mt)
        } else {
            let u_free = self.inputs.u + (r.du + 0.5 * s.d2u * tau) * tau;
            let du = r.du + s.d2u * tau;
            (if du != 0.0 && u_free > 0.0 && u_free < 1.0 { du } else { 0.0 }, r.a_mt + s.j_mt * tau)
        };
        self.m.massless_jacobian(i.u, du, i.l_mt, i.v_mt, a_mt, y[0], y[1], &e)
    }
}

impl dopri5::Kinks<2> for MasslessOde<'_> {
    /// The switching functions at the point evaluated last ([`Muscle::massless_switches`]); before any evaluation a
    /// placeholder (`Some`: this right-hand side has kinks; the integrator evaluates the start before it reads them).
    #[inline]
    fn kinks(&self) -> Option<[f64; dopri5::KINKS]> {
        Some(self.last.get().map_or([1.0; dopri5::KINKS], |(l, z, e)| self.m.switches_of(l, z[0], z[1], e.l_t, e.l_m)))
    }
}

impl ODE<f64, [f64; 2]> for MasslessOde<'_> {
    #[inline]
    fn diff(&self, t: f64, y: &[f64; 2], dy: &mut [f64; 2]) {
        let e = match self.start {
            Some((y0, e)) if t == self.t0 && *y == y0 => {
                // (the last evaluation too, for `kinks`)
                self.last.set(Some((self.inputs.l_mt, y0, e)));
                self.last_t.set(t);
                e
            }
            _ => {
                let i = self.second.at(&self.inputs, &self.rates, t - self.t0);
                let e = self.m.massless_eval(i.u, i.l_mt, i.v_mt, y[0], y[1]);
                self.last.set(Some((i.l_mt, *y, e)));
                self.last_t.set(t);
                e
            }
        };
        dy[0] = e.da;
        dy[1] = e.dft;
    }
}

/// The with-mass model's right-hand side over one communication step (the last evaluation
/// memoised for `complete_state`, as for [`MasslessOde`]).
struct MassOde<'a> {
    m: &'a Muscle,
    inputs: MuscleInputs,
    rates: InputRates,
    second: SecondRates,
    t0: f64,
    last: Cell<Option<(f64, [f64; 3], MassEval)>>,
}

impl ODE<f64, [f64; 3]> for MassOde<'_> {
    #[inline]
    fn diff(&self, t: f64, y: &[f64; 3], dy: &mut [f64; 3]) {
        let i = self.second.at(&self.inputs, &self.rates, t - self.t0);
        let e = self.m.mass_eval(i.u, i.l_mt, i.v_mt, y[0], y[1], y[2]);
        self.last.set(Some((i.l_mt, *y, e)));
        dy[0] = e.da;
        dy[1] = e.dl;
        dy[2] = e.dv;
    }
}
