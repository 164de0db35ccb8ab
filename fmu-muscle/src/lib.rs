//! The Hill-type musculotendon actuator of the chapter's section 2 as an FMI 2.0 Co-Simulation
//! FMU: the variable table and the glue from FMI variables to [`biomech::muscle`].
//! No physics here.

use biomech::muscle::opensim::{CurveSet, DeGroote2016Constants, Millard2012Constants, OpenSimMuscle, OpenSimParams, Thelen2003Constants};
use biomech::muscle::{
    ActiveForceLength, Contraction, ForceVelocity, InputRates, Muscle, MuscleDerivatives, MuscleError, MuscleInputs, MuscleOutputs,
    MuscleParams, MuscleState, SecondRates, StepInputs,
};
use fmi2_export::statics::UnloadCell;
use fmi2_export::{
    vr, Capabilities, Causality as C, Choice, Context, DefaultExperiment, Description, Failure, Model, Space, TableBuilder, Values, Var,
    Variability as V,
};
use serde::{Deserialize, Serialize};

fmi2_export::choice! {
    /// The item type of `active_force_length`: the physics' [`ActiveForceLength`].
    pub enum ActiveForceLengthChoice for ActiveForceLength = "ActiveForceLength": "Active force-length relation" {
        Spline = "spline": "Natural cubic spline through the SIMM generic data (Delp 1990)",
        Parabola = "parabola": "The chapter's parabola 1 - ((l_m/l0 - 1)/0.5)^2",
    }
}

fmi2_export::choice! {
    /// `force_velocity`: which [`ForceVelocity`] (`hill` with hill_A and f_v_max).
    pub enum ForceVelocityChoice = "ForceVelocity": "Force-velocity relation" {
        Spline = "spline": "Natural cubic spline through the SIMM generic data (Delp 1990)",
        Hill = "hill": "Hill's hyperbola when shortening, a hyperbola to the eccentric limit when lengthening",
    }
}

fmi2_export::choice! {
    /// The item type of `contraction`: the physics' [`Contraction`].
    pub enum ContractionChoice for Contraction = "Contraction": "Contraction dynamics" {
        Massless = "massless": "No fibre mass: tendon force is the state, through f_v^-1 (chapter 2.2.8)",
        WithMass = "with_mass": "Fibre mass: fibre length and speed are states, forward f_v (chapter 2.2.7)",
    }
}

fmi2_export::choice! {
    /// `curves`: the chapter's model or one of OpenSim's [`CurveSet`]s ([`Curves::opensim`]).
    pub enum Curves = "Curves": "Curve set" {
        Chapter = "chapter": "The chapter's model: active force-length and force-velocity as chosen by active_force_length and \
                              force_velocity, the generic exponential-linear tendon (2.1.4) and an exponential-linear passive \
                              force-length (2.1.1) fitted to the SIMM passive data",
        Thelen2003 = "thelen2003": "OpenSim 4.6 Thelen2003Muscle: Gaussian active force-length, exponential passive force-length and tendon \
                                    (FmaxTendonStrain, FmaxMuscleStrain, KshapeActive, KshapePassive), Thelen's force-velocity (Af, Flen), \
                                    constant-height pennation, first-order activation (activation/deactivation_time_constant)",
        Millard2012 = "millard2012": "OpenSim 4.6 Millard2012EquilibriumMuscle with its default curve objects (quintic Bezier \
                                      ActiveForceLengthCurve, FiberForceLengthCurve, TendonForceLengthCurve, ForceVelocityCurve and its \
                                      inverse), fibre damping fiber_damping (0: the undamped model), constant-height pennation, first-order \
                                      activation",
        DeGroote2016 = "degroote2016": "OpenSim 4.6 DeGrooteFregly2016Muscle, explicit tendon dynamics: De Groote et al. (2016)'s analytic \
                                        curves (active_force_width_scale, passive_fiber_strain_at_one_norm_force, \
                                        tendon_strain_at_one_norm_force), tanh-smoothed activation (activation_dynamics_smoothing); its \
                                        fiber_damping does not enter the explicit dynamics and is not offered",
    }
}

impl Curves {
    /// The OpenSim curve set, or `None` for the chapter's model.
    fn opensim(self) -> Option<CurveSet> {
        match self {
            Curves::Chapter => None,
            Curves::Thelen2003 => Some(CurveSet::Thelen2003),
            Curves::Millard2012 => Some(CurveSet::Millard2012),
            Curves::DeGroote2016 => Some(CurveSet::DeGroote2016),
        }
    }
}

/// Millard2012EquilibriumMuscle's parameters, in the order of [`Millard2012Constants`]'s fields
/// ([`millard_starts`], [`millard_constants`]): (FMU name = OpenSim's property path, min, max, what it
/// is). Start values: OpenSim's defaults (`Millard2012Constants::default`).
const MILLARD: [(&str, f64, f64, &str); 17] = [
    ("fiber_damping", 0.0, 10.0, "normalised fibre damping (F0 per vmax l0); below 0.001 the undamped model (OpenSim: 0.1)"),
    (
        "ActiveForceLengthCurve.min_norm_active_fiber_length",
        0.0,
        1.0,
        "where the active force-length curve starts, over l0 (OpenSim: 0.4441)",
    ),
    ("ActiveForceLengthCurve.transition_norm_fiber_length", 0.0, 1.0, "where its steep ascending limb ends, over l0 (OpenSim: 0.73)"),
    ("ActiveForceLengthCurve.max_norm_active_fiber_length", 1.0, 5.0, "where its descending limb ends, over l0 (OpenSim: 1.8123)"),
    ("ActiveForceLengthCurve.shallow_ascending_slope", 0.0, 10.0, "slope of its shallow ascending limb (OpenSim: 0.8616)"),
    (
        "ActiveForceLengthCurve.minimum_value",
        0.0,
        1.0,
        "its floor (OpenSim: 0.1; the damped model uses 0, the undamped at least 0.1, as OpenSim does)",
    ),
    ("FiberForceLengthCurve.strain_at_zero_force", -0.5, 1.0, "fibre strain where the passive force starts (OpenSim: 0)"),
    (
        "FiberForceLengthCurve.strain_at_one_norm_force",
        0.0,
        5.0,
        "fibre strain at F0 of the passive force; stiffness and curviness are the class's defaults for it (OpenSim: 0.7)",
    ),
    (
        "TendonForceLengthCurve.strain_at_one_norm_force",
        1e-3,
        0.5,
        "tendon strain at F0; stiffness 1.375/it, toe end at 2/3 F0, curviness 0.5 as the class's defaults (OpenSim: 0.049)",
    ),
    (
        "ForceVelocityCurve.concentric_slope_at_vmax",
        0.0,
        1.0,
        "f_v slope at -vmax (OpenSim: 0; the undamped model raises it to half the near slope, as OpenSim does)",
    ),
    ("ForceVelocityCurve.concentric_slope_near_vmax", 0.0, 1.0, "f_v slope near -vmax (OpenSim: 0.25)"),
    ("ForceVelocityCurve.isometric_slope", 1.0, 100.0, "f_v slope at 0, > 1 (OpenSim: 5)"),
    (
        "ForceVelocityCurve.eccentric_slope_at_vmax",
        0.0,
        10.0,
        "f_v slope at vmax (OpenSim: 0; the undamped model raises it to half the near slope, as OpenSim does)",
    ),
    ("ForceVelocityCurve.eccentric_slope_near_vmax", 0.0, 10.0, "f_v slope near vmax (OpenSim: 0.15)"),
    ("ForceVelocityCurve.max_eccentric_velocity_force_multiplier", 1.0, 5.0, "f_v at vmax lengthening, > 1 (OpenSim: 1.4)"),
    ("ForceVelocityCurve.concentric_curviness", 0.0, 1.0, "curviness of f_v shortening, in [0, 1] (OpenSim: 0.6)"),
    ("ForceVelocityCurve.eccentric_curviness", 0.0, 1.0, "curviness of f_v lengthening, in [0, 1] (OpenSim: 0.9)"),
];

/// The start values of [`MILLARD`], in its order.
fn millard_starts() -> [f64; 17] {
    let m = Millard2012Constants::default();
    [
        m.fiber_damping,
        m.fal_min_norm_active_fiber_length,
        m.fal_transition_norm_fiber_length,
        m.fal_max_norm_active_fiber_length,
        m.fal_shallow_ascending_slope,
        m.fal_minimum_value,
        m.fpe_strain_at_zero_force,
        m.fpe_strain_at_one_norm_force,
        m.fse_strain_at_one_norm_force,
        m.fv_concentric_slope_at_vmax,
        m.fv_concentric_slope_near_vmax,
        m.fv_isometric_slope,
        m.fv_eccentric_slope_at_vmax,
        m.fv_eccentric_slope_near_vmax,
        m.fv_max_eccentric_velocity_force_multiplier,
        m.fv_concentric_curviness,
        m.fv_eccentric_curviness,
    ]
}

/// The constants of the values of [`MILLARD`]'s parameters, in its order.
fn millard_constants(x: [f64; 17]) -> Millard2012Constants {
    Millard2012Constants {
        fiber_damping: x[0],
        fal_min_norm_active_fiber_length: x[1],
        fal_transition_norm_fiber_length: x[2],
        fal_max_norm_active_fiber_length: x[3],
        fal_shallow_ascending_slope: x[4],
        fal_minimum_value: x[5],
        fpe_strain_at_zero_force: x[6],
        fpe_strain_at_one_norm_force: x[7],
        fse_strain_at_one_norm_force: x[8],
        fv_concentric_slope_at_vmax: x[9],
        fv_concentric_slope_near_vmax: x[10],
        fv_isometric_slope: x[11],
        fv_eccentric_slope_at_vmax: x[12],
        fv_eccentric_slope_near_vmax: x[13],
        fv_max_eccentric_velocity_force_multiplier: x[14],
        fv_concentric_curviness: x[15],
        fv_eccentric_curviness: x[16],
    }
}

fn real(
    name: &'static str,
    causality: C,
    variability: V,
    start: Option<f64>,
    unit: &'static str,
    min: Option<f64>,
    max: Option<f64>,
    description: &'static str,
    depends_on: &[vr::Real],
) -> Var<vr::Real> {
    Var::real(name, causality, variability, start, unit, description).range(min, max).depends(depends_on)
}

fmi2_export::variables! {
    /// The outputs, in table order. [`Outputs::with`] pairs each with its value.
    pub struct Outputs(on_l_mt: &[vr::Real]) {
        pub f_t: vr::Real = out("F_t", "N", "Tendon force F_t", on_l_mt),
        pub a: vr::Real = out("a", "1", "Activation a", &[]),
        pub l_m: vr::Real = out("l_m", "m", "Fibre length l_m", on_l_mt),
        pub v_m: vr::Real = out("v_m", "m/s", "Fibre velocity dl_m/dt, lengthening positive", on_l_mt),
        pub alpha: vr::Real = out("alpha", "rad", "Pennation angle alpha", on_l_mt),
        pub eps_t: vr::Real = out("eps_t", "1", "Tendon strain (l_t - l_ts)/l_ts", on_l_mt),
        pub f_t_norm: vr::Real = out("F_t_norm", "1", "Normalised tendon force F_t/F0", on_l_mt),
        pub f_act: vr::Real = out(
            "F_act",
            "N",
            "Active fibre force a F0 f_l f_v; curves = chapter: F0 max(a, a_min) max(f_l, 0.1) f_v in both contraction models",
            on_l_mt,
        ),
        pub f_pas: vr::Real = out(
            "F_pas",
            "N",
            "Passive fibre force F_pe (plus B_m v_m with mass). curves = chapter: the chapter's exponential-linear form (2.1.1) \
             fitted to the SIMM passive data, slack 1.1345 l0, k_e 7.1384, k_l 0.21585 F0/l0, linear from 1.6461 l0 (not the \
             SIMM spline); the OpenSim sets: their class's passive curve",
            on_l_mt,
        ),
    }

    /// The variable table, declared once: value references by meaning, in table order, with their
    /// variables (defaults from the physics' default parameters).
    pub struct Vrs(p: &MuscleParams, th: &Thelen2003Constants, os: &OpenSimParams, g: &DeGroote2016Constants) {
        pub u: vr::Real = real(
            "u",
            C::Input,
            V::Continuous,
            Some(0.0),
            "1",
            Some(0.0),
            Some(1.0),
            "Neural excitation u (chapter 2.1), in [0, 1]; held over a step, or a polynomial of its first and second \
             derivatives (clamped to [0, 1])",
            &[],
        ),
        pub l_mt: vr::Real = real(
            "l_mt",
            C::Input,
            V::Continuous,
            Some(p.l0 * p.alpha0.cos() + p.l_ts),
            "m",
            Some(0.0),
            None,
            "Musculotendon path length l_mt; extrapolated over a step with v_mt (and v_mt's derivatives, if set); \
             its derivatives, if set, are the path speed in place of v_mt and the acceleration in place of v_mt's derivative",
            &[],
        ),
        pub v_mt: vr::Real = real(
            "v_mt",
            C::Input,
            V::Continuous,
            Some(0.0),
            "m/s",
            None,
            None,
            "Musculotendon path speed dl_mt/dt, lengthening positive; its derivative, if set, is the path acceleration, its \
             second derivative the path's jerk",
            &[],
        ),
        pub f0: vr::Real = par("F0", p.f0, "N", Some(0.0), None, "Maximal isometric active fibre force F0"),
        pub l0: vr::Real = par("l0", p.l0, "m", Some(0.0), None, "Optimal fibre length l0"),
        pub alpha0: vr::Real =
            par("alpha0", p.alpha0, "rad", Some(0.0), Some(1.5), "Pennation angle at l_m = l0 (constant width l_w = l0 sin alpha0)"),
        pub l_ts: vr::Real = par("l_ts", p.l_ts, "m", Some(0.0), None, "Tendon slack length l_ts"),
        pub tau_c: vr::Real = par(
            "tau_c",
            p.tau_c,
            "s",
            Some(0.0),
            None,
            "Time scale tau_c: maximum shortening speed v0 = l0/tau_c (chapter: 0.1 s); the OpenSim sets' max_contraction_velocity \
             is 1/tau_c in l0/s (their default 10 l0/s)",
        ),
        pub tau_act: vr::Real =
            par("tau_act", p.tau_act, "s", Some(0.0), None, "Activation time constant tau_act (chapter 2.1; curves = chapter only)"),
        pub beta: vr::Real = par(
            "beta",
            p.beta,
            "1",
            Some(0.0),
            Some(1.0),
            "Ratio of activation to deactivation rate beta, 0 < beta < 1 (chapter 2.1; curves = chapter only)",
        ),
        pub mass: vr::Real = par(
            "mass",
            p.mass,
            "kg",
            Some(0.0),
            None,
            "Muscle mass M_m (contraction = with_mass only, so curves = chapter only); default for the default muscle: \
             1060 kg/m3 x PCSA (F0 / 0.3 MPa) x l0",
        ),
        pub b_m: vr::Real = par(
            "B_m",
            p.b_m,
            "N.s/m",
            Some(0.0),
            None,
            "Passive fibre viscosity B_m (contraction = with_mass only, so curves = chapter only); default for the default muscle: \
             0.1 F0/v0 (Millard et al. 2013)",
        ),
        pub a_min: vr::Real = par(
            "a_min",
            p.a_min,
            "1",
            Some(0.0),
            Some(0.5),
            "Activation floor: the contractile element sees max(a, a_min) (curves = chapter only; the OpenSim sets use \
             minimum_activation). \
             The massless model needs it (f_v^-1 divides by a: > 0 there); the with-mass model applies it too, so that both \
             contraction models are the same muscle (a = 0 gives a_min F0 f_l f_v of active force in both); 0 drops it there",
        ),
        pub a_start: vr::Real = par(
            "a_start",
            0.0,
            "1",
            Some(0.0),
            Some(1.0),
            "Activation at the start time; the initial fibre/tendon state is the static equilibrium for it and the start inputs",
        ),
        pub hill_a: vr::Real = par(
            "hill_A",
            0.25,
            "1",
            Some(1e-3),
            Some(10.0),
            "Hill's a/F0 of the hyperbola (curves = chapter, force_velocity = hill only; Hill 1938, Zajac 1989: 0.25)",
        ),
        pub f_v_max: vr::Real = par(
            "f_v_max",
            1.8,
            "1",
            Some(1.0),
            Some(3.0),
            "Eccentric force limit over F0 (curves = chapter, force_velocity = hill only; chapter: about 1.8)",
        ),
        pub rtol: vr::Real = par("rtol", p.rtol, "1", Some(1e-12), Some(1e-2), "Relative tolerance of the step integrator"),
        // Outputs computed from the fibre geometry depend directly on the path length input.
        pub outputs: Outputs = fmi2_export::family(|t| Outputs::declare(t, &[l_mt])),
        pub active_force_length: vr::Choice<ActiveForceLengthChoice> = Var::choice(
            "active_force_length",
            C::Parameter,
            V::Fixed,
            Some(ActiveForceLength::Spline),
            "Active force-length curve f_l (curves = chapter only)",
        ),
        pub force_velocity: vr::Choice<ForceVelocityChoice> = Var::choice(
            "force_velocity",
            C::Parameter,
            V::Fixed,
            Some(ForceVelocityChoice::Spline),
            "Force-velocity curve f_v (curves = chapter only)",
        ),
        pub contraction: vr::Choice<ContractionChoice> = Var::choice(
            "contraction",
            C::Parameter,
            V::Fixed,
            Some(Contraction::Massless),
            "Contraction model (the OpenSim sets are massless only)",
        ),
        pub curves: vr::Choice<Curves> = Var::choice(
            "curves",
            C::Parameter,
            V::Fixed,
            Some(Curves::Chapter),
            "Curve set: the chapter's model, or an OpenSim 4.6 muscle's curves, pennation, activation dynamics and initial \
             equilibrium (states activation and fibre length)",
        ),
        pub fmax_tendon_strain: vr::Real = par(
            "FmaxTendonStrain",
            th.fmax_tendon_strain,
            "1",
            Some(1e-3),
            Some(0.5),
            "Thelen2003Muscle FmaxTendonStrain: tendon strain at F0 (curves = thelen2003 only; OpenSim: 0.04)",
        ),
        pub fmax_muscle_strain: vr::Real = par(
            "FmaxMuscleStrain",
            th.fmax_muscle_strain,
            "1",
            Some(1e-2),
            Some(5.0),
            "Thelen2003Muscle FmaxMuscleStrain: passive fibre strain at F0 (curves = thelen2003 only; OpenSim: 0.6)",
        ),
        pub kshape_active: vr::Real = par(
            "KshapeActive",
            th.kshape_active,
            "1",
            Some(1e-2),
            Some(10.0),
            "Thelen2003Muscle KshapeActive: width of the Gaussian active force-length curve exp(-(l_m/l0 - 1)^2/KshapeActive) \
             (curves = thelen2003 only; OpenSim: 0.45)",
        ),
        pub kshape_passive: vr::Real = par(
            "KshapePassive",
            th.kshape_passive,
            "1",
            Some(1e-2),
            Some(100.0),
            "Thelen2003Muscle KshapePassive: exponential shape of the passive force-length curve (curves = thelen2003 only; OpenSim: 5)",
        ),
        pub af: vr::Real = par(
            "Af",
            th.af,
            "1",
            Some(1e-3),
            Some(10.0),
            "Thelen2003Muscle Af: force-velocity shape factor (curves = thelen2003 only; OpenSim: 0.25)",
        ),
        pub flen: vr::Real = par(
            "Flen",
            th.flen,
            "1",
            Some(1.0),
            Some(3.0),
            "Thelen2003Muscle Flen: eccentric force limit over a f_l F0, > 1 (curves = thelen2003 only; OpenSim: 1.4)",
        ),
        pub fv_linear_extrap_threshold: vr::Real = par(
            "fv_linear_extrap_threshold",
            th.fv_linear_extrap_threshold,
            "1",
            Some(0.0),
            Some(1.0),
            "Thelen2003Muscle fv_linear_extrap_threshold: fraction of Flen beyond which the force-velocity inverse is extended \
             linearly, in (1/Flen, 1) (curves = thelen2003 only; OpenSim: 0.95)",
        ),
        pub activation_time_constant: vr::Real = par(
            "activation_time_constant",
            0.0,
            "s",
            Some(0.0),
            Some(10.0),
            "OpenSim activation_time_constant; 0 (the start value) = the selected set's default (thelen2003: 0.015 s, millard2012: \
             0.010 s, degroote2016: 0.015 s). \
             curves = chapter ignores it (it uses tau_act, beta)",
        ),
        pub deactivation_time_constant: vr::Real = par(
            "deactivation_time_constant",
            0.0,
            "s",
            Some(0.0),
            Some(10.0),
            "OpenSim deactivation_time_constant; 0 (the start value) = the selected set's default (thelen2003: 0.050 s, \
             millard2012: 0.040 s, degroote2016: 0.060 s). \
             curves = chapter ignores it (it uses tau_act, beta)",
        ),
        pub minimum_activation: vr::Real = par(
            "minimum_activation",
            os.minimum_activation,
            "1",
            Some(0.0),
            Some(0.99),
            "OpenSim minimum_activation: the fibre sees max(a, minimum_activation), and an excitation below it is raised to it \
             (OpenSim requires min_control >= minimum_activation); thelen2003 and undamped millard2012 need >= 0.01 \
             (OpenSim: 0.01 for both). degroote2016: the fibre sees max(a, minimum_activation), the excitation is \
             not raised (OpenSim's DeGrooteFregly2016Muscle has no minimum and divides by a). \
             curves = chapter ignores it (it uses a_min)",
        ),
        pub maximum_pennation_angle: vr::Real = par(
            "maximum_pennation_angle",
            os.maximum_pennation_angle,
            "rad",
            Some(0.0),
            Some(std::f64::consts::FRAC_PI_2),
            "OpenSim maximum_pennation_angle, between alpha0 and pi/2: the shortest fibre is l0 sin(alpha0)/sin of it \
             (OpenSim: acos(0.1)); degroote2016 (OpenSim's has no maximum) ends the run with a discard beyond it. \
             curves = chapter ignores it (its maximum is acos(0.1) too)",
        ),
        /// Millard2012EquilibriumMuscle's, in the order of [`MILLARD`].
        pub millard: [vr::Real; 17] = {
            let starts = millard_starts();
            std::array::from_fn(|k| {
                let (name, min, max, what) = MILLARD[k];
                let d = format!("Millard2012EquilibriumMuscle {name}: {what} (curves = millard2012 only)");
                Var::real(name, C::Parameter, V::Fixed, Some(starts[k]), "1", d).range(Some(min), Some(max))
            })
        },
        /// DeGrooteFregly2016Muscle's, in the order of DeGroote2016Constants's fields (opensim_params_from).
        pub degroote: [vr::Real; 4] = [
            (
                "active_force_width_scale",
                g.active_force_width_scale,
                1.0,
                10.0,
                "widens the active force-length curve about l0, >= 1 (OpenSim: 1)",
            ),
            ("passive_fiber_strain_at_one_norm_force", g.passive_fiber_strain_at_one_norm_force, 1e-2, 5.0, "(OpenSim: 0.6)"),
            ("tendon_strain_at_one_norm_force", g.tendon_strain_at_one_norm_force, 1e-3, 0.5, "(OpenSim: 0.049)"),
            (
                "activation_dynamics_smoothing",
                g.activation_dynamics_smoothing,
                1e-3,
                1e3,
                "steepness of the tanh switch between the activation and deactivation time constants (OpenSim: 0.1, the published \
                 model's; OpenSim recommends 10)",
            ),
        ]
        .map(|(name, start, min, max, what)| {
            let d = format!("DeGrooteFregly2016Muscle {name}: {what} (curves = degroote2016 only)");
            Var::real(name, C::Parameter, V::Fixed, Some(start), "1", d).range(Some(min), Some(max))
        }),
    }
}

impl Outputs {
    /// Each output's handle with its value in `o`: the one list that pairs them (writing, the finite check
    /// and the output derivatives go through it, so no output is known by a position).
    fn with(&self, o: &MuscleOutputs) -> [(vr::Real, f64); 9] {
        [
            (self.f_t, o.f_t),
            (self.a, o.a),
            (self.l_m, o.l_m),
            (self.v_m, o.v_m),
            (self.alpha, o.alpha),
            (self.eps_t, o.tendon_strain),
            (self.f_t_norm, o.f_t_norm),
            (self.f_act, o.f_active),
            (self.f_pas, o.f_passive),
        ]
    }
}

/// A fixed parameter of start `start` within [min, max].
fn par(name: &'static str, start: f64, unit: &'static str, min: Option<f64>, max: Option<f64>, d: &'static str) -> Var<vr::Real> {
    real(name, C::Parameter, V::Fixed, Some(start), unit, min, max, d, &[])
}

/// A continuous output depending directly on the Real inputs `dep`.
fn out(name: &'static str, unit: &'static str, d: &'static str, dep: &[vr::Real]) -> Var<vr::Real> {
    real(name, C::Output, V::Continuous, None, unit, None, None, d, dep)
}

fn build() -> (Description, Vrs) {
    let mut t = TableBuilder::default();
    let (th, os, g) = (Thelen2003Constants::default(), OpenSimParams::new(CurveSet::Thelen2003), DeGroote2016Constants::default());
    let vrs = Vrs::declare(&mut t, &MuscleParams::default(), &th, &os, &g);
    let d = Description {
        model_name: "Musculotendon",
        model_identifier: "Musculotendon",
        description: "Hill-type musculotendon actuator (Martin & Schovanec, section 2): activation dynamics, generic tendon, \
                      passive and active force-length, force-velocity, pennation; massless (2.2.8) or with muscle mass (2.2.7)",
        author: "biomech FMU project",
        version: env!("CARGO_PKG_VERSION"),
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 1.0, tolerance: 1e-6, step_size: 1e-3 },
        // Input derivatives to the second (quadratic u, cubic path; the chapter's model uses the first only) and
        // first derivatives of every output.
        capabilities: Capabilities { input_derivative_order: 2, max_output_derivative_order: 1 },
        enumerations: t.enumerations,
        variables: t.variables,
        guid_cache: fmi2_export::DescriptionCache::ahead_of_time(fmi2_export::committed_guid!("Musculotendon")),
    };
    (d, vrs)
}

/// The physics of the selected curve set: the chapter's model (states a and F_t, or a, l_m and
/// v_m with mass) or an OpenSim muscle's (states a and l_m). Both answer the same calls.
// One per instance, built once: boxing the larger variant would save nothing worth an indirection.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Serialize, Deserialize)]
enum Physics {
    Chapter(Muscle),
    OpenSim(OpenSimMuscle),
}

impl Physics {
    fn f0(&self) -> f64 {
        match self {
            Physics::Chapter(m) => m.params().f0,
            Physics::OpenSim(m) => m.params().f0,
        }
    }

    /// Whether v_m is a state (the chapter's model with fibre mass).
    fn with_mass(&self) -> bool {
        matches!(self, Physics::Chapter(m) if m.params().contraction == Contraction::WithMass)
    }

    fn equilibrium(&self, a: f64, i: &MuscleInputs) -> Result<MuscleState, MuscleError> {
        match self {
            Physics::Chapter(m) => m.equilibrium(a, i),
            Physics::OpenSim(m) => m.equilibrium(a, i),
        }
    }

    /// The step and the outputs at its end, with the inputs as the step extrapolated them (`at_end`): the
    /// OpenSim sets from the evaluation that completes their state (one fewer), the chapter's model after it.
    /// `second`: the inputs' second derivatives (both kinds of muscle step over the cubic path). `h_hint` is the
    /// integrator's step-size hint carried across steps (kept in the FMU's state).
    fn advance_with_outputs(
        &self,
        s: &mut MuscleState,
        h_hint: &mut f64,
        t: f64,
        h: f64,
        step: &StepInputs,
        at_end: &MuscleInputs,
    ) -> Result<MuscleOutputs, MuscleError> {
        match self {
            Physics::Chapter(m) => {
                m.advance(s, Some(h_hint), t, h, step)?;
                m.outputs(s, at_end)
            }
            Physics::OpenSim(m) => m.advance(s, Some(h_hint), t, h, step),
        }
    }

    fn outputs(&self, s: &MuscleState, i: &MuscleInputs) -> Result<MuscleOutputs, MuscleError> {
        match self {
            Physics::Chapter(m) => m.outputs(s, i),
            Physics::OpenSim(m) => m.outputs(s, i),
        }
    }

    fn conform(&self, s: &MuscleState, l_mt: f64) -> Result<MuscleState, MuscleError> {
        match self {
            Physics::Chapter(m) => m.conform(s, l_mt),
            Physics::OpenSim(m) => m.conform(s, l_mt),
        }
    }

    fn derivatives(&self, s: &MuscleState, i: &MuscleInputs) -> Result<MuscleDerivatives, MuscleError> {
        match self {
            Physics::Chapter(m) => m.derivatives(s, i),
            Physics::OpenSim(m) => m.derivatives(s, i),
        }
    }
}

/// The FMU's model: the physics built at initialization and its state.
#[derive(Clone, Serialize, Deserialize, Default)]
pub struct MuscleFmu {
    muscle: Option<Physics>,
    state: Option<MuscleState>,
    /// The integrator's step-size hint carried across communication steps [s]: the chapter muscle's for its stiff
    /// steps (`Muscle::advance`'s `h_stiff`), the OpenSim sets' for every step (`OpenSimMuscle::advance`'s `h_hint`).
    /// State of the simulation, so that a restored FMU state or a reset repeats a run bit for bit.
    h_hint: f64,
    /// The inputs at the current time and their rates as the last step ended with them (the path
    /// extrapolated to the step's end, the speed and excitation too); `None` when the values, set
    /// since or at initialization, are the current inputs. For the output derivatives.
    end: Option<(MuscleInputs, InputRates)>,
    /// Whether the warning that l_mt's derivatives and v_mt's disagree was given (once per run).
    warned_path_speed: bool,
}

/// The path speed of a master's l_mt derivative and the value of v_mt agree within this (relative,
/// with 1 nm/s absolute) or the FMU warns, once: they should be the same thing.
const PATH_SPEED_AGREEMENT: f64 = 1e-6;

/// The time offset of the central differences along the state derivative for the output derivatives
/// that have no closed form here, s. One difference at tau and one at tau/2, combined by Richardson's
/// (4 D(tau/2) - D(tau))/3, leave an error of about (tau/T)^4 relative, T the time scale on which the
/// output changes (1e-4 for the fastest, a fibre with mass just after a new path speed, T ~ 10 us; the
/// central difference alone left 4e-5 on its F_act), and rounding adds about 3 eps T/tau (7e-10 for T =
/// 1 s): 1 us is well inside both for a muscle.
const FD_TAU: f64 = 1e-6;

/// The inputs over the next step from the values and the master's input derivatives (FMI 2.0 section
/// 4.2.1: they describe the inputs from the current communication point on): u + du tau + d2u tau^2/2; the
/// path l_mt + v tau + dv tau^2/2 + j tau^3/6 with speed v + dv tau + j tau^2/2, where v is l_mt's derivative
/// if the master set one (a master may connect l_mt with its derivatives and leave v_mt unconnected) and v_mt
/// otherwise, dv l_mt's second derivative if set, else v_mt's derivative, and j v_mt's second derivative (each
/// 0 if not set). Also a disagreement of l_mt's derivatives with v_mt's, if any.
/// A derivative of l_mt that the matching one of v_mt contradicts (l_mt's is used).
#[derive(Clone, Copy)]
struct PathDisagreement {
    what: &'static str,
    of_l: f64,
    of_v: f64,
    unit: &'static str,
}

fn step_inputs(v: &Values) -> (MuscleInputs, InputRates, SecondRates, Option<PathDisagreement>) {
    let r = vrs();
    let d = |k: vr::Real, order: u32| v.input_derivative_of(k, order);
    let mut inputs = inputs_from(v);
    let mut disagree = None;
    if let Some(dl) = d(r.l_mt, 1) {
        let tol = PATH_SPEED_AGREEMENT * dl.abs().max(inputs.v_mt.abs()) + 1e-9;
        if (dl - inputs.v_mt).abs() > tol {
            disagree = Some(PathDisagreement { what: "the derivative of l_mt", of_l: dl, of_v: inputs.v_mt, unit: "m/s" });
        }
        inputs.v_mt = dl;
    }
    // the path's acceleration: l_mt's second derivative if set, v_mt's first otherwise; both set and different:
    // l_mt's is used and the FMU warns, as for the speed
    if let (Some(d2l), Some(dv)) = (d(r.l_mt, 2), d(r.v_mt, 1)) {
        let tol = PATH_SPEED_AGREEMENT * d2l.abs().max(dv.abs()) + 1e-9;
        if (d2l - dv).abs() > tol && disagree.is_none() {
            disagree = Some(PathDisagreement { what: "the second derivative of l_mt", of_l: d2l, of_v: dv, unit: "m/s^2" });
        }
    }
    let a_mt = d(r.l_mt, 2).or(d(r.v_mt, 1)).unwrap_or(0.0);
    let second = SecondRates { d2u: d(r.u, 2).unwrap_or(0.0), j_mt: d(r.v_mt, 2).unwrap_or(0.0) };
    (inputs, InputRates { du: d(r.u, 1).unwrap_or(0.0), a_mt }, second, disagree)
}

fn params_from(v: &Values) -> Result<MuscleParams, Failure> {
    let r = vrs();
    Ok(MuscleParams {
        f0: v[r.f0],
        l0: v[r.l0],
        alpha0: v[r.alpha0],
        l_ts: v[r.l_ts],
        tau_c: v[r.tau_c],
        tau_act: v[r.tau_act],
        beta: v[r.beta],
        mass: v[r.mass],
        b_m: v[r.b_m],
        a_min: v[r.a_min],
        rtol: v[r.rtol],
        active_fl: v.choice(r.active_force_length)?,
        force_velocity: match v.choice(r.force_velocity)? {
            ForceVelocityChoice::Spline => ForceVelocity::Spline,
            ForceVelocityChoice::Hill => ForceVelocity::Hill { a: v[r.hill_a], f_max: v[r.f_v_max] },
        },
        contraction: v.choice(r.contraction)?,
        ..MuscleParams::default()
    })
}

/// The OpenSim set's parameters: the four scale parameters, vmax = 1/tau_c [l0/s] and rtol shared
/// with the chapter's model, the rest its own (0 for a time constant: the set's default).
fn opensim_params_from(v: &Values, set: CurveSet) -> OpenSimParams {
    let r = vrs();
    let [active_force_width_scale, passive_fiber_strain_at_one_norm_force, tendon_strain_at_one_norm_force, activation_dynamics_smoothing] =
        r.degroote.map(|h| v[h]);
    let (tau_act, tau_deact, _) = OpenSimParams::activation_defaults(set);
    let or_default = |x: f64, d: f64| if x == 0.0 { d } else { x };
    OpenSimParams {
        f0: v[r.f0],
        l0: v[r.l0],
        alpha0: v[r.alpha0],
        l_ts: v[r.l_ts],
        vmax: 1.0 / v[r.tau_c],
        maximum_pennation_angle: v[r.maximum_pennation_angle],
        activation_time_constant: or_default(v[r.activation_time_constant], tau_act),
        deactivation_time_constant: or_default(v[r.deactivation_time_constant], tau_deact),
        minimum_activation: v[r.minimum_activation],
        thelen: Thelen2003Constants {
            fmax_tendon_strain: v[r.fmax_tendon_strain],
            fmax_muscle_strain: v[r.fmax_muscle_strain],
            kshape_active: v[r.kshape_active],
            kshape_passive: v[r.kshape_passive],
            af: v[r.af],
            flen: v[r.flen],
            fv_linear_extrap_threshold: v[r.fv_linear_extrap_threshold],
        },
        millard: millard_constants(r.millard.map(|h| v[h])),
        degroote: DeGroote2016Constants {
            active_force_width_scale,
            passive_fiber_strain_at_one_norm_force,
            tendon_strain_at_one_norm_force,
            activation_dynamics_smoothing,
        },
        rtol: v[r.rtol],
        // The states are normalised (a, l_m/l0): at most rtol absolute, so that rtol below 1e-8 still tightens.
        atol: v[r.rtol].min(OpenSimParams::new(set).atol),
        ..OpenSimParams::new(set)
    }
}

/// The physics of the selected curve set, validated.
fn physics_from(v: &Values) -> Result<Physics, Failure> {
    let r = vrs();
    let Some(set) = v.choice(r.curves)?.opensim() else {
        return Muscle::new(params_from(v)?).map(Physics::Chapter).map_err(failure);
    };
    if v.choice(r.contraction)? != Contraction::Massless {
        return Err(Failure::Error(format!(
            "invalid parameter contraction = {}: OpenSim's {} is an equilibrium model without fibre mass; with curves = {} \
             use contraction = {} (massless)",
            v.choice_value(r.contraction),
            set.class_name(),
            v.choice_value(r.curves),
            ContractionChoice::value(Contraction::Massless)
        )));
    }
    OpenSimMuscle::new(opensim_params_from(v, set)).map(Physics::OpenSim).map_err(failure)
}

fn inputs_from(v: &Values) -> MuscleInputs {
    let r = vrs();
    MuscleInputs { u: v[r.u], l_mt: v[r.l_mt], v_mt: v[r.v_mt] }
}

/// Parameter mistakes cannot be mended by the master mid-run: errors. Physical trouble at run
/// time (path too short, tendon rupture, no equilibrium for these inputs): discards.
fn failure(e: MuscleError) -> Failure {
    if let MuscleError::InvalidParameter { name, value, why } = &e {
        // Name the parameter as the FMU's variable table does (the physics spells it in snake case).
        let fmu_name = description().variables.iter().map(|v| v.name.as_ref()).find(|n| n.eq_ignore_ascii_case(name)).unwrap_or(name);
        return Failure::Error(format!("invalid parameter {} = {}: {}", fmu_name, value, why));
    }
    if e.is_parameter_error() {
        Failure::Error(e.to_string())
    } else {
        Failure::Discard(e.to_string())
    }
}

/// The outputs of a state with their handles, checked finite, ready to be written (so a failure writes nothing).
fn outputs_of(m: &Physics, s: &MuscleState, inputs: &MuscleInputs) -> Result<[(vr::Real, f64); 9], Failure> {
    checked(&m.outputs(s, inputs).map_err(failure)?)
}

/// Outputs with their handles, checked finite.
fn checked(o: &MuscleOutputs) -> Result<[(vr::Real, f64); 9], Failure> {
    let out = vrs().outputs.with(o);
    if let Some(&(h, x)) = out.iter().find(|(_, x)| !x.is_finite()) {
        let name = description().find(Space::Real, h.vr()).map(|v| v.name.as_ref()).unwrap_or("?");
        return Err(Failure::Discard(format!("output {} is not finite ({})", name, x)));
    }
    Ok(out)
}

fn write(v: &mut Values, out: &[(vr::Real, f64); 9]) {
    for &(h, x) in out {
        v[h] = x;
    }
}

fn not_initialized() -> Failure {
    Failure::Error("the muscle is not initialized".into())
}

fn table() -> &'static (Description, Vrs) {
    static T: UnloadCell<(Description, Vrs)> = UnloadCell::new();
    T.get_or_init(build)
}

fn description() -> &'static Description {
    &table().0
}

pub fn vrs() -> &'static Vrs {
    &table().1
}

impl Model for MuscleFmu {
    fn description() -> &'static Description {
        description()
    }

    fn new() -> Self {
        MuscleFmu::default()
    }

    fn initialize(&mut self, v: &mut Values, _ctx: &Context) -> Result<(), Failure> {
        let m = physics_from(v)?;
        let inputs = inputs_from(v);
        let s = m.equilibrium(v[vrs().a_start], &inputs).map_err(failure)?;
        let out = outputs_of(&m, &s, &inputs)?;
        write(v, &out);
        *self = MuscleFmu { muscle: Some(m), state: Some(s), h_hint: 0.0, end: None, warned_path_speed: false };
        Ok(())
    }

    fn do_step(&mut self, v: &mut Values, t: f64, h: f64, ctx: &Context) -> Result<(), Failure> {
        let (Some(m), Some(s)) = (&self.muscle, &mut self.state) else {
            return Err(not_initialized());
        };
        let (inputs, rates, second, disagree) = step_inputs(v);
        let (mut s1, mut h_hint) = (*s, self.h_hint);
        // Outputs at t + h, with the inputs as the step extrapolated them; the master's next l_mt
        // replaces them (update_outputs).
        let at_end = second.at(&inputs, &rates, h);
        let step = StepInputs { start: inputs, rates, second };
        let out = checked(&m.advance_with_outputs(&mut s1, &mut h_hint, t, h, &step, &at_end).map_err(failure)?)?;
        *s = s1;
        self.h_hint = h_hint;
        write(v, &out);
        // The rates at the step's end (the second derivatives move the first ones; zero: the same rates).
        let end_rates = InputRates { du: rates.du + second.d2u * h, a_mt: rates.a_mt + second.j_mt * h };
        self.end = Some((at_end, if second == SecondRates::default() { rates } else { end_rates }));
        if let (Some(PathDisagreement { what, of_l, of_v, unit }), false) = (disagree, self.warned_path_speed) {
            self.warned_path_speed = true;
            let of_v_name = if unit == "m/s" { "v_mt" } else { "the derivative of v_mt" };
            ctx.warn(&format!(
                "fmi2DoStep at t = {t}: {what} ({of_l} {unit}) is not {of_v_name} ({of_v} {unit}); the path follows l_mt's \
                 (warned once)"
            ));
        }
        Ok(())
    }

    fn update_outputs(&mut self, v: &mut Values, _ctx: &Context) -> Result<(), Failure> {
        let (Some(m), Some(s)) = (&self.muscle, &self.state) else {
            return Err(not_initialized());
        };
        let out = outputs_of(m, s, &inputs_from(v))?;
        write(v, &out);
        self.end = None;
        Ok(())
    }

    /// First derivatives at the current time, with the inputs as the last step ended (or as set
    /// since): F_t, F_t_norm, a and l_m from the state derivative (dF_t/dt, da/dt, dl_m/dt = v_m),
    /// v_m too with fibre mass (dv_m/dt); the others (v_m of the massless model, alpha, eps_t, F_act,
    /// F_pas, algebraic in the state and the path) by central differences along the state derivative
    /// and the path, extrapolated ([`FD_TAU`]).
    fn output_derivatives(&mut self, v: &Values, requests: &[(u32, u32)], out: &mut [f64], _ctx: &Context) -> Result<(), Failure> {
        let (Some(m), Some(s)) = (&self.muscle, &self.state) else {
            return Err(not_initialized());
        };
        let (now, rates) = match self.end {
            Some(e) => e,
            None => {
                let (i, r, _, _) = step_inputs(v);
                (i, r)
            }
        };
        let s = m.conform(s, now.l_mt).map_err(failure)?;
        let d = m.derivatives(&s, &now).map_err(failure)?;
        let f0 = m.f0();
        let with_mass = m.with_mass();
        // The outputs at +-FD_TAU along the state derivative, the path moving as over the step.
        let mut fd: Option<[(vr::Real, f64); 9]> = None;
        let along = || -> Result<[(vr::Real, f64); 9], Failure> {
            let at = |tau: f64| -> Result<[(vr::Real, f64); 9], Failure> {
                let i = now.at(&rates, tau);
                let st = MuscleState {
                    a: (s.a + tau * d.da).clamp(0.0, 1.0),
                    f_t: s.f_t + tau * d.df_t,
                    l_m: s.l_m + tau * d.dl_m,
                    v_m: s.v_m + tau * d.dv_m,
                    l_mt: i.l_mt,
                };
                outputs_of(m, &st, &i)
            };
            let (hi, lo) = (at(FD_TAU)?, at(-FD_TAU)?);
            let (hi2, lo2) = (at(0.5 * FD_TAU)?, at(-0.5 * FD_TAU)?);
            Ok(std::array::from_fn(|k| {
                let (d1, d2) = ((hi[k].1 - lo[k].1) / (2.0 * FD_TAU), (hi2[k].1 - lo2[k].1) / FD_TAU);
                (hi[k].0, (4.0 * d2 - d1) / 3.0)
            }))
        };
        let o = &vrs().outputs;
        for (x, &(vr, _order)) in out.iter_mut().zip(requests) {
            *x = if vr == o.f_t.vr() {
                d.df_t
            } else if vr == o.f_t_norm.vr() {
                d.df_t / f0
            } else if vr == o.a.vr() {
                d.da
            } else if vr == o.l_m.vr() {
                d.dl_m
            } else if vr == o.v_m.vr() && with_mass {
                d.dv_m
            } else {
                let diff = match fd {
                    Some(x) => x,
                    None => *fd.insert(along()?),
                };
                // (the layer passes Real outputs only, and every one is in the list)
                let dx = diff.iter().find(|(h, _)| h.vr() == vr).map(|&(_, dx)| dx);
                dx.ok_or_else(|| Failure::Error(format!("value reference {vr} is not an output")))?
            };
        }
        Ok(())
    }
}

fmi2_export::export_fmi2!(MuscleFmu);

/// Extra HTML for the FMU's documentation page.
pub const DOCUMENTATION: &str = "<p>Inputs: excitation u, path length l_mt and speed v_mt (SI). \
The initial state after fmi2ExitInitializationMode is the static equilibrium of fibre and tendon for a_start and the start inputs. \
Outputs are given at the end of each step with l_mt extrapolated by v_mt; setting new inputs updates them (direct feedthrough of l_mt).</p>\
<p>Input derivatives (canInterpolateInputs, orders 1 and 2; fmi2SetRealInputDerivatives): set at a communication point, they \
hold for the next step only. Over it u(t) = u + du tau + d2u tau^2/2 (tau = t - t_n), clamped to [0, 1], and the path is \
l_mt + v tau + dv tau^2/2 + j tau^3/6 with speed v + dv tau + j tau^2/2, where v is the first derivative of l_mt if set (then v_mt's \
value is not used; the FMU warns once if the two differ) and v_mt otherwise, dv the second derivative of l_mt if set and the first \
of v_mt otherwise (a warning, once, if both are set and differ), and j the second derivative of v_mt (each 0 if not set; l_mt's third derivative is refused with fmi2Error). Every curve set, \
curves = chapter with either contraction model too, steps over these polynomials. \
Without derivatives: u held, l_mt extrapolated with v_mt, as before.</p>\
<p>Output derivatives (maxOutputDerivativeOrder = 1) of every output at the current time, with the inputs as the last step ended \
or as set since: F_t, F_t_norm, a, l_m (and v_m with fibre mass) from the state derivative, the others by central differences \
(1 and 0.5 us, Richardson-extrapolated) along the state derivative and the path.</p>\
<p>Curve sets (curves): 1 = chapter (the default: the chapter's model as chosen by active_force_length, force_velocity and \
contraction); 2 = thelen2003, 3 = millard2012, 4 = degroote2016: OpenSim 4.6's Thelen2003Muscle, Millard2012EquilibriumMuscle \
(damped or, with fiber_damping = 0, undamped) and DeGrooteFregly2016Muscle, written from opensim-core's sources: their curves, \
constant-height pennation, activation dynamics, minimum activation and initial equilibrium, with states activation and fibre \
length. Their constants are parameters under OpenSim's names; each description says which set uses it. \
tests/test_opensim_curves.py runs them against OpenSim 4.6 itself.</p>";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_real_output_is_paired_with_a_value_once() {
        let v = Values::from_start(description());
        let (m, i) = (physics_from(&v).unwrap(), inputs_from(&v));
        let o = m.outputs(&m.equilibrium(0.0, &i).unwrap(), &i).unwrap();
        let mut paired: Vec<u32> = vrs().outputs.with(&o).map(|(h, _)| h.vr()).to_vec();
        paired.sort();
        let outputs: Vec<u32> = description().variables.iter().filter(|v| v.causality == C::Output).map(|v| v.vr).collect();
        assert_eq!(paired, outputs);
        assert_eq!(description().by_name("contraction").unwrap().vr, vrs().contraction.vr());
        assert_eq!(description().by_name("F_t_norm").unwrap().vr, vrs().outputs.f_t_norm.vr());
    }
}
