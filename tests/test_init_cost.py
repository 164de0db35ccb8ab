"""The cost of an instance's set-up, fmi2Instantiate to fmi2ExitInitializationMode, of every FMU (issue 11:
under a millisecond; TibiaStress was 11 + 187 ms, OcularPlant's initialisation 21-28 ms).

Nothing here asserts on time. Two things are measured:

* the times through FMPy's FMU2Slave, which loads the library afresh for every instance (so nothing a
  library keeps while it is loaded helps), printed for each FMU;
* the instructions both calls execute on a freshly loaded library, counted by valgrind's callgrind in
  the C master tests/c/fmi_harness.c (the same count on any machine and under any load), and held
  below bounds that the present code meets 2.5 to 7 times over: a return to a set-up that writes and
  hashes the whole modelDescription.xml in fmi2Instantiate (107M instructions for TibiaStress), builds the
  tibia's sections the old way (36M) or bisects the saccade's pulse width with a full simulation per
  step (235M) fails, as would anything of the order of 100 ms (about 1e9 instructions). Under valgrind
  the SHA-1 of a GUID still computed runs without the CPU's SHA instructions (valgrind does not emulate
  them), so Musculotendon's and GaitSkeleton's counts include a slower hash than a real run.

The counts of the work itself (variable tables per load, section geometries, pulse-width trials and
right-hand sides per initialisation) are Rust tests: fmu-stress/tests/init_cost.rs,
fmu-ocular/tests/init_cost.rs, biomech's stress and ocular tests.
"""

from __future__ import annotations

import re
import shutil
import statistics
import subprocess
import tempfile
import time
import zipfile

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from support import ROOT, Log, callbacks, fmu_path

NAMES = ["TibiaStress", "OcularPlant", "Musculotendon", "GaitSkeleton"]
VALGRIND, CC = shutil.which("valgrind"), shutil.which("cc")

# Instructions of fmi2Instantiate and of fmi2ExitInitializationMode on a fresh library (measured when the
# bounds were set: TibiaStress 2.0M and 7.6M, OcularPlant 0.02M and 3.8M, Musculotendon 0.07M and 0.03M,
# GaitSkeleton 1.47M and 0.87M; the last two were 1.4M / 0.02M and 10M / 2.9M before their GUIDs were committed
# ahead of time and GaitSkeleton's reference series and muscle-length fit were computed ahead of time,
# biomech::gait::ahead_of_time). The bounds of those two are 2.3 to 25 times today's counts: a return to the GUID
# hashed or the fit run in every load fails.
BOUNDS = {
    "TibiaStress": (10e6, 20e6),
    "OcularPlant": (5e6, 20e6),
    "Musculotendon": (0.5e6, 0.5e6),
    "GaitSkeleton": (4e6, 2e6),
}


@pytest.mark.parametrize("name", NAMES)
def test_set_up_times_through_fmpy(name, capsys):
    """20 instances, each in a library FMPy loads for it: the median times, printed."""
    path = fmu_path(name)
    md = read_model_description(str(path))
    unzipdir = extract(str(path), unzipdir=tempfile.mkdtemp(prefix=f"{name}-cost-"))
    inst, init = [], []
    try:
        for _ in range(20):
            log = Log()
            cb = callbacks(log)
            fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="cost")
            t0 = time.perf_counter()
            fmu.instantiate(callbacks=cb)
            t1 = time.perf_counter()
            fmu.setupExperiment(startTime=0.0)
            fmu.enterInitializationMode()
            t2 = time.perf_counter()
            fmu.exitInitializationMode()
            t3 = time.perf_counter()
            fmu.terminate()
            fmu.freeInstance()
            inst.append(t1 - t0)
            init.append(t3 - t2)
            assert not log.messages(2), log.text()
    finally:
        shutil.rmtree(unzipdir, ignore_errors=True)
    a, b = statistics.median(inst) * 1e3, statistics.median(init) * 1e3
    with capsys.disabled():
        print(f"\n{name}: fmi2Instantiate {a:.3f} ms, fmi2ExitInitializationMode {b:.3f} ms, together {a + b:.3f} ms "
              f"(medians of 20 fresh loads through FMPy; not asserted)")


@pytest.fixture(scope="module")
def harness(tmp_path_factory):
    exe = tmp_path_factory.mktemp("harness") / "fmi_harness"
    src = ROOT / "tests" / "c" / "fmi_harness.c"
    r = subprocess.run([CC, "-g", "-O1", "-Wall", "-o", str(exe), str(src), "-ldl", "-lpthread"], capture_output=True, text=True)
    assert r.returncode == 0, f"cannot compile {src}:\n{r.stderr}"
    return exe


@pytest.mark.skipif(not (VALGRIND and CC and shutil.which("callgrind_annotate")), reason="needs valgrind (callgrind) and cc")
@pytest.mark.parametrize("name", NAMES)
def test_set_up_instructions_are_bounded(harness, tmp_path, name, capsys):
    path = fmu_path(name)
    md = read_model_description(str(path))
    with zipfile.ZipFile(path) as z:
        z.extractall(tmp_path)
    so = tmp_path / "binaries" / "linux64" / f"{md.coSimulation.modelIdentifier}.so"
    out = tmp_path / "callgrind.out"
    cmd = [VALGRIND, "--tool=callgrind", f"--callgrind-out-file={out}",
           "--toggle-collect=fmi2Instantiate", "--toggle-collect=fmi2ExitInitializationMode",
           str(harness), str(so), md.guid, (tmp_path / "resources").as_uri(), "1", "0.001"]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, f"the harness failed (exit {r.returncode}):\n{r.stderr[-2000:]}"
    ann = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", str(out)], capture_output=True, text=True, timeout=300).stdout
    counts = {}
    for fn in ("fmi2Instantiate", "fmi2ExitInitializationMode"):
        m = re.search(r"^\s*([\d,]+) \([^)]*\)\s+\S*:" + fn + r" \[", ann, re.M)
        assert m, f"no inclusive count of {fn} in callgrind's output:\n{ann[:3000]}"
        counts[fn] = int(m.group(1).replace(",", ""))
    inst, init = counts["fmi2Instantiate"], counts["fmi2ExitInitializationMode"]
    with capsys.disabled():
        print(f"\n{name}: {inst / 1e6:.2f}M instructions in fmi2Instantiate, {init / 1e6:.2f}M in fmi2ExitInitializationMode "
              f"(fresh library, callgrind)")
    bound_inst, bound_init = BOUNDS[name]
    assert inst < bound_inst, f"fmi2Instantiate of {name}: {inst:,} instructions (bound {bound_inst:,.0f})"
    assert init < bound_init, f"fmi2ExitInitializationMode of {name}: {init:,} instructions (bound {bound_init:,.0f})"
