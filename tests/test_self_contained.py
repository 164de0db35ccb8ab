"""The repository stands alone: no tracked file outside the docs reads the sibling folder of shared material beside
the clone or names a path of the machine it was written on (a user's clone has neither)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
# built from pieces so that this file does not itself hold the strings it looks for
_SIBLING, _MACHINE = "shared", "/" + "work"
PATTERN = re.compile(rf"\.\./{_SIBLING}|parent\s*/\s*\"{_SIBLING}\"|{_MACHINE}/main|{_MACHINE}/{_SIBLING}")


def test_no_tracked_file_refers_outside_the_repository():
    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    bad = []
    for name in files:
        if name.endswith(".md"):
            continue
        p = ROOT / name
        try:
            text = p.read_text()
        except (UnicodeDecodeError, OSError):
            continue
        for i, line in enumerate(text.splitlines(), 1):
            if PATTERN.search(line):
                bad.append(f"{name}:{i}: {line.strip()[:100]}")
    assert not bad, "\n".join(bad)


CHILD = """
import sys
from movesim import master, ssp
from movesim.slave import Slave
s = Slave("Musculotendon", "tmp")
s.init()
s.step(1e-3)
s.close()
pkg = ssp.write_ssp(sys.argv[1])
try:
    master.run(pkg, 0.02, stop=0.2, input_order=0)  # fails in its third step (see tests/test_master.py)
    raise SystemExit("the run at 20 ms was expected to fail")
except master.RunFailed as e:
    assert len(e.rows) == 3, len(e.rows)
master.run(pkg, 1e-3, stop=0.002)
"""


def test_temporary_folders_are_removed_after_a_run_failed_or_not(tmp_path):
    """The FMU wrapper's extractions, the masters' unpacked packages and FMUs: nothing is left in the temporary
    folder when the process ends, also after a run that failed."""
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    r = subprocess.run([sys.executable, "-c", CHILD, str(tmp_path / "Gait.ssp")], capture_output=True, text=True,
                       timeout=300, env={**os.environ, "TMPDIR": str(tmp)})
    assert r.returncode == 0, r.stderr[-2000:]
    assert sorted(p.name for p in tmp.iterdir()) == []
