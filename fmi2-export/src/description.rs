//! The one source of truth of an FMU's interface: its variable table.
//!
//! Getters, setters, start values, the call-state rules for setting, the GUID and
//! `modelDescription.xml` are all derived from a [`Description`], so the XML and the
//! binary cannot drift apart.

pub use crate::capabilities::Capabilities;
use std::borrow::Cow;
use std::fmt::Write as _;

/// A name or description: a literal, or generated when the table is built (owned by the table, so
/// it is freed with it; see [`crate::statics`]).
pub type Text = Cow<'static, str>;

/// Base type of a scalar variable. Integers and enumerations share one value-reference space
/// (both are read and written with `fmi2GetInteger`/`fmi2SetInteger`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Type {
    Real,
    Integer,
    /// An enumeration, naming one of [`Description::enumerations`] by its index.
    Enumeration(usize),
    Boolean,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
}

impl Causality {
    /// The standard's name, as the `causality` attribute writes it.
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    /// The standard's name, as the `variability` attribute writes it.
    pub fn name(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// A start value, in the variable's base type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    None,
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// One scalar variable of the table.
#[derive(Clone, Debug)]
pub struct Variable {
    pub name: Text,
    /// Value reference; dense from 0 within each value-reference space (Real, Integer+Enumeration,
    /// Boolean), in table order. [`Description::validate`] checks this.
    pub vr: u32,
    pub ty: Type,
    pub causality: Causality,
    pub variability: Variability,
    pub start: Start,
    /// A unit name from [`UNITS`] (Real only); empty for none.
    pub unit: &'static str,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub nominal: Option<f64>,
    pub description: Text,
    /// For outputs: the value references (Real) of the inputs this output depends on directly
    /// within a communication point (feedthrough). Empty means it depends on the FMU's state only.
    pub depends_on: Cow<'static, [u32]>,
}

impl Variable {
    /// The FMI 2.0 default of `initial` for this causality/variability (spec table 4.2.3 of
    /// section 2.2.7); we never write a non-default `initial`.
    pub fn initial(&self) -> Option<Initial> {
        match (self.causality, self.variability) {
            (Causality::Input, _) => None,
            (Causality::Parameter, _) => Some(Initial::Exact),
            (Causality::CalculatedParameter, _) => Some(Initial::Calculated),
            (Causality::Output, Variability::Constant) | (Causality::Local, Variability::Constant) => Some(Initial::Exact),
            (Causality::Output, _) | (Causality::Local, _) => Some(Initial::Calculated),
        }
    }

    /// Value-reference space this variable lives in.
    pub fn space(&self) -> Space {
        match self.ty {
            Type::Real => Space::Real,
            Type::Integer | Type::Enumeration(_) => Space::Integer,
            Type::Boolean => Space::Boolean,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Space {
    Real,
    Integer,
    Boolean,
}

/// An enumeration type (`<TypeDefinitions><SimpleType><Enumeration>`); items are numbered from 1.
#[derive(Clone, Debug)]
pub struct Enumeration {
    pub name: &'static str,
    pub description: &'static str,
    /// (name, description); item k (from 0) has the value k + 1.
    pub items: &'static [(&'static str, &'static str)],
}

impl Enumeration {
    /// The items with their values, "1 = massless, 2 = with_mass" with `eq` " = ": the one formatter of
    /// them, for the variable's description in the XML (`eq` " = ", the form masters parse: the items are
    /// nowhere else in it, see [`crate::xml`]), the HTML page and the refusals of `fmi2SetInteger` ("=").
    pub fn item_list(&self, eq: &str) -> String {
        let mut s = String::new();
        for (k, (name, _)) in self.items.iter().enumerate() {
            if k > 0 {
                s.push_str(", ");
            }
            let _ = write!(s, "{}{}{}", k + 1, eq, name);
        }
        s
    }
}

/// A unit with its exponents of the SI base units and a factor/offset to them
/// (`value_in_base_units = factor * value + offset`).
#[derive(Clone, Copy, Debug)]
pub struct Unit {
    pub name: &'static str,
    /// Exponents of kg, m, s, A, K, mol, cd, rad.
    pub base: [i8; 8],
    pub factor: f64,
    pub offset: f64,
    /// An optional display unit (name, factor): display = factor * value.
    pub display: Option<(&'static str, f64)>,
}

const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;
/// Standard gravity, the gram-force factor: 1 gf = 9.80665e-3 N (CGPM 1901).
pub const GRAM_FORCE_IN_N: f64 = 9.80665e-3;

/// Every unit an FMU of ours may declare. `[kg, m, s, A, K, mol, cd, rad]`.
pub const UNITS: &[Unit] = &[
    Unit { name: "1", base: [0; 8], factor: 1.0, offset: 0.0, display: None },
    Unit { name: "s", base: [0, 0, 1, 0, 0, 0, 0, 0], factor: 1.0, offset: 0.0, display: Some(("ms", 1e3)) },
    Unit { name: "kg", base: [1, 0, 0, 0, 0, 0, 0, 0], factor: 1.0, offset: 0.0, display: None },
    Unit { name: "m", base: [0, 1, 0, 0, 0, 0, 0, 0], factor: 1.0, offset: 0.0, display: Some(("mm", 1e3)) },
    Unit { name: "m2", base: [0, 2, 0, 0, 0, 0, 0, 0], factor: 1.0, offset: 0.0, display: Some(("mm2", 1e6)) },
    Unit { name: "m4", base: [0, 4, 0, 0, 0, 0, 0, 0], factor: 1.0, offset: 0.0, display: Some(("mm4", 1e12)) },
    Unit { name: "mm", base: [0, 1, 0, 0, 0, 0, 0, 0], factor: 1e-3, offset: 0.0, display: None },
    Unit { name: "mm/s", base: [0, 1, -1, 0, 0, 0, 0, 0], factor: 1e-3, offset: 0.0, display: None },
    Unit { name: "g", base: [1, 0, 0, 0, 0, 0, 0, 0], factor: 1e-3, offset: 0.0, display: None },
    Unit { name: "m/s", base: [0, 1, -1, 0, 0, 0, 0, 0], factor: 1.0, offset: 0.0, display: None },
    Unit { name: "N", base: [1, 1, -2, 0, 0, 0, 0, 0], factor: 1.0, offset: 0.0, display: None },
    Unit { name: "N.s/m", base: [1, 0, -1, 0, 0, 0, 0, 0], factor: 1.0, offset: 0.0, display: None },
    Unit { name: "N/m", base: [1, 0, -2, 0, 0, 0, 0, 0], factor: 1.0, offset: 0.0, display: None },
    Unit { name: "N.m", base: [1, 2, -2, 0, 0, 0, 0, 0], factor: 1.0, offset: 0.0, display: None },
    Unit { name: "Pa", base: [1, -1, -2, 0, 0, 0, 0, 0], factor: 1.0, offset: 0.0, display: None },
    Unit { name: "MPa", base: [1, -1, -2, 0, 0, 0, 0, 0], factor: 1e6, offset: 0.0, display: None },
    Unit { name: "rad", base: [0, 0, 0, 0, 0, 0, 0, 1], factor: 1.0, offset: 0.0, display: Some(("deg", DEG_PER_RAD)) },
    Unit { name: "rad/s", base: [0, 0, -1, 0, 0, 0, 0, 1], factor: 1.0, offset: 0.0, display: Some(("deg/s", DEG_PER_RAD)) },
    Unit { name: "deg", base: [0, 0, 0, 0, 0, 0, 0, 1], factor: 1.0 / DEG_PER_RAD, offset: 0.0, display: None },
    Unit { name: "deg/s", base: [0, 0, -1, 0, 0, 0, 0, 1], factor: 1.0 / DEG_PER_RAD, offset: 0.0, display: None },
    Unit { name: "deg/s2", base: [0, 0, -2, 0, 0, 0, 0, 1], factor: 1.0 / DEG_PER_RAD, offset: 0.0, display: None },
    // Gram-force ("grams tension" of the ocular literature).
    Unit { name: "gf", base: [1, 1, -2, 0, 0, 0, 0, 0], factor: GRAM_FORCE_IN_N, offset: 0.0, display: None },
    // gf per degree: (9.80665e-3 N) / (pi/180 rad).
    Unit { name: "gf/deg", base: [1, 1, -2, 0, 0, 0, 0, -1], factor: GRAM_FORCE_IN_N * DEG_PER_RAD, offset: 0.0, display: None },
    Unit { name: "gf.s/deg", base: [1, 1, -1, 0, 0, 0, 0, -1], factor: GRAM_FORCE_IN_N * DEG_PER_RAD, offset: 0.0, display: None },
    Unit { name: "gf.s2/deg", base: [1, 1, 0, 0, 0, 0, 0, -1], factor: GRAM_FORCE_IN_N * DEG_PER_RAD, offset: 0.0, display: None },
    Unit { name: "N.m/rad", base: [1, 2, -2, 0, 0, 0, 0, -1], factor: 1.0, offset: 0.0, display: None },
    Unit { name: "N.m.s/rad", base: [1, 2, -1, 0, 0, 0, 0, -1], factor: 1.0, offset: 0.0, display: None },
];

pub fn unit(name: &str) -> Option<&'static Unit> {
    UNITS.iter().find(|u| u.name == name)
}

/// Default experiment written to the XML.
#[derive(Clone, Copy, Debug)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub tolerance: f64,
    pub step_size: f64,
}

/// Everything static about one FMU.
#[derive(Clone, Debug)]
pub struct Description {
    pub model_name: &'static str,
    /// Name of the shared library (without `.so`) and of the .fmu file's binary.
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub author: &'static str,
    pub version: &'static str,
    pub default_experiment: DefaultExperiment,
    /// The model-dependent capability flags (input and output derivatives); the layer's are
    /// [`crate::capabilities::LAYER`].
    pub capabilities: Capabilities,
    pub enumerations: Vec<Enumeration>,
    pub variables: Vec<Variable>,
    /// What is derived from the rest once (the GUID, the table's validity), and the GUID computed ahead of
    /// time if the FMU gives one: `Default::default()`, or
    /// `DescriptionCache::ahead_of_time(fmi2_export::committed_guid!("<modelIdentifier>"))`.
    pub guid_cache: DescriptionCache,
}

/// The values a [`Description`] derives from its table once, held in the description itself (so they are
/// freed with it, see [`crate::statics`]), and the GUID computed ahead of time.
///
/// Why ahead of time: the GUID is a hash of the whole modelDescription.xml, and writing and hashing that
/// costs about 7 ms for TibiaStress's 1.2 MB (2,170 variables), more than everything else an
/// instantiation does. A master that loads the library afresh for every instance (FMPy's `FMU2Slave`
/// does) paid it in every `fmi2Instantiate`. The GUID of the committed `modelDescription/<Name>.xml`,
/// read at compile time ([`crate::committed_guid!`]), is the table's GUID as long as that file is current,
/// which the test every FMU crate runs holds ([`crate::committed_model_description_is_current`] compares
/// both the file and this GUID with the table's). `fmi2Instantiate` accepts a GUID equal to it without
/// computing anything; any other GUID is compared with the computed one (so a binary built while the
/// committed XML was stale still accepts the XML `cargo xtask fmu` packs with it).
#[derive(Clone, Debug, Default)]
pub struct DescriptionCache {
    /// Written by [`Description::guid`] ([`crate::guid`]).
    pub(crate) guid: std::sync::OnceLock<String>,
    valid: std::sync::OnceLock<Result<(), String>>,
    pub(crate) ahead: Option<&'static str>,
}

impl DescriptionCache {
    /// A cache whose GUID is known ahead of time (see the type's documentation).
    pub const fn ahead_of_time(guid: &'static str) -> DescriptionCache {
        DescriptionCache { guid: std::sync::OnceLock::new(), valid: std::sync::OnceLock::new(), ahead: Some(guid) }
    }

    /// The GUID given ahead of time, if any.
    pub fn ahead(&self) -> Option<&'static str> {
        self.ahead
    }

    /// Whether the GUID has been computed (written and hashed the XML) yet.
    pub fn guid_computed(&self) -> bool {
        self.guid.get().is_some()
    }
}

/// A cheap hasher for the name check of [`Description::validate`] (the table's own names, not an attacker's:
/// SipHash's protection is not needed, and it was a third of the check's cost). FxHash's multiply-rotate
/// over 8-byte words.
#[derive(Default)]
struct NameHasher(u64);

impl std::hash::Hasher for NameHasher {
    fn write(&mut self, bytes: &[u8]) {
        const K: u64 = 0x517c_c1b7_2722_0a95;
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            let w = u64::from_le_bytes(c.try_into().expect("8 bytes"));
            self.0 = (self.0.rotate_left(5) ^ w).wrapping_mul(K);
        }
        for &b in chunks.remainder() {
            self.0 = (self.0.rotate_left(5) ^ b as u64).wrapping_mul(K);
        }
    }
    fn finish(&self) -> u64 {
        self.0
    }
}

/// The release that every FMU's `version` names (`[workspace.package] version` in Cargo.toml) and its date, the
/// XML's `generationDateAndTime`.
pub struct Release {
    pub version: &'static str,
    /// xs:dateTime in UTC.
    pub date_and_time: &'static str,
}

/// A date declared with the version rather than the build's clock or the commit's: the XML, and the GUID that
/// hashes it, stay the same from build to build and from commit to commit, and the committed
/// modelDescription/*.xml stays current. Raise both together (a test compares `version` with Cargo's).
pub const RELEASE: Release = Release { version: "0.1.0", date_and_time: "2026-12-15T00:00:00Z" };

/// Log categories every FMU of ours declares (the names Reference-FMUs use).
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logEvents", "Calls of the FMI functions and model events"),
    ("logStatusWarning", "Messages that come with fmi2Warning"),
    ("logStatusDiscard", "Messages that come with fmi2Discard"),
    ("logStatusError", "Messages that come with fmi2Error"),
    ("logStatusFatal", "Messages that come with fmi2Fatal"),
];

impl Description {
    /// Checks the table's own consistency. Call it from each FMU's tests; the export layer also
    /// refuses to instantiate an FMU whose table is invalid.
    pub fn validate(&self) -> Result<(), String> {
        let mut next = [0u32; 3];
        let mut names: std::collections::HashSet<&str, std::hash::BuildHasherDefault<NameHasher>> =
            std::collections::HashSet::with_capacity_and_hasher(self.variables.len(), Default::default());
        // Real value references that are inputs, for the check of `depends_on` (one pass, not a search of
        // the table per dependency: TibiaStress has 1,628 outputs of 36 dependencies each).
        let mut real_input = Vec::new();
        for v in self.variables.iter().filter(|v| v.space() == Space::Real) {
            let k = v.vr as usize;
            if k >= real_input.len() {
                real_input.resize(k + 1, false);
            }
            real_input[k] |= v.causality == Causality::Input;
        }
        let (mut last_unit, mut last_deps): (&str, &[u32]) = ("", &[]);
        let has_real = |c: Causality| self.variables.iter().any(|v| v.ty == Type::Real && v.causality == c);
        if self.capabilities.can_interpolate_inputs() && !has_real(Causality::Input) {
            return Err("canInterpolateInputs without a Real input".into());
        }
        if self.capabilities.max_output_derivative_order > 0 && !has_real(Causality::Output) {
            return Err("maxOutputDerivativeOrder > 0 without a Real output".into());
        }
        for (k, e) in self.enumerations.iter().enumerate() {
            if self.enumerations[..k].iter().any(|x| x.name == e.name) {
                return Err(format!("enumeration type '{}' appears twice", e.name));
            }
        }
        for v in &self.variables {
            if !names.insert(v.name.as_ref()) {
                return Err(format!("variable name '{}' appears twice", v.name));
            }
            let k = v.space() as usize;
            if v.vr != next[k] {
                return Err(format!(
                    "variable '{}' has value reference {} but {} was expected (dense, in table order)",
                    v.name, v.vr, next[k]
                ));
            }
            next[k] += 1;
            // (a unit, or a dependency list, the same as the variable before's was checked with it)
            if !v.unit.is_empty() && !std::ptr::eq(v.unit, last_unit) && unit(v.unit).is_none() {
                return Err(format!("variable '{}' has unknown unit '{}'", v.name, v.unit));
            }
            last_unit = v.unit;
            if !v.unit.is_empty() && v.ty != Type::Real {
                return Err(format!("variable '{}': only Real variables carry a unit", v.name));
            }
            let needs_start = matches!(v.causality, Causality::Input | Causality::Parameter) || v.variability == Variability::Constant;
            let has_start = v.start != Start::None;
            if needs_start != has_start {
                return Err(format!("variable '{}': {} start value", v.name, if needs_start { "needs a" } else { "must not have a" }));
            }
            let start_ok = matches!(
                (v.ty, v.start),
                (_, Start::None)
                    | (Type::Real, Start::Real(_))
                    | (Type::Integer, Start::Integer(_))
                    | (Type::Enumeration(_), Start::Integer(_))
                    | (Type::Boolean, Start::Boolean(_))
            );
            if !start_ok {
                return Err(format!("variable '{}': start value of the wrong type", v.name));
            }
            if let Type::Enumeration(e) = v.ty {
                let Some(en) = self.enumerations.get(e) else {
                    return Err(format!("variable '{}': unknown enumeration {}", v.name, e));
                };
                if let Start::Integer(s) = v.start {
                    if s < 1 || s as usize > en.items.len() {
                        return Err(format!("variable '{}': start {} is not an item of {}", v.name, s, en.name));
                    }
                }
            }
            if let (Some(lo), Some(hi)) = (v.min, v.max) {
                if !(lo <= hi) {
                    return Err(format!("variable '{}': min > max", v.name));
                }
            }
            if let Start::Real(s) = v.start {
                if !s.is_finite() || v.min.is_some_and(|lo| s < lo) || v.max.is_some_and(|hi| s > hi) {
                    return Err(format!("variable '{}': start {} outside [min, max] or not finite", v.name, s));
                }
            }
            if v.causality == Causality::Input && v.variability != Variability::Continuous && v.ty == Type::Real {
                return Err(format!("variable '{}': Real inputs are continuous", v.name));
            }
            let deps: &[u32] = &v.depends_on;
            let same_deps = std::ptr::eq(deps, last_deps) && v.causality == Causality::Output;
            last_deps = if v.causality == Causality::Output { deps } else { &[] };
            for &d in if same_deps { &[][..] } else { deps } {
                let ok = real_input.get(d as usize).copied().unwrap_or(false);
                if !ok || v.causality != Causality::Output {
                    return Err(format!("variable '{}': depends_on {} is not a Real input of an output", v.name, d));
                }
            }
        }
        Ok(())
    }

    /// [`Description::validate`], computed once.
    pub fn validated(&self) -> Result<(), &str> {
        self.guid_cache.valid.get_or_init(|| self.validate()).as_ref().map(|_| ()).map_err(|e| e.as_str())
    }

    /// Number of variables in each value-reference space.
    pub fn counts(&self) -> [usize; 3] {
        let mut n = [0usize; 3];
        for v in &self.variables {
            n[v.space() as usize] += 1;
        }
        n
    }

    pub fn find(&self, space: Space, vr: u32) -> Option<&Variable> {
        // Tables are dense per space, so a linear index map would do; tables are small and this
        // is only used on slow paths (messages, checks) — the fast path indexes by vr directly.
        self.variables.iter().find(|v| v.space() == space && v.vr == vr)
    }

    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// A short plain-text table of the variables, for documentation.
    pub fn variable_table_text(&self) -> String {
        let mut s = String::new();
        for v in &self.variables {
            let _ = writeln!(s, "{:<28} {:?} {:?} [{}] {}", v.name, v.causality, v.ty, v.unit, v.description);
        }
        s
    }
}

impl Variable {
    /// A Real variable; `start` is required for inputs and parameters, absent otherwise.
    pub fn real(
        name: impl Into<Text>,
        causality: Causality,
        variability: Variability,
        start: Option<f64>,
        unit: &'static str,
        description: impl Into<Text>,
    ) -> Variable {
        Variable {
            name: name.into(),
            vr: 0,
            ty: Type::Real,
            causality,
            variability,
            start: start.map(Start::Real).unwrap_or(Start::None),
            unit,
            min: None,
            max: None,
            nominal: None,
            description: description.into(),
            depends_on: Cow::Borrowed(&[]),
        }
    }

    pub fn integer(
        name: impl Into<Text>,
        causality: Causality,
        variability: Variability,
        start: Option<i32>,
        description: impl Into<Text>,
    ) -> Variable {
        Variable {
            ty: Type::Integer,
            start: start.map(Start::Integer).unwrap_or(Start::None),
            ..Variable::real(name, causality, variability, None, "", description)
        }
    }

    /// An enumeration of [`Description::enumerations`]`[e]`; items count from 1.
    pub fn enumeration(
        name: impl Into<Text>,
        e: usize,
        causality: Causality,
        variability: Variability,
        start: Option<i32>,
        description: impl Into<Text>,
    ) -> Variable {
        Variable { ty: Type::Enumeration(e), ..Variable::integer(name, causality, variability, start, description) }
    }

    pub fn boolean(
        name: impl Into<Text>,
        causality: Causality,
        variability: Variability,
        start: Option<bool>,
        description: impl Into<Text>,
    ) -> Variable {
        Variable {
            ty: Type::Boolean,
            start: start.map(Start::Boolean).unwrap_or(Start::None),
            ..Variable::real(name, causality, variability, None, "", description)
        }
    }

    pub fn range(mut self, min: Option<f64>, max: Option<f64>) -> Variable {
        self.min = min;
        self.max = max;
        self
    }

    /// The inputs this output depends on directly (copied into the table).
    pub fn depends(mut self, on: &[u32]) -> Variable {
        self.depends_on = Cow::Owned(on.to_vec());
        self
    }
}

#[cfg(test)]
mod tests {
    use super::{Enumeration, RELEASE};

    #[test]
    fn the_release_date_belongs_to_the_workspace_version() {
        assert_eq!(RELEASE.version, env!("CARGO_PKG_VERSION"), "raise RELEASE with the workspace version, and its date");
        // xs:dateTime, UTC: YYYY-MM-DDThh:mm:ssZ
        let d = RELEASE.date_and_time.as_bytes();
        let digits = [0, 1, 2, 3, 5, 6, 8, 9, 11, 12, 14, 15, 17, 18];
        assert!(d.len() == 20 && digits.iter().all(|&k| d[k].is_ascii_digit()), "{}", RELEASE.date_and_time);
        assert!(d[4] == b'-' && d[7] == b'-' && d[10] == b'T' && d[13] == b':' && d[16] == b':' && d[19] == b'Z');
    }

    #[test]
    fn enumeration_items_are_listed_with_their_values_from_one() {
        let e = Enumeration { name: "E", description: "", items: &[("a", "first"), ("b", ""), ("with_mass", "")] };
        assert_eq!(e.item_list(" = "), "1 = a, 2 = b, 3 = with_mass");
        assert_eq!(e.item_list("="), "1=a, 2=b, 3=with_mass");
        assert_eq!(Enumeration { items: &[("only", "")], ..e }.item_list(" = "), "1 = only");
    }
}
