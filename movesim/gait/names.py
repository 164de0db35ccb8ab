"""Variable names of the GaitSkeleton FMU (modelDescription/GaitSkeleton.xml) used on the Python side."""

# The ten musculotendons in the FMU's order (stance leg st_, swing leg sw_).
MUSCLES = ["st_soleus", "st_gastrocnemius", "st_vasti", "st_gluteus", "st_iliopsoas",
           "sw_dorsiflexors", "sw_hamstrings", "sw_vasti", "sw_gluteus", "sw_iliopsoas"]
# Figure-11 joint angles: (output name, label).
STANCE_J = [("ankle_dorsiflexion_st", "ankle dorsiflexion"), ("knee_flexion_st", "knee flexion"),
            ("hip_flexion_st", "hip flexion"), ("hip_abduction_st", "hip abduction")]
SWING_J = [("ankle_dorsiflexion_sw", "ankle dorsiflexion"), ("knee_flexion_sw", "knee flexion"),
           ("hip_flexion_sw", "hip flexion")]
JOINTS = [j for j, _ in STANCE_J + SWING_J]

N_Q = 8
# The state x = (q1..q8, dq1..dq8) of the cost (4.0.2) and its reference at the FMU's time.
Q = [f"q[{i}]" for i in range(1, N_Q + 1)]
QD = [f"qd[{i}]" for i in range(1, N_Q + 1)]
Q_REF = [f"q_ref[{i}]" for i in range(1, N_Q + 1)]
QD_REF = [f"qd_ref[{i}]" for i in range(1, N_Q + 1)]

EXCITATIONS = [f"u_{m}" for m in MUSCLES]
F_T_NORM = [f"F_t_norm_{m}" for m in MUSCLES]
L_M_NORM = [f"l_m_norm_{m}" for m in MUSCLES]
ACTIVATIONS = [f"a_{m}" for m in MUSCLES]
