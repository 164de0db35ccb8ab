//! Tests of the OpenSim sets' model (the agreement with OpenSim itself is tests/test_opensim_curves.py).

use super::*;

fn thelen() -> OpenSimMuscle {
    OpenSimMuscle::new(OpenSimParams::new(CurveSet::Thelen2003)).unwrap()
}

fn at_rest(m: &OpenSimMuscle, dl: f64) -> MuscleInputs {
    let p = m.params();
    MuscleInputs { u: 0.5, l_mt: p.l0 * p.alpha0.cos() + p.l_ts + dl, v_mt: 0.0 }
}

/// At rest the initial state is the static force balance, and integrating keeps it.
#[test]
fn the_isometric_equilibrium_balances_and_holds() {
    let m = thelen();
    for &(a, dl) in &[(0.5, 0.0), (1.0, 0.004), (0.0, -0.003), (0.2, 0.01)] {
        let i = MuscleInputs { u: a, ..at_rest(&m, dl) };
        let s = m.equilibrium(a, &i).unwrap();
        let o = m.outputs(&s, &i).unwrap();
        let am = a.max(0.01);
        let Curves::Thelen(t) = &m.curves else { unreachable!() };
        let ln = o.l_m / m.params().l0;
        let balance = (am * t.active(ln).0 + t.passive(ln).0) * o.alpha.cos() - o.f_t_norm;
        assert!(balance.abs() < 1e-12, "a {a} dl {dl}: {balance}");
        assert!(o.v_m.abs() < 1e-10, "{}", o.v_m);
        let mut s1 = s;
        m.advance(&mut s1, None, 0.0, 0.01, &StepInputs::held(i)).unwrap();
        let o1 = m.outputs(&s1, &i).unwrap();
        assert!((o1.f_t - o.f_t).abs() < 1e-9, "a {a}: {} vs {}", o1.f_t, o.f_t);
    }
}

/// The derivatives' dF_t/dt is the rate of the tendon force along a step.
#[test]
fn the_tendon_force_rate_is_its_time_derivative() {
    let m = thelen();
    let i = MuscleInputs { u: 0.8, v_mt: 0.03, ..at_rest(&m, 0.002) };
    let s = m.equilibrium(0.3, &i).unwrap();
    let d = m.derivatives(&s, &i).unwrap();
    // The tendon force along the state derivative and the path, central differences.
    let h = 1e-7;
    let f = |tau: f64| {
        let st = MuscleState { l_m: s.l_m + tau * d.dl_m, l_mt: f64::NAN, ..s };
        m.conform(&st, i.l_mt + tau * i.v_mt).unwrap().f_t
    };
    let num = (f(h) - f(-h)) / (2.0 * h);
    assert!((num - d.df_t).abs() < 1e-6 * d.df_t.abs().max(1.0), "{num} vs {}", d.df_t);
}

/// Thelen's activation: rises with tau_act (0.5 + 1.5 a), falls with tau_deact/(0.5 + 1.5 a),
/// and the excitation is taken at least minimum_activation.
#[test]
fn thelen_activation_dynamics() {
    let m = thelen();
    let act = m.act;
    assert!((act.rate(1.0, 0.2) - 0.8 / (0.015 * 0.8)).abs() < 1e-12);
    assert!((act.rate(0.1, 0.6) + 0.5 / (0.05 / 1.4)).abs() < 1e-12);
    assert_eq!(act.rate(0.0, 0.01), 0.0);
    assert_eq!(act.rate(0.0, 0.0), 0.0);
}

#[test]
fn bad_parameters_are_refused_with_their_names() {
    let bad = |f: fn(&mut OpenSimParams)| {
        let mut p = OpenSimParams::new(CurveSet::Thelen2003);
        f(&mut p);
        match OpenSimMuscle::new(p) {
            Err(MuscleError::InvalidParameter { name, .. }) => name,
            other => panic!("{other:?}"),
        }
    };
    assert_eq!(bad(|p| p.minimum_activation = 0.005), "minimum_activation");
    assert_eq!(bad(|p| p.thelen.flen = 1.0), "Flen");
    assert_eq!(bad(|p| p.thelen.fv_linear_extrap_threshold = 0.5), "fv_linear_extrap_threshold");
    assert_eq!(bad(|p| p.thelen.fmax_tendon_strain = 0.0), "FmaxTendonStrain");
    assert_eq!(bad(|p| p.maximum_pennation_angle = 0.4), "maximum_pennation_angle");
}

/// A path too short for a taut tendon leaves the fibre at its shortest and the tendon slack.
#[test]
fn a_short_path_leaves_the_tendon_slack() {
    let m = thelen();
    let p = m.params().clone();
    let i = MuscleInputs { u: 0.5, l_mt: p.l_ts + 0.001, v_mt: 0.0 };
    let s = m.equilibrium(0.5, &i).unwrap();
    let o = m.outputs(&s, &i).unwrap();
    assert_eq!(o.f_t, 0.0);
    assert!((o.l_m - m.min_fibre_length()).abs() < 1e-15);
    let mut s1 = s;
    m.advance(&mut s1, None, 0.0, 0.01, &StepInputs::held(i)).unwrap();
    assert_eq!(m.outputs(&s1, &i).unwrap().f_t, 0.0);
}

/// The Millard benchmark path at `h` steps with its acceleration given, u = a: F_t at the step ends and how
/// many steps `choose_method` put on each method.
fn millard_run(m: &OpenSimMuscle, a: f64, h: f64) -> (Vec<f64>, usize) {
    let p = m.params().clone();
    let path = |t: f64| crate::muscle::millard2013::path(p.l0, p.alpha0, p.l_ts, t);
    let (l, v, _) = path(0.0);
    let mut s = m.equilibrium(a, &MuscleInputs { u: a, l_mt: l, v_mt: v }).unwrap();
    let n = (1.0 / h).round() as usize;
    let (mut f, mut ros3) = (Vec::with_capacity(n), 0);
    for k in 0..n {
        let t = k as f64 * h;
        let (l, v, acc) = path(t);
        let i = MuscleInputs { u: a, l_mt: l, v_mt: v };
        let y = m.check_state(&s).unwrap();
        ros3 += (m.choose_method(&i, y, h).0 == OdeMethod::Ros3) as usize;
        m.advance(&mut s, None, t, h, &StepInputs::with_rates(i, InputRates { du: 0.0, a_mt: acc })).unwrap();
        f.push(s.f_t);
    }
    (f, ros3)
}

/// Issue 11: the stiff steps (most of them at a = 0 and 5 ms) run Ros3 down to rtol 1e-6 (Dormand-Prince below, with its
/// steps cut at the kinks), and the error against a tight reference over the same steps (rtol 1e-9, Dormand-Prince)
/// falls with rtol and stays within 30 rtol (in N).
#[test]
fn the_stiff_steps_run_ros3_within_their_tolerance() {
    let with_rtol =
        |rtol: f64| OpenSimMuscle::new(OpenSimParams { rtol, atol: rtol * 1e-2, ..OpenSimParams::new(CurveSet::Thelen2003) }).unwrap();
    let h = 5e-3;
    let (f_ref, ros3_ref) = millard_run(&with_rtol(1e-9), 0.0, h);
    assert_eq!(ros3_ref, 0);
    let mut last = f64::INFINITY;
    for rtol in [1e-4, 1e-5, 1e-6, 1e-7] {
        let (f, ros3) = millard_run(&with_rtol(rtol), 0.0, h);
        let err = f.iter().zip(&f_ref).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        eprintln!("rtol {rtol:e}: {ros3} of {} steps on Ros3, max |F_t error| {err:e} N", f.len());
        if rtol >= super::THELEN_ROS3_DOWN_TO {
            assert!(2 * ros3 > f.len(), "rtol {rtol}: only {ros3} of {} steps on Ros3", f.len());
        } else {
            assert_eq!(ros3, 0, "rtol {rtol}");
        }
        assert!(err < 30.0 * rtol && err < last, "rtol {rtol}: error {err} N");
        last = err;
    }
}

/// The second rates make the inputs the Taylor polynomial of a cubic path and a quadratic excitation (exact for
/// them), zero second rates give the first-order inputs bit for bit, and non-finite ones are refused.
#[test]
fn second_rates_extrapolate_a_cubic_path_exactly() {
    let (l0, v, acc, j) = (0.21, 0.03, -0.4, 2.5);
    let (u0, du, d2u) = (0.3, 1.5, -8.0);
    let start = MuscleInputs { u: u0, l_mt: l0, v_mt: v };
    let rates = InputRates { du, a_mt: acc };
    let second = SecondRates { d2u, j_mt: j };
    for &tau in &[0.0, 1e-3, 7e-3, 0.02] {
        let i = second.at(&start, &rates, tau);
        let l = l0 + v * tau + acc * tau * tau / 2.0 + j * tau.powi(3) / 6.0;
        let dl = v + acc * tau + j * tau * tau / 2.0;
        let u = (u0 + du * tau + d2u * tau * tau / 2.0).clamp(0.0, 1.0);
        assert!((i.l_mt - l).abs() < 1e-16 && (i.v_mt - dl).abs() < 1e-16 && (i.u - u).abs() < 1e-15, "{tau}: {i:?}");
    }
    // clamped to [0, 1]
    assert_eq!(SecondRates { d2u: 1e6, j_mt: 0.0 }.at(&start, &rates, 0.01).u, 1.0);
    assert_eq!(SecondRates::default().at(&start, &rates, 0.004), start.at(&rates, 0.004));
    let m = thelen();
    let i = MuscleInputs { u: 0.5, v_mt: 0.02, ..at_rest(&m, 0.001) };
    let s = m.equilibrium(0.5, &i).unwrap();
    // (zero second rates are the first-order step: the inputs' equality above is what makes that so)
    let (mut s1, mut s2) = (s, s);
    let o1 = m.advance(&mut s1, None, 0.0, 5e-3, &StepInputs::with_rates(i, rates)).unwrap();
    // the outputs of the step are those of the state at the step's end inputs (up to the last bit of l_m/l0)
    let o = m.outputs(&s1, &i.at(&rates, 5e-3)).unwrap();
    assert!((o.f_t - o1.f_t).abs() < 1e-14 && (o.alpha - o1.alpha).abs() < 1e-14, "{o:?} {o1:?}");
    let bad = SecondRates { d2u: 0.0, j_mt: f64::NAN };
    assert!(matches!(
        m.advance(&mut s2, None, 0.0, 5e-3, &StepInputs { start: i, rates, second: bad }),
        Err(MuscleError::InvalidInput { name: "j_mt", .. })
    ));
    assert_eq!(s2, s);
}

/// Thelen2003's analytic Jacobian and ∂f/∂t against central differences of the right-hand side itself, over
/// activations (at, inside and above the floor), fibre lengths (short, optimal, stretched: the passive curve on),
/// concentric and eccentric velocities and an activation rising or falling.
#[test]
fn the_thelen_jacobian_matches_finite_differences() {
    let m = thelen();
    let p = m.params().clone();
    let mut checked = 0;
    for &(a, u) in &[(0.0f64, 0.0), (0.3, 0.8), (0.6, 0.2), (1.0, 1.0)] {
        for &dl in &[-0.004, 0.0, 0.006] {
            for &v_mt in &[-0.05, 0.0, 0.04] {
                let i = MuscleInputs { u, v_mt, ..at_rest(&m, dl) };
                let s = m.equilibrium(a.max(0.2), &MuscleInputs { v_mt: 0.0, ..i }).unwrap();
                let ln = s.l_m / p.l0 * 1.01;
                let du = 3.0;
                let (j, ft) = m.thelen_jacobian(&i, du, a, ln).unwrap();
                let f = |a: f64, ln: f64, tau: f64| {
                    let e = m.eval(u + du * tau, i.l_mt + v_mt * tau, v_mt, a, ln);
                    [e.da, e.dl]
                };
                let h = 1e-7;
                let col = |g: &dyn Fn(f64) -> [f64; 2]| {
                    let (hi, lo) = (g(h), g(-h));
                    [(hi[0] - lo[0]) / (2.0 * h), (hi[1] - lo[1]) / (2.0 * h)]
                };
                let d_a = col(&|x| f(a + x, ln, 0.0));
                let d_ln = col(&|x| f(a, ln + x, 0.0));
                let d_t = col(&|x| f(a, ln, x));
                let scale = f(a, ln, 0.0)[1].abs().max(1.0);
                for (got, want, what) in [
                    (j[0][0], d_a[0], "da/da"),
                    (j[1][0], d_a[1], "dl/da"),
                    (j[0][1], d_ln[0], "da/dln"),
                    (j[1][1], d_ln[1], "dl/dln"),
                    (ft[0], d_t[0], "da/dt"),
                    (ft[1], d_t[1], "dl/dt"),
                ] {
                    // a = 0 and 1 sit on the activation clamp's kinks: the difference there is one-sided mixed
                    if (what.ends_with("/da") && (a == 0.0 || a == 1.0)) || !want.is_finite() {
                        continue;
                    }
                    assert!((got - want).abs() <= 1e-5 * want.abs() + 1e-6 * scale, "a {a} dl {dl} v {v_mt}: {what} {got} vs {want}");
                    checked += 1;
                }
            }
        }
    }
    assert!(checked >= 180, "{checked}");
}

/// Issue 11: the hinted step (the step size carried from one communication step to the next) keeps the error of the
/// whole-interval first trial against a tight reference over the same steps (10 ms, rtol 1e-9: the explicit steps,
/// and 1e-5: Ros3), and a run restarted from a saved (state, hint) pair repeats it bit for bit.
#[test]
fn the_hinted_steps_keep_the_tolerance_and_repeat() {
    let with_rtol =
        |rtol: f64| OpenSimMuscle::new(OpenSimParams { rtol, atol: rtol.min(1e-8), ..OpenSimParams::new(CurveSet::Thelen2003) }).unwrap();
    let h = 1e-2;
    let run = |m: &OpenSimMuscle, a: f64, hinted: bool, from: Option<(usize, MuscleState, f64)>| {
        let p = m.params().clone();
        let path = |t: f64| crate::muscle::millard2013::path(p.l0, p.alpha0, p.l_ts, t);
        let (l, v, _) = path(0.0);
        let (k0, mut s, mut hint) = from.unwrap_or((0, m.equilibrium(a, &MuscleInputs { u: a, l_mt: l, v_mt: v }).unwrap(), 0.0));
        let (mut f, mut saved) = (Vec::new(), None);
        for k in k0..100 {
            let t = k as f64 * h;
            let (l, v, acc) = path(t);
            let (i, r) = (MuscleInputs { u: a, l_mt: l, v_mt: v }, InputRates { du: 0.0, a_mt: acc });
            let second = SecondRates { d2u: 0.0, j_mt: -(2.0 * std::f64::consts::PI).powi(2) * v };
            let o = m.advance(&mut s, hinted.then_some(&mut hint), t, h, &StepInputs { start: i, rates: r, second });
            f.push(o.unwrap().f_t);
            if k == 49 {
                saved = Some((50, s, hint));
            }
        }
        (f, saved)
    };
    let reference = with_rtol(1e-12);
    for a in [0.0, 0.5, 1.0] {
        let (f_ref, _) = run(&reference, a, false, None);
        for rtol in [1e-5, 1e-9] {
            let m = with_rtol(rtol);
            let err = |f: &[f64]| f.iter().zip(&f_ref).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
            let ((plain, _), (hinted, saved)) = (run(&m, a, false, None), run(&m, a, true, None));
            let (e_plain, e_hint) = (err(&plain), err(&hinted));
            eprintln!("a = {a}, rtol {rtol:e}: max |F_t error| whole-interval trial {e_plain:e} N, hinted {e_hint:e} N");
            // (the Ros3 steps at 10 ms: their error is the kinks of the curves', ~1e-4 N at rtol 1e-5, see the README)
            assert!(e_hint < 2.0 * e_plain.max(100.0 * rtol), "a = {a}, rtol {rtol}: {e_hint} against {e_plain}");
            assert_eq!(run(&m, a, true, saved).0, hinted[50..]);
        }
    }
}

/// Issue 11: Ros3's error estimate does not see a kink of the curves inside a step (here the tendon going slack at
/// a = 0, t = 0.55 s, on 10 ms steps: before the halving 5.9-6.1e-5 N at rtol 1e-6 and 1e-7 alike); the steps whose
/// ends lie on different pieces are taken again in halves, and the error follows rtol. Below rtol 1e-6 the same
/// steps run Dormand-Prince, cut at the kinks: the error follows rtol too.
#[test]
fn ros3_steps_across_a_kink_keep_the_tolerance() {
    let with_rtol =
        |rtol: f64| OpenSimMuscle::new(OpenSimParams { rtol, atol: rtol.min(1e-8), ..OpenSimParams::new(CurveSet::Thelen2003) }).unwrap();
    let h = 1e-2;
    let run = |m: &OpenSimMuscle| {
        let p = m.params().clone();
        let path = |t: f64| crate::muscle::millard2013::path(p.l0, p.alpha0, p.l_ts, t);
        let (l, v, _) = path(0.0);
        let mut s = m.equilibrium(0.0, &MuscleInputs { u: 0.0, l_mt: l, v_mt: v }).unwrap();
        let (mut f, mut ros3, mut pieces) = (Vec::new(), 0, std::collections::BTreeSet::new());
        for k in 0..100 {
            let t = k as f64 * h;
            let (l, v, acc) = path(t);
            let i = MuscleInputs { u: 0.0, l_mt: l, v_mt: v };
            let (method, e0) = m.choose_method(&i, m.check_state(&s).unwrap(), h);
            ros3 += (method == OdeMethod::Ros3) as usize;
            pieces.insert(m.piece(&e0) & 3);
            let second = SecondRates { d2u: 0.0, j_mt: -(2.0 * std::f64::consts::PI).powi(2) * v };
            f.push(m.advance(&mut s, None, t, h, &StepInputs { start: i, rates: InputRates { du: 0.0, a_mt: acc }, second }).unwrap().f_t);
        }
        (f, ros3, pieces)
    };
    let (f_ref, _, _) = run(&with_rtol(1e-12));
    for rtol in [1e-5, 1e-6, 1e-7] {
        let (f, ros3, pieces) = run(&with_rtol(rtol));
        let err = f.iter().zip(&f_ref).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        eprintln!("rtol {rtol:e}: {ros3} of 100 steps on Ros3, tendon pieces {pieces:?}, max |F_t error| {err:e} N");
        // every step on Ros3 (max_rate h > 1) down to rtol 1e-6, none below, and the tendon both slack (0) and in its
        // toe (1) over the run
        let all_ros3 = rtol >= super::THELEN_ROS3_DOWN_TO;
        assert!(ros3 == if all_ros3 { 100 } else { 0 } && pieces.contains(&0) && pieces.contains(&1), "{ros3} {pieces:?}");
        assert!(err < 20.0 * rtol, "rtol {rtol}: {err} N");
    }
}
