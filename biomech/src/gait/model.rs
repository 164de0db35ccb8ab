//! The gait model assembled: the skeleton ([`super::skeleton`]) driven by the ten musculotendon
//! actuators ([`super::muscles`] for their paths, [`crate::muscle`] for their dynamics), in the two
//! forms the FMUs need:
//!
//! * **skeleton** — tendon forces come from outside (ten muscle FMUs in a co-simulation) and are
//!   held over a step; the moment arms follow the pose within the step;
//! * **monolithic** — the ten massless musculotendons (the chapter's 2.2.8, tendon force and
//!   activation as states) are integrated inside the skeleton's ODE, with excitations as inputs:
//!   the reference for the co-simulation and the fast path for optimisation.
//!
//! Also the outputs the stress post-processor needs for the stance tibia, in the tibia frame of
//! [`crate::stress`] (ζ from the knee to the ankle centre, η anterior, ξ = ζ × η lateral on the
//! right, i.e. stance, tibia; origin at the knee centre): the joint reaction forces and moments
//! on the tibia at the knee and the ankle, and the forces of the stance muscles attached to it
//! with their attachment points.

use super::eom_generated as eom;
use super::muscles::{gait_muscles, GaitMuscle, Leg, LengthFit};
use super::muscles::{Frame, Joint, SegmentLengths, SegmentPoses};
use super::skeleton::{join, joint_angles, split, Evaluation, GaitError, Skeleton, J_ST_ANKLE, J_ST_KNEE, NQ, NX};
use crate::muscle::{
    activation_rate, ActiveForceLength, Contraction, ForceVelocity, Muscle, MuscleError, MuscleInputs, MuscleParams, MuscleState,
};
#[cfg(test)]
use crate::ode::integrate;
use crate::ode::{integrate_hinted, integrate_rkc_from, Fallible, OdeMethod, OdeOptions, OdeStats, RkcMemory};
use crate::stress::TibiaFrame;
use crate::v3::{add, cross, norm, scale, sub};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::fmt;

/// Number of musculotendon actuators (five per leg).
pub const N_MUSCLES: usize = 10;
/// State of the monolithic model: `[q (8), u (8), a (10), F_t (10)]`.
pub const NXM: usize = NX + 2 * N_MUSCLES;
/// Default relative tolerance of the step integrator (Dormand-Prince 5(4)).
pub const DEFAULT_RTOL: f64 = 1e-6;
/// The absolute tolerance per unit of relative tolerance ([`GaitModel::set_rtol`]), in the units
/// of the state (rad, rad/s; for the monolithic model also activation, 1, and tendon force, N):
/// 0.01, i.e. the scale below which a component counts as "near zero" is 0.01 rad or rad/s,
/// small beside the joint angles and speeds of gait (0.1-10). Chosen so that the default
/// rtol 1e-6 gives the atol of 1e-8 used before, and default runs are unchanged bit for bit.
pub const ATOL_PER_RTOL: f64 = 0.01;
/// Stance-leg muscles attached to the tibia that the stress analysis can take (slots).
pub const N_TIBIA_MUSCLES: usize = 4;

/// Why a step or evaluation of the gait model failed.
#[derive(Debug, Clone, PartialEq)]
pub enum ModelError {
    Skeleton(GaitError),
    Muscle {
        muscle: &'static str,
        error: MuscleError,
    },
    /// A tendon force input that is not a force a tendon can pull with.
    BadTendonForce {
        muscle: &'static str,
        value: f64,
    },
    Integration(crate::ode::OdeError),
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::Skeleton(e) => write!(f, "skeleton: {e}"),
            ModelError::Muscle { muscle, error } => write!(f, "muscle {muscle}: {error}"),
            ModelError::BadTendonForce { muscle, value } => {
                write!(f, "tendon force of {muscle} is {value} N: a tendon pulls, so it must be finite and >= 0")
            }
            ModelError::Integration(why) => write!(f, "integration failed: {why}"),
        }
    }
}

impl std::error::Error for ModelError {}

impl From<GaitError> for ModelError {
    fn from(e: GaitError) -> Self {
        ModelError::Skeleton(e)
    }
}

/// Where a muscle pulls on the stance tibia: a point fixed in the stance shank's frame (s1 distal
/// from the knee centre, s2 = n2, s3 anterior; m) and the path point it pulls towards.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TibiaAttachment {
    pub muscle: usize,
    pub at: [f64; 3],
    pub toward: usize,
}

/// The tibial tuberosity, where the patellar ligament carries the vasti's force to the tibia, in
/// the stance shank's frame: 3 cm below the knee centre on the anterior surface (chosen: anatomy
/// texts place the tuberosity 2-4 cm below the tibial plateau; 25 mm anterior of the long axis is the
/// anterior cortex of the TibiaStress shape there). gait10dof18musc inserts the vasti on a tibia-fixed
/// point 26 mm above the knee centre that stands in for the patella; that point is not on the bone.
pub const TIBIAL_TUBEROSITY: [f64; 3] = [0.03, 0.0, 0.025];

/// Joint loads on the stance tibia: the forces at the knee and the ankle centre and the couples there,
/// in the tibia frame (SI).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointLoads {
    pub knee_force: [f64; 3],
    pub knee_moment: [f64; 3],
    pub ankle_force: [f64; 3],
    pub ankle_moment: [f64; 3],
}

/// Loads on the stance tibia, in the tibia frame (SI): what `fmu-stress` takes as inputs, in three
/// readings of the joints (the muscle forces are the same in all three).
///
/// * The top-level fields, the chapter's: the skeleton's joint reaction forces, in which the muscles
///   act as joint torques, and the passive joint moments. They do not balance the bone: the muscles'
///   torques on the shank are missing (the chapter's stress analysis adds its own reactions R_k1, R_k2
///   to each muscle force, which balance that force alone).
/// * [`TibiaLoads::contact`]: the joint contact forces with the muscles as forces. Each muscle that
///   pulls on the stance foot pushes it into the tibia (the foot's free body: the ankle force on the
///   tibia gains the muscle's pull on the foot), and the knee force follows from the shank's free body
///   with the attached muscles' forces on it; what the chapter's knee model (an effective moment arm,
///   a pulley at the knee) carries beyond these forces is a couple at the knee. With the attached
///   muscles these balance the shank up to its own weight and inertia (tested).
/// * [`TibiaLoads::net`]: the joint reaction forces with the net joint moments (passive plus the
///   muscles' torques): the loads of a torque-driven inverse dynamics, balanced without any muscle force.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TibiaLoads {
    pub knee_force: [f64; 3],
    pub knee_moment: [f64; 3],
    pub ankle_force: [f64; 3],
    pub ankle_moment: [f64; 3],
    pub contact: JointLoads,
    pub net: JointLoads,
    /// Force on the tibia and attachment point of each attached muscle (slot order of
    /// [`GaitModel::tibia_attachments`]; unused slots are zero force).
    pub muscle_force: [[f64; 3]; N_TIBIA_MUSCLES],
    pub muscle_point: [[f64; 3]; N_TIBIA_MUSCLES],
    /// Rotation N ← tibia frame (columns ζ, η, ξ).
    pub orientation: [[f64; 3]; 3],
}

/// Everything reported at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Report {
    pub evaluation: Evaluation,
    pub joint_angles: [f64; 7],
    pub l_mt: [f64; N_MUSCLES],
    pub v_mt: [f64; N_MUSCLES],
    pub tendon_force: [f64; N_MUSCLES],
    pub tibia: TibiaLoads,
}

/// The assembled model.
#[derive(Debug, Clone)]
pub struct GaitModel {
    pub skeleton: Skeleton,
    pub lengths: SegmentLengths,
    /// The actuators, their tendon slack lengths (and, where needed, optimal fibre lengths)
    /// fitted to this skeleton along the reference motion ([`super::muscles::fit_to_reference`], ahead of time).
    pub geometry: Vec<GaitMuscle>,
    /// What the fit changed, per actuator (the source values and the fibre ranges).
    pub length_fits: Vec<LengthFit>,
    /// The musculotendon dynamics of each actuator (massless, SIMM curves: the chapter's gait model).
    pub actuators: Vec<Muscle>,
    pub tibia_attachments: Vec<TibiaAttachment>,
    pub ode: OdeOptions,
    /// The integrator of the monolithic model's steps ([`GaitModel::advance_monolithic_with`]).
    pub solver: MonolithicSolver,
}

/// The integrator of the monolithic model: Dormand-Prince 5(4) (the default, `self.ode`), or the stabilised
/// explicit RKC ([`crate::ode::integrate_rkc`]), whose stability interval grows with its stages: the model's
/// stiff modes are real (single muscles' tendon-force equations, the heel contact after the swing heel strike,
/// down to -51,000 1/s), and they, not accuracy, bound Dopri5's steps (~35 right-hand sides per 1 ms at every
/// rtol from 1e-2 to 1e-6). Both at `self.ode`'s tolerances.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum MonolithicSolver {
    #[default]
    Dopri5,
    Rkc,
}

/// How [`GaitModel::monolithic_rhs_validity`] treats invalid muscle states and inputs: as an error (accepted
/// states), not at all (the total right-hand side of trial stages), or recorded beside the total one.
#[derive(Clone, Copy)]
enum Validity {
    Strict,
    Total,
    Record,
}

/// What a monolithic step carries to the next besides the state: the integrator's step-size hint (Dopri5) or
/// its memory (RKC: the hint in it, the spectral-radius bound). Part of the simulation's state.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct StepMemory {
    pub h_hint: f64,
    pub rkc: RkcMemory,
}

/// The chapter's gait musculotendon (section 2, massless, natural cubic splines through the SIMM
/// data, τ_c = 0.1 s) scaled by the actuator's F0, l0, α0 and l_ts.
pub fn actuator_params(m: &GaitMuscle) -> MuscleParams {
    MuscleParams {
        f0: m.f0,
        l0: m.l0,
        alpha0: m.pennation,
        l_ts: m.l_ts,
        contraction: Contraction::Massless,
        active_fl: ActiveForceLength::Spline,
        force_velocity: ForceVelocity::Spline,
        ..MuscleParams::default()
    }
}

/// Tendon forces `tau` into a step over which they change at `df_t`: max(0, f_t + df_t tau) (a tendon
/// cannot push); where a rate is zero, the force itself.
#[inline]
pub fn interpolated_forces(f_t: &[f64; N_MUSCLES], df_t: &[f64; N_MUSCLES], tau: f64) -> [f64; N_MUSCLES] {
    std::array::from_fn(|k| if df_t[k] == 0.0 { f_t[k] } else { (f_t[k] + df_t[k] * tau).max(0.0) })
}

/// Excitations `tau` into a step over which they change at `de`: clamp(u + de tau, 0, 1); where a
/// rate is zero, the excitation itself.
#[inline]
pub fn interpolated_excitations(e: &[f64; N_MUSCLES], de: &[f64; N_MUSCLES], tau: f64) -> [f64; N_MUSCLES] {
    std::array::from_fn(|k| if de[k] == 0.0 { e[k] } else { (e[k] + de[k] * tau).clamp(0.0, 1.0) })
}

impl GaitModel {
    pub fn new() -> Result<Self, ModelError> {
        let skeleton = Skeleton::default();
        let lengths = SegmentLengths::winter();
        let mut geometry = gait_muscles(&lengths);
        let length_fits = super::ahead_of_time::length_fits(&mut geometry, &lengths);
        let actuators = geometry
            .iter()
            .map(|m| Muscle::new(actuator_params(m)).map_err(|error| ModelError::Muscle { muscle: m.name, error }))
            .collect::<Result<Vec<_>, _>>()?;
        // Stance muscles whose origin or insertion is on the shank pull on the tibia there, towards
        // the neighbouring path point (muscles that only pass the shank, like the gastrocnemius
        // with its knee-break twin point in the shank frame, act through their joint torques). An
        // insertion above the knee centre is a patella stand-in: the ligament's force reaches the
        // tibia at the tuberosity, pulling towards it.
        let mut tibia_attachments = Vec::new();
        for (k, m) in geometry.iter().enumerate() {
            if m.leg != Leg::Stance || tibia_attachments.len() == N_TIBIA_MUSCLES {
                continue;
            }
            let n = m.path.len();
            let (first, last) = (&m.path[0], &m.path[n - 1]);
            if first.frame == Frame::StanceShank {
                tibia_attachments.push(TibiaAttachment { muscle: k, at: first.local, toward: 1 });
            } else if last.frame == Frame::StanceShank {
                if last.local[0] < 0.0 {
                    tibia_attachments.push(TibiaAttachment { muscle: k, at: TIBIAL_TUBEROSITY, toward: n - 1 });
                } else {
                    tibia_attachments.push(TibiaAttachment { muscle: k, at: last.local, toward: n - 2 });
                }
            }
        }
        let ode = OdeOptions { method: OdeMethod::Dopri5, rtol: DEFAULT_RTOL, atol: ATOL_PER_RTOL * DEFAULT_RTOL, max_steps: 100_000 };
        Ok(GaitModel { skeleton, lengths, geometry, length_fits, actuators, tibia_attachments, ode, solver: MonolithicSolver::Dopri5 })
    }

    /// Sets the integrator's relative tolerance and, with it, the absolute one:
    /// `atol = ATOL_PER_RTOL · rtol`. Why both: the error test of a component is
    /// `err ≤ atol + rtol |y|`, and with a fixed atol (it was 1e-8) every rtol below ~1e-8 is
    /// swamped by it (errors stopped falling at 1e-8 rad), so the tolerance could not be
    /// tightened; a floor proportional to rtol keeps each decade of rtol a decade of local error.
    pub fn set_rtol(&mut self, rtol: f64) {
        self.ode.rtol = rtol;
        self.ode.atol = ATOL_PER_RTOL * rtol;
    }

    pub fn muscle_names(&self) -> [&'static str; N_MUSCLES] {
        std::array::from_fn(|k| self.geometry[k].name)
    }

    pub fn poses(&self, q: &[f64; NQ]) -> SegmentPoses {
        SegmentPoses::from_q(q, &self.lengths)
    }

    /// Path lengths and speeds of the ten actuators.
    pub fn paths(&self, poses: &SegmentPoses, u: &[f64; NQ]) -> ([f64; N_MUSCLES], [f64; N_MUSCLES]) {
        let mut l = [0.0; N_MUSCLES];
        let mut v = [0.0; N_MUSCLES];
        for (k, m) in self.geometry.iter().enumerate() {
            (l[k], v[k]) = m.length_and_speed(poses, u);
        }
        (l, v)
    }

    /// Generalized forces of the ten tendon forces at a pose (the chapter's 4.0.1 and the knee
    /// moment-arm curves, as virtual work).
    pub fn muscle_q(&self, poses: &SegmentPoses, f_t: &[f64; N_MUSCLES]) -> [f64; NQ] {
        super::muscles::total_generalized_forces(&self.geometry, poses, f_t)
    }

    /// The hot path of the right-hand sides: `(l_mt, ∂l_mt/∂q)` of the actuators with
    /// `wanted[k]` (the others are left zero), by [`GaitMuscle::length_and_gradient`].
    fn geometry(&self, poses: &SegmentPoses, wanted: impl Fn(usize) -> bool) -> ([f64; N_MUSCLES], [[f64; NQ]; N_MUSCLES]) {
        let mut l = [0.0; N_MUSCLES];
        let mut g = [[0.0; NQ]; N_MUSCLES];
        for (k, m) in self.geometry.iter().enumerate() {
            if wanted(k) {
                (l[k], g[k]) = m.length_and_gradient(poses);
            }
        }
        (l, g)
    }

    /// Generalized forces of tendon forces `f_t` from the path gradients (virtual work,
    /// `Q = −Σ F_t ∂l_mt/∂q`; equal to [`GaitModel::muscle_q`] to rounding).
    fn q_from_gradients(g: &[[f64; NQ]; N_MUSCLES], f_t: &[f64; N_MUSCLES]) -> [f64; NQ] {
        let mut q = [0.0; NQ];
        for (gk, &f) in g.iter().zip(f_t) {
            if f != 0.0 {
                for (qi, gi) in q.iter_mut().zip(gk) {
                    *qi -= f * gi;
                }
            }
        }
        q
    }

    fn check_tendon_forces(&self, f_t: &[f64; N_MUSCLES]) -> Result<(), ModelError> {
        for (k, &f) in f_t.iter().enumerate() {
            if !(f.is_finite() && f >= 0.0) {
                return Err(ModelError::BadTendonForce { muscle: self.geometry[k].name, value: f });
            }
        }
        Ok(())
    }

    /// Skeleton form: advance `x` from `t` to `t + h` with the tendon forces held (first trial
    /// step the whole interval; [`GaitModel::advance_skeleton_hinted`] carries it over).
    pub fn advance_skeleton(&self, x: &mut [f64; NX], t: f64, h: f64, f_t: &[f64; N_MUSCLES]) -> Result<(), ModelError> {
        self.advance_skeleton_hinted(x, t, h, f_t, &mut 0.0)
    }

    /// As [`GaitModel::advance_skeleton`] with the integrator's step-size hint `h_hint`
    /// ([`crate::ode::integrate_hinted`]): part of the simulation's state, updated on success.
    pub fn advance_skeleton_hinted(
        &self,
        x: &mut [f64; NX],
        t: f64,
        h: f64,
        f_t: &[f64; N_MUSCLES],
        h_hint: &mut f64,
    ) -> Result<(), ModelError> {
        self.advance_skeleton_interpolated(x, t, h, f_t, &[0.0; N_MUSCLES], h_hint)
    }

    /// As [`GaitModel::advance_skeleton_hinted`] with tendon forces that change over the step at the
    /// rates `df_t` (N/s): F_t(t) = max(0, f_t + df_t (t - t_start)) ([`interpolated_forces`]; a
    /// tendon cannot push). Zero rates are the held forces, bit for bit.
    pub fn advance_skeleton_interpolated(
        &self,
        x: &mut [f64; NX],
        t: f64,
        h: f64,
        f_t: &[f64; N_MUSCLES],
        df_t: &[f64; N_MUSCLES],
        h_hint: &mut f64,
    ) -> Result<(), ModelError> {
        self.check_tendon_forces(f_t)?;
        self.check_tendon_forces(&interpolated_forces(f_t, df_t, h))?;
        let (f_t0, df_t0, t0) = (*f_t, *df_t, t);
        let ode = Fallible::new(|t: f64, y: &[f64; NX]| -> Result<[f64; NX], ModelError> {
            let (q, u) = split(y);
            let f_t = interpolated_forces(&f_t0, &df_t0, t - t0);
            // Only the paths with a force: with none (a passive skeleton) no geometry.
            let qm = if f_t.iter().any(|&f| f != 0.0) {
                let (_, g) = self.geometry(&self.poses(&q), |k| f_t[k] != 0.0);
                GaitModel::q_from_gradients(&g, &f_t)
            } else {
                [0.0; NQ]
            };
            Ok(join(&u, &self.skeleton.accelerations(y, &qm)?))
        });
        let mut y = *x;
        let mut hint = *h_hint;
        let r = integrate_hinted(&ode, t, t + h, &mut y, &self.ode, &mut hint);
        ode.outcome(r, ModelError::Integration)?;
        // The accepted end state must itself be valid (heel depth, finite).
        self.skeleton.accelerations(&y, &[0.0; NQ])?;
        *x = y;
        *h_hint = hint;
        Ok(())
    }

    /// An accepted monolithic state's tendon forces at >= 0: a slack tendon's F_t is held at 0 by its projected rate,
    /// which an integrator's step can overshoot by a little (both monolithic integrators' steps end with this).
    fn clamp_tendon_forces(z: &mut [f64; NXM]) {
        for f in &mut z[NX + N_MUSCLES..] {
            *f = f.max(0.0);
        }
    }

    fn muscle_state(y: &[f64; NXM], k: usize, l_mt: f64) -> MuscleState {
        MuscleState { a: y[NX + k], f_t: y[NX + N_MUSCLES + k], l_m: 0.0, v_m: 0.0, l_mt }
    }

    /// Right-hand side of the monolithic model; with `checked`, every muscle state and input is
    /// validated (tendon rupture, a path too short), otherwise the muscles' total right-hand
    /// sides are used, as an integrator's trial stages need.
    fn monolithic_rhs(&self, y: &[f64; NXM], excitation: &[f64; N_MUSCLES], checked: bool) -> Result<[f64; NXM], ModelError> {
        self.monolithic_rhs_validity(y, excitation, if checked { Validity::Strict } else { Validity::Total }).map(|(dy, _)| dy)
    }

    /// [`GaitModel::monolithic_rhs`] with the muscles' validity handled as `validity` says; with
    /// [`Validity::Record`] the derivatives are the total ones (as unchecked, bit for bit: the checked and total
    /// muscle derivatives are one computation) and the first invalid muscle's error is returned beside them.
    fn monolithic_rhs_validity(
        &self,
        y: &[f64; NXM],
        excitation: &[f64; N_MUSCLES],
        validity: Validity,
    ) -> Result<([f64; NXM], Option<ModelError>), ModelError> {
        let mut invalid = None;
        let mut x = [0.0; NX];
        x.copy_from_slice(&y[..NX]);
        let (q, u) = split(&x);
        // sin/cos of q once, for the muscle paths and the skeleton
        let trig = eom::trig(&q);
        let poses = SegmentPoses::from_trig(&q, &trig, &self.lengths);
        let (l, g) = self.geometry(&poses, |_| true);
        let mut dy = [0.0; NXM];
        let mut f_t = [0.0; N_MUSCLES];
        for k in 0..N_MUSCLES {
            let s = Self::muscle_state(y, k, l[k]);
            let v: f64 = g[k].iter().zip(&u).map(|(a, b)| a * b).sum();
            let inputs = MuscleInputs { u: excitation[k], l_mt: l[k], v_mt: v };
            let d = match validity {
                Validity::Strict => self.actuators[k]
                    .derivatives(&s, &inputs)
                    .map_err(|error| ModelError::Muscle { muscle: self.geometry[k].name, error })?,
                Validity::Total => self.actuators[k].derivatives_total(&s, &inputs),
                Validity::Record => match self.actuators[k].derivatives(&s, &inputs) {
                    Ok(d) => d,
                    Err(error) => {
                        invalid.get_or_insert(ModelError::Muscle { muscle: self.geometry[k].name, error });
                        self.actuators[k].derivatives_total(&s, &inputs)
                    }
                },
            };
            dy[NX + k] = d.da;
            dy[NX + N_MUSCLES + k] = d.df_t;
            f_t[k] = s.f_t.max(0.0);
        }
        let udot = self.skeleton.accelerations_trig(&x, &trig, &Self::q_from_gradients(&g, &f_t))?;
        dy[..NQ].copy_from_slice(&u);
        dy[NQ..NX].copy_from_slice(&udot);
        Ok((dy, invalid))
    }

    /// Right-hand side of the monolithic model at a physical state (validated).
    pub fn monolithic_derivatives(&self, y: &[f64; NXM], excitation: &[f64; N_MUSCLES]) -> Result<[f64; NXM], ModelError> {
        self.monolithic_rhs(y, excitation, true)
    }

    /// Monolithic form: advance `y` from `t` to `t + h` with the excitations held (first trial
    /// step the whole interval; [`GaitModel::advance_monolithic_hinted`] carries it over).
    pub fn advance_monolithic(&self, y: &mut [f64; NXM], t: f64, h: f64, excitation: &[f64; N_MUSCLES]) -> Result<(), ModelError> {
        self.advance_monolithic_hinted(y, t, h, excitation, &mut 0.0)
    }

    /// As [`GaitModel::advance_monolithic`] with the integrator's step-size hint `h_hint`
    /// ([`crate::ode::integrate_hinted`]): part of the simulation's state, updated on success.
    pub fn advance_monolithic_hinted(
        &self,
        y: &mut [f64; NXM],
        t: f64,
        h: f64,
        excitation: &[f64; N_MUSCLES],
        h_hint: &mut f64,
    ) -> Result<(), ModelError> {
        self.advance_monolithic_interpolated(y, t, h, excitation, &[0.0; N_MUSCLES], h_hint)
    }

    /// As [`GaitModel::advance_monolithic_hinted`] with excitations that change over the step at the
    /// rates `de` (1/s): u(t) = clamp(u + de (t - t_start), 0, 1) ([`interpolated_excitations`]).
    /// Zero rates are the held excitations, bit for bit.
    pub fn advance_monolithic_interpolated(
        &self,
        y: &mut [f64; NXM],
        t: f64,
        h: f64,
        excitation: &[f64; N_MUSCLES],
        de: &[f64; N_MUSCLES],
        h_hint: &mut f64,
    ) -> Result<(), ModelError> {
        let (e0, de0, t0) = (*excitation, *de, t);
        let ode = Fallible::new(|t: f64, y: &[f64; NXM]| self.monolithic_rhs(y, &interpolated_excitations(&e0, &de0, t - t0), false));
        let mut z = *y;
        let mut hint = *h_hint;
        let r = integrate_hinted(&ode, t, t + h, &mut z, &self.ode, &mut hint);
        ode.outcome(r, ModelError::Integration)?;
        Self::clamp_tendon_forces(&mut z);
        self.monolithic_derivatives(&z, &interpolated_excitations(excitation, de, h))?;
        *y = z;
        *h_hint = hint;
        Ok(())
    }

    /// As [`GaitModel::advance_monolithic_interpolated`] with the integrator `self.solver`: Dopri5 is that
    /// function, bit for bit (its hint `mem.h_hint`); RKC keeps its memory in `mem.rkc`. Returns the
    /// integrator's statistics (right-hand sides, steps; for Dopri5 none: zeros).
    pub fn advance_monolithic_with(
        &self,
        y: &mut [f64; NXM],
        t: f64,
        h: f64,
        excitation: &[f64; N_MUSCLES],
        de: &[f64; N_MUSCLES],
        mem: &mut StepMemory,
    ) -> Result<OdeStats, ModelError> {
        if self.solver == MonolithicSolver::Dopri5 {
            return self.advance_monolithic_interpolated(y, t, h, excitation, de, &mut mem.h_hint).map(|_| OdeStats::default());
        }
        let (e0, de0, t0) = (*excitation, *de, t);
        let t_end = t + h;
        let near_end = 4.0 * f64::EPSILON * t_end.abs().max(1.0);
        // The evaluation at the end point (the last accepted step's f(t + h, y_new)) also records whether its
        // state is valid (tendon rupture, a path too short: the checked muscle derivatives, the same numbers),
        // so that the accepted end state needs no further checked right-hand side when it is that state.
        let last_valid: RefCell<Option<[f64; NXM]>> = RefCell::new(None);
        let ode = Fallible::new(|t: f64, y: &[f64; NXM]| {
            let e = interpolated_excitations(&e0, &de0, t - t0);
            if (t - t_end).abs() > near_end {
                return self.monolithic_rhs(y, &e, false);
            }
            let r = self.monolithic_rhs_validity(y, &e, Validity::Record);
            *last_valid.borrow_mut() = matches!(r, Ok((_, None))).then_some(*y);
            r.map(|(dy, _)| dy)
        });
        // f(t, y) from the last step's end, if it ended in this state: only the activation rates depend on the
        // excitations (the tendon-force rates on the activation, the skeleton on neither), and f on t only through
        // them, so they alone are recomputed at this step's excitations, as the muscle computes them (u and a
        // clamped to [0, 1]).
        let f0 = mem.rkc.f_at(y).filter(|_| self.actuators.iter().all(|m| m.params().contraction == Contraction::Massless)).map(|mut f| {
            let e = interpolated_excitations(&e0, &de0, 0.0);
            for k in 0..N_MUSCLES {
                let p = self.actuators[k].params();
                f[NX + k] = activation_rate(e[k].clamp(0.0, 1.0), y[NX + k].clamp(0.0, 1.0), p.tau_act, p.beta);
            }
            f
        });
        let mut z = *y;
        let mut rkc = mem.rkc.clone();
        let r = integrate_rkc_from(&ode, t, t + h, &mut z, f0, &self.ode, &mut rkc);
        let stats = ode.outcome(r, ModelError::Integration)?;
        Self::clamp_tendon_forces(&mut z);
        // The end state is checked as advance_monolithic_interpolated checks it, unless the recorded evaluation
        // was at this state bit for bit (no tendon force clamped) and valid, and the end excitations are in
        // [0, 1] (the muscles' only check on u; the recorded one may have used them rounded differently): then
        // that check would pass (its skeleton part did: the evaluation returned).
        let e_end = interpolated_excitations(excitation, de, h);
        let recorded = last_valid.into_inner().is_some_and(|yl| yl.iter().zip(&z).all(|(a, b)| a.to_bits() == b.to_bits()));
        if !(recorded && e_end.iter().all(|u| (0.0..=1.0).contains(u))) {
            self.monolithic_derivatives(&z, &e_end)?;
        }
        *y = z;
        mem.rkc = rkc;
        Ok(stats)
    }

    /// The monolithic state at skeleton state `x` with every musculotendon in static equilibrium
    /// with its path at activation `a[k]` (the chapter found these by running to a steady state;
    /// here they are solved directly).
    pub fn monolithic_state(&self, x: &[f64; NX], excitation: &[f64; N_MUSCLES], a: &[f64; N_MUSCLES]) -> Result<[f64; NXM], ModelError> {
        let (q, u) = split(x);
        let (l, v) = self.paths(&self.poses(&q), &u);
        let mut y = [0.0; NXM];
        y[..NX].copy_from_slice(x);
        for k in 0..N_MUSCLES {
            let inputs = MuscleInputs { u: excitation[k], l_mt: l[k], v_mt: v[k] };
            let s = self.actuators[k]
                .equilibrium(a[k], &inputs)
                .map_err(|error| ModelError::Muscle { muscle: self.geometry[k].name, error })?;
            y[NX + k] = s.a;
            y[NX + N_MUSCLES + k] = s.f_t;
        }
        self.monolithic_derivatives(&y, excitation)?;
        Ok(y)
    }

    /// Right-hand side of the skeleton form at a physical state under tendon forces `f_t`
    /// (validated): [u, du/dt], what its integrator sees.
    pub fn skeleton_derivatives(&self, x: &[f64; NX], f_t: &[f64; N_MUSCLES]) -> Result<[f64; NX], ModelError> {
        self.check_tendon_forces(f_t)?;
        let (q, u) = split(x);
        let udot = self.skeleton.accelerations(x, &self.muscle_q(&self.poses(&q), f_t))?;
        Ok(join(&u, &udot))
    }

    /// The outputs at skeleton state `x` under tendon forces `f_t`.
    pub fn report(&self, x: &[f64; NX], f_t: &[f64; N_MUSCLES]) -> Result<Report, ModelError> {
        self.check_tendon_forces(f_t)?;
        let (q, u) = split(x);
        let poses = self.poses(&q);
        let evaluation = self.skeleton.evaluate(x, &self.muscle_q(&poses, f_t))?;
        let (l_mt, v_mt) = self.paths(&poses, &u);
        let tibia = self.tibia_loads(&q, &poses, &evaluation, f_t);
        Ok(Report { evaluation, joint_angles: joint_angles(&q), l_mt, v_mt, tendon_force: *f_t, tibia })
    }

    /// The stance tibia's loads in the tibia frame (see the module docs): the skeleton's joint
    /// reaction forces (muscles acting as joint torques, the chapter's case), the passive (ligament)
    /// joint moments at the knee and the ankle, and the forces of the muscles attached to the tibia
    /// (soleus, vasti) at their attachments. Muscles that span the tibia without attaching to it
    /// (the gastrocnemius) are not loads of the bone in the chapter's analysis; their torques on the
    /// shank segment are left to the stress analysis' residual (its distributed load), so that the
    /// NM case (muscles left out) holds no muscle effect at all.
    fn tibia_loads(&self, q: &[f64; NQ], poses: &SegmentPoses, e: &Evaluation, f_t: &[f64; N_MUSCLES]) -> TibiaLoads {
        let p = &self.skeleton.p;
        let pos = eom::point_positions(p, q);
        let r = eom::segment_rotations(q)[eom::ST_SHANK]; // columns s1 (knee→ankle), s2 (= n2, medial), s3 (anterior)
        let col = |c: usize| [r[0][c], r[1][c], r[2][c]];
        let (zeta, eta, xi) = (col(0), col(2), [-r[0][1], -r[1][1], -r[2][1]]);
        let knee = pos[eom::STANCE_KNEE];
        let frame = TibiaFrame::from_axes(knee, zeta, eta, xi, p.st_shank_len);
        let to_tibia = |v: [f64; 3]| frame.vector(v).to_array();
        let point = |x: [f64; 3]| frame.point(x).to_array();
        // A passive moment M (positive increasing the joint angle, conjugate to q2 for both the
        // stance knee and the stance ankle) acts on the shank as the couple M n2.
        let n2 = [0.0, 1.0, 0.0];
        let scaled = |a: f64, v: [f64; 3]| [a * v[0], a * v[1], a * v[2]];
        let m_knee = scaled(e.loads.passive[J_ST_KNEE], n2);
        let m_ankle = scaled(e.loads.passive[J_ST_ANKLE], n2);
        let mut t = TibiaLoads {
            knee_force: to_tibia(e.knee_force_on_shank),
            knee_moment: to_tibia(m_knee),
            ankle_force: to_tibia(e.ankle_force_on_shank),
            ankle_moment: to_tibia(m_ankle),
            orientation: [[zeta[0], eta[0], xi[0]], [zeta[1], eta[1], xi[1]], [zeta[2], eta[2], xi[2]]],
            ..TibiaLoads::default()
        };
        for (slot, a) in self.tibia_attachments.iter().enumerate() {
            let m = &self.geometry[a.muscle];
            let pa = poses.point(Frame::StanceShank, a.at);
            let pb = poses.point(m.path[a.toward].frame, m.path[a.toward].local);
            let d = sub(pb, pa);
            let n = norm(d).max(1e-12);
            let f = f_t[a.muscle];
            t.muscle_force[slot] = to_tibia([f * d[0] / n, f * d[1] / n, f * d[2] / n]);
            t.muscle_point[slot] = point(pa);
        }
        // Per stance muscle: its torques on the shank in the skeleton (couples at the knee and the
        // ankle), its force on the tibia where attached, and its pull on the stance foot.
        let ankle = pos[eom::STANCE_ANKLE];
        let (mut knee_torque, mut ankle_torque) = ([0.0; 3], [0.0; 3]);
        let (mut on_foot, mut on_tibia, mut knee_couple) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        // moments of the muscles' pulls on the foot about the ankle, of their forces on the tibia about the shank's COM
        let (mut foot_muscle_moment, mut tibia_about_com) = ([0.0; 3], [0.0; 3]);
        let com_shank = pos[eom::SEGMENT_COM[eom::ST_SHANK]];
        for (k, m) in self.geometry.iter().enumerate() {
            if m.leg != Leg::Stance || f_t[k] == 0.0 {
                continue;
            }
            let mut torque = [0.0; 3]; // moment about the knee centre of the muscle's couples on the shank
            for jm in m.joint_moments(poses, f_t[k]) {
                match jm.joint {
                    Joint::StanceKnee => {
                        knee_torque = add(knee_torque, jm.moment_on_distal);
                        torque = add(torque, jm.moment_on_distal);
                    }
                    Joint::StanceAnkle => {
                        ankle_torque = sub(ankle_torque, jm.moment_on_distal);
                        torque = sub(torque, jm.moment_on_distal);
                    }
                    _ => {}
                }
            }
            let x = m.points(poses);
            let mut foot = [0.0; 3];
            for j in (0..x.len() - 1).filter(|&j| Some(j) != m.knee_break) {
                let (fa, fb) = (m.path[j].frame, m.path[j + 1].frame);
                let (at, to) = match (fa == Frame::StanceFoot, fb == Frame::StanceFoot) {
                    (true, false) => (x[j], x[j + 1]),
                    (false, true) => (x[j + 1], x[j]),
                    _ => continue,
                };
                let d = sub(to, at);
                let f = scale(f_t[k] / norm(d).max(1e-12), d);
                foot = add(foot, f);
                foot_muscle_moment = add(foot_muscle_moment, cross(sub(at, ankle), f));
            }
            // the force on the tibia at its attachment and the moment about the knee it gives
            let mut tibia = [0.0; 3];
            let mut tibia_moment = [0.0; 3];
            if let Some(a) = self.tibia_attachments.iter().find(|a| a.muscle == k) {
                let pa = poses.point(Frame::StanceShank, a.at);
                let pb = poses.point(m.path[a.toward].frame, m.path[a.toward].local);
                let d = sub(pb, pa);
                tibia = scale(f_t[k] / norm(d).max(1e-12), d);
                tibia_moment = cross(sub(pa, knee), tibia);
                tibia_about_com = add(tibia_about_com, cross(sub(pa, com_shank), tibia));
            }
            // the couple at the knee that makes this muscle's loads on the shank (its force, the foot's
            // push at the ankle, the knee's at the knee) have the moment of its skeleton torques
            let explicit = add(tibia_moment, cross(sub(ankle, knee), foot));
            knee_couple = add(knee_couple, sub(torque, explicit));
            on_foot = add(on_foot, foot);
            on_tibia = add(on_tibia, tibia);
        }
        // The hinges carry what is off their axis n2: the stance foot's free body about the ankle gives
        // the ankle's constraint moment (for the muscles as forces on the foot, or as couples), the
        // shank's free body the knee's.
        let perp = |v: [f64; 3]| sub(v, scale(v[1], n2));
        let foot_net = e.stance_foot_net_force;
        let com_f = pos[eom::SEGMENT_COM[eom::ST_FOOT]];
        let about_ankle = |x: [f64; 3], f: [f64; 3]| cross(sub(x, ankle), f);
        let ground = add(about_ankle(pos[eom::STANCE_HEEL], e.loads.stance_heel_force), about_ankle(pos[eom::STANCE_TOE], e.toe_force));
        // on the foot: its net force's moment = ground + muscles + constraint (+ I α n2, on the axis)
        let ankle_hinge_on_foot = |muscles: [f64; 3]| perp(sub(about_ankle(com_f, foot_net), add(ground, muscles)));
        let contact_ankle_moment = sub(m_ankle, ankle_hinge_on_foot(foot_muscle_moment));
        let net_ankle_moment = sub(add(m_ankle, ankle_torque), ankle_hinge_on_foot(scale(-1.0, ankle_torque)));
        let about_com = |x: [f64; 3], f: [f64; 3]| cross(sub(x, com_shank), f);
        let knee_hinge = |knee_f: [f64; 3], ankle_f: [f64; 3], couples: [f64; 3], attached: [f64; 3]| {
            scale(-1.0, perp(add(add(about_com(knee, knee_f), about_com(ankle, ankle_f)), add(couples, attached))))
        };
        let contact_knee_force = sub(e.knee_force_on_shank, add(on_tibia, on_foot));
        let contact_ankle_force = add(e.ankle_force_on_shank, on_foot);
        let contact_knee_couple = add(m_knee, knee_couple);
        let contact_knee_moment = add(
            contact_knee_couple,
            knee_hinge(contact_knee_force, contact_ankle_force, add(contact_knee_couple, contact_ankle_moment), tibia_about_com),
        );
        let net_knee_couple = add(m_knee, knee_torque);
        let net_knee_moment = add(
            net_knee_couple,
            knee_hinge(e.knee_force_on_shank, e.ankle_force_on_shank, add(net_knee_couple, net_ankle_moment), [0.0; 3]),
        );
        t.contact = JointLoads {
            knee_force: to_tibia(contact_knee_force),
            knee_moment: to_tibia(contact_knee_moment),
            ankle_force: to_tibia(contact_ankle_force),
            ankle_moment: to_tibia(contact_ankle_moment),
        };
        t.net = JointLoads {
            knee_force: t.knee_force,
            knee_moment: to_tibia(net_knee_moment),
            ankle_force: t.ankle_force,
            ankle_moment: to_tibia(net_ankle_moment),
        };
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::skeleton::{initial_state_14pct, SkeletonOde, SkeletonRhs};
    use crate::muscle::steady_activation;

    fn excitations() -> [f64; N_MUSCLES] {
        [0.05; N_MUSCLES]
    }

    #[test]
    fn the_tibia_muscles_are_the_stance_soleus_and_vasti() {
        let m = GaitModel::new().unwrap();
        let names: Vec<_> = m.tibia_attachments.iter().map(|a| m.geometry[a.muscle].name).collect();
        assert!(names.contains(&"soleus") && names.contains(&"vasti"), "{names:?}");
        assert!(m.tibia_attachments.iter().all(|a| m.geometry[a.muscle].leg == Leg::Stance));
    }

    #[test]
    fn skeleton_form_without_muscle_force_is_the_bare_skeleton() {
        let m = GaitModel::new().unwrap();
        let x0 = initial_state_14pct();
        let mut a = x0;
        m.advance_skeleton(&mut a, 0.0, 0.01, &[0.0; N_MUSCLES]).unwrap();
        let ode = SkeletonOde::new(SkeletonRhs::new(&m.skeleton, [0.0; NQ]));
        let mut b = x0;
        integrate(&ode, 0.0, 0.01, &mut b, &m.ode).unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn monolithic_start_is_a_muscle_equilibrium_and_runs() {
        let m = GaitModel::new().unwrap();
        let x0 = initial_state_14pct();
        let e = excitations();
        let a: [f64; N_MUSCLES] = std::array::from_fn(|k| {
            let p = m.actuators[k].params();
            steady_activation(e[k], p.beta)
        });
        let mut y = m.monolithic_state(&x0, &e, &a).unwrap();
        let d = m.monolithic_derivatives(&y, &e).unwrap();
        // Activation at its steady state, tendon forces in equilibrium with the fibres (the
        // path speeds of the start are taken up by the fibres: dF_t/dt ~ 0).
        for k in 0..N_MUSCLES {
            assert!(d[NX + k].abs() < 1e-9, "da/dt of {} = {}", m.geometry[k].name, d[NX + k]);
            let p = m.actuators[k].params();
            assert!(d[NX + N_MUSCLES + k].abs() < 1e-3 * p.f0 / p.tau_c, "dF_t/dt of {} = {}", m.geometry[k].name, d[NX + N_MUSCLES + k]);
        }
        let mut t = 0.0;
        for _ in 0..50 {
            m.advance_monolithic(&mut y, t, 2e-3, &e).unwrap();
            t += 2e-3;
        }
        assert!(y.iter().all(|v| v.is_finite()));
    }

    #[test]
    fn tibia_loads_with_no_muscle_force() {
        let m = GaitModel::new().unwrap();
        // The start turned heel-down about the pinned toe by 0.02 rad: the stance heel 4.2 mm in
        // the ground, its spring carrying ~0.85 BW (at the start itself, heel on the surface and no
        // muscle force, the passive body falls and the tibia carries almost nothing).
        let mut x0 = initial_state_14pct();
        for i in [0, 1, 2, 4, 5, 6, 7] {
            x0[i] -= 0.02;
        }
        let r = m.report(&x0, &[0.0; N_MUSCLES]).unwrap();
        assert!(r.tibia.muscle_force.iter().all(|f| *f == [0.0; 3]));
        // the stance knee and ankle are sagittal: their couples are about xi only
        assert!(r.tibia.knee_moment[0].abs() < 1e-12 && r.tibia.knee_moment[1].abs() < 1e-12);
        let o = r.tibia.orientation;
        for c in 0..3 {
            let n: f64 = (0..3).map(|i| o[i][c] * o[i][c]).sum();
            assert!((n - 1.0).abs() < 1e-12);
        }
        // The joint forces carry about body weight through the stance tibia.
        let axial = r.tibia.knee_force[0];
        assert!(axial > 300.0 && axial < 1500.0, "axial knee force on the tibia {axial} N");
    }

    /// The shank's free body under each reading of the joint loads (tibia frame): the net force and the net
    /// moment about its centre of mass of the loads and its weight, less m a and I_yy α (the stance shank
    /// turns about n2 only, a principal axis), i.e. what is left unbalanced.
    fn shank_imbalance(m: &GaitModel, x: &[f64; NX], r: &Report, joints: &JointLoads, muscles: bool) -> ([f64; 3], [f64; 3]) {
        let p = &m.skeleton.p;
        let (q, u) = split(x);
        let t = eom::trig(&q);
        let k = eom::SEGMENT_COM[eom::ST_SHANK];
        let jac = eom::point_jacobians_trig(p, &t);
        let bias = eom::point_accel_bias_trig(p, &t, &u);
        let pos = eom::point_positions(p, &q);
        let acc: [f64; 3] = std::array::from_fn(|i| (0..NQ).map(|j| jac[k][i][j] * r.evaluation.udot[j]).sum::<f64>() + bias[k][i]);
        let o = r.tibia.orientation;
        let to_tibia = |v: [f64; 3]| -> [f64; 3] { std::array::from_fn(|c| (0..3).map(|i| o[i][c] * v[i]).sum()) };
        let com = to_tibia(sub(pos[k], pos[eom::STANCE_KNEE]));
        let ankle = to_tibia(sub(pos[eom::STANCE_ANKLE], pos[eom::STANCE_KNEE]));
        let weight = to_tibia([0.0, 0.0, -p.st_shank_m * p.g]);
        let mut f = add(add(joints.knee_force, joints.ankle_force), weight);
        let mut mo = add(joints.knee_moment, joints.ankle_moment);
        mo = add(mo, add(cross(sub([0.0; 3], com), joints.knee_force), cross(sub(ankle, com), joints.ankle_force)));
        if muscles {
            for s in 0..N_TIBIA_MUSCLES {
                f = add(f, r.tibia.muscle_force[s]);
                mo = add(mo, cross(sub(r.tibia.muscle_point[s], com), r.tibia.muscle_force[s]));
            }
        }
        let alpha = to_tibia([0.0, r.evaluation.udot[1], 0.0]); // ω of the stance shank = q2' n2
        (sub(f, scale(p.st_shank_m, to_tibia(acc))), sub(mo, scale(p.st_shank_iyy, alpha)))
    }

    #[test]
    fn contact_and_net_joint_loads_balance_the_shank() {
        let m = GaitModel::new().unwrap();
        let x0 = initial_state_14pct();
        let mut worst_chapter: f64 = 0.0;
        for (s, level) in [(0.0, 1.0), (0.1, 0.5), (-0.15, 2.0), (0.05, 0.2)] {
            let mut x = x0;
            for i in 0..NQ {
                x[i] += s * (i as f64 - 3.5) / 10.0;
                x[NQ + i] += s * (1.0 + i as f64);
            }
            // every stance muscle pulling, soleus and vasti (attached), gastrocnemius (not) among them
            let f_t: [f64; N_MUSCLES] = std::array::from_fn(|k| level * 150.0 * (k + 2) as f64);
            let r = m.report(&x, &f_t).unwrap();
            let scale_f = f_t.iter().sum::<f64>();
            // muscles as forces at contact, and muscles as net joint moments: both balance (round-off). The
            // checks that can fail are the force and the sagittal moment (about n2): the off-axis moment is the
            // knee hinge's by construction
            for (what, joints, muscles) in [("contact", r.tibia.contact, true), ("net", r.tibia.net, false)] {
                let (df, dm) = shank_imbalance(&m, &x, &r, &joints, muscles);
                assert!(norm(df) < 1e-9 * scale_f && norm(dm) < 1e-9 * scale_f, "{what} at s = {s}: {df:?} N, {dm:?} N m");
            }
            // the forces balance in the chapter's reading too, its moments do not: the muscles' torques are missing
            let chapter = JointLoads {
                knee_force: r.tibia.knee_force,
                knee_moment: r.tibia.knee_moment,
                ankle_force: r.tibia.ankle_force,
                ankle_moment: r.tibia.ankle_moment,
            };
            let (df, dm) = shank_imbalance(&m, &x, &r, &chapter, false);
            assert!(norm(df) < 1e-9 * scale_f, "chapter forces at s = {s}: {df:?}");
            worst_chapter = worst_chapter.max(norm(dm));
        }
        assert!(worst_chapter > 10.0, "the chapter's reading unbalanced by {worst_chapter} N m only");
    }

    /// The contact reading muscle by muscle, where the balance above cannot tell: the soleus alone (a straight line
    /// from the tibia to the calcaneus, no knee model) pulls the tibia and the foot equally and oppositely, so the
    /// ankle contact gains minus its force on the tibia, the knee force stays the reaction force, and no couple is
    /// left at the knee; and the stance foot's own free body (the contact force from the tibia, the ground, the
    /// soleus' pull, its weight) balances its m a.
    #[test]
    fn the_soleus_alone_loads_the_contact_as_a_straight_line() {
        let m = GaitModel::new().unwrap();
        let soleus = m.geometry.iter().position(|g| g.name == "soleus" && g.leg == Leg::Stance).unwrap();
        let slot = m.tibia_attachments.iter().position(|a| a.muscle == soleus).unwrap();
        let p = &m.skeleton.p;
        for s in [0.0, 0.1, -0.15] {
            let mut x = initial_state_14pct();
            for i in 0..NQ {
                x[i] += s * (i as f64 - 3.5) / 10.0;
                x[NQ + i] += s * (1.0 + i as f64);
            }
            let mut f_t = [0.0; N_MUSCLES];
            f_t[soleus] = 2000.0;
            let r = m.report(&x, &f_t).unwrap();
            let (c, t) = (r.tibia.contact, r.tibia);
            let f_sol = t.muscle_force[slot];
            assert!(norm(f_sol) > 1999.0, "{f_sol:?}");
            let tol = 1e-9 * 2000.0;
            assert!(norm(sub(sub(c.ankle_force, t.ankle_force), scale(-1.0, f_sol))) < tol, "ankle {:?}", c.ankle_force);
            assert!(norm(sub(c.knee_force, t.knee_force)) < tol, "knee {:?} vs {:?}", c.knee_force, t.knee_force);
            // the knee moment is the passive one and the hinge's off-axis part: nothing about the knee axis xi
            assert!((c.knee_moment[2] - t.knee_moment[2]).abs() < 1e-9 * 2000.0, "{:?} vs {:?}", c.knee_moment, t.knee_moment);
            // the foot: from the tibia -contact, the soleus -f_sol, the ground and gravity give m a
            let (q, u) = split(&x);
            let tr = eom::trig(&q);
            let k = eom::SEGMENT_COM[eom::ST_FOOT];
            let jac = eom::point_jacobians_trig(p, &tr);
            let bias = eom::point_accel_bias_trig(p, &tr, &u);
            let o = t.orientation;
            let to_global = |v: [f64; 3]| -> [f64; 3] { std::array::from_fn(|i| (0..3).map(|c| o[i][c] * v[c]).sum()) };
            let e = &r.evaluation;
            let ground = add(e.toe_force, e.loads.stance_heel_force);
            let loads = add(add(scale(-1.0, to_global(c.ankle_force)), scale(-1.0, to_global(f_sol))), ground);
            for i in 0..3 {
                let a: f64 = (0..NQ).map(|j| jac[k][i][j] * e.udot[j]).sum::<f64>() + bias[k][i];
                let weight = if i == 2 { -p.st_foot_m * p.g } else { 0.0 };
                assert!((loads[i] + weight - p.st_foot_m * a).abs() < 1e-9 * 2000.0, "foot {i}: {loads:?}");
            }
        }
    }

    #[test]
    fn the_hot_path_geometry_is_the_reported_one() {
        let m = GaitModel::new().unwrap();
        let x0 = initial_state_14pct();
        let f_t: [f64; N_MUSCLES] = std::array::from_fn(|k| 100.0 * (k + 1) as f64);
        for s in [0.0, 0.3, -0.2] {
            let mut x = x0;
            for i in 0..NX {
                x[i] += s * (0.1 + 0.05 * i as f64).sin();
            }
            let (q, u) = split(&x);
            let poses = m.poses(&q);
            let (l0, v0) = m.paths(&poses, &u);
            let (l, g) = m.geometry(&poses, |_| true);
            for k in 0..N_MUSCLES {
                let v: f64 = g[k].iter().zip(&u).map(|(a, b)| a * b).sum();
                assert_eq!(l[k], l0[k], "{}", m.geometry[k].name);
                assert!((v - v0[k]).abs() < 1e-12 * (1.0 + v0[k].abs()), "{}: {v} vs {}", m.geometry[k].name, v0[k]);
            }
            let (q0, q1) = (m.muscle_q(&poses, &f_t), GaitModel::q_from_gradients(&g, &f_t));
            for i in 0..NQ {
                assert!((q0[i] - q1[i]).abs() < 1e-9 * (1.0 + q0[i].abs()), "Q[{i}]: {} vs {}", q0[i], q1[i]);
            }
        }
    }

    /// Zero input rates are the held inputs, bit for bit, in both forms (the FMU's results without
    /// input derivatives must not change); rates that would take a force below zero within the step
    /// keep it at zero there, and one that ends beyond the doubles is refused.
    #[test]
    fn zero_input_rates_are_the_held_inputs_exactly() {
        let m = GaitModel::new().unwrap();
        let x0 = initial_state_14pct();
        let f: [f64; N_MUSCLES] = std::array::from_fn(|k| 50.0 * (k + 1) as f64);
        let (mut a, mut b, mut ha, mut hb) = (x0, x0, 0.0, 0.0);
        for i in 0..5 {
            let t = i as f64 * 1e-3;
            m.advance_skeleton_hinted(&mut a, t, 1e-3, &f, &mut ha).unwrap();
            m.advance_skeleton_interpolated(&mut b, t, 1e-3, &f, &[0.0; N_MUSCLES], &mut hb).unwrap();
            assert_eq!((a, ha), (b, hb), "skeleton, step {i}");
        }
        let e = excitations();
        let act: [f64; N_MUSCLES] = std::array::from_fn(|k| {
            let p = m.actuators[k].params();
            steady_activation(e[k], p.beta)
        });
        let y0 = m.monolithic_state(&x0, &e, &act).unwrap();
        let (mut a, mut b, mut ha, mut hb) = (y0, y0, 0.0, 0.0);
        for i in 0..5 {
            let t = i as f64 * 1e-3;
            m.advance_monolithic_hinted(&mut a, t, 1e-3, &e, &mut ha).unwrap();
            m.advance_monolithic_interpolated(&mut b, t, 1e-3, &e, &[0.0; N_MUSCLES], &mut hb).unwrap();
            assert_eq!((a, ha), (b, hb), "monolithic, step {i}");
        }
        assert_eq!(interpolated_forces(&[1.0; N_MUSCLES], &[-2000.0; N_MUSCLES], 1e-3), [0.0; N_MUSCLES]);
        assert_eq!(interpolated_excitations(&[0.5; N_MUSCLES], &[1000.0; N_MUSCLES], 1e-3), [1.0; N_MUSCLES]);
        let mut x = x0;
        let r = m.advance_skeleton_interpolated(&mut x, 0.0, 10.0, &f, &[f64::MAX; N_MUSCLES], &mut 0.0);
        assert!(matches!(r, Err(ModelError::BadTendonForce { .. })), "{r:?}");
        assert_eq!(x, x0);
    }

    /// A step with tendon forces that change linearly over it, against the same forces followed at a
    /// hundredth of the step: far closer than the step with the forces held at their start values
    /// (measured largest state error: held 0.14, with rates 4.4e-6, rad and rad/s).
    #[test]
    fn force_rates_make_a_step_follow_its_inputs() {
        let m = GaitModel::new().unwrap();
        let x0 = initial_state_14pct();
        let f: [f64; N_MUSCLES] = std::array::from_fn(|k| 100.0 + 20.0 * k as f64);
        let df: [f64; N_MUSCLES] = std::array::from_fn(|k| if k % 2 == 0 { 2e4 } else { -1e4 });
        let h = 4e-3;
        let mut fine = x0;
        for i in 0..100 {
            let tau = i as f64 * h / 100.0;
            m.advance_skeleton_interpolated(&mut fine, tau, h / 100.0, &interpolated_forces(&f, &df, tau), &df, &mut 0.0).unwrap();
        }
        let (mut held, mut ramp) = (x0, x0);
        m.advance_skeleton(&mut held, 0.0, h, &f).unwrap();
        m.advance_skeleton_interpolated(&mut ramp, 0.0, h, &f, &df, &mut 0.0).unwrap();
        let err = |x: &[f64; NX]| (0..NX).map(|i| (x[i] - fine[i]).abs()).fold(0.0, f64::max);
        eprintln!("state error of one 4 ms step: held {:.3e}, with rates {:.3e}", err(&held), err(&ramp));
        assert!(err(&ramp) < 1e-3 * err(&held), "{} vs {}", err(&ramp), err(&held));
    }

    /// RKC on the monolithic model (constant excitation 0.1 from the 14 % state, 1 ms steps, 0.1 s) against a
    /// converged Dopri5 run (rtol 1e-11, the same steps): its error falls as rtol falls and is small at the
    /// FMU's default; with `solver = Dopri5` the new entry point is the old one bit for bit. Measured max |Δq|,
    /// |Δu| of the end state (rad, rad/s) and right-hand sides per 1 ms step: 4.3e-4 (6.1) at rtol 1e-2, 5.0e-4
    /// (4.8) at 1e-3, 2.9e-4 (5.3) at 1e-4, 5.5e-4 (8.2) at 1e-5, 1.4e-4 (14) at 1e-6, 2.7e-5 (27) at 1e-7,
    /// 5.8e-6 (55) at 1e-8: down to ~1e-5 the 1 ms step and the stiffness, not rtol, set RKC's steps (the
    /// error does not follow rtol there), below it the method's second order makes tight tolerances dear.
    #[test]
    fn rkc_converges_to_the_dopri5_reference_on_the_monolithic_model() {
        let (h, n) = (1e-3, 100);
        let e = [0.1; N_MUSCLES];
        let run = |solver: MonolithicSolver, rtol: f64| -> ([f64; NXM], usize) {
            let mut m = GaitModel::new().unwrap();
            m.set_rtol(rtol);
            m.solver = solver;
            let a: [f64; N_MUSCLES] = std::array::from_fn(|k| steady_activation(e[k], m.actuators[k].params().beta));
            let mut y = m.monolithic_state(&initial_state_14pct(), &e, &a).unwrap();
            let (mut mem, mut rhs) = (StepMemory::default(), 0);
            for i in 0..n {
                rhs += m.advance_monolithic_with(&mut y, i as f64 * h, h, &e, &[0.0; N_MUSCLES], &mut mem).unwrap().f_evals;
            }
            (y, rhs)
        };
        let (r, _) = run(MonolithicSolver::Dopri5, 1e-11);
        let err = |y: &[f64; NXM]| (0..NX).map(|i| (y[i] - r[i]).abs()).fold(0.0, f64::max);
        let mut last = f64::INFINITY;
        for rtol in [1e-2, 1e-6, 1e-8] {
            let (y, rhs) = run(MonolithicSolver::Rkc, rtol);
            let e = err(&y);
            eprintln!("RKC rtol {rtol:e}: max |dq|, |du| {e:.2e} after 0.1 s, {:.1} right-hand sides per step", rhs as f64 / n as f64);
            assert!(e < last && e < 1e-3, "rtol {rtol}: {e:e}");
            last = e;
        }
        // the default through the new entry point: the old path exactly
        let m = GaitModel::new().unwrap();
        let a: [f64; N_MUSCLES] = std::array::from_fn(|k| steady_activation(e[k], m.actuators[k].params().beta));
        let y0 = m.monolithic_state(&initial_state_14pct(), &e, &a).unwrap();
        let (mut y1, mut y2, mut hint, mut mem) = (y0, y0, 0.0, StepMemory::default());
        for i in 0..20 {
            m.advance_monolithic_interpolated(&mut y1, i as f64 * h, h, &e, &[0.0; N_MUSCLES], &mut hint).unwrap();
            m.advance_monolithic_with(&mut y2, i as f64 * h, h, &e, &[0.0; N_MUSCLES], &mut mem).unwrap();
            assert_eq!((y1, hint), (y2, mem.h_hint));
        }
    }

    /// RKC's first right-hand side of a step is the last step's end evaluation with the activation rates
    /// recomputed at the new excitations: the run is bit for bit the one that evaluates it afresh (the memory's
    /// end point cleared before each step), at one right-hand side fewer per step, under excitations and rates
    /// that change every step (so a stale activation rate, or a tendon-force rate that depended on u, would show).
    #[test]
    fn rkc_reuses_the_last_evaluation_bit_for_bit() {
        let h = 1e-3;
        let mut m = GaitModel::new().unwrap();
        m.set_rtol(1e-4);
        m.solver = MonolithicSolver::Rkc;
        let e_of = |i: usize| -> [f64; N_MUSCLES] { std::array::from_fn(|k| 0.05 + 0.04 * ((i + 3 * k) as f64 * 0.7).sin().abs()) };
        let de_of = |i: usize| -> [f64; N_MUSCLES] {
            std::array::from_fn(|k| if i.is_multiple_of(3) { 0.0 } else { 2.0 * ((i + k) as f64).cos() })
        };
        let a: [f64; N_MUSCLES] = std::array::from_fn(|k| steady_activation(e_of(0)[k], m.actuators[k].params().beta));
        let y0 = m.monolithic_state(&initial_state_14pct(), &e_of(0), &a).unwrap();
        let (mut y1, mut y2, mut mem1, mut mem2) = (y0, y0, StepMemory::default(), StepMemory::default());
        let (mut rhs1, mut rhs2) = (0, 0);
        for i in 0..60 {
            let (t, e, de) = (i as f64 * h, e_of(i), de_of(i));
            rhs1 += m.advance_monolithic_with(&mut y1, t, h, &e, &de, &mut mem1).unwrap().f_evals;
            mem2.rkc.y_end.clear();
            rhs2 += m.advance_monolithic_with(&mut y2, t, h, &e, &de, &mut mem2).unwrap().f_evals;
            assert_eq!(y1.map(f64::to_bits), y2.map(f64::to_bits), "step {i}");
            assert_eq!(mem1.rkc.rho.to_bits(), mem2.rkc.rho.to_bits());
        }
        assert_eq!(rhs1 + 59, rhs2); // the first step evaluates in both
    }

    #[test]
    fn negative_tendon_force_is_refused() {
        let m = GaitModel::new().unwrap();
        let mut x = initial_state_14pct();
        let mut f = [0.0; N_MUSCLES];
        f[3] = -1.0;
        assert!(matches!(m.advance_skeleton(&mut x, 0.0, 1e-3, &f), Err(ModelError::BadTendonForce { .. })));
    }

    /// The integrator's tolerance acts: results change with rtol and converge as it shrinks,
    /// against a run at rtol 1e-12 (10 ms communication steps, so the tolerance rather than the
    /// communication step bounds the integrator's steps; at 1 ms steps rtol above ~1e-5 makes no
    /// difference: one step per interval meets it). Measured errors in q and u after 0.1 s
    /// (skeleton, passive): 1.1e-5, 1.6e-7, 1.2e-9, 1.5e-11 at rtol 1e-4, 1e-6, 1e-8, 1e-10;
    /// with the old fixed atol 1e-8 they stopped at ~2e-8 from rtol 1e-8 on.
    #[test]
    fn rtol_acts_and_results_converge_as_it_shrinks() {
        let run = |rtol: f64, t_end: f64, mono: bool| -> Vec<f64> {
            let mut m = GaitModel::new().unwrap();
            m.set_rtol(rtol);
            let h = 0.01;
            let n = (t_end / h).round() as usize;
            if mono {
                let e = [0.1; N_MUSCLES];
                let a: [f64; N_MUSCLES] = std::array::from_fn(|k| {
                    let p = m.actuators[k].params();
                    steady_activation(e[k], p.beta)
                });
                let mut y = m.monolithic_state(&initial_state_14pct(), &e, &a).unwrap();
                let mut hint = 0.0;
                for i in 0..n {
                    m.advance_monolithic_hinted(&mut y, i as f64 * h, h, &e, &mut hint).unwrap();
                }
                y.to_vec()
            } else {
                let mut x = initial_state_14pct();
                let mut hint = 0.0;
                for i in 0..n {
                    m.advance_skeleton_hinted(&mut x, i as f64 * h, h, &[0.0; N_MUSCLES], &mut hint).unwrap();
                }
                x.to_vec()
            }
        };
        let err = |a: &[f64], b: &[f64]| (0..NX).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max);
        // skeleton form
        let r = run(1e-12, 0.1, false);
        let e: Vec<f64> = [1e-4, 1e-6, 1e-8, 1e-10].iter().map(|&rt| err(&run(rt, 0.1, false), &r)).collect();
        eprintln!("skeleton: errors {e:?}");
        assert!(e.windows(2).all(|w| w[1] < 0.1 * w[0]), "{e:?}");
        assert!(e[3] < 1e-9, "{e:?}");
        // monolithic form (shorter: its reference run is the slow one); measured 2.1e-2, 2.3e-4,
        // 5.2e-8 at rtol 1e-4, 1e-7, 1e-10
        let r = run(1e-12, 0.05, true);
        let e: Vec<f64> = [1e-4, 1e-7, 1e-10].iter().map(|&rt| err(&run(rt, 0.05, true), &r)).collect();
        eprintln!("monolithic: errors {e:?}");
        assert!(e.windows(2).all(|w| w[1] < 0.5 * w[0]) && e[0] > 0.0, "{e:?}");
        assert!(e[2] < 1e-6, "{e:?}");
    }

    /// The fitted lengths (item: "lengths estimated so that the muscle maintained an appropriate
    /// length throughout the gait cycle"): along the reference over 14-62 %, sampled at other
    /// times than the fit's, every fibre of every actuator is within 0.6-1.4 l0 at tendon forces
    /// 0 to 0.5 F0, by the muscle module's own geometry (its outputs at that tendon force), and
    /// no path is shorter than tendon plus shortest fibre.
    #[test]
    fn fitted_fibres_stay_in_range_along_the_reference() {
        use crate::gait::reference;
        let m = GaitModel::new().unwrap();
        let mut seen = [(f64::MAX, f64::MIN); N_MUSCLES];
        let mut at_fit_force = [(f64::MAX, f64::MIN); N_MUSCLES];
        let n = 997;
        for i in 0..=n {
            let x = reference::state(reference::half_cycle_duration() * i as f64 / n as f64);
            let (q, _) = split(&x);
            let (l, _) = m.paths(&m.poses(&q), &[0.0; NQ]);
            for k in 0..N_MUSCLES {
                let mu = &m.actuators[k];
                assert!(l[k] > mu.min_path_length(), "{}: path {} m < {} m", m.geometry[k].name, l[k], mu.min_path_length());
                for j in 0..=10 {
                    let f_t = 0.05 * j as f64 * mu.params().f0;
                    let s = MuscleState { a: 0.5, f_t, l_m: 0.0, v_m: 0.0, l_mt: l[k] };
                    let o = mu.outputs(&s, &MuscleInputs { u: 0.5, l_mt: l[k], v_mt: 0.0 }).unwrap();
                    let ln = o.l_m / mu.params().l0;
                    seen[k] = (seen[k].0.min(ln), seen[k].1.max(ln));
                    if j == 5 {
                        at_fit_force[k] = (at_fit_force[k].0.min(ln), at_fit_force[k].1.max(ln));
                    }
                }
            }
        }
        for k in 0..N_MUSCLES {
            let (g, f) = (&m.geometry[k], &m.length_fits[k]);
            eprintln!(
                "{:?} {:24} l_ts {:.4} -> {:.4} m, l0 {:.4} -> {:.4} m: l_m/l0 {:.3}..{:.3}",
                g.leg, g.name, f.l_ts_source, g.l_ts, f.l0_source, g.l0, seen[k].0, seen[k].1
            );
            assert!(seen[k].0 >= 0.6 && seen[k].1 <= 1.4, "{}: l_m/l0 {:?}", g.name, seen[k]);
            // the fit's own account of the range agrees with the muscle module's
            assert!(
                (seen[k].0 - f.fibre_range.0).abs() < 2e-3 && (seen[k].1 - f.fibre_range.1).abs() < 2e-3,
                "{}: {:?} vs {:?}",
                g.name,
                seen[k],
                f.fibre_range
            );
            // centred: at 0.25 F0 the mean of the shortest and longest fibre is l0 (over 0 to
            // 0.5 F0 the range is wider on the long side: the tendon's strain is 1.35 % at 0.25 F0,
            // 2.03 % at 0.5 F0)
            let r = at_fit_force[k];
            assert!((0.5 * (r.0 + r.1) - 1.0).abs() < 1e-3, "{}: {r:?} at 0.25 F0", g.name);
            // F0 and pennation are the source table's; l0 too (no excursion needed more)
            let src = &gait_muscles(&m.lengths)[k];
            assert_eq!((g.f0, g.pennation, g.l0), (src.f0, src.pennation, src.l0), "{}", g.name);
            assert_eq!((f.l_ts_source, f.l0_source), (src.l_ts, src.l0));
        }
    }

    /// The fit's l0 rule: a path excursion too large for 0.6-1.4 l0 scales l0 up until the fibres
    /// fit, and centres them; an excursion that fits keeps l0.
    #[test]
    fn a_large_excursion_scales_l0() {
        use crate::gait::muscles::{fibre_range, fit_lengths};
        let (l_ts, l0) = fit_lengths((0.30, 0.31), 0.05, 0.3);
        assert_eq!(l0, 0.05);
        let r = fibre_range((0.30, 0.31), l_ts, l0, 0.3);
        assert!(r.0 > 0.6 && r.1 < 1.4 && (0.5 * (r.0 + r.1) - 1.0).abs() < 0.05, "{r:?}");
        // a 6 cm excursion is 1.2 l0 of a 5 cm fibre: l0 grows to about 8 cm
        let (l_ts, l0) = fit_lengths((0.25, 0.31), 0.05, 0.3);
        let r = fibre_range((0.25, 0.31), l_ts, l0, 0.3);
        eprintln!("l0 0.05 -> {l0}, l_ts {l_ts}, l_m/l0 {r:?}");
        assert!(l0 > 0.07 && l0 < 0.09, "{l0}");
        assert!(r.0 >= 0.6 && r.1 <= 1.4, "{r:?}");
    }
}
