"""Every FMU's default experiment run through FMPy and reduced to a fingerprint, to hold refactorings to bit for bit.

A change that is meant to change an FMU's behaviour re-records the fingerprints (scripts/record_default_experiments.py)
and says so in its commit; any other change must leave them as they are (tests/test_default_experiments.py). The
fingerprint of a run is the SHA-256 of every output, Real, Integer and Boolean, at every communication point (as
float64, the outputs in their order in the model description), with the last row's values of a few outputs to show
what moved when it differs. Bit for bit holds for one toolchain and platform: the pinned venv, this rustc, this
glibc's libm (a different libm or compiler may move the last bits, and then the fingerprints are re-recorded there).
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np

from movesim.slave import ROOT, fmu_path

# Per FMU: its default experiment, and one with non-zero inputs or another parameter (start values set before
# initialisation), so that the inputs' glue is exercised too.
CASES = {
    "Musculotendon": ({}, {"u": 0.5}),
    "OcularPlant": ({}, {"amplitude": 30.0}),
    "GaitSkeleton": ({}, {"F_t_st_soleus": 300.0, "F_t_sw_dorsiflexors": 20.0}),
    "TibiaStress": ({}, {"F_knee_zeta": -800.0, "F_ankle_zeta": 760.0, "F_knee_xi": 50.0, "M_knee_eta": 15.0, "M_ankle_eta": -10.0}),
}
GOLDEN = ROOT / "tests" / "golden" / "default_experiments.json"
SHOWN = 6  # outputs whose last values are kept beside the hash


def case_name(name: str, values: dict) -> str:
    return name + "".join(f" {k}={v}" for k, v in values.items())


def fingerprint(name: str, values: dict) -> dict:
    """The default experiment of `name` with the start values `values` (inputs held) through FMPy's simulate_fmu."""
    from fmpy import read_model_description, simulate_fmu

    path = str(fmu_path(name))
    md = read_model_description(path, validate=False)
    outputs = [v.name for v in md.modelVariables if v.causality == "output" and v.type in ("Real", "Integer", "Boolean")]
    r = simulate_fmu(path, output=outputs, start_values=values, validate=False)
    data = np.column_stack([np.asarray(r[k], dtype=np.float64) for k in outputs])
    return {
        "guid": md.guid,
        "rows": int(data.shape[0]),
        "outputs": len(outputs),
        "sha256": hashlib.sha256(np.ascontiguousarray(r["time"], dtype=np.float64).tobytes() + data.tobytes()).hexdigest(),
        "last": {k: float(data[-1, j]) for j, k in enumerate(outputs[:SHOWN])},
    }


def record(path: Path = GOLDEN) -> dict:
    prints = {case_name(n, v): fingerprint(n, v) for n, cases in CASES.items() for v in cases}
    path.write_text(json.dumps(prints, indent=1) + "\n")
    return prints


def recorded(path: Path = GOLDEN) -> dict:
    return json.loads(path.read_text())
