//! The horizontal saccadic eye plant of the chapter's section 3 as an FMI 2.0 Co-Simulation FMU:
//! the variable table and the glue to [`biomech::ocular`]. No physics here.
//!
//! Units are the chapter's (degrees, gram-force, mm, g), declared with their SI factors.

use biomech::ocular::{NeuralDrive, OcularError, OcularParams, OcularPlant, OcularState, PulseStep};
use fmi2_export::statics::UnloadCell;
use fmi2_export::{
    vr, Causality as C, Context, DefaultExperiment, Description, Failure, Model, TableBuilder, Values, Var, Variability as V,
};
use serde::{Deserialize, Serialize};

fmi2_export::choice! {
    /// `neural_input`: where the innervations come from.
    pub enum NeuralInput = "NeuralInput": "Source of the innervations" {
        PulseStep = "pulse_step": "The internal pulse-step generator",
        Inputs = "inputs": "The inputs n1, n2 (held over each step)",
    }
}

fmi2_export::choice! {
    /// `pulse_step`: how the internal pulse-step is set.
    pub enum PulseStepSource = "PulseStepSource": "How the pulse-step is set" {
        Rule = "rule": "From the amplitude: steps from the static equilibrium at the target, a burst saturating with the amplitude, a slide, width solved to land on the target",
        Explicit = "explicit": "From pulse_width, pulse_height, step1, step2, antagonist_pulse",
    }
}

/// A fixed parameter of start `start` within [min, max].
fn par(name: &'static str, start: f64, unit: &'static str, min: Option<f64>, max: Option<f64>, desc: &'static str) -> Var<vr::Real> {
    Var::real(name, C::Parameter, V::Fixed, Some(start), unit, desc).range(min, max)
}

/// A parameter whose bounds are `factor` below and above its published value.
fn scaled(name: &'static str, start: f64, unit: &'static str, published: f64, factor: f64, desc: &'static str) -> Var<vr::Real> {
    par(name, start, unit, Some(published / factor), Some(published * factor), desc)
}

fn calc(name: &'static str, unit: &'static str, desc: &'static str) -> Var<vr::Real> {
    Var::real(name, C::CalculatedParameter, V::Fixed, None, unit, desc)
}

fn out(name: &'static str, unit: &'static str, desc: &'static str) -> Var<vr::Real> {
    Var::real(name, C::Output, V::Continuous, None, unit, desc)
}

/// Enderle & Zhou's (2010) activation time constant, s: the reference of `tau_act`'s bounds.
const ENDERLE_TAU_ACT: f64 = 9e-3;

fmi2_export::variables! {
    /// The variable table, declared once: value references by meaning, in table order, with their
    /// variables (defaults from `d`).
    pub struct Vrs(d: &OcularParams) {
        pub n: [vr::Real; 2] = [
            Var::real(
                "n1",
                C::Input,
                V::Continuous,
                Some(d.primary_innervation),
                "1",
                "Innervation of the lateral rectus (agonist of an abducting saccade), used when neural_input = inputs",
            )
            .range(Some(0.0), Some(1.0)),
            Var::real(
                "n2",
                C::Input,
                V::Continuous,
                Some(d.primary_innervation),
                "1",
                "Innervation of the medial rectus (antagonist), used when neural_input = inputs",
            )
            .range(Some(0.0), Some(1.0)),
        ],
        pub neural_input: vr::Choice<NeuralInput> =
            Var::choice("neural_input", C::Parameter, V::Fixed, Some(NeuralInput::PulseStep), "Where the innervations come from"),
        pub pulse_step: vr::Choice<PulseStepSource> = Var::choice(
            "pulse_step",
            C::Parameter,
            V::Fixed,
            Some(PulseStepSource::Rule),
            "How the internal pulse-step is set (neural_input = pulse_step)",
        ),
        // Pulse-step parameters: innervations are normalised to [0, 1]; a pulse is at most
        // biomech's MAX_PULSE_WIDTH = 0.5 s (the longest saccades last ~150 ms); the amplitude is
        // the gaze range the plant holds (|A| <= MAX_GAZE_DEG = 45 deg: the human horizontal range, where
        // Collins measured fixation tensions; the main sequence is tested to 40 deg); the mismatch factors
        // go to 5 (a product beyond 0.5 s or an innervation beyond 1 is refused at initialization); the
        // onset is simulation time, bounded only so that a mistyped value is caught.
        pub amplitude: vr::Real = par(
            "amplitude",
            10.0,
            "deg",
            Some(-biomech::ocular::params::MAX_GAZE_DEG),
            Some(biomech::ocular::params::MAX_GAZE_DEG),
            "Saccade amplitude A from the primary position (pulse_step = rule; 0.5 <= |A| <= 45: the plant holds gaze within +-45 deg, \
             the human horizontal range; main sequence tested from 1 to 40 deg); positive abducts",
        ),
        pub onset: vr::Real = par("onset", d.rule.onset, "s", Some(0.0), Some(100.0), "Pulse onset time"),
        pub pulse_width_factor: vr::Real = par(
            "pulse_width_factor",
            1.0,
            "1",
            Some(0.0),
            Some(5.0),
            "Pulse-width mismatch: the rule's width times this (1: matched; Figure 7 glissades)",
        ),
        pub pulse_height_factor: vr::Real = par(
            "pulse_height_factor",
            1.0,
            "1",
            Some(0.0),
            Some(5.0),
            "Pulse-height mismatch: the rule's height times this (1: matched; the product must stay <= 1)",
        ),
        pub pulse_width: vr::Real = par("pulse_width", 0.018, "s", Some(0.0), Some(0.5), "Pulse width (pulse_step = explicit)"),
        pub pulse_height: vr::Real = par(
            "pulse_height",
            EXPLICIT_PULSE_HEIGHT,
            "1",
            Some(0.0),
            Some(1.0),
            "Agonist innervation during the pulse (pulse_step = explicit)",
        ),
        pub step: [vr::Real; 2] = [
            par(
                "step1",
                d.primary_innervation,
                "1",
                Some(0.0),
                Some(1.0),
                "Lateral rectus innervation after the pulse (pulse_step = explicit)",
            ),
            par(
                "step2",
                d.primary_innervation,
                "1",
                Some(0.0),
                Some(1.0),
                "Medial rectus innervation after the pulse (pulse_step = explicit)",
            ),
        ],
        pub antagonist_pulse: vr::Real = par(
            "antagonist_pulse",
            0.0,
            "1",
            Some(0.0),
            Some(1.0),
            "Antagonist innervation during the pulse (pulse_step = explicit; 0: inhibited, Enderle & Zhou 2010)",
        ),
        pub burst_half_amplitude: vr::Real = par(
            "burst_half_amplitude",
            d.rule.burst_half_amplitude,
            "deg",
            Some(1.0),
            Some(200.0),
            "Rule: amplitude at which the saccadic burst B(A) = A/(A_half + A) is half saturated (burst neurons, Van Gisbergen \
             et al. 1981); the agonist pulse is s_ag + B (1 - s_ag), the antagonist's s_ant (1 - B). 25 deg: calibrated to the \
             main sequence",
        ),
        pub slide_fraction: vr::Real = par(
            "slide_fraction",
            d.rule.slide_fraction,
            "1",
            Some(0.0),
            Some(1.0),
            "Rule: depth of the agonist's slide below its step at the end of the pulse, a fraction of the pulse's excess over the \
             step (0: plain pulse-step; the eye then creeps onto the target)",
        ),
        pub slide_tau: vr::Real =
            par("slide_tau", d.rule.slide_tau, "s", Some(1e-3), Some(0.5), "Rule: time constant of the slide's recovery to the step"),
        // Bounds of the plant parameters: every one is a factor of its published value, wide
        // enough for every published set and for parameter studies, narrow enough that the plant
        // stays a human eye (and the pulse-width search of the initialization within its budget,
        // biomech::ocular::sim::PULSE_WIDTH_STEP_BUDGET, which still ends anything beyond it in
        // fmi2Error). The stiffest direction is the muscle-mass mode, time constant
        // M/(g (F0 (1 + 1/A)/v0 + B_pm rho)) = 4.5e-5 s by default: M/10, F0 x10 and B_pm x10 at
        // once (with J_g/10 and the shortest time constants) need 10 times the default's work, and
        // M = 6.5e-6 g (4e4 times shorter, the fuzz finding of issue 13) is refused here.
        pub j_g: vr::Real = scaled(
            "J_g",
            d.j_g,
            "gf.s2/deg",
            d.j_g,
            10.0,
            "Globe inertia J_g (Bahill 1980, Enderle & Zhou 2010: 2.2e-3 N s2/m at r = 11 mm). Bounds 1/10 to 10 times that: \
             a 7.5 g globe of 12 mm radius (2/5 m r^2) is within a factor 2 of it",
        ),
        pub b_g: vr::Real = scaled(
            "B_g",
            d.b_g,
            "gf.s/deg",
            d.b_g,
            100.0,
            "Globe viscosity B_g (Bahill 1980: 3.1 N s/m). Bounds 1/100 to 100 times that: the published values differ \
             10 times (Enderle & Zhou 2010: 0.327 N s/m)",
        ),
        pub k_g: vr::Real = scaled(
            "K_g",
            d.k_g,
            "gf/deg",
            d.k_g,
            100.0,
            "Globe elasticity K_g (Bahill 1980: 25 N/m; Enderle & Zhou 2010: 16.34 N/m). Bounds 1/100 to 100 times Bahill's",
        ),
        pub f0: vr::Real = scaled(
            "F0",
            d.muscles[0].f0,
            "gf",
            d.muscles[0].f0,
            10.0,
            "Maximal active tension of each rectus (UPAT lateral rectus, 1.471 N). Bounds 1/10 to 10 times that \
             (15-1500 gf; at 1/10 no innervation holds the eye 10 deg out)",
        ),
        pub mass: vr::Real = scaled(
            "M",
            d.muscles[0].mass,
            "g",
            d.muscles[0].mass,
            10.0,
            "Mass of each rectus M (density 1060 kg/m3 x PCSA (F0 / 0.3 MPa) x l0). Bounds 1/10 to 10 times that \
             (0.025-2.5 g; MRI volumes of the human horizontal recti, about 0.7 cm3 (Clark & Demer 2016), weigh 0.7 g); \
             the muscle-mass mode's time constant is proportional to M, and below 1/10 the plant gets too stiff for the \
             explicit integrator (initialization would end in its work budget)",
        ),
        pub b_pm: vr::Real = scaled(
            "B_pm",
            d.muscles[0].b_pm,
            "gf.s/deg",
            d.muscles[0].b_pm,
            100.0,
            "Passive muscle viscosity B_pm (Enderle & Zhou 2010, 0.5 N s/m). Bounds 1/100 to 100 times that \
             (Enderle's agonist viscosity, 5.6 N s/m, is 11 times it)",
        ),
        // Time constants: 1/10 to 10 times Enderle & Zhou's (2010) 9 ms activation and 5.4 ms
        // deactivation (the default activation, 18 ms, is calibrated at twice theirs).
        pub tau_act: vr::Real = scaled(
            "tau_act",
            d.tau_act,
            "s",
            ENDERLE_TAU_ACT,
            10.0,
            "Activation time constant tau_1 (rising innervation; calibrated to the main sequence, twice Enderle & Zhou's \
             2010 9 ms). Bounds 1/10 to 10 times theirs",
        ),
        pub tau_deact: vr::Real = scaled(
            "tau_deact",
            d.tau_deact,
            "s",
            d.tau_deact,
            10.0,
            "Deactivation time constant tau_2 (falling innervation; Enderle & Zhou 2010: 5.4 ms). Bounds 1/10 to 10 times that",
        ),
        // Innervations are normalised firing rates, [0, 1] by definition (0 and 1 themselves are
        // refused at initialization for the primary level: the eye could not be held).
        pub primary_innervation: vr::Real = par(
            "primary_innervation",
            d.primary_innervation,
            "1",
            Some(0.0),
            Some(1.0),
            "Innervation of both recti at the primary position (chapter: 0.17; normalised, 0 < n < 1)",
        ),
        // calculated parameters: the pulse-step in use
        pub used_width: vr::Real =
            calc("pulse_width_used", "s", "Pulse width in use (from the rule, with its mismatch factor, or explicit)"),
        pub used_height: vr::Real = calc("pulse_height_used", "1", "Agonist pulse height in use"),
        pub used_step: [vr::Real; 2] = [
            calc("step1_used", "1", "Lateral rectus step innervation in use"),
            calc("step2_used", "1", "Medial rectus step innervation in use"),
        ],
        pub used_antagonist: vr::Real = calc("antagonist_pulse_used", "1", "Antagonist innervation during the pulse in use"),
        pub used_slide: vr::Real = calc(
            "slide_used",
            "1",
            "Agonist slide in use: its innervation minus its step at the end of the pulse (decays with slide_tau; 0 when explicit)",
        ),
        // outputs
        pub theta: vr::Real = out("theta", "deg", "Horizontal eye position theta (abduction positive)"),
        pub theta_dot: vr::Real = out("theta_dot", "deg/s", "Eye velocity"),
        pub f_t: [vr::Real; 2] = [out("F_t1", "gf", "Lateral rectus tendon force"), out("F_t2", "gf", "Medial rectus tendon force")],
        pub a: [vr::Real; 2] = [out("a1", "1", "Lateral rectus activation"), out("a2", "1", "Medial rectus activation")],
        pub l_m: [vr::Real; 2] = [out("l_m1", "mm", "Lateral rectus muscle length"), out("l_m2", "mm", "Medial rectus muscle length")],
        pub v_m: [vr::Real; 2] =
            [out("v_m1", "mm/s", "Lateral rectus lengthening speed"), out("v_m2", "mm/s", "Medial rectus lengthening speed")],
        pub n_applied: [vr::Real; 2] = [
            out("n1_applied", "1", "Lateral rectus innervation driving the plant now").depends(&[n[0]]),
            out("n2_applied", "1", "Medial rectus innervation driving the plant now").depends(&[n[1]]),
        ],
    }
}

fn build() -> (Description, Vrs) {
    let mut t = TableBuilder::default();
    let vrs = Vrs::declare(&mut t, &OcularParams::default());
    let desc = Description {
        model_name: "OcularPlant",
        model_identifier: "OcularPlant",
        description: "Horizontal saccadic eye plant (Martin & Schovanec, section 3): globe with lateral and medial rectus Hill-type \
                      musculotendons with muscle mass, driven by pulse-step innervation; the chapter's 10 states",
        author: "biomech FMU project",
        version: env!("CARGO_PKG_VERSION"),
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 0.3, tolerance: 1e-8, step_size: 1e-4 },
        capabilities: fmi2_export::Capabilities::NONE,
        enumerations: t.enumerations,
        variables: t.variables,
        guid_cache: fmi2_export::DescriptionCache::ahead_of_time(fmi2_export::committed_guid!("OcularPlant")),
    };
    (desc, vrs)
}

/// Default agonist pulse of the explicit pulse-step (pulse_step = explicit).
const EXPLICIT_PULSE_HEIGHT: f64 = 0.8;

fn table() -> &'static (Description, Vrs) {
    static T: UnloadCell<(Description, Vrs)> = UnloadCell::new();
    T.get_or_init(|| {
        TABLE_BUILDS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        build()
    })
}

static TABLE_BUILDS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// How many times this library has built its variable table (once per load; again after an unload
/// freed it), for the tests that count an instance's set-up (`tests/init_cost.rs`). Not part of the
/// FMU's interface (the cdylib exports the FMI functions only).
pub fn table_builds() -> u64 {
    TABLE_BUILDS.load(std::sync::atomic::Ordering::Relaxed)
}

/// The FMU's model: the plant, its state and the pulse-step (None: innervation from the inputs).
#[derive(Clone, Serialize, Deserialize, Default)]
pub struct OcularFmu {
    plant: Option<OcularPlant>,
    state: Option<OcularState>,
    pulse: Option<PulseStep>,
}

fn failure(e: OcularError) -> Failure {
    match e {
        OcularError::InvalidParameter { .. }
        | OcularError::InvalidPulseStep { .. }
        | OcularError::Muscle(_)
        | OcularError::NoPulseWidth { .. }
        | OcularError::NoEquilibrium { .. }
        | OcularError::BudgetExceeded { .. } => Failure::Error(e.to_string()),
        _ => Failure::Discard(e.to_string()),
    }
}

fn params_from(v: &Values) -> OcularParams {
    let r = &table().1;
    let x = |k: vr::Real| v[k];
    let mut p = OcularParams {
        j_g: x(r.j_g),
        b_g: x(r.b_g),
        k_g: x(r.k_g),
        tau_act: x(r.tau_act),
        tau_deact: x(r.tau_deact),
        primary_innervation: x(r.primary_innervation),
        ..OcularParams::default()
    };
    p.rule.onset = x(r.onset);
    p.rule.burst_half_amplitude = x(r.burst_half_amplitude);
    p.rule.slide_fraction = x(r.slide_fraction);
    p.rule.slide_tau = x(r.slide_tau);
    for m in &mut p.muscles {
        m.f0 = x(r.f0);
        m.mass = x(r.mass);
        m.b_pm = x(r.b_pm);
    }
    p
}

/// The pulse-step in use, from the rule (with its mismatch factors) or explicit.
fn pulse_from(plant: &OcularPlant, v: &Values) -> Result<PulseStep, Failure> {
    let r = &table().1;
    let x = |k: vr::Real| v[k];
    let primary = plant.tonic_innervation(0.0).map_err(failure)?;
    let ps = if v.choice(r.pulse_step)? == PulseStepSource::Explicit {
        let agonist = if x(r.step[0]) >= x(r.step[1]) { 0 } else { 1 };
        PulseStep::reciprocal(
            agonist,
            x(r.onset),
            x(r.pulse_width),
            primary,
            x(r.pulse_height),
            x(r.antagonist_pulse),
            [x(r.step[0]), x(r.step[1])],
        )
        .map_err(failure)?
    } else {
        let matched = plant.pulse_step_for(x(r.amplitude)).map_err(failure)?;
        let agonist = if x(r.amplitude) > 0.0 { 0 } else { 1 };
        let mut ps = matched.with_onset(x(r.onset)).map_err(failure)?;
        ps = ps.with_width(matched.width * x(r.pulse_width_factor)).map_err(failure)?;
        ps.pulse[agonist] *= x(r.pulse_height_factor);
        ps.validate().map_err(|e| {
            Failure::Error(format!("{} (pulse_height_factor {} makes the pulse {})", e, x(r.pulse_height_factor), ps.pulse[agonist]))
        })?;
        ps
    };
    Ok(ps)
}

impl OcularFmu {
    fn drive(&self, v: &Values) -> [f64; 2] {
        let r = &table().1;
        match &self.pulse {
            Some(_) => [0.0; 2], // set by the caller from the pulse at the right time
            None => [v[r.n[0]], v[r.n[1]]],
        }
    }

    fn write_outputs(&self, v: &mut Values, n_now: [f64; 2]) -> Result<(), Failure> {
        let (Some(plant), Some(s)) = (&self.plant, &self.state) else {
            return Err(Failure::Error("the plant is not initialized".into()));
        };
        let _ = plant;
        let r = &table().1;
        let put = |v: &mut Values, k: vr::Real, x: f64| v[k] = x;
        put(v, r.theta, s.theta());
        put(v, r.theta_dot, s.velocity());
        for i in 0..2 {
            put(v, r.f_t[i], s.tendon_force(i));
            put(v, r.a[i], s.activation(i));
            put(v, r.l_m[i], s.muscle_length(i));
            put(v, r.v_m[i], s.muscle_velocity(i));
            put(v, r.n_applied[i], n_now[i]);
        }
        Ok(())
    }
}

impl Model for OcularFmu {
    fn description() -> &'static Description {
        &table().0
    }

    fn new() -> Self {
        OcularFmu::default()
    }

    fn initialize(&mut self, v: &mut Values, _ctx: &Context) -> Result<(), Failure> {
        // Whatever stops initialization is in the parameters or start values: an error.
        self.initialize_from(v).map_err(|f| match f {
            Failure::Discard(m) | Failure::Error(m) => Failure::Error(m),
        })
    }

    fn do_step(&mut self, v: &mut Values, t: f64, h: f64, _ctx: &Context) -> Result<(), Failure> {
        self.step(v, t, h)
    }

    fn update_outputs(&mut self, v: &mut Values, _ctx: &Context) -> Result<(), Failure> {
        if self.pulse.is_none() {
            let n = self.drive(v);
            let r = &table().1;
            v[r.n_applied[0]] = n[0];
            v[r.n_applied[1]] = n[1];
        }
        Ok(())
    }
}

impl OcularFmu {
    fn initialize_from(&mut self, v: &mut Values) -> Result<(), Failure> {
        let r = &table().1;
        let plant = OcularPlant::new(params_from(v)).map_err(failure)?;
        let internal = v.choice(r.neural_input)? == NeuralInput::PulseStep;
        let mut v1 = v.clone();
        let (pulse, n0) = if internal {
            let ps = pulse_from(&plant, v)?;
            let agonist = if ps.step[0] >= ps.step[1] { 0 } else { 1 };
            v1[r.used_width] = ps.width;
            v1[r.used_height] = ps.pulse[agonist];
            v1[r.used_step[0]] = ps.step[0];
            v1[r.used_step[1]] = ps.step[1];
            v1[r.used_antagonist] = ps.pulse[1 - agonist];
            v1[r.used_slide] = ps.slide[agonist];
            (Some(ps), ps.initial)
        } else {
            let n = [v[r.n[0]], v[r.n[1]]];
            v1[r.used_width] = 0.0;
            v1[r.used_height] = 0.0;
            v1[r.used_step[0]] = n[0];
            v1[r.used_step[1]] = n[1];
            v1[r.used_antagonist] = 0.0;
            v1[r.used_slide] = 0.0;
            (None, n)
        };
        // The start: the static equilibrium of the innervation before the pulse (or of the start
        // inputs), so the eye does not drift.
        let state = plant.equilibrium(n0).map_err(failure)?;
        let fresh = OcularFmu { plant: Some(plant), state: Some(state), pulse };
        let t0 = 0.0;
        let n_now = fresh.pulse.as_ref().map(|p| p.eval(t0)).unwrap_or(n0);
        fresh.write_outputs(&mut v1, n_now)?;
        *v = v1;
        *self = fresh;
        Ok(())
    }

    fn step(&mut self, v: &mut Values, t: f64, h: f64) -> Result<(), Failure> {
        let (Some(plant), Some(s)) = (&self.plant, &self.state) else {
            return Err(Failure::Error("the plant is not initialized".into()));
        };
        let mut s1 = *s;
        let held = self.drive(v);
        let drive = match &self.pulse {
            Some(p) => NeuralDrive::PulseStep(p),
            None => NeuralDrive::Held(held),
        };
        plant.advance(&mut s1, t, h, drive).map_err(failure)?;
        let n_now = self.pulse.as_ref().map(|p| p.eval(t + h)).unwrap_or(held);
        let next = OcularFmu { state: Some(s1), ..self.clone() };
        let mut v1 = v.clone();
        next.write_outputs(&mut v1, n_now)?;
        self.state = Some(s1);
        *v = v1;
        Ok(())
    }
}

fmi2_export::export_fmi2!(OcularFmu);

/// Extra HTML for the FMU's documentation page.
pub const DOCUMENTATION: &str =
    "<p>The chapter's 10-state plant x = [theta, theta', l_m1, l_m1', l_m2, l_m2', F_t1, F_t2, a1, a2] in degrees, \
gram-force and mm. Muscle 1 is the lateral rectus (agonist of an abducting saccade, theta increasing), muscle 2 the medial rectus. \
After fmi2ExitInitializationMode the plant is in static equilibrium with the innervation before the pulse (or the start inputs). \
With pulse_step = rule the pulse-slide-step for the amplitude is derived, not tuned per amplitude: the step levels hold the eye \
at the target (a static-equilibrium solve), the burst saturates with the amplitude (B = A/(A_half + A), burst_half_amplitude), \
the agonist slides below its step after the pulse (slide_fraction, slide_tau), and the width is solved so that the eye's first \
stop is on the target (a secant, 3 trial widths for the default plant); amplitudes beyond +-45 deg are refused; \
pulse_width_factor and pulse_height_factor mismatch it (Figure 7). The width search has a fixed work budget \
(integrator steps per trial width and in all, 57 and 557 times what the default plant needs): a plant too stiff for it \
ends fmi2ExitInitializationMode in fmi2Error with a message naming the likely parameter. Every plant parameter is \
bounded to a factor of its published value (see the variable descriptions). Parameter sources: biomech/src/ocular.</p>";
