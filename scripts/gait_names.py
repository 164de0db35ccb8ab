"""Variable names of the GaitSkeleton FMU that the gait scripts use: now in movesim.gait.names (re-exported here
so that the scripts importing gait_names keep working)."""

from movesim.gait.names import JOINTS, MUSCLES, STANCE_J, SWING_J  # noqa: F401
