//! `fmu-steps`: the "in-process" runner of the work-precision benchmarks of OcularPlant and TibiaStress
//! (scripts/wp_ocular.py, scripts/wp_tibia.py); `fmu-bench` (src/main.rs) is the Musculotendon's.
//!
//! Loads a packaged FMI 2.0 Co-Simulation FMU (the `.fmu` zip or an unpacked directory) with the fmi crate through
//! ssp-master's library, as `fmu-bench` does (no FMU code linked), and per repeat: fmi2Instantiate,
//! fmi2SetupExperiment, the `--set` variables, fmi2Enter/ExitInitializationMode, then n = round(t_end / step) communication
//! steps, each: the next row of `--inputs` (if given) set at t_i, fmi2DoStep(t_i, step), fmi2GetReal of the
//! `--record` variables. Three clocks (std::time::Instant): instantiation, initialisation (setup, the sets, enter
//! and exit), and the stepping loop (sets, doStep, getReal: what any master does per step).
//!
//! Output: one JSON line per repeat on stdout; with `--csv FILE` the recorded values of the last repeat
//! (columns time and the `--record` names, the start values at t = 0 first). Errors: one line on stderr, exit 1
//! (2 for usage).

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use fmu_bench::{name_number, positive, usage, whole, Usage};
use std::time::Instant;

use ssp_master::fmu::{Fmu, Slave, RUN_FUNCTIONS};
use ssp_master::logger::{self, Echo};
use ssp_master::ssd::ValueType;

const HELP: &str = "\
usage: fmu-steps FMU_OR_DIR [options]

  --set NAME=VALUE   a Real, Integer or Enumeration (its integer) variable set before initialization (repeatable)
  --step H           communication step [s] (default 1e-4)
  --t-end T          end time [s] (default 0.2; with --inputs: the number of rows times H at most)
  --inputs FILE      CSV, header = input names, row i set at t_i = i H before doStep i
  --record LIST      comma-separated Real variables read after every doStep (default none)
  --repeats N        runs, one JSON line each (default 1)
  --csv FILE         the recorded values of the last run
";

struct Args {
    fmu: PathBuf,
    sets: Vec<(String, f64)>,
    step: f64,
    t_end: f64,
    inputs: Option<PathBuf>,
    record: Vec<String>,
    repeats: usize,
    csv: Option<PathBuf>,
}

fn parse_args() -> Result<Args, Usage> {
    use lexopt::prelude::*;
    let mut a = Args { fmu: PathBuf::new(), sets: vec![], step: 1e-4, t_end: 0.2, inputs: None, record: vec![], repeats: 1, csv: None };
    let mut positional = false;
    let mut p = lexopt::Parser::from_env();
    while let Some(arg) = p.next().map_err(usage)? {
        match arg {
            Short('h') | Long("help") => return Err(Usage::Help),
            Long("step") => a.step = positive("--step", p.value().map_err(usage)?)?,
            Long("t-end") => a.t_end = positive("--t-end", p.value().map_err(usage)?)?,
            Long("inputs") => a.inputs = Some(PathBuf::from(p.value().map_err(usage)?)),
            Long("csv") => a.csv = Some(PathBuf::from(p.value().map_err(usage)?)),
            Long("record") => {
                let v = p.value().map_err(usage)?.to_string_lossy().into_owned();
                a.record = v.split(',').map(|s| s.trim().to_string()).filter(|s| !s.is_empty()).collect();
            }
            Long("repeats") => a.repeats = whole("--repeats", p.value().map_err(usage)?)?,
            Long("set") => a.sets.push(name_number(p.value().map_err(usage)?)?),
            Value(v) if !positional => {
                positional = true;
                a.fmu = PathBuf::from(v);
            }
            Value(v) => return Err(usage(format!("unexpected argument {}", v.to_string_lossy()))),
            other => return Err(usage(other.unexpected())),
        }
    }
    if !positional {
        return Err(usage("no FMU given"));
    }
    Ok(a)
}

/// The inputs file: (names, rows).
fn read_inputs(path: &PathBuf) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let names: Vec<String> = lines.next().ok_or("the inputs file is empty")?.split(',').map(|s| s.trim().to_string()).collect();
    let mut rows = Vec::new();
    for (i, l) in lines.enumerate() {
        let row: Result<Vec<f64>, _> = l.split(',').map(|s| s.trim().parse::<f64>()).collect();
        match row {
            Ok(r) if r.len() == names.len() && r.iter().all(|x| x.is_finite()) => rows.push(r),
            _ => return Err(format!("{}: row {} is not {} finite numbers", path.display(), i + 1, names.len())),
        }
    }
    Ok((names, rows))
}

fn main() -> ExitCode {
    fmu_bench::main("fmu-steps", HELP, parse_args, run)
}

fn run(args: &Args) -> Result<(), String> {
    logger::install(Echo::AtLeastWarning);
    let fmu = Fmu::from_path(&args.fmu)?;
    let var = |name: &str| fmu.info.variables.get(name).ok_or_else(|| format!("the FMU has no variable {name:?}"));
    let real_vr = |name: &str| {
        let v = var(name)?;
        match v.value_type {
            ValueType::Real => Ok(v.value_reference),
            t => Err(format!("{name} is {t}, not Real")),
        }
    };
    let (mut set_r, mut set_i) = (Vec::new(), Vec::new());
    for (name, x) in &args.sets {
        let v = var(name)?;
        match v.value_type {
            ValueType::Real => set_r.push((v.value_reference, *x)),
            ValueType::Integer | ValueType::Enumeration if x.fract() == 0.0 && x.abs() < 2e9 => set_i.push((v.value_reference, *x as i32)),
            t => return Err(format!("--set {name}={x}: {name} is {t}, the value does not fit")),
        }
    }
    let (in_names, rows) = match &args.inputs {
        Some(p) => read_inputs(p)?,
        None => (vec![], vec![]),
    };
    let in_vrs: Vec<u32> = in_names.iter().map(|n| real_vr(n)).collect::<Result<_, _>>()?;
    let rec_vrs: Vec<u32> = args.record.iter().map(|n| real_vr(n)).collect::<Result<_, _>>()?;
    let mut n = (args.t_end / args.step).round() as usize;
    if args.inputs.is_some() {
        n = n.min(rows.len());
    }
    let lib = fmu.load(RUN_FUNCTIONS)?;
    let e = |e: ssp_master::error::CallError| e.to_string();
    let (iv, ix): (Vec<u32>, Vec<i32>) = set_i.iter().copied().unzip();
    let (rv, rx): (Vec<u32>, Vec<f64>) = set_r.iter().copied().unzip();
    let mut trace: Vec<f64> = Vec::new();
    for rep in 0..args.repeats {
        let before = logger::warning_count();
        let t0 = Instant::now();
        let mut s = Slave::instantiate(&lib, "steps", false).map_err(|e| e.to_string())?;
        let instantiate_s = t0.elapsed().as_secs_f64();
        let t0 = Instant::now();
        s.setup_experiment(0.0, Some(n as f64 * args.step)).map_err(e)?;
        s.set_integer(&iv, &ix, 0.0).map_err(e)?;
        s.set_real(&rv, &rx, 0.0).map_err(e)?;
        s.enter_initialization_mode(0.0).map_err(e)?;
        s.exit_initialization_mode(0.0).map_err(e)?;
        let init_s = t0.elapsed().as_secs_f64();
        let m = rec_vrs.len();
        trace.clear();
        trace.resize((n + 1) * m, 0.0);
        s.get_real(&rec_vrs, &mut trace[..m], 0.0).map_err(e)?;
        let h = args.step;
        // ---- timed: the stepping loop ----
        let t0 = Instant::now();
        for i in 0..n {
            let t = i as f64 * h;
            if !in_vrs.is_empty() {
                s.set_real(&in_vrs, &rows[i], t).map_err(e)?;
            }
            s.do_step(t, h).map_err(e)?;
            s.get_real(&rec_vrs, &mut trace[(i + 1) * m..(i + 2) * m], t + h).map_err(e)?;
        }
        let wall_s = t0.elapsed().as_secs_f64();
        // ---- end of timed region ----
        s.terminate(n as f64 * h).map_err(e)?;
        println!(
            "{{\"repeat\": {rep}, \"instantiate_s\": {instantiate_s:e}, \"init_s\": {init_s:e}, \"wall_s\": {wall_s:e}, \
             \"steps\": {n}, \"step\": {h:e}, \"warnings\": {}}}",
            logger::warning_count() - before
        );
    }
    if let Some(p) = &args.csv {
        let m = rec_vrs.len();
        let mut out = String::from("time");
        for r in &args.record {
            let _ = write!(out, ",{r}");
        }
        out.push('\n');
        for i in 0..=n {
            let _ = write!(out, "{:e}", i as f64 * args.step);
            for x in &trace[i * m..(i + 1) * m] {
                let _ = write!(out, ",{x:.17e}");
            }
            out.push('\n');
        }
        std::fs::write(p, out).map_err(|e| format!("cannot write {}: {e}", p.display()))?;
    }
    Ok(())
}
