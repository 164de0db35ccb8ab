"""The FMI layer's own cost per communication step of the Musculotendon FMU (issue 11), counted, not timed.

fmu-bench (the in-process runner of scripts/bench_muscle.py and wp_muscle.py) runs the Millard benchmark on the
packaged FMU under valgrind's callgrind, collecting only inside the four calls a master makes per step
(fmi2SetReal of l_mt and v_mt, fmi2SetRealInputDerivatives of v_mt, fmi2DoStep, fmi2GetReal of F_t). From that total
the model's own work (its Model::do_step and Model::update_outputs, inclusive) is taken away; what is left is the
layer: the state checks, the value lookups and checks, the refresh of the outputs, the non-finite check. The count does not
depend on the load; it moves a little with the compiler and with the libc's choice of memcpy/memset for the CPU,
far less than the bound's margin.

Measured when the bound was set: 1.2 k instructions per step (thelen2003, a = 0.5, 1 ms steps; 1.4 k since fmi2DoStep
steps in a copy of the values, committed on success); before issue 11's
rework of the layer 5.3 k (the table searched for each value reference, every value collected into a fresh Vec, all
values copied into a fresh allocation per output refresh). The bound, 2.5 k, fails a return to that.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import zipfile

import pytest

from support import ROOT, fmu_path

VALGRIND, ANNOTATE = shutil.which("valgrind"), shutil.which("callgrind_annotate")
CALLS = ("fmi2DoStep", "fmi2SetReal", "fmi2GetReal", "fmi2SetRealInputDerivatives")
BOUND_PER_STEP = 2500
STEPS = 500


def _fmu_bench():
    exe = ROOT / "target" / "release" / "fmu-bench"
    sources = [*(ROOT / "fmu-bench").rglob("*.rs"), *(ROOT / "ssp-master" / "src").rglob("*.rs")]
    if not exe.is_file() or exe.stat().st_mtime < max(p.stat().st_mtime for p in sources):
        r = subprocess.run(["cargo", "build", "--release", "--quiet", "-p", "fmu-bench"], cwd=ROOT, capture_output=True,
                           text=True, timeout=1800)
        if not exe.is_file():
            last = (r.stderr.strip().splitlines() or ["(no output)"])[-1]
            pytest.fail(f"{exe} is missing and `cargo build --release -p fmu-bench` failed: {last}")
    return exe


def _inclusive(annotated: str, pattern: str) -> int:
    m = re.search(r"^\s*([\d,]+) \([^)]*\)\s+\S*:" + pattern + r" \[", annotated, re.M)
    assert m, f"no inclusive count of {pattern} in callgrind's output:\n{annotated[:3000]}"
    return int(m.group(1).replace(",", ""))


@pytest.mark.skipif(not (VALGRIND and ANNOTATE), reason="needs valgrind (callgrind)")
def test_the_layer_costs_at_most_a_bound_per_communication_step(tmp_path, capsys):
    exe = _fmu_bench()
    with zipfile.ZipFile(fmu_path("Musculotendon")) as z:
        z.extractall(tmp_path / "fmu")
    out = tmp_path / "callgrind.out"
    cmd = [VALGRIND, "--tool=callgrind", f"--callgrind-out-file={out}", *(f"--toggle-collect={c}" for c in CALLS),
           str(exe), str(tmp_path / "fmu"), "--set", "curves=2", "--u-is-a", "--path-acceleration", "--rtol", "1e-4",
           "--activations", "0.5", "--step", "0.001", "--t-end", str(STEPS * 1e-3)]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=900, env={**os.environ, "LC_ALL": "C"})
    assert r.returncode == 0, f"fmu-bench under callgrind failed (exit {r.returncode}):\n{r.stderr[-2000:]}"
    m = re.search(r"Collected : (\d+)", r.stderr)
    assert m, r.stderr[-2000:]
    total = int(m.group(1))
    ann = subprocess.run([ANNOTATE, "--inclusive=yes", "--threshold=100", str(out)], capture_output=True, text=True,
                         timeout=300).stdout
    model = _inclusive(ann, r"<[^ ]+ as fmi2_export::instance::Model>::do_step") + _inclusive(
        ann, r"<[^ ]+ as fmi2_export::instance::Model>::update_outputs")
    assert 0 < model < total
    layer = (total - model) / STEPS
    with capsys.disabled():
        print(f"\nMusculotendon, {STEPS} steps: {total / STEPS:.0f} instructions per step in the four calls, of which the "
              f"model {model / STEPS:.0f} and the FMI layer {layer:.0f} (bound {BOUND_PER_STEP})")
    assert layer < BOUND_PER_STEP, f"the FMI layer runs {layer:.0f} instructions per step (bound {BOUND_PER_STEP})"
