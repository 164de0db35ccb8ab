//! The reference motion `x_des` of the chapter's tracking cost (4.0.2): normal walking from the
//! OpenSim subject01 trial (`data/opensim_subject01_walk_IK.mot`, 60 Hz, embedded at compile
//! time), mapped to this model's `q` and fitted over one whole right-leg cycle by a truncated
//! Fourier series per coordinate, so that `q`, `dq/dt` and `d²q/dt²` are analytic and smooth.
//!
//! Time `t` here is the simulation's: `t = 0` at [`START_FRACTION`] (14 %) of the right-leg
//! cycle, [`half_cycle_duration`] at [`END_FRACTION`] (62 %). The cycle is the one between the
//! two right heel strikes of the trial, [`RIGHT_HEEL_STRIKES`] (0.6183 and 1.8533 s of the IK
//! file).
//!
//! # Why a Fourier series
//! Gait is periodic, so a series of the cycle's harmonics fits it with few parameters, is
//! periodic by construction and differentiates exactly. [`HARMONICS`] = 7: the 7th harmonic of
//! the 1.235 s cycle is 5.67 Hz, the highest below the ~6 Hz low-pass cut-off that Winter
//! (Biomechanics and Motor Control of Human Movement, 4th ed. 2009, §3.4: walking kinematics
//! have ~99 % of their power below 6 Hz) uses for walking kinematics; the 8th (6.48 Hz) would
//! start to fit marker/IK noise, which the second derivative amplifies by (2π f)². The
//! least-squares fit (nalgebra SVD) uses every IK sample in the cycle once (74 samples, 15
//! coefficients per coordinate).
#![allow(clippy::needless_range_loop)] // index loops read as the formulas

use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::OnceLock;

use nalgebra::DMatrix;

use super::eom_generated::{self as eom, EomParams};
use super::skeleton::{Skeleton, NQ, NX, RIGHT_HEEL_STRIKES};

/// The IK file (degrees; columns time pelvis_tilt pelvis_tx pelvis_ty hip_flexion_r
/// knee_angle_r ankle_angle_r hip_flexion_l knee_angle_l ankle_angle_l lumbar_extension),
/// embedded so the model needs no file at run time.
pub const IK_FILE: &str = include_str!("../../../data/opensim_subject01_walk_IK.mot");

/// Fraction of the right-leg cycle at which the chapter's simulation starts (≈ left toe-off;
/// in the GRF file the left foot leaves the ground at 0.7883 s = 13.8 %).
pub const START_FRACTION: f64 = 0.14;
/// Fraction at which it ends (≈ left foot-flat; the chapter's "62 %").
pub const END_FRACTION: f64 = 0.62;
/// Harmonics of the fitted series (see the module documentation).
pub const HARMONICS: usize = 7;
/// Coefficients per coordinate: the mean, then `cos kωτ`, `sin kωτ` for k = 1..HARMONICS.
pub const N_COEFFICIENTS: usize = 2 * HARMONICS + 1;

/// Duration of the right-leg cycle, s (1.235 s).
pub fn cycle_duration() -> f64 {
    RIGHT_HEEL_STRIKES[1] - RIGHT_HEEL_STRIKES[0]
}

/// Duration of the simulated half cycle, 14 % to 62 %, s (0.5928 s).
pub fn half_cycle_duration() -> f64 {
    (END_FRACTION - START_FRACTION) * cycle_duration()
}

/// Time of the IK file at simulation time `t` (s): `t = 0` is 14 % of the cycle (0.7912 s).
pub fn file_time(t: f64) -> f64 {
    RIGHT_HEEL_STRIKES[0] + START_FRACTION * cycle_duration() + t
}

/// Percent of the right-leg gait cycle at simulation time `t`: 14 at `t = 0`, 62 at
/// [`half_cycle_duration`], wrapped into [0, 100) (a later cycle starts again at 0).
pub fn cycle_percent(t: f64) -> f64 {
    (100.0 * (START_FRACTION + t / cycle_duration())).rem_euclid(100.0)
}

// ------------------------------------------------------------------------------------------
// The IK rows and their mapping to q
// ------------------------------------------------------------------------------------------

/// Columns of an IK row used here.
const IK_TIME: usize = 0;
const IK_PELVIS_TILT: usize = 1;
const IK_HIP_R: usize = 4;
const IK_KNEE_R: usize = 5;
const IK_ANKLE_R: usize = 6;
const IK_HIP_L: usize = 7;
const IK_KNEE_L: usize = 8;
const IK_ANKLE_L: usize = 9;

/// Parse whitespace-separated numeric rows (header lines that do not parse are skipped).
pub fn parse_ik_rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .filter_map(|l| {
            let v: Result<Vec<f64>, _> = l.split_whitespace().map(str::parse::<f64>).collect();
            v.ok().filter(|v| v.len() >= 10)
        })
        .collect()
}

/// Generalized coordinates from one IK row (degrees), stance = right leg, swing = left:
/// the OpenSim sagittal angles are rotations about z (pointing right) = −n2, so a segment's
/// absolute OpenSim angle φ (pelvis_tilt, + hip, + knee, + ankle) gives `q = π/2 − φ` for
/// the long segments and `q = −φ` for the feet. The HAT takes the pelvis orientation (so the
/// model's hip flexion equals the IK hip flexion; lumbar extension is dropped: the HAT is rigid),
/// the knee flexion is `−knee_angle`, the 2-D IK has no pelvic list (`q4 = 0`). Every joint
/// angle of the model (Figure 11) is then the IK's; the stance foot's absolute angle `q1` comes
/// from the chain, and the model's foot (Winter's, with the toe pinned at the origin) puts the
/// stance heel a few mm into the ground with it (see [`turn`]).
pub fn q_from_ik_row(row: &[f64]) -> [f64; NQ] {
    let d = |i: usize| row[i].to_radians();
    let pelvis = d(IK_PELVIS_TILT);
    let th_r = pelvis + d(IK_HIP_R);
    let sh_r = th_r + d(IK_KNEE_R);
    let ft_r = sh_r + d(IK_ANKLE_R);
    let th_l = pelvis + d(IK_HIP_L);
    let sh_l = th_l + d(IK_KNEE_L);
    let ft_l = sh_l + d(IK_ANKLE_L);
    [-ft_r, FRAC_PI_2 - sh_r, FRAC_PI_2 - th_r, 0.0, FRAC_PI_2 - pelvis, FRAC_PI_2 - th_l, FRAC_PI_2 - sh_l, -ft_l]
}

/// Every row of the embedded IK file (151 rows, 0 to 2.5 s).
pub fn ik_rows() -> Vec<Vec<f64>> {
    parse_ik_rows(IK_FILE)
}

/// The samples the series is fitted to: `(time of the IK file, q)` of every row in the cycle
/// `RIGHT_HEEL_STRIKES[0] <= t < RIGHT_HEEL_STRIKES[1]` (74 rows, 0.6333 to 1.85 s).
pub fn cycle_samples() -> Vec<(f64, [f64; NQ])> {
    ik_rows()
        .iter()
        .filter(|r| r[IK_TIME] >= RIGHT_HEEL_STRIKES[0] && r[IK_TIME] < RIGHT_HEEL_STRIKES[1])
        .map(|r| (r[IK_TIME], q_from_ik_row(r)))
        .collect()
}

// ------------------------------------------------------------------------------------------
// The fitted series
// ------------------------------------------------------------------------------------------

/// The truncated Fourier series of each `q_i` in the phase `τ = file time − RIGHT_HEEL_STRIKES[0]`:
/// `q_i(τ) = c_i0 + Σ_k (c_i,2k−1 cos kωτ + c_i,2k sin kωτ)`, `ω = 2π / cycle_duration()`.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub omega: f64,
    pub coefficients: [[f64; N_COEFFICIENTS]; NQ],
}

impl Series {
    /// The least-squares fit to `samples` (file time, q) with `harmonics = HARMONICS`.
    pub fn fit(samples: &[(f64, [f64; NQ])]) -> Self {
        let omega = 2.0 * PI / cycle_duration();
        let n = samples.len();
        assert!(n > N_COEFFICIENTS, "{n} samples for {N_COEFFICIENTS} coefficients");
        let a = DMatrix::from_fn(n, N_COEFFICIENTS, |r, c| basis(omega, samples[r].0 - RIGHT_HEEL_STRIKES[0])[c]);
        let b = DMatrix::from_fn(n, NQ, |r, i| samples[r].1[i]);
        // SVD: the basis is well conditioned (near-orthogonal on equally spaced samples), so a
        // tiny singular-value cut-off only guards against a degenerate sample set.
        let x = a.svd(true, true).solve(&b, 1e-12).expect("the SVD of the design matrix has both factors");
        let mut coefficients = [[0.0; N_COEFFICIENTS]; NQ];
        for i in 0..NQ {
            for c in 0..N_COEFFICIENTS {
                coefficients[i][c] = x[(c, i)];
            }
        }
        Self { omega, coefficients }
    }

    /// `(q, dq/dt, d²q/dt²)` at file time `t_file`.
    pub fn eval(&self, t_file: f64) -> ([f64; NQ], [f64; NQ], [f64; NQ]) {
        let tau = t_file - RIGHT_HEEL_STRIKES[0];
        let mut q = [0.0; NQ];
        let mut dq = [0.0; NQ];
        let mut ddq = [0.0; NQ];
        for i in 0..NQ {
            q[i] = self.coefficients[i][0];
        }
        for k in 1..=HARMONICS {
            let w = k as f64 * self.omega;
            let (s, c) = (w * tau).sin_cos();
            for i in 0..NQ {
                let (a, b) = (self.coefficients[i][2 * k - 1], self.coefficients[i][2 * k]);
                q[i] += a * c + b * s;
                dq[i] += w * (b * c - a * s);
                ddq[i] -= w * w * (a * c + b * s);
            }
        }
        (q, dq, ddq)
    }
}

/// The basis functions at phase `tau`: 1, cos ωτ, sin ωτ, cos 2ωτ, ...
fn basis(omega: f64, tau: f64) -> [f64; N_COEFFICIENTS] {
    let mut v = [0.0; N_COEFFICIENTS];
    v[0] = 1.0;
    for k in 1..=HARMONICS {
        let (s, c) = (k as f64 * omega * tau).sin_cos();
        v[2 * k - 1] = c;
        v[2 * k] = s;
    }
    v
}

/// The series fitted to [`cycle_samples`], computed ahead of time (`gait::ahead_of_time`, whose test holds it
/// equal to [`Series::fit`]`(&cycle_samples())` bit for bit).
pub fn series() -> &'static Series {
    static S: OnceLock<Series> = OnceLock::new();
    S.get_or_init(super::ahead_of_time::series)
}

/// The reference state `[q, dq/dt]` at simulation time `t` (s; 0 at 14 % of the cycle): the
/// fitted series, with the segment angles turned by the constant [`turn`].
pub fn state(t: f64) -> [f64; NX] {
    let (q, dq, _) = series().eval(file_time(t));
    let mut x = [0.0; NX];
    x[..NQ].copy_from_slice(&q);
    x[NQ..].copy_from_slice(&dq);
    let delta = turn();
    for i in SAGITTAL {
        x[i] += delta;
    }
    x
}

/// The reference accelerations `d²q/dt²` at simulation time `t`, rad/s² (the constant turn
/// adds nothing).
pub fn acceleration(t: f64) -> [f64; NQ] {
    series().eval(file_time(t)).2
}

/// The whole-body turn of the reference about the pinned stance toe (rad, added to every
/// segment angle but the pelvic list `q4`), chosen so that at 14 % the stance heel is on the
/// ground: [`heel_on_ground_rotation`] of the series at `t = 0` with this model's segments
/// (0.0225 rad = 1.29 deg).
///
/// Why: the IK fixes the joint angles, but the absolute orientation of the chain comes with the
/// subject's foot, whose OpenSim frame is not the sole line of this model's (Winter's) foot, heel
/// and toe both 7 cm below the ankle. Mapped as it is, the flat-footed stance foot of 14 % is
/// toe-up by 1.29 deg here and puts the stance heel 4.7 mm into the ground, where its spring
/// (1.5e5 N/m) and damper push with ~700 N (0.95 BW) that the recorded motion did not have, and a
/// start from it throws the body up in the first milliseconds. A rigid turn by a constant angle
/// keeps every joint angle (so every muscle path) and every speed of the IK; only the segments'
/// angles from the horizontal move, by less than the IK's own pelvis-tilt uncertainty.
pub fn turn() -> f64 {
    static D: OnceLock<f64> = OnceLock::new();
    *D.get_or_init(|| {
        let (q, _, _) = series().eval(file_time(0.0));
        let mut x = [0.0; NX];
        x[..NQ].copy_from_slice(&q);
        heel_on_ground_rotation(&Skeleton::default().p, &x)
    })
}

/// The default start state of the simulation (the FMU's `q_start`, `qd_start`): the reference
/// at 14 % of the cycle, [`state`]`(0)`. Its contacts are consistent (see [`turn`]): the stance
/// heel is on the surface (`z = 0`, or above by rounding), so it carries no force at `t = 0`,
/// the stance foot is flat, the swing foot is in the air; speeds are the reference's.
pub fn start_state() -> [f64; NX] {
    state(0.0)
}

/// The segment angles a turn about `n2` at the pinned toe adds to: all but the pelvic list
/// `q4` (with `q4 = 0`, the tilted plane of `q5..q8` is the sagittal plane).
const SAGITTAL: [usize; 7] = [0, 1, 2, 4, 5, 6, 7];

/// The angle (rad) of the turn about the pinned stance toe (adding it to every segment angle
/// but `q4`) that puts the stance heel at `z = 0`, or just above it (by rounding: never below).
/// Newton's method on the heel height: turning by `dδ` moves a point `p` by `n2 × p dδ`, so
/// `dz/dδ = −x` (x forward of the toe). Needs `q4 = 0` (no pelvic list), as in the reference.
pub fn heel_on_ground_rotation(p: &EomParams, x: &[f64; NX]) -> f64 {
    assert!(x[3] == 0.0, "a turn about n2 keeps the model's form only without pelvic list (q4 = {})", x[3]);
    let mut q = [0.0; NQ];
    q.copy_from_slice(&x[..NQ]);
    let heel = |d: f64| {
        let mut qd = q;
        for i in SAGITTAL {
            qd[i] += d;
        }
        eom::point_positions(p, &qd)[eom::STANCE_HEEL]
    };
    let mut delta = 0.0;
    for _ in 0..20 {
        let h = heel(delta);
        if h[2].abs() < 1e-15 {
            break;
        }
        delta += h[2] / h[0];
    }
    // never below the surface (a heel at -1e-17 m would already feel the damper): step up by
    // rounding-sized turns
    for _ in 0..100 {
        let h = heel(delta);
        if h[2] >= 0.0 {
            break;
        }
        delta -= 1e-16 * h[0].signum();
    }
    delta
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::skeleton::{joint_angles, JOINT_NAMES, J_ST_ANKLE, J_ST_HIP, J_ST_KNEE};

    /// RMS of series − sample over the cycle, per coordinate, rad.
    fn rms_residuals() -> [f64; NQ] {
        let samples = cycle_samples();
        let mut rms = [0.0; NQ];
        for (t, q) in &samples {
            let (f, _, _) = series().eval(*t);
            for i in 0..NQ {
                rms[i] += (f[i] - q[i]).powi(2);
            }
        }
        rms.map(|s| (s / samples.len() as f64).sqrt())
    }

    #[test]
    fn the_embedded_file_is_the_one_in_data() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../data/opensim_subject01_walk_IK.mot");
        let text = std::fs::read_to_string(path).expect("data/ of the repository");
        assert_eq!(text, IK_FILE);
        assert!(IK_FILE.lines().nth(10).unwrap().starts_with("time\tpelvis_tilt\tpelvis_tx\tpelvis_ty\thip_flexion_r\tknee_angle_r\tankle_angle_r\thip_flexion_l\tknee_angle_l\tankle_angle_l\tlumbar_extension"));
        assert_eq!(ik_rows().len(), 151);
        let s = cycle_samples();
        assert_eq!(s.len(), 74);
        assert!((s[0].0 - 38.0 / 60.0).abs() < 1e-6 && (s[73].0 - 111.0 / 60.0).abs() < 1e-6);
    }

    #[test]
    fn timing() {
        assert!((cycle_duration() - 1.235).abs() < 1e-12);
        assert!((half_cycle_duration() - 0.48 * 1.235).abs() < 1e-12);
        assert!((file_time(0.0) - 0.7912).abs() < 1e-9);
        assert!((cycle_percent(0.0) - 14.0).abs() < 1e-9);
        assert!((cycle_percent(half_cycle_duration()) - 62.0).abs() < 1e-9);
        assert!((cycle_percent(cycle_duration()) - 14.0).abs() < 1e-9);
        assert!((cycle_percent(0.9 * cycle_duration()) - 4.0).abs() < 1e-9);
    }

    /// The fit against the 74 raw samples of the cycle. Measured RMS (7 harmonics): stance foot
    /// q1 0.43 deg, swing foot q8 0.40 deg (the feet sum four IK angles, and keep a ~7.5 Hz
    /// ripple that the 5.7 Hz series does not follow), the other segments 0.12-0.17 deg; q4 is
    /// 0. Bound: 0.5 deg for the feet, 0.25 deg for the rest.
    #[test]
    fn the_series_fits_the_ik_samples() {
        let rms = rms_residuals();
        eprintln!("RMS residuals, deg: {:?}", rms.map(|r| (r.to_degrees() * 1e3).round() / 1e3));
        for i in 0..NQ {
            let bound = if i == 0 || i == 7 { 0.5 } else { 0.25 };
            assert!(rms[i].to_degrees() < bound, "q{}: RMS {} deg", i + 1, rms[i].to_degrees());
        }
        assert_eq!(rms[3], 0.0);
        // the largest single deviation stays below 1.5 deg (measured 1.2, stance foot at 66 %)
        for (t, q) in cycle_samples() {
            let (f, _, _) = series().eval(t);
            for i in 0..NQ {
                assert!((f[i] - q[i]).abs().to_degrees() < 1.5, "q{} at {t} s", i + 1);
            }
        }
    }

    /// `state`'s speeds and `acceleration` against central differences of the series itself
    /// (h = 1e-5 s: truncation h² q⁽⁴⁾/6 ~ 3e-7 rad/s² at the 7th harmonic, rounding ~1e-10).
    #[test]
    fn derivatives_are_those_of_the_series() {
        let h = 1e-5;
        for k in 0..40 {
            let t = -0.2 + k as f64 * 0.04;
            let (x, xp, xm) = (state(t), state(t + h), state(t - h));
            let a = acceleration(t);
            for i in 0..NQ {
                let dq = (xp[i] - xm[i]) / (2.0 * h);
                assert!((dq - x[NQ + i]).abs() < 1e-6 * (1.0 + x[NQ + i].abs()), "dq{} at {t}: {dq} vs {}", i + 1, x[NQ + i]);
                let ddq = (xp[NQ + i] - xm[NQ + i]) / (2.0 * h);
                assert!((ddq - a[i]).abs() < 1e-6 * (1.0 + a[i].abs()), "ddq{} at {t}: {ddq} vs {}", i + 1, a[i]);
                let second = (xp[i] - 2.0 * x[i] + xm[i]) / (h * h);
                assert!((second - a[i]).abs() < 1e-3 * (1.0 + a[i].abs()), "q{}'' at {t}: {second} vs {}", i + 1, a[i]);
            }
        }
    }

    /// Periodic by construction; and the trial itself nearly so: the series at the two heel
    /// strikes (one cycle apart) is within 1.5 deg of the sample nearest each.
    #[test]
    fn the_reference_is_periodic() {
        let t_hs = RIGHT_HEEL_STRIKES[0] - file_time(0.0);
        for k in 0..25 {
            let t = t_hs + k as f64 * 0.05;
            let (a, b) = (state(t), state(t + cycle_duration()));
            for i in 0..NX {
                assert!((a[i] - b[i]).abs() < 1e-9 * (1.0 + a[i].abs()), "x{i} at {t}");
            }
        }
        let rows = ik_rows();
        for hs in RIGHT_HEEL_STRIKES {
            let r = rows.iter().min_by(|a, b| (a[0] - hs).abs().total_cmp(&(b[0] - hs).abs())).unwrap();
            let (f, _, _) = series().eval(r[0]);
            let q = q_from_ik_row(r);
            for i in 0..NQ {
                assert!((f[i] - q[i]).abs().to_degrees() < 1.5, "q{} at heel strike {hs}: {} deg off", i + 1, (f[i] - q[i]).to_degrees());
            }
        }
    }

    /// REFERENCE-DATA §3 at 14 % (right leg, from the raw IK, rounded to 0.1 deg): hip 14.3,
    /// knee 22.2, ankle 1.5 deg; the series is within 0.5 deg (measured: ankle 1.83 deg).
    #[test]
    fn joint_angles_at_14_percent() {
        let x = state(0.0);
        let mut q = [0.0; NQ];
        q.copy_from_slice(&x[..NQ]);
        let th = joint_angles(&q);
        for (j, want) in [(J_ST_HIP, 14.3), (J_ST_KNEE, 22.2), (J_ST_ANKLE, 1.5)] {
            assert!((th[j].to_degrees() - want).abs() < 0.5, "{}: {}", JOINT_NAMES[j], th[j].to_degrees());
        }
        assert!(x.iter().all(|v| v.is_finite()) && x[3] == 0.0 && x[NQ + 3] == 0.0);
    }

    /// The default start: on the reference, the stance heel on the surface (not below it), so
    /// that no heel force acts at t = 0 (the old start, the IK mapped without the turn, had the
    /// heel 4.7 mm deep and 706 N on it, 0.95 BW); the joint angles and speeds are the series'.
    #[test]
    fn the_start_has_the_stance_heel_on_the_ground() {
        let s = Skeleton::default();
        let x = start_state();
        assert_eq!(x, state(0.0));
        let (mut q, mut u) = ([0.0; NQ], [0.0; NQ]);
        q.copy_from_slice(&x[..NQ]);
        u.copy_from_slice(&x[NQ..]);
        let (st, sw) = s.heel_heights(&q);
        assert!((0.0..1e-12).contains(&st), "stance heel at {st} m");
        assert!(sw > 0.1, "swing heel at {sw} m");
        // heel and toe are both 7 cm below the ankle: on the ground means a flat stance foot
        assert!(q[0].abs() < 1e-12, "q1 = {}", q[0]);
        let e = s.evaluate(&x, &[0.0; NQ]).unwrap();
        assert_eq!(e.loads.stance_heel_force, [0.0; 3]);
        assert_eq!(e.loads.swing_heel_force, [0.0; 3]);
        // the turn: 1.29 deg, the same for every segment angle; the joint angles are the series'
        let (raw, draw, _) = series().eval(file_time(0.0));
        assert!((turn().to_degrees() - 1.29).abs() < 0.01, "turn {} deg", turn().to_degrees());
        for i in 0..NQ {
            let d = if i == 3 { 0.0 } else { turn() };
            assert!((q[i] - raw[i] - d).abs() < 1e-15, "q{}", i + 1);
            assert_eq!(u[i], draw[i]);
        }
        let mut q_raw = [0.0; NQ];
        q_raw.copy_from_slice(&raw);
        let (a, b) = (joint_angles(&q), joint_angles(&q_raw));
        for j in 0..a.len() {
            assert!((a[j] - b[j]).abs() < 1e-14, "{}", JOINT_NAMES[j]);
        }
        // without the turn the heel would be 4.7 mm deep
        let (st_raw, _) = s.heel_heights(&q_raw);
        assert!((st_raw + 0.0047).abs() < 0.0001, "unturned stance heel at {st_raw} m");
    }
}
