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
    (
        "glut_med1",
        819.0,
        0.0535,
        0.078,
        8.0,
        [-0.0408, 0.0304, 0.1209],
        [-0.0218, -0.0117, 0.0555],
    ),
    (
        "glut_med2",
        573.0,
        0.0845,
        0.053,
        0.0,
        [-0.0855, 0.0445, 0.0766],
        [-0.0258, -0.0058, 0.0527],
    ),
    (
        "glut_med3",
        653.0,
        0.0646,
        0.053,
        19.0,
        [-0.1223, 0.0105, 0.0648],
        [-0.0309, -0.0047, 0.0518],
    ),
    (
        "glut_min1",
        270.0,
        0.0680,
        0.016,
        10.0,
        [-0.0467, -0.008, 0.1056],
        [-0.0072, -0.0104, 0.056],
    ),
    (
        "glut_min2",
        285.0,
        0.0560,
        0.026,
        0.0,
        [-0.0633, -0.0065, 0.0991],
        [-0.0096, -0.0104, 0.056],
    ),
    (
        "glut_min3",
        323.0,
        0.0380,
        0.051,
        1.0,
        [-0.0834, -0.0063, 0.0856],
        [-0.0135, -0.0083, 0.055],
    ),
];

/// The gluteus medius/minimus group: F0 = sum of the six parts (2923 N); l0, l_ts, pennation,
/// origin and insertion = F0-weighted means of the parts (the group acts like its strong parts).
pub(crate) fn gluteus_group() -> (f64, f64, f64, f64, V3, V3) {
    let f0: f64 = GLUTEI.iter().map(|g| g.1).sum();
    let mean =
        |f: &dyn Fn(&GluteusPart) -> f64| GLUTEI.iter().map(|g| g.1 * f(g)).sum::<f64>() / f0;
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
                path: vec![
                    pt(sha, tibia([-0.0024, -0.1533, 0.0071], len)),
                    pt(ft, calcn([0.0, 0.031, -0.0053])),
                ],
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
                source: "gait10dof18musc hamstrings_r (bifemlh path: P1 pelvis, P2, P3 tibia); knee part by the REFERENCE-DATA moment-arm table",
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
