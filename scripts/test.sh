#!/usr/bin/env bash
# The whole test suite, from a fresh machine with only Rust and python3 on it:
#   bash scripts/test.sh
# 1. the Python environment (pinned, into .venv), 2. style (rustfmt, clippy, ruff), 3. Rust unit tests,
# 4. every FMU packaged, 5. the pytest suite that drives the packaged .fmu files through FMPy and libcosim.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
# Debian tools the tests use: nm (the exported symbols; required), cc and valgrind (the C master under
# valgrind; tests/test_valgrind.py skips without them). Installed where missing when we may (CI runs as root).
if ! command -v nm >/dev/null || ! command -v cc >/dev/null || ! command -v valgrind >/dev/null; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
        export DEBIAN_FRONTEND=noninteractive
        apt-get update -qq && apt-get install -y -qq binutils gcc libc6-dev valgrind
    else
        echo "test.sh: nm, cc or valgrind is missing and cannot be installed here (not root); the valgrind test will skip" >&2
    fi
fi
bash scripts/setup_venv.sh
# Style first (fast): rustfmt (rustfmt.toml), clippy with warnings as errors (lints in Cargo.toml), ruff (ruff.toml).
if ! cargo clippy --version >/dev/null 2>&1 || ! cargo fmt --version >/dev/null 2>&1; then
    rustup component add clippy rustfmt
fi
cargo fmt --all --check
cargo clippy --workspace --all-targets --release --quiet -- -D warnings
.venv/bin/ruff check movesim scripts tests
# One release build serves the Rust tests and the packaged FMUs.
cargo test --workspace --release --quiet
cargo xtask fmu
.venv/bin/python -m pytest tests -q -p no:cacheprovider
