//! Segment parameters of the 76 kg, 1.80 m male (Winter) and the model's total mass.

use crate::gait::eom_generated::EomParams;

/// Mass scale from the 75 kg model of the sources to the chapter's 76 kg male.
pub const MASS_SCALE: f64 = 76.0 / 75.0;

/// Segment parameters of a 76 kg, 1.80 m male.
///
/// * Masses, sagittal inertias (`iyy`), lengths and centres of mass: Winter (2009) as given for
///   75 kg / 1.80 m in csu-hmc/gait2d `examples/example_constants.yml`
///   (REFERENCE-DATA §3 of the project's sources), masses and inertias scaled by 76/75
///   (lengths kept). HAT 50.85 kg, COM 0.3155 m above the hip, I 3.1777 kg m²; thigh 7.5 kg,
///   0.441 m, COM 0.191 m below the hip, I 0.1522; shank 3.4875 kg, 0.4428 m, COM 0.1917 m below
///   the knee, I 0.0624; foot 1.0875 kg, COM (0.0768, −0.0351) m from the ankle, I 0.0184, heel
///   (−0.06, −0.07), toe (0.15, −0.07). Total 76.0 kg.
/// * The two other principal inertias (about the long axis and the frontal axis; only the HAT
///   and swing segments use them, through the pelvic list): ratios to the sagittal inertia of
///   the OpenSim gait10dof18musc bodies (`data/opensim_gait10dof18musc.osim`) times
///   Winter's sagittal value. Femur: long 0.0351/0.1412 = 0.2486, frontal 0.1339/0.1412 =
///   0.9483; tibia: 0.0051/0.0511 = 0.0998, 0.0504/0.0511 = 0.9863; foot (calcn): about the sole
///   line 0.0014/0.0041 = 0.3415, about the vertical 0.0039/0.0041 = 0.9512; HAT (pelvis + torso
///   combined about their joint COM, computed): long 0.2980, frontal 1.0192. The radii of
///   gyration of `bmc_BSP_DempsterWinter.txt` give only the sagittal value, hence OpenSim.
/// * Hip width 0.167 m: the hip-centre separation of gait10dof18musc (2 × 0.0835 m).
/// * HAT length (hip centre to the "HAT top", for drawing only): 0.288 × 1.80 m = 0.518 m, the
///   greater trochanter to glenohumeral distance of Winter's segment-length proportions.
/// * g = 9.81 m/s².
pub fn params_76kg() -> EomParams {
    let k = MASS_SCALE;
    let (hat_m, hat_i) = (50.85 * k, 3.1777 * k);
    let (th_m, th_i) = (7.5 * k, 0.1522 * k);
    let (sh_m, sh_i) = (3.4875 * k, 0.0624 * k);
    let (ft_m, ft_i) = (1.0875 * k, 0.0184 * k);
    let (th_long, th_front) = (0.0351 / 0.1412, 0.1339 / 0.1412);
    let (sh_long, sh_front) = (0.0051 / 0.0511, 0.0504 / 0.0511);
    let (ft_sole, ft_vert) = (0.0014 / 0.0041, 0.0039 / 0.0041);
    let (hat_long, hat_front) = (0.2980, 1.0192);
    EomParams {
        g: 9.81,
        hat_m,
        hat_ixx: hat_long * hat_i,
        hat_iyy: hat_i,
        hat_izz: hat_front * hat_i,
        hat_com: 0.3155,
        hat_len: 0.288 * 1.80,
        hip_width: 0.167,
        st_thigh_m: th_m,
        st_thigh_ixx: th_long * th_i,
        st_thigh_iyy: th_i,
        st_thigh_izz: th_front * th_i,
        st_thigh_len: 0.441,
        st_thigh_com: 0.191,
        sw_thigh_m: th_m,
        sw_thigh_ixx: th_long * th_i,
        sw_thigh_iyy: th_i,
        sw_thigh_izz: th_front * th_i,
        sw_thigh_len: 0.441,
        sw_thigh_com: 0.191,
        st_shank_m: sh_m,
        st_shank_ixx: sh_long * sh_i,
        st_shank_iyy: sh_i,
        st_shank_izz: sh_front * sh_i,
        st_shank_len: 0.4428,
        st_shank_com: 0.1917,
        sw_shank_m: sh_m,
        sw_shank_ixx: sh_long * sh_i,
        sw_shank_iyy: sh_i,
        sw_shank_izz: sh_front * sh_i,
        sw_shank_len: 0.4428,
        sw_shank_com: 0.1917,
        st_foot_m: ft_m,
        st_foot_ixx: ft_sole * ft_i,
        st_foot_iyy: ft_i,
        st_foot_izz: ft_vert * ft_i,
        st_foot_com_x: 0.0768,
        st_foot_com_z: -0.0351,
        st_foot_heel_x: -0.06,
        st_foot_heel_z: -0.07,
        st_foot_toe_x: 0.15,
        st_foot_toe_z: -0.07,
        sw_foot_m: ft_m,
        sw_foot_ixx: ft_sole * ft_i,
        sw_foot_iyy: ft_i,
        sw_foot_izz: ft_vert * ft_i,
        sw_foot_com_x: 0.0768,
        sw_foot_com_z: -0.0351,
        sw_foot_heel_x: -0.06,
        sw_foot_heel_z: -0.07,
        sw_foot_toe_x: 0.15,
        sw_foot_toe_z: -0.07,
    }
}

/// Total mass of the model, kg.
pub fn total_mass(p: &EomParams) -> f64 {
    p.hat_m + p.st_thigh_m + p.sw_thigh_m + p.st_shank_m + p.sw_shank_m + p.st_foot_m + p.sw_foot_m
}
