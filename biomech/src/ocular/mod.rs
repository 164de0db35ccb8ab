//! Horizontal saccadic eye plant of chapter section 3 ("Ocular Dynamics"): globe with
//! lateral rectus (muscle 1, agonist of abduction θ > 0) and medial rectus (muscle 2),
//! each a Hill-type muscle **with mass** in series with a nonlinear tendon, driven by
//! pulse-step innervation.
//!
//! # Building blocks reused from `crate::muscle`
//!
//! * [`crate::muscle::ExpLinearSpring`]: the passive elasticity F_pe (2.1.1) in the
//!   degree-equivalent length `ρ l_m`, and the tendon, whose `stiffness_at_force` is the
//!   chapter's `K_t(F_t) = k_te F_t + k_tl` (below F_tc) / `k_s` (2.1.2);
//! * `ActiveForceLength::Parabola`: the chapter's `f_l = 1 − ((l/l0 − 1)/0.5)²`;
//! * [`crate::muscle::HillForceVelocity`]: Hill's `(v0 − v)/(v0 + c v)` with `c = 1/A`
//!   (lengthening-positive form `(1 + v~)/(1 − v~/A)`), eccentric branch to 1.8 F0,
//!   used **forward** (with muscle mass there is no f_v⁻¹ and no singularity at a = 0);
//! * `MuscleParams::default_mass`: muscle mass from density × PCSA × l0;
//! * [`crate::ode::integrate`].
//!
//! Kept here as an adapter (missing in `muscle`): [`activation_rate_two_tau`], the
//! two-time-constant activation `a' = (n − a)/τ` of the ocular model.
//!
//! # Units (details in [`params`])
//!
//! deg, deg/s, gf ("gt"), s; **l_m in mm** of physical muscle length (the chapter's "40" is
//! a rectus length in mm); stiffness and viscosity per degree (gf/deg, gf·s/deg) through
//! `ρ = 180/(π r)` = 5.209 deg/mm for r = 11 mm. The chapter's `(M/980) l_m''` is in cgs
//! (cm/s²); with mm it is `(M/9806.65) l_m''`. Checked: every term of each equation is gf.
//!
//! # Equations (chapter, as read)
//!
//! ```text
//! θ''    = (F_t1 − F_t2 − B_g θ' − K_g θ)/J_g
//! l_mi'' = (9806.65/M)(F_ti − a_i F0 f_l(l_mi/l0) f_v(l_mi'/v0) − F_pe(l_mi) − B_pm ρ l_mi')
//! F_t1'  = K_t(F_t1)[−θ' − ρ l_m1'],   F_t2' = K_t(F_t2)[θ' − ρ l_m2']
//! a_i'   = (n_i − a_i)/τ_i,   τ_i = τ_act if n_i > a_i, τ_deact otherwise
//! ```
//!
//! How the garbled text was read: the second "for the agonist" before the F_t2 equation is
//! the antagonist (medial rectus); `i_m1` in the mass equation is `l_mi'` and `F_pe1(l_mi)`
//! is `F_pe(l_mi)` of muscle i; "(2.2.70" is (2.2.7) without pennation. The tendon signs
//! were checked against the geometry: the lateral rectus wraps the globe on the side it
//! turns it to, so its path shortens by θ/ρ mm as θ grows: `l_t1' = −θ'/ρ − l_m1'`, times
//! `ρ K_t` gives the chapter's equation; the medial rectus' path lengthens. Consequently
//! `l_m + l_t(F_t) ± θ/ρ` is a constant of motion (`OcularPlant::path_residual`; tested).
//! The initial state "[0040402020.17.17]" is read as θ = 0, θ' = 0, l_m1 = 40 mm, (0),
//! l_m2 = 40 mm, (0), F_t1 = F_t2 = 20 gf, a1 = a2 = 0.17. We do not impose it: the
//! geometry is placed at the chapter's (40 mm, 20 gf) and the equilibrium is *solved* for the
//! primary innervation: the default ("Collins") set, 0.06, gives l_m = 40.68 mm and F_t = 11.35 gf
//! (Collins et al. 1975: 8-12 g at the minimum, fixation tensions over +-45 deg tested against
//! `data/collins1975_fixation_tension.csv`); the "chapter" set, 0.1246
//! (`params::CHAPTER_TENSION_PRIMARY_INNERVATION`), gives the chapter's 20 gt at l_m = 39.99 mm (tested).
//! The chapter's own a = 0.17 gives 26 gf with this plant.
//!
//! # Parameters (both recti identical, as the chapter's symmetric initial state)
//!
//! | parameter | value | source / choice |
//! |---|---|---|
//! | J_g | 4.31e-5 gf·s²/deg | Enderle & Zhou 2010 = Bahill 1980: 2.2e-3 N·s²/m |
//! | B_g | 0.0607 gf·s/deg | Bahill 1980: 3.1 N·s/m (chosen over Enderle's 0.327: with it saccades are 2-3× too fast) |
//! | K_g | 0.489 gf/deg | Bahill 1980: 25 N/m (kept with its B_g) |
//! | r | 11 mm | Enderle, Bahill |
//! | F0 | 150 gf | UPAT eye model, lateral rectus 1.471 N |
//! | l0 | 40.84 mm | UPAT medial rectus (primary length 40 mm at the optimum; with the lateral rectus' 48.98 mm the plant held only +-35 deg) |
//! | M | 0.255 g | `MuscleParams::default_mass(1.471 N, 48.98 mm)` (1060 kg/m³, 0.3 MPa) |
//! | B_pm | 0.0098 gf·s/deg | Enderle: antagonist (passive) 0.5 N·s/m, both muscles: the activation-dependent part of Enderle's agonist 5.6 N·s/m is Hill's f_v here |
//! | v0 | 1442 mm/s (29.4 l0/s) | derived: F0 (1 + 1/A)/v0 = Enderle's B_ag − B_ant at a = 1 |
//! | A (c = 1/A), f_ecc | 0.25, 1.8 | Hill 1938; chapter |
//! | k_s | 2.447 gf/deg | Enderle/Bahill series elasticity 125 N/m |
//! | k_tl, F_tc, k_te | 0.616 gf/deg, 5 gf, 0.366 /deg | chosen: generic tendon's k_tl/k_s = 0.2516 (2.1.5); F_tc below fixation tension |
//! | k_pm | 0.285 gf/deg | derived: K_g + 2 (k_pm ∥ k_s) = 1.0 gf/deg, Collins' (1981) passive orbit 0.94-1.05 (tested: 0.98) |
//! | k_ml, k_me, l_ms | 0.2 gf/deg, 0.2 /deg, 39.04 mm | chosen: slack 5° short of primary; then l_mc = 39.38 mm, F_mc = 0.43 gf |
//! | τ_act, τ_deact | 9 ms, 5.4 ms | Enderle & Zhou 2010 |
//! | n0 | 0.06 | chosen: fixation tensions of Collins et al. 1975 ("chapter" set: 0.1246, 20 gt at primary) |
//! | burst B(A) | A/(25° + A) | burst saturating with amplitude (Van Gisbergen et al. 1981); 25° is the one value calibrated to the main sequence |
//! | slide | 0.2 of the pulse's excess, 10 ms | chosen (the agonist dips below its step after the pulse; removes the creep) |
//!
//! # Pulse-slide-step rule ([`OcularPlant::pulse_step_for`])
//!
//! Step levels: exact static equilibrium at the target with symmetric reciprocal innervation
//! `n0 ± s` (floor 0), s a root of the torque balance. Pulse: the saccadic burst `B(A) = A/(25° + A)`, which saturates
//! with the amplitude as the burst neurons' firing rate does (Van Gisbergen, Robinson & Gielen 1981),
//! raises the agonist to `s_ag + B (1 − s_ag)` and inhibits the antagonist to `s_ant (1 − B)` (fully as
//! B → 1, Enderle & Zhou 2010). Slide: after the pulse the agonist dips `0.2 (pulse − s_ag)` below its
//! step and recovers with 10 ms. Without it the eye creeps onto the target on the plant's slow mode
//! (87 ms at primary: the muscles sliding on their force-length slopes against Hill's damping) and is
//! 0.19-0.25 deg short when its speed falls below 30 deg/s (the former plant and fixed burst: 0.26-0.48;
//! with the slide 0.08-0.14); Optican & Miles' (1985) slide compensates such
//! a slow relaxation, and for this plant its sign is negative. Width: the one at which the eye's first
//! stop after the pulse is on the target (longer overshoots, shorter stops short: both glissades), found
//! by a safeguarded secant from the default plant's width for the amplitude; each trial width continues
//! the one kept pulse phase and follows the nonlinear plant for 50 ms after the pulse, the stop located
//! by a Hermite interpolant in the step where the velocity falls through zero (if the eye has not
//! stopped by then, the last 100 ms of the window are the plant linearised about the target, with the
//! slide's decay as an eleventh state, and the landing error is where the eye is at the window's end;
//! `landing`). 3 trials and about 5 000 right-hand sides for a 10 deg saccade. The search's work is
//! bounded (`sim::PULSE_WIDTH_LANDING_STEP_BUDGET`, `sim::PULSE_WIDTH_STEP_BUDGET`): a plant too stiff
//! for the explicit integrator ends it in [`OcularError::BudgetExceeded`], which names the parameter
//! most likely at fault ([`OcularPlant::likely_stiffness_cause`]). Gaze is held within ±45 deg
//! (`params::MAX_GAZE_DEG`); a saccade from or to beyond it is [`OcularError::InvalidInput`].
//!
//! # Integrator
//!
//! Dopri5 (rtol = atol = 1e-8), by measurement on a 10° saccade over 0.3 s: 2.8 ms wall
//! at 0.1 ms output steps, θ error 1e-8° against Dop853 at 1e-12; Radau5 took 24 ms at the
//! same output steps (44 steps for one 0.3 s call, so it is preferable only for long
//! communication steps; set `OcularParams::ode.method`). The fast eigenvalue (muscle mass
//! on the Hill damping, ~ −2e4 1/s) limits the explicit step to ~0.1-0.3 ms.

pub mod count;
mod error;
mod landing;
pub mod neural;
pub mod params;
pub mod plant;
pub mod sim;
#[cfg(test)]
mod tests;

pub use error::OcularError;
pub use neural::{NeuralDrive, PulseStep, MAX_PULSE_WIDTH};
pub use params::{OcularParams, PulseStepRule, RectusParams};
pub use plant::{activation_rate_two_tau, MuscleForces, OcularPlant, OcularState, N_STATES};
pub use sim::{simulate, SaccadeMetrics, Trajectory};
