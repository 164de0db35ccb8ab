//! The joint angles of the chapter's Figure 11 from the generalized coordinates, and back; joint moments as
//! generalized forces.

#![allow(clippy::needless_range_loop)] // index loops read as the formulas

use std::f64::consts::FRAC_PI_2;

use super::NQ;

/// Indices of the joint angles / joint moments.
pub const J_ST_ANKLE: usize = 0;
pub const J_ST_KNEE: usize = 1;
pub const J_ST_HIP: usize = 2;
pub const J_ST_HIP_ABD: usize = 3;
pub const J_SW_HIP: usize = 4;
pub const J_SW_KNEE: usize = 5;
pub const J_SW_ANKLE: usize = 6;
pub const N_JOINTS: usize = 7;
pub const JOINT_NAMES: [&str; N_JOINTS] = [
    "stance_ankle_dorsiflexion",
    "stance_knee_flexion",
    "stance_hip_flexion",
    "stance_hip_abduction",
    "swing_hip_flexion",
    "swing_knee_flexion",
    "swing_ankle_dorsiflexion",
];

/// `∂θ_j/∂q_i` of the joint angles (constant): θ = JOINT_GRADIENT q + JOINT_OFFSET.
pub const JOINT_GRADIENT: [[f64; NQ]; N_JOINTS] = [
    [-1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], // stance ankle dorsiflexion q2 - q1 - pi/2
    [0.0, 1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0], // stance knee flexion q2 - q3
    [0.0, 0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0], // stance hip flexion q5 - q3
    [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0],  // stance hip abduction q4
    [0.0, 0.0, 0.0, 0.0, 1.0, -1.0, 0.0, 0.0], // swing hip flexion q5 - q6
    [0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 1.0, 0.0], // swing knee flexion q7 - q6
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, -1.0], // swing ankle dorsiflexion q7 - q8 - pi/2
];
pub const JOINT_OFFSET: [f64; N_JOINTS] = [-FRAC_PI_2, 0.0, 0.0, 0.0, 0.0, 0.0, -FRAC_PI_2];

/// Joint angles (rad), flexion / dorsiflexion / abduction positive.
pub fn joint_angles(q: &[f64; NQ]) -> [f64; N_JOINTS] {
    let mut th = JOINT_OFFSET;
    for (j, row) in JOINT_GRADIENT.iter().enumerate() {
        th[j] += row.iter().zip(q).map(|(g, q)| g * q).sum::<f64>();
    }
    th
}

/// Joint angular rates (rad/s).
pub fn joint_rates(u: &[f64; NQ]) -> [f64; N_JOINTS] {
    let mut w = [0.0; N_JOINTS];
    for (j, row) in JOINT_GRADIENT.iter().enumerate() {
        w[j] = row.iter().zip(u).map(|(g, u)| g * u).sum::<f64>();
    }
    w
}

/// Generalized forces of joint moments (N m, positive in the direction of increasing joint
/// angle): `Q = Σ_j M_j ∂θ_j/∂q`.
pub fn joint_moments_to_generalized(m: &[f64; N_JOINTS]) -> [f64; NQ] {
    let mut qf = [0.0; NQ];
    for (j, row) in JOINT_GRADIENT.iter().enumerate() {
        for i in 0..NQ {
            qf[i] += m[j] * row[i];
        }
    }
    qf
}

/// The inverse of [`joint_angles`] given the stance foot angle `q1` and the HAT angle `q5`
/// (absolute), and the pelvic list `q4`.
pub fn q_from_joint_angles(q1: f64, q4: f64, q5: f64, th: &[f64; N_JOINTS]) -> [f64; NQ] {
    let q2 = q1 + FRAC_PI_2 + th[J_ST_ANKLE];
    let q3 = q2 - th[J_ST_KNEE];
    let q6 = q5 - th[J_SW_HIP];
    let q7 = q6 + th[J_SW_KNEE];
    let q8 = q7 - FRAC_PI_2 - th[J_SW_ANKLE];
    // th[J_ST_HIP] = q5 - q3 and th[J_ST_HIP_ABD] = q4 are then implied, not free.
    [q1, q2, q3, q4, q5, q6, q7, q8]
}
