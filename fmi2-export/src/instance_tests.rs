//! The state machine of [`super`] held against Reference-FMUs' call rules, through the generic
//! entry points and a toy model: every function in every state.

use super::*;
use crate::description::{Capabilities, DefaultExperiment, Variable};
use std::ffi::{c_void, CString};
use std::sync::{Mutex, OnceLock};

/// A toy model: parameter `k`, input `u`, output `y` with `dy/dt = k u`. `k = 0` cannot be
/// initialised (fmi2Error), a negative `u` cannot be stepped (fmi2Discard), `u = 13` panics. It takes
/// the first derivative of `u` (u(t) = u + du (t - t_n) over a step, integrated exactly) and gives the
/// first derivative of `y`, k u at the current time.
#[derive(Clone, Serialize, Deserialize, Default)]
struct Toy {
    y: f64,
    /// dy/dt at the current time.
    rate: f64,
}

const K: u32 = 0;
const U: u32 = 1;
const Y: u32 = 2;

fn toy_description(model_identifier: &'static str, capabilities: Capabilities) -> Description {
    Description {
        model_name: "Toy",
        model_identifier,
        description: "test model",
        author: "tests",
        version: crate::RELEASE.version,
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 1.0, tolerance: 1e-6, step_size: 1e-3 },
        capabilities,
        enumerations: vec![],
        variables: vec![
            Variable {
                vr: K,
                ..Variable::real("k", Causality::Parameter, Variability::Fixed, Some(1.0), "", "gain").range(Some(0.0), Some(10.0))
            },
            Variable { vr: U, ..Variable::real("u", Causality::Input, Variability::Continuous, Some(0.0), "", "input") },
            Variable { vr: Y, ..Variable::real("y", Causality::Output, Variability::Continuous, None, "", "output").depends(&[]) },
        ],
        guid_cache: Default::default(),
    }
}

impl Model for Toy {
    fn description() -> &'static Description {
        static D: OnceLock<Description> = OnceLock::new();
        D.get_or_init(|| toy_description("Toy", Capabilities { input_derivative_order: 1, max_output_derivative_order: 1 }))
    }
    fn new() -> Self {
        Toy::default()
    }
    fn initialize(&mut self, v: &mut Values, _ctx: &Context) -> Result<(), Failure> {
        if v.reals[K as usize] == 0.0 {
            return Err(Failure::Error("k = 0".into()));
        }
        self.y = 0.0;
        self.rate = v.reals[K as usize] * v.reals[U as usize];
        v.reals[Y as usize] = self.y;
        Ok(())
    }
    fn do_step(&mut self, v: &mut Values, _t: f64, h: f64, _ctx: &Context) -> Result<(), Failure> {
        let (k, u) = (v.reals[K as usize], v.reals[U as usize]);
        if u == 13.0 {
            panic!("thirteen");
        }
        if u < 0.0 {
            // a model that has written an output before it finds it cannot step
            v.reals[Y as usize] = -999.0;
            return Err(Failure::Discard("u < 0".into()));
        }
        if u == 50.0 {
            // a model bug: a non-finite output reported as a success
            v.reals[Y as usize] = f64::NAN;
            return Ok(());
        }
        let du = v.input_derivative(U, 1).unwrap_or(0.0);
        self.y += h * k * (u + 0.5 * du * h);
        self.rate = k * (u + du * h);
        v.reals[Y as usize] = self.y;
        Ok(())
    }
    fn update_outputs(&mut self, v: &mut Values, _ctx: &Context) -> Result<(), Failure> {
        self.rate = v.reals[K as usize] * v.reals[U as usize];
        v.reals[Y as usize] = self.y;
        Ok(())
    }
    fn output_derivatives(&mut self, _v: &Values, requests: &[(u32, u32)], out: &mut [f64], _ctx: &Context) -> Result<(), Failure> {
        for (o, &(vr, order)) in out.iter_mut().zip(requests) {
            assert_eq!((vr, order), (Y, 1), "the layer passes only checked requests");
            *o = if self.rate == 7.0 { f64::NAN } else { self.rate };
        }
        Ok(())
    }
}

/// The toy without input or output derivatives (the model's defaults).
#[derive(Clone, Serialize, Deserialize, Default)]
struct Plain(Toy);

impl Model for Plain {
    fn description() -> &'static Description {
        static D: OnceLock<Description> = OnceLock::new();
        D.get_or_init(|| toy_description("Plain", Capabilities::NONE))
    }
    fn new() -> Self {
        Plain::default()
    }
    fn initialize(&mut self, v: &mut Values, ctx: &Context) -> Result<(), Failure> {
        self.0.initialize(v, ctx)
    }
    fn do_step(&mut self, v: &mut Values, t: f64, h: f64, ctx: &Context) -> Result<(), Failure> {
        self.0.do_step(v, t, h, ctx)
    }
    fn update_outputs(&mut self, v: &mut Values, ctx: &Context) -> Result<(), Failure> {
        self.0.update_outputs(v, ctx)
    }
}

/// The toy with a GUID given ahead of time that is not the table's (as a binary built while the committed
/// XML was stale has it).
#[derive(Clone, Serialize, Deserialize, Default)]
struct Ahead(Toy);

const STALE_GUID: &str = "{00000000-0000-5000-8000-000000000001}";

impl Model for Ahead {
    fn description() -> &'static Description {
        static D: OnceLock<Description> = OnceLock::new();
        D.get_or_init(|| Description {
            guid_cache: crate::DescriptionCache::ahead_of_time(STALE_GUID),
            ..toy_description("Ahead", Capabilities::NONE)
        })
    }
    fn new() -> Self {
        Ahead::default()
    }
    fn initialize(&mut self, v: &mut Values, ctx: &Context) -> Result<(), Failure> {
        self.0.initialize(v, ctx)
    }
    fn do_step(&mut self, v: &mut Values, t: f64, h: f64, ctx: &Context) -> Result<(), Failure> {
        self.0.do_step(v, t, h, ctx)
    }
    fn update_outputs(&mut self, v: &mut Values, ctx: &Context) -> Result<(), Failure> {
        self.0.update_outputs(v, ctx)
    }
}

/// What the logger received: (status, message).
type Sink = Mutex<Vec<(fmi2Status, String)>>;

// The master's logger, as crate::test_support::callbacks takes it.
unsafe extern "C" fn log6(
    env: fmi2ComponentEnvironment,
    _n: fmi2String,
    status: fmi2Status,
    _c: fmi2String,
    _fmt: fmi2String,
    msg: *const c_char,
) {
    let sink = &*(env as *const Sink);
    let m = CStr::from_ptr(msg).to_string_lossy().into_owned();
    sink.lock().unwrap().push((status, m));
}

struct Harness {
    sink: Box<Sink>,
    c: fmi2Component,
    _shared: std::sync::RwLockReadGuard<'static, ()>,
}

fn callbacks(sink: &Sink) -> fmi2CallbackFunctions {
    crate::test_support::callbacks(log6, sink as *const Sink as *mut c_void)
}

fn new_instance(sink: &Sink, name: &str) -> fmi2Component {
    let f = callbacks(sink);
    let name = CString::new(name).unwrap();
    let guid = CString::new(Toy::description().guid()).unwrap();
    unsafe { instantiate::<Toy>(name.as_ptr(), fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), &f, fmi2False, fmi2False) }
}

impl Harness {
    fn new() -> Harness {
        let shared = crate::statics::TEST_LOCK.read().unwrap_or_else(|e| e.into_inner());
        let sink = Box::new(Sink::default());
        let c = new_instance(&sink, "toy");
        assert!(!c.is_null());
        Harness { sink, c, _shared: shared }
    }
    fn state(&self) -> State {
        unsafe { (*(self.c as *const Instance<Toy>)).core.state }
    }
    fn set(&self, vr: u32, x: f64) -> fmi2Status {
        unsafe { set_real::<Toy>(self.c, &vr, 1, &x) }
    }
    fn get(&self, vr: u32) -> (fmi2Status, f64) {
        let mut x = f64::NAN;
        let s = unsafe { get_real::<Toy>(self.c, &vr, 1, &mut x) };
        (s, x)
    }
    fn time(&self) -> f64 {
        unsafe { (*(self.c as *const Instance<Toy>)).core.time }
    }
    fn step(&self, h: f64) -> fmi2Status {
        unsafe { do_step::<Toy>(self.c, self.time(), h, fmi2True) }
    }
    fn log(&self) -> Vec<(fmi2Status, String)> {
        self.sink.lock().unwrap().clone()
    }
    fn clear_log(&self) {
        self.sink.lock().unwrap().clear();
    }

    /// A fresh instance driven into `s` by legal calls.
    fn in_state(s: State) -> Harness {
        let h = Harness::new();
        unsafe {
            match s {
                State::Instantiated => {}
                State::InitializationMode => assert_eq!(enter_initialization_mode::<Toy>(h.c), fmi2OK),
                State::StepComplete | State::StepFailed | State::Terminated => {
                    assert_eq!(enter_initialization_mode::<Toy>(h.c), fmi2OK);
                    assert_eq!(exit_initialization_mode::<Toy>(h.c), fmi2OK);
                    if s == State::StepFailed {
                        assert_eq!(h.set(U, -1.0), fmi2OK);
                        assert_eq!(h.step(0.01), fmi2Discard);
                    }
                    if s == State::Terminated {
                        assert_eq!(terminate::<Toy>(h.c), fmi2OK);
                    }
                }
                State::Error => {
                    assert_eq!(h.set(K, 0.0), fmi2OK);
                    assert_eq!(enter_initialization_mode::<Toy>(h.c), fmi2OK);
                    assert_eq!(exit_initialization_mode::<Toy>(h.c), fmi2Error);
                }
            }
        }
        assert_eq!(h.state(), s);
        h.clear_log();
        h
    }
}

impl Drop for Harness {
    fn drop(&mut self) {
        unsafe { free_instance::<Toy>(self.c) };
    }
}

/// Reference-FMUs' masks (modelica/Reference-FMUs, src/fmi2Functions.c, `MASK_fmi2...`) for the
/// states a co-simulation instance of ours can be in; written out here from their file, so that
/// our table in `mask` is checked against an independent one, not against itself.
fn reference_mask(function: &str) -> &'static [State] {
    use State::*;
    const FREE_INSTANCE: &[State] = &[Instantiated, InitializationMode, StepComplete, StepFailed, Terminated, Error];
    const GET_REAL: &[State] = &[InitializationMode, StepComplete, StepFailed, Terminated, Error];
    const SET_REAL: &[State] = &[Instantiated, InitializationMode, StepComplete];
    const GET_STATUS: &[State] = &[StepComplete, StepFailed, Terminated];
    match function {
        "fmi2SetDebugLogging" => FREE_INSTANCE,
        "fmi2SetupExperiment" | "fmi2EnterInitializationMode" => &[Instantiated],
        "fmi2ExitInitializationMode" => &[InitializationMode],
        "fmi2Terminate" => &[StepComplete, StepFailed],
        "fmi2Reset" => FREE_INSTANCE,
        "fmi2GetReal" | "fmi2GetInteger" | "fmi2GetBoolean" | "fmi2GetString" => GET_REAL,
        "fmi2SetReal" | "fmi2SetInteger" | "fmi2SetBoolean" | "fmi2SetString" => SET_REAL,
        "fmi2GetFMUstate"
        | "fmi2SetFMUstate"
        | "fmi2FreeFMUstate"
        | "fmi2SerializedFMUstateSize"
        | "fmi2SerializeFMUstate"
        | "fmi2DeSerializeFMUstate" => FREE_INSTANCE,
        "fmi2GetDirectionalDerivative" => GET_REAL,
        "fmi2SetRealInputDerivatives" => &[Instantiated, InitializationMode, StepComplete],
        "fmi2GetRealOutputDerivatives" => &[StepComplete, StepFailed, Terminated, Error],
        "fmi2DoStep" => &[StepComplete],
        "fmi2CancelStep" => &[], // StepInProgress only
        "fmi2GetStatus" | "fmi2GetRealStatus" | "fmi2GetIntegerStatus" | "fmi2GetBooleanStatus" | "fmi2GetStringStatus" => GET_STATUS,
        _ => panic!("no reference mask for {function}"),
    }
}

/// Calls `function` on `c` with harmless arguments; returns its status.
unsafe fn call_named(function: &str, c: fmi2Component, t: f64) -> fmi2Status {
    let vr = [0u32];
    let mut r = [0.0f64];
    let mut i = [0i32];
    let mut st = fmi2OK;
    let mut size = 0usize;
    match function {
        "fmi2SetDebugLogging" => set_debug_logging::<Toy>(c, fmi2False, 0, std::ptr::null()),
        "fmi2SetupExperiment" => setup_experiment::<Toy>(c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
        "fmi2EnterInitializationMode" => enter_initialization_mode::<Toy>(c),
        "fmi2ExitInitializationMode" => exit_initialization_mode::<Toy>(c),
        "fmi2Terminate" => terminate::<Toy>(c),
        "fmi2Reset" => reset::<Toy>(c),
        "fmi2GetReal" => get_real::<Toy>(c, vr.as_ptr(), 1, r.as_mut_ptr()),
        "fmi2GetInteger" => get_integer::<Toy>(c, vr.as_ptr(), 0, i.as_mut_ptr()),
        "fmi2GetBoolean" => get_boolean::<Toy>(c, vr.as_ptr(), 0, i.as_mut_ptr()),
        "fmi2GetString" => get_string::<Toy>(c, vr.as_ptr(), 0, [std::ptr::null()].as_mut_ptr()),
        "fmi2SetReal" => set_real::<Toy>(c, [U].as_ptr(), 1, [0.5].as_ptr()),
        "fmi2SetInteger" => set_integer::<Toy>(c, vr.as_ptr(), 0, i.as_ptr()),
        "fmi2SetBoolean" => set_boolean::<Toy>(c, vr.as_ptr(), 0, i.as_ptr()),
        "fmi2SetString" => set_string::<Toy>(c, vr.as_ptr(), 0, [std::ptr::null()].as_ptr()),
        "fmi2GetFMUstate"
        | "fmi2SetFMUstate"
        | "fmi2FreeFMUstate"
        | "fmi2SerializedFMUstateSize"
        | "fmi2SerializeFMUstate"
        | "fmi2DeSerializeFMUstate" => {
            // Each of these needs a state; take one with the call itself when it is the one under
            // test, so its own rule decides.
            let mut s: fmi2FMUstate = std::ptr::null_mut();
            let inst = &mut *(c as *mut Instance<Toy>);
            let state_now = inst.core.state;
            let own = || Box::into_raw(Box::new(inst.core.clone())) as fmi2FMUstate;
            let status = match function {
                "fmi2GetFMUstate" => get_fmu_state::<Toy>(c, &mut s),
                "fmi2SetFMUstate" => {
                    s = own();
                    set_fmu_state::<Toy>(c, s)
                }
                "fmi2FreeFMUstate" => {
                    s = own();
                    let st = free_fmu_state::<Toy>(c, &mut s);
                    if st == fmi2OK {
                        assert!(s.is_null());
                    }
                    st
                }
                "fmi2SerializedFMUstateSize" => {
                    s = own();
                    serialized_fmu_state_size::<Toy>(c, s, &mut size)
                }
                "fmi2SerializeFMUstate" => {
                    s = own();
                    let mut buf = vec![0 as fmi2Byte; 4096];
                    serialize_fmu_state::<Toy>(c, s, buf.as_mut_ptr(), buf.len())
                }
                _ => {
                    let bytes = serialize_core::<Toy>(&inst.core).unwrap();
                    deserialize_fmu_state::<Toy>(c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut s)
                }
            };
            if !s.is_null() {
                drop(Box::from_raw(s as *mut Core<Toy>));
            }
            if status != fmi2Error {
                assert_eq!(inst.core.state, state_now, "{function} must not change the state");
            }
            status
        }
        "fmi2GetDirectionalDerivative" => get_directional_derivative::<Toy>(c),
        "fmi2SetRealInputDerivatives" => set_real_input_derivatives::<Toy>(c, [U].as_ptr(), 1, [1].as_ptr(), [0.5].as_ptr()),
        "fmi2GetRealOutputDerivatives" => get_real_output_derivatives::<Toy>(c, [Y].as_ptr(), 1, [1].as_ptr(), r.as_mut_ptr()),
        "fmi2DoStep" => do_step::<Toy>(c, t, 0.01, fmi2True),
        "fmi2CancelStep" => cancel_step::<Toy>(c),
        "fmi2GetStatus" => get_status::<Toy>(c, fmi2DoStepStatus, &mut st),
        "fmi2GetRealStatus" => get_real_status::<Toy>(c, fmi2LastSuccessfulTime, r.as_mut_ptr()),
        "fmi2GetIntegerStatus" => get_integer_status::<Toy>(c, fmi2DoStepStatus, i.as_mut_ptr()),
        "fmi2GetBooleanStatus" => get_boolean_status::<Toy>(c, fmi2Terminated, i.as_mut_ptr()),
        "fmi2GetStringStatus" => get_string_status::<Toy>(c, fmi2DoStepStatus, [std::ptr::null()].as_mut_ptr()),
        _ => panic!("unknown function {function}"),
    }
}

/// The functions without an instance state to check; every other one of [`crate::FMI2_FUNCTIONS`]
/// is called in every state.
const WITHOUT_STATE: [&str; 4] = ["fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2Instantiate", "fmi2FreeInstance"];

#[test]
fn every_function_in_every_state_follows_the_reference_rules() {
    let with_state: Vec<&str> = crate::FMI2_FUNCTIONS.iter().copied().filter(|f| !WITHOUT_STATE.contains(f)).collect();
    assert_eq!(with_state.len(), 30);
    for f in with_state {
        let legal = reference_mask(f);
        for s in State::ALL {
            let h = Harness::in_state(s);
            let status = unsafe { call_named(f, h.c, h.time()) };
            let refused = h.log().iter().any(|(st, m)| *st == fmi2Error && m.contains("must not be called in state"));
            if legal.contains(&s) {
                assert!(!refused, "{f} is legal in {} but was refused: {:?}", s.name(), h.log());
            } else {
                assert_eq!(status, fmi2Error, "{f} is illegal in {} but returned {status}", s.name());
                assert!(refused, "{f} in {}: no message naming the state: {:?}", s.name(), h.log());
                assert_eq!(h.state(), State::Error, "{f}: after fmi2Error the instance is in the error state");
            }
        }
    }
}

/// The state a legal call of `function` in `s` leaves the instance in, with [`call_named`]'s arguments (all
/// of which succeed), from the state machine of FMI 2.0.4 section 4.2.4: the set-up and end functions move
/// along it, `fmi2Reset` goes back to `instantiated`, a step that succeeds stays in `stepComplete`, and the
/// getters, setters and FMU-state functions stay where they are. `fmi2GetDirectionalDerivative`, refused with
/// fmi2Error (not provided), leaves the instance in `error` (FMI 2.0 section 2.1.3).
fn reference_state_after(function: &str, s: State) -> State {
    match function {
        "fmi2EnterInitializationMode" => State::InitializationMode,
        "fmi2ExitInitializationMode" | "fmi2DoStep" => State::StepComplete,
        "fmi2Terminate" => State::Terminated,
        "fmi2Reset" => State::Instantiated,
        "fmi2GetDirectionalDerivative" => State::Error,
        _ => s,
    }
}

#[test]
fn every_legal_call_leaves_the_instance_in_the_state_of_the_standard() {
    let with_state: Vec<&str> = crate::FMI2_FUNCTIONS.iter().copied().filter(|f| !WITHOUT_STATE.contains(f)).collect();
    let mut legal_calls = 0;
    for f in with_state {
        for &s in reference_mask(f) {
            let h = Harness::in_state(s);
            let status = unsafe { call_named(f, h.c, h.time()) };
            let expected = reference_state_after(f, s);
            assert_eq!(h.state(), expected, "{f} in {} (status {status}): {:?}", s.name(), h.log());
            if expected != State::Error {
                assert_ne!(status, fmi2Error, "{f} in {}: {:?}", s.name(), h.log());
            }
            legal_calls += 1;
        }
    }
    // the legal (function, state) pairs of the 30 functions: 6 + 1 + 1 + 1 + 2 + 6 (set-up to reset), 4 x 5
    // getters, 4 x 3 setters, 6 x 6 FMU-state functions, 5 + 3 + 4 (derivatives), 1 + 0 (step, cancel), 5 x 3 status
    assert_eq!(legal_calls, 113);
}

#[test]
fn our_masks_are_the_reference_masks() {
    let ours: [(&str, Mask); 15] = [
        ("fmi2SetDebugLogging", mask::SET_DEBUG_LOGGING),
        ("fmi2SetupExperiment", mask::SETUP_EXPERIMENT),
        ("fmi2EnterInitializationMode", mask::ENTER_INIT),
        ("fmi2ExitInitializationMode", mask::EXIT_INIT),
        ("fmi2Terminate", mask::TERMINATE),
        ("fmi2Reset", mask::RESET),
        ("fmi2GetReal", mask::GET),
        ("fmi2SetReal", mask::SET),
        ("fmi2GetFMUstate", mask::FMU_STATE),
        ("fmi2GetDirectionalDerivative", mask::DIRECTIONAL_DERIVATIVE),
        ("fmi2DoStep", mask::DO_STEP),
        ("fmi2GetStatus", mask::GET_STATUS),
        ("fmi2SetRealInputDerivatives", mask::INPUT_DERIVATIVES),
        ("fmi2GetRealOutputDerivatives", mask::OUTPUT_DERIVATIVES),
        ("fmi2CancelStep", mask::CANCEL_STEP),
    ];
    for (f, m) in ours {
        assert_eq!(m, Mask::of(reference_mask(f)), "{f}");
    }
    // FMI 2.0 section 4.2.1: "Restrictions on using the function are the same as for the fmi2SetReal
    // function"; fmi2GetRealOutputDerivatives, unlike fmi2GetReal, not in initializationMode (the
    // standard's state table; Reference-FMUs likewise).
    assert_eq!(mask::INPUT_DERIVATIVES, mask::SET);
    assert!(mask::GET.contains(State::InitializationMode) && !mask::OUTPUT_DERIVATIVES.contains(State::InitializationMode));
}

// --- input and output derivatives ------------------------------------------------------------

impl Harness {
    fn set_du(&self, vr: u32, order: i32, x: f64) -> fmi2Status {
        unsafe { set_real_input_derivatives::<Toy>(self.c, &vr, 1, &order, &x) }
    }
    fn dy(&self, vr: u32, order: i32) -> (fmi2Status, f64) {
        let mut x = -1.0;
        let s = unsafe { get_real_output_derivatives::<Toy>(self.c, &vr, 1, &order, &mut x) };
        (s, x)
    }
    fn stored(&self, vr: u32, order: u32) -> Option<f64> {
        unsafe { (*(self.c as *const Instance<Toy>)).core.values.input_derivative(vr, order) }
    }
    fn logged_error(&self, part: &str) -> bool {
        self.log().iter().any(|(s, m)| *s == fmi2Error && m.contains(part))
    }
}

/// `call` on a fresh instance in stepComplete must be refused with fmi2Error and a message containing
/// `part`, leaving the instance in the error state.
fn refused(call: impl Fn(&Harness) -> fmi2Status, part: &str) -> Harness {
    let h = Harness::in_state(State::StepComplete);
    assert_eq!(call(&h), fmi2Error, "{part}");
    assert!(h.logged_error(part), "no message with {part:?}: {:?}", h.log());
    assert_eq!(h.state(), State::Error);
    h
}

/// One of the two derivative functions, which check their arguments alike.
#[derive(Clone, Copy, Debug)]
enum Derivatives {
    /// `fmi2SetRealInputDerivatives`
    Input,
    /// `fmi2GetRealOutputDerivatives`
    Output,
}

impl Derivatives {
    fn function(self) -> &'static str {
        match self {
            Derivatives::Input => "fmi2SetRealInputDerivatives",
            Derivatives::Output => "fmi2GetRealOutputDerivatives",
        }
    }
    /// The toy's variable the function takes, and its name.
    fn own(self) -> (u32, &'static str) {
        match self {
            Derivatives::Input => (U, "u"),
            Derivatives::Output => (Y, "y"),
        }
    }
    /// The toy's two other variables, as the refusal names them, and what it says they are not.
    fn others(self) -> ([(u32, &'static str); 2], &'static str) {
        match self {
            Derivatives::Input => ([(Y, "'y' (Output)"), (K, "'k' (Parameter)")], "a Real input"),
            Derivatives::Output => ([(U, "'u' (Input)"), (K, "'k' (Parameter)")], "a Real output"),
        }
    }
    /// The function on `c` with these arrays (`value` is read by the one, written by the other).
    unsafe fn call(self, c: fmi2Component, vr: *const u32, n: usize, order: *const i32, value: *mut f64) -> fmi2Status {
        match self {
            Derivatives::Input => set_real_input_derivatives::<Toy>(c, vr, n, order, value),
            Derivatives::Output => get_real_output_derivatives::<Toy>(c, vr, n, order, value),
        }
    }
}

/// What both derivative functions refuse (fmi2Error, a message, the error state): an unknown value
/// reference, a variable of the wrong causality, an order outside 1..=1, a NULL array with nvr > 0; and
/// nothing to do is fine, with NULL arrays too, and writes nothing.
fn derivative_arguments_are_checked(which: Derivatives) {
    let f = which.function();
    let (own, own_name) = which.own();
    let one = |vr: u32, order: i32| {
        move |h: &Harness| {
            let mut x = [1.0];
            unsafe { which.call(h.c, &vr, 1, &order, x.as_mut_ptr()) }
        }
    };
    refused(one(99, 1), &format!("{f}: unknown value reference 99"));
    let (others, not) = which.others();
    for (vr, named) in others {
        refused(one(vr, 1), &format!("{named} is not {not}"));
    }
    for order in [0, 2, -1] {
        refused(one(own, order), &format!("order {order} of '{own_name}' is not in 1..=1"));
    }
    let null = format!("{f}: vr, order or value array is NULL but nvr > 0");
    refused(|h| unsafe { which.call(h.c, std::ptr::null(), 1, [1].as_ptr(), [1.0].as_mut_ptr()) }, &null);
    refused(|h| unsafe { which.call(h.c, [own].as_ptr(), 1, std::ptr::null(), [1.0].as_mut_ptr()) }, &null);
    refused(|h| unsafe { which.call(h.c, [own].as_ptr(), 1, [1].as_ptr(), std::ptr::null_mut()) }, &null);
    let h = Harness::in_state(State::StepComplete);
    let mut x = [-1.0];
    assert_eq!(unsafe { which.call(h.c, std::ptr::null(), 0, std::ptr::null(), x.as_mut_ptr()) }, fmi2OK);
    assert_eq!(unsafe { which.call(h.c, std::ptr::null(), 0, std::ptr::null(), std::ptr::null_mut()) }, fmi2OK);
    assert_eq!(x, [-1.0]);
    assert_eq!(h.state(), State::StepComplete);
}

#[test]
fn input_derivative_arguments_are_checked() {
    derivative_arguments_are_checked(Derivatives::Input);
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        refused(|h| h.set_du(U, 1, x), &format!("derivative of order 1 of 'u': {x} is not a finite number"));
    }
    // a refused call stores nothing, not even its good first entry
    let h =
        refused(|h| unsafe { set_real_input_derivatives::<Toy>(h.c, [U, U].as_ptr(), 2, [1, 2].as_ptr(), [1.0, 2.0].as_ptr()) }, "order 2");
    assert_eq!(h.stored(U, 1), None);
    let h = Harness::in_state(State::StepComplete);
    assert_eq!(h.set_du(U, 1, -3.5), fmi2OK);
    assert_eq!(h.stored(U, 1), Some(-3.5));
}

#[test]
fn output_derivative_arguments_are_checked() {
    derivative_arguments_are_checked(Derivatives::Output);
    // the model's non-finite derivative is an error naming the variable
    refused(
        |h| {
            assert_eq!(h.set(U, 7.0), fmi2OK);
            h.dy(Y, 1).0
        },
        "the model computed the derivative of order 1 of y = NaN",
    );
}

#[test]
fn without_the_capability_both_functions_are_refused() {
    let _shared = crate::statics::TEST_LOCK.read().unwrap_or_else(|e| e.into_inner());
    let sink = Sink::default();
    let f = callbacks(&sink);
    let (name, guid) = (CString::new("plain").unwrap(), CString::new(Plain::description().guid()).unwrap());
    for which in 0..2 {
        let c = unsafe { instantiate::<Plain>(name.as_ptr(), fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), &f, 0, 0) };
        unsafe {
            assert_eq!(enter_initialization_mode::<Plain>(c), fmi2OK);
            assert_eq!(exit_initialization_mode::<Plain>(c), fmi2OK);
            let mut x = 0.0;
            let s = if which == 0 {
                set_real_input_derivatives::<Plain>(c, &U, 1, &1, &1.0)
            } else {
                get_real_output_derivatives::<Plain>(c, &Y, 1, &1, &mut x)
            };
            assert_eq!(s, fmi2Error);
            assert_eq!((*(c as *const Instance<Plain>)).core.state, State::Error);
            free_instance::<Plain>(c);
        }
    }
    let log = sink.lock().unwrap();
    assert!(
        log.iter().any(|(_, m)| m == "fmi2SetRealInputDerivatives: not supported by this FMU (canInterpolateInputs=\"false\")"),
        "{log:?}"
    );
    assert!(
        log.iter().any(|(_, m)| m == "fmi2GetRealOutputDerivatives: not supported by this FMU (maxOutputDerivativeOrder=\"0\")"),
        "{log:?}"
    );
}

#[test]
fn the_capabilities_are_written_from_the_description() {
    let toy = crate::xml::model_description(Toy::description(), "");
    let plain = crate::xml::model_description(Plain::description(), "");
    let flags = |x: &str| x.lines().find(|l| l.contains("<CoSimulation")).unwrap().to_string();
    assert!(flags(&toy).contains(r#"canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canRunAsynchronuously="false""#), "{}", flags(&toy));
    assert!(flags(&plain).contains(r#" canInterpolateInputs="false" maxOutputDerivativeOrder="0" "#), "{}", flags(&plain));
    // the layer's flags, once each
    for (name, value) in crate::capabilities::LAYER.attributes() {
        assert_eq!(flags(&plain).matches(&format!(" {name}=\"{value}\"")).count(), 1, "{name}");
    }
}

#[test]
fn input_derivatives_hold_for_the_next_step_only() {
    let h = Harness::in_state(State::StepComplete);
    // k = 1: y(0.5) = 0.5 (u + du 0.25) with u = 1, du = 2
    assert_eq!(h.set(U, 1.0), fmi2OK);
    assert_eq!(h.set_du(U, 1, 2.0), fmi2OK);
    assert_eq!(h.step(0.5), fmi2OK);
    assert_eq!(h.get(Y), (fmi2OK, 0.75));
    // the output derivative at the step's end, with the input as the step had it there: u + du h = 2
    assert_eq!(h.dy(Y, 1), (fmi2OK, 2.0));
    // the step ended the derivative: the next one holds u (set by fmi2SetReal alone, or not at all)
    assert_eq!(h.stored(U, 1), None);
    assert_eq!(h.step(0.5), fmi2OK);
    assert_eq!(h.get(Y), (fmi2OK, 1.25));
    // the order of value and derivative at one communication point does not matter
    assert_eq!(h.set_du(U, 1, 4.0), fmi2OK);
    assert_eq!(h.set(U, 2.0), fmi2OK);
    assert_eq!(h.stored(U, 1), Some(4.0));
    // ... and a derivative set again replaces the first
    assert_eq!(h.set_du(U, 1, 2.0), fmi2OK);
    assert_eq!(h.step(0.5), fmi2OK);
    assert_eq!(h.get(Y), (fmi2OK, 1.25 + 0.5 * (2.0 + 0.5)));
    // new inputs at this point: the output derivative follows them
    assert_eq!(h.set(U, 3.0), fmi2OK);
    assert_eq!(h.dy(Y, 1), (fmi2OK, 3.0));
}

#[test]
fn input_derivatives_set_before_the_first_step_apply_to_it_and_reset_clears_them() {
    for s in [State::Instantiated, State::InitializationMode] {
        let h = Harness::in_state(s);
        assert_eq!(h.set(U, 1.0), fmi2OK);
        assert_eq!(h.set_du(U, 1, 2.0), fmi2OK);
        unsafe {
            if s == State::Instantiated {
                assert_eq!(enter_initialization_mode::<Toy>(h.c), fmi2OK);
            }
            assert_eq!(exit_initialization_mode::<Toy>(h.c), fmi2OK);
        }
        assert_eq!(h.step(0.5), fmi2OK);
        assert_eq!(h.get(Y), (fmi2OK, 0.75), "{}", s.name());
    }
    let h = Harness::new();
    assert_eq!(h.set_du(U, 1, 2.0), fmi2OK);
    assert_eq!(unsafe { reset::<Toy>(h.c) }, fmi2OK);
    assert_eq!(h.stored(U, 1), None);
}

#[test]
fn input_derivatives_are_part_of_the_fmu_state() {
    let h = Harness::in_state(State::StepComplete);
    assert_eq!(h.set(U, 1.0), fmi2OK);
    assert_eq!(h.set_du(U, 1, 2.0), fmi2OK);
    let mut saved: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(unsafe { get_fmu_state::<Toy>(h.c, &mut saved) }, fmi2OK);
    let bytes = serialize_core::<Toy>(unsafe { &(*(h.c as *const Instance<Toy>)).core }).unwrap();
    assert_eq!(h.step(0.5), fmi2OK);
    assert_eq!(h.stored(U, 1), None);
    assert_eq!(unsafe { set_fmu_state::<Toy>(h.c, saved) }, fmi2OK);
    assert_eq!(h.stored(U, 1), Some(2.0));
    assert_eq!(h.step(0.5), fmi2OK);
    assert_eq!(h.get(Y), (fmi2OK, 0.75));
    let core = deserialize_core::<Toy>(&bytes).unwrap();
    assert_eq!(core.values.input_derivative(U, 1), Some(2.0));
    unsafe { free_fmu_state::<Toy>(h.c, &mut saved) };
}

#[test]
fn output_derivatives_are_answered_in_every_state_of_the_mask() {
    // after a discarded step (stepFailed) and in terminated: the model's values at its last good time
    for s in [State::StepFailed, State::Terminated] {
        let h = Harness::in_state(s);
        assert_eq!(h.dy(Y, 1).0, fmi2OK, "{}", s.name());
    }
    // in the error state too (the standard: for debugging), as far as the model has anything (the toy
    // answers from its last rate)
    let h = Harness::in_state(State::Error);
    assert_eq!(h.dy(Y, 1).0, fmi2OK);
    assert_eq!(h.state(), State::Error);
}

#[test]
fn a_failed_step_leaves_the_values_of_the_last_successful_time() {
    // Discard: the step's half-written output is not what the master reads afterwards.
    let h = Harness::new();
    unsafe {
        assert_eq!(enter_initialization_mode::<Toy>(h.c), fmi2OK);
        assert_eq!(exit_initialization_mode::<Toy>(h.c), fmi2OK);
        assert_eq!(h.set(U, 2.0), fmi2OK);
        assert_eq!(h.step(0.5), fmi2OK);
        assert_eq!(h.set(U, -1.0), fmi2OK);
        assert_eq!(h.step(0.5), fmi2Discard);
        assert_eq!(h.state(), State::StepFailed);
        assert_eq!(h.get(Y), (fmi2OK, 1.0));
    }
    // Error from a non-finite output: in the error state (reads allowed for debugging) no NaN is handed out.
    let h = Harness::new();
    unsafe {
        assert_eq!(enter_initialization_mode::<Toy>(h.c), fmi2OK);
        assert_eq!(exit_initialization_mode::<Toy>(h.c), fmi2OK);
        assert_eq!(h.set(U, 2.0), fmi2OK);
        assert_eq!(h.step(0.5), fmi2OK);
        assert_eq!(h.set(U, 50.0), fmi2OK);
        assert_eq!(h.step(0.5), fmi2Error);
        assert_eq!(h.state(), State::Error);
        let (status, y) = h.get(Y);
        assert!(status == fmi2Error || (status == fmi2OK && y == 1.0), "{status} {y}");
    }
}

#[test]
fn the_state_transitions() {
    let h = Harness::new();
    unsafe {
        assert_eq!(enter_initialization_mode::<Toy>(h.c), fmi2OK);
        assert_eq!(h.state(), State::InitializationMode);
        assert_eq!(exit_initialization_mode::<Toy>(h.c), fmi2OK);
        assert_eq!(h.state(), State::StepComplete);
        assert_eq!(h.set(U, 2.0), fmi2OK);
        assert_eq!(h.step(0.5), fmi2OK);
        assert_eq!(h.get(Y), (fmi2OK, 1.0));
        assert_eq!(h.set(U, -1.0), fmi2OK);
        assert_eq!(h.step(0.5), fmi2Discard);
        assert_eq!(h.state(), State::StepFailed);
        let mut term = fmi2False;
        assert_eq!(get_boolean_status::<Toy>(h.c, fmi2Terminated, &mut term), fmi2OK);
        assert_eq!(term, fmi2True);
        let mut last = 0.0;
        assert_eq!(get_real_status::<Toy>(h.c, fmi2LastSuccessfulTime, &mut last), fmi2OK);
        assert_eq!(last, 0.5);
        assert_eq!(terminate::<Toy>(h.c), fmi2OK);
        assert_eq!(h.state(), State::Terminated);
        assert_eq!(reset::<Toy>(h.c), fmi2OK);
        assert_eq!(h.state(), State::Instantiated);
    }
}

#[test]
fn a_panic_is_an_error_with_its_message_and_the_instance_goes_to_error() {
    let h = Harness::in_state(State::StepComplete);
    assert_eq!(h.set(U, 13.0), fmi2OK);
    assert_eq!(h.step(0.1), fmi2Error);
    assert_eq!(h.state(), State::Error);
    assert!(h.log().iter().any(|(s, m)| *s == fmi2Error && m.contains("panic: thirteen")), "{:?}", h.log());
    // reset brings it back
    assert_eq!(unsafe { reset::<Toy>(h.c) }, fmi2OK);
    assert_eq!(h.state(), State::Instantiated);
}

#[test]
fn blank_or_missing_instance_names_are_refused() {
    let _shared = crate::statics::TEST_LOCK.read().unwrap_or_else(|e| e.into_inner());
    let sink = Sink::default();
    for name in ["", "   ", "\t"] {
        assert!(new_instance(&sink, name).is_null(), "{name:?}");
    }
    assert!(sink.lock().unwrap().iter().all(|(s, m)| *s == fmi2Error && m.contains("instanceName")));
    let f = callbacks(&sink);
    let guid = CString::new(Toy::description().guid()).unwrap();
    let c = unsafe { instantiate::<Toy>(std::ptr::null(), fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), &f, 0, 0) };
    assert!(c.is_null());
}

/// A step of `h` from `start` (a fresh instance, set up to start there and initialised) is refused with
/// fmi2Error and a message containing `part`, and the slave's time stays at `start`.
fn step_is_refused(start: f64, h: f64, part: &str) {
    let inst = Harness::new();
    unsafe {
        assert_eq!(setup_experiment::<Toy>(inst.c, fmi2False, 0.0, start, fmi2False, 0.0), fmi2OK);
        assert_eq!(enter_initialization_mode::<Toy>(inst.c), fmi2OK);
        assert_eq!(exit_initialization_mode::<Toy>(inst.c), fmi2OK);
        assert_eq!(do_step::<Toy>(inst.c, start, h, fmi2True), fmi2Error);
    }
    assert!(inst.log().iter().any(|(s, m)| *s == fmi2Error && m.contains(part)), "{:?}", inst.log());
    assert_eq!(inst.time(), start);
}

#[test]
fn steps_that_do_not_advance_time_or_end_beyond_it_are_refused() {
    // 1e-12 is below the spacing of doubles at 1e6 (1.2e-10)
    step_is_refused(1.0e6, 1.0e-12, "resolution");
    step_is_refused(1.0e308, 1.0e308, "not a finite time");
}

#[test]
fn a_serialized_state_is_restored_only_exactly_as_written() {
    let h = Harness::in_state(State::StepComplete);
    assert_eq!(h.set(U, 2.0), fmi2OK);
    assert_eq!(h.step(0.25), fmi2OK);
    let good = serialize_core::<Toy>(unsafe { &(*(h.c as *const Instance<Toy>)).core }).unwrap();
    let restore = |b: &[u8]| -> fmi2Status {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        let st = unsafe { deserialize_fmu_state::<Toy>(h.c, b.as_ptr() as *const fmi2Byte, b.len(), &mut s) };
        if !s.is_null() {
            unsafe { drop(Box::from_raw(s as *mut Core<Toy>)) };
        }
        st
    };
    assert_eq!(restore(&good), fmi2OK);
    let mut longer = good.clone();
    longer.push(0);
    assert_eq!(restore(&longer), fmi2Error);
    assert_eq!(restore(&good[..good.len() - 1]), fmi2Error);
    assert_eq!(restore(&good[..5]), fmi2Error);
    for bit in [0usize, 8 * 9, 8 * 17 + 3, 8 * (good.len() - 1) + 7, 8 * (STATE_HEADER + 4) + 1] {
        let mut flipped = good.clone();
        flipped[bit / 8] ^= 1 << (bit % 8);
        assert_eq!(restore(&flipped), fmi2Error, "bit {bit}");
    }
    assert!(h.log().iter().filter(|(s, _)| *s == fmi2Error).count() >= 8);
}

#[test]
fn computed_integers_lie_in_their_range_before_they_are_computed() {
    use crate::description::{Enumeration, Start};
    let d = Description {
        model_name: "T",
        model_identifier: "T",
        description: "",
        author: "",
        version: "0",
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 1.0, tolerance: 1e-6, step_size: 1e-3 },
        capabilities: Capabilities::NONE,
        enumerations: vec![Enumeration { name: "E", description: "", items: &[("a", ""), ("b", "")] }],
        variables: vec![
            Variable { vr: 0, ..Variable::enumeration("e", 0, Causality::Output, Variability::Discrete, None, "") },
            Variable { vr: 1, ..Variable::integer("n", Causality::Output, Variability::Discrete, None, "").range(Some(2.0), Some(5.0)) },
            Variable { vr: 2, ..Variable::integer("m", Causality::Parameter, Variability::Fixed, Some(4), "") },
        ],
        guid_cache: Default::default(),
    };
    assert_eq!(d.variables[2].start, Start::Integer(4));
    assert_eq!(Values::from_start(&d).integers, vec![1, 2, 4]);
}

#[test]
fn every_error_leaves_the_instance_in_the_error_state_until_reset() {
    let h = Harness::in_state(State::StepComplete);
    // an out-of-range value: refused, nothing changed, and the instance cannot go on
    assert_eq!(h.set(U, f64::NAN), fmi2Error);
    assert_eq!(h.state(), State::Error);
    assert_eq!(h.set(U, 1.0), fmi2Error);
    assert_eq!(h.step(0.1), fmi2Error);
    // the getters still answer, reset starts again
    assert_eq!(h.get(Y), (fmi2OK, 0.0));
    assert_eq!(unsafe { reset::<Toy>(h.c) }, fmi2OK);
    assert_eq!(h.state(), State::Instantiated);
}

#[test]
fn a_non_finite_output_is_an_error_not_a_value() {
    let h = Harness::in_state(State::StepComplete);
    // k u h overflows to inf
    assert_eq!(h.set(U, 1e308), fmi2OK);
    assert_eq!(h.step(1e300), fmi2Error);
    assert!(h.log().iter().any(|(s, m)| *s == fmi2Error && m.contains("y = inf")), "{:?}", h.log());
    assert_eq!(h.state(), State::Error);
}

#[test]
fn outputs_read_in_initialization_mode_before_the_values_allow_an_initial_state() {
    // libcosim reads outputs in initialization mode before it applies the start values: a value set
    // that has no initial state yet is a warning there, and an error only at exit.
    let h = Harness::new();
    assert_eq!(h.set(K, 0.0), fmi2OK);
    assert_eq!(unsafe { enter_initialization_mode::<Toy>(h.c) }, fmi2OK);
    assert_eq!(h.get(Y), (fmi2Warning, 0.0));
    assert_eq!(h.state(), State::InitializationMode);
    assert!(h.log().iter().any(|(s, m)| *s == fmi2Warning && m.contains("no initial state") && m.contains("k = 0")), "{:?}", h.log());
    assert_eq!(h.set(K, 2.0), fmi2OK);
    assert_eq!(h.get(Y), (fmi2OK, 0.0));
    assert_eq!(unsafe { exit_initialization_mode::<Toy>(h.c) }, fmi2OK);
    // ... and kept so, exit refuses it
    let h = Harness::new();
    assert_eq!(h.set(K, 0.0), fmi2OK);
    assert_eq!(unsafe { enter_initialization_mode::<Toy>(h.c) }, fmi2OK);
    assert_eq!(h.get(Y).0, fmi2Warning);
    assert_eq!(unsafe { exit_initialization_mode::<Toy>(h.c) }, fmi2Error);
    assert_eq!(h.state(), State::Error);
}

#[test]
fn a_guid_given_ahead_of_time_is_accepted_without_computing_the_guid_and_the_computed_one_still_is() {
    let _shared = crate::statics::TEST_LOCK.read().unwrap_or_else(|e| e.into_inner());
    let sink = Sink::default();
    let f = callbacks(&sink);
    let name = CString::new("ahead").unwrap();
    let d = Ahead::description();
    let inst = |g: &str| {
        let g = CString::new(g).unwrap();
        unsafe { instantiate::<Ahead>(name.as_ptr(), fmi2CoSimulation, g.as_ptr(), std::ptr::null(), &f, 0, 0) }
    };
    // the GUID given ahead of time: no XML written, no hash
    let c = inst(STALE_GUID);
    assert!(!c.is_null());
    assert!(!d.guid_cache.guid_computed());
    // a serialized state carries it, and reads back, still without computing
    unsafe {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(get_fmu_state::<Ahead>(c, &mut s), fmi2OK);
        let mut n = 0;
        assert_eq!(serialized_fmu_state_size::<Ahead>(c, s, &mut n), fmi2OK);
        let mut b = vec![0 as fmi2Byte; n];
        assert_eq!(serialize_fmu_state::<Ahead>(c, s, b.as_mut_ptr(), n), fmi2OK);
        assert_eq!(deserialize_fmu_state::<Ahead>(c, b.as_ptr(), n, &mut s), fmi2OK);
        assert_eq!(free_fmu_state::<Ahead>(c, &mut s), fmi2OK);
        free_instance::<Ahead>(c);
    }
    assert!(!d.guid_cache.guid_computed());
    // the table's own GUID (what `cargo xtask fmu` writes into the XML it packs) is accepted too
    let c = inst(d.guid());
    assert!(!c.is_null());
    unsafe { free_instance::<Ahead>(c) };
    // anything else is refused, naming the table's GUID
    assert!(inst("{00000000-0000-5000-8000-000000000002}").is_null());
    let log = sink.lock().unwrap();
    assert!(log.iter().any(|(s, m)| *s == fmi2Error && m.contains(d.guid())), "{log:?}");
    // the test every FMU crate runs catches the stale GUID
    let dir = std::env::temp_dir().join(format!("fmi2-ahead-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("crate")).unwrap();
    std::fs::create_dir_all(dir.join("modelDescription")).unwrap();
    std::fs::write(dir.join("modelDescription/Ahead.xml"), crate::xml::model_description(d, d.guid())).unwrap();
    let e = crate::committed_model_description_is_current(d, dir.join("crate").to_str().unwrap()).unwrap_err();
    assert!(e.contains(STALE_GUID) && e.contains(d.guid()), "{e}");
    let fresh = Description { guid_cache: crate::DescriptionCache::ahead_of_time(d.guid().to_string().leak()), ..d.clone() };
    crate::committed_model_description_is_current(&fresh, dir.join("crate").to_str().unwrap()).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_guid_is_read_from_a_model_description_at_compile_time() {
    const G: [u8; crate::guid::GUID_LEN] = crate::guid::guid_in(
        br#"<?xml version="1.0"?><fmiModelDescription fmiVersion="2.0" modelName="T" guid="{12345678-9abc-5def-8123-456789abcdef}" x="y">"#,
    );
    assert_eq!(std::str::from_utf8(&G).unwrap(), "{12345678-9abc-5def-8123-456789abcdef}");
    let d = Toy::description();
    let xml = crate::xml::model_description(d, d.guid());
    assert_eq!(std::str::from_utf8(&crate::guid::guid_in(xml.as_bytes())).unwrap(), d.guid());
}

// --- the cost of a communication step --------------------------------------------------------

/// Counts the heap allocations of each thread (the unit tests run on several at once), for
/// [`a_communication_step_allocates_nothing`].
struct CountingAllocator;

thread_local! {
    static ALLOCATIONS: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

fn allocations() -> u64 {
    ALLOCATIONS.try_with(|n| n.get()).unwrap_or(0)
}

unsafe impl std::alloc::GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, l: std::alloc::Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        std::alloc::System.alloc(l)
    }
    unsafe fn dealloc(&self, p: *mut u8, l: std::alloc::Layout) {
        std::alloc::System.dealloc(p, l)
    }
    unsafe fn realloc(&self, p: *mut u8, l: std::alloc::Layout, size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        std::alloc::System.realloc(p, l, size)
    }
}

#[global_allocator]
static COUNTING: CountingAllocator = CountingAllocator;

/// What a master does at every communication point (set the inputs and their derivatives, step, read
/// the outputs and their derivatives) costs the layer no heap allocation: the values are looked up by
/// value reference, checked in place and the outputs computed into a buffer the instance keeps (issue
/// 11; before, the cycle below allocated nine times: the checked values of fmi2SetReal and the requests
/// and checked values of fmi2SetRealInputDerivatives, a copy of the values per output refresh, the requests
/// and results of each fmi2GetRealOutputDerivatives). The toy model allocates nothing itself, so what is
/// counted is the layer's.
#[test]
fn a_communication_step_allocates_nothing() {
    let h = Harness::in_state(State::StepComplete);
    let cycle = |k: u32| {
        // (away from the toy's u = 7 and 13, its NaN and its panic)
        let u = 0.5 + 1e-3 * k as f64;
        assert_eq!(h.set(U, u), fmi2OK);
        assert_eq!(h.set_du(U, 1, 0.5), fmi2OK);
        assert_eq!(h.get(Y).0, fmi2OK);
        assert_eq!(h.dy(Y, 1).0, fmi2OK);
        assert_eq!(h.step(1e-3), fmi2OK);
        assert_eq!(h.get(Y).0, fmi2OK);
        assert_eq!(h.dy(Y, 1).0, fmi2OK);
    };
    // the first cycle may size the instance's buffers
    cycle(0);
    let before = allocations();
    for k in 1..=100 {
        cycle(k);
    }
    assert_eq!(allocations() - before, 0, "heap allocations in 100 communication steps");
    // the count itself works: a refused call formats its message
    let before = allocations();
    assert_eq!(h.set(99, 0.0), fmi2Error);
    assert!(allocations() > before);
}
