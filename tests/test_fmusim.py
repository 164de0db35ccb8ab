"""The four FMUs in the Modelica Association's reference importer fmusim (Reference-FMUs), against FMPy.

The cases are those of movesim/fmusim.py (scripts/fmusim_check.py runs them): each FMU in co-simulation to its stop time with fmusim's
call trace replayed against the FMI 2.0 state machine and every output compared with FMPy's run of the same
FMU, step and inputs (the same doubles, up to fmusim's 16-digit CSV), and a bad start value and a bad input
that must end in fmusim with an error status and our message in its log. They need an fmusim binary in
FMUSIM; CI has none (it reaches only package registries, not GitHub, where fmusim's source is):
fmusim is built outside this repository (README). The state-machine checker itself is tested without fmusim.
"""

from __future__ import annotations

import os

import pytest

from support import fmu_path

import movesim.fmusim as fc

FMUSIM = os.environ.get("FMUSIM")
needs_fmusim = pytest.mark.skipif(
    not FMUSIM,
    reason="FMUSIM is not set: fmusim (Reference-FMUs v0.0.39) is built from GitHub source, which CI cannot reach "
    "(package registries only); build it outside the repository (README) and set FMUSIM=/path/to/fmusim",
)


@needs_fmusim
@pytest.mark.parametrize("case", fc.CASES, ids=[c.name for c in fc.CASES])
def test_case_in_fmusim(case, tmp_path):
    if case.xfail:
        pytest.xfail(case.xfail)
    ok, detail = fc.check_case(FMUSIM, case, tmp_path)
    assert ok, detail


# ---- the checker of the call sequence, on hand-written traces ---------------------------------------------
MT = fc.model_variables(fmu_path("Musculotendon"))
GOOD = [
    'fmi2Instantiate(instanceName="i", fmuType=1, fmuGUID="{x}", fmuResourceLocation="file:///r/", functions={}, visible=0, loggingOn=0)',
    "fmi2SetReal(vr={4}, nvr=1, value={0.02}) -> OK",
    "fmi2SetupExperiment(toleranceDefined=0, tolerance=0, startTime=0, stopTimeDefined=0, stopTime=1) -> OK",
    "fmi2EnterInitializationMode() -> OK",
    "fmi2SetReal(vr={0}, nvr=1, value={0}) -> OK",
    "fmi2ExitInitializationMode() -> OK",
    "fmi2SetReal(vr={0}, nvr=1, value={0.5}) -> OK",
    "fmi2DoStep(currentCommunicationPoint=0, communicationStepSize=0.001, noSetFMUStatePriorToCurrentPoint=1) -> OK",
    "fmi2GetReal(vr={17}, nvr=1, value={0.01}) -> OK",
    "fmi2Terminate() -> OK",
    "fmi2FreeInstance() -> OK",
]


def test_checker_accepts_a_conformant_trace():
    assert fc.check_sequence(GOOD, MT, expect_error=False) == []


def test_checker_flags_a_step_before_initialization():
    bad = GOOD[:3] + [GOOD[7]] + GOOD[3:]
    assert any("fmi2DoStep in state instantiated" in p for p in fc.check_sequence(bad, MT, expect_error=False))


def test_checker_flags_a_parameter_set_after_initialization():
    bad = GOOD[:6] + ["fmi2SetReal(vr={4}, nvr=1, value={0.03}) -> OK"] + GOOD[6:]
    problems = fc.check_sequence(bad, MT, expect_error=False)
    assert any("of l0 (parameter, fixed) after initialization" in p for p in problems)


def test_checker_flags_a_status_and_calls_in_the_error_state():
    bad = GOOD[:1] + ["fmi2SetReal(vr={4}, nvr=1, value={-1}) -> Error"] + GOOD[2:]
    assert any("-> Error" in p for p in fc.check_sequence(bad, MT, expect_error=False))
    problems = fc.check_sequence(bad, MT, expect_error=True)  # the error is expected; what follows is not
    assert any("fmi2SetupExperiment in state error" in p for p in problems)
    assert fc.check_sequence(bad[:2] + ["fmi2FreeInstance() -> OK"], MT, expect_error=True) == []


def test_checker_flags_an_instance_never_freed():
    assert any("not freed" in p for p in fc.check_sequence(GOOD[:-1], MT, expect_error=False))


@needs_fmusim
def test_comparison_sees_a_different_run(tmp_path, monkeypatch):
    # FMPy's run with the integrator's rtol 1e-7 instead of 1e-6: physically the same, but not the same doubles
    import dataclasses

    fmpy_run = fc.run_fmpy
    monkeypatch.setattr(
        fc, "run_fmpy", lambda case, names: fmpy_run(dataclasses.replace(case, start_values={"rtol": 1e-7}), names)
    )
    ok, detail = fc.check_case(FMUSIM, fc.CASES[0], tmp_path)
    assert not ok and "fmusim and FMPy differ" in detail


def test_checker_follows_an_fmu_state_restored_from_a_file():
    # fmusim --initial-fmu-state-file: instantiate, restore the state saved after a run's last step, step on
    restored = GOOD[:1] + [
        "fmi2DeSerializeFMUstate(serializedState=0x1, size=2300, FMUstate=0x2) -> OK",
        "fmi2SetFMUstate(FMUstate=0x3) -> OK",
        "fmi2FreeFMUstate(FMUstate=0x3) -> OK",
    ]
    assert fc.check_sequence(restored + GOOD[6:], MT, expect_error=False) == []
    # without the restore the same steps come out of sequence
    assert any(
        "fmi2DoStep in state instantiated" in p for p in fc.check_sequence(GOOD[:1] + GOOD[6:], MT, expect_error=False)
    )
