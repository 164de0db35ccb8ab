"""Optimise the gait excitations: the dynamic optimisation (phase 2: optionally a growing-horizon least squares,
then CMA-ES) from given controls, then a least-squares polish (phase 3).

The cost is the chapter's (4.0.2) integrated over the half cycle (movesim.gait.cost); the runs are the
monolithic GaitSkeleton FMU (target/fmu/GaitSkeleton.fmu, muscles inside), evaluated in parallel on Dask: an
embedded LocalCluster of --workers processes, or the cluster at --scheduler (whose workers must import movesim
and see the FMU at the same path). A checkpoint is written after every generation; --resume continues an
interrupted run from it, with the same result as an uninterrupted run. The checkpoint is removed once OUT is
written (--keep-checkpoint keeps it).

    .venv/bin/python scripts/optimize_gait.py --controls coarse.json --out optimised.json \\
        [--generations 50] [--popsize N] [--sigma 0.1] [--seed 1] [--workers 2] [--scheduler ADDRESS] \\
        [--checkpoint PATH] [--resume] [--polish-iterations 20] [--step 0.001]
"""

from __future__ import annotations

import argparse
import hashlib
import logging
import sys
import time
from pathlib import Path


from movesim.cli import Parser, non_negative_int, positive, positive_int  # noqa: E402

PROG = "optimize_gait"


def popsize(text: str) -> int:
    v = positive_int(text)
    if v < 2:
        raise argparse.ArgumentTypeError(f"CMA-ES needs a population of at least 2: {text!r}")
    return v


class _TqdmHandler(logging.Handler):
    """Log lines that do not break the progress bar."""

    def emit(self, record):
        from tqdm import tqdm

        tqdm.write(self.format(record), file=sys.stderr)


def parser() -> Parser:
    ap = Parser(prog=PROG, description=__doc__.split("\n")[0])
    ap.add_argument("--controls", type=Path, required=True, help="start controls JSON (the coarse controls)")
    ap.add_argument("--out", type=Path, required=True, help="the optimised controls JSON to write")
    ap.add_argument("--generations", type=non_negative_int, default=50, help="CMA-ES generations (default 50)")
    ap.add_argument("--popsize", type=popsize, default=None, help="CMA-ES population (default cma's 4 + 3 ln n)")
    ap.add_argument("--sigma", type=positive, default=0.1, help="initial CMA-ES step in excitation units (default 0.1)")
    ap.add_argument("--seed", type=non_negative_int, default=1, help="random seed (default 1)")
    ap.add_argument("--workers", type=positive_int, default=2, help="Dask worker processes of the embedded cluster (default 2)")
    ap.add_argument("--scheduler", metavar="ADDRESS", default=None, help="use the Dask cluster at ADDRESS instead")
    ap.add_argument("--checkpoint", type=Path, default=None, help="checkpoint file (default OUT.checkpoint)")
    ap.add_argument("--resume", action="store_true", help="continue the run saved in the checkpoint")
    ap.add_argument("--keep-checkpoint", action="store_true", help="keep the checkpoint after writing OUT")
    ap.add_argument("--polish-iterations", type=non_negative_int, default=20,
                    help="least-squares trust-region steps of the polish, 0 = no polish (default 20)")
    ap.add_argument("--horizon-stages", type=non_negative_int, default=0,
                    help="stages of the growing-horizon least squares before CMA-ES, 0 = none (default 0)")
    ap.add_argument("--horizon-passes", type=positive_int, default=1,
                    help="growing-horizon passes, each from the best so far and kept only if it lowers J (default 1)")
    ap.add_argument("--horizon-from", type=positive_int, default=1, metavar="K",
                    help="start each growing-horizon pass at stage K (1-based), skipping the earlier ones: the "
                         "refinement of controls whose early part is settled (default 1)")
    ap.add_argument("--stage-iterations", type=non_negative_int, default=10,
                    help="least-squares steps per growing-horizon stage (default 10)")
    ap.add_argument("--stage-generations", type=non_negative_int, default=0,
                    help="CMA-ES generations inside each growing-horizon stage before its least squares (default 0)")
    ap.add_argument("--stage-popsize", type=popsize, default=16, help="CMA-ES population inside a stage (default 16)")
    ap.add_argument("--stage-sigma", type=positive, default=0.05, help="CMA-ES step inside a stage (default 0.05)")
    ap.add_argument("--refine-from-node", type=non_negative_int, default=None, metavar="K",
                    help="the refinement after the polish: least squares over the whole half cycle with only the nodes "
                         "K.. (0-based) of every muscle moving")
    ap.add_argument("--refine-iterations", type=non_negative_int, default=0,
                    help="least-squares steps of the refinement, 0 = none (default 0)")
    ap.add_argument("--step", type=positive, default=1e-3, help="communication step, s (default 0.001)")
    ap.add_argument("--q-weight", type=q_weight, action="append", default=[], metavar="I=FACTOR",
                    help="scale the cost weight w_q of generalized coordinate qI (1..8) by FACTOR (repeatable)")
    ap.add_argument("--parameter", type=fmu_parameter, action="append", default=[], metavar="NAME=VALUE",
                    help="a GaitSkeleton parameter for every run, recorded in the controls (repeatable; default: those "
                         "the start controls belong to)")
    ap.add_argument("--no-progress", action="store_true", help="no progress bar")
    return ap


def fmu_parameter(text: str) -> tuple[str, str | float]:
    """NAME=VALUE: an enumeration item or a number."""
    import argparse

    name, sep, value = text.partition("=")
    if not sep or not name or not value:
        raise argparse.ArgumentTypeError(f"not NAME=VALUE: {text!r}")
    try:
        return name, float(value)
    except ValueError:
        return name, value


def q_weight(text: str) -> tuple[int, float]:
    """I=FACTOR: coordinate index 1..8 and a positive factor."""
    import argparse
    import math

    try:
        i, f = text.split("=")
        i, f = int(i), float(f)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not I=FACTOR: {text!r}")
    if not (1 <= i <= 8 and f > 0 and math.isfinite(f)):
        raise argparse.ArgumentTypeError(f"need 1 <= I <= 8 and FACTOR > 0: {text!r}")
    return i, f


def main(argv=None) -> int:
    a = parser().parse_args(argv)
    t0 = time.perf_counter()
    logger = logging.getLogger("movesim.gait.optimize")
    handler = _TqdmHandler()
    handler.setFormatter(logging.Formatter(f"{PROG}: %(message)s"))
    logger.addHandler(handler)
    logger.setLevel(logging.INFO)
    logger.propagate = False

    from movesim.gait.controls import Controls
    from movesim.gait.cost import COST_OUTPUTS
    from movesim.gait.optimize import CMAOptions, horizon_checkpoint, optimize, refine_checkpoint
    from movesim.gait.simulate import describe_fmu

    start = Controls.load(a.controls)
    for p, what in ((a.out, "--out"), (a.checkpoint, "--checkpoint")):
        if p is not None and not p.parent.resolve().is_dir():
            raise FileNotFoundError(f"{what}: the folder {p.parent} does not exist")
    checkpoint = a.checkpoint or a.out.with_name(a.out.name + ".checkpoint")
    model = describe_fmu(None, COST_OUTPUTS)
    model.pop("default_duration")
    if isinstance(start.model, dict) and start.model.get("guid") not in (None, model["guid"]):
        logger.info("note: %s was made with GaitSkeleton %s, the FMU now is %s", a.controls.name,
                    start.model.get("guid"), model["guid"])
    prov = {"tool": "scripts/optimize_gait.py", "step": a.step, "workers": None if a.scheduler else a.workers,
            "start_controls": {"file": a.controls.name, "sha256": hashlib.sha256(a.controls.read_bytes()).hexdigest(),
                               "cost": start.cost, "provenance": start.provenance},
            "polish_iterations": a.polish_iterations}
    opts = CMAOptions(generations=a.generations, popsize=a.popsize, sigma=a.sigma, seed=a.seed)
    from dataclasses import replace

    from movesim.gait.cost import DEFAULT_WEIGHTS

    w_q = list(DEFAULT_WEIGHTS.w_q)
    for i, f in a.q_weight:
        w_q[i - 1] *= f
    weights = replace(DEFAULT_WEIGHTS, w_q=tuple(w_q))
    from movesim.gait.simulate import controls_parameters

    parameters = dict(a.parameter) if a.parameter else controls_parameters(start)
    res = optimize(start, opts, step=a.step, workers=a.workers, scheduler=a.scheduler, checkpoint=checkpoint,
                   weights=weights, parameters=parameters,
                   resume=a.resume, polish_iterations=a.polish_iterations, progress=not a.no_progress, model=model,
                   provenance=prov, horizon_stages=a.horizon_stages, stage_iterations=a.stage_iterations,
                   horizon_passes=a.horizon_passes, horizon_first=a.horizon_from,
                   refine_from_node=a.refine_from_node, refine_iterations=a.refine_iterations,
                   stage_cma=CMAOptions(generations=a.stage_generations, popsize=a.stage_popsize, sigma=a.stage_sigma,
                                        seed=a.seed) if a.stage_generations > 0 else None)
    session = time.perf_counter() - t0
    earlier = res.cma.earlier_sessions_s
    res.controls.provenance["wall_time_s"] = earlier + session  # all sessions of a resumed run
    res.controls.save(a.out)
    if not a.keep_checkpoint:
        for ck in (checkpoint, refine_checkpoint(checkpoint),
                   *(horizon_checkpoint(checkpoint, k) for k in range(a.horizon_passes))):
            if ck.exists():
                ck.unlink()
    c = res.controls.cost
    pol = (f"; polish {res.polish.cost_before:.6g} -> {res.polish.cost_after:.6g}" if res.polish else "")
    if a.refine_iterations:
        p = res.controls.provenance
        pol += f"; refinement {p['cost_before_refine']:.6g} -> {p['cost_after_refine']:.6g}"
    print(f"{PROG}: {res.cma.generation} generations, {res.n_evaluations} runs ({res.n_failed} failed): "
          f"CMA-ES best {res.cma.best_cost:.6g}{pol}; J = {c['J']:.6g} (tracking {c['tracking']:.6g}, "
          f"muscle {c['muscle']:.6g}); wrote {a.out}")
    print(f"{PROG}: wall time {session:.1f} s" + (f" (and {earlier:.1f} s before the resume)" if earlier else ""))
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted; continue with --resume", file=sys.stderr)
        sys.exit(130)
    except Exception as e:  # one line, non-zero exit
        print(f"{PROG}: error: {type(e).__name__}: {e}", file=sys.stderr)
        sys.exit(1)
