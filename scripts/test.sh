#!/usr/bin/env bash
# The whole test suite, from a fresh machine with only Rust and python3 on it:
#   bash scripts/test.sh
# 1. the Python environment (pinned, into .venv), 2. Rust unit tests, 3. every FMU packaged,
# 4. the pytest suite that drives the packaged .fmu files through FMPy and libcosim.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
command -v nm >/dev/null || { export DEBIAN_FRONTEND=noninteractive; apt-get update -qq && apt-get install -y -qq binutils; }
bash scripts/setup_venv.sh
# One release build serves the Rust tests and the packaged FMUs.
cargo test --workspace --release --quiet
cargo xtask fmu
.venv/bin/python -m pytest tests -q -p no:cacheprovider
