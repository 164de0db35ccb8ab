//! In-process timing of the gait model, the code behind the GaitSkeleton FMU's doStep. A
//! benchmark, not a test (no assertions on times):
//!
//! ```text
//! cargo run --release -p biomech --example gait_bench -- [options]
//!   --t-end T        simulated time [s] (default 0.55)
//!   --step H         communication step [s] (default 1e-3)
//!   --excitation U   constant excitation of all ten muscles, monolithic run (default 0.1)
//!   --repeats N      timed runs of each simulation (default 7)
//!   --rhs-iters K    right-hand-side evaluations per timed batch (default 20000)
//!   --only CASE      run just this case (e.g. for callgrind)
//!   --rtol R         the integrator's relative tolerance, atol = 0.01 R as the FMU's `rtol` sets
//!                    them (default: the model's, 1e-6)
//!   --method M       dopri5 | dop853 | radau5 (default: the model's, dopri5)
//!   --solver S       with --controls, the monolithic integrator: dopri5 (default, the model's `ode.method`) |
//!                    rkc (the stabilised explicit RKC, `GaitModel::solver`; its memory carried as the FMU's
//!                    `solver = rkc` does); controls_sim then also counts right-hand sides, steps and the
//!                    spectral-radius estimates (one counted run before the timed ones)
//!   --dump PREFIX    write each simulation's q after every communication step (last run) to
//!                    PREFIX<case>.txt, one line per step, for accuracy comparisons (and the
//!                    integrator's step-size hint to PREFIX<case>_hint.txt)
//!   --controls FILE  also run `controls_sim`: the monolithic model under time-varying excitations,
//!                    as the FMU under a master: FILE has one line per communication point t_n,
//!                    `t_n u_1 .. u_10` (held over the step to t_n+1) or `t_n u_1 .. u_10 du_1 .. du_10`
//!                    (the rates as FMI input derivatives, u interpolated over the step); the last
//!                    line's t is the end time (its u is not used). The start state is the FMU's:
//!                    the 14 % state, every musculotendon in equilibrium at the steady activation of u(t_0)
//!   --eigen-every K  with --controls: before the timed runs, every K communication steps, the four
//!                    eigenvalues of largest modulus of the monolithic right-hand side's Jacobian (forward
//!                    differences of `monolithic_derivatives`) and the states of the most negative
//!                    diagonal entries, one `controls_eigen` JSON line each: where the stiffness that
//!                    bounds an explicit integrator's step sits; and for RKC at this communication step
//!                    (stages s for 1.2 times the largest modulus) the largest |R_s(h λ)| over the decaying part
//!                    of the spectrum (Re λ ≤ 0; > 1: a mode the method does not damp) and the eigenvalue of
//!                    largest |Im|
//! ```
//!
//! `controls_sim` also gives each run's CPU time (`cpu_s`, `median_cpu_s`: the thread's, clock_gettime; Unix). Prints one JSON line per case (`"case"`: `skeleton_rhs`, `monolithic_rhs`, `skeleton_sim`,
//! `monolithic_sim`) with every repeat's wall time, the median, and for simulations the
//! simulated time reached and the wall time per simulated second. All start from the 14 % state
//! (`initial_state_14pct`); the monolithic model starts with every musculotendon in equilibrium
//! at the steady activation of its excitation, as the FMU's initialization does.
//! `skeleton_sim` is `advance_skeleton` with zero tendon forces (the FMU's `muscles = external`
//! with zero inputs: passive moments and contact, the muscle paths still evaluated);
//! `skeleton_bare_sim` is the bare `SkeletonOde` through `ode::integrate`, which also gives the
//! step and right-hand-side counts. Every simulation carries the integrator's step-size hint
//! from one communication step to the next, as the FMU does. scripts/bench_gait.py runs this beside FMPy and OpenSim.

use std::hint::black_box;
use std::time::Instant;

use biomech::gait::model::{GaitModel, MonolithicSolver, StepMemory, NXM, N_MUSCLES};
use biomech::gait::skeleton::{initial_state_14pct, SkeletonOde, SkeletonRhs, NQ, NX};
use biomech::muscle::steady_activation;
use biomech::ode::{integrate_hinted, rkc_stability, rkc_stages, OdeMethod, OdeStats};

fn main() {
    let (mut t_end, mut h, mut u, mut repeats, mut iters) = (0.55_f64, 1e-3_f64, 0.1_f64, 7_usize, 20_000_usize);
    let mut rtol = None;
    let mut method = None;
    let mut solver = MonolithicSolver::Dopri5;
    let mut dump = String::new();
    let mut only = String::new();
    let mut controls = String::new();
    let mut eigen_every = 0_usize;
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        let v = it.next().unwrap_or_else(|| die(&format!("{k} needs a value")));
        let num = |v: &str| v.parse::<f64>().unwrap_or_else(|_| die(&format!("{k}: not a number: {v}")));
        match k.as_str() {
            "--t-end" => t_end = num(&v),
            "--step" => h = num(&v),
            "--excitation" => u = num(&v),
            "--repeats" => repeats = num(&v).max(1.0) as usize,
            "--rhs-iters" => iters = num(&v).max(1.0) as usize,
            "--rtol" => rtol = Some(num(&v)),
            "--only" => only = v.clone(),
            "--dump" => dump = v.clone(),
            "--controls" => controls = v.clone(),
            "--eigen-every" => eigen_every = num(&v).max(0.0) as usize,
            "--solver" => {
                solver = match v.as_str() {
                    "dopri5" => MonolithicSolver::Dopri5,
                    "rkc" => MonolithicSolver::Rkc,
                    o => die(&format!("unknown solver {o}")),
                }
            }
            "--method" => {
                method = Some(match v.as_str() {
                    "dopri5" => OdeMethod::Dopri5,
                    "dop853" => OdeMethod::Dop853,
                    "radau5" => OdeMethod::Radau5,
                    o => die(&format!("unknown method {o}")),
                })
            }
            o => die(&format!("unknown option {o}")),
        }
    }
    if !(t_end > 0.0 && h > 0.0 && (0.0..=1.0).contains(&u)) {
        die("need --t-end > 0, --step > 0 and 0 <= --excitation <= 1");
    }
    let mut m = GaitModel::new().unwrap_or_else(|e| die(&e.to_string()));
    if let Some(r) = rtol {
        if !(r > 0.0) {
            die("--rtol must be > 0");
        }
        m.set_rtol(r); // as the FMU's rtol parameter: atol follows it
    }
    if let Some(me) = method {
        m.ode.method = me;
    }
    m.solver = solver;
    let x0 = initial_state_14pct();
    let e = [u; N_MUSCLES];
    let a: [f64; N_MUSCLES] = std::array::from_fn(|k| {
        let p = m.actuators[k].params();
        steady_activation(e[k], p.beta)
    });
    let y0 = m.monolithic_state(&x0, &e, &a).unwrap_or_else(|err| die(&format!("monolithic start: {err}")));
    let n = (t_end / h).round() as usize;

    // --- one right-hand side, each ------------------------------------------------------------
    let q_ext = [0.0; NQ];
    let skip = |name: &str| !only.is_empty() && only != name;
    let rhs = |name: &str, f: &dyn Fn() -> f64| {
        if skip(name) {
            return;
        }
        for _ in 0..iters / 10 {
            black_box(f()); // warm-up
        }
        let mut per_call = Vec::with_capacity(repeats);
        for _ in 0..repeats {
            let start = Instant::now();
            let mut sink = 0.0;
            for _ in 0..iters {
                sink += f();
            }
            per_call.push(start.elapsed().as_secs_f64() / iters as f64);
            black_box(sink);
        }
        println!(
            "{{\"case\": \"{name}\", \"iters\": {iters}, \"runs_s\": [{}], \"median_s\": {:.6e}}}",
            list(&per_call),
            median(&per_call)
        );
    };
    rhs("skeleton_rhs", &|| {
        let d = m.skeleton.derivatives(black_box(&x0), black_box(&q_ext)).unwrap_or_else(|err| die(&err.to_string()));
        d[NX - 1]
    });
    rhs("monolithic_rhs", &|| {
        let d = m.monolithic_derivatives(black_box(&y0), black_box(&e)).unwrap_or_else(|err| die(&err.to_string()));
        d[NXM - 1]
    });

    // --- simulations at fixed communication steps ------------------------------------------------
    // A failure stops the run; the simulated time reached is reported (`t_reached`, `error`).
    type StepFn<'a> = dyn Fn(usize, &mut Vec<f64>) -> Result<(), String> + 'a;
    let sim = |name: &str, extra: String, step: &StepFn, start: &[f64]| {
        if skip(name) {
            return;
        }
        let mut times = Vec::with_capacity(repeats);
        let mut reached = 0.0;
        let mut error = String::new();
        let mut end = start.to_vec();
        let mut traj: Vec<Vec<f64>> = Vec::new();
        let mut hints: Vec<f64> = Vec::new(); // the last state component: the step-size hint
        for rep in 0..repeats {
            let record = !dump.is_empty() && rep + 1 == repeats;
            let mut s = start.to_vec();
            let mut sink = 0.0; // read a state every step, as a master reads an output
            let mut done = n;
            let t0 = Instant::now();
            for i in 0..n {
                if let Err(msg) = step(i, &mut s) {
                    error = msg;
                    done = i;
                    break;
                }
                sink += s[4];
                if record {
                    traj.push(s[..NQ].to_vec());
                    hints.push(s[s.len() - 1]);
                }
            }
            times.push(t0.elapsed().as_secs_f64());
            black_box(sink);
            reached = done as f64 * h;
            end = s;
        }
        if !dump.is_empty() {
            let text: String = traj.iter().map(|q| q.iter().map(|v| format!("{v:.17e}")).collect::<Vec<_>>().join(" ") + "\n").collect();
            std::fs::write(format!("{dump}{name}.txt"), text).unwrap_or_else(|err| die(&format!("--dump: {err}")));
            let text: String = hints.iter().map(|h| format!("{h:.6e}\n")).collect();
            std::fs::write(format!("{dump}{name}_hint.txt"), text).unwrap_or_else(|err| die(&format!("--dump: {err}")));
        }
        let med = median(&times);
        let per = if reached > 0.0 { med / reached } else { f64::NAN };
        println!(
            "{{\"case\": \"{name}\", \"t_end\": {t_end}, \"step\": {h}, \"t_reached\": {reached}, \"runs_s\": [{}], \
             \"median_s\": {med:.6e}, \"per_sim_s\": {per:.6e}, \"rtol\": {}, \"atol\": {}, \"q_end\": [{}]{extra}, \"error\": {:?}}}",
            list(&times),
            m.ode.rtol,
            m.ode.atol,
            list(&end[..NQ]),
            error
        );
    };
    let zero = [0.0; N_MUSCLES];
    sim(
        "skeleton_sim",
        String::new(),
        &|i, s| {
            // s = [x, h_hint]: the step-size hint travels with the state, as in the FMU.
            let mut x: [f64; NX] = std::array::from_fn(|k| s[k]);
            let mut hint = s[NX];
            m.advance_skeleton_hinted(&mut x, i as f64 * h, h, &zero, &mut hint).map_err(|err| err.to_string())?;
            s[..NX].copy_from_slice(&x);
            s[NX] = hint;
            Ok(())
        },
        &[&x0[..], &[0.0]].concat(),
    );
    // The bare skeleton ODE through the same integrator, with its statistics (one counted run).
    let ode = SkeletonOde::new(SkeletonRhs::new(&m.skeleton, q_ext));
    let (mut acc, mut rej, mut fev) = (0usize, 0usize, 0usize);
    if !skip("skeleton_bare_sim") {
        let mut x = x0;
        let mut hint = 0.0;
        for i in 0..n {
            match integrate_hinted(&ode, i as f64 * h, (i + 1) as f64 * h, &mut x, &m.ode, &mut hint) {
                Ok(st) => {
                    acc += st.accepted;
                    rej += st.rejected;
                    fev += st.f_evals;
                }
                Err(_) => break,
            }
        }
    }
    sim(
        "skeleton_bare_sim",
        format!(", \"accepted\": {acc}, \"rejected\": {rej}, \"f_evals\": {fev}"),
        &|i, s| {
            let mut x: [f64; NX] = std::array::from_fn(|k| s[k]);
            let mut hint = s[NX];
            integrate_hinted(&ode, i as f64 * h, (i + 1) as f64 * h, &mut x, &m.ode, &mut hint).map_err(|e| e.to_string())?;
            if let Some(err) = ode.take_error() {
                return Err(err.to_string());
            }
            s[..NX].copy_from_slice(&x);
            s[NX] = hint;
            Ok(())
        },
        &[&x0[..], &[0.0]].concat(),
    );
    sim(
        "monolithic_sim",
        format!(", \"excitation\": {u}"),
        &|i, s| {
            let mut y: [f64; NXM] = std::array::from_fn(|k| s[k]);
            let mut hint = s[NXM];
            m.advance_monolithic_hinted(&mut y, i as f64 * h, h, &e, &mut hint).map_err(|err| err.to_string())?;
            s[..NXM].copy_from_slice(&y);
            s[NXM] = hint;
            Ok(())
        },
        &[&y0[..], &[0.0]].concat(),
    );
    if !controls.is_empty() && !skip("controls_sim") {
        if eigen_every > 0 {
            controls_eigen(&m, &x0, &controls, eigen_every);
        }
        controls_sim(&m, &x0, &controls, repeats, &dump);
    }
}

/// One line per communication point: (t_n, u(t_n), du/dt(t_n) or zeros).
type ControlRow = (f64, [f64; N_MUSCLES], [f64; N_MUSCLES]);

fn read_controls(path: &str) -> Vec<ControlRow> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|err| die(&format!("--controls {path}: {err}")));
    let mut rows = Vec::new();
    for (ln, line) in text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let v: Vec<f64> = line
            .split_whitespace()
            .map(|x| x.parse::<f64>().unwrap_or_else(|_| die(&format!("--controls {path}:{}: not a number: {x}", ln + 1))))
            .collect();
        if v.len() != 1 + N_MUSCLES && v.len() != 1 + 2 * N_MUSCLES {
            die(&format!("--controls {path}:{}: {} columns, want 11 or 21", ln + 1, v.len()));
        }
        let u = std::array::from_fn(|k| v[1 + k]);
        let du = std::array::from_fn(|k| if v.len() > 1 + N_MUSCLES { v[1 + N_MUSCLES + k] } else { 0.0 });
        if let Some(&(t_prev, _, _)) = rows.last() {
            if !(v[0] > t_prev) {
                die(&format!("--controls {path}:{}: times must increase", ln + 1));
            }
        }
        rows.push((v[0], u, du));
    }
    if rows.len() < 2 {
        die(&format!("--controls {path}: need at least two lines (a step)"));
    }
    rows
}

/// The monolithic start state of a --controls run (the FMU's initialization).
fn controls_start(m: &GaitModel, x0: &[f64; NX], u0: &[f64; N_MUSCLES]) -> [f64; NXM] {
    let a0: [f64; N_MUSCLES] = std::array::from_fn(|k| steady_activation(u0[k], m.actuators[k].params().beta));
    m.monolithic_state(x0, u0, &a0).unwrap_or_else(|err| die(&format!("controls start: {err}")))
}

/// Along the --controls run, every `every` steps: the Jacobian of the monolithic right-hand side by
/// forward differences, its four eigenvalues of largest modulus, and the four most negative diagonal
/// entries with their state index (0-15 skeleton q, qd; 16-25 activations; 26-35 tendon forces).
fn controls_eigen(m: &GaitModel, x0: &[f64; NX], path: &str, every: usize) {
    use nalgebra::SMatrix;
    let rows = read_controls(path);
    let (mut y, mut hint) = (controls_start(m, x0, &rows[0].1), 0.0);
    for (i, w) in rows.windows(2).enumerate() {
        let ((t, u, du), t_next) = (w[0], w[1].0);
        if i % every == 0 {
            let Ok(f0) = m.monolithic_derivatives(&y, &u) else { break };
            let mut j = SMatrix::<f64, NXM, NXM>::zeros();
            for c in 0..NXM {
                let d = 1e-7 * (1.0 + y[c].abs());
                let mut yp = y;
                yp[c] += d;
                let Ok(fp) = m.monolithic_derivatives(&yp, &u) else { return };
                for r in 0..NXM {
                    j[(r, c)] = (fp[r] - f0[r]) / d;
                }
            }
            let mut ev: Vec<(f64, f64)> = j.complex_eigenvalues().iter().map(|z| (z.re, z.im)).collect();
            ev.sort_by(|a, b| b.0.hypot(b.1).total_cmp(&a.0.hypot(a.1)));
            let mut diag: Vec<(f64, usize)> = (0..NXM).map(|k| (j[(k, k)], k)).collect();
            diag.sort_by(|a, b| a.0.total_cmp(&b.0));
            // RKC at this communication step: s stages for 1.2 times the largest modulus (its power iteration's bound)
            let h = t_next - t;
            let rho = ev[0].0.hypot(ev[0].1);
            let s = rkc_stages(1.2 * rho * h);
            let (mut r_max, mut at) = (0.0f64, (0.0, 0.0));
            // over the decaying modes (Re λ ≤ 0): on the growing ones (the walk's open-loop instability, Re λ up to
            // ~+40 1/s) any accurate method has |R| ≈ e^(h Re λ) > 1
            for &(re, im) in ev.iter().filter(|z| z.0 <= 0.0) {
                let (a, b) = rkc_stability(s, (h * re, h * im));
                if a.hypot(b) > r_max {
                    (r_max, at) = (a.hypot(b), (re, im));
                }
            }
            let im_max = ev.iter().copied().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs())).unwrap_or((0.0, 0.0));
            let evs: Vec<String> = ev[..4].iter().map(|(re, im)| format!("[{re:.6e}, {im:.6e}]")).collect();
            let dg: Vec<String> = diag[..4].iter().map(|(v, k)| format!("[{k}, {v:.6e}]")).collect();
            println!(
                "{{\"case\": \"controls_eigen\", \"t\": {t}, \"eigenvalues\": [{}], \"diagonal\": [{}], \"rkc_stages\": {s}, \
                 \"rkc_max_abs_r\": {r_max:.6e}, \"rkc_max_at\": [{:.6e}, {:.6e}], \"max_imag\": [{:.6e}, {:.6e}]}}",
                evs.join(", "),
                dg.join(", "),
                at.0,
                at.1,
                im_max.0,
                im_max.1
            );
        }
        if m.advance_monolithic_interpolated(&mut y, t, t_next - t, &u, &du, &mut hint).is_err() {
            break;
        }
    }
}

/// The monolithic model under the excitations of a --controls file, the FMU's doStep
/// (`advance_monolithic_interpolated`, the step-size hint carried) at each communication point.
fn controls_sim(m: &GaitModel, x0: &[f64; NX], path: &str, repeats: usize, dump: &str) {
    let rows = read_controls(path);
    let y0 = controls_start(m, x0, &rows[0].1);
    let (mut times, mut reached, mut error) = (Vec::with_capacity(repeats), rows[0].0, String::new());
    let mut cpu = Vec::with_capacity(repeats);
    let mut traj: Vec<[f64; NQ]> = Vec::with_capacity(rows.len());
    for rep in 0..repeats {
        let record = !dump.is_empty() && rep + 1 == repeats;
        traj.clear();
        let (mut y, mut hint, mut sink) = (y0, 0.0, 0.0);
        let mut mem = StepMemory::default();
        reached = rows[0].0;
        error.clear();
        let c0 = thread_cpu_s();
        let t0 = Instant::now();
        for w in rows.windows(2) {
            let ((t, u, du), t_next) = (w[0], w[1].0);
            let r = if m.solver == MonolithicSolver::Dopri5 {
                m.advance_monolithic_interpolated(&mut y, t, t_next - t, &u, &du, &mut hint)
            } else {
                m.advance_monolithic_with(&mut y, t, t_next - t, &u, &du, &mut mem).map(|_| ())
            };
            if let Err(err) = r {
                error = err.to_string();
                break;
            }
            reached = t_next;
            sink += y[4]; // read a state every step, as a master reads an output
            if record {
                traj.push(std::array::from_fn(|k| y[k]));
            }
        }
        times.push(t0.elapsed().as_secs_f64());
        cpu.push(thread_cpu_s() - c0);
        black_box(sink);
    }
    if !dump.is_empty() {
        let text: String = traj.iter().map(|q| q.iter().map(|v| format!("{v:.17e}")).collect::<Vec<_>>().join(" ") + "\n").collect();
        std::fs::write(format!("{dump}controls_sim.txt"), text).unwrap_or_else(|err| die(&format!("--dump: {err}")));
    }
    // RKC: the integrator's counts over one more (untimed) run
    let mut counted = String::new();
    if m.solver == MonolithicSolver::Rkc {
        let (mut y, mut mem, mut st, mut n) = (y0, StepMemory::default(), OdeStats::default(), 0usize);
        for w in rows.windows(2) {
            let ((t, u, du), t_next) = (w[0], w[1].0);
            let Ok(s) = m.advance_monolithic_with(&mut y, t, t_next - t, &u, &du, &mut mem) else { break };
            (st.accepted, st.rejected, st.f_evals, st.jacobians) =
                (st.accepted + s.accepted, st.rejected + s.rejected, st.f_evals + s.f_evals, st.jacobians + s.jacobians);
            n += 1;
        }
        counted = format!(
            ", \"solver\": \"rkc\", \"f_evals\": {}, \"accepted\": {}, \"rejected\": {}, \"rho_estimates\": {}, \"rhs_per_step\": {:.3}, \
             \"rho_end\": {:.6e}",
            st.f_evals,
            st.accepted,
            st.rejected,
            st.jacobians,
            st.f_evals as f64 / n.max(1) as f64,
            mem.rkc.rho
        );
    }
    let med = median(&times);
    let span = reached - rows[0].0;
    let per = if span > 0.0 { med / span } else { f64::NAN };
    println!(
        "{{\"case\": \"controls_sim\", \"steps\": {}, \"t_reached\": {reached}, \"runs_s\": [{}], \"median_s\": {med:.6e}, \
         \"per_sim_s\": {per:.6e}, \"cpu_s\": [{}], \"median_cpu_s\": {:.6e}, \"rtol\": {}, \"atol\": {}, \"error\": {:?}{counted}}}",
        rows.len() - 1,
        list(&times),
        list(&cpu),
        median(&cpu),
        m.ode.rtol,
        m.ode.atol,
        error
    );
}

/// CPU time of this thread [s] (clock_gettime(CLOCK_THREAD_CPUTIME_ID); NaN where that fails or off Unix): on
/// cores shared with other jobs the wall time includes the time spent waiting for one. Not
/// /proc/thread-self/schedstat, which this used before: it is brought up to date only at the scheduler's ticks
/// and context switches (4 ms at HZ = 250), so each reading of a 5-30 ms run could be stale by up to a tick and
/// the run's time off by as much either way (a 9.3 ms busy loop: 3.2-7.9 ms against 5.2-9.4 ms from this clock).
#[cfg(unix)]
fn thread_cpu_s() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime only writes the timespec it is given, which lives on this stack frame.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if rc == 0 {
        ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
    } else {
        f64::NAN
    }
}

#[cfg(not(unix))]
fn thread_cpu_s() -> f64 {
    f64::NAN
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let k = s.len() / 2;
    if s.len() % 2 == 1 {
        s[k]
    } else {
        0.5 * (s[k - 1] + s[k])
    }
}

fn list(v: &[f64]) -> String {
    v.iter().map(|t| format!("{t:.6e}")).collect::<Vec<_>>().join(", ")
}

fn die(msg: &str) -> ! {
    eprintln!("gait_bench: error: {msg}");
    std::process::exit(1)
}
