//! The generic implementation of every FMI 2.0 entry point, over a [`Model`].
//!
//! The call-state rules follow the FMI 2.0.4 standard (section 4.2.4, the state machine of a
//! co-simulation slave) in the form Reference-FMUs' `fmi2Functions.c` gives them: one mask per
//! function of the states in which the call is legal. No panic leaves this module: every entry
//! point runs its body under `catch_unwind`.

use crate::abi::*;
use crate::capabilities::LAYER;
use crate::description::{Causality, Description, Space, Type, Variability};
use crate::logger::Logger;
use crate::resource::uri_to_path;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::ffi::CStr;
use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

/// What a model call can end in besides success. On failure a model leaves its own state and the
/// values as they were before the call ("loses nothing").
#[derive(Clone, Debug, PartialEq)]
pub enum Failure {
    /// The step cannot be completed from here (bad physical input, a state out of its range):
    /// returned as fmi2Discard; the slave then reports `fmi2Terminated = true`.
    Discard(String),
    /// The instance cannot go on (bad parameters): fmi2Error.
    Error(String),
}

/// Variable values, indexed by value reference within each space, and the derivatives of the Real
/// inputs set for the next step.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Values {
    pub reals: Vec<f64>,
    pub integers: Vec<i32>,
    pub booleans: Vec<bool>,
    /// `fmi2SetRealInputDerivatives` since the last step: (value reference, order, value), one entry
    /// per (vr, order), in the order first set. See [`Values::input_derivative`].
    input_derivatives: Vec<(u32, u32, f64)>,
}

impl Values {
    /// The `order`-th time derivative of the Real input `vr` that the master set at the current
    /// communication point t_n, if it set one (FMI 2.0 section 4.2.1: "Inputs and their derivatives are
    /// set with respect to the beginning of a communication time step"), so that over the step the input
    /// is u(t) = u + du/dt (t - t_n) + ...; `None` where none was set.
    ///
    /// The layer's rule for how long one holds (the standard leaves it open): a derivative belongs to the
    /// communication point it was set at and to the next `fmi2DoStep` from there only. Every
    /// `fmi2DoStep`, whatever its outcome, ends all of them, and so does `fmi2Reset`; setting one again
    /// replaces it. `fmi2SetReal` of the input at the same point leaves its derivatives as they are
    /// (the value and its derivatives describe the same instant t_n, so the order of the two calls does
    /// not matter); a step whose inputs were set by `fmi2SetReal` alone has none, so its inputs are
    /// what the model does without derivatives (held, or as its documentation says). The derivatives
    /// are part of the FMU state (`fmi2GetFMUstate`, serialization).
    pub fn input_derivative(&self, vr: u32, order: u32) -> Option<f64> {
        self.input_derivatives.iter().find(|&&(r, o, _)| r == vr && o == order).map(|&(_, _, x)| x)
    }

    /// Whether any input derivative is set for the next step.
    pub fn has_input_derivatives(&self) -> bool {
        !self.input_derivatives.is_empty()
    }

    fn set_input_derivative(&mut self, vr: u32, order: u32, x: f64) {
        match self.input_derivatives.iter_mut().find(|(r, o, _)| *r == vr && *o == order) {
            Some(e) => e.2 = x,
            None => self.input_derivatives.push((vr, order, x)),
        }
    }

    /// `self = o.clone()`, reusing `self`'s buffers (no allocation once they are large enough).
    fn copy_from(&mut self, o: &Values) {
        self.reals.clone_from(&o.reals);
        self.integers.clone_from(&o.integers);
        self.booleans.clone_from(&o.booleans);
        self.input_derivatives.clone_from(&o.input_derivatives);
    }

    pub fn from_start(d: &Description) -> Values {
        let [nr, ni, nb] = d.counts();
        let mut v = Values { reals: vec![0.0; nr], integers: vec![0; ni], booleans: vec![false; nb], input_derivatives: vec![] };
        use crate::description::Start;
        for var in &d.variables {
            let k = var.vr as usize;
            match (var.space(), var.start) {
                (Space::Real, Start::Real(s)) => v.reals[k] = s,
                (Space::Integer, Start::Integer(s)) => v.integers[k] = s,
                (Space::Boolean, Start::Boolean(s)) => v.booleans[k] = s,
                // A computed Integer read before it is computed (after a failed initialization)
                // still lies in its declared range: an enumeration's first item, else 0 within
                // [min, max].
                (Space::Integer, Start::None) => {
                    v.integers[k] = match var.ty {
                        crate::description::Type::Enumeration(_) => 1,
                        _ => (0.0f64).max(var.min.unwrap_or(f64::MIN)).min(var.max.unwrap_or(f64::MAX)) as i32,
                    }
                }
                _ => {}
            }
        }
        v
    }
}

/// What the model sees of its environment during a call.
pub struct Context<'a> {
    pub logger: &'a Logger,
    pub resource_dir: Option<&'a Path>,
    /// The slave's time: the start time during initialization, the communication point a step
    /// starts from in `do_step`, the time reached after it in `update_outputs`.
    pub time: f64,
}

impl Context<'_> {
    pub fn warn(&self, msg: &str) {
        self.logger.status(fmi2Warning, msg);
    }
    pub fn event(&self, msg: &str) {
        self.logger.event(msg);
    }
}

/// What a model provides. The export layer owns the variable values, the call-state rules, the
/// logging and the FMU state; the model only computes.
pub trait Model: Clone + Serialize + DeserializeOwned + 'static {
    /// The static interface (build it once, in a [`crate::statics::UnloadCell`] so that it is
    /// freed when the library is unloaded).
    fn description() -> &'static Description;
    /// A model in its just-instantiated state.
    fn new() -> Self;
    /// Build the model from the parameters and start inputs in `v` and put it in its initial
    /// state; write every output. Called on `fmi2ExitInitializationMode` and, when outputs are read
    /// during initialization mode, after any change of a value.
    fn initialize(&mut self, v: &mut Values, ctx: &Context) -> Result<(), Failure>;
    /// Advance from `t` to `t + h` with the inputs in `v`; write every output.
    fn do_step(&mut self, v: &mut Values, t: f64, h: f64, ctx: &Context) -> Result<(), Failure>;
    /// Recompute outputs after inputs or tunable parameters changed at a communication point
    /// (the direct feedthrough declared in `depends_on`).
    fn update_outputs(&mut self, v: &mut Values, ctx: &Context) -> Result<(), Failure>;
    /// `fmi2GetRealOutputDerivatives`: for each `(value reference, order)` of `requests` the `order`-th
    /// time derivative of that Real output at the slave's current time (after a step: at its end, with
    /// the inputs as the step had them there, unless the master has set others since), into the same
    /// place of `out`. The layer has checked the arguments (Real outputs, orders in 1 to
    /// [`crate::description::Capabilities::max_output_derivative_order`]) and made the outputs current in
    /// `v`; it refuses a non-finite result. The default: not supported (a model that declares
    /// `max_output_derivative_order > 0` provides this).
    fn output_derivatives(&mut self, v: &Values, requests: &[(u32, u32)], out: &mut [f64], ctx: &Context) -> Result<(), Failure> {
        let _ = (v, requests, out, ctx);
        Err(Failure::Error("this model computes no output derivatives".into()))
    }
}

/// The states of a co-simulation slave (FMI 2.0.4 section 4.2.4) that an instance can be in.
/// `startAndEnd` is no instance at all; `stepInProgress` and `stepCanceled` never occur, since
/// no step of ours is asynchronous ([`LAYER`]`.can_run_asynchronuously` is false).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

impl State {
    pub const ALL: [State; 6] =
        [State::Instantiated, State::InitializationMode, State::StepComplete, State::StepFailed, State::Terminated, State::Error];

    /// The standard's name of the state.
    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "instantiated",
            State::InitializationMode => "initializationMode",
            State::StepComplete => "stepComplete",
            State::StepFailed => "stepFailed",
            State::Terminated => "terminated",
            State::Error => "error",
        }
    }
}

/// A set of states: those in which a function may be called.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Mask(u32);

impl Mask {
    pub const NONE: Mask = Mask(0);
    pub const fn of(states: &[State]) -> Mask {
        let mut bits = 0;
        let mut k = 0;
        while k < states.len() {
            bits |= 1 << states[k] as u32;
            k += 1;
        }
        Mask(bits)
    }
    pub const fn contains(self, s: State) -> bool {
        self.0 & (1 << s as u32) != 0
    }
}

/// The one table of call rules: the states in which each function may be called, as
/// Reference-FMUs' `fmi2Functions.c` masks give them for a co-simulation slave (the unit tests
/// hold this table against theirs).
pub mod mask {
    use super::Mask;
    use super::State::*;
    pub const ANY_LIVE: Mask = Mask::of(&[Instantiated, InitializationMode, StepComplete, StepFailed, Terminated, Error]);
    pub const SET_DEBUG_LOGGING: Mask = ANY_LIVE;
    pub const SETUP_EXPERIMENT: Mask = Mask::of(&[Instantiated]);
    pub const ENTER_INIT: Mask = Mask::of(&[Instantiated]);
    pub const EXIT_INIT: Mask = Mask::of(&[InitializationMode]);
    pub const TERMINATE: Mask = Mask::of(&[StepComplete, StepFailed]);
    pub const RESET: Mask = ANY_LIVE;
    /// Not in `instantiated`: nothing has a value to read before initialization mode.
    pub const GET: Mask = Mask::of(&[InitializationMode, StepComplete, StepFailed, Terminated, Error]);
    pub const SET: Mask = Mask::of(&[Instantiated, InitializationMode, StepComplete]);
    pub const FMU_STATE: Mask = ANY_LIVE;
    pub const DIRECTIONAL_DERIVATIVE: Mask = Mask::of(&[InitializationMode, StepComplete, StepFailed, Terminated, Error]);
    pub const INPUT_DERIVATIVES: Mask = Mask::of(&[Instantiated, InitializationMode, StepComplete]);
    pub const OUTPUT_DERIVATIVES: Mask = Mask::of(&[StepComplete, StepFailed, Terminated, Error]);
    pub const DO_STEP: Mask = Mask::of(&[StepComplete]);
    /// Only in `stepInProgress`, which no instance of ours is ever in ([`super::LAYER`]`.can_run_asynchronuously`).
    pub const CANCEL_STEP: Mask = Mask::NONE;
    pub const GET_STATUS: Mask = Mask::of(&[StepComplete, StepFailed, Terminated]);
}

/// Everything of an instance that an FMU state captures.
#[derive(Clone, Serialize, Deserialize)]
#[serde(bound = "M: Model")]
pub struct Core<M: Model> {
    pub state: State,
    pub time: f64,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    pub values: Values,
    /// Values changed since the model last computed its outputs.
    pub dirty: bool,
    pub last_successful_time: f64,
    pub terminated: bool,
    pub model: M,
}

impl<M: Model> Core<M> {
    fn new() -> Self {
        Core {
            state: State::Instantiated,
            time: 0.0,
            stop_time: None,
            tolerance: None,
            values: Values::from_start(M::description()),
            dirty: true,
            last_successful_time: 0.0,
            terminated: false,
            model: M::new(),
        }
    }
}

pub struct Instance<M: Model> {
    pub core: Core<M>,
    pub logger: Logger,
    pub resource_dir: Option<PathBuf>,
    /// The description's table indexed by value reference, built once per instance.
    lookup: Lookup,
    /// The copy of the values the outputs are computed into before they are committed
    /// ([`Instance::refresh`]), kept so that a refresh allocates nothing.
    scratch: Values,
}

/// The description's variables by value reference, and the Reals a model computes: what every
/// fmi2Get/fmi2Set/fmi2DoStep looks up, indexed instead of searched. Not part of the FMU state.
struct Lookup {
    /// For each space, the index in `Description::variables` of each value reference (dense).
    index: [Box<[u32]>; 3],
    /// The value references of the computed Reals (outputs, calculated parameters, locals), in table
    /// order: the values [`non_finite`] checks.
    computed_reals: Box<[u32]>,
    /// The same as runs of consecutive value references, [start, end).
    computed_runs: Box<[(u32, u32)]>,
}

/// Whether a model computes the variable's value (so a read needs the outputs current).
fn computed(causality: Causality) -> bool {
    matches!(causality, Causality::Output | Causality::CalculatedParameter | Causality::Local)
}

impl Lookup {
    /// From a validated description (dense value references per space).
    fn new(d: &Description) -> Lookup {
        let mut index: [Vec<u32>; 3] = Default::default();
        let mut computed_reals = Vec::new();
        for (k, var) in d.variables.iter().enumerate() {
            let s = var.space() as usize;
            debug_assert_eq!(var.vr as usize, index[s].len(), "value references are dense in table order");
            index[s].push(k as u32);
            if var.ty == Type::Real && computed(var.causality) {
                computed_reals.push(var.vr);
            }
        }
        let mut sorted = computed_reals.clone();
        sorted.sort_unstable();
        let mut computed_runs: Vec<(u32, u32)> = Vec::new();
        for r in sorted {
            match computed_runs.last_mut() {
                Some(run) if run.1 == r => run.1 = r + 1,
                _ => computed_runs.push((r, r + 1)),
            }
        }
        Lookup {
            index: index.map(Vec::into_boxed_slice),
            computed_reals: computed_reals.into_boxed_slice(),
            computed_runs: computed_runs.into_boxed_slice(),
        }
    }

    /// The variable of value reference `vr` in `space`, if there is one.
    #[inline]
    fn var<'d>(&self, d: &'d Description, space: Space, vr: u32) -> Option<&'d crate::description::Variable> {
        self.index[space as usize].get(vr as usize).map(|&k| &d.variables[k as usize])
    }
}

/// Magic and version of serialized FMU states. The layout: magic (8 bytes), the body's length
/// (u64, little endian), its CRC-32 (u32, little endian), the body (postcard). The length and
/// checksum let fmi2DeSerializeFMUstate refuse a truncated, extended or damaged copy.
const STATE_MAGIC: &[u8; 8] = b"RSFMI2S\x03";
const STATE_HEADER: usize = 8 + 8 + 4;

#[derive(Serialize, Deserialize)]
#[serde(bound = "M: Model")]
struct SerializedState<M: Model> {
    guid: String,
    core: Core<M>,
}

/// The GUID a serialized state carries, known ahead of time where the description gives it (no XML to
/// write and hash in the first `fmi2SerializeFMUstate`).
fn guid_of<M: Model>() -> &'static str {
    M::description().guid_fast()
}

unsafe fn cstr<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        CStr::from_ptr(p).to_str().ok()
    }
}

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic".into()
    }
}

impl<M: Model> Instance<M> {
    fn error(&self, msg: &str) -> fmi2Status {
        self.logger.status(fmi2Error, msg);
        fmi2Error
    }

    fn failure(&mut self, f: Failure, what: &str) -> fmi2Status {
        match f {
            Failure::Discard(m) => {
                self.logger.status(fmi2Discard, &format!("{}: {}", what, m));
                fmi2Discard
            }
            Failure::Error(m) => {
                self.logger.status(fmi2Error, &format!("{}: {}", what, m));
                fmi2Error
            }
        }
    }

    /// Make the outputs current with the values (lazy: only when an output is read). Computed into
    /// a copy of the values, committed on success: a failure leaves them as they were.
    fn refresh(&mut self) -> Result<(), Failure> {
        if !self.core.dirty {
            return Ok(());
        }
        let ctx = Context { logger: &self.logger, resource_dir: self.resource_dir.as_deref(), time: self.core.time };
        let core = &mut self.core;
        let v = &mut self.scratch;
        v.copy_from(&core.values);
        match core.state {
            State::InitializationMode => core.model.initialize(v, &ctx)?,
            State::StepComplete => core.model.update_outputs(v, &ctx)?,
            _ => {}
        }
        non_finite::<M>(&self.lookup, v)?;
        std::mem::swap(&mut core.values, v);
        core.dirty = false;
        Ok(())
    }

    /// May this variable be set in the current state? (FMI 2.0 section 2.2.7, "fmi2SetXXX".)
    fn settable(&self, causality: Causality, variability: Variability) -> bool {
        match self.core.state {
            // initial = exact or approx: parameters and inputs (inputs have a start value).
            State::Instantiated | State::InitializationMode => {
                variability != Variability::Constant && matches!(causality, Causality::Parameter | Causality::Input)
            }
            State::StepComplete => {
                causality == Causality::Input || (causality == Causality::Parameter && variability == Variability::Tunable)
            }
            _ => false,
        }
    }
}

/// A model's NaN is an error, never a value passed on: the first computed Real (output,
/// calculated parameter, local) of `v` that is not finite. (Parameters and inputs are finite:
/// fmi2SetReal refuses anything else; so only the computed ones are looked at.)
fn non_finite<M: Model>(lookup: &Lookup, v: &Values) -> Result<(), Failure> {
    // The common case, every one finite, by runs of consecutive value references without a branch
    // per value; then the first culprit searched for its name.
    let run_is_finite = |&(a, b): &(u32, u32)| {
        v.reals.get(a as usize..b as usize).is_none_or(|xs| xs.iter().fold(0u64, |bad, x| bad | !x.is_finite() as u64) == 0)
    };
    if lookup.computed_runs.iter().all(run_is_finite) {
        return Ok(());
    }
    match lookup.computed_reals.iter().map(|&r| r as usize).find(|&r| v.reals.get(r).is_some_and(|x| !x.is_finite())) {
        None => Ok(()),
        Some(r) => {
            let name = lookup.var(M::description(), Space::Real, r as u32).map(|x| x.name.as_ref()).unwrap_or("?");
            Err(Failure::Error(format!("the model computed {} = {} (not a finite number)", name, v.reals[r])))
        }
    }
}

/// Runs `body` on the instance behind `c` if the call is legal in its state. Everything, the
/// state check and the trace included, runs under `catch_unwind`: a panic becomes fmi2Error with
/// its message and puts the instance into the error state.
///
/// # Safety
/// `c` is NULL or a component from [`instantiate`] for this `M`, not yet freed.
pub unsafe fn call<M: Model>(c: fmi2Component, fname: &str, legal: Mask, body: impl FnOnce(&mut Instance<M>) -> fmi2Status) -> fmi2Status {
    if c.is_null() {
        // No instance, so no logger to report through.
        return fmi2Error;
    }
    let p = c as *mut Instance<M>;
    let r = catch_unwind(AssertUnwindSafe(|| {
        let inst = &mut *p;
        if !legal.contains(inst.core.state) {
            return inst.error(&format!("{} must not be called in state {}", fname, inst.core.state.name()));
        }
        inst.logger.event(fname);
        body(inst)
    }));
    match r {
        // The one rule for errors (FMI 2.0 section 2.1.3; Reference-FMUs likewise, an illegal
        // call included): after fmi2Error the instance cannot go on; only fmi2Reset,
        // fmi2SetFMUstate (to a state saved before), fmi2FreeInstance and the getters remain.
        Ok(s) if s == fmi2Error => {
            (*p).core.state = State::Error;
            s
        }
        Ok(s) => s,
        Err(e) => {
            let inst = &mut *p;
            inst.core.state = State::Error;
            let msg = format!("{}: internal error (panic: {}); the instance is now in the error state", fname, panic_text(&*e));
            // The logger is the master's code: if it panics too, there is no one left to tell.
            let _ = catch_unwind(AssertUnwindSafe(|| inst.logger.status(fmi2Error, &msg)));
            fmi2Error
        }
    }
}

// The export layer's capability flags (crate::capabilities::LAYER, which the XML writes) are what the entry
// points below do; held here at compile time, so that a flag changed there without them does not build.
const _: () = {
    let l = LAYER;
    assert!(!l.needs_execution_tool, "the binary is the whole model");
    assert!(l.can_handle_variable_communication_step_size, "do_step takes any step that advances time");
    assert!(!l.can_run_asynchronuously, "do_step returns when the step is done: mask::CANCEL_STEP is empty, no fmi2DoStepStatus");
    assert!(!l.can_be_instantiated_only_once_per_process, "instances share only the read-only tables");
    assert!(l.can_not_use_memory_management_functions, "instantiate ignores allocateMemory and freeMemory");
    assert!(l.can_get_and_set_fmu_state, "get_fmu_state, set_fmu_state, free_fmu_state");
    assert!(l.can_serialize_fmu_state, "serialized_fmu_state_size, serialize_fmu_state, deserialize_fmu_state");
    assert!(!l.provides_directional_derivative, "get_directional_derivative refuses");
};

// ---------------------------------------------------------------------------------------------
// The entry points, generic over the model. The `export_fmi2!` macro wraps each in an
// `extern "C"` function with the standard's name.
// ---------------------------------------------------------------------------------------------

pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// # Safety
/// The arguments are those of `fmi2Instantiate`.
pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    // Without callbacks or a logger there is no one to tell why (Reference-FMUs: NULL likewise).
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    let f = *functions;
    if f.logger.is_none() {
        return std::ptr::null_mut();
    }
    let name = cstr(instance_name);
    let logger = Logger::new(f.logger, f.componentEnvironment, name.unwrap_or(""), logging_on != fmi2False);
    let checked = catch_unwind(AssertUnwindSafe(|| -> Option<(Core<M>, Option<PathBuf>, Lookup)> {
        match name {
            None => {
                logger.status(fmi2Error, "fmi2Instantiate: instanceName is NULL or not UTF-8");
                return None;
            }
            Some(n) if n.trim().is_empty() => {
                logger.status(fmi2Error, "fmi2Instantiate: instanceName is empty or blank (the master names each instance)");
                return None;
            }
            Some(_) => {}
        }
        let d = M::description();
        if let Err(e) = d.validated() {
            logger.status(fmi2Fatal, &format!("fmi2Instantiate: the FMU's variable table is invalid: {}", e));
            return None;
        }
        if fmu_type != fmi2CoSimulation {
            logger.status(fmi2Error, "fmi2Instantiate: this FMU supports Co-Simulation only (fmuType must be fmi2CoSimulation)");
            return None;
        }
        match cstr(fmu_guid) {
            Some(g) if d.guid_is(g) => {}
            Some(g) => {
                logger.status(
                    fmi2Error,
                    &format!(
                        "fmi2Instantiate: GUID '{}' does not match this binary's '{}' (modelDescription.xml and binary out of step?)",
                        g,
                        d.guid()
                    ),
                );
                return None;
            }
            None => {
                logger.status(fmi2Error, "fmi2Instantiate: fmuGUID is NULL");
                return None;
            }
        }
        let resource_dir = match cstr(resource_location) {
            None => None,
            Some(u) => match uri_to_path(u) {
                Ok(p) => Some(p),
                Err(e) => {
                    logger.status(fmi2Warning, &format!("fmi2Instantiate: ignoring fmuResourceLocation: {}", e));
                    None
                }
            },
        };
        Some((Core::new(), resource_dir, Lookup::new(d)))
    }));
    match checked {
        Ok(Some((core, resource_dir, lookup))) => {
            logger.event("fmi2Instantiate");
            crate::statics::instance_created();
            let scratch = core.values.clone();
            Box::into_raw(Box::new(Instance::<M> { core, logger, resource_dir, lookup, scratch })) as fmi2Component
        }
        Ok(None) => std::ptr::null_mut(),
        Err(e) => {
            let msg = format!("fmi2Instantiate: internal error (panic: {})", panic_text(&*e));
            let _ = catch_unwind(AssertUnwindSafe(|| logger.status(fmi2Fatal, &msg)));
            std::ptr::null_mut()
        }
    }
}

/// # Safety
/// `c` is NULL or a component from `instantiate::<M>` not yet freed.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let b = Box::from_raw(c as *mut Instance<M>);
        b.logger.event("fmi2FreeInstance");
        drop(b);
    }));
    crate::statics::instance_freed();
}

/// # Safety
/// FMI contract of `fmi2SetDebugLogging`.
pub unsafe fn set_debug_logging<M: Model>(c: fmi2Component, on: fmi2Boolean, n: usize, cats: *const fmi2String) -> fmi2Status {
    call::<M>(c, "fmi2SetDebugLogging", mask::SET_DEBUG_LOGGING, |inst| {
        if n > 0 && cats.is_null() {
            return inst.error("fmi2SetDebugLogging: categories is NULL but nCategories > 0");
        }
        let mut names = Vec::with_capacity(n);
        for k in 0..n {
            match cstr(*cats.add(k)) {
                Some(s) => names.push(s),
                None => return inst.error("fmi2SetDebugLogging: a category is NULL or not UTF-8"),
            }
        }
        match inst.logger.set_debug_logging(on != fmi2False, &names) {
            Ok(()) => fmi2OK,
            Err(bad) => inst.error(&format!("fmi2SetDebugLogging: unknown log category '{}'", bad)),
        }
    })
}

/// # Safety
/// FMI contract of `fmi2SetupExperiment`.
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    tol_defined: fmi2Boolean,
    tol: f64,
    start: f64,
    stop_defined: fmi2Boolean,
    stop: f64,
) -> fmi2Status {
    call::<M>(c, "fmi2SetupExperiment", mask::SETUP_EXPERIMENT, |inst| {
        if !start.is_finite() {
            return inst.error(&format!("fmi2SetupExperiment: startTime {} is not finite", start));
        }
        if stop_defined != fmi2False && !(stop.is_finite() && stop >= start) {
            return inst.error(&format!("fmi2SetupExperiment: stopTime {} is not a finite time at or after startTime {}", stop, start));
        }
        if tol_defined != fmi2False && !(tol.is_finite() && tol > 0.0) {
            return inst.error(&format!("fmi2SetupExperiment: tolerance {} must be finite and > 0", tol));
        }
        inst.core.time = start;
        inst.core.last_successful_time = start;
        inst.core.stop_time = (stop_defined != fmi2False).then_some(stop);
        inst.core.tolerance = (tol_defined != fmi2False).then_some(tol);
        fmi2OK
    })
}

/// # Safety
/// FMI contract.
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, "fmi2EnterInitializationMode", mask::ENTER_INIT, |inst| {
        inst.core.state = State::InitializationMode;
        inst.core.dirty = true;
        fmi2OK
    })
}

/// # Safety
/// FMI contract.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, "fmi2ExitInitializationMode", mask::EXIT_INIT, |inst| {
        // Always solve afresh here, so the initial state is exactly that of the final values.
        inst.core.dirty = true;
        match inst.refresh() {
            Ok(()) => {
                inst.core.state = State::StepComplete;
                fmi2OK
            }
            // The model cannot start from these values: they can be corrected in initialization
            // mode (a discard) or not at all (an error, which `call` turns into the error state).
            Err(f) => inst.failure(f, "fmi2ExitInitializationMode"),
        }
    })
}

/// # Safety
/// FMI contract.
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, "fmi2Terminate", mask::TERMINATE, |inst| {
        inst.core.state = State::Terminated;
        fmi2OK
    })
}

/// # Safety
/// FMI contract.
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, "fmi2Reset", mask::RESET, |inst| {
        inst.core = Core::new();
        fmi2OK
    })
}

fn check_arrays(nvr: usize, vr: *const fmi2ValueReference, value_ptr_null: bool) -> Result<(), &'static str> {
    if nvr > 0 && (vr.is_null() || value_ptr_null) {
        Err("vr or value array is NULL but nvr > 0")
    } else {
        Ok(())
    }
}

/// Shared body of the getters.
unsafe fn get<M: Model, T: Copy>(
    c: fmi2Component,
    fname: &str,
    space: Space,
    vr: *const fmi2ValueReference,
    nvr: usize,
    out: *mut T,
    read: impl Fn(&Values, usize) -> T,
) -> fmi2Status {
    call::<M>(c, fname, mask::GET, |inst| {
        if let Err(e) = check_arrays(nvr, vr, out.is_null()) {
            return inst.error(&format!("{}: {}", fname, e));
        }
        let d = M::description();
        let mut needs_outputs = false;
        for k in 0..nvr {
            let r = *vr.add(k);
            let Some(var) = inst.lookup.var(d, space, r) else {
                return inst.error(&format!("{}: unknown value reference {}", fname, r));
            };
            needs_outputs |= computed(var.causality);
        }
        let mut status = fmi2OK;
        if needs_outputs {
            if let Err(f) = inst.refresh() {
                if inst.core.state != State::InitializationMode {
                    return inst.failure(f, fname);
                }
                // In initialization mode the values may be half set (libcosim reads outputs before it
                // applies the start values): not an initial state yet is a warning here, the outputs
                // keep their previous values, and fmi2ExitInitializationMode refuses the values if they
                // stay so. (fmi2Discard is not a status fmi2GetReal may return in co-simulation.)
                let (Failure::Discard(m) | Failure::Error(m)) = f;
                inst.logger.status(
                    fmi2Warning,
                    &format!("{}: no initial state from the values set so far ({}); the outputs keep their previous values", fname, m),
                );
                status = fmi2Warning;
            }
        }
        for k in 0..nvr {
            *out.add(k) = read(&inst.core.values, *vr.add(k) as usize);
        }
        status
    })
}

/// # Safety
/// FMI contract.
pub unsafe fn get_real<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, v: *mut f64) -> fmi2Status {
    get::<M, f64>(c, "fmi2GetReal", Space::Real, vr, nvr, v, |vals, k| vals.reals[k])
}
/// # Safety
/// FMI contract.
pub unsafe fn get_integer<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, v: *mut fmi2Integer) -> fmi2Status {
    get::<M, fmi2Integer>(c, "fmi2GetInteger", Space::Integer, vr, nvr, v, |vals, k| vals.integers[k])
}
/// # Safety
/// FMI contract.
pub unsafe fn get_boolean<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, v: *mut fmi2Boolean) -> fmi2Status {
    get::<M, fmi2Boolean>(c, "fmi2GetBoolean", Space::Boolean, vr, nvr, v, |vals, k| vals.booleans[k] as fmi2Boolean)
}
/// # Safety
/// FMI contract. Our FMUs have no String variables: any value reference is unknown.
pub unsafe fn get_string<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, v: *mut fmi2String) -> fmi2Status {
    call::<M>(c, "fmi2GetString", mask::GET, |inst| {
        if let Err(e) = check_arrays(nvr, vr, v.is_null()) {
            return inst.error(&format!("fmi2GetString: {}", e));
        }
        if nvr > 0 {
            return inst.error(&format!("fmi2GetString: unknown value reference {} (this FMU has no String variables)", *vr));
        }
        fmi2OK
    })
}

/// Shared body of the setters: checks every value before storing any, so a refused call changes
/// nothing.
unsafe fn set<M: Model, T: Copy>(
    c: fmi2Component,
    fname: &str,
    space: Space,
    vr: *const fmi2ValueReference,
    nvr: usize,
    vals: *const T,
    check: impl Fn(&crate::description::Variable, T) -> Result<T, String>,
    write: impl Fn(&mut Values, usize, T),
) -> fmi2Status {
    call::<M>(c, fname, mask::SET, |inst| {
        if let Err(e) = check_arrays(nvr, vr, vals.is_null()) {
            return inst.error(&format!("{}: {}", fname, e));
        }
        let d = M::description();
        // First every value is checked, then (the same checks, pure, passed) every value stored:
        // nothing to collect, so no allocation.
        for k in 0..nvr {
            let r = *vr.add(k);
            let Some(var) = inst.lookup.var(d, space, r) else {
                return inst.error(&format!("{}: unknown value reference {}", fname, r));
            };
            if !inst.settable(var.causality, var.variability) {
                return inst.error(&format!(
                    "{}: '{}' ({:?}, {:?}) cannot be set in state {}",
                    fname,
                    var.name,
                    var.causality,
                    var.variability,
                    inst.core.state.name()
                ));
            }
            if let Err(e) = check(var, *vals.add(k)) {
                return inst.error(&format!("{}: '{}': {}", fname, var.name, e));
            }
        }
        for k in 0..nvr {
            let r = *vr.add(k);
            match inst.lookup.var(d, space, r).map(|var| check(var, *vals.add(k))) {
                Some(Ok(x)) => write(&mut inst.core.values, r as usize, x),
                // The first pass checked every value and the check is pure, so this is a broken invariant,
                // reported rather than skipped.
                _ => return inst.error(&format!("{}: internal error: value reference {} passed its check once, not twice", fname, r)),
            }
        }
        if nvr > 0 {
            inst.core.dirty = true;
        }
        fmi2OK
    })
}

/// Values within this relative distance of a bound are rounding and are clamped to it.
const BOUND_ROUNDING: f64 = 1e-9;

fn check_real(var: &crate::description::Variable, x: f64) -> Result<f64, String> {
    if !x.is_finite() {
        return Err(format!("{} is not a finite number", x));
    }
    let slack = |b: f64| BOUND_ROUNDING * b.abs().max(1.0);
    let mut y = x;
    if let Some(lo) = var.min {
        if x < lo - slack(lo) {
            return Err(format!("{} is below its minimum {} [{}]", x, lo, var.unit));
        }
        y = y.max(lo);
    }
    if let Some(hi) = var.max {
        if x > hi + slack(hi) {
            return Err(format!("{} is above its maximum {} [{}]", x, hi, var.unit));
        }
        y = y.min(hi);
    }
    Ok(y)
}

/// # Safety
/// FMI contract.
pub unsafe fn set_real<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, v: *const f64) -> fmi2Status {
    set::<M, f64>(c, "fmi2SetReal", Space::Real, vr, nvr, v, check_real, |vals, k, x| vals.reals[k] = x)
}

/// # Safety
/// FMI contract.
pub unsafe fn set_integer<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, v: *const fmi2Integer) -> fmi2Status {
    let d = M::description();
    set::<M, fmi2Integer>(
        c,
        "fmi2SetInteger",
        Space::Integer,
        vr,
        nvr,
        v,
        |var, x| {
            if let Type::Enumeration(e) = var.ty {
                let en = &d.enumerations[e];
                if x < 1 || x as usize > en.items.len() {
                    return Err(format!("{} is not an item of {} ({})", x, en.name, en.item_list("=")));
                }
            }
            if var.min.is_some_and(|lo| (x as f64) < lo) || var.max.is_some_and(|hi| (x as f64) > hi) {
                return Err(format!("{} is outside [{:?}, {:?}]", x, var.min, var.max));
            }
            Ok(x)
        },
        |vals, k, x| vals.integers[k] = x,
    )
}

/// # Safety
/// FMI contract.
pub unsafe fn set_boolean<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, v: *const fmi2Boolean) -> fmi2Status {
    set::<M, fmi2Boolean>(c, "fmi2SetBoolean", Space::Boolean, vr, nvr, v, |_, x| Ok(x), |vals, k, x| vals.booleans[k] = x != fmi2False)
}

/// # Safety
/// FMI contract.
pub unsafe fn set_string<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, v: *const fmi2String) -> fmi2Status {
    call::<M>(c, "fmi2SetString", mask::SET, |inst| {
        if let Err(e) = check_arrays(nvr, vr, v.is_null()) {
            return inst.error(&format!("fmi2SetString: {}", e));
        }
        if nvr > 0 {
            return inst.error(&format!("fmi2SetString: unknown value reference {} (this FMU has no String variables)", *vr));
        }
        fmi2OK
    })
}

/// # Safety
/// FMI contract: `*state` is NULL or a state from this function not yet freed.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    call::<M>(c, "fmi2GetFMUstate", mask::FMU_STATE, |inst| {
        if state.is_null() {
            return inst.error("fmi2GetFMUstate: FMUstate pointer is NULL");
        }
        if (*state).is_null() {
            *state = Box::into_raw(Box::new(inst.core.clone())) as fmi2FMUstate;
        } else {
            *(*state as *mut Core<M>) = inst.core.clone();
        }
        fmi2OK
    })
}

/// # Safety
/// FMI contract.
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    call::<M>(c, "fmi2SetFMUstate", mask::FMU_STATE, |inst| {
        if state.is_null() {
            return inst.error("fmi2SetFMUstate: FMUstate is NULL");
        }
        inst.core = (*(state as *const Core<M>)).clone();
        fmi2OK
    })
}

/// # Safety
/// FMI contract.
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    call::<M>(c, "fmi2FreeFMUstate", mask::FMU_STATE, |_inst| {
        if !state.is_null() && !(*state).is_null() {
            drop(Box::from_raw(*state as *mut Core<M>));
            *state = std::ptr::null_mut();
        }
        fmi2OK
    })
}

fn serialize_core<M: Model>(core: &Core<M>) -> Result<Vec<u8>, String> {
    let s = SerializedState { guid: guid_of::<M>().to_string(), core: core.clone() };
    let body = postcard::to_allocvec(&s).map_err(|e| e.to_string())?;
    let mut out = Vec::with_capacity(STATE_HEADER + body.len());
    out.extend_from_slice(STATE_MAGIC);
    out.extend_from_slice(&(body.len() as u64).to_le_bytes());
    out.extend_from_slice(&crc32fast::hash(&body).to_le_bytes());
    out.extend_from_slice(&body);
    Ok(out)
}

/// The inverse of [`serialize_core`], refusing anything that is not exactly what it wrote.
fn deserialize_core<M: Model>(b: &[u8]) -> Result<Core<M>, String> {
    if b.len() < STATE_HEADER || &b[..8] != STATE_MAGIC.as_slice() {
        return Err("not a serialized state of this FMU format (bad magic or version, or too short)".into());
    }
    let len = u64::from_le_bytes(b[8..16].try_into().expect("8 bytes"));
    let crc = u32::from_le_bytes(b[16..20].try_into().expect("4 bytes"));
    let body = &b[STATE_HEADER..];
    if len != body.len() as u64 {
        return Err(format!("{} bytes of state after the header, but it says {}", body.len(), len));
    }
    if crc32fast::hash(body) != crc {
        return Err("checksum mismatch: the state was damaged".into());
    }
    let (s, rest): (SerializedState<M>, _) = postcard::take_from_bytes(body).map_err(|e| format!("corrupt state: {}", e))?;
    if !rest.is_empty() {
        return Err(format!("corrupt state: {} bytes left over", rest.len()));
    }
    if !M::description().guid_is(&s.guid) {
        return Err(format!("the state was saved by another FMU (GUID {})", s.guid));
    }
    let [nr, ni, nb] = M::description().counts();
    let v = &s.core.values;
    if (v.reals.len(), v.integers.len(), v.booleans.len()) != (nr, ni, nb) {
        return Err("the state's variable counts do not match this FMU's".into());
    }
    Ok(s.core)
}

/// # Safety
/// FMI contract.
pub unsafe fn serialized_fmu_state_size<M: Model>(c: fmi2Component, state: fmi2FMUstate, size: *mut usize) -> fmi2Status {
    call::<M>(c, "fmi2SerializedFMUstateSize", mask::FMU_STATE, |inst| {
        if state.is_null() || size.is_null() {
            return inst.error("fmi2SerializedFMUstateSize: FMUstate or size pointer is NULL");
        }
        match serialize_core(&*(state as *const Core<M>)) {
            Ok(b) => {
                *size = b.len();
                fmi2OK
            }
            Err(e) => inst.error(&format!("fmi2SerializedFMUstateSize: {}", e)),
        }
    })
}

/// # Safety
/// FMI contract.
pub unsafe fn serialize_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate, bytes: *mut fmi2Byte, size: usize) -> fmi2Status {
    call::<M>(c, "fmi2SerializeFMUstate", mask::FMU_STATE, |inst| {
        if state.is_null() || bytes.is_null() {
            return inst.error("fmi2SerializeFMUstate: FMUstate or byte array is NULL");
        }
        match serialize_core(&*(state as *const Core<M>)) {
            Ok(b) if b.len() <= size => {
                std::ptr::copy_nonoverlapping(b.as_ptr(), bytes as *mut u8, b.len());
                fmi2OK
            }
            Ok(b) => inst.error(&format!("fmi2SerializeFMUstate: buffer of {} bytes is smaller than the {} needed", size, b.len())),
            Err(e) => inst.error(&format!("fmi2SerializeFMUstate: {}", e)),
        }
    })
}

/// # Safety
/// FMI contract.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    call::<M>(c, "fmi2DeSerializeFMUstate", mask::FMU_STATE, |inst| {
        if bytes.is_null() || state.is_null() {
            return inst.error("fmi2DeSerializeFMUstate: byte array or FMUstate pointer is NULL");
        }
        let b = std::slice::from_raw_parts(bytes as *const u8, size);
        let core = match deserialize_core::<M>(b) {
            Ok(c) => c,
            Err(e) => return inst.error(&format!("fmi2DeSerializeFMUstate: {}", e)),
        };
        if (*state).is_null() {
            *state = Box::into_raw(Box::new(core)) as fmi2FMUstate;
        } else {
            *(*state as *mut Core<M>) = core;
        }
        fmi2OK
    })
}

/// # Safety
/// FMI contract. Not provided ([`LAYER`]`.provides_directional_derivative`).
pub unsafe fn get_directional_derivative<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, "fmi2GetDirectionalDerivative", mask::DIRECTIONAL_DERIVATIVE, |inst| {
        inst.error("fmi2GetDirectionalDerivative: not provided by this FMU (providesDirectionalDerivative=false)")
    })
}

/// Checks the arrays and `(vr, order)` pairs of the two derivative functions against the table:
/// every value reference a Real variable of `causality`, every order in `1..=max`. On success the
/// pairs are `(*vr.add(k), *order.add(k) as u32)` for k < nvr (read from the arrays again: nothing
/// collected, no allocation).
#[allow(clippy::too_many_arguments)]
unsafe fn check_derivative_requests<M: Model>(
    lookup: &Lookup,
    fname: &str,
    causality: Causality,
    max: u32,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    values_null: bool,
) -> Result<(), String> {
    if nvr > 0 && (vr.is_null() || order.is_null() || values_null) {
        return Err(format!("{}: vr, order or value array is NULL but nvr > 0", fname));
    }
    let d = M::description();
    for k in 0..nvr {
        let (r, o) = (*vr.add(k), *order.add(k));
        let Some(var) = lookup.var(d, Space::Real, r) else {
            return Err(format!("{}: unknown value reference {} (of a Real)", fname, r));
        };
        if var.causality != causality {
            let what = if causality == Causality::Input { "a Real input" } else { "a Real output" };
            return Err(format!("{}: '{}' ({:?}) is not {}", fname, var.name, var.causality, what));
        }
        if !(1..=max as fmi2Integer).contains(&o) {
            return Err(format!("{}: order {} of '{}' is not in 1..={} (0 is the value itself)", fname, o, var.name, max));
        }
    }
    Ok(())
}

/// # Safety
/// FMI contract. Stores the derivatives for the next step (see [`Values::input_derivative`] for how
/// long they hold); refused where the model declares no input interpolation.
pub unsafe fn set_real_input_derivatives<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const f64,
) -> fmi2Status {
    const F: &str = "fmi2SetRealInputDerivatives";
    call::<M>(c, F, mask::INPUT_DERIVATIVES, |inst| {
        let max = M::description().capabilities.input_derivative_order;
        if max == 0 {
            return inst.error(&format!("{}: not supported by this FMU (canInterpolateInputs=\"false\")", F));
        }
        if let Err(e) = check_derivative_requests::<M>(&inst.lookup, F, Causality::Input, max, vr, nvr, order, value.is_null()) {
            return inst.error(&e);
        }
        for k in 0..nvr {
            let x = *value.add(k);
            if !x.is_finite() {
                let (r, o) = (*vr.add(k), *order.add(k));
                let name = inst.lookup.var(M::description(), Space::Real, r).map(|v| v.name.as_ref()).unwrap_or("?");
                return inst.error(&format!("{}: derivative of order {} of '{}': {} is not a finite number", F, o, name, x));
            }
        }
        // The outputs at this point do not depend on the derivatives (they shape the input from here
        // on), so the outputs stay current.
        for k in 0..nvr {
            inst.core.values.set_input_derivative(*vr.add(k), *order.add(k) as u32, *value.add(k));
        }
        fmi2OK
    })
}

/// How many output derivatives one call computes without a heap buffer.
const DERIVATIVES_ON_STACK: usize = 32;

/// # Safety
/// FMI contract. The derivatives at the slave's current time, from the model; refused where the model
/// declares `maxOutputDerivativeOrder="0"`.
pub unsafe fn get_real_output_derivatives<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut f64,
) -> fmi2Status {
    const F: &str = "fmi2GetRealOutputDerivatives";
    call::<M>(c, F, mask::OUTPUT_DERIVATIVES, |inst| {
        let max = M::description().capabilities.max_output_derivative_order;
        if max == 0 {
            return inst.error(&format!("{}: not supported by this FMU (maxOutputDerivativeOrder=\"0\")", F));
        }
        if let Err(e) = check_derivative_requests::<M>(&inst.lookup, F, Causality::Output, max, vr, nvr, order, value.is_null()) {
            return inst.error(&e);
        }
        if nvr == 0 {
            return fmi2OK;
        }
        // The requests and the results on the stack up to DERIVATIVES_ON_STACK of them (a call per
        // step in a master that extrapolates with them: no allocation), on the heap beyond.
        let (mut requests_stack, mut out_stack) = ([(0u32, 0u32); DERIVATIVES_ON_STACK], [0.0; DERIVATIVES_ON_STACK]);
        let (mut requests_heap, mut out_heap) = (Vec::new(), Vec::new());
        let (requests, out) = if nvr <= DERIVATIVES_ON_STACK {
            (&mut requests_stack[..nvr], &mut out_stack[..nvr])
        } else {
            requests_heap.resize(nvr, (0, 0));
            out_heap.resize(nvr, 0.0);
            (&mut requests_heap[..], &mut out_heap[..])
        };
        for (k, q) in requests.iter_mut().enumerate() {
            *q = (*vr.add(k), *order.add(k) as u32);
        }
        // The derivatives belong to the outputs as they are now: bring those up to date first.
        if let Err(f) = inst.refresh() {
            return inst.failure(f, F);
        }
        let ctx = Context { logger: &inst.logger, resource_dir: inst.resource_dir.as_deref(), time: inst.core.time };
        if let Err(f) = inst.core.model.output_derivatives(&inst.core.values, requests, out, &ctx) {
            return inst.failure(f, F);
        }
        if let Some((k, &(r, o))) = requests.iter().enumerate().find(|(k, _)| !out[*k].is_finite()) {
            let name = inst.lookup.var(M::description(), Space::Real, r).map(|v| v.name.as_ref()).unwrap_or("?");
            return inst
                .error(&format!("{}: the model computed the derivative of order {} of {} = {} (not a finite number)", F, o, name, out[k]));
        }
        std::ptr::copy_nonoverlapping(out.as_ptr(), value, out.len());
        fmi2OK
    })
}

/// # Safety
/// FMI contract.
pub unsafe fn do_step<M: Model>(c: fmi2Component, t: f64, h: f64, _no_set_prior: fmi2Boolean) -> fmi2Status {
    call::<M>(c, "fmi2DoStep", mask::DO_STEP, |inst| {
        if !(t.is_finite() && h.is_finite() && h > 0.0) {
            return inst.error(&format!(
                "fmi2DoStep: currentCommunicationPoint {} and communicationStepSize {} must be finite, the step > 0",
                t, h
            ));
        }
        let t_end = t + h;
        if !t_end.is_finite() {
            return inst.error(&format!("fmi2DoStep: the step from {} by {} ends at {}, not a finite time", t, h, t_end));
        }
        if t_end <= t {
            return inst.error(&format!(
                "fmi2DoStep: communicationStepSize {} is below the resolution of the time {} (t + h == t): time would not advance",
                h, t
            ));
        }
        let tol = 1e-9 * inst.core.time.abs().max(1.0);
        if (t - inst.core.time).abs() > tol {
            return inst.error(&format!("fmi2DoStep: currentCommunicationPoint {} is not the slave's time {}", t, inst.core.time));
        }
        if let Some(stop) = inst.core.stop_time {
            if t_end > stop + tol {
                return inst.error(&format!("fmi2DoStep: step to {} goes past stopTime {}", t_end, stop));
            }
        }
        let ctx = Context { logger: &inst.logger, resource_dir: inst.resource_dir.as_deref(), time: t };
        // Stepped in a copy of the values, committed on success: after a discard or an error the master reads the
        // values of the last successful time, never what a failed step left half-written (or a non-finite one).
        let core = &mut inst.core;
        let v = &mut inst.scratch;
        v.copy_from(&core.values);
        let r = core.model.do_step(v, t, h, &ctx);
        let r = r.and_then(|()| non_finite::<M>(&inst.lookup, v));
        let core = &mut inst.core;
        if r.is_ok() {
            std::mem::swap(&mut core.values, &mut inst.scratch);
        }
        // Input derivatives hold for this one step (Values::input_derivative), whatever its outcome.
        core.values.input_derivatives.clear();
        match r {
            Ok(()) => {
                core.time = t_end;
                core.last_successful_time = core.time;
                core.dirty = false;
                fmi2OK
            }
            Err(f) => {
                // A discard ends the run here (stepFailed); an error `call` turns into the error state.
                if matches!(f, Failure::Discard(_)) {
                    inst.core.state = State::StepFailed;
                    inst.core.terminated = true;
                }
                inst.failure(f, &format!("fmi2DoStep at t = {}", t))
            }
        }
    })
}

/// # Safety
/// FMI contract. Steps are never asynchronous ([`LAYER`]`.can_run_asynchronuously`), so there is nothing to
/// cancel.
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, "fmi2CancelStep", mask::CANCEL_STEP, |_| fmi2Error)
}

/// # Safety
/// FMI contract.
pub unsafe fn get_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
    call::<M>(c, "fmi2GetStatus", mask::GET_STATUS, |inst| {
        if value.is_null() {
            return inst.error("fmi2GetStatus: value pointer is NULL");
        }
        let _ = kind;
        // fmi2DoStepStatus is only defined after an fmi2Pending, which this FMU never returns.
        inst.logger.status(fmi2Discard, "fmi2GetStatus: no status of this kind (steps are never asynchronous)");
        fmi2Discard
    })
}

/// # Safety
/// FMI contract.
pub unsafe fn get_real_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind, value: *mut f64) -> fmi2Status {
    call::<M>(c, "fmi2GetRealStatus", mask::GET_STATUS, |inst| {
        if value.is_null() {
            return inst.error("fmi2GetRealStatus: value pointer is NULL");
        }
        if kind == fmi2LastSuccessfulTime {
            *value = inst.core.last_successful_time;
            fmi2OK
        } else {
            inst.logger.status(fmi2Discard, "fmi2GetRealStatus: only fmi2LastSuccessfulTime is available");
            fmi2Discard
        }
    })
}

/// # Safety
/// FMI contract.
pub unsafe fn get_integer_status<M: Model>(c: fmi2Component, _kind: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status {
    call::<M>(c, "fmi2GetIntegerStatus", mask::GET_STATUS, |inst| {
        if value.is_null() {
            return inst.error("fmi2GetIntegerStatus: value pointer is NULL");
        }
        inst.logger.status(fmi2Discard, "fmi2GetIntegerStatus: no integer status is defined");
        fmi2Discard
    })
}

/// # Safety
/// FMI contract.
pub unsafe fn get_boolean_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
    call::<M>(c, "fmi2GetBooleanStatus", mask::GET_STATUS, |inst| {
        if value.is_null() {
            return inst.error("fmi2GetBooleanStatus: value pointer is NULL");
        }
        if kind == fmi2Terminated {
            *value = inst.core.terminated as fmi2Boolean;
            fmi2OK
        } else {
            inst.logger.status(fmi2Discard, "fmi2GetBooleanStatus: only fmi2Terminated is available");
            fmi2Discard
        }
    })
}

/// # Safety
/// FMI contract.
pub unsafe fn get_string_status<M: Model>(c: fmi2Component, _kind: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status {
    call::<M>(c, "fmi2GetStringStatus", mask::GET_STATUS, |inst| {
        if value.is_null() {
            return inst.error("fmi2GetStringStatus: value pointer is NULL");
        }
        inst.logger.status(fmi2Discard, "fmi2GetStringStatus: no string status (steps are never asynchronous)");
        fmi2Discard
    })
}

#[cfg(all(test, not(target_vendor = "apple")))]
#[path = "instance_tests.rs"]
mod tests;
