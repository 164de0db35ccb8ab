"""The gait controls optimisation (movesim.gait: controls, simulate, cost, optimize; scripts/optimize_gait.py)
through the packaged GaitSkeleton FMU.

Runs are short (0.1 s of the half cycle, a 5 ms communication step, a few nodes and generations) so that each
test takes seconds; what they check does not depend on the length: file validation, reproducibility with any
number of Dask workers and across a kill and --resume, and that a run the FMU discards costs the penalty
without stopping the optimisation.
"""

from __future__ import annotations

import json
import logging
import os
import pickle
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest

from movesim.gait.controls import Controls, ControlsError
from movesim.gait.cost import COST_OUTPUTS, PENALTY_BASE, cost, cost_terms, n_residuals, penalty, residuals
from movesim.gait.optimize import CMAOptions, OptimizeError, Problem, evaluate, optimize, residual_vector
from movesim.gait.simulate import DEFAULT_FMU, GaitSimulator, ModelMismatch, SimulationFailed

ROOT = Path(__file__).resolve().parents[1]
CLI = ROOT / "scripts" / "optimize_gait.py"
T, H, N_NODES = 0.1, 5e-3, 3  # short runs: see the module docstring


@pytest.fixture(scope="module", autouse=True)
def _fmu():
    if not DEFAULT_FMU.exists():
        pytest.fail(f"{DEFAULT_FMU} is missing: run `cargo xtask fmu` first")


@pytest.fixture(scope="module")
def sim():
    s = GaitSimulator(COST_OUTPUTS, step=H)
    yield s
    s.close()


def start_controls(u: float = 0.1) -> Controls:
    return Controls.constant(u, T, N_NODES)


# ------------------------------------------------------------------------------------------------------------
# controls files
# ------------------------------------------------------------------------------------------------------------
def good_dict() -> dict:
    return Controls.from_vector(np.linspace(0.05, 0.95, 10 * 4), 0.5928, 4,
                                model={"fmu": "GaitSkeleton", "guid": "{x}", "version": "0"}).to_dict()


def test_controls_file_round_trip_and_interpolation(tmp_path):
    c = Controls.from_dict(good_dict())
    c.save(tmp_path / "c.json")
    d = Controls.load(tmp_path / "c.json")
    assert np.array_equal(d.to_vector(), c.to_vector()) and d.duration == c.duration and d.model == c.model
    assert np.array_equal(Controls.from_vector(c.to_vector(), c.duration, c.n_nodes).nodes, c.nodes)
    t = np.linspace(-0.1, 0.7, 2001)
    u = c.u(t)
    assert u.shape == (len(t), 10) and c.u(0.2).shape == (10,)
    # PCHIP passes through the nodes and stays within their range (no overshoot); clipped to [0, 1]
    assert np.allclose(c.u(c.node_times), np.clip(c.nodes.T, 0.0, 1.0))
    assert np.all(u >= np.clip(c.nodes.min(axis=1), 0.0, 1) - 1e-12)
    assert np.all(u <= np.clip(c.nodes.max(axis=1), 0.0, 1) + 1e-12)
    assert np.all(Controls.constant(0.0, 1.0, 3).u(t) == 0.0)


def _bad(edit):
    d = good_dict()
    edit(d)
    return d


BAD = {
    "missing muscle": (lambda d: d["muscles"].pop("sw_hamstrings"), "sw_hamstrings", "missing"),
    "unknown muscle": (lambda d: d["muscles"].update(sw_soleus=[0.1] * 4), "sw_soleus", "unknown"),
    "too few nodes": (lambda d: d["muscles"].update(st_vasti=[0.1] * 3), "st_vasti", "3 nodes"),
    "too many nodes": (lambda d: d["muscles"].update(st_vasti=[0.1] * 5), "st_vasti", "5 nodes"),
    "NaN": (lambda d: d["muscles"]["st_gluteus"].__setitem__(1, float("nan")), "st_gluteus", "not finite"),
    "inf": (lambda d: d["muscles"]["sw_iliopsoas"].__setitem__(0, float("inf")), "sw_iliopsoas", "not finite"),
    "above 1": (lambda d: d["muscles"]["st_soleus"].__setitem__(2, 1.2), "st_soleus", "outside [0, 1]"),
    "below 0": (lambda d: d["muscles"]["sw_vasti"].__setitem__(3, -0.01), "sw_vasti", "outside [0, 1]"),
    "not a number": (lambda d: d["muscles"]["sw_gluteus"].__setitem__(0, "0.5"), "sw_gluteus", "not a number"),
    "not a list": (lambda d: d["muscles"].update(sw_dorsiflexors=0.5), "sw_dorsiflexors", "list"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_controls_file_is_refused_naming_the_muscle(tmp_path, case):
    edit, muscle, what = BAD[case]
    path = tmp_path / "bad.json"
    # written as Python's json does (NaN and Infinity tokens included), as a hand-edited file might be
    path.write_text(json.dumps(_bad(edit)))
    with pytest.raises(ControlsError) as e:
        Controls.load(path)
    assert muscle in str(e.value) and what in str(e.value), str(e.value)
    assert isinstance(e.value, ValueError)


def test_bad_controls_header_is_refused(tmp_path):
    for edit, what in ((lambda d: d.update(n_nodes=0), "n_nodes"), (lambda d: d.update(duration=-1.0), "duration"),
                       (lambda d: d.pop("muscles"), "muscles")):
        with pytest.raises(ControlsError, match=what):
            Controls.from_dict(_bad(edit))
    (tmp_path / "x.json").write_text("{not json")
    with pytest.raises(ControlsError, match="not JSON"):
        Controls.load(tmp_path / "x.json")


# ------------------------------------------------------------------------------------------------------------
# forward runs and the cost
# ------------------------------------------------------------------------------------------------------------
def test_simulator_records_every_communication_point_and_reruns_identically(sim):
    c = start_controls(0.2)
    a = sim.run(c)
    b = sim.run(c)
    assert len(a["time"]) == round(T / H) + 1 and a["time"][-1] == T
    assert set(COST_OUTPUTS) <= set(a)
    for k in a:
        assert np.array_equal(a[k], b[k]), k  # reset() gives the same run bit for bit
    assert sim.last_stats["steps"] == round(T / H) and 0 < sim.last_stats["do_step_s"] <= sim.last_stats["run_s"]
    # a duration that no step divides ends with a shorter step, exactly at the end
    r = sim.run(c, duration=0.0123)
    assert r["time"][-1] == 0.0123 and len(r["time"]) == 4


def test_missing_output_is_a_clear_error():
    with pytest.raises(ModelMismatch, match=r"no output no_such\[1\.\.2\]"):
        GaitSimulator(["q[1]", "no_such[1]", "no_such[2]"])


def test_cost_is_the_residuals_sum_of_squares_and_does_not_depend_on_the_step(sim):
    c = start_controls(0.15)
    res = sim.run(c)
    j = cost(res)
    r = residuals(res)
    assert len(r) == n_residuals(len(res["time"]))
    assert float(r @ r) == pytest.approx(j, rel=1e-12)
    terms = cost_terms(res)
    assert terms["tracking"] > 0 and terms["muscle"] > 0
    assert terms["total"] == pytest.approx(sum(terms["per_state"].values()) + sum(terms["per_muscle"].values()))
    fine = cost(sim.run(c, step=1e-3))
    assert j == pytest.approx(fine, rel=0.02)  # a time integral, not a sum over points


def find_discard(sim) -> tuple[Controls, SimulationFailed]:
    """Full excitation of every muscle: the stance soleus shortens until its path is too short for the tendon
    plus the shortest fibre, which the FMU discards."""
    c = start_controls(1.0)
    with pytest.raises(SimulationFailed) as e:
        sim.run(c)
    return c, e.value


def test_a_discard_raises_with_time_message_and_rows(sim):
    c, e = find_discard(sim)
    assert 0 < e.time < T
    assert "path length" in e.message or "below" in e.message, e.message
    assert e.rows["time"][-1] == pytest.approx(e.time) and len(e.rows["q[1]"]) == len(e.rows["time"])
    assert np.all(np.isfinite(e.rows["q[1]"]))
    ok = sim.run(start_controls(0.2))  # the instance is usable again
    assert ok["time"][-1] == T


def test_a_discarding_candidate_gets_the_penalty(sim):
    c, e = find_discard(sim)
    p = Problem(T, N_NODES, H)
    ev = evaluate(p, c.to_vector())
    assert ev.failed and ev.t_fail == pytest.approx(e.time) and ev.message == e.message
    assert ev.cost == penalty(ev.t_fail, T) > PENALTY_BASE
    good = evaluate(p, start_controls(0.2).to_vector())
    assert not good.failed and good.cost < PENALTY_BASE / 100
    assert penalty(0.09, T) < penalty(0.05, T)  # failing later is better
    r, ev2 = residual_vector(p, c.to_vector())  # least squares: same length, the penalty in the last element
    assert len(r) == n_residuals(p.n_points) and r[-1] ** 2 == pytest.approx(penalty(ev.t_fail, T))


def test_the_optimisation_goes_on_past_discards(caplog):
    """From all excitations at 0.6 (which the FMU discards at about 0.095 s), with a wide step: some
    candidates discard, some complete; each discard is logged with the FMU's message and penalised, every
    generation is run, and the best is a completed run."""
    caplog.set_level(logging.INFO, logger="movesim.gait.optimize")
    res = optimize(start_controls(0.6), CMAOptions(generations=3, popsize=8, sigma=0.2, seed=2), step=H, workers=1,
                   polish_iterations=0, progress=False)
    fails = [r for r in caplog.records if "the FMU failed" in r.getMessage()]
    assert res.n_failed > 0 and len(fails) == res.n_failed
    assert "path length" in fails[0].getMessage() or "below" in fails[0].getMessage()
    assert res.cma.generation == 3 and len(res.cma.history) == 3
    assert res.cma.best_cost < PENALTY_BASE and not res.controls.cost["failed"]


# ------------------------------------------------------------------------------------------------------------
# reproducibility
# ------------------------------------------------------------------------------------------------------------
def test_same_best_controls_with_one_and_two_workers():
    opts = CMAOptions(generations=3, popsize=6, sigma=0.1, seed=7)
    runs = [optimize(start_controls(0.1), opts, step=H, workers=w, polish_iterations=2, progress=False)
            for w in (1, 2)]
    a, b = (r.controls for r in runs)
    assert np.array_equal(a.to_vector(), b.to_vector())
    assert a.cost["J"] == b.cost["J"]
    assert runs[0].cma.history == runs[1].cma.history
    assert a.cost["J"] <= runs[0].cma.best_cost  # the polish does not lose ground
    assert a.model["guid"].startswith("{") and a.provenance["seed"] == 7 and a.provenance["generations"] == 3


def test_refinement_moves_only_the_late_nodes_and_lowers_j():
    """The refinement (phase 4 of scripts/reoptimize_gait.sh): least squares over the whole run with the nodes
    from refine_from_node on moving: the earlier nodes of every muscle keep their values, J does not rise, the
    result is the same with 1 and 2 workers, and a node index outside the controls is refused before any run."""
    start = Controls.from_vector(np.linspace(0.05, 0.2, 10 * N_NODES), T, N_NODES)
    runs = [optimize(start, CMAOptions(generations=0, seed=1), step=H, workers=w, polish_iterations=0,
                     refine_from_node=1, refine_iterations=2, progress=False) for w in (1, 2)]
    a, b = (r.controls for r in runs)
    assert np.array_equal(a.to_vector(), b.to_vector())
    x0, x1 = start.to_vector().reshape(10, N_NODES), a.to_vector().reshape(10, N_NODES)
    assert np.array_equal(x1[:, 0], x0[:, 0]) and not np.array_equal(x1[:, 1:], x0[:, 1:])
    p = a.provenance
    assert p["refine_from_node"] == 1 and p["cost_after_refine"] <= p["cost_before_refine"]
    assert a.cost["J"] == pytest.approx(p["cost_after_refine"], rel=1e-12)
    with pytest.raises(OptimizeError, match="refine_from_node"):
        optimize(start, CMAOptions(generations=0), step=H, workers=1, refine_from_node=N_NODES, refine_iterations=1,
                 progress=False)


def _cli(args, **kw):
    return subprocess.run([sys.executable, str(CLI), *args], capture_output=True, text=True, **kw)


def _kill_when_written(args, path: Path) -> None:
    """Run the CLI and SIGKILL it, with its embedded cluster, as soon as `path` (a checkpoint) exists."""
    # its own session, so that the kill reaches the embedded cluster's worker processes too
    p = subprocess.Popen([sys.executable, str(CLI), *args], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                         start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        while not path.exists():
            assert p.poll() is None, f"the run ended before {path.name} was written"
            assert time.monotonic() < deadline
            time.sleep(0.002)
        os.killpg(p.pid, signal.SIGKILL)
    finally:
        p.wait()


def test_kill_after_a_checkpoint_and_resume_gives_the_uninterrupted_result(tmp_path):
    start = tmp_path / "start.json"
    start_controls(0.1).save(start)
    common = ["--controls", str(start), "--generations", "10", "--popsize", "6", "--sigma", "0.1", "--seed", "5",
              "--workers", "2", "--step", str(H), "--polish-iterations", "2", "--no-progress"]
    plain = _cli([*common, "--out", str(tmp_path / "plain.json")])
    assert plain.returncode == 0, plain.stderr

    ck = tmp_path / "run.ckpt"
    out = tmp_path / "resumed.json"
    _kill_when_written([*common, "--out", str(out), "--checkpoint", str(ck)], ck)
    assert not out.exists()
    with open(ck, "rb") as f:
        gen = pickle.load(f)["generation"]
    assert 1 <= gen < 10, "killed too late to test a resume"

    again = _cli([*common, "--out", str(out), "--checkpoint", str(ck)])  # no --resume: refused, nothing lost
    assert again.returncode == 1 and "--resume" in again.stderr and ck.exists()
    resumed = _cli([*common, "--out", str(out), "--checkpoint", str(ck), "--resume"])
    assert resumed.returncode == 0, resumed.stderr
    assert f"resuming from generation {gen}" in resumed.stderr
    assert not ck.exists()  # removed once the result is written
    # the killed workers' FMU folders are gone too (swept by the next GaitSimulator)
    for d in Path(tempfile.gettempdir()).glob("movesim-gait-*-*"):
        os.kill(int(d.name.split("-")[2]), 0)  # ProcessLookupError: a dead process's folder was left
    a, b = (json.loads((tmp_path / n).read_text()) for n in ("plain.json", "resumed.json"))
    assert a["muscles"] == b["muscles"] and a["cost"]["J"] == b["cost"]["J"]
    assert a["provenance"]["history"] == b["provenance"]["history"]


def test_resume_of_another_run_is_refused(tmp_path):
    ck = tmp_path / "ck"
    optimize(start_controls(0.1), CMAOptions(generations=1, popsize=4, seed=1), step=H, workers=1,
             checkpoint=ck, polish_iterations=0, progress=False)
    with pytest.raises(OptimizeError, match="seed"):
        optimize(start_controls(0.1), CMAOptions(generations=2, popsize=4, seed=2), step=H, workers=1,
                 checkpoint=ck, resume=True, polish_iterations=0, progress=False)


def test_cli_errors_are_one_line(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(_bad(BAD["NaN"][0])))
    r = _cli(["--controls", str(bad), "--out", str(tmp_path / "o.json")])
    assert r.returncode != 0 and r.stderr.count("\n") == 1 and "st_gluteus" in r.stderr, r.stderr
    r = _cli(["--controls", str(bad), "--out", str(tmp_path / "o.json"), "--popsize", "x"])
    assert r.returncode == 2 and r.stderr.count("\n") == 1, r.stderr


def test_kill_in_the_growing_horizon_stages_and_resume_gives_the_uninterrupted_result(tmp_path):
    """The growing-horizon stages (with CMA-ES inside each) checkpoint after every stage: a run killed after
    one continues after it, and ends exactly as a run never interrupted."""
    start = tmp_path / "start.json"
    start_controls(0.1).save(start)
    common = ["--controls", str(start), "--horizon-stages", "4", "--horizon-passes", "2", "--stage-iterations", "2",
              "--stage-generations", "2", "--stage-popsize", "4", "--generations", "1", "--popsize", "4",
              "--seed", "3", "--workers", "2", "--step", str(H), "--polish-iterations", "1", "--no-progress"]
    plain = _cli([*common, "--out", str(tmp_path / "plain.json")])
    assert plain.returncode == 0, plain.stderr
    ck = tmp_path / "run.ckpt"
    hck = Path(f"{ck}.horizon1")
    out = tmp_path / "resumed.json"
    _kill_when_written([*common, "--out", str(out), "--checkpoint", str(ck)], hck)
    with open(hck, "rb") as f:
        done = len(pickle.load(f)["stages"])
    assert 1 <= done < 4, "killed too late to test a resume"
    resumed = _cli([*common, "--out", str(out), "--checkpoint", str(ck), "--resume"])
    assert resumed.returncode == 0, resumed.stderr
    assert f"after stage {done} of 4" in resumed.stderr
    a, b = (json.loads((tmp_path / n).read_text()) for n in ("plain.json", "resumed.json"))
    assert a["muscles"] == b["muscles"] and a["cost"]["J"] == b["cost"]["J"]
    assert a["provenance"]["horizon_stages"] == b["provenance"]["horizon_stages"]
    assert len(a["provenance"]["horizon_pass_costs"]) == 2
    assert not hck.exists() and not ck.exists()


def test_kill_in_the_refinement_and_resume_loses_no_step(tmp_path):
    """The refinement (phase 4) writes CHECKPOINT.refine after every accepted step: a run killed after one
    continues from it with the steps it had left (a fresh trust region there, so not bit for bit the uninterrupted
    run: scipy keeps its own), ends no worse than where it was killed, moves only the late nodes, and removes the
    checkpoint once the result is written. A checkpoint of another refinement is refused."""
    start = tmp_path / "start.json"
    start_c = Controls.from_vector(np.linspace(0.05, 0.2, 10 * N_NODES), T, N_NODES)
    start_c.save(start)
    common = ["--controls", str(start), "--generations", "0", "--polish-iterations", "0", "--refine-from-node", "1",
              "--refine-iterations", "8", "--seed", "1", "--workers", "1", "--step", str(H), "--no-progress"]
    ck = tmp_path / "run.ckpt"
    rck = Path(f"{ck}.refine")
    out = tmp_path / "resumed.json"
    p = subprocess.Popen([sys.executable, str(CLI), *common, "--out", str(out), "--checkpoint", str(ck)],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    saved = None
    try:
        deadline = time.monotonic() + 120
        while saved is None or saved["steps"] < 1:
            assert p.poll() is None, "the refinement ended before it was killed after a step"
            assert time.monotonic() < deadline
            if rck.exists():
                with open(rck, "rb") as f:
                    saved = pickle.load(f)
            time.sleep(0.002)
        os.killpg(p.pid, signal.SIGKILL)
    finally:
        p.wait()
    with open(rck, "rb") as f:
        saved = pickle.load(f)  # the last one written before the kill
    assert not out.exists() and 1 <= saved["steps"] < 8
    again = _cli([*common, "--out", str(out), "--checkpoint", str(ck)])  # no --resume: refused, nothing lost
    assert again.returncode == 1 and "--resume" in again.stderr and rck.exists(), again.stderr
    other_args = [("7" if prev == "--refine-iterations" else v) for prev, v in zip(["", *common], common)]
    other = _cli([*other_args, "--out", str(out), "--checkpoint", str(ck), "--resume"])
    assert other.returncode == 1 and "another refinement" in other.stderr and "iterations" in other.stderr, other.stderr
    resumed = _cli([*common, "--out", str(out), "--checkpoint", str(ck), "--resume"])
    assert resumed.returncode == 0, resumed.stderr
    assert f"resuming after step {saved['steps']} of 8" in resumed.stderr
    assert not rck.exists() and not ck.exists()
    b = Controls.load(out)
    x0, x1 = start_c.to_vector().reshape(10, N_NODES), b.to_vector().reshape(10, N_NODES)
    assert np.array_equal(x1[:, 0], x0[:, 0])
    assert b.cost["J"] <= saved["cost"] <= saved["cost_before"]
    assert b.provenance["cost_before_refine"] == saved["cost_before"]


def test_the_controls_record_the_parameters_they_were_optimised_with(tmp_path):
    """optimize(parameters=...) runs every candidate with those GaitSkeleton parameters and records them in the
    controls' model entry, which GaitSimulator then applies: the controls run the model they belong to."""
    r = optimize(start_controls(0.1), CMAOptions(generations=1, popsize=4, seed=1), step=H, workers=1,
                 polish_iterations=0, parameters={"swing_ankle_passive": "chapter"}, progress=False)
    assert r.controls.model["parameters"] == {"swing_ankle_passive": "chapter"}
    with GaitSimulator(COST_OUTPUTS, step=H) as sim, GaitSimulator(COST_OUTPUTS, step=H,
                                                                   parameters={"swing_ankle_passive": "chapter"}) as ch:
        bare = Controls.from_vector(r.controls.to_vector(), T, N_NODES)
        own, chapter, default = sim.run(r.controls), ch.run(bare), sim.run(bare)
    assert cost(own) == r.controls.cost["J"] == cost(chapter)
    assert cost(default) != cost(own)  # the parameter matters over this run: the check above is not vacuous
