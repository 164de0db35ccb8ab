"""The FMU binaries under valgrind's memcheck (issue 13).

tests/c/fmi_harness.c, a minimal C master, dlopens an FMU's .so and on a helper thread runs
instantiate / setup / initialization / STEPS steps / get, serialize, deserialize, set and free FMU
states / terminate / free; the main thread joins it and dlcloses the .so (so that the memory of a load
that nothing frees shows as lost, not as still reachable). Under `valgrind --leak-check=full
--error-exitcode=9` there must be no memory error and no "definitely lost" byte, every call must
succeed and the .so must be unmapped after dlclose. Skipped without valgrind or cc.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import zipfile

import pytest
from fmpy import read_model_description

from support import ROOT, fmu_path

NAMES = ["Musculotendon", "OcularPlant", "GaitSkeleton", "TibiaStress"]
STEPS = {"GaitSkeleton": 3}  # default 10: the gait model runs some 50 times slower under valgrind
VALGRIND, CC = shutil.which("valgrind"), shutil.which("cc")
pytestmark = pytest.mark.skipif(not (VALGRIND and CC), reason="needs valgrind and a C compiler (cc)")


@pytest.fixture(scope="module")
def harness(tmp_path_factory):
    exe = tmp_path_factory.mktemp("harness") / "fmi_harness"
    src = ROOT / "tests" / "c" / "fmi_harness.c"
    r = subprocess.run([CC, "-g", "-O1", "-Wall", "-o", str(exe), str(src), "-ldl", "-lpthread"], capture_output=True, text=True)
    assert r.returncode == 0, f"cannot compile {src}:\n{r.stderr}"
    return exe


@pytest.mark.parametrize("name", NAMES)
def test_memcheck(harness, tmp_path, name):
    path = fmu_path(name)
    md = read_model_description(str(path))
    with zipfile.ZipFile(path) as z:
        z.extractall(tmp_path)
    so = tmp_path / "binaries" / "linux64" / f"{md.coSimulation.modelIdentifier}.so"
    de = md.defaultExperiment
    h = float(de.stepSize) if de is not None and de.stepSize else 1e-3
    cmd = [VALGRIND, "--leak-check=full", "--errors-for-leak-kinds=definite", "--show-leak-kinds=definite",
           "--error-exitcode=9", "--keep-debuginfo=yes", "--num-callers=25",
           str(harness), str(so), md.guid, (tmp_path / "resources").as_uri(), str(STEPS.get(name, 10)), repr(h)]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    log = re.sub(r"^==\d+== ?", "", r.stderr, flags=re.M)
    summary = re.search(r"ERROR SUMMARY: (\d+) errors", log)
    assert summary, f"no valgrind summary (exit {r.returncode}):\n{log[-3000:]}"
    errors = int(summary.group(1))
    m = re.search(r"definitely lost: ([\d,]+) bytes in ([\d,]+) blocks", log)
    lost = int(m.group(1).replace(",", "")) if m else 0
    leak_records = len(re.findall(r"are definitely lost in loss record", log))
    memory_errors = errors - leak_records
    records = "\n".join(log[i.start():i.start() + 1500] for i in list(re.finditer(r"\n[^\n]*(Invalid|uninitialised|definitely lost in loss)", log))[:3])
    leak = log[log.find("LEAK SUMMARY"):][:600] if "LEAK SUMMARY" in log else ""
    assert memory_errors == 0, f"{memory_errors} memory errors under valgrind:\n{records}"
    assert lost == 0, f"{lost} bytes definitely lost in {leak_records} records after dlclose:\n{leak}\n{records}"
    assert errors == 0 and r.returncode != 9, log[-3000:]
    assert r.returncode != 1, f"an FMI call failed in the harness:\n{log[-2000:]}"
    assert r.returncode == 0, f"exit {r.returncode}: {r.stdout.strip()}"
