//! Timing of the Millard et al. (2013) benchmark (1 s, sinusoidal path, constant activation
//! 0, 0.1, ..., 1) for both contraction models, in-process. A benchmark, not a test:
//! `cargo run --release -p biomech --example muscle_bench [h]` (h: communication step, s).
//! Compare with `scripts/opensim_millard.py` (OpenSim 4.6 Thelen2003Muscle, same case).

use std::time::Instant;

use biomech::muscle::{excitation_for_activation, Contraction, Muscle, MuscleInputs, MuscleParams};
use biomech::ode::OdeMethod;

fn main() {
    let h: f64 = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(0.001);
    println!("communication step h = {h} s; 1 s of the benchmark per run");
    let runs = [
        (Contraction::Massless, None),
        (Contraction::Massless, Some(OdeMethod::Radau5)),
        (Contraction::Massless, Some(OdeMethod::Dopri5)),
        (Contraction::WithMass, None),
    ];
    for (contraction, method) in runs {
        let m = Muscle::new(MuscleParams { contraction, method, ..MuscleParams::default() })
            .expect("default muscle");
        let p = m.params().clone();
        let w = 2.0 * std::f64::consts::PI;
        let path = |t: f64| {
            (p.l0 * p.alpha0.cos() + p.l_ts + 0.5 * p.l0 * (w * t).sin(), 0.5 * p.l0 * w * (w * t).cos())
        };
        let n = (1.0 / h).round() as usize;
        let reps = 5;
        for k in [0, 5, 10] {
            let a = (k as f64 / 10.0).max(p.a_min);
            let u = excitation_for_activation(a, p.beta);
            let mut evals = 0;
            let mut radau = 0;
            let start = Instant::now();
            let mut f_end = 0.0;
            for _ in 0..reps {
                let (l, v) = path(0.0);
                let mut s = m.equilibrium(a, &MuscleInputs { u, l_mt: l, v_mt: v }).expect("equilibrium");
                for i in 0..n {
                    let t = i as f64 * h;
                    let (l, v) = path(t);
                    let (used, st) =
                        m.advance_with_stats(&mut s, t, h, &MuscleInputs { u, l_mt: l, v_mt: v }).expect("advance");
                    evals += st.f_evals;
                    radau += (used == OdeMethod::Radau5) as usize;
                }
                f_end = s.f_t;
            }
            let per_run = start.elapsed().as_secs_f64() / reps as f64;
            println!(
                "{contraction:?} {:>8}: a = {a:.2}: {:7.3} ms per simulated second, {:6.1} RHS evals per step, Radau5 on {:5.1}% of steps, F_t(1 s) = {f_end:.5} N",
                method.map(|m| format!("{m:?}")).unwrap_or("auto".into()),
                per_run * 1e3,
                evals as f64 / (reps * n) as f64,
                100.0 * radau as f64 / (reps * n) as f64,
            );
        }
    }
}
