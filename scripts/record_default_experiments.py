"""Re-record every FMU's default-experiment fingerprint (tests/golden/default_experiments.json, movesim.golden).

Run it only in a change that means to change an FMU's behaviour, and say so in the commit; build first
(`cargo xtask fmu`).

    .venv/bin/python scripts/record_default_experiments.py
"""

from movesim.cli import run_main
from movesim.golden import GOLDEN, record


def main() -> int:
    for name, p in record().items():
        print(f"{name}: {p['rows']} rows x {p['outputs']} outputs, sha256 {p['sha256'][:16]}...")
    print(f"record_default_experiments: wrote {GOLDEN.relative_to(GOLDEN.parents[2])}")
    return 0


if __name__ == "__main__":
    run_main(main, "record_default_experiments")
