#!/usr/bin/env bash
# Re-optimise the gait excitations committed in data/gait_controls.json, from nothing but the model:
#   bash scripts/reoptimize_gait.sh            # 15-35 minutes on 2 cores (35 with other jobs running); prints the wall time
# Phase 1: coarse controls (inverse dynamics, static optimisation, inverted musculotendon dynamics).
# Phase 2: growing-horizon least squares with CMA-ES inside each stage (3 passes, each kept only if it
#          lowers J), then CMA-ES on the whole half cycle (Dask, 2 workers, checkpointed: an interrupted run
#          continues with `--resume` added to the second command).
# Phase 3: a least-squares polish of the whole half cycle (out/gait_controls_phase3.json).
# Phase 4: the refinement: least squares over the whole half cycle with the nodes from 36 % of the cycle on
#          moving (node 7 of 0..15) and the swing foot's angle q8 weighted four times (README, "How the controls
#          were found").
# Deterministic: the same model and seed give the same controls, with any number of Dask workers.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
start=$(date +%s)
PY=.venv/bin/python
mkdir -p out
cargo build --release --quiet -p biomech --bin gait_coarse
$PY scripts/gait_coarse.py --nodes 16 --out out/gait_controls_coarse.json
$PY scripts/optimize_gait.py --controls out/gait_controls_coarse.json --out out/gait_controls_phase3.json \
    --horizon-stages 12 --horizon-passes 3 --stage-iterations 10 --stage-generations 15 \
    --generations 10 --popsize 16 --sigma 0.003 --polish-iterations 5 --seed 1 \
    --parameter swing_ankle_passive=riener_edrich "$@"
$PY scripts/optimize_gait.py --controls out/gait_controls_phase3.json --out "${OUT:-data/gait_controls.json}" \
    --generations 0 --polish-iterations 0 --refine-from-node 7 --refine-iterations 30 --q-weight 8=4 --seed 1
echo "reoptimize_gait: wall time $(( $(date +%s) - start )) s"
