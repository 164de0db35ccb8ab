//! Integration of the eye plant (co-simulation step and whole trajectories), saccade
//! metrics, and the pulse-step rule for an amplitude.

use differential_equations::ode::ODE;
use serde::{Deserialize, Serialize};

use crate::ode::{integrate, OdeOptions, OdeStats};

use super::neural::{NeuralDrive, PulseStep};
use super::plant::{bisect, OcularPlant, OcularState, N_STATES};
use super::{OcularError, OcularParams};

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
            return Err(OcularError::InvalidInput { name: "threshold", value: threshold, why: "velocity threshold must be positive".into() });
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

impl OcularPlant {
    fn integrate_held(&self, x: &mut [f64; N_STATES], t0: f64, t1: f64, n: [f64; 2], opts: &OdeOptions) -> Result<OdeStats, OcularError> {
        let ode = HeldOde { plant: self, n };
        integrate(&ode, t0, t1, x, opts).map_err(|why| OcularError::Integration { why })
    }

    /// Advances `state` from `t` to `t + h` (a co-simulation doStep). With
    /// [`NeuralDrive::PulseStep`] the integration stops at the pulse's switching times
    /// inside the step; with [`NeuralDrive::Held`] the innervations are constant over the
    /// step. On error the state is left unchanged.
    pub fn advance(&self, state: &mut OcularState, t: f64, h: f64, drive: NeuralDrive<'_>) -> Result<OdeStats, OcularError> {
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
        let mut seg = |x: &mut [f64; N_STATES], a: f64, b: f64, n: [f64; 2]| -> Result<(), OcularError> {
            if b > a {
                let st = self.integrate_held(x, a, b, n, &opts)?;
                total.accepted += st.accepted;
                total.rejected += st.rejected;
                total.f_evals += st.f_evals;
            }
            Ok(())
        };
        match drive {
            NeuralDrive::Held(n) => seg(&mut x, t, t1, n)?,
            NeuralDrive::PulseStep(p) => {
                let mut a = t;
                for b in p.breakpoints_in(t, t1).chain(std::iter::once(t1)) {
                    // innervation on [a, b) is the value just after a
                    seg(&mut x, a, b, p.eval(a))?;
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
        pulse.validate()?;
        if !(t_end.is_finite() && t_end > 0.0) {
            return Err(OcularError::InvalidInput { name: "t_end", value: t_end, why: "end time must be positive and finite [s]".into() });
        }
        if !(dt_out.is_finite() && dt_out > 0.0 && dt_out <= t_end) {
            return Err(OcularError::InvalidInput { name: "dt_out", value: dt_out, why: "output interval must be positive and <= t_end".into() });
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
            self.advance(&mut s, t, tk - t, NeuralDrive::PulseStep(pulse))?;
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
    /// 2. the agonist pulse height is the rule's fixed burst level (`rule.pulse_height`)
    ///    and the antagonist is held at `rule.antagonist_pulse` (inhibited) during it;
    /// 3. the pulse width is solved by bisection so that the largest excursion of the eye
    ///    equals the target: a longer pulse overshoots (the eye then drifts back, a
    ///    glissade), a shorter one stops short (and drifts on), so the root is the pulse
    ///    after which the eye stops on the target with neither.
    pub fn pulse_step_between(&self, from_deg: f64, to_deg: f64) -> Result<PulseStep, OcularError> {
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
        let initial = self.tonic_innervation(from_deg)?;
        let step = self.tonic_innervation(to_deg)?;
        let rule = &self.params.rule;
        let agonist = if amp > 0.0 { 0 } else { 1 };
        if rule.pulse_height <= step[agonist] {
            return Err(OcularError::NoPulseWidth {
                amplitude: amp,
                why: format!("the pulse height {} does not exceed the agonist step {}", rule.pulse_height, step[agonist]),
            });
        }
        let x0 = self.state_at(from_deg, initial)?;
        let template = PulseStep::reciprocal(agonist, 0.0, 0.0, initial, rule.pulse_height, rule.antagonist_pulse, step)?;
        let landing = |w: f64| -> Result<f64, OcularError> { self.landing_error(&x0, &template, w, to_deg) };
        // Bracket: a short burst lands short; double the width until it lands long.
        let mut lo = 1e-3;
        let elo = landing(lo)?;
        if elo >= 0.0 {
            return Err(OcularError::NoPulseWidth { amplitude: amp, why: format!("a 1 ms pulse already reaches the target (error {elo} deg)") });
        }
        let mut hi = 0.02;
        loop {
            let e = landing(hi)?;
            if e > 0.0 {
                break;
            }
            lo = hi;
            hi *= 1.5;
            if hi > 0.3 {
                return Err(OcularError::NoPulseWidth { amplitude: amp, why: "even a 300 ms pulse does not reach the target".into() });
            }
        }
        let mut err = None;
        let w = bisect(
            |w| match landing(w) {
                Ok(e) => e,
                Err(e) => {
                    err = Some(e);
                    f64::NAN
                }
            },
            lo,
            hi,
            1e-7,
        );
        if let Some(e) = err {
            return Err(e);
        }
        let w = w.map_err(|why| OcularError::NoPulseWidth { amplitude: amp, why })?;
        template.with_width(w)?.with_onset(rule.onset)
    }

    /// Signed landing error [deg] for pulse width `w`: largest excursion in the saccade's
    /// direction minus the target (positive = overshoot) over the pulse and 150 ms after.
    fn landing_error(&self, x0: &OcularState, template: &PulseStep, w: f64, target: f64) -> Result<f64, OcularError> {
        let p = template.with_width(w)?;
        let dir = (target - x0.theta()).signum();
        let traj = self.simulate_from(*x0, &p, w + 0.15, 1e-4)?;
        let max_exc = traj.x.iter().map(|x| dir * x.theta()).fold(f64::NEG_INFINITY, f64::max);
        Ok(max_exc - dir * target)
    }
}

/// Simulates the plant with `params` under `pulse_step` from the equilibrium of its
/// initial innervation, sampled every `dt_out` up to `t_end`.
pub fn simulate(params: &OcularParams, pulse_step: &PulseStep, t_end: f64, dt_out: f64) -> Result<Trajectory, OcularError> {
    OcularPlant::new(params.clone())?.simulate(pulse_step, t_end, dt_out)
}
