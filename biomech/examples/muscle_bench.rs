//! Timing of the Millard et al. (2013) benchmark (1 s, sinusoidal path, constant activation)
//! for both contraction models, in-process. A benchmark, not a test:
//!
//! ```text
//! cargo run --release -p biomech --example muscle_bench -- [options]
//!   --step H          communication step [s] (default 0.001)
//!   --contraction C   massless | with_mass | both (default both)
//!   --method M        auto | radau5 | ros3 | rodas3 | dopri5 | dop853 (default auto)
//!   --activations L   comma-separated activations (default 0,0.5,1)
//!   --repeats N       timed runs per case, median reported (default 5)
//!   --rtol R          integrator relative tolerance (default: the model's default)
//!   --derivatives D   the path's derivatives each step: 0 values only (default), 1 its acceleration, 2 its jerk
//!                     too (`Muscle::advance` with second rates, as the FMU with fmi2SetRealInputDerivatives)
//!   --accuracy        also report max |F_t error| against a reference at a tenth of the step: rtol 1e-10 with
//!                     the same derivatives; with --derivatives 2 Dop853 at rtol 1e-11 (the path then exact to
//!                     ~1e-10 N per step, and no Radau5, whose error floor with a time-varying path is ~1e-7 N)
//!   --no-hint         the stiff steps try their whole interval first (`Muscle::advance` with `h_stiff = None`: no
//!                     step-size hint carried over); ignored with --derivatives 1 or 2, which always carry it
//! ```
//!
//! For instruction counts, run one repeat under callgrind and collect only `simulate`:
//! `valgrind --tool=callgrind --toggle-collect='*simulate*' target/release/examples/muscle_bench
//! --repeats 1 --contraction massless --activations 1` (the total "Collected" is then the
//! instructions of one simulated second). Compare with `scripts/opensim_millard.py` (OpenSim
//! 4.6 Thelen2003Muscle, same case).

use std::time::Instant;

use biomech::muscle::{excitation_for_activation, Contraction, InputRates, Muscle, MuscleInputs, MuscleParams, SecondRates, StepInputs};
use biomech::ode::OdeMethod;

struct Args {
    h: f64,
    contractions: Vec<Contraction>,
    method: Option<OdeMethod>,
    activations: Vec<f64>,
    repeats: usize,
    rtol: Option<f64>,
    accuracy: bool,
    hint: bool,
    derivatives: u32,
}

fn parse_args() -> Args {
    let mut a = Args {
        h: 0.001,
        contractions: vec![Contraction::Massless, Contraction::WithMass],
        method: None,
        activations: vec![0.0, 0.5, 1.0],
        repeats: 5,
        rtol: None,
        accuracy: false,
        hint: true,
        derivatives: 0,
    };
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        let mut val = || it.next().unwrap_or_else(|| panic!("{k} needs a value"));
        match k.as_str() {
            "--step" => a.h = val().parse().expect("--step"),
            "--contraction" => {
                a.contractions = match val().as_str() {
                    "massless" => vec![Contraction::Massless],
                    "with_mass" => vec![Contraction::WithMass],
                    "both" => vec![Contraction::Massless, Contraction::WithMass],
                    o => panic!("unknown contraction {o}"),
                }
            }
            "--method" => {
                a.method = match val().as_str() {
                    "auto" => None,
                    "radau5" => Some(OdeMethod::Radau5),
                    "ros3" => Some(OdeMethod::Ros3),
                    "rodas3" => Some(OdeMethod::Rodas3),
                    "dopri5" => Some(OdeMethod::Dopri5),
                    "dop853" => Some(OdeMethod::Dop853),
                    o => panic!("unknown method {o}"),
                }
            }
            "--activations" => a.activations = val().split(',').map(|s| s.trim().parse().expect("--activations")).collect(),
            "--repeats" => a.repeats = val().parse().expect("--repeats"),
            "--rtol" => a.rtol = Some(val().parse().expect("--rtol")),
            "--accuracy" => a.accuracy = true,
            "--no-hint" => a.hint = false,
            "--derivatives" => {
                a.derivatives = val().parse().expect("--derivatives");
                assert!(a.derivatives <= 2, "--derivatives must be 0, 1 or 2");
            }
            o => panic!("unknown option {o}"),
        }
    }
    a
}

/// Millard 2013 path ([`biomech::muscle::millard2013::path`]) and its speed.
fn path(p: &MuscleParams, t: f64) -> (f64, f64) {
    let (l, v, _) = biomech::muscle::millard2013::path(p.l0, p.alpha0, p.l_ts, t);
    (l, v)
}

struct Run {
    /// RHS evaluations, accepted + rejected integrator steps, steps on Radau5.
    evals: usize,
    jacobians: usize,
    steps: usize,
    radau: usize,
    /// F_t at the end of each communication step, with the master's new path length (as a
    /// master reads it after setting l_mt).
    forces: Vec<f64>,
}

/// One simulated second (1/h communication steps), as a master drives the model: advance,
/// then outputs at the true path of the step's end. Not inlined, so callgrind can collect it
/// alone (`--toggle-collect='*simulate*'`).
#[inline(never)]
fn simulate(m: &Muscle, a: f64, h: f64, hint: bool, derivatives: u32) -> Run {
    let p = m.params();
    let u = excitation_for_activation(a, p.beta);
    let (l, v) = path(p, 0.0);
    let mut s = m.equilibrium(a, &MuscleInputs { u, l_mt: l, v_mt: v }).expect("equilibrium");
    let n = (1.0 / h).round() as usize;
    let mut h_stiff = 0.0;
    let mut run = Run { evals: 0, jacobians: 0, steps: 0, radau: 0, forces: Vec::with_capacity(n) };
    for i in 0..n {
        let t = i as f64 * h;
        let (l, v) = path(p, t);
        let inputs = MuscleInputs { u, l_mt: l, v_mt: v };
        let step = if derivatives > 0 {
            // the path's acceleration and its jerk (the sinusoid's: -(2 pi)^2 v)
            let acc = biomech::muscle::millard2013::path(p.l0, p.alpha0, p.l_ts, t).2;
            let jerk = if derivatives == 2 { -(2.0 * std::f64::consts::PI).powi(2) * v } else { 0.0 };
            StepInputs { start: inputs, rates: InputRates { du: 0.0, a_mt: acc }, second: SecondRates { d2u: 0.0, j_mt: jerk } }
        } else {
            StepInputs::held(inputs)
        };
        // (with input derivatives the hint is always carried, as the FMU does)
        let (used, st) = m.advance(&mut s, (hint || derivatives > 0).then_some(&mut h_stiff), t, h, &step).expect("advance");
        run.evals += st.f_evals;
        run.jacobians += st.jacobians;
        run.steps += st.accepted + st.rejected;
        run.radau += (used == OdeMethod::Radau5) as usize;
        let (l1, v1) = path(p, t + h);
        run.forces.push(m.outputs(&s, &MuscleInputs { u, l_mt: l1, v_mt: v1 }).expect("outputs").f_t);
    }
    run
}

fn main() {
    let args = parse_args();
    println!("communication step h = {} s; 1 s of the benchmark per run; median of {} runs", args.h, args.repeats);
    for &contraction in &args.contractions {
        let mut params = MuscleParams { contraction, method: args.method, ..MuscleParams::default() };
        if let Some(r) = args.rtol {
            params.rtol = r;
        }
        let m = Muscle::new(params.clone()).expect("default muscle");
        let n = (1.0 / args.h).round() as usize;
        for &a_req in &args.activations {
            let a = a_req.max(params.a_min);
            let mut times = Vec::with_capacity(args.repeats);
            let mut run = None;
            for _ in 0..args.repeats.max(1) {
                let start = Instant::now();
                let r = simulate(&m, a, args.h, args.hint, args.derivatives);
                times.push(start.elapsed().as_secs_f64());
                run = Some(r);
            }
            times.sort_by(f64::total_cmp);
            let run = run.unwrap();
            let median = times[times.len() / 2];
            let mut line = format!(
                "{contraction:?} {:>6}: a = {a:.2}: {:7.3} ms per simulated second, {:5.2} RHS evals, {:4.2} Jacobians and {:4.2} integrator steps per communication step, Radau5 on {:5.1}% of steps, F_t(1 s) = {:.6} N",
                args.method.map(|m| format!("{m:?}")).unwrap_or("auto".into()),
                median * 1e3,
                run.evals as f64 / n as f64,
                run.jacobians as f64 / n as f64,
                run.steps as f64 / n as f64,
                100.0 * run.radau as f64 / n as f64,
                run.forces.last().unwrap(),
            );
            if args.accuracy {
                // The same model at a tenth of the step, read at the coarse run's communication points: rtol 1e-10
                // (as scripts/bench_muscle.py's reference); with the jerk Dop853 at rtol 1e-11.
                let reference = if args.derivatives == 2 {
                    Muscle::new(MuscleParams { rtol: 1e-11, atol: 1e-13, method: Some(OdeMethod::Dop853), ..params.clone() }).unwrap()
                } else {
                    Muscle::new(MuscleParams { rtol: 1e-10, ..params.clone() }).unwrap()
                };
                let k = 10;
                let fine = simulate(&reference, a, args.h / k as f64, false, args.derivatives);
                let err = run.forces.iter().enumerate().map(|(i, f)| (f - fine.forces[(i + 1) * k - 1]).abs()).fold(0.0, f64::max);
                line += &format!(", max |F_t error| = {err:.2e} N");
            }
            println!("{line}");
        }
    }
}
