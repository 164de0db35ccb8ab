"""The TibiaStress FMU through FMPy: closed forms, the chapter's with/without-muscles comparison, in-vivo magnitudes, bad input."""

from __future__ import annotations

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from support import Slave, fmu_path

NAME = "TibiaStress"
CORTICES = ("anterior", "posterior", "medial", "lateral")


@pytest.fixture
def fmu():
    s = Slave(NAME)
    yield s
    s.fmu.freeInstance()


def sections(s: Slave, n: int, what: str) -> np.ndarray:
    return np.array(s.get(*[f"{what}[{k}]" for k in range(1, n + 1)]))


def cortex(s: Slave, n: int, what: str = "sigma") -> dict[str, np.ndarray]:
    return {c: sections(s, n, f"{what}_{c}") for c in CORTICES}


def test_validate():
    assert validate_fmu(str(fmu_path(NAME))) == []


def test_axial_load_is_p_over_a(fmu):
    """Collinear axial joint reactions (the femur pushes the tibia distally, the talus back): P = -F, sigma = P/A everywhere."""
    f = 800.0
    fmu.init(F_knee_zeta=f, F_ankle_zeta=-f)
    n = 51
    area = sections(fmu, n, "A")
    for c, sigma in cortex(fmu, n).items():
        assert sigma == pytest.approx(-f / area / 1e6, rel=1e-9), c
    assert fmu["sigma_min"] == pytest.approx((-f / area / 1e6).min(), rel=1e-9)


def test_sections_and_their_geometry(fmu):
    fmu.init(n_sections=11, length=0.40)
    z = sections(fmu, 13, "zeta")
    assert z[:11] == pytest.approx(np.linspace(0, 0.40, 11))
    assert z[11] == z[12] == pytest.approx(0.40)  # slots past n_sections repeat the last section
    area = sections(fmu, 11, "A")
    # A cortical shell of a few hundred mm^2 at midshaft (in-vivo pQCT: about 300-450 mm^2).
    assert 250e-6 < area[5] < 500e-6
    i_xi, i_eta, i_eta_xi = (sections(fmu, 11, k) for k in ("I_xi", "I_eta", "I_eta_xi"))
    assert np.all(i_xi > 0) and np.all(i_eta > 0) and np.all(i_xi * i_eta > i_eta_xi**2)


def test_pure_sagittal_bending(fmu):
    """Equal and opposite couples about xi at the ends: pure bending, no axial stress on the neutral (xi) axis."""
    m = 20.0
    fmu.init(M_knee_xi=m, M_ankle_xi=-m)
    s = cortex(fmu, 51)
    assert np.abs(s["medial"]).max() < 1e-9 * np.abs(s["anterior"]).max()
    assert np.all(np.sign(s["anterior"]) == -np.sign(s["posterior"]))
    # The load does not change along the bone, so the stress varies only with the section.
    assert np.argmax(np.abs(s["anterior"])) == np.argmin(sections(fmu, 51, "I_xi"))


def stance(s: Slave, with_muscles: bool = True, **extra):
    """A stance-like instant: joint reactions of about body weight (the skeleton's, muscles as joint torques), and
    the stance tibia's muscles: soleus pulling distally from the posterior proximal shaft, the patellar ligament
    (vasti) pulling proximally at the tibial tuberosity."""
    loads = dict(F_knee_zeta=780.0, F_ankle_zeta=-780.0)  # collinear, along the knee-ankle line
    if with_muscles:
        loads |= {
            "muscle[1].F_zeta": 2000.0, "muscle[1].F_eta": -150.0, "muscle[1].r_zeta": 0.12, "muscle[1].r_eta": -0.012,
            "muscle[2].F_zeta": -1400.0, "muscle[2].F_eta": 250.0, "muscle[2].r_zeta": 0.05, "muscle[2].r_eta": 0.02,
        }
    s.init(**(loads | extra))


def test_muscles_dominate_the_stress(fmu):
    """The chapter: computed from joint reactions alone (NM) the stress is underestimated by about an order of
    magnitude. The FMU computes both cases from the same inputs. Along the shaft (the ends, whose thin metaphyseal
    shell stands in for trabecular bone, left out) the muscles' bending multiplies the axial NM stress several times
    over already with these moderate forces."""
    stance(fmu)
    shaft = slice(5, 46)
    full, nm = cortex(fmu, 51), cortex(fmu, 51, "sigma_nm")
    peak = max(np.abs(full[c][shaft]).max() for c in CORTICES)
    peak_nm = max(np.abs(nm[c][shaft]).max() for c in CORTICES)
    assert peak > 3 * peak_nm
    # Stance bends the tibia posteriorly: compression posterior, tension anterior (Yang et al. 2014).
    assert full["posterior"][25] < 0 < full["anterior"][25]
    # In vivo, walking strains at the midshaft mean about 5-15 MPa and tens of MPa at most (REFERENCE-DATA.md 4).
    assert 5.0 < max(abs(full[c][25]) for c in CORTICES) < 30.0
    assert max(abs(fmu["sigma_max"]), abs(fmu["sigma_min"])) < 60.0
    assert peak_nm < 5.0


def test_nm_case_equals_the_full_case_without_muscles(fmu):
    stance(fmu, with_muscles=False)
    full, nm = cortex(fmu, 51, "sigma"), cortex(fmu, 51, "sigma_nm")
    for c in CORTICES:
        assert np.array_equal(full[c], nm[c]), c


def test_outputs_follow_the_inputs_at_each_step(fmu):
    stance(fmu)
    s0 = fmu["sigma_min"]
    fmu.step(1e-3)
    fmu.set(**{"muscle[1].F_zeta": 4000.0})
    s1 = fmu["sigma_min"]  # direct feedthrough: no step needed
    fmu.step(1e-3)
    assert s1 == fmu["sigma_min"] and s1 != s0


def test_zero_length_is_an_error(fmu):
    fmu.fmu.setupExperiment(startTime=0.0)
    fmu.set(length=0.0)
    fmu.fmu.enterInitializationMode()
    with pytest.raises(FMICallException):
        fmu.fmu.exitInitializationMode()
    assert any("bone length" in m for m in fmu.log.messages(3)), fmu.log.text()


def test_negative_length_and_too_few_sections_are_refused(fmu):
    with pytest.raises(FMICallException):
        fmu.set(length=-0.4)
    with pytest.raises(FMICallException):
        fmu.set(n_sections=1)


def test_attachment_outside_the_bone_is_a_discard(fmu):
    stance(fmu)
    fmu.set(**{"muscle[1].r_eta": 0.2})
    assert fmu.raw_do_step(1e-3) == 2
    assert any("outside" in m for m in fmu.log.messages(2)), fmu.log.text()
    fmu.fmu.reset()
    stance(fmu)
    fmu.step(1e-3)


def test_nan_load_is_refused(fmu):
    stance(fmu)
    with pytest.raises(FMICallException):
        fmu.set(F_knee_zeta=float("nan"))
