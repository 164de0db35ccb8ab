//! What the two runners of this crate (`fmu-bench`, src/main.rs, and `fmu-steps`, src/bin/fmu-steps.rs) share: their
//! usage errors and exit codes (0 --help, 1 a failed run, 2 a usage error), each error one line on stderr.

use std::process::ExitCode;

/// A usage error (exit code 2) or --help (exit code 0, the text).
pub enum Usage {
    Help,
    Error(String),
}

pub fn usage(msg: impl std::fmt::Display) -> Usage {
    Usage::Error(msg.to_string())
}

/// A flag's value that must be a positive finite number.
pub fn positive(flag: &str, v: std::ffi::OsString) -> Result<f64, Usage> {
    let s = v.to_string_lossy();
    match s.parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
        _ => Err(usage(format!("{flag} must be a positive number, got {s:?}"))),
    }
}

/// A flag's value that must be a positive whole number (--repeats).
pub fn whole(flag: &str, v: std::ffi::OsString) -> Result<usize, Usage> {
    let x = positive(flag, v)?;
    if x.fract() != 0.0 {
        return Err(usage(format!("{flag} must be a whole number")));
    }
    Ok(x as usize)
}

/// A `--set NAME=NUMBER` value: a variable name and a finite number.
pub fn name_number(v: std::ffi::OsString) -> Result<(String, f64), Usage> {
    let v = v.to_string_lossy().into_owned();
    match v.split_once('=').map(|(k, x)| (k.trim(), x.trim().parse::<f64>())) {
        Some((k, Ok(x))) if !k.is_empty() && x.is_finite() => Ok((k.to_string(), x)),
        _ => Err(usage(format!("--set wants NAME=NUMBER, got {v:?}"))),
    }
}

/// Parses the arguments and runs: --help prints `help`; a usage error or a failed run is one line on stderr,
/// `prog: error: ...`, with exit code 2 or 1.
pub fn main<A>(prog: &str, help: &str, parse: impl FnOnce() -> Result<A, Usage>, run: impl FnOnce(&A) -> Result<(), String>) -> ExitCode {
    let args = match parse() {
        Ok(a) => a,
        Err(Usage::Help) => {
            print!("{help}");
            return ExitCode::SUCCESS;
        }
        Err(Usage::Error(m)) => {
            eprintln!("{prog}: error: {m} (see --help)");
            return ExitCode::from(2);
        }
    };
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(m) => {
            eprintln!("{prog}: error: {}", ssp_master::error::one_line(&m));
            ExitCode::from(1)
        }
    }
}
