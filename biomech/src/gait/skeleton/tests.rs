#![allow(clippy::needless_range_loop)] // index loops read as the formulas
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::PathBuf;

use super::*;
use crate::ode::{integrate, OdeMethod, OdeOptions};

const STANDING: [f64; NQ] = [0.0, FRAC_PI_2, FRAC_PI_2, 0.0, FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, 0.0];

/// A file of the repository's `data/` directory.
fn data(file: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../data").join(file)
}

/// Small deterministic generator (no rand dependency).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
    fn state(&mut self) -> ([f64; NQ], [f64; NQ]) {
        let mut q = [0.0; NQ];
        let mut u = [0.0; NQ];
        for i in 0..NQ {
            q[i] = self.range(-PI, PI);
            u[i] = self.range(-3.0, 3.0);
        }
        (q, u)
    }
}

fn unit(i: usize, h: f64) -> [f64; NQ] {
    let mut e = [0.0; NQ];
    e[i] = h;
    e
}

fn plus(a: &[f64; NQ], b: &[f64; NQ], s: f64) -> [f64; NQ] {
    let mut c = *a;
    for i in 0..NQ {
        c[i] += s * b[i];
    }
    c
}

#[test]
fn parameters_add_up_to_76_kg() {
    let p = params_76kg();
    assert!((total_mass(&p) - 76.0).abs() < 1e-9, "{}", total_mass(&p));
}

#[test]
fn standing_geometry() {
    let s = Skeleton::default();
    let p = &s.p;
    let pos = s.points(&STANDING);
    let (st, sw) = s.heel_heights(&STANDING);
    assert!(st.abs() < 1e-12 && sw.abs() < 1e-12, "heels {st} {sw}");
    let hip_z = 0.07 + p.st_shank_len + p.st_thigh_len;
    assert!((pos[eom::STANCE_HIP][2] - hip_z).abs() < 1e-12);
    assert!((pos[eom::STANCE_ANKLE][0] + 0.15).abs() < 1e-12);
    assert!((pos[eom::SWING_HIP][1] - p.hip_width).abs() < 1e-12);
    assert!((pos[eom::COM_HAT][2] - hip_z - p.hat_com).abs() < 1e-12);
    assert!((pos[eom::SWING_TOE][2]).abs() < 1e-12);
    // joint angles all zero when standing
    for (j, th) in joint_angles(&STANDING).iter().enumerate() {
        assert!(th.abs() < 1e-15, "{}: {th}", JOINT_NAMES[j]);
    }
    // q4 > 0 raises the swing side
    let mut q = STANDING;
    q[3] = 0.1;
    assert!(s.points(&q)[eom::SWING_HIP][2] > pos[eom::SWING_HIP][2]);
    // joint angle signs: trunk forward = stance hip flexion; knee ahead of the ankle = dorsiflexion
    let mut q = STANDING;
    q[4] = FRAC_PI_2 + 0.2;
    assert!(s.points(&q)[eom::HAT_TOP][0] > pos[eom::HAT_TOP][0]);
    assert!(joint_angles(&q)[J_ST_HIP] > 0.0);
    let mut q = STANDING;
    q[1] += 0.2;
    assert!(s.points(&q)[eom::STANCE_KNEE][0] > pos[eom::STANCE_KNEE][0]);
    assert!(joint_angles(&q)[J_ST_ANKLE] > 0.0);
    // swing thigh forward = hip flexion, swing foot toe-up = dorsiflexion and δ > 0
    let mut q = STANDING;
    q[5] -= 0.3;
    assert!(s.points(&q)[eom::SWING_KNEE][0] > pos[eom::SWING_KNEE][0]);
    assert!(joint_angles(&q)[J_SW_HIP] > 0.0);
    let mut q = STANDING;
    q[7] = -0.2;
    assert!(s.points(&q)[eom::SWING_TOE][2] > s.points(&q)[eom::SWING_HEEL][2]);
    assert!(joint_angles(&q)[J_SW_ANKLE] > 0.0);
    assert!(eom::swing_sole_angle(&q).0 > 0.0);
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    let s = Skeleton::default();
    let mut rng = Lcg(7);
    for _ in 0..200 {
        let (q, _) = rng.state();
        let m = eom::mass_matrix(&s.p, &q);
        let scale = (0..NQ).map(|i| m[i][i]).fold(0.0, f64::max);
        for i in 0..NQ {
            for j in 0..NQ {
                assert!((m[i][j] - m[j][i]).abs() <= 1e-13 * scale, "M[{i}][{j}] at {q:?}");
            }
        }
        let mm = SMatrix::<f64, NQ, NQ>::from_fn(|i, j| m[i][j]);
        let ev = mm.symmetric_eigenvalues();
        assert!(ev.min() > 1e-6, "eigenvalues {ev:?} at {q:?}");
    }
}

/// An independent check of Kane's equations: the Euler-Lagrange equations of the generated
/// energies, by finite differences. M_ij = T(e_i + e_j) - T(e_i) - T(e_j) exactly (T quadratic
/// in u); forcing = dT/dq - dV/dq - (dM/dt) u.
#[test]
fn kane_agrees_with_a_numerical_lagrangian() {
    let s = Skeleton::default();
    let p = &s.p;
    let mut rng = Lcg(11);
    let t = |q: &[f64; NQ], u: &[f64; NQ]| eom::kinetic_energy(p, q, u);
    let m_num = |q: &[f64; NQ]| {
        let mut m = [[0.0; NQ]; NQ];
        for i in 0..NQ {
            for j in 0..NQ {
                let eij = plus(&unit(i, 1.0), &unit(j, 1.0), 1.0);
                m[i][j] = if i == j { 2.0 * t(q, &unit(i, 1.0)) } else { t(q, &eij) - t(q, &unit(i, 1.0)) - t(q, &unit(j, 1.0)) };
            }
        }
        m
    };
    for _ in 0..20 {
        let (q, u) = rng.state();
        let m = eom::mass_matrix(p, &q);
        let mn = m_num(&q);
        let scale = (0..NQ).map(|i| m[i][i]).fold(0.0, f64::max);
        for i in 0..NQ {
            for j in 0..NQ {
                assert!((m[i][j] - mn[i][j]).abs() < 1e-12 * scale, "M[{i}][{j}] {} vs {}", m[i][j], mn[i][j]);
            }
        }
        let h = 1e-5;
        let mut f_num = [0.0; NQ];
        // dM/dt u = sum_k dM/dq_k u_k u
        let mut mdot = [[0.0; NQ]; NQ];
        for k in 0..NQ {
            let mp = eom::mass_matrix(p, &plus(&q, &unit(k, h), 1.0));
            let mm = eom::mass_matrix(p, &plus(&q, &unit(k, h), -1.0));
            for i in 0..NQ {
                for j in 0..NQ {
                    mdot[i][j] += (mp[i][j] - mm[i][j]) / (2.0 * h) * u[k];
                }
            }
        }
        for i in 0..NQ {
            let qp = plus(&q, &unit(i, h), 1.0);
            let qm = plus(&q, &unit(i, h), -1.0);
            let dt = (t(&qp, &u) - t(&qm, &u)) / (2.0 * h);
            let dv = (eom::potential_energy(p, &qp) - eom::potential_energy(p, &qm)) / (2.0 * h);
            let mdu: f64 = (0..NQ).map(|j| mdot[i][j] * u[j]).sum();
            f_num[i] = dt - dv - mdu;
        }
        let f = eom::forcing(p, &q, &u);
        let fscale = f.iter().chain(f_num.iter()).fold(1.0, |a: f64, b| a.max(b.abs()));
        for i in 0..NQ {
            assert!((f[i] - f_num[i]).abs() < 1e-6 * fscale, "forcing[{i}] {} vs {} at {q:?}", f[i], f_num[i]);
        }
    }
}

/// A second, hand-derived case: with HAT and swing leg removed (zero mass and inertia) and
/// q1 held, the stance shank + thigh are a planar double pendulum hinged at the ankle.
#[test]
fn stance_double_pendulum_matches_the_textbook_equations() {
    let mut s = Skeleton::conservative();
    let p = &mut s.p;
    for m in [&mut p.hat_m, &mut p.sw_thigh_m, &mut p.sw_shank_m, &mut p.sw_foot_m] {
        *m = 0.0;
    }
    for i in [
        &mut p.hat_ixx,
        &mut p.hat_iyy,
        &mut p.hat_izz,
        &mut p.sw_thigh_ixx,
        &mut p.sw_thigh_iyy,
        &mut p.sw_thigh_izz,
        &mut p.sw_shank_ixx,
        &mut p.sw_shank_iyy,
        &mut p.sw_shank_izz,
        &mut p.sw_foot_ixx,
        &mut p.sw_foot_iyy,
        &mut p.sw_foot_izz,
    ] {
        *i = 0.0;
    }
    let p = s.p;
    let (m1, i1, l1, c1) = (p.st_shank_m, p.st_shank_iyy, p.st_shank_len, p.st_shank_len - p.st_shank_com);
    let (m2, i2, c2) = (p.st_thigh_m, p.st_thigh_iyy, p.st_thigh_len - p.st_thigh_com);
    let g = p.g;
    let mut rng = Lcg(3);
    for _ in 0..20 {
        let (mut q, mut u) = rng.state();
        q[0] = 0.0;
        u[0] = 0.0;
        // pendulum angles from the vertical: the shank's proximal direction -s1 = (-cos q, 0, sin q)
        // makes angle a = q - pi/2 with n3 (positive toward -n1), a' = u.
        let (a1, a2) = (q[1] - FRAC_PI_2, q[2] - FRAC_PI_2);
        let (w1, w2) = (u[1], u[2]);
        let d = a1 - a2;
        let m11 = i1 + m1 * c1 * c1 + m2 * l1 * l1;
        let m12 = m2 * l1 * c2 * d.cos();
        let m22 = i2 + m2 * c2 * c2;
        // x = -(l sin a), z = l cos a: V = g (m1 c1 cos a1 + m2 (l1 cos a1 + c2 cos a2))
        let f1 = -m2 * l1 * c2 * d.sin() * w2 * w2 + g * (m1 * c1 + m2 * l1) * a1.sin();
        let f2 = m2 * l1 * c2 * d.sin() * w1 * w1 + g * m2 * c2 * a2.sin();
        let m = eom::mass_matrix(&p, &q);
        let f = eom::forcing(&p, &q, &u);
        for (got, want) in [(m[1][1], m11), (m[1][2], m12), (m[2][2], m22), (f[1], f1), (f[2], f2)] {
            assert!((got - want).abs() < 1e-10 * (1.0 + want.abs()), "{got} vs {want}");
        }
    }
}

#[test]
fn point_jacobians_match_finite_differences() {
    let s = Skeleton::default();
    let mut rng = Lcg(5);
    let h = 1e-6;
    for _ in 0..20 {
        let (q, u) = rng.state();
        let jac = eom::point_jacobians(&s.p, &q);
        for k in 0..eom::N_POINTS {
            for j in 0..NQ {
                let pp = s.points(&plus(&q, &unit(j, h), 1.0))[k];
                let pm = s.points(&plus(&q, &unit(j, h), -1.0))[k];
                for i in 0..3 {
                    let fd = (pp[i] - pm[i]) / (2.0 * h);
                    assert!((jac[k][i][j] - fd).abs() < 1e-8, "{} d{i}/dq{}: {} vs {fd}", eom::POINT_NAMES[k], j + 1, jac[k][i][j]);
                }
            }
        }
        // the acceleration bias is d/dt (J) u: check with J(q + h u) - J(q - h u)
        let bias = eom::point_accel_bias(&s.p, &q, &u);
        let jp = eom::point_jacobians(&s.p, &plus(&q, &u, h));
        let jm = eom::point_jacobians(&s.p, &plus(&q, &u, -h));
        for k in 0..eom::N_POINTS {
            for i in 0..3 {
                let fd: f64 = (0..NQ).map(|j| (jp[k][i][j] - jm[k][i][j]) / (2.0 * h) * u[j]).sum();
                assert!((bias[k][i] - fd).abs() < 1e-6 * (1.0 + fd.abs()), "bias {} {i}", eom::POINT_NAMES[k]);
            }
        }
    }
}

#[test]
fn rotations_are_orthonormal_and_match_points_and_angular_jacobians() {
    let s = Skeleton::default();
    let mut rng = Lcg(9);
    let h = 1e-6;
    for _ in 0..20 {
        let (q, u) = rng.state();
        let r = eom::segment_rotations(&q);
        for rk in &r {
            for a in 0..3 {
                for b in 0..3 {
                    let d: f64 = (0..3).map(|i| rk[i][a] * rk[i][b]).sum();
                    assert!((d - if a == b { 1.0 } else { 0.0 }).abs() < 1e-14);
                }
            }
            // right-handed
            let det = rk[0][0] * (rk[1][1] * rk[2][2] - rk[1][2] * rk[2][1]) - rk[0][1] * (rk[1][0] * rk[2][2] - rk[1][2] * rk[2][0])
                + rk[0][2] * (rk[1][0] * rk[2][1] - rk[1][1] * rk[2][0]);
            assert!((det - 1.0).abs() < 1e-13);
        }
        // knee = ankle - L s1(shank); swing ankle = swing knee + L s1(swing shank)
        let pos = s.points(&q);
        for i in 0..3 {
            let knee = pos[eom::STANCE_ANKLE][i] - s.p.st_shank_len * r[eom::ST_SHANK][i][0];
            assert!((knee - pos[eom::STANCE_KNEE][i]).abs() < 1e-14);
            let ankle = pos[eom::SWING_KNEE][i] + s.p.sw_shank_len * r[eom::SW_SHANK][i][0];
            assert!((ankle - pos[eom::SWING_ANKLE][i]).abs() < 1e-14);
        }
        // omega from dR/dt R^T by finite differences along u
        let w = eom::segment_angular_jacobians(&q);
        let rp = eom::segment_rotations(&plus(&q, &u, h));
        let rm = eom::segment_rotations(&plus(&q, &u, -h));
        for k in 0..eom::N_SEGMENTS {
            let mut om = [[0.0; 3]; 3];
            for a in 0..3 {
                for b in 0..3 {
                    om[a][b] = (0..3).map(|c| (rp[k][a][c] - rm[k][a][c]) / (2.0 * h) * r[k][b][c]).sum();
                }
            }
            let fd = [om[2][1], om[0][2], om[1][0]];
            for i in 0..3 {
                let wi: f64 = (0..NQ).map(|j| w[k][i][j] * u[j]).sum();
                assert!((wi - fd[i]).abs() < 1e-7, "segment {k} omega {i}: {wi} vs {}", fd[i]);
            }
        }
    }
}

#[test]
fn swing_sole_angle_gradient() {
    let mut rng = Lcg(13);
    let h = 1e-6;
    for _ in 0..50 {
        let (mut q, _) = rng.state();
        q[3] = rng.range(-0.5, 0.5);
        q[7] = rng.range(-1.0, 1.0);
        let (d, g) = eom::swing_sole_angle(&q);
        let s = Skeleton::default();
        let pos = s.points(&q);
        let (heel, toe) = (pos[eom::SWING_HEEL], pos[eom::SWING_TOE]);
        let len = ((0..3).map(|i| (toe[i] - heel[i]).powi(2)).sum::<f64>()).sqrt();
        assert!((d.sin() - (toe[2] - heel[2]) / len).abs() < 1e-12);
        for j in 0..NQ {
            let fd =
                (eom::swing_sole_angle(&plus(&q, &unit(j, h), 1.0)).0 - eom::swing_sole_angle(&plus(&q, &unit(j, h), -1.0)).0) / (2.0 * h);
            assert!((g[j] - fd).abs() < 1e-8);
        }
    }
}

/// Energy is conserved to 1e-6 (relative) over 1 s with gravity only, from a non-trivial state
/// (the 14 % state plus pelvic-list and HAT speeds, so the 3-D terms are exercised).
#[test]
fn energy_is_conserved_without_damping_contact_or_muscles() {
    let s = Skeleton::conservative();
    let mut x = initial_state_14pct();
    x[NQ + 3] = 1.0;
    x[NQ + 4] = -0.5;
    x[3] = 0.1;
    let (_, _, e0) = s.energy(&x);
    let ode = SkeletonOde::new(SkeletonRhs::new(&s, [0.0; NQ]));
    let opts = OdeOptions { method: OdeMethod::Dop853, rtol: 1e-11, atol: 1e-11, max_steps: 1_000_000 };
    let mut worst: f64 = 0.0;
    let mut t = 0.0;
    let (_, v0, _) = s.energy(&x);
    for _ in 0..20 {
        integrate(&ode, t, t + 0.05, &mut x, &opts).unwrap();
        t += 0.05;
        let (_, _, e) = s.energy(&x);
        worst = worst.max(((e - e0) / e0.abs()).abs());
    }
    let (tk, v, _) = s.energy(&x);
    // it moved: a lot of potential energy became kinetic
    assert!(tk > 50.0 && v < v0 - 50.0, "T = {tk}, V = {v} (V0 = {v0})");
    eprintln!("energy: worst relative error {worst:e} over 1 s, T = {tk:.1} J at the end");
    assert!(worst < 1e-6, "relative energy error {worst:e}");
}

fn run_locked(s: &Skeleton, x: &mut [f64; NX], free: &[usize], t1: f64, each: f64, mut f: impl FnMut(&[f64; NX])) {
    let mut ode = SkeletonOde::new(SkeletonRhs::new(s, [0.0; NQ]));
    ode.rhs.locked = [true; NQ];
    for &i in free {
        ode.rhs.locked[i] = false;
    }
    let opts = OdeOptions { method: OdeMethod::Radau5, rtol: 1e-7, atol: 1e-9, max_steps: 200_000 };
    let mut t = 0.0;
    while t < t1 - 1e-12 {
        integrate(&ode, t, t + each, x, &opts).unwrap_or_else(|e| panic!("{e} / {:?}", ode.take_error()));
        t += each;
        f(x);
    }
}

/// Passive drop test of the swing knee: thigh held horizontal (hip flexed 90°), shank released
/// horizontal. Gravity swings it down and through; the knee ligament stops it near its 137.5°
/// limit, where without it the shank would swing on to about 180°.
#[test]
fn passive_moments_stop_the_swing_knee_within_range() {
    let mut q = STANDING;
    q[5] = 0.0;
    q[6] = 0.0;
    q[7] = -FRAC_PI_2;
    let x0 = join(&q, &[0.0; NQ]);
    let mut with = Skeleton::default();
    with.elements.contact = false;
    let mut without = with.clone();
    without.elements.passive = false;
    let mut max_with: f64 = 0.0;
    let mut x = x0;
    run_locked(&with, &mut x, &[6, 7], 1.0, 0.01, |x| max_with = max_with.max(joint_angles(&split(x).0)[J_SW_KNEE]));
    let mut max_without: f64 = 0.0;
    let mut x = x0;
    run_locked(&without, &mut x, &[6, 7], 1.0, 0.01, |x| max_without = max_without.max(joint_angles(&split(x).0)[J_SW_KNEE]));
    let limit = PassiveMoment::knee_flexion().theta1;
    assert!(max_without > 2.9, "without ligaments the shank swings to {max_without}");
    assert!(max_with < limit + 0.3 && max_with > limit - 0.3, "knee flexion peaked at {max_with} rad (limit {limit})");
}

/// Passive drop test of the swing hip: the straight swing leg swung backward at 7 rad/s from
/// hanging; the hip-extension limit (−40°) stops it at about −52°, where gravity alone lets it
/// swing to about −98°.
#[test]
fn passive_moments_stop_the_swing_hip_extension() {
    let mut u = [0.0; NQ];
    u[5] = 7.0;
    u[6] = 7.0;
    u[7] = 7.0;
    let mut with = Skeleton::default();
    with.elements.contact = false;
    let mut without = with.clone();
    without.elements.passive = false;
    // q6..q8 free (the knee and ankle are not lockable by the mask: their angles are differences)
    let lowest = |s: &Skeleton| {
        let mut x = join(&STANDING, &u);
        let mut lo: f64 = 0.0;
        run_locked(s, &mut x, &[5, 6, 7], 0.6, 0.01, |x| lo = lo.min(joint_angles(&split(x).0)[J_SW_HIP]));
        lo
    };
    let (lo_with, lo_without) = (lowest(&with), lowest(&without));
    eprintln!("hip extension: {lo_with} with, {lo_without} without ligaments");
    let limit = PassiveMoment::hip_flexion().theta2;
    assert!(lo_without < -1.5, "without ligaments the hip extends to {lo_without}");
    assert!(lo_with < limit + 0.1 && lo_with > limit - 0.35, "hip flexion reached {lo_with} (limit {limit})");
}

/// Heels sink a few mm at most under body weight: standing with all joints held, the body pivots
/// about the pinned toe onto both heels (about 0.7 of the weight) and settles.
#[test]
fn heels_sink_a_few_mm_under_body_weight() {
    let s = Skeleton::default();
    let mut x = join(&STANDING, &[0.0; NQ]);
    let mut deepest: f64 = 0.0;
    run_locked(&s, &mut x, &[0], 10.0, 0.01, |x| {
        let (a, b) = s.heel_heights(&split(x).0);
        deepest = deepest.min(a.min(b));
    });
    let (st, sw) = s.heel_heights(&split(&x).0);
    eprintln!("heels settle at {st}, {sw}; deepest {deepest}");
    assert!(deepest > -0.006, "deepest {deepest}");
    // static: the two heels carry W * 0.15/0.21 - a little (COM of the feet), about 1.8 mm each
    assert!(st < -0.001 && st > -0.003, "settled heel height {st}");
    // and the full body weight on one heel would sink 745.6 N / 1.5e5 N/m = 5 mm
    let e = s.evaluate_locked(&x, &[0.0; NQ], &[true; NQ]).unwrap();
    let fz = e.loads.stance_heel_force[2] + e.loads.swing_heel_force[2] + e.toe_force[2];
    assert!((fz - total_mass(&s.p) * s.p.g).abs() < 1e-6, "vertical forces {fz}");
}

#[test]
fn reaction_forces_balance() {
    let s = Skeleton::default();
    let x = initial_state_14pct();
    let e = s.evaluate(&x, &[0.0; NQ]).unwrap();
    let (q, u) = split(&x);
    // Newton on the stance shank: ankle + knee forces = m (a + g n3)
    let jac = eom::point_jacobians(&s.p, &q);
    let bias = eom::point_accel_bias(&s.p, &q, &u);
    let k = eom::COM_ST_SHANK;
    for i in 0..3 {
        let a: f64 = (0..NQ).map(|j| jac[k][i][j] * e.udot[j]).sum::<f64>() + bias[k][i];
        let net = s.p.st_shank_m * (a + if i == 2 { s.p.g } else { 0.0 });
        let sum = e.ankle_force_on_shank[i] + e.knee_force_on_shank[i];
        assert!((net - sum).abs() < 1e-9 * (1.0 + net.abs()), "{i}: {net} vs {sum}");
    }
    // held still, the thigh presses down on the shank with the weight of everything above it
    let xs = join(&STANDING, &[0.0; NQ]);
    let e = s.evaluate_locked(&xs, &[0.0; NQ], &[true; NQ]).unwrap();
    let p = &s.p;
    let upper = p.st_thigh_m + p.hat_m + p.sw_thigh_m + p.sw_shank_m + p.sw_foot_m;
    assert!((e.knee_force_on_shank[2] + upper * p.g).abs() < 1e-9);
    assert!((e.ankle_force_on_shank[2] - (upper + p.st_shank_m) * p.g).abs() < 1e-9);
}

#[test]
fn joint_moment_map_does_virtual_work() {
    let mut rng = Lcg(17);
    for _ in 0..10 {
        let (_, u) = rng.state();
        let m: [f64; N_JOINTS] = std::array::from_fn(|_| rng.range(-50.0, 50.0));
        let qf = joint_moments_to_generalized(&m);
        let w = joint_rates(&u);
        let p1: f64 = qf.iter().zip(&u).map(|(a, b)| a * b).sum();
        let p2: f64 = m.iter().zip(&w).map(|(a, b)| a * b).sum();
        assert!((p1 - p2).abs() < 1e-10);
    }
    let th = [0.1, 0.3, 0.2, 0.0, -0.4, 0.5, -0.1];
    let q = q_from_joint_angles(0.05, 0.0, 1.4, &th);
    let back = joint_angles(&q);
    for j in [J_ST_ANKLE, J_ST_KNEE, J_SW_HIP, J_SW_KNEE, J_SW_ANKLE] {
        assert!((back[j] - th[j]).abs() < 1e-15);
    }
}

#[test]
fn passive_moment_parameters() {
    // small within the nominal range, large and restoring beyond it
    for (pm, lo, hi) in [
        (PassiveMoment::hip_flexion(), -0.6981, 1.81),
        (PassiveMoment::knee_flexion(), -0.13, 2.40),
        (PassiveMoment::ankle_dorsiflexion(), -0.74, 0.52),
        (PassiveMoment::hip_abduction(), -0.5, 0.5),
    ] {
        assert!(pm.elastic(0.0).abs() < 0.1, "{pm:?}: {}", pm.elastic(0.0));
        assert!(pm.elastic(lo - 0.4) > 5.0 && pm.elastic(hi + 0.4) < -5.0, "{pm:?}");
    }
    // AP1999 in their own form at the hip: k1 e^(k2(q-θ2)) + k3 e^(k4(q-θ1))
    let ap = |q: f64| -2.44 * (5.05 * (q - 1.81)).exp() + 1.51 * (-21.88 * (q + 0.6981)).exp();
    for q in [-0.8, -0.3, 0.0, 0.5, 1.9] {
        assert!((PassiveMoment::hip_flexion().elastic(q) - ap(q)).abs() < 1e-12);
    }
    // knee: theirs is extension positive
    let apk = |q: f64| -6.09 * (33.94 * (q - 0.13)).exp() + 11.03 * (-11.33 * (q + 2.40)).exp();
    for th in [-0.2, 0.0, 1.0, 2.5] {
        assert!((PassiveMoment::knee_flexion().elastic(th) + apk(-th)).abs() < 1e-9);
    }
    // the Audu hip set, as quoted, is 4.6 N m at 0 (why it is not used)
    assert!((PassiveMoment::audu1985_hip().elastic(0.0) - 4.6).abs() < 0.1);
}

#[test]
fn bad_states_are_descriptive_errors() {
    let s = Skeleton::default();
    let mut x = join(&STANDING, &[0.0; NQ]);
    x[9] = f64::NAN;
    let e = s.derivatives(&x, &[0.0; NQ]).unwrap_err();
    assert!(e.to_string().contains("not finite"), "{e}");
    let mut x = join(&STANDING, &[0.0; NQ]);
    x[0] = -0.35; // heel 0.21 sin(0.35) = 7 cm below ground
    let e = s.derivatives(&x, &[0.0; NQ]).unwrap_err();
    assert!(matches!(e, GaitError::HeelTooDeep { heel: "stance", .. }), "{e}");
    assert!(e.to_string().contains("mm below the ground"), "{e}");
    let x = join(&STANDING, &[0.0; NQ]);
    let mut qe = [0.0; NQ];
    qe[2] = f64::INFINITY;
    assert!(s.derivatives(&x, &qe).is_err());
}

#[test]
fn heel_strikes_of_the_grf_file() {
    let text = std::fs::read_to_string(data("opensim_subject01_walk_grf.mot")).expect("data/ of the repository");
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter_map(|l| l.split_whitespace().map(str::parse::<f64>).collect::<Result<Vec<_>, _>>().ok())
        .filter(|r| r.len() == 19)
        .collect();
    let strikes: Vec<f64> = rows.windows(2).filter(|w| w[0][2] <= 20.0 && w[1][2] > 20.0).map(|w| w[1][0]).collect();
    assert_eq!(strikes, RIGHT_HEEL_STRIKES.to_vec());
    let left_off: Vec<f64> = rows.windows(2).filter(|w| w[0][8] > 20.0 && w[1][8] <= 20.0).map(|w| w[1][0]).collect();
    let frac = (left_off[0] - strikes[0]) / (strikes[1] - strikes[0]);
    assert!((frac - START_FRACTION).abs() < 0.01, "left toe-off at {frac}");
}

#[test]
fn initial_state_matches_the_reference_kinematics() {
    let s = Skeleton::default();
    let x = initial_state_14pct();
    let (q, u) = split(&x);
    let th = joint_angles(&q);
    // REFERENCE-DATA §3 at 14 %: hip 14.3, knee 22.2, ankle 1.5 deg (right leg)
    for (j, want) in [(J_ST_HIP, 14.3), (J_ST_KNEE, 22.2), (J_ST_ANKLE, 1.5)] {
        assert!((th[j].to_degrees() - want).abs() < 0.5, "{}: {}", JOINT_NAMES[j], th[j].to_degrees());
    }
    let (st, sw) = s.heel_heights(&q);
    let toe = s.points(&q)[eom::SWING_TOE][2];
    eprintln!("14 %: q = {q:?}\n u = {u:?}\n heels {st} {sw}, swing toe {toe}");
    // the stance heel on the ground (reference::turn), the swing foot lifted; the swing toe,
    // which left the ground at 13.8 %, is 5.2 cm up with this model's segment lengths
    assert!((0.0..1e-12).contains(&st), "stance heel {st}");
    assert!(sw > 0.0, "swing heel {sw}");
    assert!(toe > 0.0 && toe < 0.06, "swing toe just after toe-off {toe}");
    // finite speeds, a plausible forward rotation of the stance shank
    assert!(u.iter().all(|v| v.is_finite() && v.abs() < 15.0));
    s.derivatives(&x, &[0.0; NQ]).unwrap();
}

/// The generated kinematics agree with the independent hand-written one of `gait::muscles`
/// (same chain and conventions, written separately).
#[test]
fn generated_kinematics_agree_with_the_muscle_geometry() {
    use crate::gait::muscles::{Frame, SegmentLengths, SegmentPoses};
    let s = Skeleton::default();
    let len = SegmentLengths::winter();
    assert_eq!(len.toe, [s.p.st_foot_toe_x, s.p.st_foot_toe_z]);
    assert_eq!((len.shank, len.thigh, len.pelvis_width), (s.p.st_shank_len, s.p.st_thigh_len, s.p.hip_width));
    let mut rng = Lcg(21);
    for _ in 0..20 {
        let (q, _) = rng.state();
        let poses = SegmentPoses::from_q(&q, &len);
        let r = eom::segment_rotations(&q);
        let w = eom::segment_angular_jacobians(&q);
        let pos = s.points(&q);
        let pairs = [
            (Frame::StanceFoot, eom::ST_FOOT, eom::STANCE_ANKLE),
            (Frame::StanceShank, eom::ST_SHANK, eom::STANCE_KNEE),
            (Frame::StanceThigh, eom::ST_THIGH, eom::STANCE_HIP),
            (Frame::StancePelvis, eom::HAT, eom::STANCE_HIP),
            (Frame::SwingPelvis, eom::HAT, eom::SWING_HIP),
            (Frame::SwingThigh, eom::SW_THIGH, eom::SWING_HIP),
            (Frame::SwingShank, eom::SW_SHANK, eom::SWING_KNEE),
            (Frame::SwingFoot, eom::SW_FOOT, eom::SWING_ANKLE),
        ];
        for (f, seg, point) in pairs {
            let k = f as usize;
            for a in 0..3 {
                assert!((poses.origin[k][a] - pos[point][a]).abs() < 1e-12, "{f:?} origin");
                for b in 0..3 {
                    assert!((poses.rot[k][a][b] - r[seg][a][b]).abs() < 1e-12, "{f:?} rotation");
                }
                for j in 0..NQ {
                    assert!((poses.omega_partial[k][j][a] - w[seg][a][j]).abs() < 1e-12, "{f:?} omega partial");
                }
            }
        }
    }
}

/// The whole model with passive moments and contact (no muscles) runs from the 14 % state: it
/// falls, the stance heel holds the body up through the foot, and nothing errors. Both the
/// explicit and the implicit solver get through (the friction smoothing keeps it well posed).
#[test]
fn passive_model_runs_from_14_percent_with_contact() {
    let s = Skeleton::default();
    for method in [OdeMethod::Dopri5, OdeMethod::Radau5] {
        let mut x = initial_state_14pct();
        let ode = SkeletonOde::new(SkeletonRhs::new(&s, [0.0; NQ]));
        let opts = OdeOptions { method, rtol: 1e-6, atol: 1e-8, max_steps: 200_000 };
        let mut t = 0.0;
        let mut deepest: f64 = 0.0;
        let mut steps = 0;
        let started = std::time::Instant::now();
        while t < 0.3 - 1e-12 {
            let st = integrate(&ode, t, t + 0.01, &mut x, &opts)
                .unwrap_or_else(|e| panic!("{method:?} at t = {t}: {e} / {:?}", ode.take_error()));
            steps += st.accepted + st.rejected;
            t += 0.01;
            let (a, b) = s.heel_heights(&split(&x).0);
            deepest = deepest.min(a.min(b));
        }
        eprintln!("{method:?}: 0.3 s in {steps} steps, {:?}; deepest heel {deepest:.4} m", started.elapsed());
        assert!(deepest > -0.02, "{method:?}: a heel went {deepest} m deep");
    }
}

/// The chapter's soft constraints, term by term: heel spring and damper, swing-heel friction
/// against sliding (0.5 |F_normal|), and the flat-foot spring turning the toe up.
#[test]
fn soft_contact_forces_follow_the_chapter() {
    let s = Skeleton::default();
    let c = s.contact;
    let mut q = STANDING;
    q[3] = -0.02; // swing side down: the swing heel goes below the ground
    q[7] = 0.01; // swing toe down: δ < 0
    let mut u = [0.0; NQ];
    u[5] = -0.2; // swing leg swinging forward: the heel slides forward
    u[6] = -0.2;
    u[7] = -0.2;
    let l = s.loads(&q, &u).unwrap();
    let v = s.point_velocity(&q, &u, eom::SWING_HEEL);
    assert!(l.swing_heel_z < 0.0 && l.swing_sole_angle < 0.0 && v[0] > 0.05, "{l:?} {v:?}");
    let fz = -c.k_heel * l.swing_heel_z - c.c_heel * v[2];
    assert!((l.swing_heel_force[2] - fz).abs() < 1e-9 * fz.abs());
    let fx = -c.mu * fz.abs() * (v[0] / c.v_slip).tanh();
    assert!((l.swing_heel_force[0] - fx).abs() < 1e-9 * fz.abs() && fx < -0.49 * fz.abs());
    assert_eq!(l.swing_heel_force[1], 0.0);
    // flat-foot torque: positive (toe up) for δ < 0, and its generalized force raises δ
    let (d, g) = eom::swing_sole_angle(&q);
    let ddot: f64 = g.iter().zip(&u).map(|(a, b)| a * b).sum();
    assert!((l.flat_foot_torque - (-c.k_flat * d - c.c_flat * ddot)).abs() < 1e-9);
    assert!(l.flat_foot_torque > 0.0);
    // stance heel above the ground here: no force
    assert_eq!(l.stance_heel_force, [0.0; 3]);
    // with the swing heel above ground nothing acts on the swing foot
    let mut q2 = q;
    q2[3] = 0.02;
    let l2 = s.loads(&q2, &u).unwrap();
    assert_eq!((l2.swing_heel_force, l2.flat_foot_torque), ([0.0; 3], 0.0));
    // the generalized forces are J^T F + T dδ/dq (+ passive)
    let mut s_nopass = s.clone();
    s_nopass.elements.passive = false;
    let l3 = s_nopass.loads(&q, &u).unwrap();
    let jac = eom::point_jacobians(&s.p, &q);
    for j in 0..NQ {
        let want: f64 = (0..3).map(|i| jac[eom::SWING_HEEL][i][j] * l3.swing_heel_force[i]).sum::<f64>() + l3.flat_foot_torque * g[j];
        assert!((l3.q_loads[j] - want).abs() < 1e-9 * (1.0 + want.abs()));
    }
}

#[test]
fn tibia_frame_components() {
    let s = Skeleton::default();
    let x = initial_state_14pct();
    let (q, _) = split(&x);
    let pos = s.points(&q);
    let d: [f64; 3] = [0, 1, 2].map(|i| pos[eom::STANCE_ANKLE][i] - pos[eom::STANCE_KNEE][i]);
    let local = s.in_segment_frame(&q, eom::ST_SHANK, &d);
    assert!((local[0] - s.p.st_shank_len).abs() < 1e-12 && local[1].abs() < 1e-12 && local[2].abs() < 1e-12);
    // standing and held: the thigh pushes the tibia distally (+s1) with the upper body's weight
    let e = s.evaluate_locked(&join(&STANDING, &[0.0; NQ]), &[0.0; NQ], &[true; NQ]).unwrap();
    let f = s.in_segment_frame(&STANDING, eom::ST_SHANK, &e.knee_force_on_shank);
    assert!(f[0] > 600.0 && f[1].abs() < 1e-9 && f[2].abs() < 1e-9, "{f:?}");
}

/// Inverse dynamics round trip: `accelerations(x, generalized_forces_required(x, a)) == a`, and
/// the other way round, on states about the start with both heels in or out of the ground.
#[test]
fn inverse_dynamics_round_trip() {
    let s = Skeleton::default();
    let x0 = initial_state_14pct();
    let mut rng = Lcg(7);
    for k in 0..30 {
        let mut x = x0;
        for i in 0..NX {
            x[i] += if i < NQ { rng.range(-0.05, 0.05) } else { rng.range(-1.0, 1.0) };
        }
        if k % 3 == 0 {
            for i in [0, 1, 2, 4, 5, 6, 7] {
                x[i] -= 0.02; // stance heel 4 mm in the ground: contact loads in play
            }
        }
        let a: [f64; NQ] = std::array::from_fn(|_| rng.range(-20.0, 20.0));
        let qe = s.generalized_forces_required(&x, &a).unwrap();
        let back = s.accelerations(&x, &qe).unwrap();
        for i in 0..NQ {
            assert!((back[i] - a[i]).abs() < 1e-9 * (1.0 + a[i].abs()), "udot{}: {} vs {}", i + 1, back[i], a[i]);
        }
        let q2: [f64; NQ] = std::array::from_fn(|_| rng.range(-200.0, 200.0));
        let udot = s.accelerations(&x, &q2).unwrap();
        let q_back = s.generalized_forces_required(&x, &udot).unwrap();
        for i in 0..NQ {
            assert!((q_back[i] - q2[i]).abs() < 1e-8 * (1.0 + q2[i].abs()), "Q{}: {} vs {}", i + 1, q_back[i], q2[i]);
        }
    }
    // bad input is an error, not a panic
    assert!(s.generalized_forces_required(&x0, &[f64::NAN; NQ]).is_err());
}

/// Riener & Edrich's ankle moment at the points its documentation names (closed forms of the fit): with the knee
/// straight, e^2.1016 - 1.792 plantarflexing at 0 deg and zero where e^(2.1016 + 0.0843 a) = 1.792 (about 18 deg
/// plantarflexion, the first exponential there being 1e-2 N m); the knee flexed moves the rest towards neutral.
#[test]
fn riener_edrich_ankle_at_its_landmarks() {
    let d = |deg: f64| deg.to_radians();
    let at0 = riener_edrich_1999_ankle(0.0, 0.0);
    assert!((at0 - ((-7.9763f64).exp() - 2.1016f64.exp() + 1.792)).abs() < 1e-12, "{at0}");
    assert!((at0 + 6.39).abs() < 0.01, "{at0}");
    let rest = |knee_deg: f64| -> f64 {
        // the dorsiflexion angle where the moment is zero, by bisection on [-40, 20] deg (monotone in the angle)
        let (mut lo, mut hi) = (d(-40.0), d(20.0));
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if riener_edrich_1999_ankle(mid, d(knee_deg)) > 0.0 {
                lo = mid
            } else {
                hi = mid
            }
        }
        (0.5 * (lo + hi)).to_degrees()
    };
    let straight = (1.792f64.ln() - 2.1016) / 0.0843; // the second exponential alone: -18.0 deg
    assert!((rest(0.0) - straight).abs() < 0.3, "{} vs {straight}", rest(0.0));
    let flexed = rest(60.0);
    assert!((-7.0..-4.0).contains(&flexed) && flexed > rest(0.0) + 10.0, "{flexed}");
    // plantarflexing wherever the foot is above its rest, and more so with the knee straighter
    for a in [-10.0, 0.0, 10.0] {
        assert!(riener_edrich_1999_ankle(d(a), d(5.0)) < riener_edrich_1999_ankle(d(a), d(40.0)));
    }
}

/// The swing ankle takes Riener & Edrich's moment (with the chapter's damping) by default, and the chapter's
/// single-joint moment with `SwingAnklePassive::Chapter`; every other joint is the chapter's either way.
#[test]
fn the_swing_ankle_passive_moment_follows_its_choice() {
    let mut rng = Lcg(11);
    assert_eq!(Skeleton::default().swing_ankle_passive, SwingAnklePassive::RienerEdrich1999);
    // the ground left out, so that any pose is valid
    let elements = Elements { passive: true, contact: false };
    let re = Skeleton { elements, ..Skeleton::default() };
    let chapter = Skeleton { swing_ankle_passive: SwingAnklePassive::Chapter, ..re.clone() };
    for _ in 0..20 {
        let (q, u): ([f64; NQ], [f64; NQ]) =
            (std::array::from_fn(|i| STANDING[i] + rng.range(-0.5, 0.5)), std::array::from_fn(|_| rng.range(-3.0, 3.0)));
        let (a, b) = (chapter.loads(&q, &u).unwrap(), re.loads(&q, &u).unwrap());
        let (th, w) = (joint_angles(&q), joint_rates(&u));
        for j in 0..N_JOINTS {
            let want_chapter = chapter.passive[j].moment(th[j], w[j]);
            assert_eq!(a.passive[j], want_chapter, "joint {j}");
            let want = if j == J_SW_ANKLE { riener_edrich_1999_ankle(th[j], th[J_SW_KNEE]) - PASSIVE_DAMPING * w[j] } else { want_chapter };
            assert_eq!(b.passive[j], want, "joint {j}");
        }
    }
}
