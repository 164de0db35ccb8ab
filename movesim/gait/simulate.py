"""Forward runs of the monolithic GaitSkeleton FMU (muscles = internal) under given excitation Controls.

A run: reset the instance (after the first run), set the parameters and u(0), initialize, then for each
communication point t_n = n h (the last step shortened to end exactly at T): set the ten excitations to
u(t_n) (held over the step, the FMU cannot interpolate inputs), fmi2DoStep to t_n+1, read every requested
output with one fmi2GetReal. The result is a dict of numpy arrays: "time" and each output, one value per
communication point (t = 0 included).

One GaitSimulator extracts the FMU once (into a temporary folder that is removed on close(), when the
object is collected or at interpreter exit, whatever the runs did; those of killed processes are removed by the
next GaitSimulator made on the machine) and keeps one FMU2Slave that it resets
between runs, as FMPy's examples/parameter_variation.py does; the value references are looked up once and
the ctypes arrays for the per-step calls are allocated once.

A discard or error of the FMU (at initialization or in a step) raises SimulationFailed with the time, the
FMU's own message and the rows recorded so far. The FMU's messages reach us through one logger function
shared by every GaitSimulator of the process: FMPy's logger proxy keeps a single callback per process (the
last-instantiated FMU's), so the messages are sorted by the instance name the FMU passes with each.
"""

from __future__ import annotations

import ctypes
import itertools
import os
import re
import shutil
import tempfile
import threading
import time as _time
import weakref
from pathlib import Path

import numpy as np

from movesim.gait.controls import Controls
from movesim.gait.names import EXCITATIONS
from movesim.slave import enumeration_items

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_FMU = ROOT / "target" / "fmu" / "GaitSkeleton.fmu"
STATUS = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"]


class SimulationFailed(RuntimeError):
    """The FMU discarded or refused a run. time: start of the failed step (s); message: the FMU's message;
    rows: dict of the arrays recorded up to and including `time`."""

    def __init__(self, time: float, message: str, rows: dict):
        super().__init__(f"GaitSkeleton failed at t = {time:.4f} s: {message}")
        self.time = float(time)
        self.message = message
        self.rows = rows

    def __reduce__(self):  # so that it crosses process boundaries (Dask) intact
        return (SimulationFailed, (self.time, self.message, self.rows))


class ModelMismatch(RuntimeError):
    """The FMU lacks a variable this code needs (an older build, or the Rust side not yet there)."""


# One logger for all instances of the process, dispatching on the instance name -----------------------------
_LOGS: dict[str, list] = {}
_LOG_LOCK = threading.Lock()
_COUNTER = itertools.count()
_CALLBACKS = None  # the process's callback struct, made once (FMPy's proxy is per process anyway)


class _Sink:
    """Messages by instance name into _LOGS (the runs may come from several threads: Dask workers)."""

    def record(self, instance: str, status: int, category: str, message: str) -> None:
        with _LOG_LOCK:
            log = _LOGS.get(instance)
            if log is not None:
                log.append((status, category, message))


_SINK = _Sink()


def _callbacks():
    """One callbacks struct for every run of the process, through movesim.slave's process-wide logger."""
    global _CALLBACKS
    if _CALLBACKS is None:
        from movesim.slave import callbacks

        _CALLBACKS = callbacks(_SINK)
    return _CALLBACKS


_TMP_PREFIX = "movesim-gait-"


def _sweep_stale() -> None:
    """Remove the extraction folders of processes that no longer exist (killed, so no clean-up ran)."""
    tmp = Path(tempfile.gettempdir())
    for d in tmp.glob(f"{_TMP_PREFIX}*-*"):
        m = re.fullmatch(rf"{_TMP_PREFIX}(\d+)-\w+", d.name)
        if not m or int(m.group(1)) == os.getpid():
            continue
        try:
            os.kill(int(m.group(1)), 0)
        except ProcessLookupError:
            shutil.rmtree(d, ignore_errors=True)
        except OSError:  # alive (or not ours to ask about): leave it
            pass


def compact(names) -> str:
    """'q_ref[1], ..., q_ref[8]' -> 'q_ref[1..8]' for error messages."""
    groups: dict[str, list[int]] = {}
    out = []
    for n in names:
        m = re.fullmatch(r"(.*)\[(\d+)\]", n)
        if m:
            if m.group(1) not in groups:
                out.append(m.group(1))
            groups.setdefault(m.group(1), []).append(int(m.group(2)))
        else:
            out.append(n)
    return ", ".join(f"{n}[{min(groups[n])}..{max(groups[n])}]" if n in groups and len(groups[n]) > 1
                     else (f"{n}[{groups[n][0]}]" if n in groups else n) for n in out)


def _enum_value(var, item: str) -> int:
    """Mode parameters are Integer variables whose description lists '(1 = a, 2 = b)'."""
    items = enumeration_items(var)
    if item not in items:
        raise ModelMismatch(f"parameter {var.name} has no item {item!r} (description: {var.description!r})")
    return items[item]


def n_steps(duration: float, step: float) -> int:
    """Communication steps over [0, duration]: whole steps of `step`, the last one shortened to end at duration."""
    if not (step > 0 and np.isfinite(step)):
        raise ValueError(f"the communication step must be > 0, got {step!r}")
    return max(1, int(np.ceil(duration / step - 1e-9)))


def time_grid(duration: float, step: float) -> np.ndarray:
    n = n_steps(duration, step)
    t = np.arange(n + 1) * step
    t[-1] = duration
    return t


def _missing(path: Path, guid: str, missing: list) -> str:
    return (f"{path.name} (guid {guid}) has no output {compact(missing)}: rebuild it with `cargo xtask fmu` from a "
            f"model that provides {'them' if len(missing) > 1 else 'it'}")


def describe_fmu(fmu=None, outputs=()) -> dict:
    """The FMU's identity {"fmu", "guid", "version", "default_duration"} from its modelDescription, after checking
    that it has `outputs` (ModelMismatch otherwise): a cheap start-up check for a master that runs elsewhere."""
    from fmpy import read_model_description

    path = Path(fmu) if fmu is not None else DEFAULT_FMU
    if not path.exists():
        raise FileNotFoundError(f"{path} is missing: run `cargo xtask fmu` first")
    md = read_model_description(str(path))
    names = {v.name for v in md.modelVariables}
    missing = [n for n in outputs if n not in names]
    if missing:
        raise ModelMismatch(_missing(path, md.guid, missing))
    de = md.defaultExperiment
    return {"fmu": md.modelName, "guid": md.guid, "version": md.version,
            "default_duration": float(de.stopTime) if de is not None and de.stopTime is not None else None}


def controls_parameters(controls) -> dict:
    """The FMU parameters a controls file says it belongs to ({name: value}, from its model entry; {} if none)."""
    model = getattr(controls, "model", None)
    params = model.get("parameters") if isinstance(model, dict) else None
    return dict(params or {})


def parameter_defaults(names, fmu=None) -> dict:
    """The FMU's start values of the parameters `names`: item names for enumerations, numbers otherwise."""
    from fmpy import read_model_description

    md = read_model_description(str(Path(fmu) if fmu is not None else DEFAULT_FMU))
    out = {}
    for v in md.modelVariables:
        if v.name in names:
            items = enumeration_items(v) if v.type in ("Integer", "Enumeration") else {}
            start = int(v.start) if items else float(v.start)
            out[v.name] = next((k for k, i in items.items() if i == start), start)
    missing = [n for n in names if n not in out]
    if missing:
        raise ModelMismatch(f"the FMU has no parameter {', '.join(missing)}")
    return out


class GaitSimulator:
    """Reusable forward runs of GaitSkeleton.fmu with the muscles inside.

    outputs: the FMU outputs to record (checked at start-up; a missing one raises ModelMismatch).
    step: default communication step (s). parameters: further start values {name: value} set before each
    initialization (e.g. "rtol", "q_start[1]"). fmu: path of the .fmu (default target/fmu/GaitSkeleton.fmu).
    """

    def __init__(self, outputs=(), step: float = 1e-3, parameters: dict | None = None, fmu=None):
        from fmpy import extract, read_model_description

        self.fmu_path = Path(fmu) if fmu is not None else DEFAULT_FMU
        if not self.fmu_path.exists():
            raise FileNotFoundError(f"{self.fmu_path} is missing: run `cargo xtask fmu` first")
        self.step = float(step)
        n_steps(1.0, self.step)  # validates step
        self.outputs = list(dict.fromkeys(outputs))
        self.parameters = dict(parameters or {})
        self.md = read_model_description(str(self.fmu_path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        self._check_names()
        self.model = {"fmu": self.md.modelName, "guid": self.md.guid, "version": self.md.version}
        de = self.md.defaultExperiment
        self.default_duration = float(de.stopTime) if de is not None and de.stopTime is not None else None
        self._muscles_internal = _enum_value(self.vars["muscles"], "internal")

        _sweep_stale()
        self._tmp = tempfile.mkdtemp(prefix=f"{_TMP_PREFIX}{os.getpid()}-")
        self._cleanup = weakref.finalize(self, shutil.rmtree, self._tmp, ignore_errors=True)
        self.fmu = None
        try:
            extract(str(self.fmu_path), unzipdir=self._tmp)
            self._name = f"gait-{os.getpid()}-{next(_COUNTER)}"
            self.log: list = []
            with _LOG_LOCK:
                _LOGS[self._name] = self.log
            self._instantiate()
        except BaseException:
            self.close()
            raise

        t = ctypes.c_double
        vr_t = ctypes.c_uint
        self._u_vr = (vr_t * 10)(*[self.vars[n].valueReference for n in EXCITATIONS])
        self._u_val = (t * 10)()
        self._u_np = np.ctypeslib.as_array(self._u_val)
        n_out = len(self.outputs)
        self._out_vr = (vr_t * max(1, n_out))(*[self.vars[n].valueReference for n in self.outputs])
        self._out_val = (t * max(1, n_out))()
        self._out_np = np.ctypeslib.as_array(self._out_val)[:n_out]
        self._used = False
        self.last_stats: dict = {}

    # set-up ---------------------------------------------------------------------------------
    def _check_names(self) -> None:
        missing = [n for n in self.outputs if n not in self.vars]
        if missing:
            raise ModelMismatch(_missing(self.fmu_path, self.md.guid, missing))
        bad = [n for n in self.outputs if self.vars[n].type != "Real"]
        if bad:
            raise ModelMismatch(f"outputs must be Real variables: {compact(bad)}")
        for n in [*EXCITATIONS, "muscles", *self.parameters]:
            if n not in self.vars:
                raise ModelMismatch(f"{self.fmu_path.name} has no variable {n}")

    def _instantiate(self) -> None:
        from fmpy.fmi2 import FMU2Slave

        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self._tmp,
                             modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=self._name)
        self.fmu.instantiate(callbacks=_callbacks(), loggingOn=False)

    def available(self, names) -> list[str]:
        """Those of `names` that the FMU has (for optional outputs)."""
        return [n for n in names if n in self.vars]

    def _set_start(self, name: str, value) -> None:
        var = self.vars[name]
        if var.type == "Real":
            self.fmu.setReal([var.valueReference], [float(value)])
        elif var.type in ("Integer", "Enumeration"):
            v = _enum_value(var, value) if isinstance(value, str) else int(value)
            self.fmu.setInteger([var.valueReference], [v])
        elif var.type == "Boolean":
            self.fmu.setBoolean([var.valueReference], [bool(value)])
        else:
            raise ModelMismatch(f"cannot set {name} of type {var.type}")

    def _reset(self) -> None:
        try:
            self.fmu.reset()
        except Exception:  # an instance that cannot reset is replaced
            try:
                self.fmu.freeInstance()
            except Exception:
                pass
            self._instantiate()

    def _failure_message(self, since: int, exc: Exception) -> str:
        msgs = [m for s, _, m in self.log[since:] if s >= 2]
        return msgs[-1] if msgs else str(exc)

    def _parameters_for(self, controls) -> dict:
        """The simulator's parameters and those the controls belong to (controls_parameters); a clash is refused."""
        params = dict(self.parameters)
        for name, value in controls_parameters(controls).items():
            if name not in self.vars:
                raise ModelMismatch(f"the controls belong to a GaitSkeleton with parameter {name}, which this FMU lacks")
            if name in params and params[name] != value:
                raise ModelMismatch(f"the controls belong to {name} = {value!r}, the simulator was asked for {params[name]!r}")
            params[name] = value
        return params

    # runs -----------------------------------------------------------------------------------
    def run(self, controls: Controls, duration: float | None = None, step: float | None = None) -> dict:
        """One run over [0, duration] (default controls.duration); returns {"time": t, output: values}."""
        if self.fmu is None:
            raise RuntimeError("the GaitSimulator is closed")
        T = float(controls.duration if duration is None else duration)
        h = self.step if step is None else float(step)
        times = time_grid(T, h)
        n = len(times) - 1
        U = controls.u(times[:-1])  # u(t_n), held over step n
        rows = np.empty((n + 1, len(self.outputs)))
        fmu, comp = self.fmu, None
        do_step_s = 0.0
        wall0 = _time.perf_counter()
        since = len(self.log)
        k, stepping = 0, False
        try:
            if self._used:
                self._reset()
                fmu = self.fmu
            self._used = True
            comp = fmu.component
            fmu.setupExperiment(startTime=0.0, stopTime=T)
            self._set_start("muscles", self._muscles_internal)
            for name, value in self._parameters_for(controls).items():
                self._set_start(name, value)
            self._u_np[:] = U[0]
            fmu.fmi2SetReal(comp, self._u_vr, 10, self._u_val)
            fmu.enterInitializationMode()
            fmu.exitInitializationMode()
            fmu.fmi2GetReal(comp, self._out_vr, len(self.outputs), self._out_val)
            rows[0] = self._out_np
            set_real, get_real, do_step = fmu.fmi2SetReal, fmu.fmi2GetReal, fmu.fmi2DoStep
            u_vr, u_val, u_np = self._u_vr, self._u_val, self._u_np
            out_vr, out_val, out_np, n_out = self._out_vr, self._out_val, self._out_np, len(self.outputs)
            perf = _time.perf_counter
            stepping = True
            for k in range(n):
                u_np[:] = U[k]
                set_real(comp, u_vr, 10, u_val)
                t0 = perf()
                do_step(comp, times[k], times[k + 1] - times[k], 1)
                do_step_s += perf() - t0
                get_real(comp, out_vr, n_out, out_val)
                rows[k + 1] = out_np
        except Exception as e:
            from fmpy.fmi1 import FMICallException

            if not isinstance(e, FMICallException):
                raise
            # rows 0..k hold the points reached (none if the initialization failed)
            done = k + 1 if stepping else 0
            partial = {"time": times[:done].copy(), **{o: rows[:done, j].copy() for j, o in enumerate(self.outputs)}}
            self.last_stats = {"do_step_s": do_step_s, "run_s": _time.perf_counter() - wall0, "steps": k}
            raise SimulationFailed(times[k] if done else 0.0, self._failure_message(since, e), partial) from None
        finally:
            del self.log[:since]  # keep only this run's messages
        self.last_stats = {"do_step_s": do_step_s, "run_s": _time.perf_counter() - wall0, "steps": n}
        out = {"time": times}
        out.update({o: rows[:, j].copy() for j, o in enumerate(self.outputs)})
        return out

    # life cycle -----------------------------------------------------------------------------
    def close(self) -> None:
        if getattr(self, "fmu", None) is not None:
            try:
                self.fmu.terminate()
            except Exception:
                pass
            try:
                self.fmu.freeInstance()
            except Exception:
                pass
            self.fmu = None
        with _LOG_LOCK:
            _LOGS.pop(getattr(self, "_name", None), None)
        if hasattr(self, "_cleanup"):
            self._cleanup()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def simulate(controls: Controls, outputs=(), step: float = 1e-3, duration: float | None = None, **kw) -> dict:
    """A single run with a throw-away GaitSimulator."""
    with GaitSimulator(outputs, step=step, **kw) as sim:
        return sim.run(controls, duration=duration)
