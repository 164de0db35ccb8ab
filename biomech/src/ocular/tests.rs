use super::*;
use crate::roots::bracketed;

fn plant() -> OcularPlant {
    OcularPlant::new(OcularParams::default()).unwrap()
}

fn inchingolo_velocity(a: f64) -> f64 {
    1000.0 * a / (18.0 + 1.2 * a)
}

fn inchingolo_duration_ms(a: f64) -> f64 {
    1.38 * a + 35.5
}

/// Largest |dx_k| scaled by a typical magnitude of state k.
fn scaled_residual(dx: &[f64; N_STATES]) -> f64 {
    // deg/s, deg/s², mm/s, mm/s², mm/s, mm/s², gf/s, gf/s, 1/s, 1/s
    let scale = [1.0, 1e3, 1.0, 1e3, 1.0, 1e3, 10.0, 10.0, 1.0, 1.0];
    dx.iter().zip(scale).map(|(d, s)| d.abs() / s).fold(0.0, f64::max)
}

// ----------------------------------------------------------------------------------------
// Units and building blocks
// ----------------------------------------------------------------------------------------

#[test]
fn unit_conversions_match_the_reference_table_and_the_chapter() {
    use super::params::{globe_from_cgs, si_to_gf_per_deg};
    // REFERENCE-DATA.md: 1 N/m = 0.019577 g/deg for r = 11 mm; J 4.3e-5, Kse 2.45, Klt 1.19.
    assert!((si_to_gf_per_deg(1.0, 11.0) - 0.019577).abs() < 1e-6);
    assert!((si_to_gf_per_deg(2.2e-3, 11.0) - 4.3e-5).abs() < 0.01e-5);
    assert!((si_to_gf_per_deg(125.0, 11.0) - 2.45).abs() < 0.005);
    assert!((si_to_gf_per_deg(60.7, 11.0) - 1.19).abs() < 0.005);
    // The chapter's J_g = J_G/(980 r (180/pi)) from cgs: J = m r² with m = 2.2 g (the SI
    // "N s²/m" is the equivalent mass at the globe surface), r = 1.1 cm.
    let j_cgs = 2.2 * 1.1 * 1.1;
    let (j, b, k) = globe_from_cgs(j_cgs, 3.1e3 * 1.1 * 1.1, 25e3 * 1.1 * 1.1, 11.0);
    let p = OcularParams::default();
    assert!((j / p.j_g - 1.0).abs() < 1e-9, "{j} vs {}", p.j_g);
    assert!((b / p.b_g - 1.0).abs() < 1e-9);
    assert!((k / p.k_g - 1.0).abs() < 1e-9);
    // rho = 180/(pi r): 5.209 deg per mm of muscle length.
    assert!((plant().deg_per_mm() - 5.2087).abs() < 1e-4);
}

#[test]
fn curves_are_the_muscle_building_blocks_in_chapter_units() {
    let pl = plant();
    let m = &pl.params().muscles[0];
    let rho = pl.deg_per_mm();
    // Tendon K_t(F) = k_te F + k_tl below F_tc, k_s above, continuous at F_tc.
    for f in [0.0, 1.0, 4.9] {
        assert!((pl.tendon_stiffness(0, f) - (m.k_te() * f + m.k_tl)).abs() < 1e-12);
    }
    assert!((pl.tendon_stiffness(0, 30.0) - m.k_s).abs() < 1e-12);
    assert!((pl.tendon_stiffness(0, m.f_tc * (1.0 - 1e-12)) - m.k_s).abs() < 1e-9);
    // Tendon force and stretch are inverse; the stiffness is dF/d(rho l_t).
    for f in [0.5, 3.0, 20.0, 60.0] {
        let x = pl.tendon_stretch(0, f);
        assert!((pl.tendon_force_at_stretch(0, x) - f).abs() < 1e-9);
        let h = 1e-7;
        let k = (pl.tendon_force_at_stretch(0, x + h) - pl.tendon_force_at_stretch(0, x - h)) / (2.0 * h * rho);
        assert!((k - pl.tendon_stiffness(0, f)).abs() < 1e-5 * k, "K_t({f}) = {k}");
    }
    // F_pe: the chapter's exponential (k_ml/k_me)[exp(k_me rho (l - l_ms)) - 1] below l_mc.
    let l_mc = m.l_ms + (m.k_pm / m.k_ml).ln() / (m.k_me * rho);
    for frac in [0.1, 0.5, 0.9] {
        let dl = frac * (l_mc - m.l_ms);
        let l = m.l_ms + dl;
        let want = m.k_ml / m.k_me * ((m.k_me * rho * dl).exp() - 1.0);
        assert!((pl.passive_force(0, l) - want).abs() < 1e-12, "F_pe({l})");
    }
    assert_eq!(pl.passive_force(0, m.l_ms - 0.1), 0.0);
    // Linear part with slope k_pm per degree.
    let l_far = m.l_ms + 20.0;
    let slope = (pl.passive_force(0, l_far + 0.01) - pl.passive_force(0, l_far)) / (0.01 * rho);
    assert!((slope - m.k_pm).abs() < 1e-9);
    // F_act = a F0 f_l f_v: parabola and Hill's hyperbola (c = 1/A, shortening slower).
    let l0 = m.l0;
    assert!((pl.active_force(0, l0, 0.0, 0.5) - 0.5 * m.f0).abs() < 1e-12);
    assert!((pl.active_force(0, 1.25 * l0, 0.0, 1.0) - 0.75 * m.f0).abs() < 1e-9);
    let s = 0.2; // shortening at 0.2 v0: (v0 - v)/(v0 + c v) = 0.8/(1 + 0.8) with c = 4
    let want = m.f0 * (1.0 - s) / (1.0 + s / m.hill_a);
    assert!((pl.active_force(0, l0, -s * m.v0, 1.0) - want).abs() < 1e-9);
    assert!(pl.active_force(0, l0, 0.2 * m.v0, 1.0) > m.f0);
}

// ----------------------------------------------------------------------------------------
// Equilibrium
// ----------------------------------------------------------------------------------------

#[test]
fn primary_position_is_an_exact_equilibrium_in_both_tension_sets() {
    // The default ("Collins") set: primary tension inside Collins et al.'s (1975) fixation band, 8-12 g;
    // the "chapter" set (primary innervation CHAPTER_TENSION_PRIMARY_INNERVATION) is the chapter's initial
    // state [0, 0, 40, 0, 40, 0, 20, 20, a, a]: l_m within 1 % of 40 mm, F_t = 20 gt.
    use super::params::CHAPTER_TENSION_PRIMARY_INNERVATION;
    for (n0, tension, tol, l_tol) in [(None, 10.0, 2.0, 1.0), (Some(CHAPTER_TENSION_PRIMARY_INNERVATION), 20.0, 0.05, 0.4)] {
        let mut p = OcularParams::default();
        if let Some(n) = n0 {
            p.primary_innervation = n;
        }
        let pl = OcularPlant::new(p).unwrap();
        let n0 = pl.params().primary_innervation;
        let x0 = pl.primary_state().unwrap();
        let dx = pl.derivatives(&x0, [n0, n0]).unwrap();
        assert!(scaled_residual(&dx) < 1e-6, "residual {dx:?}");
        assert_eq!(x0.theta(), 0.0);
        for i in 0..2 {
            assert!(pl.path_residual(&x0, i).abs() < 1e-9);
            assert_eq!(x0.activation(i), n0);
            assert!((x0.muscle_length(i) - 40.0).abs() < l_tol, "l_m = {}", x0.muscle_length(i));
            assert!((x0.tendon_force(i) - tension).abs() <= tol, "n0 = {n0}: F_t = {}", x0.tendon_force(i));
            // force balance of each muscle
            let f = pl.muscle_forces(&x0, i);
            assert!((f.tendon - f.active - f.passive_elastic).abs() < 1e-9);
        }
    }
}

#[test]
fn passive_stiffness_is_collins() {
    // Collins (1981): the passive orbit with both horizontal recti is 0.94-1.05 g/deg at primary. Here:
    // the recti at zero innervation (at rest, so only their passive elasticity and tendons act) and the
    // globe, the static torque per degree about the primary position, by central differences.
    let pl = plant();
    let torque = |th: f64| {
        let (_, f1) = pl.muscle_equilibrium(0, th, 0.0).unwrap();
        let (_, f2) = pl.muscle_equilibrium(1, th, 0.0).unwrap();
        f2 - f1 + pl.params().k_g * th
    };
    let k = (torque(0.5) - torque(-0.5)) / 1.0;
    eprintln!("passive stiffness {k:.3} gf/deg");
    assert!((0.94..=1.05).contains(&k), "{k}");
}

#[test]
fn no_drift_before_the_pulse() {
    let pl = plant();
    let ps = pl.pulse_step_for(10.0).unwrap();
    assert!((ps.onset - 0.1).abs() < 1e-15);
    let tr = pl.simulate(&ps, 0.12, 1e-4).unwrap();
    let x0 = tr.x[0];
    for (t, x) in tr.t.iter().zip(&tr.x) {
        if *t <= 0.1 {
            assert!(x.theta().abs() < 1e-9 && x.velocity().abs() < 1e-6, "drift at {t}: {:?}", x.x);
            for k in 2..N_STATES {
                assert!((x.x[k] - x0.x[k]).abs() < 1e-8 * (1.0 + x0.x[k].abs()), "state {k} drifts at {t}");
            }
        }
    }
    // and the pulse does move the eye afterwards
    assert!(tr.x.last().unwrap().theta() > 1.0);
}

#[test]
fn tonic_innervation_holds_the_eye_exactly() {
    let pl = plant();
    for a in [-20.0, -5.0, 5.0, 10.0, 20.0] {
        let n = pl.tonic_innervation(a).unwrap();
        let eq = pl.equilibrium(n).unwrap();
        assert!((eq.theta() - a).abs() < 1e-8, "{a}: {}", eq.theta());
        let dx = pl.derivatives(&eq, n).unwrap();
        assert!(scaled_residual(&dx) < 1e-6);
        // reciprocal: the muscle pulling towards the target is more innervated
        let ag = if a > 0.0 { 0 } else { 1 };
        assert!(n[ag] > pl.params().primary_innervation && n[1 - ag] < pl.params().primary_innervation);
    }
}

// ----------------------------------------------------------------------------------------
// Dynamics
// ----------------------------------------------------------------------------------------

#[test]
fn tendon_equations_conserve_the_path_geometry() {
    // The chapter's F_t1' = K_t [-θ' - ρ l_m1'], F_t2' = K_t [θ' - ρ l_m2'] are the time
    // derivative of l_m + l_t(F_t) ∓ θ/ρ = const (lateral rectus shortens as θ grows):
    // the residual stays at its initial 0 through a saccade.
    let pl = plant();
    let ps = pl.pulse_step_for(15.0).unwrap();
    let tr = pl.simulate(&ps, 0.3, 1e-3).unwrap();
    for x in &tr.x {
        for i in 0..2 {
            assert!(x.tendon_force(i) > 0.0);
            assert!(pl.path_residual(x, i).abs() < 1e-6, "path residual {}", pl.path_residual(x, i));
        }
    }
}

#[test]
fn ten_degree_saccade_matches_the_reference_band() {
    let pl = plant();
    let ps = pl.pulse_step_for(10.0).unwrap();
    let tr = pl.simulate(&ps, 0.4, 1e-4).unwrap();
    let m = tr.saccade_metrics(30.0).unwrap();
    eprintln!("10 deg: {ps:?}\n{m:?}");
    assert!((m.position_at_end - 10.0).abs() < 0.5, "at saccade end {}", m.position_at_end);
    assert!((m.final_position - 10.0).abs() < 0.5, "final {}", m.final_position);
    assert!((0.040..=0.060).contains(&m.duration), "duration {}", m.duration);
    assert!((330.0..=500.0).contains(&m.peak_velocity), "peak velocity {}", m.peak_velocity);
    // no glissade: it does not overshoot, and it has arrived when it stops
    assert!(m.max_excursion - 10.0 < 0.05);
    assert!((tr.theta_at(m.end + 0.05) - 10.0).abs() < 0.2);
    // the saccade starts after the onset (activation lag), peaks during the pulse
    assert!(m.start > ps.onset && m.start < ps.onset + 0.01);
    // the agonist tension rises above fixation, the antagonist's falls
    let f_fix = tr.x[0].tendon_force(0);
    let f1_max = tr.x.iter().map(|x| x.tendon_force(0)).fold(0.0, f64::max);
    let f2_min = tr.x.iter().map(|x| x.tendon_force(1)).fold(f64::INFINITY, f64::min);
    eprintln!("agonist tension {f_fix} -> max {f1_max}; antagonist min {f2_min}");
    assert!(f1_max > f_fix + 5.0 && f2_min < f_fix);
}

/// The second published main sequence's duration: the line usually drawn through normal subjects' data,
/// 2.2 A + 21 ms (commonly attributed to Carpenter 1988; data/main_sequence_published.csv).
fn line_duration_ms(a: f64) -> f64 {
    2.2 * a + 21.0
}

#[test]
fn main_sequence_from_1_to_40_deg() {
    // The rule (burst saturating with amplitude, width solved to land, slide) against Inchingolo et al.
    // (1985): peak velocity within +-15 % at every amplitude. Duration (30 deg/s threshold) within +-15 %
    // of Inchingolo's 1.38 A + 35.5 ms or of the line 2.2 A + 21 ms from 2 deg on; at 1 deg Inchingolo's
    // 36.9 ms is impossible with his own 52 deg/s peak (above 30 deg/s the eye covers at least 30 deg/s
    // times the duration, 1.1 deg > 1 deg), and the plant is 25 % below the line (asserted: above 0.7 of
    // it). Landing: within 0.25 deg of the target where the speed falls below 30 deg/s, no overshoot, and
    // there at 0.6 s.
    let pl = plant();
    for a in [1.0, 2.0, 5.0, 10.0, 15.0, 20.0, 30.0, 40.0, -10.0, -40.0] {
        let ps = pl.pulse_step_for(a).unwrap();
        let tr = pl.simulate(&ps, 0.6, 1e-4).unwrap();
        let m = tr.saccade_metrics(30.0).unwrap();
        let aa: f64 = a.abs();
        let (v, d, d2) = (inchingolo_velocity(aa), inchingolo_duration_ms(aa), line_duration_ms(aa));
        let dur = m.duration * 1e3;
        let land = a.signum() * (m.position_at_end - a);
        // the post-saccadic drift: how far the eye strays from the target after the saccade's end
        let drift = tr.t.iter().zip(&tr.x).filter(|(t, _)| **t >= m.end).map(|(_, x)| (x.theta() - a).abs()).fold(0.0, f64::max);
        eprintln!("A = {a:5}: post-saccadic drift at most {drift:.3} deg from the target");
        assert!(drift <= 0.25, "A = {a}: drifts {drift} deg from the target after the saccade");
        eprintln!(
            "A = {a:5}: width {:5.1} ms, V = {:4.0} deg/s (Inchingolo {v:3.0}, {:+.0} %), D = {dur:5.1} ms ({d:.1}, {:+.0} %; line {d2:.1}, {:+.0} %), \
             landing {land:+.3} deg, overshoot {:+.4}, final {:.4}",
            ps.width * 1e3,
            m.peak_velocity,
            100.0 * (m.peak_velocity / v - 1.0),
            100.0 * (dur / d - 1.0),
            100.0 * (dur / d2 - 1.0),
            m.max_excursion - aa,
            m.final_position
        );
        assert!((m.peak_velocity / v - 1.0).abs() <= 0.15, "A = {a}: V = {}", m.peak_velocity);
        if aa >= 2.0 {
            assert!((dur / d - 1.0).abs() <= 0.15 || (dur / d2 - 1.0).abs() <= 0.15, "A = {a}: D = {dur} ms");
        } else {
            assert!(dur < 1e3 * aa / 30.0 && dur > 0.7 * d2, "A = {a}: D = {dur} ms");
        }
        assert!(land.abs() <= 0.25, "A = {a}: lands {land} deg from the target");
        assert!(m.max_excursion - aa <= 0.01, "A = {a}: overshoots by {}", m.max_excursion - aa);
        assert!((m.final_position - a).abs() < 0.01, "A = {a}: final {}", m.final_position);
        // The muscles stay inside Hill's curve (|l_m'| < v0): its linear extension beyond v0 (a muscle-module
        // convention) is never used.
        let v0 = pl.params().muscles[0].v0;
        assert!(tr.x.iter().all(|x| x.muscle_velocity(0).abs() < v0 && x.muscle_velocity(1).abs() < v0));
    }
}

#[test]
fn gaze_beyond_the_range_is_refused_naming_it() {
    let pl = plant();
    for (from, to) in [(0.0, 46.0), (0.0, -50.0), (-46.0, 0.0)] {
        let e = pl.pulse_step_between(from, to).unwrap_err();
        let msg = e.to_string();
        assert!(matches!(e, OcularError::InvalidInput { .. }) && msg.contains("[-45, 45] deg"), "{msg}");
    }
    // the edge of the range is a saccade
    assert!(pl.pulse_step_between(-45.0, 45.0).is_ok());
}

#[test]
fn saccades_are_mirror_symmetric() {
    let pl = plant();
    let (pp, pn) = (pl.pulse_step_for(10.0).unwrap(), pl.pulse_step_for(-10.0).unwrap());
    assert!((pp.width - pn.width).abs() < 1e-6);
    assert_eq!(pp.pulse[0], pn.pulse[1]);
    let (tp, tn) = (pl.simulate(&pp, 0.2, 1e-3).unwrap(), pl.simulate(&pn, 0.2, 1e-3).unwrap());
    for (a, b) in tp.x.iter().zip(&tn.x) {
        assert!((a.theta() + b.theta()).abs() < 1e-3);
    }
}

/// Peak overshoot beyond the final position (deg) and peak velocity of a pulse-step.
fn overshoot_and_peak(pl: &OcularPlant, ps: &PulseStep, target: f64) -> (f64, f64, Trajectory) {
    let tr = pl.simulate(ps, 0.5, 1e-4).unwrap();
    let m = tr.saccade_metrics(30.0).unwrap();
    (m.max_excursion - target, m.peak_velocity, tr)
}

#[test]
fn pulse_height_and_width_errors_give_glissades_figure_7() {
    // Definition (Bahill et al. 1975; chapter Fig. 7): the step is correct (so the final
    // position is the target), the pulse is mismatched: too long / too short (width
    // error, height correct) or too high / too low (height error, width correct). We
    // compare the two errors at the SAME peak overshoot (0.5 deg): each error is solved by
    // root finding so that max θ − 10° = 0.5° (a full-height burst, 1.0 instead of 0.8,
    // overshoots by about 0.65°, so 0.5° is reachable by both errors).
    let pl = plant();
    let a = 10.0;
    let nominal = pl.pulse_step_for(a).unwrap();
    let (o0, v0, _) = overshoot_and_peak(&pl, &nominal, a);
    assert!(o0.abs() < 0.05, "nominal overshoot {o0}");
    let target_overshoot = 0.5;
    let with_height = |h: f64| PulseStep { pulse: [h, nominal.pulse[1]], ..nominal };
    let w_err = bracketed(
        |w| overshoot_and_peak(&pl, &nominal.with_width(w).unwrap(), a).0 - target_overshoot,
        nominal.width,
        2.0 * nominal.width,
        1e-6,
    )
    .unwrap();
    let h_err = bracketed(|h| overshoot_and_peak(&pl, &with_height(h), a).0 - target_overshoot, nominal.pulse[0], 1.0, 1e-6).unwrap();
    let (ow, vw, tw) = overshoot_and_peak(&pl, &nominal.with_width(w_err).unwrap(), a);
    let (oh, vh, th) = overshoot_and_peak(&pl, &with_height(h_err), a);
    eprintln!(
        "nominal: width {:.2} ms height {:.3} V {v0:.0}; width error {:.2} ms (+{:.0} %): overshoot {ow:.3}, V {vw:.0}; \
         height error {h_err:.3} (+{:.0} %): overshoot {oh:.3}, V {vh:.0}",
        nominal.width * 1e3,
        nominal.pulse[0],
        w_err * 1e3,
        100.0 * (w_err / nominal.width - 1.0),
        100.0 * (h_err / nominal.pulse[0] - 1.0)
    );
    assert!((ow - 0.5).abs() < 0.01 && (oh - 0.5).abs() < 0.01);
    // Height errors give unusually large peak velocities, width errors ordinary ones: the height error
    // raises V by more than 10 deg/s and more than five times what the width error changes it (with the
    // rule's burst, 0.35 at 10 deg, a 6 % height error already overshoots 0.5 deg: V +5 %; with the former
    // fixed burst 0.8 it was about +10 %).
    assert!(vh > v0 + 10.0 && vh - v0 > 5.0 * (vw - v0).abs(), "height error V {vh} vs width error V {vw}, matched {v0}");
    assert!((vw / v0 - 1.0).abs() < 0.05, "width error changes V by {} %", 100.0 * (vw / v0 - 1.0));
    // Both are glissades: after the overshoot the eye drifts back to the target slowly.
    for tr in [&tw, &th] {
        let m = tr.saccade_metrics(30.0).unwrap();
        let back = tr.theta_at(m.end + 0.1);
        assert!(back < a + 0.6 && back > a - 0.2, "drift back: {back}");
        assert!((tr.x.last().unwrap().theta() - a).abs() < 0.3);
    }
    // Undershoot: too short / too low pulses stop short and drift on to the target.
    for ps in [nominal.with_width(0.7 * nominal.width).unwrap(), with_height(0.85 * nominal.pulse[0])] {
        let tr = pl.simulate(&ps, 0.5, 1e-4).unwrap();
        let m = tr.saccade_metrics(30.0).unwrap();
        assert!(m.position_at_end < a - 0.5, "undershoot {}", m.position_at_end);
        assert!(m.max_excursion <= a + 1e-3);
        assert!(tr.x.last().unwrap().theta() > m.position_at_end + 0.3, "glissade on towards the target");
    }
}

#[test]
fn passive_plant_returns_to_primary_position() {
    // Unchanged innervation n0: a velocity kick, and a displacement consistent with the
    // path geometry (muscle lengths kept, tendon forces from the new tendon lengths), both
    // relax back to the primary position.
    let pl = plant();
    let n0 = pl.params().primary_innervation;
    let x0 = pl.primary_state().unwrap();
    let hold = PulseStep::hold([n0, n0]);
    let mut kick = x0;
    kick.x[1] = 300.0;
    // 3 deg: the tendons must stay taut (at the primary tension, 11 gf, a tendon's stretch is about
    // 4 deg of rotation; a slack tendon would break the path invariant and the return)
    let mut disp = x0;
    disp.x[0] = 3.0;
    for i in 0..2 {
        let stretch = pl.path(i, 3.0) - disp.muscle_length(i);
        disp.x[6 + i] = pl.tendon_force_at_stretch(i, stretch);
    }
    for start in [kick, disp] {
        let tr = pl.simulate_from(start, &hold, 3.0, 1e-3).unwrap();
        let peak = tr.x.iter().map(|x| x.theta().abs()).fold(0.0, f64::max);
        let end = tr.x.last().unwrap();
        eprintln!("start θ {} θ' {}: peak {peak:.3}, θ(3 s) = {:.2e}", start.theta(), start.velocity(), end.theta());
        assert!(peak > 0.1);
        assert!(end.theta().abs() < 0.02 * peak, "did not return: {}", end.theta());
        assert!(end.velocity().abs() < 0.1);
        for k in 2..N_STATES {
            assert!((end.x[k] - x0.x[k]).abs() < 0.02 * (1.0 + x0.x[k].abs()), "state {k}: {} vs {}", end.x[k], x0.x[k]);
        }
    }
}

// ----------------------------------------------------------------------------------------
// Co-simulation step and validation
// ----------------------------------------------------------------------------------------

#[test]
fn advance_with_held_inputs_reproduces_the_internal_generator() {
    let pl = plant();
    let ps = pl.pulse_step_for(10.0).unwrap().with_onset(0.01).unwrap();
    let mut a = pl.equilibrium(ps.initial).unwrap();
    let mut b = a;
    let h = 1e-4;
    let mut t = 0.0;
    for _ in 0..1500 {
        pl.advance(&mut a, t, h, NeuralDrive::PulseStep(&ps)).unwrap();
        // a master sampling the generator at the step start (zero-order hold)
        pl.advance(&mut b, t, h, NeuralDrive::Held(ps.eval(t + 0.5 * h))).unwrap();
        t += h;
    }
    // The held input switches up to one step late: θ agrees within the motion of 1 step.
    assert!((a.theta() - b.theta()).abs() < 0.2, "{} vs {}", a.theta(), b.theta());
    let tr = pl.simulate_from(pl.equilibrium(ps.initial).unwrap(), &ps, 0.15, 1e-3).unwrap();
    assert!((tr.x.last().unwrap().theta() - a.theta()).abs() < 1e-6);
}

#[test]
fn bad_inputs_are_descriptive_errors() {
    let pl = plant();
    let ok = pl.pulse_step_for(10.0).unwrap();
    let cases = [
        PulseStep { width: f64::NAN, ..ok },
        PulseStep { width: -0.01, ..ok },
        PulseStep { width: 2.0, ..ok },
        PulseStep { onset: -1.0, ..ok },
        PulseStep { pulse: [1.5, 0.0], ..ok },
        PulseStep { pulse: [f64::NAN, 0.0], ..ok },
        PulseStep { step: [0.2, -0.1], ..ok },
    ];
    for c in cases {
        let e = c.validate().unwrap_err();
        assert!(matches!(e, OcularError::InvalidPulseStep { .. }), "{e}");
        assert!(pl.simulate(&c, 0.1, 1e-3).is_err());
        assert!(!e.to_string().is_empty());
    }
    let mut s = pl.primary_state().unwrap();
    assert!(pl.advance(&mut s, 0.0, 0.0, NeuralDrive::Held([0.17, 0.17])).is_err());
    assert!(pl.advance(&mut s, 0.0, f64::NAN, NeuralDrive::Held([0.17, 0.17])).is_err());
    assert!(pl.advance(&mut s, 0.0, 1e-3, NeuralDrive::Held([f64::NAN, 0.17])).is_err());
    assert!(pl.advance(&mut s, 0.0, 1e-3, NeuralDrive::Held([1.2, 0.17])).is_err());
    let mut bad = s;
    bad.x[0] = f64::NAN;
    assert!(matches!(pl.advance(&mut bad, 0.0, 1e-3, NeuralDrive::Held([0.17, 0.17])), Err(OcularError::NonFiniteState { .. })));
    assert!(pl.pulse_step_for(f64::NAN).is_err());
    assert!(pl.pulse_step_for(0.1).is_err());
    assert!(pl.pulse_step_for(80.0).is_err());
    assert!(PulseStep { slide: [-0.5, 0.0], slide_tau: 0.01, ..ok }.validate().is_err());
    assert!(PulseStep { slide_tau: 0.0, ..ok }.validate().is_err());
    let p = OcularParams { j_g: -1.0, ..Default::default() };
    let e = OcularPlant::new(p).unwrap_err();
    assert!(e.to_string().contains("j_g"), "{e}");
    let mut p = OcularParams::default();
    p.muscles[1].k_s = 0.1;
    assert!(OcularPlant::new(p).is_err());
    let p = OcularParams { tau_deact: f64::NAN, ..Default::default() };
    assert!(OcularPlant::new(p).is_err());
    assert!(simulate(&OcularParams::default(), &ok, -1.0, 1e-3).is_err());
}

// ----------------------------------------------------------------------------------------
// Bounded initialisation (issue 13)
// ----------------------------------------------------------------------------------------

#[test]
fn pulse_width_search_work_is_bounded() {
    // What the default plant needs, against the budgets: the margins the budgets document
    // (51 and 472 times the worst amplitude the FMU accepts, 45 deg; asserted: 10 times).
    use super::sim::{SearchLimits, PULSE_WIDTH_LANDING_STEP_BUDGET, PULSE_WIDTH_STEP_BUDGET};
    let pl = plant();
    for amp in [1.0, 2.0, 5.0, 10.0, 20.0, 30.0, 45.0, -45.0] {
        let (ps, w) = pl.pulse_step_counted(0.0, amp, SearchLimits::DEFAULT).unwrap();
        eprintln!("{amp} deg: {} integrator steps in {} landing simulations, at most {} in one", w.steps, w.landings, w.max_landing_steps);
        assert!(10 * w.steps < PULSE_WIDTH_STEP_BUDGET, "{amp} deg: {w:?}");
        assert!(10 * w.max_landing_steps < PULSE_WIDTH_LANDING_STEP_BUDGET, "{amp} deg: {w:?}");
        assert!(w.landings <= 30, "{amp} deg: {w:?}");
        // A budget that does not bind gives the same pulse-step bit for bit.
        let (free, _) = pl.pulse_step_counted(0.0, amp, SearchLimits::UNLIMITED).unwrap();
        assert_eq!(ps, free);
    }
}

#[test]
fn a_tiny_muscle_mass_ends_the_pulse_width_search_in_a_budget_error() {
    // The fuzz finding: M = 6.5e-6 g (1/40 000 of the default) made the plant ~4e4 times
    // stiffer and the search ran for 146 s. Now it stops at the budget, naming M.
    let mut p = OcularParams::default();
    for m in &mut p.muscles {
        m.mass = 6.5e-6;
    }
    let pl = OcularPlant::new(p).unwrap();
    let t0 = std::time::Instant::now();
    let e = pl.pulse_step_for(10.0).unwrap_err();
    let dt = t0.elapsed().as_secs_f64();
    let msg = e.to_string();
    assert!(matches!(e, OcularError::BudgetExceeded { .. }), "{msg}");
    assert!(msg.contains("muscle mass M = 6.5e-6 g"), "{msg}");
    assert!(msg.contains("integrator steps"), "{msg}");
    // It ends in its first landing simulation, at the per-landing budget: ~0.05 s in a
    // release build; the bound leaves room for a loaded machine.
    assert!(dt < 1.0, "{dt} s: {msg}");
    eprintln!("{dt:.3} s: {msg}");
    // The other stiff directions are named too.
    let mut p = OcularParams::default();
    p.j_g *= 1e-4;
    let cause = OcularPlant::new(p).unwrap().likely_stiffness_cause();
    assert!(cause.contains("J_g"), "{cause}");
    let p = OcularParams { tau_deact: 1e-7, ..Default::default() };
    let cause = OcularPlant::new(p).unwrap().likely_stiffness_cause();
    assert!(cause.contains("tau_deact"), "{cause}");
    let mut p = OcularParams::default();
    p.muscles[0].f0 *= 1e3;
    let cause = OcularPlant::new(p).unwrap().likely_stiffness_cause();
    assert!(cause.contains("F0"), "{cause}");
    assert!(plant().likely_stiffness_cause().contains("no parameter"));
}

// ----------------------------------------------------------------------------------------
// The pulse-width search's cost and accuracy (issue 11)
// ----------------------------------------------------------------------------------------

#[test]
fn the_pulse_width_is_the_root_of_the_full_simulations_landing_error() {
    // The search's landing simulations (the kept pulse phase, 50 ms of nonlinear flight, the tail
    // linearised) against the full nonlinear simulation of the window at every trial, which the former
    // bisection ran: the width found is within 2e-6 s of the full simulation's root, where the largest
    // excursion misses the target by less than 1e-4 deg.
    let pl = plant();
    for a in [2.0, 5.0, 10.0, -10.0, 30.0] {
        let ps = pl.pulse_step_for(a).unwrap();
        let e = |w: f64| pl.landing_error_full(0.0, a, w).unwrap();
        let (at, below, above) = (e(ps.width), e(ps.width - 2e-6), e(ps.width + 2e-6));
        eprintln!(
            "{a} deg: width {:.9} ms, full-simulation landing error {at:.2e} deg ({below:.2e}, {above:.2e} at -/+ 2 us)",
            ps.width * 1e3
        );
        assert!(at.abs() < 1e-4 && below < 0.0 && above > 0.0, "{a} deg: {at} ({below}, {above})");
    }
}

#[test]
fn pulse_width_search_work_is_counted() {
    // What a return to a full simulation per bisection step would show (24 trials and about 250 000
    // right-hand sides for 10 deg; the linearised tail given up: its count 0; trials running the whole
    // window nonlinear: full_windows > 0).
    let pl = plant();
    for a in [1.0, 4.0, 10.0, 13.0, 27.0, 30.0, -10.0] {
        let before = count::work();
        let t = std::time::Instant::now();
        pl.pulse_step_for(a).unwrap();
        let dt = t.elapsed();
        let w = count::work() - before;
        eprintln!("{a} deg: {w:?} ({:.3} ms, not asserted)", dt.as_secs_f64() * 1e3);
        // the eye stops within the nonlinear flight after the pulse, so the linearised tail is rarely needed
        assert_eq!((w.pulse_searches, w.full_windows), (1, 0), "{a} deg: {w:?}");
        assert!(w.tail_models <= 1, "{a} deg: {w:?}");
        assert!(w.landings <= 5, "{a} deg: {w:?}");
        assert!(w.rhs <= 20_000, "{a} deg: {w:?}");
    }
}

#[test]
fn pulse_width_guess_is_the_default_plants_widths() {
    // The first trial is the default plant's width at the amplitude: the table holds what the search finds.
    let pl = plant();
    for (a, w) in super::sim::DEFAULT_WIDTHS {
        let found = pl.pulse_step_for(a).unwrap().width * 1e3;
        assert!((found - w).abs() < 1e-6, "{a} deg: {found} ms, table {w} ms");
    }
}
