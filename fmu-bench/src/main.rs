//! `fmu-bench`: the "in-process" number of the muscle benchmark.
//!
//! Loads a packaged FMI 2.0 Co-Simulation FMU (the `.fmu` zip, unpacked here, or an already
//! unpacked directory) with `libloading`, declaring by hand the few C entry points it needs, and
//! runs the Millard et al. (2013) benchmark on it:
//!
//! ```text
//! l_mt(t) = l0 cos(alpha0) + l_ts + 0.5 l0 sin(2 pi t),  v_mt = dl_mt/dt,  0 <= t <= 1 s
//! ```
//!
//! with constant activation `a` (excitation u = steady-state excitation of `a`, a_start = a),
//! at fixed communication steps (1 ms), for each requested activation and contraction model.
//! Only the stepping loop (doStep, setReal l_mt/v_mt, getReal F_t per step — what any master
//! does) is timed with `std::time::Instant`; loading, instantiation and initialisation are not.
//!
//! Output: one JSON line per run on stdout; with `--csv DIR` also `DIR/<contraction>_a<act>.csv`
//! (columns time,F_t) per run (the last repeat). Errors: one line on stderr, exit code 1
//! (2 for usage errors).
//!
//! No FMU code is linked into this binary, so it measures the packaged `.so` exactly as an
//! importer sees it.

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::exit;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

// ---------------------------------------------------------------------------------------------
// FMI 2.0 C types (fmi2TypesPlatform.h / fmi2FunctionTypes.h), only what is used here.

type Fmi2Component = *mut c_void;
type Fmi2Status = c_int; // fmi2OK = 0, Warning 1, Discard 2, Error 3, Fatal 4, Pending 5
type Fmi2ValueReference = u32;
const FMI2_OK: Fmi2Status = 0;
const FMI2_WARNING: Fmi2Status = 1;
const FMI2_COSIMULATION: c_int = 1;
const FMI2_TRUE: c_int = 1;
const FMI2_FALSE: c_int = 0;

/// `fmi2CallbackLogger`: `void (*)(fmi2ComponentEnvironment, fmi2String instanceName,
/// fmi2Status, fmi2String category, fmi2String message, ...)` — variadic in C.
type Fmi2Logger = unsafe extern "C" fn(*mut c_void, *const c_char, Fmi2Status, *const c_char, *const c_char, ...);

#[repr(C)]
struct Fmi2CallbackFunctions {
    logger: Fmi2Logger,
    allocate_memory: unsafe extern "C" fn(usize, usize) -> *mut c_void,
    free_memory: unsafe extern "C" fn(*mut c_void),
    step_finished: Option<unsafe extern "C" fn(*mut c_void, Fmi2Status)>,
    component_environment: *mut c_void,
}

extern "C" {
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

type Instantiate = unsafe extern "C" fn(
    *const c_char,                // instanceName
    c_int,                        // fmuType
    *const c_char,                // fmuGUID
    *const c_char,                // fmuResourceLocation
    *const Fmi2CallbackFunctions, // functions
    c_int,                        // visible
    c_int,                        // loggingOn
) -> Fmi2Component;
type SetupExperiment = unsafe extern "C" fn(Fmi2Component, c_int, f64, f64, c_int, f64) -> Fmi2Status;
type NoArg = unsafe extern "C" fn(Fmi2Component) -> Fmi2Status;
type FreeInstance = unsafe extern "C" fn(Fmi2Component);
type SetReal = unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *const f64) -> Fmi2Status;
type GetReal = unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *mut f64) -> Fmi2Status;
type SetInteger = unsafe extern "C" fn(Fmi2Component, *const Fmi2ValueReference, usize, *const c_int) -> Fmi2Status;
type DoStep = unsafe extern "C" fn(Fmi2Component, f64, f64, c_int) -> Fmi2Status;

/// Messages the FMU logged with status >= Warning, counted over the whole process.
static WARNINGS: AtomicUsize = AtomicUsize::new(0);
static VERBOSE: AtomicUsize = AtomicUsize::new(0);

/// The logger, written non-variadic: a Rust `extern "C" fn` cannot itself be variadic on
/// stable. It is cast to the variadic `Fmi2Logger` pointer type in `callbacks()`. On x86_64
/// System V (the only platform of this FMU, binaries/linux64) that is ABI-compatible for the
/// five fixed arguments: variadic and non-variadic calls pass them in the same registers
/// (rdi, rsi, edx, rcx, r8); the caller of a variadic function additionally sets %al to the
/// number of vector registers used, which a non-variadic callee simply ignores, and any extra
/// arguments beyond those declared are never read. Our FMUs always log with the format "%s"
/// and the text as its one argument, which arrives in the sixth integer register (r9) and is
/// declared here as `arg`; any other format is printed as it is, unexpanded.
extern "C" fn logger(
    _env: *mut c_void,
    name: *const c_char,
    status: Fmi2Status,
    category: *const c_char,
    format: *const c_char,
    arg: *const c_char,
) {
    let s = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: FMI strings are NUL-terminated and live for the duration of the call.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    if status >= FMI2_WARNING {
        WARNINGS.fetch_add(1, Ordering::Relaxed);
    }
    if status >= FMI2_WARNING || VERBOSE.load(Ordering::Relaxed) > 0 {
        let st = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"].get(status as usize).copied().unwrap_or("?");
        let text = if s(format) == "%s" { s(arg) } else { s(format) };
        eprintln!("[fmu {} {} {}] {}", s(name), st, s(category), text);
    }
}

fn callbacks() -> Box<Fmi2CallbackFunctions> {
    type Fixed = extern "C" fn(*mut c_void, *const c_char, Fmi2Status, *const c_char, *const c_char, *const c_char);
    // SAFETY: see the comment on `logger` (same fixed-argument ABI on x86_64 SysV).
    let logger: Fmi2Logger = unsafe { std::mem::transmute::<Fixed, Fmi2Logger>(logger) };
    Box::new(Fmi2CallbackFunctions {
        logger,
        allocate_memory: calloc,
        free_memory: free,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    })
}

// ---------------------------------------------------------------------------------------------
// Errors: one line, non-zero exit.

fn die(msg: impl std::fmt::Display) -> ! {
    eprintln!("fmu-bench: error: {}", msg);
    exit(1)
}

fn usage(msg: impl std::fmt::Display) -> ! {
    eprintln!("fmu-bench: error: {} (see --help)", msg);
    exit(2)
}

const HELP: &str = "\
usage: fmu-bench [FMU_OR_DIR] [options]

Runs the Millard 2013 benchmark (1 s sinusoidal path, constant activation) on a packaged FMI 2.0
CS musculotendon FMU loaded at run time; prints one JSON line per run.

  FMU_OR_DIR            .fmu file or unpacked FMU directory (default target/fmu/Musculotendon.fmu)
  --contraction C       massless | with_mass | both (default massless)
  --activations LIST    comma-separated activations in [0,1] (default 0,0.1,...,1)
  --step H              communication step [s] (default 0.001)
  --t-end T             end time [s] (default 1)
  --rtol R              set the FMU's rtol parameter (default: the FMU's start value)
  --repeats N           run each case N times, one JSON line each (default 1)
  --csv DIR             write DIR/<contraction>_a<activation>.csv (time,F_t) per case
  --verbose             loggingOn = true and print every FMU log message to stderr
";

struct Args {
    fmu: PathBuf,
    contractions: Vec<&'static str>,
    activations: Vec<f64>,
    step: f64,
    t_end: f64,
    rtol: Option<f64>,
    repeats: usize,
    csv: Option<PathBuf>,
    verbose: bool,
}

fn parse_args() -> Args {
    let mut a = Args {
        fmu: PathBuf::from("target/fmu/Musculotendon.fmu"),
        contractions: vec!["massless"],
        activations: (0..=10).map(|i| i as f64 / 10.0).collect(),
        step: 1e-3,
        t_end: 1.0,
        rtol: None,
        repeats: 1,
        csv: None,
        verbose: false,
    };
    let mut it = std::env::args().skip(1);
    let num = |flag: &str, v: Option<String>| -> f64 {
        let v = v.unwrap_or_else(|| usage(format!("{} needs a value", flag)));
        match v.parse::<f64>() {
            Ok(x) if x.is_finite() && x > 0.0 => x,
            _ => usage(format!("{} must be a positive number, got {:?}", flag, v)),
        }
    };
    let mut positional = false;
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "-h" | "--help" => {
                print!("{}", HELP);
                exit(0)
            }
            "--contraction" => {
                a.contractions = match it.next().as_deref() {
                    Some("massless") => vec!["massless"],
                    Some("with_mass") => vec!["with_mass"],
                    Some("both") => vec!["massless", "with_mass"],
                    other => usage(format!("--contraction must be massless, with_mass or both, got {:?}", other)),
                }
            }
            "--activations" => {
                let v = it.next().unwrap_or_else(|| usage("--activations needs a value"));
                a.activations = v
                    .split(',')
                    .filter(|s| !s.trim().is_empty())
                    .map(|s| match s.trim().parse::<f64>() {
                        Ok(x) if (0.0..=1.0).contains(&x) => x,
                        _ => usage(format!("activation {:?} is not a number in [0, 1]", s)),
                    })
                    .collect();
                if a.activations.is_empty() {
                    usage("--activations is empty");
                }
            }
            "--step" => a.step = num("--step", it.next()),
            "--t-end" => a.t_end = num("--t-end", it.next()),
            "--rtol" => a.rtol = Some(num("--rtol", it.next())),
            "--repeats" => {
                let v = num("--repeats", it.next());
                if v.fract() != 0.0 {
                    usage("--repeats must be a whole number");
                }
                a.repeats = v as usize;
            }
            "--csv" => a.csv = Some(PathBuf::from(it.next().unwrap_or_else(|| usage("--csv needs a directory")))),
            "--verbose" => a.verbose = true,
            s if s.starts_with('-') => usage(format!("unknown option {}", s)),
            s => {
                if positional {
                    usage(format!("unexpected argument {}", s));
                }
                positional = true;
                a.fmu = PathBuf::from(s);
            }
        }
    }
    if a.step > a.t_end {
        usage("--step must not exceed --t-end");
    }
    a
}

// ---------------------------------------------------------------------------------------------
// The FMU on disk: unpack, model description.

/// A temporary directory removed on drop.
struct TempDir(PathBuf);
impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn unpack(fmu: &Path) -> TempDir {
    let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.subsec_nanos()).unwrap_or(0);
    let dir = std::env::temp_dir().join(format!("fmu-bench-{}-{}", std::process::id(), nanos));
    let tmp = TempDir(dir);
    let file = std::fs::File::open(fmu).unwrap_or_else(|e| die(format!("cannot open {}: {}", fmu.display(), e)));
    let mut zip = zip::ZipArchive::new(file).unwrap_or_else(|e| die(format!("{} is not a zip: {}", fmu.display(), e)));
    zip.extract(&tmp.0).unwrap_or_else(|e| die(format!("cannot unpack {}: {}", fmu.display(), e)));
    tmp
}

#[derive(Debug, Clone)]
struct Var {
    vr: u32,
    kind: String, // Real, Integer, Enumeration, Boolean, String
    start: Option<String>,
}

struct ModelDescription {
    guid: String,
    model_identifier: String,
    vars: Vec<(String, Var)>,
}

/// The value of attribute `name` inside `tag` (simple string search; the XML is generated by
/// this repository's fmi2-export and uses double quotes throughout).
fn attr(tag: &str, name: &str) -> Option<String> {
    let key = format!(" {}=\"", name);
    let i = tag.find(&key)? + key.len();
    let j = tag[i..].find('"')? + i;
    Some(tag[i..j].to_string())
}

fn read_model_description(dir: &Path) -> ModelDescription {
    let path = dir.join("modelDescription.xml");
    let xml = std::fs::read_to_string(&path).unwrap_or_else(|e| die(format!("cannot read {}: {}", path.display(), e)));
    let root_tag = xml
        .find("<fmiModelDescription")
        .map(|i| &xml[i..i + xml[i..].find('>').unwrap_or(0)])
        .unwrap_or_else(|| die("modelDescription.xml has no <fmiModelDescription>"));
    let guid = attr(root_tag, "guid").unwrap_or_else(|| die("modelDescription.xml has no guid"));
    let cs = xml
        .find("<CoSimulation")
        .map(|i| &xml[i..i + xml[i..].find('>').unwrap_or(0)])
        .unwrap_or_else(|| die("the FMU does not support Co-Simulation (no <CoSimulation>)"));
    let model_identifier = attr(cs, "modelIdentifier").unwrap_or_else(|| die("<CoSimulation> has no modelIdentifier"));
    let mut vars = Vec::new();
    let mut rest = xml.as_str();
    while let Some(i) = rest.find("<ScalarVariable") {
        rest = &rest[i..];
        let end = rest.find("</ScalarVariable>").or_else(|| rest.find("/>")).unwrap_or(rest.len());
        let block = &rest[..end];
        let head_end = block.find('>').unwrap_or(block.len());
        let head = &block[..head_end];
        let (Some(name), Some(vr)) = (attr(head, "name"), attr(head, "valueReference")) else {
            die("a <ScalarVariable> without name or valueReference")
        };
        let vr = vr.parse::<u32>().unwrap_or_else(|_| die(format!("bad valueReference of {}", name)));
        // The type element follows the head: <Real .../>, <Enumeration .../>, ...
        let body = &block[head_end..];
        let kind = ["Real", "Integer", "Enumeration", "Boolean", "String"]
            .iter()
            .find(|k| body.contains(&format!("<{}", k)))
            .map(|k| k.to_string())
            .unwrap_or_default();
        let start = body.find(&format!("<{}", kind)).and_then(|i| {
            let t = &body[i..];
            attr(&t[..t.find('>').unwrap_or(t.len())], "start")
        });
        vars.push((name, Var { vr, kind, start }));
        rest = &rest[end..];
    }
    ModelDescription { guid, model_identifier, vars }
}

impl ModelDescription {
    fn var(&self, name: &str) -> &Var {
        self.vars.iter().find(|(n, _)| n == name).map(|(_, v)| v).unwrap_or_else(|| die(format!("the FMU has no variable {:?}", name)))
    }
    fn real_vr(&self, name: &str) -> u32 {
        let v = self.var(name);
        if v.kind != "Real" {
            die(format!("variable {} is {}, expected Real", name, v.kind));
        }
        v.vr
    }
    fn start_f64(&self, name: &str) -> f64 {
        self.var(name)
            .start
            .as_deref()
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| die(format!("variable {} has no numeric start value", name)))
    }
}

// ---------------------------------------------------------------------------------------------
// The loaded binary.

struct Api {
    instantiate: Instantiate,
    setup_experiment: SetupExperiment,
    enter_init: NoArg,
    exit_init: NoArg,
    terminate: NoArg,
    free_instance: FreeInstance,
    set_real: SetReal,
    get_real: GetReal,
    set_integer: SetInteger,
    do_step: DoStep,
    _lib: libloading::Library, // keeps the function pointers above valid
}

fn load(dir: &Path, md: &ModelDescription) -> Api {
    let so = dir.join("binaries/linux64").join(format!("{}.so", md.model_identifier));
    // SAFETY: loading the FMU runs its initialisers; that is what importing an FMU means.
    let lib = unsafe { libloading::Library::new(&so) }.unwrap_or_else(|e| die(format!("cannot load {}: {}", so.display(), e)));
    macro_rules! sym {
        ($name:literal, $ty:ty) => {
            // SAFETY: the signature is FMI 2.0's for this symbol (fmi2FunctionTypes.h).
            *unsafe { lib.get::<$ty>(concat!($name, "\0").as_bytes()) }
                .unwrap_or_else(|e| die(format!("{} lacks {}: {}", so.display(), $name, e)))
        };
    }
    Api {
        instantiate: sym!("fmi2Instantiate", Instantiate),
        setup_experiment: sym!("fmi2SetupExperiment", SetupExperiment),
        enter_init: sym!("fmi2EnterInitializationMode", NoArg),
        exit_init: sym!("fmi2ExitInitializationMode", NoArg),
        terminate: sym!("fmi2Terminate", NoArg),
        free_instance: sym!("fmi2FreeInstance", FreeInstance),
        set_real: sym!("fmi2SetReal", SetReal),
        get_real: sym!("fmi2GetReal", GetReal),
        set_integer: sym!("fmi2SetInteger", SetInteger),
        do_step: sym!("fmi2DoStep", DoStep),
        _lib: lib,
    }
}

fn check(status: Fmi2Status, what: &str) {
    if status > FMI2_WARNING {
        let s = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"].get(status as usize).copied().unwrap_or("?");
        die(format!("{} returned fmi2{}", what, s));
    }
}

// ---------------------------------------------------------------------------------------------
// The benchmark.

/// Generic muscle of the Millard 2013 benchmark.
const F0: f64 = 1.0;
const L0: f64 = 0.02;
const LTS: f64 = 0.20;
const TAU_C: f64 = 0.1; // vmax = 10 l0/s

fn alpha0() -> f64 {
    30f64.to_radians()
}

fn path(t: f64) -> (f64, f64) {
    let w = 2.0 * std::f64::consts::PI;
    (L0 * alpha0().cos() + LTS + 0.5 * L0 * (w * t).sin(), 0.5 * L0 * w * (w * t).cos())
}

/// Excitation whose steady-state activation is `a` (a = u / (beta + (1 - beta) u)).
fn steady_excitation(a: f64, beta: f64) -> f64 {
    if a < 1.0 {
        beta * a / (1.0 - (1.0 - beta) * a)
    } else {
        1.0
    }
}

struct Run {
    wall_s: f64,
    steps: usize,
    /// The slowest doStep [s] and the communication point it started at.
    max_step_s: f64,
    t_max_step: f64,
    trace: Vec<(f64, f64)>,
}

struct Vrs {
    u: u32,
    l_mt: u32,
    v_mt: u32,
    f_t: u32,
    f0: u32,
    l0: u32,
    alpha0: u32,
    l_ts: u32,
    tau_c: u32,
    a_start: u32,
    rtol: u32,
    contraction: u32,
}

#[allow(clippy::too_many_arguments)]
fn run_one(
    api: &Api,
    md: &ModelDescription,
    vrs: &Vrs,
    cb: &Fmi2CallbackFunctions,
    resources: &CStr,
    a: f64,
    contraction: &str,
    args: &Args,
) -> Run {
    let name = CString::new("bench").unwrap();
    let guid = CString::new(md.guid.as_str()).unwrap_or_else(|_| die("GUID contains NUL"));
    let logging = if args.verbose { FMI2_TRUE } else { FMI2_FALSE };
    // SAFETY: FMI calls with valid pointers; `cb` outlives the instance.
    unsafe {
        let c = (api.instantiate)(name.as_ptr(), FMI2_COSIMULATION, guid.as_ptr(), resources.as_ptr(), cb, FMI2_FALSE, logging);
        if c.is_null() {
            die("fmi2Instantiate returned NULL");
        }
        check((api.setup_experiment)(c, FMI2_FALSE, 0.0, 0.0, FMI2_TRUE, args.t_end), "fmi2SetupExperiment");
        let enum_value: c_int = match contraction {
            "massless" => 1,
            _ => 2,
        };
        check((api.set_integer)(c, &vrs.contraction, 1, &enum_value), "fmi2SetInteger(contraction)");
        let beta = md.start_f64("beta");
        let (l, v) = path(0.0);
        let mut params: Vec<(u32, f64)> = vec![
            (vrs.f0, F0),
            (vrs.l0, L0),
            (vrs.alpha0, alpha0()),
            (vrs.l_ts, LTS),
            (vrs.tau_c, TAU_C),
            (vrs.a_start, a),
            (vrs.u, steady_excitation(a, beta)),
            (vrs.l_mt, l),
            (vrs.v_mt, v),
        ];
        if let Some(r) = args.rtol {
            params.push((vrs.rtol, r));
        }
        let (pv, px): (Vec<u32>, Vec<f64>) = params.into_iter().unzip();
        check((api.set_real)(c, pv.as_ptr(), pv.len(), px.as_ptr()), "fmi2SetReal(parameters)");
        check((api.enter_init)(c), "fmi2EnterInitializationMode");
        check((api.exit_init)(c), "fmi2ExitInitializationMode");

        let n = (args.t_end / args.step).round() as usize;
        let mut trace = Vec::with_capacity(n + 1);
        let mut f = 0.0;
        check((api.get_real)(c, &vrs.f_t, 1, &mut f), "fmi2GetReal(F_t)");
        trace.push((0.0, f));
        let inputs = [vrs.l_mt, vrs.v_mt];
        let h = args.step;
        // ---- timed: the stepping loop only ----
        let (mut max_step_s, mut t_max_step) = (0.0, 0.0);
        let t0 = Instant::now();
        for i in 1..=n {
            let t = (i - 1) as f64 * h;
            // The per-step clock reads (~2 x 20 ns) are a fraction of a percent of a step.
            let s0 = Instant::now();
            let st = (api.do_step)(c, t, h, FMI2_TRUE);
            let ds = s0.elapsed().as_secs_f64();
            if ds > max_step_s {
                max_step_s = ds;
                t_max_step = t;
            }
            if st != FMI2_OK {
                check(st, &format!("fmi2DoStep at t = {}", t));
            }
            let t = i as f64 * h;
            let (l, v) = path(t);
            let x = [l, v];
            check((api.set_real)(c, inputs.as_ptr(), 2, x.as_ptr()), "fmi2SetReal(l_mt, v_mt)");
            check((api.get_real)(c, &vrs.f_t, 1, &mut f), "fmi2GetReal(F_t)");
            trace.push((t, f));
        }
        let wall_s = t0.elapsed().as_secs_f64();
        // ---- end of timed region ----
        check((api.terminate)(c), "fmi2Terminate");
        (api.free_instance)(c);
        Run { wall_s, steps: n, max_step_s, t_max_step, trace }
    }
}

/// `file://` URI of a directory (FMI 2.0 fmuResourceLocation), with the few characters that
/// must be escaped in a path escaped.
fn file_uri(p: &Path) -> String {
    let mut s = String::from("file://");
    for b in p.to_string_lossy().bytes() {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'/' | b'-' | b'_' | b'.' | b'~' => s.push(b as char),
            _ => {
                let _ = write!(s, "%{:02X}", b);
            }
        }
    }
    s
}

fn main() {
    let args = parse_args();
    VERBOSE.store(args.verbose as usize, Ordering::Relaxed);
    if !args.fmu.exists() {
        die(format!("{} does not exist (run `cargo xtask fmu` first)", args.fmu.display()));
    }
    let _tmp;
    let dir = if args.fmu.is_dir() {
        args.fmu.clone()
    } else {
        _tmp = unpack(&args.fmu);
        _tmp.0.clone()
    };
    let dir = dir.canonicalize().unwrap_or_else(|e| die(format!("{}: {}", dir.display(), e)));
    let md = read_model_description(&dir);
    let api = load(&dir, &md);
    let enum_vr = {
        let v = md.var("contraction");
        if v.kind != "Enumeration" && v.kind != "Integer" {
            die(format!("variable contraction is {}, expected Enumeration", v.kind));
        }
        v.vr
    };
    let vrs = Vrs {
        u: md.real_vr("u"),
        l_mt: md.real_vr("l_mt"),
        v_mt: md.real_vr("v_mt"),
        f_t: md.real_vr("F_t"),
        f0: md.real_vr("F0"),
        l0: md.real_vr("l0"),
        alpha0: md.real_vr("alpha0"),
        l_ts: md.real_vr("l_ts"),
        tau_c: md.real_vr("tau_c"),
        a_start: md.real_vr("a_start"),
        rtol: md.real_vr("rtol"),
        contraction: enum_vr,
    };
    let resources = CString::new(file_uri(&dir.join("resources"))).unwrap_or_else(|_| die("path contains NUL"));
    let cb = callbacks();
    if let Some(d) = &args.csv {
        std::fs::create_dir_all(d).unwrap_or_else(|e| die(format!("cannot create {}: {}", d.display(), e)));
    }
    let rtol = args.rtol.unwrap_or_else(|| md.start_f64("rtol"));
    for contraction in &args.contractions {
        for &a in &args.activations {
            let mut last = None;
            for rep in 0..args.repeats {
                let before = WARNINGS.load(Ordering::Relaxed);
                let run = run_one(&api, &md, &vrs, &cb, &resources, a, contraction, &args);
                let warnings = WARNINGS.load(Ordering::Relaxed) - before;
                let (f_min, f_max) = run.trace.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &(_, f)| (lo.min(f), hi.max(f)));
                println!(
                    "{{\"activation\": {}, \"contraction\": \"{}\", \"repeat\": {}, \"wall_s\": {:e}, \"steps\": {}, \
                     \"step\": {:e}, \"rtol\": {:e}, \"F_t_final\": {:e}, \"F_t_min\": {:e}, \"F_t_max\": {:e}, \"max_step_s\": {:e}, \"t_max_step\": {}, \"warnings\": {}}}",
                    a, contraction, rep, run.wall_s, run.steps, args.step, rtol,
                    run.trace.last().map(|p| p.1).unwrap_or(f64::NAN), f_min, f_max, run.max_step_s, run.t_max_step, warnings
                );
                last = Some(run);
            }
            if let (Some(d), Some(run)) = (&args.csv, last) {
                let p = d.join(format!("{}_a{:.2}.csv", contraction, a));
                let mut s = String::from("time,F_t\n");
                for (t, f) in &run.trace {
                    let _ = writeln!(s, "{:.6},{:.12e}", t, f);
                }
                std::fs::write(&p, s).unwrap_or_else(|e| die(format!("cannot write {}: {}", p.display(), e)));
            }
        }
    }
}
