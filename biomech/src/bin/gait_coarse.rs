//! The Rust half of the gait's coarse controls (the chapter's section 4, phase 1): what the
//! static optimisation in `movesim/gait/coarse.py` needs from the model, and the inversion of
//! the musculotendon dynamics that turns its tendon forces into excitations. The physics stays in
//! `biomech`; this binary only samples it and writes CSV to standard output.
//!
//! ```text
//! gait_coarse inverse STEP [--swing-ankle riener_edrich|chapter]
//!                                    # the reference motion every STEP s over 14-62 %: inverse dynamics,
//!                                    # path lengths, speeds, moment arms and the force each actuator can give
//!                                    # (the swing ankle's passive moment as the GaitSkeleton FMU's parameter)
//! gait_coarse excitations FORCES.csv # F_t histories (columns t, F_t_<muscle>...) -> a, u, l_m/l0
//! ```
//!
//! Errors are one line on standard error and exit code 2.

use std::fmt::Write as _;
use std::process::ExitCode;

use biomech::gait::eom_generated as eom;
use biomech::gait::model::{GaitModel, N_MUSCLES};
use biomech::gait::reference;
use biomech::gait::skeleton::{split, SwingAnklePassive, NQ};
use biomech::muscle::{excitation_for_activation_rate, MuscleInputs};

/// Short names of the actuators in the model's order, as the GaitSkeleton FMU spells them: the
/// leg and the first word of the group's name ("st_gluteus" for the gluteus medius/minimus).
fn short_names(m: &GaitModel) -> [String; N_MUSCLES] {
    std::array::from_fn(|k| {
        let g = &m.geometry[k];
        let leg = match g.leg {
            biomech::gait::muscles::Leg::Stance => "st",
            biomech::gait::muscles::Leg::Swing => "sw",
        };
        format!("{leg}_{}", g.name.split_whitespace().next().unwrap_or(g.name))
    })
}

fn inverse(step: f64, swing_ankle: SwingAnklePassive) -> Result<String, String> {
    let mut m = GaitModel::new().map_err(|e| format!("the gait model: {e}"))?;
    m.skeleton.swing_ankle_passive = swing_ankle;
    let names = short_names(&m);
    let t_end = reference::half_cycle_duration();
    // a whole number of intervals ending exactly at 62 % (the step rounded to fit)
    let n = ((t_end / step).round() as usize).max(2);
    let step = t_end / n as f64;
    let mut out = String::from("t,cycle_percent");
    for i in 1..=NQ {
        write!(out, ",q{i},qd{i},qdd{i},Q{i}").unwrap();
    }
    for name in &names {
        write!(out, ",F0_{name},l_mt_{name},v_mt_{name},F_min_{name},F_max_{name}").unwrap();
        for i in 1..=NQ {
            write!(out, ",R_{name}_{i}").unwrap();
        }
    }
    for heel in ["st", "sw"] {
        for axis in ["x", "z"] {
            for i in 1..=NQ {
                write!(out, ",J_{heel}_{axis}_{i}").unwrap();
            }
        }
    }
    out.push_str(",z_heel_st,z_heel_sw\n");
    // The ground's forces are unknowns of the static optimisation, not the springs' forces at the
    // reference pose: this skeleton's segments are not the subject's, so along the recorded angles
    // its heels float millimetres above the ground or sink centimetres into it, and the springs would
    // answer with nothing or with thousands of newtons.
    let mut free = m.skeleton.clone();
    free.elements.contact = false;
    for s in 0..=n {
        let t = s as f64 * step;
        let x = reference::state(t);
        let udot = reference::acceleration(t);
        // What the muscles (and any residual) must supply for the skeleton to move as the
        // reference does, gravity, passive joint moments and the ground contact included.
        let q_req = free.generalized_forces_required(&x, &udot).map_err(|e| format!("inverse dynamics at t = {t:.4} s: {e}"))?;
        let (q, u) = split(&x);
        let poses = m.poses(&q);
        write!(out, "{t:.12},{:.6}", reference::cycle_percent(t)).unwrap();
        for i in 0..NQ {
            write!(out, ",{:.9e},{:.9e},{:.9e},{:.9e}", q[i], u[i], udot[i], q_req[i]).unwrap();
        }
        for k in 0..N_MUSCLES {
            let (l_mt, grad) = m.geometry[k].length_and_gradient(&poses);
            let v_mt: f64 = grad.iter().zip(&u).map(|(g, v)| g * v).sum();
            // The least and the most the fibre can give here: static equilibrium at no (the floor
            // a_min) and at full activation. A path the actuator cannot span (too short) gives nothing.
            let force = |a: f64| m.actuators[k].equilibrium(a, &MuscleInputs { u: a, l_mt, v_mt }).map(|s| s.f_t).unwrap_or(0.0);
            let (f_min, f_max) = (force(0.0), force(1.0));
            write!(out, ",{:.9e},{l_mt:.9e},{v_mt:.9e},{f_min:.9e},{f_max:.9e}", m.geometry[k].f0).unwrap();
            // Generalized force per newton of tendon force: Q = -F_t dl_mt/dq (virtual work).
            for g in grad {
                write!(out, ",{:.9e}", -g).unwrap();
            }
        }
        // Generalized force per newton of ground force at each heel (x forward, z up): J^T.
        let jac = eom::point_jacobians(&m.skeleton.p, &q);
        for point in [eom::STANCE_HEEL, eom::SWING_HEEL] {
            for axis in [0, 2] {
                for i in 0..NQ {
                    write!(out, ",{:.9e}", jac[point][axis][i]).unwrap();
                }
            }
        }
        let (zs, zw) = m.skeleton.heel_heights(&q);
        writeln!(out, ",{zs:.9e},{zw:.9e}").unwrap();
    }
    Ok(out)
}

/// Central differences on a uniform grid (one-sided at the ends).
fn rate(y: &[f64], h: f64) -> Vec<f64> {
    let n = y.len();
    (0..n)
        .map(|i| match i {
            0 => (y[1] - y[0]) / h,
            _ if i == n - 1 => (y[n - 1] - y[n - 2]) / h,
            _ => (y[i + 1] - y[i - 1]) / (2.0 * h),
        })
        .collect()
}

fn excitations(path: &str) -> Result<String, String> {
    let m = GaitModel::new().map_err(|e| format!("the gait model: {e}"))?;
    let names = short_names(&m);
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().ok_or(format!("{path}: empty file"))?.split(',').collect();
    let col = |name: &str| header.iter().position(|h| h.trim() == name).ok_or(format!("{path}: no column {name}"));
    let t_col = col("t")?;
    let f_cols: Vec<usize> = names.iter().map(|n| col(&format!("F_t_{n}"))).collect::<Result<_, _>>()?;
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for (i, line) in lines.enumerate() {
        let r: Result<Vec<f64>, _> = line.split(',').map(|v| v.trim().parse::<f64>()).collect();
        let r = r.map_err(|e| format!("{path}: line {}: {e}", i + 2))?;
        if r.len() != header.len() || r.iter().any(|v| !v.is_finite()) {
            return Err(format!("{path}: line {}: expected {} finite numbers", i + 2, header.len()));
        }
        rows.push(r);
    }
    if rows.len() < 3 {
        return Err(format!("{path}: at least three rows are needed"));
    }
    let t: Vec<f64> = rows.iter().map(|r| r[t_col]).collect();
    let h = t[1] - t[0];
    if !(h > 0.0) || t.windows(2).any(|w| ((w[1] - w[0]) - h).abs() > 1e-6 * h) {
        return Err(format!("{path}: the times must be uniformly spaced and increasing"));
    }
    let mut a = vec![[0.0; N_MUSCLES]; rows.len()];
    let mut l_m = vec![[0.0; N_MUSCLES]; rows.len()];
    let mut feasible = vec![[true; N_MUSCLES]; rows.len()];
    for k in 0..N_MUSCLES {
        let f: Vec<f64> = rows.iter().map(|r| r[f_cols[k]]).collect();
        let df = rate(&f, h);
        for (i, &ti) in t.iter().enumerate() {
            let x = reference::state(ti);
            let (q, u) = split(&x);
            let (l_mt, grad) = m.geometry[k].length_and_gradient(&m.poses(&q));
            let v_mt: f64 = grad.iter().zip(&u).map(|(g, v)| g * v).sum();
            let s = m.actuators[k]
                .inverse_massless(f[i].max(0.0), df[i], l_mt, v_mt)
                .map_err(|e| format!("{} at t = {ti:.4} s: {e}", names[k]))?;
            a[i][k] = s.a;
            l_m[i][k] = s.l_m / m.geometry[k].l0;
            feasible[i][k] = s.feasible;
        }
    }
    let mut out = String::from("t");
    for n in &names {
        write!(out, ",a_{n},u_{n},l_m_norm_{n},feasible_{n}").unwrap();
    }
    out.push('\n');
    let da: Vec<Vec<f64>> = (0..N_MUSCLES).map(|k| rate(&a.iter().map(|r| r[k]).collect::<Vec<_>>(), h)).collect();
    for i in 0..rows.len() {
        write!(out, "{:.6}", t[i]).unwrap();
        for k in 0..N_MUSCLES {
            let p = m.actuators[k].params();
            let u = excitation_for_activation_rate(a[i][k], da[k][i], p.tau_act, p.beta);
            write!(out, ",{:.9e},{:.9e},{:.9e},{}", a[i][k], u, l_m[i][k], u8::from(feasible[i][k])).unwrap();
        }
        out.push('\n');
    }
    Ok(out)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: gait_coarse inverse STEP [--swing-ankle riener_edrich|chapter] | gait_coarse excitations FORCES.csv";
    let result = match args.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
        ["inverse", step, rest @ ..] => {
            let swing_ankle = match rest {
                [] | ["--swing-ankle", "riener_edrich"] => Ok(SwingAnklePassive::RienerEdrich1999),
                ["--swing-ankle", "chapter"] => Ok(SwingAnklePassive::Chapter),
                ["--swing-ankle", other] => Err(format!("--swing-ankle must be riener_edrich or chapter, not {other:?}")),
                _ => Err(usage.to_string()),
            };
            match (step.parse::<f64>(), swing_ankle) {
                (_, Err(e)) => Err(e),
                (Ok(h), Ok(sa)) if h > 0.0 && h.is_finite() => inverse(h, sa),
                _ => Err(format!("STEP must be a positive number of seconds, not {step:?}")),
            }
        }
        ["excitations", path] => excitations(path),
        _ => Err(usage.into()),
    };
    match result {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("gait_coarse: {e}");
            ExitCode::from(2)
        }
    }
}
