//! The Millard et al. (2013) benchmark on the FMU's OpenSim curve sets (`biomech::muscle::opensim`),
//! in-process, as scripts/wp_muscle.py drives the FMU (u = a, the path's acceleration given as an input
//! rate). A benchmark, not a test; for instruction counts run it under callgrind with
//! `--toggle-collect='*simulate*'` and `--repeats 1` (one simulated second).
//!
//! ```text
//! cargo run --release -p biomech --example opensim_bench -- [--set thelen2003|millard2012|degroote2016]
//!     [--step H] [--rtol R] [--atol A] [--activations 0,0.5,1] [--repeats N] [--values-only | --jerk] [--hint] [--error]
//! ```
//!
//! `--jerk`: the path's jerk too (`OpenSimMuscle::advance` with second rates, a cubic path over each step). `--hint`: the step-size hint
//! carried from one communication step to the next (`advance`'s `h_hint`). `--error`: also the max |F_t error| over the communication points (and where it is) against a reference of
//! the same model at rtol = atol = 1e-12 and 0.05 ms steps (the integrator's error and the path extrapolation's
//! together: wp_muscle's split).
//!
//! ```text
//! ```

use std::time::Instant;

use biomech::muscle::opensim::{CurveSet, OpenSimMuscle, OpenSimParams};
use biomech::muscle::{InputRates, MuscleInputs, SecondRates, StepInputs};

/// Millard 2013 path ([`biomech::muscle::millard2013::path`]), its speed and acceleration.
fn path(m: &OpenSimMuscle, t: f64) -> (f64, f64, f64) {
    let p = m.params();
    biomech::muscle::millard2013::path(p.l0, p.alpha0, p.l_ts, t)
}

/// One simulated second; returns F_t at the communication points.
#[inline(never)]
fn simulate(m: &OpenSimMuscle, a: f64, h: f64, accel: bool, jerk: bool, hinted: bool) -> Vec<f64> {
    let (l, v, _) = path(m, 0.0);
    let mut s = m.equilibrium(a, &MuscleInputs { u: a, l_mt: l, v_mt: v }).expect("equilibrium");
    let n = (1.0 / h).round() as usize;
    let mut f = Vec::with_capacity(n);
    let mut h_hint = 0.0;
    for i in 0..n {
        let t = i as f64 * h;
        let (l, v, acc) = path(m, t);
        let rates = InputRates { du: 0.0, a_mt: if accel { acc } else { 0.0 } };
        // the sinusoid's jerk: -(2 pi)^2 v_mt
        let second = SecondRates { d2u: 0.0, j_mt: if jerk { -(2.0 * std::f64::consts::PI).powi(2) * v } else { 0.0 } };
        let i = MuscleInputs { u: a, l_mt: l, v_mt: v };
        m.advance(&mut s, hinted.then_some(&mut h_hint), t, h, &StepInputs { start: i, rates, second }).expect("advance");
        let (l1, v1, _) = path(m, t + h);
        f.push(m.outputs(&s, &MuscleInputs { u: a, l_mt: l1, v_mt: v1 }).expect("outputs").f_t);
    }
    f
}

fn main() {
    let (mut set, mut h, mut rtol, mut acts, mut repeats, mut accel) = (CurveSet::Thelen2003, 1e-3, None, vec![0.0, 0.5, 1.0], 5, true);
    let (mut atol, mut error, mut jerk, mut hinted) = (None, false, false, false);
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        let mut val = || it.next().unwrap_or_else(|| panic!("{k} needs a value"));
        match k.as_str() {
            "--set" => {
                set = match val().as_str() {
                    "thelen2003" => CurveSet::Thelen2003,
                    "millard2012" => CurveSet::Millard2012,
                    "degroote2016" => CurveSet::DeGroote2016,
                    o => panic!("unknown set {o}"),
                }
            }
            "--step" => h = val().parse().expect("--step"),
            "--rtol" => rtol = Some(val().parse().expect("--rtol")),
            "--activations" => acts = val().split(',').map(|s| s.trim().parse().expect("--activations")).collect(),
            "--repeats" => repeats = val().parse().expect("--repeats"),
            "--values-only" => accel = false,
            "--atol" => atol = Some(val().parse().expect("--atol")),
            "--error" => error = true,
            "--jerk" => jerk = true,
            "--hint" => hinted = true,
            o => panic!("unknown option {o}"),
        }
    }
    let mut params = OpenSimParams::new(set);
    if let Some(r) = rtol {
        params.rtol = r;
    }
    if let Some(a) = atol {
        params.atol = a;
    }
    let m = OpenSimMuscle::new(params).expect("muscle");
    for a in acts {
        let mut times = Vec::new();
        let mut f = Vec::new();
        for _ in 0..repeats.max(1) {
            let start = Instant::now();
            f = simulate(&m, a, h, accel, jerk, hinted);
            times.push(start.elapsed().as_secs_f64());
        }
        times.sort_by(f64::total_cmp);
        let err = if error {
            let reference = OpenSimMuscle::new(OpenSimParams { rtol: 1e-12, atol: 1e-12, ..m.params().clone() }).expect("reference");
            let (h_ref, k) = (5e-5, (h / 5e-5).round() as usize);
            let fr = simulate(&reference, a, h_ref, true, true, false);
            let (e, i) =
                f.iter()
                    .enumerate()
                    .map(|(i, x)| ((x - fr[(i + 1) * k - 1]).abs(), i))
                    .fold((0.0, 0), |m, x| if x.0 > m.0 { x } else { m });
            format!(", max |F_t error| {e:.2e} N at t = {} s", (i + 1) as f64 * h)
        } else {
            String::new()
        };
        println!(
            "{set:?} a = {a}: {:.3} ms per simulated second, F_t(1 s) = {:.9} N{err}",
            times[times.len() / 2] * 1e3,
            f.last().unwrap()
        );
    }
}
