"""The committed generated equations of motion of the gait skeleton are what the generator makes.

Runs scripts/gen_gait_eom.py (SymPy, Kane's method; about 15 s) into a temporary file and
compares it byte for byte with biomech/src/gait/eom_generated.rs, so a change to the generator
cannot land without the regenerated file (and the other way round).
"""
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
GENERATOR = ROOT / "scripts" / "gen_gait_eom.py"
COMMITTED = ROOT / "biomech" / "src" / "gait" / "eom_generated.rs"


def test_generated_eom_is_up_to_date(tmp_path):
    out = tmp_path / "eom_generated.rs"
    run = subprocess.run([sys.executable, str(GENERATOR), "-o", str(out)], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    fresh = out.read_bytes()
    committed = COMMITTED.read_bytes()
    assert fresh == committed, (
        "biomech/src/gait/eom_generated.rs is stale: regenerate with "
        "`.venv/bin/python scripts/gen_gait_eom.py` and commit it"
    )
