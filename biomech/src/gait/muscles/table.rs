//! The ten musculotendon actuators: parameters and path points, with their sources.
//!
//! Path points are entered as printed in the OpenSim model files (body frame, m) and mapped to
//! this model's segment frames by the functions below, so every number can be checked against
//! its source line:
//! - `opensim_gait10dof18musc.osim` (right leg) for soleus, gastrocnemius, vasti, iliopsoas,
//!   tibialis anterior (the dorsiflexors) and hamstrings;
//! - gait2392 (Delp 1990 lineage; path points as listed from `gait2392_thelen2003muscle.osim` in
//!   github mechanist01/FPMT-vis `constants/musclePaths.ts`) for the gluteus medius/minimus,
//!   which gait10dof18musc lacks.

use std::f64::consts::PI;

use super::kinematics::{add, sub, Frame, Joint, SegmentLengths, GAIT10_SHANK, GAIT10_THIGH, V3};
use super::{GaitMuscle, KneeMomentArm, Leg, PathPoint};
use crate::muscle::spline::NaturalCubicSpline;

/// Right hip centre in the gait10/gait2392 pelvis frame (joint `hip_r`).
const HIP_R_IN_PELVIS: V3 = [-0.0707, -0.0661, 0.0835];
/// Calcaneus origin in the talus frame (= ankle centre) (joint `subtalar_r`).
const CALCN_IN_TALUS: V3 = [-0.04877, -0.04195, 0.00792];

/// OpenSim axes (x anterior, y proximal, z right) -> ours for a leg segment or the pelvis
/// (x distal = "down" when upright, y left, z anterior): `(−y, −z, x)`, a proper rotation.
fn leg_axes(p: V3, along: f64) -> V3 {
    [-p[1] * along, -p[2], p[0]]
}

/// A `femur_r` point in the thigh frame; the long-axis coordinate is scaled by
/// thigh / 0.396 (gait10's femur length) so that points keep their place relative to the knee.
pub(crate) fn femur(p: V3, len: &SegmentLengths) -> V3 {
    leg_axes(p, len.thigh / GAIT10_THIGH)
}
/// A `tibia_r` point in the shank frame, long axis scaled by shank / 0.43.
pub(crate) fn tibia(p: V3, len: &SegmentLengths) -> V3 {
    leg_axes(p, len.shank / GAIT10_SHANK)
}
/// A `pelvis` point in the pelvis frame of the right hip (origin at the hip centre); no scaling.
pub(crate) fn pelvis(p: V3) -> V3 {
    leg_axes(sub(p, HIP_R_IN_PELVIS), 1.0)
}
/// A `calcn_r` point in the foot frame (origin at the ankle; x forward along the sole, y left,
/// z up); no scaling (the Winter foot 0.21 m heel to toe is close to gait10's).
pub(crate) fn calcn(p: V3) -> V3 {
    let t = add(p, CALCN_IN_TALUS);
    [t[0], -t[2], t[1]]
}
/// A shank point expressed in the thigh frame at knee flexion 0 (both frames then coincide in
/// orientation, the shank origin at thigh-local x = thigh length).
fn shank_to_thigh_at_extension(p: V3, len: &SegmentLengths) -> V3 {
    [p[0] + len.thigh, p[1], p[2]]
}
fn thigh_to_shank_at_extension(p: V3, len: &SegmentLengths) -> V3 {
    [p[0] - len.thigh, p[1], p[2]]
}

/// Effective knee moment arms of REFERENCE-DATA §3 (computed from gait10 as −dL/dq), mm,
/// + = extension, at knee flexion 0, 10, 20, 30, 45, 60, 75, 90 deg.
const KNEE_FLEXION_DEG: [f64; 8] = [0.0, 10.0, 20.0, 30.0, 45.0, 60.0, 75.0, 90.0];
const VASTI_ARM_MM: [f64; 8] = [48.7, 44.9, 45.8, 44.7, 41.5, 37.3, 32.1, 27.7];
const HAMSTRINGS_ARM_MM: [f64; 8] = [-27.5, -31.5, -34.0, -34.8, -33.9, -30.6, -25.1, -17.4];
const GASTROC_ARM_MM: [f64; 8] = [-21.4, -22.5, -23.2, -20.9, -18.1, -17.8, -16.2, -14.1];

fn knee_curve(name: &str, leg: Leg, mm: &[f64; 8]) -> KneeMomentArm {
    let x: Vec<f64> = KNEE_FLEXION_DEG.iter().map(|d| d * PI / 180.0).collect();
    let y: Vec<f64> = mm.iter().map(|v| v * 1e-3).collect();
    let curve = NaturalCubicSpline::new(name, &x, &y).expect("the knee moment-arm table is valid");
    let joint = match leg {
        Leg::Stance => Joint::StanceKnee,
        Leg::Swing => Joint::SwingKnee,
    };
    KneeMomentArm::new(joint, curve)
}

/// gait2392 gluteus medius 1-3 and minimus 1-3: F0 N (REFERENCE-DATA §3), l0 m, l_ts m,
/// pennation deg (gait2392 / Delp 1990 parameter values; checked against a public listing of
/// the gait2392 parameters), origin (pelvis) and insertion (femur_r) in OpenSim body
/// coordinates (`gait2392_thelen2003muscle.osim`, see the module header).
type GluteusPart = (&'static str, f64, f64, f64, f64, V3, V3);
const GLUTEI: [GluteusPart; 6] = [
    ("glut_med1", 819.0, 0.0535, 0.078, 8.0, [-0.0408, 0.0304, 0.1209], [-0.0218, -0.0117, 0.0555]),
    ("glut_med2", 573.0, 0.0845, 0.053, 0.0, [-0.0855, 0.0445, 0.0766], [-0.0258, -0.0058, 0.0527]),
    ("glut_med3", 653.0, 0.0646, 0.053, 19.0, [-0.1223, 0.0105, 0.0648], [-0.0309, -0.0047, 0.0518]),
    ("glut_min1", 270.0, 0.0680, 0.016, 10.0, [-0.0467, -0.008, 0.1056], [-0.0072, -0.0104, 0.056]),
    ("glut_min2", 285.0, 0.0560, 0.026, 0.0, [-0.0633, -0.0065, 0.0991], [-0.0096, -0.0104, 0.056]),
    ("glut_min3", 323.0, 0.0380, 0.051, 1.0, [-0.0834, -0.0063, 0.0856], [-0.0135, -0.0083, 0.055]),
];

/// The gluteus medius/minimus group: F0 = sum of the six parts (2923 N); l0, l_ts, pennation,
/// origin and insertion = F0-weighted means of the parts (the group acts like its strong parts).
pub(crate) fn gluteus_group() -> (f64, f64, f64, f64, V3, V3) {
    let f0: f64 = GLUTEI.iter().map(|g| g.1).sum();
    let mean = |f: &dyn Fn(&GluteusPart) -> f64| GLUTEI.iter().map(|g| g.1 * f(g)).sum::<f64>() / f0;
    let l0 = mean(&|g| g.2);
    let lts = mean(&|g| g.3);
    let pen = mean(&|g| g.4) * PI / 180.0;
    let o = [mean(&|g| g.5[0]), mean(&|g| g.5[1]), mean(&|g| g.5[2])];
    let i = [mean(&|g| g.6[0]), mean(&|g| g.6[1]), mean(&|g| g.6[2])];
    (f0, l0, lts, pen, o, i)
}

fn pt(frame: Frame, local: V3) -> PathPoint {
    PathPoint { frame, local }
}

/// The table of the ten actuators for segment dimensions `len`, in the order
/// stance soleus, gastrocnemius, vasti, gluteus medius/minimus, iliopsoas; swing dorsiflexors,
/// hamstrings, vasti, gluteus medius/minimus, iliopsoas.
///
/// Stance = right leg, swing = left leg (the simulated half cycle runs 14 %, left toe-off, to
/// 62 %, left foot-flat). Swing-leg points are the right-leg data mirrored (y -> −y).
pub fn gait_muscles(len: &SegmentLengths) -> Vec<GaitMuscle> {
    use Frame::*;
    let deg = PI / 180.0;
    let mut out = Vec::with_capacity(10);
    for leg in [Leg::Stance, Leg::Swing] {
        let (pel, thi, sha, ft) = match leg {
            Leg::Stance => (StancePelvis, StanceThigh, StanceShank, StanceFoot),
            Leg::Swing => (SwingPelvis, SwingThigh, SwingShank, SwingFoot),
        };
        let mut push = |m: GaitMuscle| out.push(m.mirrored_if(leg));
        // --- gait10 paths (right leg), mapped ---
        if leg == Leg::Stance {
            push(GaitMuscle {
                name: "soleus",
                leg,
                f0: 5137.0,
                l0: 0.05,
                l_ts: 0.25,
                pennation: 25.0 * deg,
                path: vec![pt(sha, tibia([-0.0024, -0.1533, 0.0071], len)), pt(ft, calcn([0.0, 0.031, -0.0053]))],
                knee: None,
                knee_break: None,
                source: "gait10dof18musc soleus_r: F0/l0/l_ts/pennation and path points P1 (tibia), P2 (calcn)",
            });
            // femur P1 -> femur P2 (conditional point, active for flexion < 45 deg, kept) |knee|
            // P2's image in the shank frame -> calcn P3.
            let p2 = femur([-0.03, -0.4022, -0.0258], len);
            push(GaitMuscle {
                name: "gastrocnemius",
                leg,
                f0: 2500.0,
                l0: 0.06,
                l_ts: 0.39,
                pennation: 17.0 * deg,
                path: vec![
                    pt(thi, femur([-0.019, -0.3929, -0.0235], len)),
                    pt(thi, p2),
                    pt(sha, thigh_to_shank_at_extension(p2, len)),
                    pt(ft, calcn([0.0, 0.031, -0.0053])),
                ],
                knee: Some(knee_curve("gastrocnemius knee moment arm", leg, &GASTROC_ARM_MM)),
                knee_break: Some(1),
                source: "gait10dof18musc gastroc_r (med_gas path P1, P2 femur, P3 calcn); knee part by the REFERENCE-DATA moment-arm table",
            });
        } else {
            push(GaitMuscle {
                name: "dorsiflexors",
                leg,
                f0: 3000.0,
                l0: 0.098,
                l_ts: 0.223,
                pennation: 5.0 * deg,
                path: vec![
                    pt(sha, tibia([0.0179, -0.1624, 0.0115], len)),
                    pt(sha, tibia([0.0329, -0.3951, -0.0177], len)),
                    pt(ft, calcn([0.1166, 0.0178, -0.0305])),
                ],
                knee: None,
                knee_break: None,
                source: "gait10dof18musc tib_ant_r (the group is tibialis anterior alone; gait2392's ext_dig/ext_hal not added): P1, P2 tibia, P3 calcn",
            });
            // pelvis P1 -> image of tibia P2 in the thigh frame |knee| tibia P2 -> tibia P3.
            let p2 = tibia([-0.0301, -0.036, 0.02943], len);
            push(GaitMuscle {
                name: "hamstrings",
                leg,
                f0: 2700.0,
                l0: 0.109,
                l_ts: 0.326,
                pennation: 0.0,
                path: vec![
                    pt(pel, pelvis([-0.12596, -0.10257, 0.06944])),
                    pt(thi, shank_to_thigh_at_extension(p2, len)),
                    pt(sha, p2),
                    pt(sha, tibia([-0.0234, -0.0563, 0.0343], len)),
                ],
                knee: Some(knee_curve("hamstrings knee moment arm", leg, &HAMSTRINGS_ARM_MM)),
                knee_break: Some(1),
                source:
                    "gait10dof18musc hamstrings_r (bifemlh path: P1 pelvis, P2, P3 tibia); knee part by the REFERENCE-DATA moment-arm table",
            });
        }
        // Vasti: femur P1, P2 -> tibia P4 (moving point, at knee angle 0: 0.0554632,
        // 0.0252923, 0.0018); P3 (active beyond 81 deg flexion) is not on the extended path.
        let p4 = tibia([0.0554632, 0.0252923, 0.0018], len);
        push(GaitMuscle {
            name: "vasti",
            leg,
            f0: 5000.0,
            l0: 0.087,
            l_ts: 0.136,
            pennation: 3.0 * deg,
            path: vec![
                pt(thi, femur([0.029, -0.1924, 0.031], len)),
                pt(thi, femur([0.0335, -0.2084, 0.0285], len)),
                pt(thi, shank_to_thigh_at_extension(p4, len)),
                pt(sha, p4),
            ],
            knee: Some(knee_curve("vasti knee moment arm", leg, &VASTI_ARM_MM)),
            knee_break: Some(2),
            source: "gait10dof18musc vasti_r (vas_int path P1, P2 femur, P4 tibia at full extension); knee part by the REFERENCE-DATA moment-arm table",
        });
        let (f0, l0, lts, pen, o, i) = gluteus_group();
        push(GaitMuscle {
            name: "gluteus medius/minimus",
            leg,
            f0,
            l0,
            l_ts: lts,
            pennation: pen,
            path: vec![pt(pel, pelvis(o)), pt(thi, femur(i, len))],
            knee: None,
            knee_break: None,
            source: "gait2392 glut_med1-3 + glut_min1-3: F0 summed, l0/l_ts/pennation/points F0-weighted means",
        });
        push(GaitMuscle {
            name: "iliopsoas",
            leg,
            f0: 2342.0,
            l0: 0.10,
            l_ts: 0.16,
            pennation: 8.0 * deg,
            path: vec![
                pt(pel, pelvis([-0.0647, 0.0887, 0.0289])),
                pt(pel, pelvis([-0.0238, -0.057, 0.0759])),
                // Conditional point, active for hip flexion in [-90, 45] deg: always kept.
                pt(pel, pelvis([-0.0288, -0.0805, 0.0816])),
                pt(thi, femur([0.0016, -0.0507, 0.0038], len)),
                pt(thi, femur([-0.0188, -0.0597, 0.0104], len)),
            ],
            knee: None,
            knee_break: None,
            source: "gait10dof18musc iliopsoas_r (psoas path P1-P3 pelvis, P4, P5 femur)",
        });
    }
    out
}

// ------------------------------------------------------------------------------------------
// Actuator lengths fitted to this skeleton
// ------------------------------------------------------------------------------------------

/// Tendon force (F_t/F0) at which the fitted fibre-length range is centred on l0: 0.25, the
/// middle of [`FIT_FORCES`] (a moderate force; tendon strain 1.35 % on the generic tendon).
pub const FIT_FORCE: f64 = 0.25;
/// Tendon forces (F_t/F0) over which the fibres must stay in [`FIBRE_BAND`]: 0 (slack) to 0.5,
/// about the peak F_t/F0 of the chapter's Figure 13 for most groups.
pub const FIT_FORCES: (f64, f64) = (0.0, 0.5);
/// Normalised fibre lengths l_m/l0 to stay within: 0.6-1.4, where the SIMM active force-length
/// curve is above 0.55 and the passive force below 0.2 F0 (slack at 1.13 l0).
pub const FIBRE_BAND: (f64, f64) = (0.6, 1.4);
/// Reference samples over the simulated half cycle (14-62 %): one per 2.5 ms of its 0.593 s.
pub const FIT_SAMPLES: usize = 238;

/// What [`fit_to_reference`] did to one actuator.
#[derive(Debug, Clone, PartialEq)]
pub struct LengthFit {
    pub name: &'static str,
    pub leg: Leg,
    /// l_ts and l0 of the source table (gait10dof18musc / gait2392), m.
    pub l_ts_source: f64,
    pub l0_source: f64,
    /// The fitted values, m (l0 is the source's unless the excursion needed more).
    pub l_ts: f64,
    pub l0: f64,
    /// Shortest and longest path along the reference, 14-62 %, m.
    pub l_mt_range: (f64, f64),
    /// Shortest and longest fibre (l_m/l0) along it with the fitted values, over tendon forces
    /// [`FIT_FORCES`] (shortest at the largest force).
    pub fibre_range: (f64, f64),
}

/// Fibre length (m) at path length `l_mt` with the tendon at strain `eps`: the muscle module's
/// constant-thickness pennation, `l_m = sqrt(x² + (l0 sin α0)²)`, `x = l_mt − l_ts (1 + ε)`.
fn fibre_length(l_mt: f64, l_ts: f64, eps: f64, l0: f64, alpha0: f64) -> f64 {
    let x = l_mt - l_ts * (1.0 + eps);
    let w = l0 * alpha0.sin();
    (x.max(0.0).powi(2) + w * w).sqrt()
}

/// The tendon slack length that centres the fibre range on `l0` (geometric midpoint: the mean
/// of the shortest and longest fibre is l0) for paths from `l_mt.0` to `l_mt.1` with the tendon
/// at [`FIT_FORCE`]. The midpoint falls as `l_ts` grows; bisection on `l_ts`.
pub fn centred_tendon_slack_length(l_mt: (f64, f64), l0: f64, alpha0: f64) -> f64 {
    let eps = crate::muscle::curves::generic_tendon().length(FIT_FORCE);
    let mid = |l_ts: f64| 0.5 * (fibre_length(l_mt.0, l_ts, eps, l0, alpha0) + fibre_length(l_mt.1, l_ts, eps, l0, alpha0)) - l0;
    let (mut lo, mut hi) = (0.0, l_mt.0 / (1.0 + eps));
    if mid(hi) > 0.0 {
        // even a tendon as long as the shortest path leaves the fibres too long: the longest
        // tendon (the fibre then spans zero projection at the shortest path)
        return hi;
    }
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if mid(m) > 0.0 {
            lo = m;
        } else {
            hi = m;
        }
    }
    0.5 * (lo + hi)
}

/// Shortest and longest l_m/l0 over the path range and the tendon forces [`FIT_FORCES`].
pub fn fibre_range(l_mt: (f64, f64), l_ts: f64, l0: f64, alpha0: f64) -> (f64, f64) {
    let t = crate::muscle::curves::generic_tendon();
    let (e_lo, e_hi) = (t.length(FIT_FORCES.0), t.length(FIT_FORCES.1));
    (fibre_length(l_mt.0, l_ts, e_hi, l0, alpha0) / l0, fibre_length(l_mt.1, l_ts, e_lo, l0, alpha0) / l0)
}

/// `(l_ts, l0)` for an actuator whose path runs from `l_mt.0` to `l_mt.1`: `l_ts` by
/// [`centred_tendon_slack_length`]; if the fibres then leave [`FIBRE_BAND`] over [`FIT_FORCES`]
/// (the excursion is too large for the source's l0), l0 is scaled up (F0, α0 kept; the fibre
/// width l0 sin α0 scales with it) by the ratio of the largest normalised deviation from 1 to
/// the band's half-width 0.4 (plus 1 %), and `l_ts` re-centred, until they fit.
pub fn fit_lengths(l_mt: (f64, f64), l0_source: f64, alpha0: f64) -> (f64, f64) {
    let mut l0 = l0_source;
    for _ in 0..50 {
        let l_ts = centred_tendon_slack_length(l_mt, l0, alpha0);
        let (lo, hi) = fibre_range(l_mt, l_ts, l0, alpha0);
        if lo >= FIBRE_BAND.0 && hi <= FIBRE_BAND.1 {
            return (l_ts, l0);
        }
        let half = 0.5 * (FIBRE_BAND.1 - FIBRE_BAND.0);
        l0 *= 1.01 * ((hi - 1.0).max(1.0 - lo) / half).max(1.0);
    }
    panic!("no l0 fits the path range {l_mt:?} (source l0 {l0_source} m)")
}

/// The procedure of the chapter's "lengths estimated so that the muscle maintained an
/// appropriate length throughout the gait cycle", for this skeleton (Winter's 76 kg segments,
/// where the source tables' l_ts belong to gait10dof18musc / gait2392 bodies): for each actuator
/// the path length is sampled along the reference motion over the simulated half cycle
/// (`reference::state` at [`FIT_SAMPLES`] + 1 times from 14 % to 62 %, both legs as the model
/// moves them) and `(l_ts, l0)` set by [`fit_lengths`]. F0 and α0 are the sources'.
pub fn fit_to_reference(muscles: &mut [GaitMuscle], len: &SegmentLengths) -> Vec<LengthFit> {
    use crate::gait::reference;
    let poses: Vec<_> = (0..=FIT_SAMPLES)
        .map(|i| {
            let x = reference::state(reference::half_cycle_duration() * i as f64 / FIT_SAMPLES as f64);
            let mut q = [0.0; 8];
            q.copy_from_slice(&x[..8]);
            super::SegmentPoses::from_q(&q, len)
        })
        .collect();
    muscles
        .iter_mut()
        .map(|m| {
            let l: Vec<f64> = poses.iter().map(|p| m.length(p)).collect();
            let range = (l.iter().cloned().fold(f64::MAX, f64::min), l.iter().cloned().fold(f64::MIN, f64::max));
            let (l_ts_source, l0_source) = (m.l_ts, m.l0);
            let (l_ts, l0) = fit_lengths(range, m.l0, m.pennation);
            m.l_ts = l_ts;
            m.l0 = l0;
            LengthFit {
                name: m.name,
                leg: m.leg,
                l_ts_source,
                l0_source,
                l_ts,
                l0,
                l_mt_range: range,
                fibre_range: fibre_range(range, l_ts, l0, m.pennation),
            }
        })
        .collect()
}
