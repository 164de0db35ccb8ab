use super::*;
use crate::muscle::curves::ForceVelocity;

fn params(contraction: Contraction) -> MuscleParams {
    MuscleParams { contraction, ..MuscleParams::default() }
}

fn muscle(contraction: Contraction) -> Muscle {
    Muscle::new(params(contraction)).unwrap()
}

/// Millard 2013 benchmark path ([`crate::muscle::millard2013::path`]) and its speed.
fn path(p: &MuscleParams, t: f64) -> (f64, f64) {
    let (l, v, _) = crate::muscle::millard2013::path(p.l0, p.alpha0, p.l_ts, t);
    (l, v)
}

fn iso_inputs(p: &MuscleParams, u: f64) -> MuscleInputs {
    MuscleInputs { u, l_mt: p.l0 * p.alpha0.cos() + p.l_ts, v_mt: 0.0 }
}

#[test]
fn defaults_follow_their_sources() {
    let p = MuscleParams::default();
    assert!((p.tau_act - 0.010957).abs() < 1e-6);
    assert!((p.tau_act / p.beta - 0.1 / 1.46).abs() < 1e-12); // 68.5 ms deactivation
    assert!((p.mass - 7.0667e-5).abs() < 1e-8);
    assert!((p.b_m - 0.5).abs() < 1e-12);
    let m = Muscle::new(p.clone()).unwrap();
    assert!((m.v0() - 0.2).abs() < 1e-15);
    assert!((m.fibre_width() - 0.01).abs() < 1e-15);
    // minimum fibre at cos(alpha) = 0.1
    let cos_min = (m.min_fibre_length().powi(2) - 0.01f64.powi(2)).sqrt() / m.min_fibre_length();
    assert!((cos_min - 0.1).abs() < 1e-12);
    assert!((m.min_path_length() - (p.l_ts + 0.1 * m.min_fibre_length())).abs() < 1e-15);
}

#[test]
fn activation_matches_closed_form_for_constant_excitation() {
    for contraction in [Contraction::Massless, Contraction::WithMass] {
        let m = muscle(contraction);
        let p = m.params().clone();
        for (u, a0) in [(1.0, 0.05), (0.0, 0.9), (0.3, 0.1)] {
            let inputs = iso_inputs(&p, u);
            let mut s = m.equilibrium(a0, &inputs).unwrap();
            let (h, n) = (0.005, 20);
            for k in 0..n {
                m.advance(&mut s, None, k as f64 * h, h, &StepInputs::held(inputs)).unwrap();
            }
            let t = h * n as f64;
            let rate = (p.beta + (1.0 - p.beta) * u) / p.tau_act;
            let a_ss = u / (p.beta + (1.0 - p.beta) * u);
            let exact = a_ss + (a0 - a_ss) * (-rate * t).exp();
            assert!((s.a - exact).abs() < 1e-5, "{contraction:?} u={u}: {} vs {exact}", s.a);
        }
    }
    // steady state of excitation_for_activation, and steady_activation its inverse
    let beta = 0.16;
    for a in [0.1, 0.5, 1.0] {
        let u = excitation_for_activation(a, beta);
        assert!(activation_rate(u, a, 0.01, beta).abs() < 1e-12);
        assert!((steady_activation(u, beta) - a).abs() < 1e-14);
    }
    for u in [0.0, 0.01, 0.3, 1.0] {
        assert!(activation_rate(u, steady_activation(u, beta), 0.01, beta).abs() < 1e-12);
    }
    // the closed form at u = 0.1 (beta = 0.16): 0.1/(0.16 + 0.84*0.1) = 0.1/0.244
    assert!((steady_activation(0.1, 0.16) - 0.1 / 0.244).abs() < 1e-14);
}

#[test]
fn massless_equilibrium_balances_forces() {
    for (fl, fv) in [(ActiveForceLength::Spline, ForceVelocity::Spline), (ActiveForceLength::Parabola, ForceVelocity::HILL_DEFAULT)] {
        let p = MuscleParams { active_fl: fl, force_velocity: fv, ..params(Contraction::Massless) };
        let m = Muscle::new(p.clone()).unwrap();
        for a in [0.0, 0.05, 0.5, 1.0] {
            for (dl, v_mt) in [(0.0, 0.0), (0.3 * p.l0, 0.0), (-0.2 * p.l0, 0.0), (0.1 * p.l0, 0.05), (0.0, -0.05)] {
                let inputs = MuscleInputs { u: 0.0, l_mt: iso_inputs(&p, 0.0).l_mt + dl, v_mt };
                let s = m.equilibrium(a, &inputs).unwrap();
                let d = m.derivatives(&s, &inputs).unwrap();
                // dF_t/dt = 0 relative to the tendon's scale F0/l_ts * v0
                let scale = p.f0 / p.l_ts * m.v0();
                assert!(d.df_t.abs() < 1e-9 * scale, "a={a} dl={dl} v={v_mt}: dF/dt = {}", d.df_t);
                let o = m.outputs(&s, &inputs).unwrap();
                // Force balance F_t = (F_act + F_pe) cos(alpha)
                let bal = o.f_t - (o.f_active + o.f_passive) * o.alpha.cos();
                assert!(bal.abs() < 1e-9 * p.f0, "balance {bal}");
                // rigid-tendon partition
                assert!((o.v_m - v_mt * o.alpha.cos()).abs() < 1e-9);
                assert!(o.f_t.is_finite() && o.f_t >= 0.0);
            }
        }
    }
}

#[test]
fn with_mass_equilibrium_has_zero_fibre_acceleration() {
    let p = params(Contraction::WithMass);
    let m = Muscle::new(p.clone()).unwrap();
    for a in [0.0, 0.5, 1.0] {
        for (dl, v_mt) in [(0.0, 0.0), (0.3 * p.l0, 0.0), (0.1 * p.l0, 0.05)] {
            let inputs = MuscleInputs { u: 0.0, l_mt: iso_inputs(&p, 0.0).l_mt + dl, v_mt };
            let s = m.equilibrium(a, &inputs).unwrap();
            let d = m.derivatives(&s, &inputs).unwrap();
            // l''_m relative to F0/M (the acceleration scale of the force balance)
            assert!(d.dv_m.abs() < 1e-9 * p.f0 / p.mass, "a={a}: l'' = {}", d.dv_m);
            assert!(d.df_t.abs() < 1e-9, "tendon rate {}", d.df_t);
            let o = m.outputs(&s, &inputs).unwrap();
            if v_mt == 0.0 {
                let bal = o.f_t - (o.f_active + o.f_passive) * o.alpha.cos();
                assert!(bal.abs() < 1e-9, "balance {bal}");
            }
        }
    }
}

#[test]
fn zero_activation_is_passive_only_and_finite() {
    // With mass and no floors: exactly passive.
    let p = MuscleParams { a_min: 0.0, fl_min: 0.0, ..params(Contraction::WithMass) };
    let m = Muscle::new(p.clone()).unwrap();
    let inputs = MuscleInputs { u: 0.0, l_mt: iso_inputs(&p, 0.0).l_mt + 0.4 * p.l0, v_mt: 0.0 };
    let s = m.equilibrium(0.0, &inputs).unwrap();
    let o = m.outputs(&s, &inputs).unwrap();
    assert_eq!(o.f_active, 0.0);
    assert!(o.f_passive > 0.0);
    assert!((o.f_t - o.f_passive * o.alpha.cos()).abs() < 1e-12);
    // Massless: a = 0 and u = 0 is finite, force is passive plus the floor's a_min f_l.
    let mm = muscle(Contraction::Massless);
    let mut s = mm.equilibrium(0.0, &inputs).unwrap();
    for k in 0..50 {
        mm.advance(&mut s, None, k as f64 * 0.01, 0.01, &StepInputs::held(inputs)).unwrap();
    }
    let o = mm.outputs(&s, &inputs).unwrap();
    assert!(o.f_t.is_finite() && o.v_m.is_finite() && s.a.is_finite());
    assert!(o.f_active <= 0.01 * mm.params().f0 * 1.0001 + 1e-12);
    // slack path at zero activation: F_t = 0 (tendon slack), no NaN
    let slack = MuscleInputs { l_mt: iso_inputs(&p, 0.0).l_mt - 0.3 * p.l0, ..inputs };
    let mut s = mm.equilibrium(0.0, &slack).unwrap();
    mm.advance(&mut s, None, 0.0, 0.01, &StepInputs::held(slack)).unwrap();
    // (passive force is zero at this length; only the floors' a_min fl F0 remains)
    assert!(s.f_t.is_finite() && s.f_t >= 0.0 && s.f_t <= 0.01 * mm.params().f0 * 1.0001);
}

fn run_benchmark(m: &Muscle, a: f64, h: f64) -> Vec<f64> {
    let p = m.params();
    let u = excitation_for_activation(a, p.beta);
    let (l, v) = path(p, 0.0);
    let mut s = m.equilibrium(a, &MuscleInputs { u, l_mt: l, v_mt: v }).unwrap();
    let n = (1.0 / h).round() as usize;
    let mut forces = Vec::with_capacity(n);
    for k in 0..n {
        let t = k as f64 * h;
        let (l, v) = path(p, t);
        let inputs = MuscleInputs { u, l_mt: l, v_mt: v };
        m.advance(&mut s, None, t, h, &StepInputs::held(inputs)).unwrap();
        let (l1, v1) = path(p, t + h);
        let o = m.outputs(&s, &MuscleInputs { u, l_mt: l1, v_mt: v1 }).unwrap();
        assert!(o.f_t.is_finite() && o.l_m.is_finite() && o.v_m.is_finite());
        assert!((s.a - a).abs() < 1e-6, "activation drifted: {}", s.a);
        forces.push(o.f_t);
    }
    forces
}

#[test]
fn benchmark_path_massless_and_with_mass_agree() {
    for (fl, fv) in [(ActiveForceLength::Spline, ForceVelocity::Spline), (ActiveForceLength::Parabola, ForceVelocity::HILL_DEFAULT)] {
        let base = MuscleParams { active_fl: fl, force_velocity: fv, ..MuscleParams::default() };
        let ml = Muscle::new(MuscleParams { contraction: Contraction::Massless, ..base.clone() }).unwrap();
        // The massless model neglects B_m; compare with an undamped with-mass muscle whose
        // mass is 1/10 of the default, so inertia is negligible.
        let wm = Muscle::new(MuscleParams { contraction: Contraction::WithMass, b_m: 0.0, mass: base.mass * 0.1, ..base.clone() }).unwrap();
        // Communication step 1 ms: within a step l_mt is extrapolated linearly, and the jump
        // back onto the true path at the next step (O(h^2)) goes into the fibre in the
        // massless model but into the tendon in the with-mass one; this input error, not
        // the physics, dominates the difference (2e-2 F0 at h = 10 ms, 2-4e-3 F0 at 1 ms).
        for a in [0.5, 1.0] {
            let f1 = run_benchmark(&ml, a, 0.001);
            let f2 = run_benchmark(&wm, a, 0.001);
            let max_diff = f1.iter().zip(&f2).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
            let max_f = f1.iter().cloned().fold(0.0, f64::max);
            assert!(max_f > 0.2 * a && max_f < 2.0, "{fl:?} a={a}: max F_t {max_f}");
            assert!(max_diff < 5e-3 * base.f0, "{fl:?}/{fv:?} a={a}: max |dF_t| = {max_diff}");
        }
    }
}

#[test]
fn bad_parameters_are_reported() {
    let bad = |p: MuscleParams, name: &str| {
        let e = Muscle::new(p).unwrap_err();
        assert!(e.is_parameter_error(), "{e}");
        assert!(e.to_string().contains(name), "{e}");
    };
    let d = MuscleParams::default;
    bad(MuscleParams { f0: 0.0, ..d() }, "f0");
    bad(MuscleParams { f0: f64::NAN, ..d() }, "f0");
    bad(MuscleParams { l0: -1.0, ..d() }, "l0");
    bad(MuscleParams { l_ts: 0.0, ..d() }, "l_ts");
    bad(MuscleParams { tau_c: 0.0, ..d() }, "tau_c");
    bad(MuscleParams { tau_act: -0.01, ..d() }, "tau_act");
    bad(MuscleParams { alpha0: std::f64::consts::FRAC_PI_2, ..d() }, "alpha0");
    bad(MuscleParams { alpha0: -0.1, ..d() }, "alpha0");
    bad(MuscleParams { beta: 1.0, ..d() }, "beta");
    bad(MuscleParams { beta: 0.0, ..d() }, "beta");
    bad(MuscleParams { a_min: 0.0, ..d() }, "a_min");
    bad(MuscleParams { fl_min: 0.0, ..d() }, "fl_min");
    bad(MuscleParams { mass: 0.0, contraction: Contraction::WithMass, ..d() }, "mass");
    bad(MuscleParams { b_m: -1.0, contraction: Contraction::WithMass, ..d() }, "b_m");
    bad(MuscleParams { rtol: 0.0, ..d() }, "rtol");
    bad(MuscleParams { force_velocity: ForceVelocity::Hill { a: -1.0, f_max: 1.8 }, ..d() }, "force_velocity.a");
    bad(MuscleParams { force_velocity: ForceVelocity::Hill { a: 0.25, f_max: 0.9 }, ..d() }, "f_max");
}

#[test]
fn bad_inputs_are_reported_not_panicked() {
    for contraction in [Contraction::Massless, Contraction::WithMass] {
        let m = muscle(contraction);
        let p = m.params().clone();
        let ok = iso_inputs(&p, 0.5);
        let s = m.equilibrium(0.5, &ok).unwrap();
        let is_input = |e: MuscleError, name: &str| {
            assert!(matches!(&e, MuscleError::InvalidInput { name: n, .. } if *n == name), "{e}");
            assert!(!e.is_parameter_error());
        };
        // excitation
        for u in [-0.1, 1.1, f64::NAN, f64::INFINITY] {
            is_input(m.equilibrium(0.5, &MuscleInputs { u, ..ok }).unwrap_err(), "u");
            let mut s2 = s;
            is_input(m.advance(&mut s2, None, 0.0, 0.01, &StepInputs::held(MuscleInputs { u, ..ok })).unwrap_err(), "u");
            assert_eq!(s2, s, "state must be unchanged on error");
        }
        // within rounding: clamped
        let mut s2 = s;
        m.advance(&mut s2, None, 0.0, 0.01, &StepInputs::held(MuscleInputs { u: 1.0 + 1e-10, ..ok })).unwrap();
        m.advance(&mut s2, None, 0.01, 0.01, &StepInputs::held(MuscleInputs { u: -1e-10, ..ok })).unwrap();
        // non-finite path
        is_input(m.outputs(&s, &MuscleInputs { l_mt: f64::NAN, ..ok }).unwrap_err(), "l_mt");
        is_input(m.derivatives(&s, &MuscleInputs { v_mt: f64::INFINITY, ..ok }).unwrap_err(), "v_mt");
        // path too short, also when reached at the end of the step
        let e = m.equilibrium(0.5, &MuscleInputs { l_mt: p.l_ts, ..ok }).unwrap_err();
        assert!(matches!(e, MuscleError::PathTooShort { .. }), "{e}");
        assert!(e.to_string().contains("shorter"));
        let mut s2 = s;
        let e = m.advance(&mut s2, None, 0.0, 1.0, &StepInputs::held(MuscleInputs { v_mt: -(ok.l_mt - p.l_ts), ..ok })).unwrap_err();
        assert!(matches!(e, MuscleError::PathTooShort { .. }), "{e}");
        // bad step and time
        let mut s2 = s;
        is_input(m.advance(&mut s2, None, 0.0, 0.0, &StepInputs::held(ok)).unwrap_err(), "h");
        is_input(m.advance(&mut s2, None, 0.0, f64::NAN, &StepInputs::held(ok)).unwrap_err(), "h");
        is_input(m.advance(&mut s2, None, f64::INFINITY, 0.01, &StepInputs::held(ok)).unwrap_err(), "t");
        // bad state
        is_input(m.outputs(&MuscleState { a: 2.0, ..s }, &ok).unwrap_err(), "a");
        is_input(m.outputs(&MuscleState { a: f64::NAN, ..s }, &ok).unwrap_err(), "a");
        is_input(m.equilibrium(-0.5, &ok).unwrap_err(), "a");
        match contraction {
            Contraction::Massless => {
                is_input(m.outputs(&MuscleState { f_t: f64::NAN, ..s }, &ok).unwrap_err(), "f_t");
                let e = m.outputs(&MuscleState { f_t: 10.0 * p.f0, ..s }, &ok).unwrap_err();
                assert!(matches!(e, MuscleError::TendonRupture { .. }), "{e}");
            }
            Contraction::WithMass => {
                is_input(m.outputs(&MuscleState { l_m: -1.0, ..s }, &ok).unwrap_err(), "l_m");
                is_input(m.outputs(&MuscleState { v_m: f64::NAN, ..s }, &ok).unwrap_err(), "v_m");
            }
        }
        // a path so long that the passive fibre would rupture the tendon: no equilibrium
        let e = m.equilibrium(1.0, &MuscleInputs { l_mt: ok.l_mt + 3.0 * p.l0, ..ok }).unwrap_err();
        assert!(matches!(e, MuscleError::NoEquilibrium { .. } | MuscleError::TendonRupture { .. }), "{e}");
    }
}

#[test]
fn huge_and_odd_inputs_never_panic() {
    for contraction in [Contraction::Massless, Contraction::WithMass] {
        let m = muscle(contraction);
        let p = m.params().clone();
        for l_mt in [p.l_ts + 0.5 * p.l0, 1.0, 1e6, 1e300, -1.0, 0.0] {
            for v_mt in [-1e3, -1.0, 0.0, 1.0, 1e3] {
                for u in [0.0, 0.5, 1.0] {
                    let inputs = MuscleInputs { u, l_mt, v_mt };
                    if let Ok(mut s) = m.equilibrium(u, &inputs) {
                        let _ = m.advance(&mut s, None, 0.0, 0.01, &StepInputs::held(inputs));
                        let _ = m.outputs(&s, &inputs);
                        let _ = m.derivatives(&s, &inputs);
                        assert!(s.a.is_finite() && s.f_t.is_finite());
                    }
                }
            }
        }
    }
}

#[test]
fn serde_round_trip_of_model_and_state() {
    let m = muscle(Contraction::WithMass);
    let inputs = iso_inputs(m.params(), 0.3);
    let s = m.equilibrium(0.3, &inputs).unwrap();
    let bytes = postcard::to_allocvec(&(m.clone(), s)).unwrap();
    let (m2, s2): (Muscle, MuscleState) = postcard::from_bytes(&bytes).unwrap();
    assert_eq!(m2, m);
    assert_eq!(s2, s);
}

#[test]
fn every_solver_choice_integrates_both_models() {
    for method in [OdeMethod::Radau5, OdeMethod::Dopri5, OdeMethod::Dop853] {
        for contraction in [Contraction::Massless, Contraction::WithMass] {
            if method != OdeMethod::Radau5 && contraction == Contraction::WithMass {
                continue; // explicit methods on the stiff with-mass model: slow
            }
            let m = Muscle::new(MuscleParams { method: Some(method), contraction, ..MuscleParams::default() }).unwrap();
            let p = m.params().clone();
            let (l, v) = path(&p, 0.0);
            let inputs = MuscleInputs { u: 1.0, l_mt: l, v_mt: v };
            let mut s = m.equilibrium(1.0, &inputs).unwrap();
            let r = m.advance(&mut s, None, 0.0, 0.01, &StepInputs::held(inputs));
            assert!(r.is_ok(), "{method:?} {contraction:?}: {r:?}");
            assert!(s.f_t.is_finite() && s.f_t > 0.0, "{method:?} {contraction:?}");
        }
    }
}

/// One step with the inputs' rates (a linear excitation, a quadratic path) against the same inputs
/// followed at 1/200 of the step: far closer than the step that holds u and extrapolates the path
/// linearly (the inputs are exactly what the rates describe, so what remains is the integrators'
/// error; measured F_t errors of a 10 ms step, held / with rates: massless 2.9e-2 / 8.8e-7 N, with mass
/// 2.8e-2 / 1.6e-7 N).
#[test]
fn input_rates_make_a_step_follow_its_inputs() {
    for contraction in [Contraction::Massless, Contraction::WithMass] {
        let m = muscle(contraction);
        let p = m.params().clone();
        let l_c = p.l0 * p.alpha0.cos() + p.l_ts;
        // u = 0.2 + 30 t, l = l_c + 0.05 t - 2 t^2 (exactly what the rates describe)
        let at = |t: f64| MuscleInputs { u: 0.2 + 30.0 * t, l_mt: l_c + 0.05 * t - 2.0 * t * t, v_mt: 0.05 - 4.0 * t };
        let rates = InputRates { du: 30.0, a_mt: -4.0 };
        let s0 = m.equilibrium(0.2, &at(0.0)).unwrap();
        let err = |h: f64| {
            let mut fine = s0;
            let n = 200;
            for k in 0..n {
                let t = k as f64 * h / n as f64;
                m.advance(&mut fine, None, t, h / n as f64, &StepInputs::with_rates(at(t), rates)).unwrap();
            }
            let (mut held, mut ramp) = (s0, s0);
            m.advance(&mut held, None, 0.0, h, &StepInputs::held(at(0.0))).unwrap();
            m.advance(&mut ramp, None, 0.0, h, &StepInputs::with_rates(at(0.0), rates)).unwrap();
            assert!((ramp.l_mt - fine.l_mt).abs() < 1e-15, "the path's end: {} vs {}", ramp.l_mt, fine.l_mt);
            ((held.f_t - fine.f_t).abs(), (ramp.f_t - fine.f_t).abs())
        };
        let (held, ramp) = err(0.01);
        eprintln!("{contraction:?}: F_t error of one 10 ms step, held {held:.3e} N, with rates {ramp:.3e} N");
        assert!(ramp < 1e-3 * held, "{contraction:?}: {ramp} vs {held}");
    }
}

/// Issue 11: the inputs' second rates ([`SecondRates`]: the excitation quadratic, the path cubic) make one 10 ms step
/// follow a cubic path (its jerk given) and a quadratic excitation (d2u given) far more closely than the first rates
/// alone, for both contraction models. The reference follows the same inputs at 1/1000 of the step with their value
/// and first rates taken anew at each sub-step (the first-order step of `input_rates_make_a_step_follow_its_inputs`,
/// not the code under test; what it misses of the second derivatives is 1e6 times smaller than over the whole step).
/// The path at the step's end is the cubic's closed form. Measured F_t errors at the default rtol 1e-6, first rates
/// only / with the second (F0 = 1 N): massless 2.2e-4 / 1.1e-6 (jerk), 1.2e-3 / 4.2e-7 (d2u); with mass 2.3e-4 / 1.9e-8,
/// 1.2e-3 / 3.3e-8. (At rtol 1e-10 the crate's Radau5, which the stiff steps run below rtol 1e-7 and the with-mass
/// model always, leaves 3.3e-5 N massless and 5.9e-7 N with mass here, where Dopri5 forced leaves 1.0e-7 and 3.7e-12 N:
/// a floor of that integrator, not of the inputs.)
#[test]
fn second_rates_make_a_step_follow_a_cubic_path() {
    for contraction in [Contraction::Massless, Contraction::WithMass] {
        let m = muscle(contraction);
        let p = m.params().clone();
        let l_c = p.l0 * p.alpha0.cos() + p.l_ts;
        // (u, du/dt, d2u/dt2) and (v_mt, dv_mt/dt, d2v_mt/dt2) at t = 0; each case has one second rate only
        for (what, (u0, du, d2u), (v, acc, jerk)) in
            [("path jerk", (0.5, 0.0, 0.0), (0.05, -4.0, 240.0)), ("excitation d2u", (0.2, 30.0, -3000.0), (0.05, -4.0, 0.0))]
        {
            let at = |t: f64| MuscleInputs {
                u: u0 + du * t + 0.5 * d2u * t * t,
                l_mt: l_c + v * t + 0.5 * acc * t * t + jerk * t.powi(3) / 6.0,
                v_mt: v + acc * t + 0.5 * jerk * t * t,
            };
            let rates = |t: f64| InputRates { du: du + d2u * t, a_mt: acc + jerk * t };
            let second = SecondRates { d2u, j_mt: jerk };
            let s0 = m.equilibrium(u0, &at(0.0)).unwrap();
            let (h, n) = (0.01, 1000);
            let mut fine = s0;
            for k in 0..n {
                let t = k as f64 * h / n as f64;
                m.advance(&mut fine, None, t, h / n as f64, &StepInputs::with_rates(at(t), rates(t))).unwrap();
            }
            let (mut first, mut cubic) = (s0, s0);
            m.advance(&mut first, None, 0.0, h, &StepInputs::with_rates(at(0.0), rates(0.0))).unwrap();
            m.advance(&mut cubic, None, 0.0, h, &StepInputs { start: at(0.0), rates: rates(0.0), second }).unwrap();
            assert!((cubic.l_mt - at(h).l_mt).abs() < 1e-15, "the path's end: {} vs {}", cubic.l_mt, at(h).l_mt);
            let f_t = |s: &MuscleState| m.outputs(s, &at(h)).unwrap().f_t;
            let (e_first, e_cubic) = ((f_t(&first) - f_t(&fine)).abs(), (f_t(&cubic) - f_t(&fine)).abs());
            eprintln!("{contraction:?}, {what}: F_t error of one 10 ms step, first rates {e_first:.3e} N, with the second {e_cubic:.3e} N");
            assert!(e_first > 1e-5 * p.f0, "{contraction:?} {what}: the second derivative matters here ({e_first} N)");
            assert!(e_cubic < 1e-2 * e_first, "{contraction:?} {what}: {e_cubic} vs {e_first}");
        }
    }
}

/// Right-hand sides per communication step over the Millard benchmark at 1 ms (Radau5's Jacobians counted as
/// their two finite-difference evaluations; the Rosenbrock methods' Jacobian is analytic here and needs none)
/// and the share of steps on a stiff method.
fn benchmark_cost(m: &Muscle, a: f64) -> (f64, f64, Vec<f64>) {
    let (p, h, n) = (m.params(), 1e-3, 1000);
    let u = excitation_for_activation(a, p.beta);
    let (l, v) = path(p, 0.0);
    let mut s = m.equilibrium(a, &MuscleInputs { u, l_mt: l, v_mt: v }).unwrap();
    let (mut rhs, mut stiff, mut forces) = (0usize, 0usize, Vec::with_capacity(n));
    for k in 0..n {
        let t = k as f64 * h;
        let (l, v) = path(p, t);
        let (used, st) = m.advance(&mut s, None, t, h, &StepInputs::held(MuscleInputs { u, l_mt: l, v_mt: v })).unwrap();
        let per_jacobian = match used {
            OdeMethod::Ros3 | OdeMethod::Rodas3 => 0,
            _ => 2,
        };
        rhs += st.f_evals + per_jacobian * st.jacobians;
        stiff += (used != OdeMethod::Dopri5) as usize;
        assert!(m.params().method.is_some() || matches!(used, OdeMethod::Dopri5 | OdeMethod::Ros3), "{used:?}");
        forces.push(s.f_t);
    }
    (rhs as f64 / n as f64, stiff as f64 / n as f64, forces)
}

/// Issue 11: at zero activation (a = a_min) the massless model is stiff, and its stiff steps run Ros3 with the
/// analytic Jacobian (`Muscle::choose_method`). Its error must be no
/// larger than Radau5's (which those steps ran before), below the benchmark's coupling error (~1e-5 F0), at no more
/// than 9 right-hand sides per 1 ms step (measured 8.0, against Radau5's 14.4 with its Jacobians).
#[test]
fn ros3_integrates_the_stiff_massless_model_at_radau5s_accuracy() {
    let auto = muscle(Contraction::Massless);
    let radau = Muscle::new(MuscleParams { method: Some(OdeMethod::Radau5), ..params(Contraction::Massless) }).unwrap();
    let a = auto.params().a_min;
    let (n_auto, stiff, f_auto) = benchmark_cost(&auto, a);
    let (n_radau, _, f_radau) = benchmark_cost(&radau, a);
    assert!(stiff > 0.5 && n_auto <= 9.0, "{n_auto} right-hand sides per step ({stiff} stiff)");
    // integrator error: against Dop853 at rtol 1e-11 (explicit: stable at this stiffness with many short
    // steps, no Newton iteration to stop early) over the same communication steps, so the same coupling
    let tight =
        Muscle::new(MuscleParams { rtol: 1e-11, atol: 1e-13, method: Some(OdeMethod::Dop853), ..params(Contraction::Massless) }).unwrap();
    let (_, _, f_ref) = benchmark_cost(&tight, a);
    let err = |f: &[f64]| f.iter().zip(&f_ref).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    let (e_auto, e_radau) = (err(&f_auto), err(&f_radau));
    eprintln!("integrator error at a = a_min: automatic (Ros3) {e_auto:e} N, Radau5 {e_radau:e} N");
    // (here 1.5e-6 N against Radau5's 6.8e-6 N; 2.0e-6 N before the steps stopped at the curves' kinks)
    assert!(e_auto < 1e-5 * auto.params().f0 && e_auto <= e_radau, "integrator error {e_auto} N (Radau5: {e_radau} N)");
    // and at high activation the automatic choice stays on Dopri5's single step (6 right-hand sides: the first stage
    // is the probe's evaluation), but for the steps cut at the tendon's kinks (`ode::dopri5`: 6.03 a step on average)
    let (n_one, stiff_one, _) = benchmark_cost(&auto, 1.0);
    assert!(stiff_one == 0.0 && n_one <= 6.2, "{n_one} right-hand sides, {stiff_one} stiff");
    eprintln!("a = a_min: automatic {n_auto:.2} right-hand sides per step (Radau5: {n_radau:.2}); a = 1: {n_one:.2}");
}

/// Issue 11: the massless model's analytic Jacobian and ∂f/∂t (for the Rosenbrock methods, as a step calls them:
/// `MasslessOde::jacobian`) against central differences of the step's right-hand side, over activations, tendon
/// forces on the exponential and the linear piece, fibres lengthening and shortening, and changing inputs (excitation
/// ramp and its second rate, path acceleration and jerk), at the step's start and 4 ms into it (where du/dt = du + d2u
/// tau and dv_mt/dt = a_mt + j tau).
#[test]
fn the_massless_jacobian_matches_finite_differences() {
    let m = muscle(Contraction::Massless);
    let p = m.params().clone();
    let l_c = p.l0 * p.alpha0.cos() + p.l_ts;
    let t0 = 0.3;
    let mut checked = 0;
    for &(u, du, d2u) in &[(0.02, 0.0, 500.0), (0.3, 20.0, -2000.0), (0.9, -15.0, 1000.0)] {
        for &a in &[0.05, 0.4, 0.95] {
            for &ft in &[0.01, 0.15, 0.6] {
                for &(dl, v_mt, a_mt, j_mt) in &[(0.0, 0.0, 0.0, 50.0), (0.002, 0.05, 3.0, -400.0), (-0.001, -0.08, -2.0, 300.0)] {
                    for tau in [0.0, 4e-3] {
                        let inputs = MuscleInputs { u, l_mt: l_c + dl + p.l_ts * m.tendon_curve().length(ft), v_mt };
                        let ode = super::step::MasslessOde {
                            m: &m,
                            inputs,
                            rates: InputRates { du, a_mt },
                            second: SecondRates { d2u, j_mt },
                            t0,
                            start: None,
                            last: Cell::new(None),
                            last_t: Cell::new(f64::NAN),
                        };
                        let f = |t: f64, a: f64, ft: f64| {
                            let mut dy = [0.0; 2];
                            ode.diff(t, &[a, ft], &mut dy);
                            dy
                        };
                        let t = t0 + tau;
                        let (j, jt) = ode.jacobian(t, &[a, ft]);
                        let central = |g: &dyn Fn(f64) -> [f64; 2], d: f64| {
                            let (p, q) = (g(d), g(-d));
                            [(p[0] - q[0]) / (2.0 * d), (p[1] - q[1]) / (2.0 * d)]
                        };
                        let d_a = central(&|d| f(t, a + d, ft), 1e-6);
                        let d_f = central(&|d| f(t, a, ft + d), 1e-6 * ft);
                        let d_t = central(&|d| f(t + d, a, ft), 1e-7);
                        for (name, analytic, fd) in
                            [("d/da", [j[0][0], j[1][0]], d_a), ("d/dF_t", [j[0][1], j[1][1]], d_f), ("d/dt", jt, d_t)]
                        {
                            for r in 0..2 {
                                let scale = fd[r].abs().max(1e-3 * (j[1][1].abs() + 1.0));
                                assert!(
                                    (analytic[r] - fd[r]).abs() <= 1e-5 * scale,
                                    "u {u} {du} {d2u} a {a} F~_t {ft} path {dl} {v_mt} {a_mt} {j_mt}, tau {tau}: {name} row {r}: \
                                     analytic {} vs {}",
                                    analytic[r],
                                    fd[r]
                                );
                            }
                        }
                        checked += 1;
                    }
                }
            }
        }
    }
    assert_eq!(checked, 162);
}

/// Issue 11: at a = a_min on the Millard benchmark the fibre passes the passive curve's slack length twice (t = 0.054 and
/// 0.45 s, where its slope jumps from 0 to k_l), and a Ros3 step across it was accepted with an error that no rtol moved
/// (2.05e-6 N from rtol 1e-5 to 1e-9, all of it from those two steps). Stopped at the kink, the integrator error against
/// Dop853 at rtol 1e-11 (same communication steps, the hint carried as the FMU does) follows rtol: 2.5e-7 / 1.9e-7 /
/// 2.1e-8 N at 1e-5 / 1e-6 / 1e-7. (Without the hint, whole-interval first trials, 7.7e-7 N remain at rtol 1e-7 from
/// one step at t = 0.160 s whose whole-interval trial was accepted in one step where its neighbours take 11-13: an
/// error estimate small by chance.)
#[test]
fn steps_stop_at_the_curves_kinks() {
    let a = muscle(Contraction::Massless).params().a_min;
    let tight =
        Muscle::new(MuscleParams { rtol: 1e-11, atol: 1e-13, method: Some(OdeMethod::Dop853), ..params(Contraction::Massless) }).unwrap();
    let (_, _, f_ref) = benchmark_cost(&tight, a);
    let f0 = muscle(Contraction::Massless).params().f0;
    let mut last = f64::INFINITY;
    for (rtol, bound) in [(1e-5, 5e-7), (1e-7, 1e-7)] {
        let m = Muscle::new(MuscleParams { rtol, method: Some(OdeMethod::Ros3), ..params(Contraction::Massless) }).unwrap();
        let (f, _, _) = hinted_run(&m, a, None);
        let err = f.iter().zip(&f_ref).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        eprintln!("Ros3 at rtol {rtol:e}, a = a_min: integrator error {err:e} N");
        assert!(err < bound * f0 && err < last, "rtol {rtol}: {err:e} N");
        last = err;
    }
    // Dopri5's estimate sees a kink, but not enough: at a = 1 (Dopri5 throughout) one step at t = 0.84 s, where the
    // tendon passes the end of its toe, left 5.2e-8 N at every rtol from 1e-4 to 1e-9; cut there (`ode::dopri5`),
    // 3.0e-9 N at 1e-9.
    let (_, _, f_ref) = benchmark_cost(&tight, 1.0);
    let m = Muscle::new(MuscleParams { rtol: 1e-9, ..params(Contraction::Massless) }).unwrap();
    let (f, _, _) = hinted_run(&m, 1.0, None);
    let err = f.iter().zip(&f_ref).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    eprintln!("automatic (Dopri5) at rtol 1e-9, a = 1: integrator error {err:e} N");
    assert!(err < 1e-8 * f0, "{err:e} N");
}

/// A path that slackens the tendon (u = 0.5, 1 cm at 5 Hz below the benchmark's mean length, 1 ms steps, 0.4 s): the
/// slack tendon's F~_t = 0 is not a switching function (the rate is projected there and the force clamped, so its
/// value is the integrator's overshoot, noise around 0). As one it was located on every slack step, mostly without
/// converging: 14x the right-hand sides (102,214 against 7,188 without the kink stops, review of issue 11) for the same
/// error. Counted, not timed: right-hand sides per communication step, and the error against Dop853 at rtol 1e-11.
#[test]
fn a_slack_tendon_is_no_kink_to_locate() {
    let run = |m: &Muscle| {
        let p = m.params();
        let l_mean = p.l0 * p.alpha0.cos() + p.l_ts;
        let path = |t: f64| {
            let w = 2.0 * std::f64::consts::PI * 5.0;
            (l_mean - 0.01 * (w * t).sin(), -0.01 * w * (w * t).cos())
        };
        let (l, v) = path(0.0);
        let mut s = m.equilibrium(0.5, &MuscleInputs { u: 0.5, l_mt: l, v_mt: v }).unwrap();
        let (mut hint, mut rhs, mut slack, mut f) = (0.0, 0, 0, Vec::new());
        for k in 0..400 {
            let t = k as f64 * 1e-3;
            let (l, v) = path(t);
            let (_, st) =
                m.advance(&mut s, Some(&mut hint), t, 1e-3, &StepInputs::held(MuscleInputs { u: 0.5, l_mt: l, v_mt: v })).unwrap();
            rhs += st.f_evals;
            slack += (s.f_t == 0.0) as usize;
            f.push(s.f_t);
        }
        (rhs as f64 / 400.0, slack, f)
    };
    let (per_step, slack, f) = run(&muscle(Contraction::Massless));
    let tight =
        Muscle::new(MuscleParams { rtol: 1e-11, atol: 1e-13, method: Some(OdeMethod::Dop853), ..params(Contraction::Massless) }).unwrap();
    let (_, _, f_ref) = run(&tight);
    let err = f.iter().zip(&f_ref).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    eprintln!("slack path: {slack} slack steps, {per_step:.1} right-hand sides per step, integrator error {err:e} N");
    assert!(slack >= 10, "the path must slacken the tendon: {slack} steps");
    assert!(per_step < 30.0, "{per_step} right-hand sides per step");
    assert!(err < 1e-5 * muscle(Contraction::Massless).params().f0, "{err:e} N");
}

/// The Millard benchmark at 1 ms with the stiff steps' hint carried over (`Muscle::advance` with `h_stiff`): F_t at the
/// communication points, integrator steps (accepted + rejected) per communication step, and the hint after each.
fn hinted_run(m: &Muscle, a: f64, from: Option<(usize, MuscleState, f64)>) -> (Vec<f64>, f64, Vec<(MuscleState, f64)>) {
    let (p, h, n) = (m.params(), 1e-3, 1000);
    let u = excitation_for_activation(a, p.beta);
    let (l, v) = path(p, 0.0);
    let (k0, mut s, mut hint) = from.unwrap_or((0, m.equilibrium(a, &MuscleInputs { u, l_mt: l, v_mt: v }).unwrap(), 0.0));
    let (mut steps, mut forces, mut states) = (0usize, Vec::new(), Vec::new());
    for k in k0..n {
        let t = k as f64 * h;
        let (l, v) = path(p, t);
        let (_, st) = m.advance(&mut s, Some(&mut hint), t, h, &StepInputs::held(MuscleInputs { u, l_mt: l, v_mt: v })).unwrap();
        steps += st.accepted + st.rejected;
        forces.push(s.f_t);
        states.push((s, hint));
    }
    (forces, steps as f64 / (n - k0) as f64, states)
}

/// Issue 11: the stiff steps' step-size hint (`Muscle::advance`'s `h_stiff`). At a = a_min it saves trial
/// steps (measured 4.53 -> 3.82 per 1 ms step) at the same integrator error; at a = 1 (no stiff step) it changes
/// nothing in the last bit; a run restored from a saved (state, hint) repeats the rest bit for bit; a failed step
/// leaves the hint as it was.
#[test]
fn the_stiff_steps_hint_saves_trials_and_is_state() {
    let m = muscle(Contraction::Massless);
    let a = m.params().a_min;
    let steps_plain = {
        let (p, h) = (m.params(), 1e-3);
        let u = excitation_for_activation(a, p.beta);
        let (l, v) = path(p, 0.0);
        let mut s = m.equilibrium(a, &MuscleInputs { u, l_mt: l, v_mt: v }).unwrap();
        let mut n = 0;
        for k in 0..1000 {
            let t = k as f64 * h;
            let (l, v) = path(p, t);
            let (_, st) = m.advance(&mut s, None, t, h, &StepInputs::held(MuscleInputs { u, l_mt: l, v_mt: v })).unwrap();
            n += st.accepted + st.rejected;
        }
        n as f64 / 1000.0
    };
    let (f_hint, steps_hint, states) = hinted_run(&m, a, None);
    eprintln!("a = a_min: {steps_plain:.2} integrator steps per communication step without the hint, {steps_hint:.2} with it");
    assert!(steps_hint < steps_plain - 0.3, "{steps_hint} against {steps_plain}");
    // integrator error against the tight explicit reference of the test above (same communication steps)
    let tight =
        Muscle::new(MuscleParams { rtol: 1e-11, atol: 1e-13, method: Some(OdeMethod::Dop853), ..params(Contraction::Massless) }).unwrap();
    let (_, _, f_ref) = benchmark_cost(&tight, a);
    let (_, _, f_plain) = benchmark_cost(&m, a);
    let err = |f: &[f64]| f.iter().zip(&f_ref).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    let (e_hint, e_plain) = (err(&f_hint), err(&f_plain));
    eprintln!("integrator error at a = a_min: {e_hint:e} N with the hint, {e_plain:e} N without");
    assert!(e_hint < 1e-5 * m.params().f0 && e_hint <= 2.0 * e_plain, "{e_hint} against {e_plain}");
    assert!(states.iter().any(|&(_, h)| h > 0.0 && h < 1e-3), "the hint is carried between stiff steps");
    // restored from step 400's (state, hint): the same forces from there on, bit for bit
    let (s400, h400) = states[399];
    let (f_rest, _, _) = hinted_run(&m, a, Some((400, s400, h400)));
    assert!(f_rest.iter().zip(&f_hint[400..]).all(|(x, y)| x.to_bits() == y.to_bits()));
    // a = 1: Dopri5 throughout, the hint stays 0 and the forces are those of the plain step
    let (f_one, _, states_one) = hinted_run(&m, 1.0, None);
    let (_, _, f_one_plain) = benchmark_cost(&m, 1.0);
    assert!(states_one.iter().all(|&(_, h)| h == 0.0));
    assert!(f_one.iter().zip(&f_one_plain).all(|(x, y)| x.to_bits() == y.to_bits()));
    // a failed step leaves state and hint unchanged: an input refused before integrating (a path too short), and an
    // integration that fails after the hinted stiff trial steps ran (a step limit of 1, the Radau5 retry too)
    let (mut s, mut hint) = states[399];
    let before = (s, hint);
    let bad = MuscleInputs { u: 0.0, l_mt: 0.5 * m.min_path_length(), v_mt: 0.0 };
    assert!(m.advance(&mut s, Some(&mut hint), 0.4, 1e-3, &StepInputs::held(bad)).is_err());
    assert_eq!((s, hint), before);
    let limited = Muscle::new(MuscleParams { max_steps: 1, ..params(Contraction::Massless) }).unwrap();
    let (p, u) = (m.params(), excitation_for_activation(a, m.params().beta));
    let (l, v) = path(p, 0.4);
    let r = limited.advance(&mut s, Some(&mut hint), 0.4, 1e-3, &StepInputs::held(MuscleInputs { u, l_mt: l, v_mt: v }));
    assert!(matches!(r, Err(MuscleError::Integration { .. })), "{r:?}");
    assert_eq!((s, hint), before);
}
