//! The tibia stress post-processor of the chapter's section 4.1 as an FMI 2.0 Co-Simulation FMU:
//! the variable table and the glue to [`biomech::stress`]. No physics here.
//!
//! A stateless FMU: at every communication point its outputs are the stresses of the loads on its
//! inputs at that instant (direct feedthrough), the chapter's "frozen" gait model.

use biomech::stress::{
    Cortex, MuscleLoad, MuscleReactions, PreparedTibia, ResidualPolicy, SectionShape, Side, StressError, StressOptions, StressResult,
    TibiaGeometry, TibiaLoads, Vec3,
};
use fmi2_export::statics::UnloadCell;
use fmi2_export::{
    vr, Causality as C, Context, Declare, DefaultExperiment, Description, DescriptionCache, Failure, Model, TableBuilder, Text, Values,
    Var, Variability as V,
};
use serde::{Deserialize, Serialize};
use std::sync::Mutex;

/// Output slots for sections; `n_sections` may be at most this (FMI 2.0 has no arrays whose size
/// is a parameter, so the table holds the most and slots past `n_sections` repeat the last section).
pub const N_MAX: usize = 101;
/// Muscle force inputs (force and attachment point each); a muscle with zero force is left out.
pub const N_MUSCLES: usize = 4;
/// The cortices' names in the outputs' names, in the order of the sections' `cortex` ([`Cortex::ALL`]).
const CORTEX: [&str; 4] = ["anterior", "posterior", "medial", "lateral"];
const AXES: [&str; 3] = ["zeta", "eta", "xi"];

/// Vertices of the `section = polygon` outer contour and of its hole (FMI 2.0 has no variable-size arrays).
pub const N_POLYGON: usize = 16;

fmi2_export::choice! {
    /// The item type of `side`: the physics' [`Side`].
    pub enum SideChoice for Side = "Side": "Which tibia" {
        Right = "right": "Right tibia: +xi is lateral",
        Left = "left": "Left tibia: +xi is medial",
    }
}

fmi2_export::choice! {
    /// `reactions`: which [`MuscleReactions`] (the chapter's with `knee_couple_fraction`).
    pub enum Reactions = "MuscleReactions": "How the joint loads relate to the muscle forces" {
        Chapter = "chapter": "The chapter: joint loads are the skeleton's joint reactions; each muscle force is balanced by R_k1 = -F_k/2 at both joints and a couple R_k2",
        Included = "included": "The joint loads already balance the muscle forces; nothing is added",
    }
}

fmi2_export::choice! {
    /// `residual`: which [`ResidualPolicy`] (`reject` with the two tolerances).
    pub enum Residual = "Residual": "A net force/moment left on the bone" {
        Distribute = "distribute": "Spread along the bone by its mass, the section areas (the d'Alembert load of its weight and inertia)",
        Ankle = "ankle": "Taken up at the ankle centre (sections computed from the knee side, as the chapter's formulas)",
        Reject = "reject": "A discard if it exceeds residual_force_tol / residual_moment_tol",
        Uniform = "uniform": "Spread uniformly as a force and a couple per length (the distribute of before issue 14)",
    }
}

fmi2_export::choice! {
    /// The item type of the `site_*` outputs: the physics' [`Cortex`].
    pub enum CortexChoice for Cortex = "Cortex": "A cortex point of a section" {
        Anterior = "anterior": "",
        Posterior = "posterior": "",
        Medial = "medial": "",
        Lateral = "lateral": "",
    }
}

fmi2_export::choice! {
    /// `section`: which [`SectionShape`] (`polygon` with its rings).
    pub enum Section = "Section": "The cross-sections" {
        Parametric = "parametric": "The parametric tibia: a hollow rounded triangle varying along the bone, symmetric about eta (I_eta_xi = 0)",
        Polygon = "polygon": "One polygon (polygon[k], and hole[k] if hole_n > 0) all along the bone, e.g. an unsymmetric closed-form section",
        Published = "published": "Published adult tibiae (Bertsatos, csg-toolkit 1.4.2): an elliptical annulus with the mean area and principal second moments at 20-80 % of the length, principal axes turning along the shaft (I_eta_xi not 0; its sign is not in the data)",
    }
}

/// The default polygon: an unequal angle (a 60 x 20 mm leg along eta and a 20 x 20 mm leg on it along xi),
/// whose principal axes are not eta and xi (I_eta_xi = -1.2e-7 m^4), in m.
const DEFAULT_POLYGON: [[f64; 2]; 6] = [[0.0, 0.0], [0.060, 0.0], [0.060, 0.020], [0.020, 0.020], [0.020, 0.040], [0.0, 0.040]];

/// The Real inputs: knee and ankle force and moment, and per muscle its force and attachment point.
const N_INPUTS: usize = 4 * 3 + N_MUSCLES * 6;
/// Their value references (the inputs come first in the table), on which every output depends.
static INPUT_VRS: [u32; N_INPUTS] = {
    let mut v = [0; N_INPUTS];
    let mut k = 0;
    while k < N_INPUTS {
        v[k] = k as u32;
        k += 1;
    }
    v
};

/// The concatenation of `parts`, allocated once.
fn cat(parts: &[&str]) -> String {
    let mut s = String::with_capacity(parts.iter().map(|p| p.len()).sum());
    for p in parts {
        s.push_str(p);
    }
    s
}

/// A Real input of the tibia frame, start `start`.
fn input(name: String, start: f64, unit: &'static str, d: String) -> Var<vr::Real> {
    Var::real(name, C::Input, V::Continuous, Some(start), unit, d)
}

/// A vector input `<what>_<axis>`, start 0.
fn vec_input(what: &str, unit: &'static str, d: &str) -> [Var<vr::Real>; 3] {
    AXES.map(|ax| input(format!("{what}_{ax}"), 0.0, unit, format!("{d}, {ax} component (tibia frame)")))
}

fn par(name: &'static str, start: f64, unit: &'static str, min: Option<f64>, max: Option<f64>, d: &'static str) -> Var<vr::Real> {
    Var::real(name, C::Parameter, V::Fixed, Some(start), unit, d).range(min, max)
}

/// Vertex `k` (from 0) of a ring of the section = polygon, (eta, xi).
fn vertex(ring: &str, k: usize, start: [f64; 2], what: &str) -> [Var<vr::Real>; 2] {
    std::array::from_fn(|a| {
        let ax = ["eta", "xi"][a];
        Var::real(
            format!("{ring}[{}].{ax}", k + 1),
            C::Parameter,
            V::Fixed,
            Some(start[a]),
            "m",
            format!("Vertex {} of the {what} (section = polygon), {ax} coordinate in the tibia frame", k + 1),
        )
    })
}

fn calc(name: String, unit: &'static str, d: &'static str) -> Var<vr::Real> {
    Var::real(name, C::CalculatedParameter, V::Fixed, None, unit, d)
}

/// An output; every one depends on all the inputs.
fn out(name: String, unit: &'static str, d: Text) -> Var<vr::Real> {
    Var::real(name, C::Output, V::Continuous, None, unit, d).depends_on_static(&INPUT_VRS)
}

/// The stress `what` at the four cortices of every section, `<what>_<cortex>[k]` (`num[k]` is k as text).
fn per_cortex<'a>(num: &'a [String], what: &'a str, d: [&'static str; 4]) -> impl Declare<Handles = Vec<[vr::Real; 4]>> + 'a {
    // (added as they are made: an array of four declarations moved into the table afterwards costs TibiaStress's
    // fmi2Instantiate a tenth more instructions)
    fmi2_export::family(move |t| {
        (1..=N_MAX)
            .map(|k| {
                let k = num[k].as_str();
                std::array::from_fn(|c| t.add(out(cat(&[what, "_", CORTEX[c], "[", k, "]"]), "MPa", Text::Borrowed(d[c]))))
            })
            .collect()
    })
}

/// The description of an output at each cortex, in CORTEX's order.
macro_rules! at_cortices {
    ($d:literal) => {
        [
            concat!($d, " at the anterior cortex of the section"),
            concat!($d, " at the posterior cortex of the section"),
            concat!($d, " at the medial cortex of the section"),
            concat!($d, " at the lateral cortex of the section"),
        ]
    };
}

/// A [`Peak`] of the literal name `$name`, whose site is `site_<name>` (a literal: a choice's handle holds
/// its name for messages).
macro_rules! peak {
    ($t:ident, $name:literal, $d:literal) => {
        Peak::declare($t, $name, concat!("site_", $name), $d)
    };
}

fmi2_export::variables! {
    /// Muscle slot `k` (from 0): its force and attachment point inputs, in table order.
    pub struct MuscleSlot(k: usize) {
        pub force: [vr::Real; 3] =
            vec_input(&format!("muscle[{}].F", k + 1), "N", "Force of a muscle on the tibia (zero: the muscle is left out)"),
        // A default attachment on the axis, inside the bone, so an unused slot is valid.
        pub point: [vr::Real; 3] = std::array::from_fn(|a| {
            let ax = AXES[a];
            let start = if a == 0 { 0.1 * (k + 1) as f64 } else { 0.0 };
            input(
                format!("muscle[{}].r_{ax}", k + 1),
                start,
                "m",
                format!("Attachment point A_k of muscle {}, {ax} coordinate (tibia frame, from the knee centre)", k + 1),
            )
        }),
    }

    /// The geometry of section `k` (its number as text, from 1): calculated parameters, in table order.
    /// Their names are put together by concatenation (format! cost a third of a millisecond here, in every
    /// fmi2Instantiate of a master that loads the library per instance), their descriptions are static (the
    /// section is the name's index).
    pub struct SectionGeometry(k: &str) {
        pub zeta: vr::Real =
            calc(cat(&["zeta[", k, "]"]), "m", "Position of the section from the knee centre (sections past n_sections repeat the last)"),
        pub area: vr::Real = calc(
            cat(&["A[", k, "]"]),
            "m2",
            "Area A of the section (the cortex; the whole equivalent section with section = published)",
        ),
        pub i_eta: vr::Real = calc(cat(&["I_eta[", k, "]"]), "m4", "Second moment I_eta of the section about its centroidal eta axis"),
        pub i_xi: vr::Real = calc(cat(&["I_xi[", k, "]"]), "m4", "Second moment I_xi of the section about its centroidal xi axis"),
        pub i_eta_xi: vr::Real = calc(cat(&["I_eta_xi[", k, "]"]), "m4", "Product of inertia I_eta_xi of the section"),
    }

    /// A peak stress `name` on the bone: its value, where along the bone, at which cortex (`site`).
    pub struct Peak(name: &str, site: &'static str, d: &str) {
        pub sigma: vr::Real = out(name.to_string(), "MPa", d.to_string().into()),
        pub zeta: vr::Real = out(format!("zeta_{name}"), "m", format!("Where: position along the bone of {name}").into()),
        pub site: vr::Choice<CortexChoice> =
            Var::choice(site, C::Output, V::Discrete, None, format!("Where: cortex of {name}")).depends_on_static(&INPUT_VRS),
    }

    /// The variable table, declared once: value references by meaning, in table order, with their variables
    /// (`num[k]` is k as text, for the per-section names).
    pub struct Vrs(num: &[String]) {
        pub knee_force: [vr::Real; 3] =
            vec_input("F_knee", "N", "Knee joint reaction force on the tibia at the knee centre C_1 (the chapter's F_b)"),
        pub knee_moment: [vr::Real; 3] = vec_input("M_knee", "N.m", "Knee joint reaction moment on the tibia"),
        pub ankle_force: [vr::Real; 3] =
            vec_input("F_ankle", "N", "Ankle joint reaction force on the tibia at the ankle centre C_n (-F_b when collinear)"),
        pub ankle_moment: [vr::Real; 3] = vec_input("M_ankle", "N.m", "Ankle joint reaction moment on the tibia"),
        pub muscles: [MuscleSlot; N_MUSCLES] = fmi2_export::family(|t| std::array::from_fn(|k| MuscleSlot::declare(t, k))),
        pub length: vr::Real = par(
            "length",
            biomech::stress::tibia::DEFAULT_LENGTH,
            "m",
            Some(0.0),
            None,
            "Tibia length L, knee centre C_1 to ankle centre C_n (default: the shank of the 76 kg model, REFERENCE-DATA.md section 3)",
        ),
        pub knee_couple_fraction: vr::Real = par(
            "knee_couple_fraction",
            1.0,
            "1",
            Some(0.0),
            Some(1.0),
            "Share of each muscle's balancing couple R_k2 taken at the knee (the rest at the ankle); reactions = chapter only",
        ),
        pub attachment_tolerance: vr::Real = par(
            "attachment_tolerance",
            0.03,
            "m",
            Some(0.0),
            Some(0.1),
            "How far an attachment may lie outside the bone's outer contour (2-D gait models put origins on the line of action)",
        ),
        pub residual_force_tol: vr::Real =
            par("residual_force_tol", 1.0, "N", Some(0.0), None, "Net force on the bone accepted by residual = reject"),
        pub residual_moment_tol: vr::Real =
            par("residual_moment_tol", 0.1, "N.m", Some(0.0), None, "Net moment about C_1 accepted by residual = reject"),
        pub n_sections: vr::Integer = Var::integer(
            "n_sections",
            C::Parameter,
            V::Fixed,
            Some(51),
            "Number N of cross sections, evenly spaced from the knee to the ankle centre",
        )
        .range(Some(2.0), Some(N_MAX as f64)),
        pub side: vr::Choice<SideChoice> =
            Var::choice("side", C::Parameter, V::Fixed, Some(Side::Right), "Which tibia (names the medial and lateral cortex)"),
        pub reactions: vr::Choice<Reactions> = Var::choice(
            "reactions",
            C::Parameter,
            V::Fixed,
            Some(Reactions::Chapter),
            "How the joint loads relate to the muscle forces",
        ),
        pub residual: vr::Choice<Residual> = Var::choice(
            "residual",
            C::Parameter,
            V::Fixed,
            Some(Residual::Distribute),
            "What to do with a net force/moment left on the bone (its weight and inertia)",
        ),
        pub section: vr::Choice<Section> = Var::choice(
            "section",
            C::Parameter,
            V::Fixed,
            Some(Section::Parametric),
            "The cross-sections: the parametric tibia, one polygon all along the bone, or the published adult tibia",
        ),
        pub polygon_n: vr::Integer = Var::integer(
            "polygon_n",
            C::Parameter,
            V::Fixed,
            Some(DEFAULT_POLYGON.len() as i32),
            "Vertices of the section = polygon outer contour (the first polygon_n of polygon[k])",
        )
        .range(Some(3.0), Some(N_POLYGON as f64)),
        /// (eta, xi) of each vertex of the outer contour and of the hole.
        pub polygon: [[vr::Real; 2]; N_POLYGON] =
            std::array::from_fn(|k| vertex("polygon", k, DEFAULT_POLYGON.get(k).copied().unwrap_or([0.0; 2]), "outer contour")),
        pub hole_n: vr::Integer =
            Var::integer("hole_n", C::Parameter, V::Fixed, Some(0), "Vertices of the hole of the section = polygon (0: a solid section)")
                .range(Some(0.0), Some(N_POLYGON as f64)),
        pub hole: [[vr::Real; 2]; N_POLYGON] = std::array::from_fn(|k| vertex("hole", k, [0.0; 2], "hole")),
        // About 2,100 of the table's 2,245 variables are the per-section ones below.
        pub sections: Vec<SectionGeometry> = fmi2_export::family(|t| (1..=N_MAX).map(|k| SectionGeometry::declare(t, &num[k])).collect()),
        /// [section][cortex]
        pub sigma: Vec<[vr::Real; 4]> = per_cortex(num, "sigma", at_cortices!("Axial normal stress sigma_zeta (tension positive)")),
        pub tau_zeta_eta: Vec<[vr::Real; 4]> =
            per_cortex(num, "tau_zeta_eta", at_cortices!("Shear stress tau_zeta_eta (transverse shear plus torsion)")),
        pub tau_zeta_xi: Vec<[vr::Real; 4]> =
            per_cortex(num, "tau_zeta_xi", at_cortices!("Shear stress tau_zeta_xi (transverse shear plus torsion)")),
        pub sigma_nm: Vec<[vr::Real; 4]> =
            per_cortex(num, "sigma_nm", at_cortices!("Axial normal stress without muscle forces (the chapter's NM case)")),
        /// The largest tensile and compressive stress, with and without muscles.
        pub peaks: [Peak; 4] = fmi2_export::family(|t| {
            [
                peak!(t, "sigma_max", "Largest tensile axial stress on the bone (most positive sigma_zeta)"),
                peak!(t, "sigma_min", "Largest compressive axial stress on the bone (most negative sigma_zeta)"),
                peak!(t, "sigma_nm_max", "Largest tensile axial stress without muscle forces (NM)"),
                peak!(t, "sigma_nm_min", "Largest compressive axial stress without muscle forces (NM)"),
            ]
        }),
    }
}

fn build() -> (Description, Vrs) {
    let mut t = TableBuilder::default();
    t.variables.reserve(2300);
    let num: Vec<String> = (0..=N_MAX).map(|k| k.to_string()).collect();
    let vrs = Vrs::declare(&mut t, &num);
    let d = Description {
        model_name: "TibiaStress",
        model_identifier: "TibiaStress",
        description: "Tibia stress post-processor (Martin & Schovanec, section 4.1): internal forces and moments at N sections from joint \
                      reactions and muscle forces, normal stress of biaxial bending and shear at the four cortices, with and without muscles",
        author: "biomech FMU project",
        version: env!("CARGO_PKG_VERSION"),
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 1.0, tolerance: 1e-6, step_size: 1e-3 },
        capabilities: fmi2_export::Capabilities::NONE,
        enumerations: t.enumerations,
        variables: t.variables,
        guid_cache: DescriptionCache::ahead_of_time(fmi2_export::committed_guid!("TibiaStress")),
    };
    (d, vrs)
}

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

pub fn vrs() -> &'static Vrs {
    &table().1
}

/// How many prepared geometries are kept (a sweep over lengths or section counts evicts the oldest).
const PREPARED_KEPT: usize = 4;

/// The prepared sections for `geometry` and `n` sections, built once per loaded library and copied out.
/// Why: building them is most of an initialisation (0.4 ms for 51 sections since issue 11; it was 0.2 s
/// with the canal search of every section), and masters that keep the library loaded instantiate the
/// same tibia again and again (one instance per run of a sweep or a co-simulation): a further instance
/// then initialises in about 0.03 ms. The copy is the same value a fresh build gives (the build is
/// deterministic), so results do not depend on the cache; it is freed with the library (a master that
/// loads the library per instance, FMPy's FMU2Slave, builds it every time).
fn prepared_tibia(geometry: &TibiaGeometry, n: usize) -> Result<PreparedTibia, StressError> {
    type Kept = Mutex<Vec<(TibiaGeometry, usize, PreparedTibia)>>;
    static KEPT: UnloadCell<Kept> = UnloadCell::new();
    let kept = KEPT.get_or_init(|| Mutex::new(Vec::new()));
    let lock = || kept.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, _, p)) = lock().iter().find(|(g, k, _)| g == geometry && *k == n) {
        return Ok(p.clone());
    }
    let p = PreparedTibia::new(geometry, n)?;
    let mut k = lock();
    if k.len() >= PREPARED_KEPT {
        k.remove(0);
    }
    k.push((geometry.clone(), n, p.clone()));
    Ok(p)
}

/// The FMU's model: the tibia's prepared sections and the analysis options.
#[derive(Clone, Serialize, Deserialize, Default)]
pub struct StressFmu {
    prepared: Option<PreparedTibia>,
    options: Option<StressOptions>,
}

fn vec3(v: &Values, vr: &[vr::Real; 3]) -> Vec3 {
    Vec3 { zeta: v[vr[0]], eta: v[vr[1]], xi: v[vr[2]] }
}

fn loads_from(v: &Values) -> TibiaLoads {
    let r = vrs();
    let muscles = (0..N_MUSCLES)
        .map(|k| MuscleLoad {
            name: format!("muscle[{}]", k + 1),
            attachment: vec3(v, &r.muscles[k].point),
            force: vec3(v, &r.muscles[k].force),
        })
        .filter(|m| m.force != Vec3::default())
        .collect();
    TibiaLoads {
        knee_force: vec3(v, &r.knee_force),
        knee_moment: vec3(v, &r.knee_moment),
        ankle_force: vec3(v, &r.ankle_force),
        ankle_moment: vec3(v, &r.ankle_moment),
        muscles,
    }
}

/// Bad geometry or options are errors; loads the bone cannot carry as given (an attachment off the
/// bone, unbalanced loads under `reject`) are discards of that step.
fn failure(e: StressError) -> Failure {
    match e {
        StressError::AttachmentOutsideBone { .. } | StressError::Unbalanced { .. } | StressError::NonFinite(_) => {
            Failure::Discard(e.to_string())
        }
        _ => Failure::Error(e.to_string()),
    }
}

impl StressFmu {
    fn compute(&self, v: &mut Values) -> Result<(), Failure> {
        let (Some(prep), Some(opts)) = (&self.prepared, &self.options) else {
            return Err(Failure::Error("the stress model is not initialized".into()));
        };
        let loads = loads_from(v);
        let with = prep.analyse(&loads, opts).map_err(failure)?;
        let nm = prep.analyse(&loads, &StressOptions { include_muscles: false, ..*opts }).map_err(failure)?;
        let r = vrs();
        let mut out = v.clone();
        let last = with.sections.len() - 1;
        for k in 0..N_MAX {
            let (s, snm) = (&with.sections[k.min(last)], &nm.sections[k.min(last)]);
            for c in 0..4 {
                out[r.sigma[k][c]] = s.cortex[c].sigma_mpa;
                out[r.tau_zeta_eta[k][c]] = s.cortex[c].tau_zeta_eta_mpa;
                out[r.tau_zeta_xi[k][c]] = s.cortex[c].tau_zeta_xi_mpa;
                out[r.sigma_nm[k][c]] = snm.cortex[c].sigma_mpa;
            }
        }
        let put = |out: &mut Values, p: &Peak, e: biomech::stress::Extreme| {
            out[p.sigma] = e.sigma_mpa;
            out[p.zeta] = e.zeta;
            out.set_choice(p.site, e.site);
        };
        put(&mut out, &r.peaks[0], with.peak_tension);
        put(&mut out, &r.peaks[1], with.peak_compression);
        put(&mut out, &r.peaks[2], nm.peak_tension);
        put(&mut out, &r.peaks[3], nm.peak_compression);
        *v = out;
        Ok(())
    }
}

fn geometry_outputs(v: &mut Values, result: &StressResult) {
    let r = vrs();
    let last = result.sections.len() - 1;
    for k in 0..N_MAX {
        let s = &result.sections[k.min(last)];
        let g = &r.sections[k];
        v[g.zeta] = s.zeta;
        v[g.area] = s.area;
        v[g.i_eta] = s.i_eta;
        v[g.i_xi] = s.i_xi;
        v[g.i_eta_xi] = s.i_eta_xi;
    }
}

impl Model for StressFmu {
    fn description() -> &'static Description {
        &table().0
    }

    fn new() -> Self {
        StressFmu::default()
    }

    fn initialize(&mut self, v: &mut Values, _ctx: &Context) -> Result<(), Failure> {
        let r = vrs();
        let ring = |n: vr::Integer, vr: &[[vr::Real; 2]; N_POLYGON]| -> Vec<[f64; 2]> {
            vr[..(v[n].clamp(0, N_POLYGON as i32) as usize)].iter().map(|p| [v[p[0]], v[p[1]]]).collect()
        };
        let shape = match v.choice(r.section)? {
            Section::Parametric => SectionShape::Parametric,
            Section::Polygon => {
                let holes = if v[r.hole_n] > 0 { vec![ring(r.hole_n, &r.hole)] } else { vec![] };
                SectionShape::Polygon { outer: ring(r.polygon_n, &r.polygon), holes }
            }
            Section::Published => SectionShape::Published,
        };
        let geometry = TibiaGeometry { length: v[r.length], side: v.choice(r.side)?, shape, ..TibiaGeometry::default() };
        let n = v[r.n_sections] as usize;
        let options = StressOptions {
            n_sections: n,
            include_muscles: true,
            muscle_reactions: match v.choice(r.reactions)? {
                Reactions::Chapter => MuscleReactions::Chapter { knee_couple_fraction: v[r.knee_couple_fraction] },
                Reactions::Included => MuscleReactions::Included,
            },
            residual: match v.choice(r.residual)? {
                Residual::Distribute => ResidualPolicy::Distribute,
                Residual::Ankle => ResidualPolicy::AnkleTakesUp,
                Residual::Reject => ResidualPolicy::Reject { force_tol: v[r.residual_force_tol], moment_tol: v[r.residual_moment_tol] },
                Residual::Uniform => ResidualPolicy::Uniform,
            },
            attachment_tolerance: v[r.attachment_tolerance],
        };
        let prepared = prepared_tibia(&geometry, n).map_err(failure)?;
        // The geometry outputs (calculated parameters) from an unloaded analysis.
        let unloaded = prepared.analyse(&TibiaLoads::default(), &options).map_err(failure)?;
        let fresh = StressFmu { prepared: Some(prepared), options: Some(options) };
        let mut v1 = v.clone();
        geometry_outputs(&mut v1, &unloaded);
        fresh.compute(&mut v1)?;
        *v = v1;
        *self = fresh;
        Ok(())
    }

    fn do_step(&mut self, v: &mut Values, _t: f64, _h: f64, _ctx: &Context) -> Result<(), Failure> {
        self.compute(v)
    }

    fn update_outputs(&mut self, v: &mut Values, _ctx: &Context) -> Result<(), Failure> {
        self.compute(v)
    }
}

fmi2_export::export_fmi2!(StressFmu);

/// Extra HTML for the FMU's documentation page.
pub const DOCUMENTATION: &str = "<p>The tibia frame (all inputs): origin at the knee joint centre C_1; zeta along the bone towards the ankle \
centre C_n (at zeta = length); eta anterior; xi = zeta x eta (lateral on a right tibia). Loads are those acting ON the tibia, in N and N.m; \
attachment points in m. Stresses in MPa, tension positive. The outputs are the stresses of the loads on the inputs at each communication \
point (no state). Sections past n_sections repeat the last (ankle) section. See biomech/src/stress for the equations and the tibia shape and \
its sources.</p>";

#[cfg(test)]
mod tests {
    use super::*;

    /// Every output's dependencies are INPUT_VRS, the value references of the first N_INPUTS variables: so
    /// the inputs must come first in the declaration, and be all of them (checked here, not in every
    /// fmi2Instantiate).
    #[test]
    fn the_inputs_come_first_in_the_table() {
        let inputs: Vec<u32> = table().0.variables.iter().filter(|v| v.causality == C::Input).map(|v| v.vr).collect();
        assert_eq!(inputs, INPUT_VRS);
        assert!(table().0.variables[..N_INPUTS].iter().all(|v| v.causality == C::Input));
    }
}
