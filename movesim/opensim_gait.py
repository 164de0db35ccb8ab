"""OpenSim 4.6's gait10dof18musc run forward (18 muscles at a constant excitation, no ground contact: it falls), the peer
of the GaitSkeleton speed benchmarks (scripts/bench_gait.py, scripts/wp_gait.py, scripts/bench_cosim.py): the model
from data/opensim_gait10dof18musc.osim, started from the subject01 IK at 14 % of the cycle or from its default pose."""

from __future__ import annotations

import statistics
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OSIM = ROOT / "data" / "opensim_gait10dof18musc.osim"
IK = ROOT / "data" / "opensim_subject01_walk_IK.mot"
# Right heel strikes of the GRF file and the chapter's start fraction (biomech::gait::skeleton).
RIGHT_HEEL_STRIKES = (0.6183, 1.8533)
START_FRACTION = 0.14

med = statistics.median


def ik_state(t: float):
    """Coordinates (rad, m) and speeds at time t from the IK file (linear interpolation, central
    differences), as a dict name -> (value, speed) in the file's units (degrees for angles)."""
    import numpy as np
    import opensim as osim

    table = osim.TimeSeriesTable(str(IK))
    labels = list(table.getColumnLabels())
    tt = np.array(table.getIndependentColumn())
    data = table.getMatrix().to_numpy()
    return {lab: (float(np.interp(t, tt, data[:, j])), float(np.interp(t, tt, np.gradient(data[:, j], tt))))
            for j, lab in enumerate(labels)}


def opensim_model(u: float, start: str):
    import opensim as osim

    model = osim.Model(str(OSIM))
    ctrl = osim.PrescribedController()
    ctrl.setName("constant_excitation")
    acts = model.getActuators()
    for i in range(acts.getSize()):
        a = acts.get(i)
        ctrl.addActuator(a)
        ctrl.prescribeControlForActuator(a.getName(), osim.Constant(u))
    model.addController(ctrl)
    state = model.initSystem()
    if start == "ik":
        t0 = RIGHT_HEEL_STRIKES[0] + START_FRACTION * (RIGHT_HEEL_STRIKES[1] - RIGHT_HEEL_STRIKES[0])
        cs = model.getCoordinateSet()
        for name, (v, d) in ik_state(t0).items():
            if not cs.contains(name):
                continue
            c = cs.get(name)
            if c.getMotionType() == 1:  # Rotational: the file is in degrees
                v, d = v * 3.141592653589793 / 180.0, d * 3.141592653589793 / 180.0
            c.setValue(state, v, False)
            c.setSpeedValue(state, d)
        model.assemble(state)
    mus = model.getMuscles()
    for i in range(mus.getSize()):
        mus.get(i).setActivation(state, u)
    model.equilibrateMuscles(state)
    return model, state


def opensim_runs(t_end: float, u: float, accuracy: float, start: str, repeats: int) -> dict:
    import opensim as osim

    osim.Logger.setLevelString("error")
    # one right-hand side: realizeAcceleration of the start state, invalidated by setTime each time
    model, state = opensim_model(u, start)
    iters = 200
    per_call = []
    for _ in range(max(repeats, 5)):
        t0 = time.perf_counter()
        for _ in range(iters):
            state.setTime(0.0)
            model.realizeAcceleration(state)
        per_call.append((time.perf_counter() - t0) / iters)
    n_states = model.getNumStateVariables()
    ty0 = model.getCoordinateSet().get("pelvis_ty").getValue(state)
    times, setups, reached, steps, error = [], [], 0.0, 0, ""
    for _ in range(repeats):
        t0 = time.perf_counter()
        model, state = opensim_model(u, start)
        mgr = osim.Manager(model)
        mgr.setIntegratorMethod(osim.Manager.IntegratorMethod_RungeKuttaMerson)
        mgr.setIntegratorAccuracy(accuracy)
        state.setTime(0.0)
        mgr.initialize(state)
        setups.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        try:
            end = mgr.integrate(t_end)
            reached, error = end.getTime(), ""
        except Exception as e:  # the model failed early: how far it got is in the states table
            rows = mgr.getStatesTable()
            reached = rows.getIndependentColumn()[-1] if rows.getNumRows() else 0.0
            error = f"{type(e).__name__}: {e}".splitlines()[0]
        times.append(time.perf_counter() - t0)
        steps = mgr.getStatesTable().getNumRows() - 1
    ty = model.getCoordinateSet().get("pelvis_ty").getValue(end) if not error else float("nan")
    return {"median_s": med(times), "setup_s": med(setups), "t_reached": reached, "steps": steps,
            "rhs_s": med(per_call), "n_states": n_states, "error": error, "pelvis_ty": (ty0, ty)}
