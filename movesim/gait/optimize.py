"""Phases 2 and 3 of the gait controls: CMA-ES on the excitation nodes, then a least-squares polish.

Before CMA-ES, optionally (and by default in the documented command), the growing-horizon least squares
(polish_by_horizon): the same cost on [0, T_k] for growing T_k, only the nodes before T_k moving. It is what
makes single shooting of this underactuated body (the stance foot turns about a pinned toe) reach the reference.

Phase 2 (CMA-ES, the `cma` package, ask/tell, bounds [0, 1]) starts from given controls (the coarse
controls of phase 1) and minimises J (movesim.gait.cost) over the node vector. Each generation's candidates
are evaluated on Dask: split into batches of several candidates per task (a task costs 2-3 ms, a run of the
half cycle tens of ms), client.map(..., pure=False), gathered in submission order, one tell per generation.
Every worker process keeps one GaitSimulator (module-level, per thread) that it resets between runs.

Reproducibility: a candidate's cost depends only on its vector (the FMU is deterministic and reset before
every run), results are put back in submission order whatever worker ran them, and the sampling uses a
seeded random generator that belongs to the CMA state, so a fixed seed gives the same answer with any number
of workers. After each generation a checkpoint (the pickled CMA state with its generator, the best so far,
the generation, the options) is written atomically, so an interrupted run resumes from the last completed
generation and ends exactly as an uninterrupted one.

A candidate whose run the FMU discards costs cost.penalty(t_fail, T) and is logged; the optimisation goes on.

Phase 3 polishes the best vector with scipy.optimize.least_squares (trust-region reflective, bounds) on the
residuals of cost.residuals (sum r^2 = J); the forward-difference Jacobian is one batch of Dask tasks per
evaluation, in a fixed order. Phase 4, the refinement (refine), is the same least squares with only the late
nodes moving; it checkpoints after every accepted step and resumes from the last one (see refine).
"""

from __future__ import annotations

import dataclasses
import hashlib
import logging
import math
import os
import pickle
import tempfile
import threading
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from movesim.gait.controls import U_MAX, U_MIN, Controls
from movesim.gait.cost import (COST_OUTPUTS, DEFAULT_WEIGHTS, SPECIFIC_TENSION_MPA, CostWeights, cost_terms, penalty,
                               residuals)
from movesim.gait.simulate import DEFAULT_FMU, GaitSimulator, SimulationFailed

log = logging.getLogger("movesim.gait.optimize")
CHECKPOINT_FORMAT = 1


class OptimizeError(RuntimeError):
    """A problem with the options, the start controls or a checkpoint (reported as one line by the CLI)."""


# --------------------------------------------------------------------------------------------------------------
# What a worker needs to evaluate a vector
# --------------------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Problem:
    """The fixed part of an evaluation: the half cycle, the node count, the step, the cost and the FMU."""

    duration: float
    n_nodes: int
    step: float = 1e-3
    weights: CostWeights = DEFAULT_WEIGHTS
    specific_tension: float = SPECIFIC_TENSION_MPA
    fmu: str = str(DEFAULT_FMU)
    parameters: tuple = ()  # extra FMU start values as ((name, value), ...)
    # Run and score only [0, horizon] (None: the whole half cycle); the nodes stay spread over `duration`. The
    # stages of the growing-horizon polish (polish_by_horizon).
    horizon: float | None = None

    @property
    def run_duration(self) -> float:
        return self.duration if self.horizon is None else min(self.horizon, self.duration)

    @property
    def n_points(self) -> int:
        from movesim.gait.simulate import n_steps

        return n_steps(self.run_duration, self.step) + 1

    def controls(self, x) -> Controls:
        return Controls.from_vector(x, self.duration, self.n_nodes)


@dataclass
class Evaluation:
    """One candidate's outcome. cost: J or the penalty; t_fail/message for a failed run; times in s."""

    cost: float
    failed: bool = False
    t_fail: float | None = None
    message: str = ""
    tracking: float = math.nan
    muscle: float = math.nan
    do_step_s: float = 0.0  # inside fmi2DoStep
    run_s: float = 0.0  # the whole GaitSimulator.run
    eval_s: float = 0.0  # run plus cost, on the worker


_LOCAL = threading.local()  # per worker thread: (key, GaitSimulator)


def _simulator(problem: Problem) -> GaitSimulator:
    """The process's (thread's) GaitSimulator for this problem, made on first use and then reused."""
    st = os.stat(problem.fmu)
    key = (problem.fmu, st.st_mtime_ns, st.st_size, problem.step, problem.parameters)
    cached = getattr(_LOCAL, "sim", None)
    if cached is not None and cached[0] == key:
        return cached[1]
    if cached is not None:
        cached[1].close()
    sim = GaitSimulator(COST_OUTPUTS, step=problem.step, parameters=dict(problem.parameters), fmu=problem.fmu)
    _LOCAL.sim = (key, sim)
    return sim


def evaluate(problem: Problem, x) -> Evaluation:
    """Run one candidate vector and return its cost (or the penalty of its failure)."""
    t0 = time.perf_counter()
    sim = _simulator(problem)
    try:
        res = sim.run(problem.controls(x), duration=problem.run_duration)
    except SimulationFailed as e:
        st = sim.last_stats
        return Evaluation(penalty(e.time, problem.run_duration), True, e.time, e.message, do_step_s=st["do_step_s"],
                          run_s=st["run_s"], eval_s=time.perf_counter() - t0)
    terms = cost_terms(res, problem.weights, problem.specific_tension)
    st = sim.last_stats
    return Evaluation(terms["total"], False, tracking=terms["tracking"], muscle=terms["muscle"],
                      do_step_s=st["do_step_s"], run_s=st["run_s"], eval_s=time.perf_counter() - t0)


def evaluate_batch(problem: Problem, xs) -> list[Evaluation]:
    """The Dask task: several candidates, in order."""
    return [evaluate(problem, x) for x in xs]


def residual_vector(problem: Problem, x) -> tuple[np.ndarray, Evaluation]:
    """cost.residuals of one candidate (a failed run: its partial rows and the penalty element)."""
    t0 = time.perf_counter()
    sim = _simulator(problem)
    try:
        res = sim.run(problem.controls(x), duration=problem.run_duration)
    except SimulationFailed as e:
        r = residuals(e.rows, problem.weights, problem.specific_tension, n_points=problem.n_points,
                      failed_at=e.time, duration=problem.run_duration)
        st = sim.last_stats
        return r, Evaluation(float(r @ r), True, e.time, e.message, do_step_s=st["do_step_s"], run_s=st["run_s"],
                             eval_s=time.perf_counter() - t0)
    r = residuals(res, problem.weights, problem.specific_tension)
    st = sim.last_stats
    return r, Evaluation(float(r @ r), False, do_step_s=st["do_step_s"], run_s=st["run_s"],
                         eval_s=time.perf_counter() - t0)


def residual_batch(problem: Problem, xs) -> list[tuple[np.ndarray, Evaluation]]:
    return [residual_vector(problem, x) for x in xs]


# --------------------------------------------------------------------------------------------------------------
# Dask
# --------------------------------------------------------------------------------------------------------------
class Evaluator:
    """Evaluates lists of vectors on a Dask client, several per task, results in submission order.

    batches_per_worker: how many tasks per worker a list is split into (more balances uneven run times, e.g.
    early failures; fewer saves task overhead)."""

    def __init__(self, client, problem: Problem, n_workers: int, batches_per_worker: int = 2):
        self.client, self.problem = client, problem
        self.n_workers = max(1, int(n_workers))
        self.batches_per_worker = max(1, int(batches_per_worker))
        self.n_evaluations = 0
        self.n_failed = 0

    def _split(self, xs) -> list[list[np.ndarray]]:
        xs = [np.asarray(x, dtype=float) for x in xs]
        nb = min(len(xs), self.n_workers * self.batches_per_worker)
        bounds = np.linspace(0, len(xs), nb + 1).round().astype(int)
        return [xs[a:b] for a, b in zip(bounds[:-1], bounds[1:])]

    def _run(self, fn, xs) -> list:
        batches = self._split(xs)
        futures = self.client.map(fn, [self.problem] * len(batches), batches, pure=False)
        out = [r for batch in self.client.gather(futures) for r in batch]  # gather keeps submission order
        self.n_evaluations += len(out)
        return out

    def costs(self, xs) -> list[Evaluation]:
        out = self._run(evaluate_batch, xs)
        self.n_failed += sum(e.failed for e in out)
        return out

    def residuals(self, xs) -> list[tuple[np.ndarray, Evaluation]]:
        out = self._run(residual_batch, xs)
        self.n_failed += sum(e.failed for _, e in out)
        return out


def start_client(workers: int = 2, scheduler: str | None = None):
    """(client, cluster, n_workers): an embedded LocalCluster of `workers` single-threaded processes, or a
    client of the cluster at `scheduler` (cluster None; its workers must be able to import movesim and read
    the FMU at the same path)."""
    from distributed import Client, LocalCluster

    if scheduler:
        client = Client(scheduler, timeout="20s")
        n = len(client.scheduler_info().get("workers", {})) or 1
        return client, None, n
    # no dashboard; the scheduler's HTTP server (health routes) on a free port, not a warning about 8787 in use
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                           scheduler_kwargs={"dashboard_address": "127.0.0.1:0"}, silence_logs=logging.ERROR)
    return Client(cluster), cluster, workers


# --------------------------------------------------------------------------------------------------------------
# Phase 2: CMA-ES
# --------------------------------------------------------------------------------------------------------------
class SeededRandn:
    """randn(*shape) from a RandomState of its own: pickled with the CMA state, so a resumed run draws the same
    numbers as an uninterrupted one, whatever else used numpy's global generator meanwhile."""

    def __init__(self, seed: int):
        self.rs = np.random.RandomState(seed)

    def __call__(self, *shape):
        return self.rs.standard_normal(shape if shape else None)


@dataclass
class CMAOptions:
    generations: int = 50
    popsize: int | None = None  # None: cma's default 4 + 3 ln(n)
    sigma: float = 0.1  # initial step, in excitation units
    seed: int = 1


@dataclass
class CMAResult:
    best_x: np.ndarray
    best_cost: float
    best: Evaluation
    generation: int
    history: list = field(default_factory=list)  # (generation, best so far, generation's best, median, n failed)
    wall_time_s: float = 0.0  # the CMA phase, earlier sessions included
    earlier_sessions_s: float = 0.0  # the part of it from the checkpoint (before a --resume)
    stop: dict = field(default_factory=dict)


def _fingerprint(problem: Problem, x0: np.ndarray, opts: CMAOptions) -> dict:
    """What a checkpoint must match to be resumed (the generation count and the workers may change)."""
    return {"duration": problem.duration, "n_nodes": problem.n_nodes, "step": problem.step,
            "weights": problem.weights.to_dict(), "specific_tension": problem.specific_tension,
            "parameters": [list(p) for p in problem.parameters],
            "x0_sha256": hashlib.sha256(np.ascontiguousarray(x0, dtype=float).tobytes()).hexdigest(),
            "popsize": opts.popsize, "sigma": opts.sigma, "seed": opts.seed}


def _write_atomic(path: Path, data: bytes) -> None:
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def load_checkpoint(path) -> dict:
    try:
        with open(path, "rb") as f:
            ck = pickle.load(f)
    except FileNotFoundError:
        raise OptimizeError(f"no checkpoint {path} to resume from") from None
    except Exception as e:
        raise OptimizeError(f"checkpoint {path} is unreadable: {type(e).__name__}: {e}") from None
    if not isinstance(ck, dict) or ck.get("format") != CHECKPOINT_FORMAT:
        raise OptimizeError(f"{path} is not a checkpoint of this optimiser (format {CHECKPOINT_FORMAT})")
    return ck


def run_cma(evaluator: Evaluator, x0, opts: CMAOptions, checkpoint=None, resume: bool = False,
            progress: bool = True) -> CMAResult:
    """CMA-ES from x0 for opts.generations generations (fewer if cma's own termination criteria fire)."""
    import cma

    problem = evaluator.problem
    x0 = np.clip(np.asarray(x0, dtype=float), U_MIN, U_MAX)
    fp = _fingerprint(problem, x0, opts)
    checkpoint = Path(checkpoint) if checkpoint is not None else None
    if resume:
        if checkpoint is None:
            raise OptimizeError("--resume needs a checkpoint path")
        ck = load_checkpoint(checkpoint)
        old = ck["fingerprint"]
        diff = [k for k in fp if old.get(k) != fp[k]]
        if diff:
            shown = ", ".join(f"{k} = {old.get(k)!r} there, {fp[k]!r} here" for k in diff[:3])
            raise OptimizeError(f"checkpoint {checkpoint} is of another run: {shown}")
        es = pickle.loads(ck["es"])
        np.random.set_state(ck["np_random_state"])
        gen, best_x, best_cost, best = ck["generation"], ck["best_x"], ck["best_cost"], ck["best"]
        history, wall_before = ck["history"], ck["wall_time_s"]
        log.info("resuming from generation %d of checkpoint %s (best cost %.6g)", gen, checkpoint.name, best_cost)
    else:
        if checkpoint is not None and checkpoint.exists():
            raise OptimizeError(f"checkpoint {checkpoint} exists (an interrupted run): pass --resume to continue it "
                                "or delete it")
        np.random.seed(opts.seed)  # for anything in cma that uses numpy's global generator
        copts = {"bounds": [U_MIN, U_MAX], "randn": SeededRandn(opts.seed), "seed": np.nan,
                 "verbose": -10, "verb_log": 0, "verb_disp": 0,
                 # the generation count is ours; flat fitness (e.g. a generation of equal penalties) is no reason
                 # to stop
                 "tolflatfitness": 10 ** 9, "maxiter": 10 ** 9}
        if opts.popsize is not None:
            copts["popsize"] = int(opts.popsize)
        es = cma.CMAEvolutionStrategy(x0, opts.sigma, copts)
        gen, best_x, history, wall_before = 0, x0.copy(), [], 0.0
        # The start is a candidate too: CMA-ES only samples around its mean, and near a good start (the
        # growing-horizon result) every sample can be worse, so without this the result could be worse than
        # what it was given.
        best = evaluator.costs([x0])[0]
        best_cost = best.cost
        if best.failed:
            log.info("the start: the FMU failed at t = %.4f s (%s): penalty %.6g", best.t_fail, best.message,
                     best.cost)

    t_start = time.perf_counter()
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=opts.generations, initial=min(gen, opts.generations), desc="CMA-ES", unit="gen",
                   dynamic_ncols=True, leave=True)
        if best is not None:
            bar.set_postfix_str(f"best {best_cost:.6g}")
    stop = {}
    try:
        while gen < opts.generations:
            stop = dict(es.stop())
            if stop:
                log.info("CMA-ES stopped after generation %d: %s", gen, stop)
                break
            xs = es.ask()
            evals = evaluator.costs(xs)
            f = [e.cost for e in evals]
            for i, e in enumerate(evals):
                if e.failed:
                    log.info("generation %d, candidate %d: the FMU failed at t = %.4f s (%s): penalty %.6g",
                             gen + 1, i, e.t_fail, e.message, e.cost)
            es.tell(xs, f)
            gen += 1
            i_min = int(np.argmin(f))  # the first of equal costs: order-independent
            if f[i_min] < best_cost:
                best_cost, best_x, best = f[i_min], np.array(xs[i_min], dtype=float), evals[i_min]
            med = float(np.median(f))
            history.append((gen, best_cost, float(f[i_min]), med, sum(e.failed for e in evals)))
            if checkpoint is not None:
                ck = {"format": CHECKPOINT_FORMAT, "fingerprint": fp, "options": asdict(opts),
                      "es": pickle.dumps(es), "np_random_state": np.random.get_state(), "generation": gen,
                      "best_x": best_x, "best_cost": best_cost, "best": best, "history": history,
                      "wall_time_s": wall_before + time.perf_counter() - t_start}
                _write_atomic(checkpoint, pickle.dumps(ck))
            if bar is not None:
                bar.update(1)
                bar.set_postfix_str(f"best {best_cost:.6g}, median {med:.6g}")
    finally:
        if bar is not None:
            bar.close()
    return CMAResult(best_x, best_cost, best, gen, history, wall_before + time.perf_counter() - t_start, wall_before,
                     stop)


# --------------------------------------------------------------------------------------------------------------
# Phase 3: least-squares polish
# --------------------------------------------------------------------------------------------------------------
@dataclass
class PolishResult:
    x: np.ndarray
    cost_before: float
    cost_after: float
    nfev: int
    njev: int
    message: str
    wall_time_s: float


def polish(evaluator: Evaluator, x0, iterations: int = 20, fd_step: float = 1e-3, active=None,
           on_jacobian=None) -> PolishResult:
    """scipy least_squares (trf, bounds [0, 1]) from x0, at most `iterations` trust-region steps (residual
    evaluations after the first: scipy's max_nfev = iterations + 1, each accepted step followed by a Jacobian); the
    Jacobian by forward differences of step fd_step (backward where the forward point would leave the bounds),
    all its columns in one batch of Dask tasks. active: the indices of x that move (None: all); the others stay
    at x0's values. on_jacobian(x, cost, steps): called at every point where a Jacobian is taken (the start and each
    accepted step) with the whole vector, its J and the trust-region steps spent so far, accepted or not (the
    residual evaluations after the first): the refinement's checkpoint."""
    from scipy.optimize import least_squares

    t0 = time.perf_counter()
    x0 = np.clip(np.asarray(x0, dtype=float), U_MIN, U_MAX)
    idx = np.arange(len(x0)) if active is None else np.asarray(active, dtype=int)
    cache: dict[bytes, np.ndarray] = {}

    def full(z):
        x = x0.copy()
        x[idx] = z
        return x

    def fun(z):
        key = np.asarray(z, dtype=float).tobytes()
        if key not in cache:
            (r, e), = evaluator.residuals([full(z)])
            fun.n += 1
            if e.failed:
                log.info("polish: the FMU failed at t = %.4f s (%s): penalty", e.t_fail, e.message)
            cache.clear()  # only the last point is asked for again (by jac)
            cache[key] = r
        return cache[key]

    def jac(z):
        z = np.asarray(z, dtype=float)
        r0 = fun(z)
        h = np.where(z + fd_step <= U_MAX, fd_step, -fd_step)
        zs = [full(z + hj * e) for hj, e in zip(h, np.eye(len(z)))]
        cols = evaluator.residuals(zs)
        if on_jacobian is not None:
            on_jacobian(full(z), float(r0 @ r0), fun.n - 1)
        return np.column_stack([(r - r0) / h[j] for j, (r, _) in enumerate(cols)])

    fun.n = 0

    z0 = x0[idx]
    r0 = fun(z0)
    before = float(r0 @ r0)
    if iterations <= 0:
        return PolishResult(x0, before, before, 0, 0, "no polish iterations", time.perf_counter() - t0)
    res = least_squares(fun, z0, jac=jac, bounds=(U_MIN, U_MAX), method="trf", max_nfev=int(iterations) + 1,
                        x_scale="jac")
    z = np.clip(res.x, U_MIN, U_MAX)
    r = fun(z)
    after = float(r @ r)
    x = full(z)
    if after > before:  # trf accepts only decreasing steps; keep the start should rounding say otherwise
        x, after = x0, before
    return PolishResult(x, before, after, int(res.nfev), int(res.njev or 0), str(res.message),
                        time.perf_counter() - t0)


def refine_checkpoint(checkpoint) -> Path:
    """The refinement's checkpoint beside the CMA-ES one."""
    return Path(f"{checkpoint}.refine")


def refine(evaluator: Evaluator, x0, from_node: int, iterations: int, checkpoint=None,
           resume: bool = False) -> PolishResult:
    """Least squares over the whole half cycle with only the nodes from `from_node` on moving (every muscle).

    checkpoint: after every accepted step the vector, its J and the steps taken are written there; with resume
    a killed refinement continues from the last of them with the steps it had left. scipy's least_squares keeps
    its trust region to itself, so the continued run starts a new one there: it loses no step taken, but it is
    not the uninterrupted run bit for bit (the CMA-ES and growing-horizon phases are).

    Why not all nodes (the polish): on this unstable motion a change of an early node is amplified along the
    rest of the run, and the trust region over all 160 nodes collapses at its start (measured: the polish of the
    committed run stopped where it began); the early nodes hold what the growing horizon settled, and the late
    ones still see the cost of the whole run, not of a horizon, so what they change after touch-down is paid for
    (a growing-horizon pass over the late stages, greedy per stage, raised J 5-fold)."""
    n_nodes = evaluator.problem.n_nodes
    x0 = np.asarray(x0, dtype=float)
    active = np.array([k * n_nodes + j for k in range(len(x0) // n_nodes) for j in range(from_node, n_nodes)])
    if checkpoint is None:
        return polish(evaluator, x0, iterations, active=active)
    ck = Path(checkpoint)
    # the fingerprint of the refinement's own start, so that a checkpoint of another refinement is refused
    fp = {**_fingerprint(evaluator.problem, x0, CMAOptions(generations=0)), "from_node": from_node,
          "iterations": iterations}
    x_from, done, before = x0, 0, None
    if resume and ck.exists():
        saved = load_checkpoint(ck)
        if saved.get("kind") != "refine" or saved.get("fingerprint") != fp:
            diff = sorted(k for k in fp if saved.get("fingerprint", {}).get(k) != fp[k])
            raise OptimizeError(f"checkpoint {ck} belongs to another refinement (differs in: {', '.join(diff)})")
        x_from, done, before = np.asarray(saved["x"], dtype=float), int(saved["steps"]), saved["cost_before"]
        log.info("refinement: resuming after step %d of %d (J %.6g)", done, iterations, saved["cost"])
    elif ck.exists():
        raise OptimizeError(f"the refinement's checkpoint {ck} exists: pass --resume to continue it, or remove it")
    first = {}

    def save(x, cost, spent):
        first.setdefault("cost", cost)
        steps = done + spent
        _write_atomic(ck, pickle.dumps({"format": CHECKPOINT_FORMAT, "kind": "refine", "fingerprint": fp, "x": x,
                                        "cost": cost, "steps": steps,
                                        "cost_before": before if before is not None else first["cost"]}))

    res = polish(evaluator, x_from, max(iterations - done, 0), active=active, on_jacobian=save)
    if before is not None:
        res = dataclasses.replace(res, cost_before=before)
    return res


class SubspaceEvaluator:
    """An Evaluator over the entries `active` of a vector, the others held at `x` (CMA-ES inside a stage)."""

    def __init__(self, evaluator: Evaluator, x, active):
        self.evaluator, self.x, self.active = evaluator, np.asarray(x, dtype=float), np.asarray(active, dtype=int)
        self.problem = evaluator.problem

    def full(self, z) -> np.ndarray:
        x = self.x.copy()
        x[self.active] = z
        return x

    def costs(self, zs) -> list[Evaluation]:
        return self.evaluator.costs([self.full(z) for z in zs])


def horizon_checkpoint(checkpoint, k: int) -> Path:
    """The checkpoint file of growing-horizon pass k (0-based) beside the CMA-ES one."""
    return Path(f"{checkpoint}.horizon{k + 1}")


def horizons_for(duration: float, n_stages: int) -> list[float]:
    """n_stages horizons equally spaced up to the whole half cycle."""
    return [duration * (k + 1) / n_stages for k in range(n_stages)]


def polish_by_horizon(client, problem: Problem, n_workers: int, x0, horizons, iterations: int = 10,
                      progress: bool = True, checkpoint=None, resume: bool = False,
                      stage_cma: CMAOptions | None = None) -> tuple[np.ndarray, list, float]:
    """The least-squares dynamic optimisation over a growing horizon: for each horizon T_k (ascending, the last
    the whole half cycle) the nodes of the last three node intervals before T_k move (a node shapes the PCHIP curve
    up to the next one) and the cost is that of [0, T_k]. Early excitations settle the early motion before later
    ones are asked to correct it: single shooting over the whole half cycle at once (CMA-ES or least squares)
    drifts into minima where the stance heel lifts early and the body never recovers (measured: J 1170-1890 from
    the coarse controls, against 115 this way). After every stage a checkpoint (the vector and the stages so far)
    is written atomically; resume continues after the last completed stage with the same result.
    stage_cma: CMA-ES on the stage's moving nodes before its least squares (its own seed per stage, seed + k),
    a global search inside the stage that can change which way a contact event goes (the swing heel touching
    down a few per cent earlier or later), where least squares only follows its own basin.
    Returns (x, stages, wall time in s over all sessions), a stage being
    (T_k, moving nodes per muscle, cost before, cost after, evaluations)."""
    x = np.clip(np.asarray(x0, dtype=float), U_MIN, U_MAX)
    n_nodes = problem.n_nodes
    node_t = np.linspace(0.0, problem.duration, n_nodes)
    spacing = problem.duration / (n_nodes - 1)
    stages: list = []
    fp = {"horizons": [float(h) for h in horizons], "iterations": int(iterations), "problem": repr(problem),
          "stage_cma": None if stage_cma is None else asdict(stage_cma),
          "x0_sha256": hashlib.sha256(np.ascontiguousarray(x, dtype=float).tobytes()).hexdigest()}
    wall_before = 0.0
    checkpoint = Path(checkpoint) if checkpoint is not None else None
    if resume and checkpoint is not None and checkpoint.exists():
        ck = load_checkpoint(checkpoint)
        if ck.get("fingerprint") != fp:
            raise OptimizeError(f"checkpoint {checkpoint} is of another run (horizons, iterations, problem or start)")
        x, stages, wall_before = ck["x"], ck["stages"], ck["wall_time_s"]
        log.info("resuming the growing-horizon stages after stage %d of %d", len(stages), len(horizons))
    elif checkpoint is not None and checkpoint.exists():
        raise OptimizeError(f"checkpoint {checkpoint} exists (an interrupted run): pass --resume to continue it "
                            "or delete it")
    t_start = time.perf_counter()
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(horizons), initial=len(stages), desc="growing horizon", unit="stage",
                   dynamic_ncols=True)
    try:
        for T in horizons[len(stages):]:
            p = dataclasses.replace(problem, horizon=float(T))
            ev = Evaluator(client, p, n_workers)
            moving = np.flatnonzero((node_t < T + 1e-12) & (node_t > T - 3 * spacing - 1e-12))
            active = np.concatenate([k * n_nodes + moving for k in range(len(x) // n_nodes)])
            if stage_cma is not None and stage_cma.generations > 0:
                sub = SubspaceEvaluator(ev, x, active)
                opts = dataclasses.replace(stage_cma, seed=stage_cma.seed + len(stages))
                cr = run_cma(sub, x[active], opts, progress=False)
                x = sub.full(cr.best_x)
            pr = polish(ev, x, iterations, active=active)
            x = pr.x
            stages.append((float(T), int(len(moving)), pr.cost_before, pr.cost_after, ev.n_evaluations))
            log.info("horizon %.3f s: %d nodes per muscle move, cost %.6g -> %.6g", T, len(moving), pr.cost_before,
                     pr.cost_after)
            if checkpoint is not None:
                ck = {"format": CHECKPOINT_FORMAT, "fingerprint": fp, "x": x, "stages": stages,
                      "wall_time_s": wall_before + time.perf_counter() - t_start}
                _write_atomic(checkpoint, pickle.dumps(ck))
            if bar is not None:
                bar.update(1)
                bar.set_postfix_str(f"T {T:.3f} s, cost {pr.cost_after:.6g}")
    finally:
        if bar is not None:
            bar.close()
    return x, stages, wall_before + time.perf_counter() - t_start


# --------------------------------------------------------------------------------------------------------------
# Both phases
# --------------------------------------------------------------------------------------------------------------
@dataclass
class OptimizeResult:
    controls: Controls
    cma: CMAResult
    polish: PolishResult | None
    wall_time_s: float
    n_evaluations: int
    n_failed: int


def optimize(start: Controls, opts: CMAOptions, *, step: float = 1e-3, workers: int = 2, scheduler: str | None = None,
             checkpoint=None, resume: bool = False, polish_iterations: int = 20, weights: CostWeights = DEFAULT_WEIGHTS,
             specific_tension: float = SPECIFIC_TENSION_MPA, fmu=None, parameters: dict | None = None,
             progress: bool = True, client=None, n_workers: int | None = None, model: dict | None = None,
             provenance: dict | None = None, horizon_stages: int = 0, stage_iterations: int = 10,
             stage_cma: CMAOptions | None = None, horizon_passes: int = 1, horizon_first: int = 1,
             refine_from_node: int | None = None, refine_iterations: int = 0) -> OptimizeResult:
    """CMA-ES from `start`, then the polish; returns the optimised Controls (cost and provenance filled in).

    client/n_workers: use an existing Dask client instead of starting one. model: the FMU identity recorded in
    the result (default: read from the FMU's modelDescription). horizon_stages > 0: first the growing-horizon
    least squares (polish_by_horizon, stage_iterations steps a stage, its own checkpoint CHECKPOINT.horizon),
    and CMA-ES from its result. horizon_first > 1: the passes skip the stages before that one (1-based), the
    refinement of a solution whose early part is already settled. refine_iterations > 0: after the polish, the
    refinement (least squares over the whole half cycle, only the nodes from refine_from_node on moving)."""
    from movesim.gait.simulate import describe_fmu

    t0 = time.perf_counter()
    fmu = str(Path(fmu) if fmu is not None else DEFAULT_FMU)
    model = model or {k: v for k, v in describe_fmu(fmu, COST_OUTPUTS).items() if k != "default_duration"}
    if parameters:  # the controls belong to the FMU with these parameters (GaitSimulator applies them)
        model = {**model, "parameters": dict(parameters)}
    problem = Problem(start.duration, start.n_nodes, float(step), weights, float(specific_tension), fmu,
                      tuple(sorted((parameters or {}).items())))
    own = client is None
    cluster = None
    if not 1 <= horizon_first <= max(1, horizon_stages):
        raise OptimizeError(f"horizon_first = {horizon_first}: need 1 <= horizon_first <= horizon_stages = {horizon_stages}")
    if refine_iterations > 0 and not (refine_from_node is not None and 0 <= refine_from_node < start.n_nodes):
        raise OptimizeError(f"the refinement needs 0 <= refine_from_node < {start.n_nodes}, got {refine_from_node}")
    if own:
        client, cluster, n_workers = start_client(workers, scheduler)
    try:
        ev = Evaluator(client, problem, n_workers or workers)
        x_start, stages, horizon_wall = start.to_vector(), [], 0.0
        cost_start = None
        if horizon_stages > 0:  # (without them CMA-ES evaluates the start itself)
            e0 = ev.costs([x_start])[0]
            cost_start = e0.cost
            if e0.failed:
                log.info("the start: the FMU failed at t = %.4f s (%s): penalty %.6g", e0.t_fail, e0.message, e0.cost)
        pass_costs = []
        if horizon_stages > 0:
            # Pass after pass from the best so far; a pass is kept only if it lowers J over the whole half cycle
            # (its stages are greedy: a stage that lowers the cost of its own [0, T_k] can raise what follows).
            best_j = cost_start if cost_start is not None else math.inf
            for k in range(max(1, horizon_passes)):
                hck = None if checkpoint is None else horizon_checkpoint(checkpoint, k)
                xk, st, w = polish_by_horizon(
                    client, problem, n_workers or workers, x_start,
                    horizons_for(problem.duration, horizon_stages)[horizon_first - 1:],
                    stage_iterations, progress=progress, checkpoint=hck, resume=resume, stage_cma=stage_cma)
                jk = ev.costs([xk])[0].cost
                stages += [[k + 1, *s_] for s_ in st]
                horizon_wall += w
                pass_costs.append(jk)
                log.info("growing-horizon pass %d: J %.6g (%s)", k + 1, jk, "kept" if jk < best_j else "not kept")
                if jk < best_j:
                    x_start, best_j = xk, jk
        cost_after_horizon = ev.costs([x_start])[0].cost if horizon_stages > 0 else None
        # a run killed before its CMA-ES phase has no CMA checkpoint yet: that phase then starts afresh
        resume_cma = resume and (checkpoint is None or Path(checkpoint).exists())
        cma_res = run_cma(ev, x_start, opts, checkpoint=checkpoint, resume=resume_cma, progress=progress)
        pol = None
        x = cma_res.best_x
        if polish_iterations > 0:
            pol = polish(ev, x, polish_iterations)
            log.info("polish: cost %.6g -> %.6g (%d residual evaluations, %d Jacobians, %s)", pol.cost_before,
                     pol.cost_after, pol.nfev, pol.njev, pol.message)
            x = pol.x
        ref = None
        if refine_iterations > 0:
            ref = refine(ev, x, refine_from_node, refine_iterations,
                         checkpoint=None if checkpoint is None else refine_checkpoint(checkpoint), resume=resume)
            log.info("refinement (nodes %d.. moving): cost %.6g -> %.6g (%d residual evaluations, %d Jacobians, %s)",
                     refine_from_node, ref.cost_before, ref.cost_after, ref.nfev, ref.njev, ref.message)
            x = ref.x
        final = ev.costs([x])[0]
    finally:
        if own:
            client.close()
            if cluster is not None:
                cluster.close()
    wall = cma_res.earlier_sessions_s + time.perf_counter() - t0
    cost = {"J": final.cost, "tracking": final.tracking, "muscle": final.muscle, "failed": final.failed,
            "specific_tension_MPa": specific_tension, "weights": weights.to_dict(), "step": step,
            "definition": "time integral of (4.0.2) over the half cycle, trapezoidal over the communication points"}
    prov = {"method": ("growing-horizon least squares, " if horizon_stages > 0 else "")
            + "CMA-ES (cma ask/tell, bounds [0, 1]) then scipy least_squares (trf) polish",
            "horizon_stages": [list(st) for st in stages], "stage_iterations": stage_iterations,
            "stage_cma": None if stage_cma is None else asdict(stage_cma),
            "cost_start": cost_start,
            "cost_after_horizon": cost_after_horizon, "horizon_wall_time_s": horizon_wall,
            "horizon_pass_costs": pass_costs, "horizon_first": horizon_first,
            "generations": cma_res.generation, "popsize": opts.popsize, "sigma": opts.sigma, "seed": opts.seed,
            "cost_after_cma": cma_res.best_cost,
            "cost_before_polish": pol.cost_before if pol else None, "cost_after_polish": pol.cost_after if pol else None,
            "polish_evaluations": pol.nfev if pol else 0,
            "refine_from_node": refine_from_node if ref else None, "refine_iterations": refine_iterations if ref else 0,
            "cost_before_refine": ref.cost_before if ref else None, "cost_after_refine": ref.cost_after if ref else None,
            "evaluations": ev.n_evaluations,
            "failed_evaluations": ev.n_failed, "wall_time_s": wall, "history": cma_res.history}
    prov.update(provenance or {})
    out = start.with_vector(x, model=model, cost=cost, provenance=prov)
    return OptimizeResult(out, cma_res, pol, wall, ev.n_evaluations, ev.n_failed)
