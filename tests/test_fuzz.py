"""A seeded fuzz of the FMI 2.0 entry points of every FMU (issue 13): tests/fmi_fuzz.py, run here in
child processes (two at a time), which catch crashes and hangs. What it checks is in fmi_fuzz.py's
docstring; any failure fails the test, with the seeds and calls to replay
(`python tests/fmi_fuzz.py --fmu NAME --replay SEED`).

The counts keep the file near a minute on two cores: a sequence costs about 1 ms of Musculotendon,
20 ms of OcularPlant (its pulse-width search), a few ms of GaitSkeleton and of TibiaStress (whose prepared
sections, 0.2 s to build, are kept while the library stays loaded).
"""

from __future__ import annotations

import pytest

import fmi_fuzz
from support import fmu_path

SEQUENCES = {"Musculotendon": 2000, "OcularPlant": 600, "GaitSkeleton": 1000, "TibiaStress": 2000}
SEED = 1


@pytest.mark.parametrize("name", list(SEQUENCES))
def test_fuzz(name):
    fmu_path(name)  # a missing FMU says how to build it
    s = fmi_fuzz.run(name, sequences=SEQUENCES[name], seed=SEED, jobs=2, budget=10.0)
    print(s.report(show=1, one_line=5))
    assert s.sequences == SEQUENCES[name] and not s.failures, s.report(show=2, one_line=10)
