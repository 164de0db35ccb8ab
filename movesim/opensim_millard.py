"""The Millard et al. (2013) musculotendon benchmark in OpenSim 4.6 with Thelen2003Muscle (scripts/opensim_millard.py
says how it is set up): run_millard(activation, ...) -> (dict of numpy arrays, wall seconds), for the benchmark
scripts (bench_muscle.py, muscle_vs_opensim.py) and its own command line."""

from __future__ import annotations

import csv
import math
import time
from dataclasses import dataclass

import numpy as np

from movesim.opensim_muscle import manager as osim_manager

COLUMNS = ("time", "activation", "l_mt", "tendon_force", "fibre_length", "fibre_velocity")


@dataclass(frozen=True)
class MuscleParams:
    f0: float = 1.0                      # max isometric force [N]
    l0: float = 0.02                     # optimal fibre length [m]
    alpha0: float = math.radians(30.0)   # pennation at optimal length [rad]
    l_ts: float = 0.20                   # tendon slack length [m]
    vmax: float = 10.0                   # max contraction velocity [l0/s]
    amplitude: float = 0.5               # path-length amplitude [l0]; 0 gives an isometric trial

    @property
    def lmt0(self) -> float:
        return self.l0 * math.cos(self.alpha0) + self.l_ts


def path_length(t, p: MuscleParams = MuscleParams()):
    """Prescribed l_mt(t) of the benchmark."""
    return p.lmt0 + p.amplitude * p.l0 * np.sin(2.0 * np.pi * np.asarray(t))


def _build_model(activation: float, p: MuscleParams, min_activation: float):
    import opensim as osim

    model = osim.Model()
    model.setName("millard2013_thelen")
    model.setGravity(osim.Vec3(0.0))
    ground = model.getGround()

    # The body's mass is irrelevant (its motion is prescribed) but must be > 0.
    body = osim.Body("slider", 1.0, osim.Vec3(0.0), osim.Inertia(1e-3))
    model.addBody(body)
    joint = osim.SliderJoint("slide", ground, body)   # translation along ground X
    coord = joint.updCoordinate()
    coord.setName("l_mt")
    coord.setRangeMin(0.0)
    coord.setRangeMax(1.0)
    coord.setDefaultValue(p.lmt0)
    # Sine(amplitude, omega, phase, offset) = A sin(omega t + phase) + offset
    coord.setPrescribedFunction(osim.Sine(p.amplitude * p.l0, 2.0 * math.pi, 0.0, p.lmt0))
    coord.setDefaultIsPrescribed(True)
    model.addJoint(joint)

    muscle = osim.Thelen2003Muscle("muscle", p.f0, p.l0, p.l_ts, p.alpha0)
    muscle.set_max_contraction_velocity(p.vmax)
    muscle.set_ignore_tendon_compliance(False)
    muscle.set_ignore_activation_dynamics(False)  # True is 'not implemented' for Thelen in 4.6
    muscle.set_minimum_activation(min_activation)
    muscle.set_min_control(min_activation)  # Thelen requires min_control >= minimum_activation
    muscle.set_default_activation(max(activation, min_activation))
    muscle.addNewPathPoint("origin", ground, osim.Vec3(0.0))
    muscle.addNewPathPoint("insertion", body, osim.Vec3(0.0))
    model.addForce(muscle)

    ctrl = osim.PrescribedController()
    ctrl.setName("constant_excitation")
    ctrl.addActuator(muscle)
    # excitation == initial activation -> activation dynamics at equilibrium
    ctrl.prescribeControlForActuator("muscle", osim.Constant(max(activation, min_activation)))
    model.addController(ctrl)
    return model


def run_millard(activation: float, step: float = 1e-3, t_end: float = 1.0,
                accuracy: float = 1e-7, min_activation: float = 0.01,
                params: MuscleParams = MuscleParams()):
    """Run one constant-activation trial.

    Returns (series, wall) where series maps each name in COLUMNS to a numpy
    array sampled every `step` seconds from 0 to t_end inclusive, and wall is
    the summed perf_counter time of the manager.integrate calls alone [s].
    """
    import opensim as osim

    if not 0.0 <= activation <= 1.0:
        raise ValueError(f"activation {activation} outside [0, 1]")
    if not (step > 0 and t_end > 0 and step <= t_end):
        raise ValueError(f"need 0 < step <= t_end (got step={step}, t_end={t_end})")

    model = _build_model(activation, params, min_activation)
    state = model.initSystem()
    model.equilibrateMuscles(state)
    muscle = osim.Muscle.safeDownCast(model.getForceSet().get("muscle"))

    n = int(round(t_end / step))
    times = np.linspace(0.0, n * step, n + 1)
    out = {c: np.empty(n + 1) for c in COLUMNS}

    def sample(k, s):
        model.realizeDynamics(s)
        out["time"][k] = s.getTime()
        out["activation"][k] = muscle.getActivation(s)
        out["l_mt"][k] = muscle.getLength(s)
        out["tendon_force"][k] = muscle.getTendonForce(s)
        out["fibre_length"][k] = muscle.getFiberLength(s)
        out["fibre_velocity"][k] = muscle.getFiberVelocity(s)

    state.setTime(0.0)
    manager = osim_manager(model, state, accuracy)
    sample(0, manager.getState())

    wall = 0.0
    for k in range(1, n + 1):
        t0 = time.perf_counter()
        s = manager.integrate(float(times[k]))
        wall += time.perf_counter() - t0
        sample(k, s)
    return out, wall


def write_csv(path, runs):
    """runs: iterable of series dicts (see run_millard); rows concatenated."""
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        for series in runs:
            for row in zip(*(series[c] for c in COLUMNS)):
                w.writerow([f"{v:.9g}" for v in row])
