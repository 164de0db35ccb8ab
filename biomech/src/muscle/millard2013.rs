//! The musculotendon benchmark of Millard et al. (2013, J Biomech Eng 135:021005): the generic muscle
//! ([`super::MuscleParams::default`]: F0 = 1 N, l0 = 0.02 m, α0 = 30°, l_ts = 0.20 m, τ_c = 0.1 s) on a path that
//! moves sinusoidally about the length where the fibre is at l0 at full pennation, 1 Hz, amplitude l0/2, for
//! 1 s at constant activation. Every runner of it (the Rust tests and examples, fmu-bench; movesim.millard is
//! the documented Python mirror) takes the path from here.

/// The path at `t` [s] for a muscle of optimal fibre length `l0` [m], pennation `alpha0` [rad] and tendon slack
/// length `l_ts` [m]: (l_mt [m], v_mt [m/s], dv_mt/dt [m/s²]), with l_mt = l0 cos α0 + l_ts + l0/2 sin 2πt.
pub fn path(l0: f64, alpha0: f64, l_ts: f64, t: f64) -> (f64, f64, f64) {
    let w = 2.0 * std::f64::consts::PI;
    let (s, c) = (w * t).sin_cos();
    (l0 * alpha0.cos() + l_ts + 0.5 * l0 * s, 0.5 * l0 * w * c, -0.5 * l0 * w * w * s)
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_path_is_the_published_sinusoid() {
        let p = super::super::MuscleParams::default();
        let path = |t| super::path(p.l0, p.alpha0, p.l_ts, t);
        let (l, v, a) = path(0.25);
        // a quarter period: at the top, at rest, decelerating by l0/2 (2π)²
        assert!((l - (0.02 * (30f64.to_radians()).cos() + 0.20 + 0.01)).abs() < 1e-15, "{l}");
        assert!(v.abs() < 1e-15 && (a + 0.01 * (2.0 * std::f64::consts::PI).powi(2)).abs() < 1e-13, "{v} {a}");
        // the speed is the length's derivative (central difference)
        let h = 1e-6;
        let (lp, _, _) = path(0.1 + h);
        let (lm, _, _) = path(0.1 - h);
        assert!(((lp - lm) / (2.0 * h) - path(0.1).1).abs() < 1e-9);
    }
}
