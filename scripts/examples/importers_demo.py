#!/usr/bin/env python3
"""Smoke-test the two Python FMU importers (fmpy, libcosimpy) on an FMI 2.0 CS FMU.

Usage: .venv/bin/python scripts/examples/importers_demo.py [FMU] [--u-vr 0 --y-vr 1]
Defaults to out/lag.fmu built by scripts/examples/lag_fmu/build.sh (input u vr=0,
output y vr=1). Prints the same quantity computed three ways.
"""
import argparse
import os
import shutil
import sys
import tempfile
from ctypes import byref

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def fmpy_validate(fmu):
    from fmpy.validation import validate_fmu
    return validate_fmu(fmu)  # list of problem strings; [] == valid


def fmpy_simulate(fmu, u=1.0, dt=1e-3, t_end=1.0):
    from fmpy import simulate_fmu
    t = np.array([0.0, t_end])
    inp = np.array(list(zip(t, [u, u])), dtype=[("time", np.float64), ("u", np.float64)])
    res = simulate_fmu(fmu, start_time=0.0, stop_time=t_end, output_interval=dt,  # CS: communication step
                       input=inp, output=["y"], start_values={"tau": 0.1})
    return res  # structured array, res["time"], res["y"]


def fmpy_low_level(fmu, u_vr, y_vr, u=1.0, dt=1e-3, n=1000):
    from fmpy import read_model_description, extract
    from fmpy.fmi2 import (FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE,
                           fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE)
    from fmpy.fmi1 import calloc, free
    from fmpy.logging import addLoggerProxy

    md = read_model_description(fmu)
    unzipdir = extract(fmu)
    messages, calls = [], []

    def logger(env, instance_name, status, category, message):  # all bytes except status
        messages.append((status, category.decode(), message.decode()))

    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(logger)
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(byref(cb))  # native shim formats the printf varargs before calling `logger`

    slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                      modelIdentifier=md.coSimulation.modelIdentifier,
                      instanceName="lag1", fmiCallLogger=calls.append)
    slave.instantiate(visible=False, callbacks=cb, loggingOn=True)
    slave.setupExperiment(tolerance=None, startTime=0.0, stopTime=None)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    t = 0.0
    slave.setReal([u_vr], [u])
    for i in range(n // 2):
        slave.doStep(currentCommunicationPoint=t, communicationStepSize=dt)
        t += dt
    state = slave.getFMUstate()
    blob = slave.serializeFMUstate(state)          # bytes
    y_half = slave.getReal([y_vr])[0]
    for i in range(n // 2):
        slave.doStep(t, dt)
        t += dt
    y_end = slave.getReal([y_vr])[0]
    slave.setFMUstate(state)                        # rewind
    y_rewound = slave.getReal([y_vr])[0]
    state2 = slave.deSerializeFMUstate(blob)
    slave.setFMUstate(state2)
    slave.freeFMUstate(state)
    slave.freeFMUstate(state2)
    slave.reset()
    y_reset = slave.getReal([y_vr])[0]
    slave.terminate()
    slave.freeInstance()
    shutil.rmtree(unzipdir, ignore_errors=True)
    return dict(y_half=y_half, y_end=y_end, y_rewound=y_rewound, y_reset=y_reset,
                n_log=len(messages), first_log=messages[0] if messages else None,
                n_calls=len(calls), first_call=calls[0] if calls else None, state_bytes=len(blob))


def libcosim_run(fmu, u_vr, y_vr, u=1.0, dt=1e-3, n=1000):
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.WARNING)       # default level is very chatty (debug)
    step_ns = int(round(dt * 1e9))                 # libcosim time unit is nanoseconds (int64)
    ex = CosimExecution.from_step_size(step_size=step_ns)
    slave = CosimLocalSlave(fmu_path=os.path.abspath(fmu), instance_name="lag")
    # A failed load (bad path, no binaries/linux64/) gives a NULL pointer silently;
    # passing it to add_local_slave segfaults, so check first.
    if not slave.ptr():
        from libcosimpy._internal import get_last_error_message
        raise RuntimeError(f"libcosim could not load {fmu}: {get_last_error_message()}")
    idx = ex.add_local_slave(local_slave=slave)    # returns slave index (>=0), -1 on error
    assert idx >= 0, "add_local_slave failed"
    names = {v.name.decode(): v.reference for v in ex.slave_variables(idx)}
    last = CosimObserver.create_last_value()
    series = CosimObserver.create_time_series()
    ex.add_observer(observer=last)
    ex.add_observer(observer=series)
    series.start_time_series(idx, value_reference=y_vr, variable_type=CosimVariableType.REAL)
    ov = CosimManipulator.create_override()
    ex.add_manipulator(manipulator=ov)
    ex.real_initial_value(idx, names["tau"], 0.1)  # parameter before initialisation
    ov.slave_real_values(idx, [u_vr], [u])         # input: override manipulator
    ok = ex.step(step_count=n // 2)
    y_half = last.last_real_values(idx, [y_vr])[0]
    ok &= ex.simulate_until(target_time=n * step_ns)  # absolute time, ns
    y_end = last.last_real_values(idx, [y_vr])[0]
    t_ns, steps, ys = series.time_series_real_samples(idx, value_reference=y_vr, from_step=1, sample_count=5)
    return dict(ok=ok, y_half=y_half, y_end=y_end, t_now=ex.status().current_time * 1e-9,
                vars=names, first_samples=list(zip(t_ns, ys)))


def libcosim_ssp(fmu, dt=1e-3):
    """Two lag instances a.y -> b.u from the SSD beside this script (a.u bound to 1.0).

    from_ssp_file accepts a directory holding SystemStructure.ssd, the .ssd file itself,
    or a zipped .ssp.  ALWAYS pass step_size (ns): without it and without an OSP
    algorithm annotation in the .ssd, libcosimc returns NULL and the process segfaults."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    with tempfile.TemporaryDirectory() as d:
        os.makedirs(os.path.join(d, "resources"))
        shutil.copy(fmu, os.path.join(d, "resources", "lag.fmu"))
        shutil.copy(os.path.join(os.path.dirname(os.path.abspath(__file__)), "two_lags.ssd"),
                    os.path.join(d, "SystemStructure.ssd"))
        ex = CosimExecution.from_ssp_file(ssp_path=d, step_size=int(round(dt * 1e9)))
        idx = {i.name.decode(): i.index for i in ex.slave_infos()}
        obs = CosimObserver.create_last_value()
        ex.add_observer(obs)
        ex.simulate_until(target_time=1_000_000_000)
        return {name: obs.last_real_values(i, [0, 1]) for name, i in idx.items()}  # [u, y]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("fmu", nargs="?", default=os.path.join(ROOT, "out", "lag.fmu"))
    ap.add_argument("--u-vr", type=int, default=0)
    ap.add_argument("--y-vr", type=int, default=1)
    a = ap.parse_args(argv)
    if not os.path.isfile(a.fmu):
        sys.exit(f"error: no FMU at {a.fmu} (run scripts/examples/lag_fmu/build.sh)")
    print("validate:", fmpy_validate(a.fmu) or "no problems")
    res = fmpy_simulate(a.fmu)
    print(f"fmpy simulate_fmu: y(0.5)={res['y'][500]:.6f} y(1)={res['y'][-1]:.6f} rows={len(res)}")
    print("fmpy FMU2Slave:", fmpy_low_level(a.fmu, a.u_vr, a.y_vr))
    print("libcosimpy:", libcosim_run(a.fmu, a.u_vr, a.y_vr))
    print("libcosimpy SSP (a.u, a.y, b.u, b.y):", libcosim_ssp(a.fmu))
    exact = 2.0 * (1 - (1 - 1e-3 / 0.1) ** 1000)
    print(f"explicit-Euler reference y(1)={exact:.6f}")


if __name__ == "__main__":
    main()
