//! In-process timing of a saccade of the horizontal eye plant: the rule's pulse-step for the
//! amplitude, then `OcularPlant::advance` at fixed communication steps from the primary
//! equilibrium, as the OcularPlant FMU's doStep does. A benchmark, not a test:
//!
//! ```text
//! cargo run --release -p biomech --example ocular_bench -- [options]
//!   --amplitude A   saccade amplitude [deg] (default 10)
//!   --t-end T       simulated time [s] (default 0.2)
//!   --step H        communication step [s] (default 1e-4)
//!   --repeats N     timed runs (default 7)
//!   --rtol R        the plant's integrator tolerance, rtol = atol = R (default: OcularParams' 1e-8); the
//!                   pulse-step is solved with the default plant either way, so only the stepping changes
//!   --method M      dopri5 | dop853 | radau5 (default: OcularParams', Dopri5)
//!   --csv FILE      θ [deg] at every communication point of the last run (columns time,theta)
//! ```
//!
//! Prints one JSON line: the wall time of each stepping run (the pulse-step solve is timed
//! separately, `rule_s`), their median, θ at the end and the ODE statistics of one run.
//! scripts/bench_ocular.py runs it beside FMPy and scipy.

use std::fmt::Write as _;
use std::time::Instant;

use biomech::ocular::{NeuralDrive, OcularParams, OcularPlant};
use biomech::ode::OdeMethod;

fn main() {
    let (mut amp, mut t_end, mut h, mut repeats) = (10.0_f64, 0.2_f64, 1e-4_f64, 7_usize);
    let (mut rtol, mut method, mut csv) = (None::<f64>, None::<OdeMethod>, None::<String>);
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        let v = it.next().unwrap_or_else(|| die(&format!("{k} needs a value")));
        let num = |v: &str| v.parse::<f64>().unwrap_or_else(|_| die(&format!("{k}: not a number: {v}")));
        match k.as_str() {
            "--amplitude" => amp = num(&v),
            "--t-end" => t_end = num(&v),
            "--step" => h = num(&v),
            "--repeats" => repeats = num(&v).max(1.0) as usize,
            "--rtol" => rtol = Some(num(&v)),
            "--method" => {
                method = Some(match v.as_str() {
                    "dopri5" => OdeMethod::Dopri5,
                    "dop853" => OdeMethod::Dop853,
                    "radau5" => OdeMethod::Radau5,
                    o => die(&format!("--method: dopri5, dop853 or radau5, got {o}")),
                })
            }
            "--csv" => csv = Some(v),
            o => die(&format!("unknown option {o}")),
        }
    }
    let plant = OcularPlant::new(OcularParams::default()).unwrap_or_else(|e| die(&e.to_string()));
    let t0 = Instant::now();
    let pulse = plant.pulse_step_for(amp).unwrap_or_else(|e| die(&e.to_string()));
    let rule_s = t0.elapsed().as_secs_f64();
    let x0 = plant.equilibrium(pulse.initial).unwrap_or_else(|e| die(&e.to_string()));
    // The stepping plant: the same parameters but for the integrator options.
    let mut params = OcularParams::default();
    if let Some(r) = rtol {
        params.ode.rtol = r;
        params.ode.atol = r;
    }
    if let Some(m) = method {
        params.ode.method = m;
    }
    let plant = OcularPlant::new(params).unwrap_or_else(|e| die(&e.to_string()));
    let n = (t_end / h).round() as usize;
    let mut times = Vec::with_capacity(repeats);
    let mut theta_end = f64::NAN;
    let mut trace = vec![0.0; n + 1];
    let (mut acc, mut rej, mut fev) = (0usize, 0usize, 0usize);
    for r in 0..repeats {
        let mut s = x0;
        trace[0] = s.theta();
        let mut sink = 0.0; // read the output every step, as a master does
        let start = Instant::now();
        for i in 0..n {
            let st = plant.advance(&mut s, i as f64 * h, h, NeuralDrive::PulseStep(&pulse)).unwrap_or_else(|e| die(&e.to_string()));
            sink += s.theta();
            trace[i + 1] = s.theta();
            if r == 0 {
                acc += st.accepted;
                rej += st.rejected;
                fev += st.f_evals;
            }
        }
        times.push(start.elapsed().as_secs_f64());
        std::hint::black_box(sink);
        theta_end = s.theta();
    }
    if let Some(path) = &csv {
        let mut out = String::from("time,theta\n");
        for (i, th) in trace.iter().enumerate() {
            let _ = writeln!(out, "{:e},{th:.17e}", i as f64 * h);
        }
        std::fs::write(path, out).unwrap_or_else(|e| die(&format!("cannot write {path}: {e}")));
    }
    let mut sorted = times.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2];
    let list: Vec<String> = times.iter().map(|t| format!("{t:.6e}")).collect();
    println!(
        "{{\"amplitude\": {amp}, \"t_end\": {t_end}, \"step\": {h}, \"pulse_width\": {}, \"rule_s\": {rule_s:.6e}, \
         \"runs_s\": [{}], \"median_s\": {median:.6e}, \"theta_end\": {theta_end}, \"accepted\": {acc}, \
         \"rejected\": {rej}, \"f_evals\": {fev}}}",
        pulse.width,
        list.join(", ")
    );
}

fn die(msg: &str) -> ! {
    eprintln!("ocular_bench: error: {msg}");
    std::process::exit(1)
}
