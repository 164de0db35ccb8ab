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
//! ```
//!
//! Prints one JSON line: the wall time of each stepping run (the pulse-step solve is timed
//! separately, `rule_s`), their median, θ at the end and the ODE statistics of one run.
//! scripts/bench_ocular.py runs it beside FMPy and scipy.

use std::time::Instant;

use biomech::ocular::{NeuralDrive, OcularParams, OcularPlant};

fn main() {
    let (mut amp, mut t_end, mut h, mut repeats) = (10.0_f64, 0.2_f64, 1e-4_f64, 7_usize);
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        let v = it.next().unwrap_or_else(|| die(&format!("{k} needs a value")));
        let num = |v: &str| v.parse::<f64>().unwrap_or_else(|_| die(&format!("{k}: not a number: {v}")));
        match k.as_str() {
            "--amplitude" => amp = num(&v),
            "--t-end" => t_end = num(&v),
            "--step" => h = num(&v),
            "--repeats" => repeats = num(&v).max(1.0) as usize,
            o => die(&format!("unknown option {o}")),
        }
    }
    let plant = OcularPlant::new(OcularParams::default()).unwrap_or_else(|e| die(&e.to_string()));
    let t0 = Instant::now();
    let pulse = plant.pulse_step_for(amp).unwrap_or_else(|e| die(&e.to_string()));
    let rule_s = t0.elapsed().as_secs_f64();
    let x0 = plant.equilibrium(pulse.initial).unwrap_or_else(|e| die(&e.to_string()));
    let n = (t_end / h).round() as usize;
    let mut times = Vec::with_capacity(repeats);
    let mut theta_end = f64::NAN;
    let (mut acc, mut rej, mut fev) = (0usize, 0usize, 0usize);
    for r in 0..repeats {
        let mut s = x0;
        let mut sink = 0.0; // read the output every step, as a master does
        let start = Instant::now();
        for i in 0..n {
            let st = plant.advance(&mut s, i as f64 * h, h, NeuralDrive::PulseStep(&pulse)).unwrap_or_else(|e| die(&e.to_string()));
            sink += s.theta();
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
