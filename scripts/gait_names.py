"""Variable names of the GaitSkeleton FMU that the gait scripts use (modelDescription/GaitSkeleton.xml)."""

MUSCLES = ["st_soleus", "st_gastrocnemius", "st_vasti", "st_gluteus", "st_iliopsoas",
           "sw_dorsiflexors", "sw_hamstrings", "sw_vasti", "sw_gluteus", "sw_iliopsoas"]
STANCE_J = [("ankle_dorsiflexion_st", "ankle dorsiflexion"), ("knee_flexion_st", "knee flexion"),
            ("hip_flexion_st", "hip flexion"), ("hip_abduction_st", "hip abduction")]
SWING_J = [("ankle_dorsiflexion_sw", "ankle dorsiflexion"), ("knee_flexion_sw", "knee flexion"),
           ("hip_flexion_sw", "hip flexion")]
JOINTS = [j for j, _ in STANCE_J + SWING_J]
