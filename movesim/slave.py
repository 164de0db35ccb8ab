"""An FMPy slave for the project's packaged FMUs (target/fmu/*.fmu): variables by name, a captured log, clean-up.
Used by the tests, the scripts and movesim.gait.walk; the co-simulation of systems is movesim.master."""

from __future__ import annotations

import atexit
import itertools
import re
import shutil
import tempfile
import weakref
from ctypes import byref
from pathlib import Path

from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    printLogMessage,
)
from fmpy.logging import addLoggerProxy

ROOT = Path(__file__).resolve().parents[1]
FMU_DIR = ROOT / "target" / "fmu"

STATUS = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"]


# The items of a choice at the end of its description, as fmi2-export's Enumeration::item_list writes them:
# "... (1 = massless, 2 = with_mass)".
_ITEMS = re.compile(r"\((\d+ = \w+(?:, \d+ = \w+)*)\)$")


def enumeration_items(var) -> dict[str, int]:
    """The items of a choice (a mode parameter such as `contraction`), {name: value}; empty for any other
    variable. Our FMUs declare choices as Integer variables with min/max and the items at the end of the
    description, not as FMI Enumerations (libcosim ignores those), so this is where they are read."""
    m = _ITEMS.search(var.description or "")
    return {name: int(k) for k, name in (item.split(" = ") for item in m.group(1).split(", "))} if m else {}


def fmu_path(name: str) -> Path:
    p = FMU_DIR / f"{name}.fmu"
    if not p.exists():
        raise FileNotFoundError(f"{p} is missing: run `cargo xtask fmu` first")
    return p


class Log(list):
    """Messages the FMU sent to the master's logger, as (status, category, message)."""

    def record(self, instance: str, status: int, category: str, message: str) -> None:
        self.append((status, category, message))

    def messages(self, min_status: int = 0) -> list[str]:
        return [m for s, _, m in self if s >= min_status]

    def text(self) -> str:
        return "\n".join(f"[{STATUS[s]}|{c}] {m}" for s, c, m in self)


def _text(b) -> str:
    return b.decode(errors="replace") if b else ""


def _dispatch(env, name, status, category, message):
    """The one Python logger of the process: to the log of the callbacks struct the message came through
    (identified by its componentEnvironment), else FMPy's own printing."""
    log = _SINKS.get(env) if env is not None else None
    if log is not None:
        log.record(_text(name), int(status), _text(category), _text(message))
    else:
        printLogMessage(env, name, status, category, message)


# FMPy's native logger proxy (it formats the printf arguments) keeps ONE target function per process, the one
# of the callbacks struct registered last, and FMPy's own default callbacks go through it too. A Python logger
# per struct would leave that target dangling once its struct is gone (seen: a segfault in fmpy.simulate_ssp
# after a movesim.master run). So every struct gets this one logger, alive for the process, and the messages
# are told apart by the struct's componentEnvironment.
_LOGGER = fmi2CallbackLoggerTYPE(_dispatch)
_SINKS: weakref.WeakValueDictionary = weakref.WeakValueDictionary()
_NEXT = itertools.count(1)


def callbacks(log) -> fmi2CallbackFunctions:
    """FMI callbacks whose messages go to log.record(instance, status, category, message) for as long as `log`
    is alive."""
    cb = fmi2CallbackFunctions()
    cb.logger = _LOGGER
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    key = next(_NEXT)
    cb.componentEnvironment = key
    _SINKS[key] = log
    addLoggerProxy(byref(cb))
    return cb


def _remove_unpacked() -> None:
    for d, _ in Slave._unpacked.values():
        shutil.rmtree(d, ignore_errors=True)
    Slave._unpacked.clear()


class Slave:
    """An FMPy FMU2Slave with variables by name, a captured log and clean-up."""

    # (path, mtime, size) -> (unzip folder, model description): one extraction and one parse per FMU file and
    # process (FMPy's parse of TibiaStress's description alone takes about 0.1 s); the folders go at exit.
    _unpacked: dict[tuple, tuple[str, object]] = {}

    def __init__(self, name: str, instance_name: str = "instance", logging_on: bool = False):
        path = fmu_path(name)
        st = path.stat()
        key = (str(path), st.st_mtime_ns, st.st_size)
        if key not in Slave._unpacked:
            if not Slave._unpacked:
                atexit.register(_remove_unpacked)
            d = extract(str(path), unzipdir=tempfile.mkdtemp(prefix=f"{name}-"))
            Slave._unpacked[key] = (d, read_model_description(str(path)))
        self.unzipdir, self.md = Slave._unpacked[key]
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.log = Log()
        self._cb = callbacks(self.log)
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.unzipdir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )
        self.fmu.instantiate(callbacks=self._cb, loggingOn=logging_on)
        self.t = 0.0

    # values by name -------------------------------------------------------------------------
    def vr(self, name: str) -> int:
        return self.vars[name].valueReference

    def set(self, **values):
        for k, v in values.items():
            var = self.vars[k]
            if var.type == "Real":
                self.fmu.setReal([var.valueReference], [float(v)])
            elif var.type in ("Integer", "Enumeration"):
                if isinstance(v, str):
                    v = enumeration_items(var)[v]
                self.fmu.setInteger([var.valueReference], [int(v)])
            elif var.type == "Boolean":
                self.fmu.setBoolean([var.valueReference], [bool(v)])

    def get(self, *names) -> list[float]:
        return self.fmu.getReal([self.vr(n) for n in names])

    def __getitem__(self, name: str) -> float:
        return self.get(name)[0]

    def start(self, name: str) -> float:
        """The start value modelDescription.xml declares (what a master knows before initialization
        mode, where FMI 2.0 allows no fmi2Get*)."""
        return float(self.vars[name].start)

    # life cycle -----------------------------------------------------------------------------
    def init(self, start: float = 0.0, stop: float | None = None, **values):
        self.fmu.setupExperiment(startTime=start, stopTime=stop)
        self.set(**values)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.t = start
        return self

    def step(self, h: float):
        status = self.fmu.doStep(currentCommunicationPoint=self.t, communicationStepSize=h)
        self.t += h
        return status

    def raw_do_step(self, h: float) -> int:
        """fmi2DoStep through ctypes, returning the status instead of raising (for discards)."""
        import ctypes
        import os

        lib = ctypes.CDLL(os.path.join(self.unzipdir, "binaries", "linux64", f"{self.md.coSimulation.modelIdentifier}.so"))
        lib.fmi2DoStep.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
        status = lib.fmi2DoStep(self.fmu.component, self.t, h, 1)
        if status <= 1:
            self.t += h
        return status

    def close(self):
        try:
            self.fmu.terminate()
        except Exception:
            pass
        self.fmu.freeInstance()
