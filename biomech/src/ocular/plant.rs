//! The 10-state eye plant of chapter section 3: right-hand side and static equilibria.

use serde::{Deserialize, Serialize};

use crate::muscle::{ActiveForceLength, ActiveForceLengthCurve, ExpLinearSpring, HillForceVelocity};

use super::params::{deg_per_mm, OcularParams, G_MM};
use super::OcularError;

/// Number of states.
pub const N_STATES: usize = 10;

/// The chapter's state vector `x = [θ, θ', l_m1, l_m1', l_m2, l_m2', F_t1, F_t2, a1, a2]`
/// in deg, deg/s, mm, mm/s (lengthening positive), mm, mm/s, gf, gf, -, -.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OcularState {
    pub x: [f64; N_STATES],
}

impl OcularState {
    pub fn theta(&self) -> f64 {
        self.x[0]
    }
    pub fn velocity(&self) -> f64 {
        self.x[1]
    }
    /// Muscle length l_m [mm] of muscle `i` (0: lateral, 1: medial rectus).
    pub fn muscle_length(&self, i: usize) -> f64 {
        self.x[2 + 2 * (i & 1)]
    }
    /// Muscle lengthening velocity l_m' [mm/s] of muscle `i`.
    pub fn muscle_velocity(&self, i: usize) -> f64 {
        self.x[3 + 2 * (i & 1)]
    }
    /// Tendon force F_t [gf] of muscle `i`.
    pub fn tendon_force(&self, i: usize) -> f64 {
        self.x[6 + (i & 1)]
    }
    /// Activation a of muscle `i`.
    pub fn activation(&self, i: usize) -> f64 {
        self.x[8 + (i & 1)]
    }
}

/// The curves of one rectus, built once from its parameters by the `crate::muscle`
/// building blocks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Rectus {
    f0: f64,
    l0: f64,
    /// G_MM / M [gf⁻¹ mm/s² per gf]: (M/9806.65) l_m'' = force [gf].
    g_over_m: f64,
    /// B_pm ρ [gf·s/mm].
    b_mm: f64,
    /// 1/v0 [s/mm].
    inv_v0: f64,
    /// F_pe in the degree-equivalent length x = ρ l_m.
    pe: ExpLinearSpring,
    /// Tendon in degree-equivalent stretch: force(x), K_t(F) = stiffness_at_force(F).
    tendon: ExpLinearSpring,
    fv: HillForceVelocity,
    path_primary: f64,
}

/// Forces of one muscle at a state (all gf).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MuscleForces {
    /// a F0 f_l f_v.
    pub active: f64,
    /// F_pe(l_m).
    pub passive_elastic: f64,
    /// B_pm ρ l_m'.
    pub passive_viscous: f64,
    /// F_t (the state).
    pub tendon: f64,
}

/// Activation dynamics of the chapter's ocular model, `a' = (n − a)/τ`, with τ = τ_act
/// while the activation rises towards the innervation (n > a, e.g. at pulse onset for the
/// agonist) and τ_deact while it falls (n < a). Continuous in (n, a): the rate is 0 at
/// n = a from both sides.
///
/// (Adapter: `crate::muscle::activation_rate` implements the chapter's gait form
/// `[u − (β + (1 − β) u) a]/τ_act`, whose deactivation time constant depends on u; the
/// ocular model names two time constants, so this two-τ form lives here.)
#[inline]
pub fn activation_rate_two_tau(n: f64, a: f64, tau_act: f64, tau_deact: f64) -> f64 {
    let d = n - a;
    if d > 0.0 {
        d / tau_act
    } else {
        d / tau_deact
    }
}

/// Sign with which θ shortens the path of muscle `i`: the lateral rectus (0) wraps the
/// globe on the side it turns it towards, so its path shortens by θ/ρ [mm] when θ grows;
/// the medial rectus (1) lengthens by the same amount.
#[inline]
fn path_sign(i: usize) -> f64 {
    if i == 0 {
        1.0
    } else {
        -1.0
    }
}

/// The horizontal eye plant: validated parameters and the curves fitted once from them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OcularPlant {
    pub(crate) params: OcularParams,
    /// ρ = 180/(π r) [deg/mm].
    pub(crate) rho: f64,
    m: [Rectus; 2],
    fl: ActiveForceLengthCurve,
}

impl OcularPlant {
    /// Validates the parameters and builds the curves.
    pub fn new(params: OcularParams) -> Result<Self, OcularError> {
        params.validate()?;
        let rho = deg_per_mm(params.radius);
        let mut m = Vec::with_capacity(2);
        for p in &params.muscles {
            m.push(Rectus {
                f0: p.f0,
                l0: p.l0,
                g_over_m: G_MM / p.mass,
                b_mm: p.b_pm * rho,
                inv_v0: 1.0 / p.v0,
                pe: p.passive_spring(params.radius)?,
                tendon: p.tendon_spring()?,
                fv: HillForceVelocity::new(p.hill_a, p.f_ecc_max)?,
                path_primary: p.path_primary,
            });
        }
        let m1 = m.pop();
        let m0 = m.pop();
        let (m0, m1) = match (m0, m1) {
            (Some(a), Some(b)) => (a, b),
            _ => return Err(OcularError::InvalidParameter { name: "muscles", value: 0.0, why: "need two muscles".into() }),
        };
        let fl = ActiveForceLengthCurve::new(ActiveForceLength::Parabola)?;
        Ok(Self { params, rho, m: [m0, m1], fl })
    }

    pub fn params(&self) -> &OcularParams {
        &self.params
    }

    /// ρ = 180/(π r) [deg/mm], the chapter's length-to-rotation factor.
    pub fn deg_per_mm(&self) -> f64 {
        self.rho
    }

    /// Passive elastic force F_pe(l_m) [gf] of muscle `i` (chapter's modified 2.1.1).
    pub fn passive_force(&self, i: usize, l_m: f64) -> f64 {
        self.m[i & 1].pe.force(self.rho * l_m)
    }

    /// Tendon stiffness K_t(F_t) [gf/deg] of muscle `i` (2.1.2): k_te F + k_tl below F_tc.
    pub fn tendon_stiffness(&self, i: usize, f_t: f64) -> f64 {
        self.m[i & 1].tendon.stiffness_at_force(f_t)
    }

    /// Tendon force [gf] of muscle `i` at a tendon stretch l_t − l_ts [mm] (2.1.3).
    pub fn tendon_force_at_stretch(&self, i: usize, stretch_mm: f64) -> f64 {
        self.m[i & 1].tendon.force(self.rho * stretch_mm)
    }

    /// Tendon stretch l_t − l_ts [mm] of muscle `i` at tendon force `f_t` (inverse of 2.1.3).
    pub fn tendon_stretch(&self, i: usize, f_t: f64) -> f64 {
        self.m[i & 1].tendon.length(f_t) / self.rho
    }

    /// Path length minus tendon slack [mm] of muscle `i` at rotation θ [deg].
    pub fn path(&self, i: usize, theta: f64) -> f64 {
        self.m[i & 1].path_primary - path_sign(i) * theta / self.rho
    }

    /// Active force a F0 f_l(l_m/l0) f_v(l_m'/v0) [gf] (activation clamped to [0, 1]).
    #[inline]
    pub fn active_force(&self, i: usize, l_m: f64, v_m: f64, a: f64) -> f64 {
        let m = &self.m[i & 1];
        let (fv, _) = m.fv.eval_with_derivative(v_m * m.inv_v0);
        a.clamp(0.0, 1.0) * m.f0 * self.fl.eval(l_m / m.l0) * fv
    }

    /// Forces of muscle `i` at a state.
    pub fn muscle_forces(&self, s: &OcularState, i: usize) -> MuscleForces {
        let (l, v, a) = (s.muscle_length(i), s.muscle_velocity(i), s.activation(i));
        MuscleForces {
            active: self.active_force(i, l, v, a),
            passive_elastic: self.passive_force(i, l),
            passive_viscous: self.m[i & 1].b_mm * v,
            tendon: s.tendon_force(i),
        }
    }

    /// Geometric residual of muscle `i` [mm]: `l_m + (l_t(F_t) − l_ts) − path(θ)`. The
    /// chapter's tendon equations make it a constant of motion while F_t > 0 (they are its
    /// time derivative times K_t ρ), so a consistent state has residual 0 forever.
    pub fn path_residual(&self, s: &OcularState, i: usize) -> f64 {
        s.muscle_length(i) + self.tendon_stretch(i, s.tendon_force(i)) - self.path(i, s.theta())
    }

    /// The chapter's state equations, `dx = f(x, n)`, with innervations `n = [n1, n2]`.
    ///
    /// ```text
    /// θ''    = (F_t1 − F_t2 − B_g θ' − K_g θ)/J_g
    /// l_mi'' = (9806.65/M) (F_ti − F_act(l_mi, l_mi', a_i) − F_pe(l_mi) − B_pm ρ l_mi')
    /// F_t1'  = K_t(F_t1) [−θ' − ρ l_m1']      (lateral rectus: path shortens as θ grows)
    /// F_t2'  = K_t(F_t2) [ θ' − ρ l_m2']      (medial rectus: path lengthens as θ grows)
    /// a_i'   = (n_i − a_i)/τ_i,  τ_i = τ_act if n_i > a_i else τ_deact
    /// ```
    ///
    /// A tendon cannot push: forces enter as max(F_t, 0), and at F_t <= 0 a negative rate
    /// is set to 0 (the tendon stays slack; the geometric invariant is then lost, which
    /// does not happen in saccades from these parameters).
    #[inline]
    pub(crate) fn rhs(&self, x: &[f64; N_STATES], n: [f64; 2], dx: &mut [f64; N_STATES]) {
        let p = &self.params;
        let (ft1, ft2) = (x[6].max(0.0), x[7].max(0.0));
        dx[0] = x[1];
        dx[1] = (ft1 - ft2 - p.b_g * x[1] - p.k_g * x[0]) / p.j_g;
        for i in 0..2 {
            let (l, v, a) = (x[2 + 2 * i], x[3 + 2 * i], x[8 + i]);
            let m = &self.m[i];
            let ft = x[6 + i].max(0.0);
            let f_net = ft - self.active_force(i, l, v, a) - m.pe.force(self.rho * l) - m.b_mm * v;
            dx[2 + 2 * i] = v;
            dx[3 + 2 * i] = m.g_over_m * f_net;
            let mut dft = m.tendon.stiffness_at_force(ft) * (-path_sign(i) * x[1] - self.rho * v);
            if x[6 + i] <= 0.0 && dft < 0.0 {
                dft = 0.0;
            }
            dx[6 + i] = dft;
            dx[8 + i] = activation_rate_two_tau(n[i], a, p.tau_act, p.tau_deact);
        }
    }

    /// Checks a state: finite, activations in [0, 1] (within 1e-6), muscle lengths in the
    /// range where the parabola is defined and positive.
    pub fn check_state(&self, s: &OcularState) -> Result<(), OcularError> {
        const NAMES: [&str; N_STATES] = ["theta", "theta'", "l_m1", "l_m1'", "l_m2", "l_m2'", "F_t1", "F_t2", "a1", "a2"];
        for (k, &v) in s.x.iter().enumerate() {
            if !v.is_finite() {
                return Err(OcularError::NonFiniteState { why: format!("{} = {v} is not finite", NAMES[k]) });
            }
        }
        for i in 0..2 {
            let a = s.activation(i);
            if !(-1e-6..=1.0 + 1e-6).contains(&a) {
                return Err(OcularError::NonFiniteState { why: format!("activation a{} = {a} left [0, 1]", i + 1) });
            }
            let l = s.muscle_length(i);
            if l <= 0.0 {
                return Err(OcularError::NonFiniteState { why: format!("muscle length l_m{} = {l} mm is not positive", i + 1) });
            }
        }
        Ok(())
    }

    /// Time derivatives of a (checked) state at innervations `n`.
    pub fn derivatives(&self, s: &OcularState, n: [f64; 2]) -> Result<[f64; N_STATES], OcularError> {
        self.check_state(s)?;
        for (i, &v) in n.iter().enumerate() {
            if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
                return Err(OcularError::InvalidInput {
                    name: if i == 0 { "n1" } else { "n2" },
                    value: v,
                    why: "innervation must be a finite number in [0, 1]".into(),
                });
            }
        }
        let mut dx = [0.0; N_STATES];
        self.rhs(&s.x, n, &mut dx);
        Ok(dx)
    }

    // ------------------------------------------------------------------------------
    // Static equilibria
    // ------------------------------------------------------------------------------

    /// Static muscle-tendon balance of muscle `i` at rotation θ and activation a: the
    /// muscle length l_m with `F_t(path(θ) − l_m) = F_pe(l_m) + a F0 f_l(l_m/l0)` (l_m' = 0,
    /// so f_v = 1 and no damping). Returns (l_m, F_t).
    pub fn muscle_equilibrium(&self, i: usize, theta: f64, a: f64) -> Result<(f64, f64), OcularError> {
        let m = &self.m[i & 1];
        let path = self.path(i, theta);
        let lo = 0.5 * m.l0;
        if path.is_nan() || path <= lo {
            return Err(OcularError::NoEquilibrium {
                why: format!(
                    "at θ = {theta} deg the path of muscle {} ({path} mm beyond tendon slack) is shorter \
                     than the shortest active muscle 0.5 l0 = {lo} mm",
                    i + 1
                ),
            });
        }
        let g = |l: f64| self.tendon_force_at_stretch(i, path - l) - self.passive_force(i, l) - self.active_force(i, l, 0.0, a);
        let l = crate::roots::bracketed(g, lo, path, 1e-13 * path)
            .map_err(|e| OcularError::NoEquilibrium { why: format!("muscle {} at θ = {theta} deg, a = {a}: {e}", i + 1) })?;
        Ok((l, self.tendon_force_at_stretch(i, path - l)))
    }

    /// Net static torque residual at θ [gf]: F_t1 − F_t2 − K_g θ with both muscles at rest.
    fn torque_residual(&self, theta: f64, a: [f64; 2]) -> Result<f64, OcularError> {
        let (_, f1) = self.muscle_equilibrium(0, theta, a[0])?;
        let (_, f2) = self.muscle_equilibrium(1, theta, a[1])?;
        Ok(f1 - f2 - self.params.k_g * theta)
    }

    /// The full state of static equilibrium at rotation θ with activations a (which must
    /// balance there; the torque residual is not checked).
    pub fn state_at(&self, theta: f64, a: [f64; 2]) -> Result<OcularState, OcularError> {
        let (l1, f1) = self.muscle_equilibrium(0, theta, a[0])?;
        let (l2, f2) = self.muscle_equilibrium(1, theta, a[1])?;
        Ok(OcularState { x: [theta, 0.0, l1, 0.0, l2, 0.0, f1, f2, a[0], a[1]] })
    }

    /// Static equilibrium for constant innervations `n`: a = n, all velocities zero, each
    /// muscle balanced against its tendon on its path, and θ solved from
    /// `F_t1(θ) − F_t2(θ) = K_g θ` (strictly decreasing in θ) on ±60° ([`crate::roots`]).
    pub fn equilibrium(&self, n: [f64; 2]) -> Result<OcularState, OcularError> {
        for (i, &v) in n.iter().enumerate() {
            if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
                return Err(OcularError::InvalidInput {
                    name: if i == 0 { "n1" } else { "n2" },
                    value: v,
                    why: "innervation must be a finite number in [0, 1]".into(),
                });
            }
        }
        let mut err = None;
        let theta = crate::roots::bracketed(
            |th| match self.torque_residual(th, n) {
                Ok(r) => r,
                Err(e) => {
                    err = Some(e);
                    f64::NAN
                }
            },
            -60.0,
            60.0,
            1e-12,
        );
        if let Some(e) = err {
            return Err(e);
        }
        let theta = theta
            .map_err(|e| OcularError::NoEquilibrium { why: format!("no rotation in ±60° balances the muscles at n = {n:?}: {e}") })?;
        self.state_at(theta, n)
    }

    /// The primary-position equilibrium: both muscles at the primary innervation.
    pub fn primary_state(&self) -> Result<OcularState, OcularError> {
        let n0 = self.params.primary_innervation;
        self.equilibrium([n0, n0])
    }

    /// Tonic innervation that holds the eye at θ [deg] (the step of a pulse-step):
    /// symmetric reciprocal innervation about the primary level n0, the muscle pulling
    /// towards θ at `n0 + s`, the other at `max(n0 − s, 0)`, with `s >= 0` solved by
    /// root finding ([`crate::roots`]) so that `F_t1 − F_t2 = K_g θ` at θ (the torque grows with s).
    pub fn tonic_innervation(&self, theta: f64) -> Result<[f64; 2], OcularError> {
        if !(theta.is_finite() && theta.abs() <= 60.0) {
            return Err(OcularError::InvalidInput { name: "theta", value: theta, why: "gaze must be finite and within ±60 deg".into() });
        }
        let n0 = self.params.primary_innervation;
        let ag = if theta >= 0.0 { 0 } else { 1 };
        let levels = |s: f64| {
            let mut n = [0.0; 2];
            n[ag] = (n0 + s).min(1.0);
            n[1 - ag] = (n0 - s).max(0.0);
            n
        };
        let dir = if ag == 0 { 1.0 } else { -1.0 };
        let mut err = None;
        let s = crate::roots::bracketed(
            |s| match self.torque_residual(theta, levels(s)) {
                Ok(r) => dir * r,
                Err(e) => {
                    err = Some(e);
                    f64::NAN
                }
            },
            0.0,
            1.0 - n0,
            1e-14,
        );
        if let Some(e) = err {
            return Err(e);
        }
        let s =
            s.map_err(|e| OcularError::NoEquilibrium { why: format!("no tonic innervation in [0, 1] holds the eye at {theta} deg: {e}") })?;
        Ok(levels(s))
    }
}
