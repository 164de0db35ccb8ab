"""The stance tibia's loads, from the GaitSkeleton's outputs to TibiaStress's inputs: the one wiring rule that the
monolithic walk (movesim.gait.walk) and the co-simulated gait system (movesim.ssp, so every master) both use.

GaitSkeleton gives three readings of the same joint loads (biomech::gait::model::TibiaLoads; README, "The stance
tibia's loads, three readings"); each is one TibiaStress set-up:

* contact: the joint contact forces with the muscles as forces on the bone and the foot (tibia_contact_F_*,
  tibia_contact_M_*, tibia_muscle[k].*), reactions = included. With the attached muscles they balance the shank but
  for its own weight and inertia, which residual = distribute spreads by the bone's mass. The with-muscles case of
  Figures 15 and 16.
* net: the joint reaction forces with the net joint moments (tibia_F_*, tibia_net_M_*; the muscles as joint
  torques), no muscle force (TibiaStress's muscle inputs keep their zero start values), reactions = included,
  residual = distribute: the loads of a torque-driven inverse dynamics, balanced in the same way. The NM case.
* chapter: the joint reaction forces and the passive moments (tibia_F_*, tibia_M_*) with the muscle forces,
  reactions = chapter (each attached muscle balanced by its R_k1, R_k2). These leave the muscles' torques on the
  shank unbalanced (median 63 N m over the walk), so the residual is spread as a force and a couple per length
  (residual = uniform, the rule of before issue 14). Its NM (sigma_nm_*, the reaction forces alone) and its
  with-muscles case are drawn for comparison only.

Only names here: nothing imports FMPy.
"""

from __future__ import annotations

COMP = ("zeta", "eta", "xi")
# TibiaStress input <- GaitSkeleton output of the chapter's reading (the same tibia frame; the skeleton's
# documentation says so): the joint loads, then the four attached muscles' forces and attachment points.
TIBIA_LINKS = ([(f"{q}_{j}_{c}", f"tibia_{q}_{j}_{c}") for q in ("F", "M") for j in ("knee", "ankle") for c in COMP]
               + [(f"muscle[{k}].{q}_{c}", f"tibia_muscle[{k}].{q}_{c}") for k in range(1, 5) for q in ("F", "r")
                  for c in COMP])

READINGS = ("contact", "net", "chapter")
# The TibiaStress parameters of each reading (names of the FMU's choices: movesim.slave.enumeration_items).
PARAMETERS = {"contact": {"reactions": "included", "residual": "distribute"},
              "net": {"reactions": "included", "residual": "distribute"},
              "chapter": {"reactions": "chapter", "residual": "uniform"}}
# The TibiaStress extremes that are a load case of each reading (MPa, over the sections and the four cortices):
# sigma_nm_* is sigma_* without the muscle forces, which in the net reading (no muscle force) repeats sigma_*, and in
# the contact reading (contact forces without the muscles that press the joints together) is no load case.
EXTREMES = {"contact": ("sigma_max", "sigma_min"), "net": ("sigma_max", "sigma_min"),
            "chapter": ("sigma_max", "sigma_min", "sigma_nm_max", "sigma_nm_min")}


def _check(reading: str) -> None:
    if reading not in READINGS:
        raise ValueError(f"a reading of the tibia's loads is one of {READINGS}, not {reading!r}")


def reading_links(reading: str) -> list[tuple[str, str]]:
    """(TibiaStress input, GaitSkeleton output) pairs of a reading; net sets no muscle force."""
    _check(reading)
    if reading == "chapter":
        return list(TIBIA_LINKS)
    out = []
    for a, b in TIBIA_LINKS:
        if reading == "contact" and b.startswith(("tibia_F_", "tibia_M_")):
            b = "tibia_contact_" + b[len("tibia_"):]
        elif reading == "net" and b.startswith("tibia_M_"):
            b = "tibia_net_" + b[len("tibia_"):]
        elif reading == "net" and ".F_" in a:
            continue
        out.append((a, b))
    return out


def reading_parameters(reading: str) -> dict[str, str]:
    """The TibiaStress parameters {name: choice} of a reading."""
    _check(reading)
    return dict(PARAMETERS[reading])


def extreme_key(reading: str, output: str) -> str:
    """The name a run gives TibiaStress's extreme `output` of a reading: the chapter's keep theirs (sigma_max, ...,
    sigma_nm_min), the balanced readings' are <reading>_max, <reading>_min (as in movesim.gait.walk's series)."""
    _check(reading)
    if output not in EXTREMES[reading]:
        raise ValueError(f"{output!r} is not a load case of the {reading} reading (its extremes: {EXTREMES[reading]})")
    return output if reading == "chapter" else f"{reading}_{output[len('sigma_'):]}"
