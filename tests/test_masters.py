"""The Musculotendon FMU in other masters: libcosim (C++, via libcosimpy) and FMPy's simulate_fmu."""

from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy import simulate_fmu

from support import ALPHA0, L0, LTS, Slave, fmu_path

NAME = "Musculotendon"
L_MT = L0 * math.cos(ALPHA0) + LTS + 0.1 * L0


def fmpy_trace(u: float, n: int, h: float) -> np.ndarray:
    s = Slave(NAME, "ref")
    s.init(u=u, a_start=0.0, l_mt=L_MT, v_mt=0.0)
    out = []
    for _ in range(n):
        s.step(h)
        out.append(s["F_t"])
    s.close()
    return np.array(out)


def libcosim_run(u: float, n: int, h: float, integers: dict | None = None) -> float:
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave
    from libcosimpy._internal import get_last_error_message

    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_step_size(step_size=int(round(h * 1e9)))  # libcosim counts nanoseconds
    slave = CosimLocalSlave(fmu_path=str(fmu_path(NAME)), instance_name="muscle")
    assert slave.ptr(), get_last_error_message()  # a NULL slave would crash add_local_slave
    idx = ex.add_local_slave(local_slave=slave)
    vr = {v.name.decode(): v.reference for v in ex.slave_variables(idx)}
    ex.real_initial_value(idx, vr["l_mt"], L_MT)
    ex.real_initial_value(idx, vr["u"], u)
    for name, value in (integers or {}).items():
        # the mode parameters are Integers: libcosim ignores FMI 2.0 Enumeration variables
        assert name in vr, f"libcosim does not see {name}"
        ex.integer_initial_value(idx, vr[name], value)
    last = CosimObserver.create_last_value()
    ex.add_observer(observer=last)
    assert ex.step(step_count=n)
    return last.last_real_values(idx, [vr["F_t"]])[0]


def test_runs_in_libcosim():
    h, n, u = 1e-3, 200, 0.7
    ft = libcosim_run(u, n, h)
    ref = fmpy_trace(u, n, h)[-1]
    assert math.isfinite(ft) and ft > 0.1
    assert ft == pytest.approx(ref, rel=1e-9)


def test_libcosim_sets_the_mode_parameters():
    s = Slave(NAME, "ref")
    s.init(u=0.7, a_start=0.0, l_mt=L_MT, v_mt=0.0, contraction="with_mass", force_velocity="hill")
    for _ in range(200):
        s.step(1e-3)
    ref = s["F_t"]
    s.close()
    ft = libcosim_run(0.7, 200, 1e-3, {"contraction": 2, "force_velocity": 2})
    assert ft == pytest.approx(ref, rel=1e-9)
    assert ft != pytest.approx(libcosim_run(0.7, 200, 1e-3), rel=1e-6)


def test_simulate_fmu_with_an_input_signal():
    t = np.linspace(0.0, 0.5, 501)
    signal = np.zeros(len(t), dtype=[("time", float), ("u", float), ("l_mt", float), ("v_mt", float)])
    signal["time"], signal["u"], signal["l_mt"] = t, np.where(t > 0.1, 1.0, 0.0), L_MT
    res = simulate_fmu(str(fmu_path(NAME)), stop_time=0.5, output_interval=1e-3, input=signal, output=["F_t", "a"])
    assert np.all(np.isfinite(res["F_t"]))
    before, after = res["F_t"][res["time"] < 0.1], res["F_t"][-1]
    assert np.ptp(before) < 1e-9  # equilibrium: no drift before the excitation
    assert after > 5 * before[-1]  # the excited muscle pulls
    assert res["a"][-1] == pytest.approx(1.0, abs=1e-3)
