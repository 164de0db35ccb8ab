#!/usr/bin/env bash
# The main job, from a fresh machine with only Rust and python3 on it:
#   bash scripts/run_all.sh
# Builds and packages every FMU into target/fmu/, writes the gait system as SSP (target/ssp/Gait.ssp),
# runs the co-simulations and writes the figures and CSVs into out/.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
bash scripts/setup_venv.sh
cargo xtask fmu
mkdir -p out
PY=.venv/bin/python
$PY scripts/make_ssp.py --out target/ssp/Gait.ssp
$PY scripts/muscle_vs_opensim.py --out out
$PY scripts/stress_stance.py --out out
$PY scripts/saccade_figures.py --out out
$PY scripts/gait_runs.py --out out
$PY scripts/gait_cosim.py --out out
$PY scripts/gait_walk.py --controls data/gait_controls.json --out out
echo "run_all: figures and CSVs are in out/"
ls out
