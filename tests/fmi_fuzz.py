#!/usr/bin/env python3
"""Seeded fuzzer of the FMI 2.0 Co-Simulation entry points of one packaged FMU, through ctypes (issue 13).

    python tests/fmi_fuzz.py --fmu Musculotendon --sequences 10000 --seed 1
    python tests/fmi_fuzz.py --fmu Musculotendon --replay 537      # one sequence again, call by call

Sequence number k of a run uses the seed `seed + k`, so a failure's seed is all `--replay` needs.
Each sequence is: fmi2Instantiate (sometimes first with bad arguments: NULL, empty or blank
instanceName, a wrong or NULL GUID, a wrong fmuType, NULL callbacks or a NULL logger), then 5-40 calls
drawn from all the co-simulation functions with valid and invalid value references, values (NaN,
infinities, out of range), steps (zero, negative, NaN, below the resolution of t, overflowing),
FMU states and serialized states (truncated, extended, bit-flipped), status queries, log categories,
NULL components; then fmi2FreeFMUstate of every live state and fmi2FreeInstance.

The fuzzer tracks the FMI 2.0 CS state machine itself with the call masks of Reference-FMUs'
fmi2Functions.c (MASK below), from the returned statuses: OK on fmi2EnterInitializationMode ->
initializationMode, OK on fmi2ExitInitializationMode or fmi2DoStep -> stepComplete, Discard on
fmi2DoStep -> stepFailed, OK on fmi2Terminate -> terminated, OK on fmi2Reset -> instantiated, OK on
fmi2SetFMUstate -> the state the FMU state was taken in, and fmi2Error from any call -> error (after
which only the calls of the error mask are legal). Per call it checks (the failure kinds):

  crash, hang         the sequences run in child processes; a signal or a call longer than the budget
                      (default 10 s) is reported with the seed (and the calls, from a replay)
  illegal-accepted    a call illegal in the tracked state did not return fmi2Error
  accepted-after-error  the same, for a call that was legal before an earlier call returned fmi2Error and
                      is illegal only because fmi2Error leads to the error state (an FMU that keeps its
                      state after refusing bad arguments fails here; --lenient-error-state accepts that
                      and goes on from the state before the error)
  illegal-silent      ... returned fmi2Error but logged no error message
  silent-status       a call returned fmi2Error/fmi2Discard without a message at that status
  nan-output          a call returned OK/Warning with a NaN in an output array
  out-of-range        an Integer (Enumeration) value read is outside its declared min/max (items), or a
                      Boolean is neither 0 nor 1
  buffer-overrun      a call wrote beyond the array or buffer it was given
  bad-status          a status that is not fmi2OK..fmi2Fatal (or fmi2Pending, which needs asynchronous steps)
  and refusals the standard or the export layer promises (fmi2Error required from a legal call):
  step-not-refused    fmi2DoStep whose step is not finite or does not advance time (t + h == t), or whose
                      end t + h is not finite
  deserialize-accepted-corrupt   a truncated, extended, bit-flipped or garbage byte string
  instantiate-accepted-bad / instantiate-silent / instantiate-failed   fmi2Instantiate with bad arguments
                      must return NULL (with a message when there is a logger); with good ones, an instance
  null-component-accepted, null-pointer-accepted, null-array-accepted, unknown-vr-accepted,
  bad-value-accepted (NaN, infinite, out of min/max), unsettable-accepted, bad-setup-accepted,
  bad-category-accepted, bad-version
  cross-instance      every `--canary-every` sequences a default run (instantiate, init, 10 steps, read
                      every variable) in a fresh instance must give bit for bit what it gave when the
                      worker started; on a difference the sequences since the last canary are replayed,
                      each on a fresh thread followed by a canary, to name the one that left state behind

A sequence stops at its first failure (its call list is what `--replay` shows); the summary counts
sequences by the kind of their first failure. Message checks are skipped once fmi2SetDebugLogging has
succeeded with categories or with loggingOn = false (either may legitimately silence status messages).
"""

from __future__ import annotations

import argparse
import ctypes
import json
import math
import mmap
import os
import random
import selectors
import signal
import shutil
import struct
import subprocess
import sys
import tempfile
import threading
import time
from collections import Counter
from ctypes import byref, c_char, c_char_p, c_double, c_int, c_size_t, c_uint, c_void_p
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
FMU_DIR = ROOT / "target" / "fmu"
NAMES = ("Musculotendon", "OcularPlant", "GaitSkeleton", "TibiaStress")

OK, WARNING, DISCARD, ERROR, FATAL, PENDING = range(6)
STATUS = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"]

# --- the FMI 2.0 CS state machine (Reference-FMUs' masks) ---------------------------------------

(START_AND_END, INSTANTIATED, INITIALIZATION_MODE, STEP_COMPLETE, STEP_IN_PROGRESS, STEP_FAILED,
 STEP_CANCELED, TERMINATED, ERROR_STATE) = (1 << i for i in range(9))
STATE_NAME = {
    START_AND_END: "startAndEnd", INSTANTIATED: "instantiated", INITIALIZATION_MODE: "initializationMode",
    STEP_COMPLETE: "stepComplete", STEP_IN_PROGRESS: "stepInProgress", STEP_FAILED: "stepFailed",
    STEP_CANCELED: "stepCanceled", TERMINATED: "terminated", ERROR_STATE: "error",
}
LIVE = INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR_STATE
GETTABLE = INITIALIZATION_MODE | STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR_STATE
SETTABLE = INSTANTIATED | INITIALIZATION_MODE | STEP_COMPLETE
STATUS_QUERY = STEP_COMPLETE | STEP_IN_PROGRESS | STEP_FAILED | TERMINATED
MASK = {
    "SetDebugLogging": LIVE, "Reset": LIVE, "FreeInstance": LIVE,
    "GetFMUstate": LIVE, "SetFMUstate": LIVE, "FreeFMUstate": LIVE,
    "SerializedFMUstateSize": LIVE, "SerializeFMUstate": LIVE, "DeSerializeFMUstate": LIVE,
    "SetupExperiment": INSTANTIATED, "EnterInitializationMode": INSTANTIATED,
    "ExitInitializationMode": INITIALIZATION_MODE,
    "Terminate": STEP_COMPLETE | STEP_FAILED,
    "GetReal": GETTABLE, "GetInteger": GETTABLE, "GetBoolean": GETTABLE, "GetString": GETTABLE,
    "GetDirectionalDerivative": GETTABLE,
    "SetReal": SETTABLE, "SetInteger": SETTABLE, "SetBoolean": SETTABLE, "SetString": SETTABLE,
    "SetRealInputDerivatives": SETTABLE,
    "GetRealOutputDerivatives": STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR_STATE,
    "DoStep": STEP_COMPLETE, "CancelStep": STEP_IN_PROGRESS,
    "GetStatus": STATUS_QUERY, "GetRealStatus": STATUS_QUERY, "GetIntegerStatus": STATUS_QUERY,
    "GetBooleanStatus": STATUS_QUERY, "GetStringStatus": STATUS_QUERY,
}
PSEUDO = ("NullComponent", "TypesAndVersion")  # always legal: no instance state involved
# How often each function is drawn (relative).
WEIGHTS = {
    "SetupExperiment": 3, "EnterInitializationMode": 4, "ExitInitializationMode": 4, "DoStep": 8,
    "Terminate": 1, "Reset": 1.5, "GetReal": 3, "GetInteger": 1.5, "GetBoolean": 0.4, "GetString": 0.4,
    "SetReal": 3, "SetInteger": 1, "SetBoolean": 0.4, "SetString": 0.4, "GetFMUstate": 2, "SetFMUstate": 1.5,
    "FreeFMUstate": 1, "SerializedFMUstateSize": 0.5, "SerializeFMUstate": 2, "DeSerializeFMUstate": 2.5,
    "GetStatus": 0.4, "GetRealStatus": 0.6, "GetIntegerStatus": 0.3, "GetBooleanStatus": 0.5,
    "GetStringStatus": 0.3, "SetDebugLogging": 0.7, "CancelStep": 0.3, "GetDirectionalDerivative": 0.4,
    "SetRealInputDerivatives": 0.4, "GetRealOutputDerivatives": 0.4, "FreeInstance": 0.15,
    "NullComponent": 0.4, "TypesAndVersion": 0.1,
}
# A call is drawn: with PROGRESS_BIAS the one that moves the state machine on from the tracked state (so
# that sequences get past initialization and step), else with LEGAL_BIAS one of the calls legal in the
# tracked state, else any call.
PROGRESS_BIAS, LEGAL_BIAS = 0.3, 0.55
PROGRESS_CALLS = {
    INSTANTIATED: ["SetupExperiment", "EnterInitializationMode", "EnterInitializationMode"],
    INITIALIZATION_MODE: ["ExitInitializationMode"],
    STEP_COMPLETE: ["DoStep"],
    STEP_FAILED: ["Terminate", "Reset", "SetFMUstate"],
    TERMINATED: ["Reset"],
    ERROR_STATE: ["Reset", "Reset", "Reset", "SetFMUstate"],
}

V = c_void_p
PROTOS = {
    "fmi2GetTypesPlatform": (c_char_p, []),
    "fmi2GetVersion": (c_char_p, []),
    "fmi2SetDebugLogging": (c_int, [V, c_int, c_size_t, V]),
    "fmi2Instantiate": (V, [c_char_p, c_int, c_char_p, c_char_p, V, c_int, c_int]),
    "fmi2FreeInstance": (None, [V]),
    "fmi2SetupExperiment": (c_int, [V, c_int, c_double, c_double, c_int, c_double]),
    "fmi2EnterInitializationMode": (c_int, [V]),
    "fmi2ExitInitializationMode": (c_int, [V]),
    "fmi2Terminate": (c_int, [V]),
    "fmi2Reset": (c_int, [V]),
    "fmi2CancelStep": (c_int, [V]),
    **{f"fmi2{g}{t}": (c_int, [V, V, c_size_t, V]) for g in ("Get", "Set") for t in ("Real", "Integer", "Boolean", "String")},
    "fmi2GetFMUstate": (c_int, [V, V]),
    "fmi2SetFMUstate": (c_int, [V, V]),
    "fmi2FreeFMUstate": (c_int, [V, V]),
    "fmi2SerializedFMUstateSize": (c_int, [V, V, V]),
    "fmi2SerializeFMUstate": (c_int, [V, V, V, c_size_t]),
    "fmi2DeSerializeFMUstate": (c_int, [V, V, c_size_t, V]),
    "fmi2GetDirectionalDerivative": (c_int, [V, V, c_size_t, V, c_size_t, V, V]),
    "fmi2SetRealInputDerivatives": (c_int, [V, V, c_size_t, V, V]),
    "fmi2GetRealOutputDerivatives": (c_int, [V, V, c_size_t, V, V]),
    "fmi2DoStep": (c_int, [V, c_double, c_double, c_int]),
    **{f"fmi2Get{t}Status": (c_int, [V, c_int, V]) for t in ("", "Real", "Integer", "Boolean", "String")},
}

MAX_BISECTIONS = 3  # per worker process: replays of a chunk's seeds to name the one that left state behind
SENT_R = -1.2345678901234567e77  # what output arrays hold before a call (a value no FMU writes)
SENT_I = -123456789
SENT_P = 0xDEADBEEF
GUARD = 4  # extra elements after every output array, which must stay untouched
GUARD_BYTE = 0xA5
INF, NAN = math.inf, math.nan


def fmt(x) -> str:
    if isinstance(x, float):
        return repr(x)
    if isinstance(x, (list, tuple)):
        items = [fmt(v) for v in x[:6]]
        return "[" + ", ".join(items) + (f", ... ({len(x)})" if len(x) > 6 else "") + "]"
    if isinstance(x, bytes):
        return repr(x if len(x) <= 40 else x[:40] + b"...")
    return repr(x)


def emit(obj) -> None:
    sys.stdout.write(json.dumps(obj) + "\n")
    sys.stdout.flush()


# --- the binary -----------------------------------------------------------------------------------


class Var:
    def __init__(self, v):
        self.name, self.vr, self.causality, self.variability = v.name, int(v.valueReference), v.causality, v.variability
        dt = v.declaredType
        lo = v.min if v.min is not None else getattr(dt, "min", None)
        hi = v.max if v.max is not None else getattr(dt, "max", None)
        self.lo = float(lo) if lo is not None else None
        self.hi = float(hi) if hi is not None else None
        self.items = {int(i.value) for i in dt.items} if v.type == "Enumeration" and dt is not None else None
        start = v.start
        if start is None:
            self.start = None
        elif v.type == "Real":
            self.start = float(start)
        elif v.type in ("Integer", "Enumeration"):
            self.start = int(start)
        elif v.type == "Boolean":
            self.start = 1 if str(start).lower() in ("true", "1") else 0
        else:
            self.start = str(start)

    def int_ok(self, x: int) -> bool:
        if self.items is not None and x not in self.items:
            return False
        return not ((self.lo is not None and x < self.lo) or (self.hi is not None and x > self.hi))

    def real_bad(self, x: float) -> str | None:
        """Why setting x must be refused (with the rounding slack of 1e-9 the layer allows, widened)."""
        if not math.isfinite(x):
            return f"{x} is not finite"
        slack = lambda b: 1e-6 * max(abs(b), 1.0)
        if self.lo is not None and x < self.lo - slack(self.lo):
            return f"{x} is below min {self.lo}"
        if self.hi is not None and x > self.hi + slack(self.hi):
            return f"{x} is above max {self.hi}"
        return None


class Binary:
    """One FMU's shared library, loaded by ctypes from its extracted archive, and its variable table."""

    def __init__(self, name: str, fmu: str | None = None):
        from fmpy import extract, read_model_description

        path = Path(fmu) if fmu else FMU_DIR / f"{name}.fmu"
        if not path.exists():
            raise FileNotFoundError(f"{path} is missing: run `cargo xtask fmu` first")
        self.name = name
        self.md = read_model_description(str(path))
        self.mi = self.md.coSimulation.modelIdentifier
        self.tmp = tempfile.mkdtemp(prefix=f"fmi-fuzz-{name}-")
        self.unzipdir = extract(str(path), unzipdir=self.tmp)
        self.so = os.path.join(self.unzipdir, "binaries", "linux64", self.mi + ".so")
        self.lib = ctypes.CDLL(self.so)
        for fname, (res, args) in PROTOS.items():
            f = getattr(self.lib, fname)
            f.restype, f.argtypes = res, args
        self.guid = self.md.guid.encode()
        self.resources = Path(self.unzipdir, "resources").as_uri().encode()
        self.vars: dict[str, list[Var]] = {"Real": [], "Integer": [], "Boolean": [], "String": []}
        for v in self.md.modelVariables:
            self.vars["Integer" if v.type == "Enumeration" else v.type].append(Var(v))
        self.by_vr = {t: {v.vr: v for v in vs} for t, vs in self.vars.items()}
        de = self.md.defaultExperiment
        self.step = float(de.stepSize) if de is not None and de.stepSize else 1e-3
        self.categories = [c if isinstance(c, str) else c.name for c in self.md.logCategories]

    def unknown_vr(self, typ: str, rng: random.Random) -> int:
        known = self.by_vr[typ]
        top = max(known) + 1 if known else 0
        return rng.choice([top, top + 1, 10_000, 2**31, 2**32 - 1])

    def cleanup(self):
        shutil.rmtree(self.tmp, ignore_errors=True)


# --- logging --------------------------------------------------------------------------------------

LOG: list[tuple[int, int, str, str]] = []  # (componentEnvironment, status, category, message)
_CB: dict[str, object] = {}


def _logger(env, name, status, category, message):
    LOG.append((env or 0, status, (category or b"").decode("utf-8", "replace"), (message or b"").decode("utf-8", "replace")))


def callbacks() -> dict[str, object]:
    """The callback structs: a good one (our Python logger behind FMPy's printf-formatting C proxy,
    libc's calloc and free), one without a logger, one without allocateMemory."""
    if _CB:
        return _CB
    from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions,
                           fmi2CallbackLoggerTYPE)
    from fmpy.logging import addLoggerProxy

    libc = ctypes.CDLL("libc.so.6")
    alloc = fmi2CallbackAllocateMemoryTYPE(ctypes.cast(libc.calloc, c_void_p).value)
    free = fmi2CallbackFreeMemoryTYPE(ctypes.cast(libc.free, c_void_p).value)
    log_fn = fmi2CallbackLoggerTYPE(_logger)
    good = fmi2CallbackFunctions()
    good.logger, good.allocateMemory, good.freeMemory = log_fn, alloc, free
    addLoggerProxy(byref(good))  # good.logger is now the C proxy, which calls log_fn
    no_logger = fmi2CallbackFunctions()
    no_logger.allocateMemory, no_logger.freeMemory = alloc, free
    no_alloc = fmi2CallbackFunctions.from_buffer_copy(good)
    no_alloc.allocateMemory = fmi2CallbackAllocateMemoryTYPE()
    _CB.update(good=good, no_logger=no_logger, no_alloc=no_alloc, _keep=(log_fn, alloc, free, libc))
    return _CB


# --- progress, shared with the parent through a small mmap'ed file ---------------------------------

PROGRESS = struct.Struct("<qqd")  # seed, call index, CLOCK_MONOTONIC start of the running call (0: idle)


class Progress:
    def __init__(self, path: str, create: bool = False):
        if create:
            with open(path, "wb") as f:
                f.write(b"\0" * PROGRESS.size)
        self.f = open(path, "r+b")
        self.m = mmap.mmap(self.f.fileno(), PROGRESS.size)

    def begin(self, seed: int, i: int):
        PROGRESS.pack_into(self.m, 0, seed, i, time.monotonic())

    def end(self):
        struct.pack_into("<d", self.m, 16, 0.0)

    def read(self) -> tuple[int, int, float]:
        return PROGRESS.unpack_from(self.m, 0)

    def close(self):
        self.m.close()
        self.f.close()


# --- the fuzzer -----------------------------------------------------------------------------------


class Fail(Exception):
    def __init__(self, kind: str, message: str):
        super().__init__(message)
        self.kind, self.message = kind, message


class Handle:
    """An FMU state (fmi2FMUstate) and the tracked state it was taken in."""

    def __init__(self, hid: int):
        self.id, self.ptr, self.snap = hid, c_void_p(None), None


class Fuzzer:
    def __init__(self, b: Binary, budget: float = 10.0, progress: Progress | None = None, trace: bool = False,
                 lenient_error_state: bool = False):
        self.b, self.lib, self.budget, self.progress, self.trace = b, b.lib, budget, progress, trace
        self.lenient = lenient_error_state
        self.cb = callbacks()
        self.stats: Counter = Counter()
        self.seed = -1
        self.calls: list[list] = []

    # one sequence ----------------------------------------------------------------------------
    def run_sequence(self, seed: int) -> dict:
        self.rng = random.Random(seed)
        self.seed, self.calls = seed, []
        self.c = None
        self.state, self.time, self.stop = START_AND_END, 0.0, None
        self.pre_error, self.error_call = None, None  # the state before the error state, the call that led there
        self.handles: list[Handle] = []
        self.blobs: list[tuple[bytes, tuple | None]] = []
        self.guaranteed = True  # status messages must reach the logger
        self.dead = False
        self.next_id = 0
        del LOG[:]
        failure = None
        try:
            self.instantiate_phase()
            for _ in range(self.rng.randint(5, 40)):
                if self.c is None or self.dead:
                    break
                self.random_call()
        except Fail as e:
            failure = self.record(e)
        try:
            self.finish(check=failure is None)
        except Fail as e:
            failure = failure or self.record(e)
        return {"s": seed, "n": len(self.calls), "f": failure}

    def record(self, e: Fail) -> dict:
        msgs = [f"[{STATUS[s] if 0 <= s < 6 else s}|{c}] {m[:300]}" for _, s, c, m in LOG[-5:]]
        return {"seed": self.seed, "kind": e.kind, "message": e.message, "call": len(self.calls) - 1,
                "calls": [list(c) for c in self.calls], "log": msgs}

    def snap(self) -> tuple:
        return (self.state, self.time, self.stop, self.pre_error, self.error_call)

    def new_handle(self) -> Handle:
        self.next_id += 1
        return Handle(self.next_id)

    # calling ----------------------------------------------------------------------------------
    def invoke(self, f: str, desc: str, thunk):
        i = len(self.calls)
        rec = [desc, None, STATE_NAME.get(self.state, "?")]
        self.calls.append(rec)
        if self.trace:
            emit({"t": i, "call": desc, "state": rec[2]})
        self.log_start = len(LOG)
        if self.progress:
            self.progress.begin(self.seed, i)
        t0 = time.perf_counter()
        r = thunk()
        dt = time.perf_counter() - t0
        if self.progress:
            self.progress.end()
        if f == "Instantiate":
            rec[1] = "instance" if r else "NULL"
        elif f in ("FreeInstance", "TypesAndVersion"):
            rec[1] = "" if r is None else repr(r)
        else:
            rec[1] = STATUS[r] if isinstance(r, int) and 0 <= r < 6 else repr(r)
        self.stats[(f, rec[1])] += 1
        if self.trace:
            emit({"r": i, "status": rec[1]})
        if dt > self.budget:
            raise Fail("hang", f"fmi2{f} took {dt:.1f} s (budget {self.budget:g} s)")
        return r

    def new_messages(self, status: int | None = None) -> list[str]:
        return [m for _, s, _, m in LOG[self.log_start:] if status is None or s == status]

    def check(self, f: str, st: int, require: tuple[str, str] | None = None) -> bool:
        """The checks every call gets; returns whether the call was legal in the tracked state."""
        if st not in (OK, WARNING, DISCARD, ERROR, FATAL):
            raise Fail("bad-status", f"fmi2{f} returned {st}, not a status this FMU may return")
        state = STATE_NAME[self.state]
        if not self.state & MASK[f]:
            if st != ERROR:
                before = self.pre_error
                if self.state == ERROR_STATE and before is not None and before & MASK[f]:
                    if not self.lenient:
                        raise Fail("accepted-after-error", f"fmi2{f} returned fmi2{STATUS[st]} in state error, where it is illegal: call "
                                   f"{self.error_call} returned fmi2Error (which leads to the error state) in state {STATE_NAME[before]}, "
                                   f"where fmi2{f} would be legal")
                    self.state, self.pre_error, self.error_call = before, None, None  # the FMU kept its state: go on from there
                    return self.check(f, st, require)
                raise Fail("illegal-accepted", f"fmi2{f} is illegal in state {state} but returned fmi2{STATUS[st]}, not fmi2Error")
            if self.guaranteed and not self.new_messages(ERROR):
                raise Fail("illegal-silent", f"fmi2{f} is illegal in state {state}: fmi2Error, but no error message was logged")
            return False
        if require and st != ERROR:
            kind, why = require
            raise Fail(kind, f"fmi2{f} in state {state}: {why}, must be refused with fmi2Error, but it returned fmi2{STATUS[st]}")
        if st in (DISCARD, ERROR) and self.guaranteed and not self.new_messages(st):
            raise Fail("silent-status", f"fmi2{f} returned fmi2{STATUS[st]} without logging a message at that status")
        return True

    def transition(self, f: str, st: int, legal: bool, **kw):
        if st == ERROR:
            if self.state != ERROR_STATE:
                self.pre_error, self.error_call = self.state, f"{len(self.calls) - 1} (fmi2{f})"
            self.state = ERROR_STATE
            return
        if st == FATAL:
            self.state, self.dead = START_AND_END, True
            return
        if not legal:
            return
        ok = st in (OK, WARNING)
        if self.state != ERROR_STATE:
            self.pre_error = self.error_call = None
        if f == "EnterInitializationMode" and ok:
            self.state = INITIALIZATION_MODE
        elif f == "ExitInitializationMode" and ok:
            self.state = STEP_COMPLETE
        elif f == "DoStep":
            if ok:
                self.state, self.time = STEP_COMPLETE, kw["t"] + kw["h"]
            elif st == DISCARD:
                self.state = STEP_FAILED
        elif f == "Terminate" and ok:
            self.state = TERMINATED
        elif f == "Reset" and ok:
            self.state, self.time, self.stop = INSTANTIATED, 0.0, None
            self.pre_error = self.error_call = None
        elif f == "SetupExperiment" and ok:
            self.time, self.stop = kw["start"], kw["stop"]
        elif f == "SetFMUstate" and ok and kw.get("snap"):
            self.state, self.time, self.stop, self.pre_error, self.error_call = kw["snap"]

    def call(self, f: str, desc: str, thunk, require=None, **kw) -> tuple[int, bool]:
        st = self.invoke(f, desc, thunk)
        legal = self.check(f, st, require)
        return st, legal

    def guard_ok(self, arr, n: int, sentinel) -> bool:
        return all(arr[k] == sentinel for k in range(n, n + GUARD))

    # instantiate and free ----------------------------------------------------------------------
    def instantiate_phase(self):
        while self.rng.random() < 0.25:
            self.bad_instantiate()
        self.good_instantiate()

    def _instantiate(self, desc, name, ty, guid, res, cb_kind, visible=0, logging_on=0):
        cb = self.cb.get(cb_kind) if cb_kind else None
        if cb is not None:
            cb.componentEnvironment = (self.seed & 0xFFFFFF) + 1
        ptr = byref(cb) if cb is not None else None
        return self.invoke("Instantiate", desc, lambda: self.lib.fmi2Instantiate(name, ty, guid, res, ptr, visible, logging_on))

    def bad_instantiate(self):
        R, g = self.rng, self.b.guid
        variants = [
            ("NULL instanceName", None, 1, g, "good", True),
            ("empty instanceName", b"", 1, g, "good", True),
            ("blank instanceName", R.choice([b" ", b"   ", b"\t", b" \n "]), 1, g, "good", True),
            ("wrong GUID", None, 1, b"{00000000-0000-0000-0000-000000000000}", "good", True),
            ("GUID with a trailing space", None, 1, g + b" ", "good", True),
            ("empty GUID", None, 1, b"", "good", True),
            ("NULL GUID", None, 1, None, "good", True),
            ("fmuType fmi2ModelExchange", None, 0, g, "good", True),
            ("fmuType 7", None, 7, g, "good", True),
            ("fmuType -1", None, -1, g, "good", True),
            ("NULL callbacks", None, 1, g, None, False),
            ("callbacks without a logger", None, 1, g, "no_logger", False),
        ]
        what, name, ty, guid, cb_kind, want_msg = R.choice(variants)
        if name is None and what != "NULL instanceName":
            name = b"fuzz"
        desc = f"fmi2Instantiate({fmt(name)}, fmuType={ty}, guid={fmt(guid)}, callbacks={cb_kind or 'NULL'})  # {what}"
        p = self._instantiate(desc, name, ty, guid, self.b.resources, cb_kind)
        if p:
            self.c, self.state = p, INSTANTIATED  # freed by finish()
            raise Fail("instantiate-accepted-bad", f"fmi2Instantiate with {what} returned an instance, not NULL")
        if want_msg and not [m for _, s, _, m in LOG[self.log_start:] if s >= ERROR]:
            raise Fail("instantiate-silent", f"fmi2Instantiate with {what} returned NULL without an error message")

    def good_instantiate(self):
        R = self.rng
        name = R.choice([b"fuzz", b"instance with spaces", "n\u00e4me \u540d\u524d".encode(), b"%s%n%d 100%", b"x" * 5000, f"seed{self.seed}".encode()])
        res = R.choice([self.b.resources] * 4 + [None, b"http://example.invalid/x", b"file:///nonexistent/dir", b""])
        visible, logging_on = R.choice([0, 1]), 1 if R.random() < 0.15 else 0
        cb_kind = "no_alloc" if R.random() < 0.05 else "good"
        desc = f"fmi2Instantiate({fmt(name)}, CoSimulation, guid, resources={fmt(res)}, callbacks={cb_kind}, visible={visible}, loggingOn={logging_on})"
        p = self._instantiate(desc, name, 1, self.b.guid, res, cb_kind, visible, logging_on)
        if not p and cb_kind != "good":
            desc = f"fmi2Instantiate({fmt(name)}, CoSimulation, guid, resources, callbacks=good)"
            p = self._instantiate(desc, name, 1, self.b.guid, self.b.resources, "good")
        if not p:
            raise Fail("instantiate-failed", "fmi2Instantiate with good arguments returned NULL")
        self.c, self.state = p, INSTANTIATED

    def finish(self, check: bool):
        if self.c is None or self.dead:
            return
        first = None
        for h in list(self.handles):
            st = self.invoke("FreeFMUstate", f"fmi2FreeFMUstate(state#{h.id})", lambda: self.lib.fmi2FreeFMUstate(self.c, byref(h.ptr)))
            if check and first is None:
                try:
                    legal = self.check("FreeFMUstate", st)
                    self.transition("FreeFMUstate", st, legal)
                except Fail as e:
                    first = e
        self.handles.clear()
        c, self.c = self.c, None
        self.invoke("FreeInstance", "fmi2FreeInstance()", lambda: self.lib.fmi2FreeInstance(c))
        if first:
            raise first

    # drawing calls ------------------------------------------------------------------------------
    def random_call(self):
        R = self.rng
        r = R.random()
        if r < PROGRESS_BIAS and self.state in PROGRESS_CALLS:
            names = PROGRESS_CALLS[self.state]
        elif r < PROGRESS_BIAS + LEGAL_BIAS:
            names = [f for f in WEIGHTS if f in PSEUDO or self.state & MASK[f]]
        else:
            names = list(WEIGHTS)
        f = R.choices(names, [self.weight(n) for n in names])[0]
        getattr(self, "op_" + f)()

    def weight(self, f: str) -> float:
        """WEIGHTS, less for the calls on FMU states while there is none (they could only pass NULL)."""
        w = WEIGHTS[f]
        if f in ("SetFMUstate", "FreeFMUstate", "SerializedFMUstateSize", "SerializeFMUstate") and not self.handles:
            w *= 0.2
        if f == "DeSerializeFMUstate" and not self.blobs:
            w *= 0.3
        return w

    def simple(self, f: str):
        st, legal = self.call(f, f"fmi2{f}()", lambda: getattr(self.lib, "fmi2" + f)(self.c))
        self.transition(f, st, legal)

    def op_EnterInitializationMode(self):
        self.simple("EnterInitializationMode")

    def op_ExitInitializationMode(self):
        self.simple("ExitInitializationMode")

    def op_Terminate(self):
        self.simple("Terminate")

    def op_Reset(self):
        self.simple("Reset")

    def op_CancelStep(self):
        self.simple("CancelStep")

    def op_FreeInstance(self):
        self.finish(check=True)

    def op_TypesAndVersion(self):
        for f, want in (("GetTypesPlatform", b"default"), ("GetVersion", b"2.0")):
            r = self.invoke("TypesAndVersion", f"fmi2{f}()", getattr(self.lib, "fmi2" + f))
            if r != want:
                raise Fail("bad-version", f"fmi2{f} returned {r!r}, not {want!r}")

    def op_SetDebugLogging(self):
        R = self.rng
        on, cats, v = R.choice([0, 1]), [c.encode() for c in self.b.categories], R.random()
        bad, names, n, arr_null = None, [], 0, False
        if v < 0.35:
            pass  # no categories: debug logging on or off as a whole
        elif v < 0.8:
            names = R.sample(cats, R.randint(1, len(cats)))
        elif v < 0.88:
            names = R.sample(cats, R.randint(0, 2)) + [R.choice([b"bogus", b"100%s of %d", b"", b"logStatusError ", b"LOGEVENTS"])]
            R.shuffle(names)
            bad = "an unknown log category"
        elif v < 0.92:
            names = R.sample(cats, R.randint(0, 2)) + [None]
            bad = "a NULL category"
        elif v < 0.96:
            arr_null, n, bad = True, R.randint(1, 3), "categories NULL with nCategories > 0"
        else:
            names, bad = [b"\xff\xfe"], "a category that is not UTF-8"
        arr = None if arr_null or not names else (c_char_p * len(names))(*names)
        n = n if arr_null else len(names)
        desc = f"fmi2SetDebugLogging(loggingOn={on}, nCategories={n}, categories={'NULL' if arr_null else fmt(names)})"
        st, legal = self.call("SetDebugLogging", desc, lambda: self.lib.fmi2SetDebugLogging(self.c, on, n, arr),
                              ("bad-category-accepted", bad) if bad else None)
        if legal and st in (OK, WARNING) and (n > 0 or not on):
            self.guaranteed = False
        self.transition("SetDebugLogging", st, legal)

    def op_SetupExperiment(self):
        R = self.rng
        start = R.choices([0.0, 1.0, -5.0, 1e6, 1e300, 1.7e308, NAN, INF, -INF], [50, 5, 4, 10, 4, 4, 2, 1, 1])[0]
        stop_def = 1 if R.random() < 0.4 else 0
        stop = R.choices([start + 10.0, start + 0.005, start, start - 1.0, NAN, INF], [12, 3, 1, 1, 1, 1])[0]
        tol_def = 1 if R.random() < 0.4 else 0
        tol = R.choices([1e-6, 1e-4, 0.0, -1e-6, NAN, INF], [12, 3, 1, 1, 1, 1])[0]
        bad = None
        if not math.isfinite(start):
            bad = f"startTime {start} is not finite"
        elif stop_def and not (math.isfinite(stop) and stop >= start):
            bad = f"stopTime {stop} is not a finite time at or after startTime {start}"
        elif tol_def and not (math.isfinite(tol) and tol > 0):
            bad = f"tolerance {tol} is not finite and > 0"
        desc = f"fmi2SetupExperiment(toleranceDefined={tol_def}, tolerance={tol!r}, startTime={start!r}, stopTimeDefined={stop_def}, stopTime={stop!r})"
        st, legal = self.call("SetupExperiment", desc, lambda: self.lib.fmi2SetupExperiment(self.c, tol_def, tol, start, stop_def, stop),
                              ("bad-setup-accepted", bad) if bad else None)
        self.transition("SetupExperiment", st, legal, start=start, stop=stop if stop_def else None)

    def op_DoStep(self):
        R = self.rng
        t0 = self.time
        kind = R.choices(["valid", "large", "huge", "zero", "negative", "nan", "inf", "tiny", "overflow", "wrong-t"],
                         [60, 3, 0.5, 4, 4, 3, 3, 10, 6, 4])[0]
        t, h = t0, R.choice([1e-3, 1e-3, 1e-4, 5e-3, 1e-2, self.b.step])
        if kind == "large":
            h = R.choice([0.1, 1.0])
        elif kind == "huge":
            h = 1e300
        elif kind == "zero":
            h = R.choice([0.0, -0.0])
        elif kind == "negative":
            h = R.choice([-1e-3, -1.0, -5e-324])
        elif kind == "nan":
            t, h = R.choice([(t0, NAN), (NAN, h)])
        elif kind == "inf":
            t, h = R.choice([(t0, INF), (INF, h), (t0, -INF)])
        elif kind == "tiny":
            # below the resolution of t: t + h == t (at t = 0 a denormal step still advances: legal)
            h = abs(t0) * 2.0**-60 if t0 != 0.0 else R.choice([5e-324, 1e-300])
            if abs(t0) >= 1e5 and R.random() < 0.5:
                h = 1e-12 if t0 + 1e-12 == t0 else h
        elif kind == "overflow":
            # t + h beyond the largest double (inf); from a small t the same h is just a huge legal step
            h = 1.7976931348623157e308 if abs(t0) >= 1e292 else 1e-3
        elif kind == "wrong-t":
            t = R.choice([t0 + 1.0, t0 - 1e-3, t0 + 1e-3, t0 * (1 + 1e-6) + 1e-6])
        no_prior = R.choice([0, 1])
        end = t + h
        bad = None
        if not (math.isfinite(t) and math.isfinite(h)):
            bad = f"a non-finite currentCommunicationPoint {t!r} or communicationStepSize {h!r}"
        elif not end > t:
            bad = f"a step from {t!r} by {h!r} that does not advance time (t + h == {end!r})"
        elif not math.isfinite(end):
            bad = f"a step from {t!r} by {h!r} whose end t + h is {end!r}"
        desc = f"fmi2DoStep(currentCommunicationPoint={t!r}, communicationStepSize={h!r}, noSetFMUStatePriorToCurrentPoint={no_prior})  # {kind}"
        st, legal = self.call("DoStep", desc, lambda: self.lib.fmi2DoStep(self.c, t, h, no_prior), ("step-not-refused", bad) if bad else None)
        self.transition("DoStep", st, legal, t=t, h=h)

    # value references and values ------------------------------------------------------------------
    def pick_vrs(self, typ: str, for_set: bool):
        """(vrs or None for a NULL array, nvr, NULL value array?, why it must be refused or None)."""
        R, vars_ = self.rng, self.b.vars[typ]
        v = R.random()
        if v < 0.03:
            return None, R.randint(1, 3), False, ("null-array-accepted", "a NULL vr array with nvr > 0")
        if v < 0.05 and vars_:
            return [R.choice(vars_).vr], 1, True, ("null-array-accepted", "a NULL value array with nvr > 0")
        if v < 0.09:
            return [], 0, R.random() < 0.5, None
        if v < 0.15 or not vars_:
            vrs = [R.choice(vars_).vr for _ in range(R.randint(0, 2))] if vars_ else []
            bad = self.b.unknown_vr(typ, R)
            vrs.insert(R.randint(0, len(vrs)), bad)
            return vrs, len(vrs), False, ("unknown-vr-accepted", f"an unknown {typ} value reference {bad}")
        pool = vars_
        if for_set and R.random() < 0.8:
            pool = [x for x in vars_ if not self.unsettable(x)] or vars_
        if not for_set and R.random() < 0.15:
            chosen = list(pool)
        else:
            chosen = R.sample(pool, R.randint(1, min(5, len(pool))))
        return [x.vr for x in chosen], len(chosen), False, None

    def unsettable(self, var: Var) -> bool:
        if var.causality in ("output", "calculatedParameter", "local", "independent") or var.variability == "constant":
            return True
        if self.state == STEP_COMPLETE:
            return not (var.causality == "input" or (var.causality == "parameter" and var.variability == "tunable"))
        return False

    def real_value(self, var: Var) -> float:
        R, lo, hi, s = self.rng, var.lo, var.hi, var.start
        v = R.random()
        if v < 0.5 and s is not None:
            return s
        if v < 0.8 and lo is not None and hi is not None:
            return R.uniform(lo, hi)
        base = s if s is not None else (lo if lo is not None else 0.0)
        x = base * (1 + R.gauss(0, 0.05)) + R.gauss(0, 1e-3)
        if lo is not None:
            x = max(x, lo)
        if hi is not None:
            x = min(x, hi)
        return x

    def bad_real(self, var: Var) -> float:
        R = self.rng
        c = [NAN, INF, -INF, 1e308, -1e308, 5e-324, -0.0]
        if var.hi is not None:
            c += [var.hi + 1 + abs(var.hi)] * 3
        if var.lo is not None:
            c += [var.lo - 1 - abs(var.lo)] * 3
        return R.choice(c)

    def int_value(self, var: Var, bad: bool) -> int:
        R = self.rng
        if bad:
            c = [0, -1, 2**31 - 1, -(2**31)]
            if var.lo is not None:
                c.append(int(var.lo) - 1)
            if var.hi is not None:
                c.append(int(var.hi) + 1)
            return R.choice(c)
        if var.items:
            return R.choice(sorted(var.items))
        if var.lo is not None and var.hi is not None and R.random() < 0.5:
            return R.randint(int(var.lo), int(var.hi))
        return var.start if var.start is not None else 1

    def get_values(self, typ: str):
        vrs, n, vals_null, require = self.pick_vrs(typ, False)
        ctype, sent = {"Real": (c_double, SENT_R), "Integer": (c_int, SENT_I), "Boolean": (c_int, SENT_I), "String": (c_void_p, SENT_P)}[typ]
        vr_arr = (c_uint * len(vrs))(*vrs) if vrs else None
        out = None if vals_null else (ctype * (n + GUARD))(*([sent] * (n + GUARD)))
        f = "Get" + typ
        desc = f"fmi2{f}(vr={'NULL' if vrs is None else fmt(vrs)}, nvr={n}{', value=NULL' if vals_null else ''})"
        st, legal = self.call(f, desc, lambda: getattr(self.lib, "fmi2" + f)(self.c, vr_arr, n, out), require)
        if out is not None and not self.guard_ok(out, n, sent):
            raise Fail("buffer-overrun", f"fmi2{f} with nvr={n} wrote beyond the {n} values")
        if st in (OK, WARNING) and out is not None and n:
            vals = list(out[:n])
            if typ == "Real":
                bad = [(vr, x) for vr, x in zip(vrs, vals) if math.isnan(x)]
                if bad:
                    names = [self.b.by_vr["Real"][vr].name for vr, _ in bad if vr in self.b.by_vr["Real"]]
                    raise Fail("nan-output", f"fmi2GetReal returned fmi2{STATUS[st]} with NaN for {fmt(names)}")
            elif typ == "Integer":
                for vr, x in zip(vrs, vals):
                    var = self.b.by_vr["Integer"].get(vr)
                    if var is not None and not var.int_ok(x):
                        lim = f"items {sorted(var.items)}" if var.items else f"[{var.lo}, {var.hi}]"
                        raise Fail("out-of-range", f"fmi2GetInteger returned fmi2{STATUS[st]} with {var.name} = {x}, outside {lim}")
            elif typ == "Boolean":
                for vr, x in zip(vrs, vals):
                    if x not in (0, 1):
                        raise Fail("out-of-range", f"fmi2GetBoolean returned fmi2{STATUS[st]} with vr {vr} = {x}, neither fmi2True nor fmi2False")
        self.transition(f, st, legal)

    def set_values(self, typ: str):
        R = self.rng
        vrs, n, vals_null, require = self.pick_vrs(typ, True)
        vars_ = [self.b.by_vr[typ].get(vr) for vr in (vrs or [])]
        bad_k = R.randrange(n) if vrs and R.random() < 0.15 else -1
        vals = []
        for k, var in enumerate(vars_):
            if typ == "Real":
                x = (self.bad_real(var) if k == bad_k else self.real_value(var)) if var else R.choice([0.0, NAN, 1.0])
                why = var.real_bad(x) if var else None
            elif typ == "Integer":
                x = self.int_value(var, k == bad_k) if var else R.choice([0, 1, -1])
                why = None if var is None or var.int_ok(x) else f"{x} is outside its min/max or items"
            elif typ == "Boolean":
                x, why = R.choice([0, 1, 2, -1]), None
            else:
                x, why = R.choice([b"x", b"", None]), None
            vals.append(x)
            if require is None and var is not None:
                if self.unsettable(var):
                    require = ("unsettable-accepted", f"'{var.name}' ({var.causality}, {var.variability}) cannot be set in state {STATE_NAME.get(self.state)}")
                elif why:
                    require = ("bad-value-accepted", f"'{var.name}': {why}")
        ctype = {"Real": c_double, "Integer": c_int, "Boolean": c_int, "String": c_char_p}[typ]
        vr_arr = (c_uint * len(vrs))(*vrs) if vrs else None
        arr = None if vals_null else (ctype * max(n, 1))(*vals)
        f = "Set" + typ
        desc = f"fmi2{f}(vr={'NULL' if vrs is None else fmt(vrs)}, nvr={n}, value={'NULL' if vals_null else fmt(vals)})"
        st, legal = self.call(f, desc, lambda: getattr(self.lib, "fmi2" + f)(self.c, vr_arr, n, arr), require)
        self.transition(f, st, legal)

    def op_GetReal(self):
        self.get_values("Real")

    def op_GetInteger(self):
        self.get_values("Integer")

    def op_GetBoolean(self):
        self.get_values("Boolean")

    def op_GetString(self):
        self.get_values("String")

    def op_SetReal(self):
        self.set_values("Real")

    def op_SetInteger(self):
        self.set_values("Integer")

    def op_SetBoolean(self):
        self.set_values("Boolean")

    def op_SetString(self):
        self.set_values("String")

    # FMU states ------------------------------------------------------------------------------------
    def op_GetFMUstate(self):
        R, v = self.rng, self.rng.random()
        if v < 0.04:
            st, legal = self.call("GetFMUstate", "fmi2GetFMUstate(FMUstate=NULL)", lambda: self.lib.fmi2GetFMUstate(self.c, None),
                                  ("null-pointer-accepted", "a NULL FMUstate pointer"))
            return self.transition("GetFMUstate", st, legal)
        reuse = v < 0.35 and bool(self.handles)
        h = R.choice(self.handles) if reuse else self.new_handle()
        st = self.invoke("GetFMUstate", f"fmi2GetFMUstate(&state#{h.id}{' (reused)' if reuse else ''})",
                         lambda: self.lib.fmi2GetFMUstate(self.c, byref(h.ptr)))
        if not reuse and h.ptr.value:
            self.handles.append(h)
        legal = self.check("GetFMUstate", st)
        if legal and st in (OK, WARNING):
            if not h.ptr.value:
                raise Fail("null-pointer-accepted", "fmi2GetFMUstate returned OK but no FMU state")
            h.snap = self.snap()
        self.transition("GetFMUstate", st, legal)

    def op_SetFMUstate(self):
        R = self.rng
        if self.handles and R.random() > 0.05:
            h = R.choice(self.handles)
            st, legal = self.call("SetFMUstate", f"fmi2SetFMUstate(state#{h.id})", lambda: self.lib.fmi2SetFMUstate(self.c, h.ptr))
            return self.transition("SetFMUstate", st, legal, snap=h.snap)
        st, legal = self.call("SetFMUstate", "fmi2SetFMUstate(NULL)", lambda: self.lib.fmi2SetFMUstate(self.c, None),
                              ("null-pointer-accepted", "a NULL FMUstate"))
        self.transition("SetFMUstate", st, legal)

    def op_FreeFMUstate(self):
        R, v = self.rng, self.rng.random()
        if self.handles and v < 0.8:
            h = R.choice(self.handles)
            st, legal = self.call("FreeFMUstate", f"fmi2FreeFMUstate(&state#{h.id})", lambda: self.lib.fmi2FreeFMUstate(self.c, byref(h.ptr)))
            if st in (OK, WARNING):
                self.handles.remove(h)
        elif v < 0.9:
            p = c_void_p(None)
            st, legal = self.call("FreeFMUstate", "fmi2FreeFMUstate(&NULL state)", lambda: self.lib.fmi2FreeFMUstate(self.c, byref(p)))
        else:
            st, legal = self.call("FreeFMUstate", "fmi2FreeFMUstate(NULL)", lambda: self.lib.fmi2FreeFMUstate(self.c, None))
        self.transition("FreeFMUstate", st, legal)

    def state_size(self, h: Handle | None, null_size: bool = False) -> int | None:
        size = c_size_t(0)
        desc = f"fmi2SerializedFMUstateSize({'NULL' if h is None else f'state#{h.id}'}, {'NULL' if null_size else '&size'})"
        require = None
        if h is None:
            require = ("null-pointer-accepted", "a NULL FMUstate")
        elif null_size:
            require = ("null-pointer-accepted", "a NULL size pointer")
        st, legal = self.call("SerializedFMUstateSize", desc,
                              lambda: self.lib.fmi2SerializedFMUstateSize(self.c, h.ptr if h else None, None if null_size else byref(size)), require)
        self.transition("SerializedFMUstateSize", st, legal)
        return size.value if legal and st in (OK, WARNING) else None

    def op_SerializedFMUstateSize(self):
        R = self.rng
        if not self.handles or R.random() < 0.1:
            self.state_size(None)
        else:
            self.state_size(R.choice(self.handles), null_size=R.random() < 0.1)

    def op_SerializeFMUstate(self):
        R = self.rng
        if not self.handles or R.random() < 0.05:
            buf = (c_char * 64)()
            st, legal = self.call("SerializeFMUstate", "fmi2SerializeFMUstate(NULL, buffer, 64)",
                                  lambda: self.lib.fmi2SerializeFMUstate(self.c, None, buf, 64), ("null-pointer-accepted", "a NULL FMUstate"))
            return self.transition("SerializeFMUstate", st, legal)
        h = R.choice(self.handles)
        size = self.state_size(h)
        if size is None or not self.state & MASK["SerializeFMUstate"] or self.c is None:
            return
        kind = R.choices(["exact", "larger", "smaller", "null"], [75, 8, 10, 7])[0]
        n = {"exact": size, "larger": size + 16, "smaller": R.choice([max(size - 1, 0), size // 2, 0]), "null": size}[kind]
        buf = (c_char * (n + 64)).from_buffer_copy(bytes([GUARD_BYTE]) * (n + 64))
        require = {"smaller": ("small-buffer-accepted", f"a buffer of {n} bytes for a state of {size}"),
                   "null": ("null-pointer-accepted", "a NULL byte buffer")}.get(kind)
        desc = f"fmi2SerializeFMUstate(state#{h.id}, {'NULL' if kind == 'null' else 'buffer'}, size={n})  # {kind} (state is {size} bytes)"
        st, legal = self.call("SerializeFMUstate", desc, lambda: self.lib.fmi2SerializeFMUstate(self.c, h.ptr, None if kind == "null" else buf, n), require)
        if any(b != GUARD_BYTE for b in buf.raw[n:]):
            raise Fail("buffer-overrun", f"fmi2SerializeFMUstate wrote beyond the {n} bytes it was given")
        if legal and st in (OK, WARNING) and kind in ("exact", "larger"):
            self.blobs.append((buf.raw[:size], h.snap))
        self.transition("SerializeFMUstate", st, legal)

    def op_DeSerializeFMUstate(self):
        R = self.rng
        choices = ["valid", "truncated", "extended", "bit-flipped", "garbage", "empty", "null-bytes", "null-state"]
        weights = [35, 15, 15, 20, 5, 3, 3, 4] if self.blobs else [0, 0, 0, 0, 6, 2, 1, 1]
        kind = R.choices(choices, weights)[0]
        snap, data, note = None, b"", ""
        if self.blobs:
            k = R.randrange(len(self.blobs))
            blob, snap = self.blobs[k]
            data, note = blob, f"blob#{k}"
        if kind == "truncated":
            cut = R.choice([len(data) - 1, len(data) // 2, R.randint(1, max(1, len(data) - 1)), 8])
            data, note = data[:cut], f"{note} cut to {cut} of {len(blob)} bytes"
        elif kind == "extended":
            extra = R.choice([bytes(R.getrandbits(8) for _ in range(R.randint(1, 16))), b"\0", data])
            data, note = data + extra, f"{note} + {len(extra)} trailing bytes"
        elif kind == "bit-flipped":
            i = R.randrange(len(data) * 8)
            d = bytearray(data)
            d[i // 8] ^= 1 << (i % 8)
            data, note = bytes(d), f"{note} with bit {i % 8} of byte {i // 8} (of {len(data)}) flipped"
        elif kind == "garbage":
            data = bytes(R.getrandbits(8) for _ in range(R.randint(1, 64)))
            note = f"{len(data)} random bytes"
        elif kind == "empty":
            data, note = b"", "0 bytes"
        require = None if kind == "valid" else ("deserialize-accepted-corrupt" if kind not in ("null-bytes", "null-state") else "null-pointer-accepted",
                                                 f"a {kind} byte string ({note})" if kind not in ("null-bytes", "null-state") else f"a NULL {kind[5:]} pointer")
        reuse = R.random() < 0.3 and bool(self.handles)
        h = R.choice(self.handles) if reuse else self.new_handle()
        buf = (c_char * max(1, len(data))).from_buffer_copy(data or b"\0")
        size = len(data) if kind != "null-bytes" else max(1, len(data))
        desc = (f"fmi2DeSerializeFMUstate({'NULL' if kind == 'null-bytes' else note}, size={size}, "
                f"{'NULL' if kind == 'null-state' else f'&state#{h.id}' + (' (reused)' if reuse else '')})  # {kind}")
        st = self.invoke("DeSerializeFMUstate", desc, lambda: self.lib.fmi2DeSerializeFMUstate(
            self.c, None if kind == "null-bytes" else buf, size, None if kind == "null-state" else byref(h.ptr)))
        if not reuse and kind != "null-state" and h.ptr.value:
            self.handles.append(h)
        legal = self.check("DeSerializeFMUstate", st, require)
        if legal and st in (OK, WARNING) and kind == "valid":
            h.snap = snap
        self.transition("DeSerializeFMUstate", st, legal)

    # the rest ---------------------------------------------------------------------------------------
    def op_GetDirectionalDerivative(self):
        R = self.rng
        outs = [v.vr for v in self.b.vars["Real"] if v.causality == "output"]
        ins = [v.vr for v in self.b.vars["Real"] if v.causality == "input"]
        z = R.sample(outs, min(len(outs), R.randint(1, 3))) if outs else []
        u = R.sample(ins, min(len(ins), R.randint(1, 2))) if ins else []
        null = R.random() < 0.15
        za = None if null else (c_uint * max(1, len(z)))(*z)
        ua = None if null else (c_uint * max(1, len(u)))(*u)
        dv = None if null else (c_double * max(1, len(u)))(*([1.0] * len(u)))
        out = (c_double * (len(z) + GUARD))(*([SENT_R] * (len(z) + GUARD)))
        desc = f"fmi2GetDirectionalDerivative(vUnknown={fmt(z)}, vKnown={fmt(u)}{', NULL arrays' if null else ''})"
        st, legal = self.call("GetDirectionalDerivative", desc, lambda: self.lib.fmi2GetDirectionalDerivative(self.c, za, len(z), ua, len(u), dv, out))
        if not self.guard_ok(out, len(z), SENT_R):
            raise Fail("buffer-overrun", "fmi2GetDirectionalDerivative wrote beyond its output array")
        if st in (OK, WARNING) and any(math.isnan(x) for x in out[: len(z)]):
            raise Fail("nan-output", f"fmi2GetDirectionalDerivative returned fmi2{STATUS[st]} with a NaN")
        self.transition("GetDirectionalDerivative", st, legal)

    def op_SetRealInputDerivatives(self):
        R = self.rng
        ins = [v.vr for v in self.b.vars["Real"] if v.causality == "input"] or [0]
        vr = R.sample(ins, min(len(ins), R.randint(1, 3)))
        order = [R.choice([1, 1, 0, 2, -1]) for _ in vr]
        vals = [R.choice([0.5, -2.0, NAN, INF]) for _ in vr]
        desc = f"fmi2SetRealInputDerivatives(vr={fmt(vr)}, order={order}, value={fmt(vals)})"
        st, legal = self.call("SetRealInputDerivatives", desc, lambda: self.lib.fmi2SetRealInputDerivatives(
            self.c, (c_uint * len(vr))(*vr), len(vr), (c_int * len(vr))(*order), (c_double * len(vr))(*vals)))
        self.transition("SetRealInputDerivatives", st, legal)

    def op_GetRealOutputDerivatives(self):
        R = self.rng
        outs = [v.vr for v in self.b.vars["Real"] if v.causality == "output"] or [0]
        vr = R.sample(outs, min(len(outs), R.randint(1, 3)))
        order = [R.choice([1, 1, 2, 0]) for _ in vr]
        out = (c_double * (len(vr) + GUARD))(*([SENT_R] * (len(vr) + GUARD)))
        desc = f"fmi2GetRealOutputDerivatives(vr={fmt(vr)}, order={order})"
        st, legal = self.call("GetRealOutputDerivatives", desc, lambda: self.lib.fmi2GetRealOutputDerivatives(
            self.c, (c_uint * len(vr))(*vr), len(vr), (c_int * len(vr))(*order), out))
        if not self.guard_ok(out, len(vr), SENT_R):
            raise Fail("buffer-overrun", "fmi2GetRealOutputDerivatives wrote beyond its output array")
        if st in (OK, WARNING) and any(math.isnan(x) for x in out[: len(vr)]):
            raise Fail("nan-output", f"fmi2GetRealOutputDerivatives returned fmi2{STATUS[st]} with a NaN")
        self.transition("GetRealOutputDerivatives", st, legal)

    def status_query(self, typ: str):
        R = self.rng
        f = f"Get{typ}Status"
        kind = R.choice([0, 1, 2, 3, 2, 3, 99, -1])  # fmi2DoStepStatus, PendingStatus, LastSuccessfulTime, Terminated
        ctype, sent = {"": (c_int, SENT_I), "Real": (c_double, SENT_R), "Integer": (c_int, SENT_I), "Boolean": (c_int, SENT_I), "String": (c_void_p, SENT_P)}[typ]
        null = R.random() < 0.1
        out = (ctype * (1 + GUARD))(*([sent] * (1 + GUARD)))
        desc = f"fmi2{f}(kind={kind}, {'NULL' if null else '&value'})"
        st, legal = self.call(f, desc, lambda: getattr(self.lib, "fmi2" + f)(self.c, kind, None if null else out),
                              ("null-pointer-accepted", "a NULL value pointer") if null else None)
        if not self.guard_ok(out, 1, sent):
            raise Fail("buffer-overrun", f"fmi2{f} wrote beyond its value")
        if st in (OK, WARNING) and not null:
            if typ == "Real" and math.isnan(out[0]):
                raise Fail("nan-output", f"fmi2GetRealStatus(kind={kind}) returned fmi2{STATUS[st]} with NaN")
            if typ == "Boolean" and out[0] not in (0, 1):
                raise Fail("out-of-range", f"fmi2GetBooleanStatus(kind={kind}) returned fmi2{STATUS[st]} with {out[0]}, neither fmi2True nor fmi2False")
        self.transition(f, st, legal)

    def op_GetStatus(self):
        self.status_query("")

    def op_GetRealStatus(self):
        self.status_query("Real")

    def op_GetIntegerStatus(self):
        self.status_query("Integer")

    def op_GetBooleanStatus(self):
        self.status_query("Boolean")

    def op_GetStringStatus(self):
        self.status_query("String")

    def op_NullComponent(self):
        R, L = self.rng, self.lib
        p, size, i, d = c_void_p(None), c_size_t(0), c_int(0), c_double(0)
        calls = {
            "SetDebugLogging": lambda: L.fmi2SetDebugLogging(None, 1, 0, None),
            "SetupExperiment": lambda: L.fmi2SetupExperiment(None, 0, 0.0, 0.0, 0, 0.0),
            "EnterInitializationMode": lambda: L.fmi2EnterInitializationMode(None),
            "ExitInitializationMode": lambda: L.fmi2ExitInitializationMode(None),
            "Terminate": lambda: L.fmi2Terminate(None),
            "Reset": lambda: L.fmi2Reset(None),
            "CancelStep": lambda: L.fmi2CancelStep(None),
            "GetReal": lambda: L.fmi2GetReal(None, None, 0, None),
            "SetInteger": lambda: L.fmi2SetInteger(None, None, 0, None),
            "GetFMUstate": lambda: L.fmi2GetFMUstate(None, byref(p)),
            "SetFMUstate": lambda: L.fmi2SetFMUstate(None, None),
            "FreeFMUstate": lambda: L.fmi2FreeFMUstate(None, byref(p)),
            "SerializedFMUstateSize": lambda: L.fmi2SerializedFMUstateSize(None, None, byref(size)),
            "SerializeFMUstate": lambda: L.fmi2SerializeFMUstate(None, None, None, 0),
            "DeSerializeFMUstate": lambda: L.fmi2DeSerializeFMUstate(None, None, 0, byref(p)),
            "GetDirectionalDerivative": lambda: L.fmi2GetDirectionalDerivative(None, None, 0, None, 0, None, None),
            "DoStep": lambda: L.fmi2DoStep(None, 0.0, 1e-3, 1),
            "GetStatus": lambda: L.fmi2GetStatus(None, 0, byref(i)),
            "GetRealStatus": lambda: L.fmi2GetRealStatus(None, 2, byref(d)),
            "GetBooleanStatus": lambda: L.fmi2GetBooleanStatus(None, 3, byref(i)),
            "FreeInstance": lambda: L.fmi2FreeInstance(None),
        }
        f = R.choice(sorted(calls))
        r = self.invoke("NullComponent", f"fmi2{f}(NULL component, ...)", calls[f])
        if f != "FreeInstance" and r != ERROR:
            raise Fail("null-component-accepted", f"fmi2{f} with a NULL component returned {STATUS[r] if 0 <= r < 6 else r}, not fmi2Error")

    # canary: is a fresh instance still what it was? -------------------------------------------------------
    def canary(self):
        L, b = self.lib, self.b
        cb = self.cb["good"]
        cb.componentEnvironment = 1
        if self.progress:
            self.progress.begin(-1, 0)
        out = []
        c = L.fmi2Instantiate(b"canary", 1, b.guid, b.resources, byref(cb), 0, 0)
        if not c:
            if self.progress:
                self.progress.end()
            return ("instantiate failed",)
        st = [L.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), L.fmi2EnterInitializationMode(c), L.fmi2ExitInitializationMode(c)]
        t = 0.0
        for _ in range(10):
            st.append(L.fmi2DoStep(c, t, b.step, 1))
            t += b.step
        for typ, ctype in (("Real", c_double), ("Integer", c_int)):
            vrs = [v.vr for v in b.vars[typ]]
            arr = (ctype * max(1, len(vrs)))()
            st.append(getattr(L, f"fmi2Get{typ}")(c, (c_uint * max(1, len(vrs)))(*vrs), len(vrs), arr))
            out.append(bytes(arr))
        L.fmi2FreeInstance(c)
        if self.progress:
            self.progress.end()
        del LOG[:]
        return (tuple(st), *out)

    def canary_diff(self, ref, got) -> str:
        if len(ref) != len(got) or ref[0] != got[0]:
            return f"statuses {got[0] if len(got) > 1 else got} instead of {ref[0]}"
        for (typ, fmt_), a, b in zip((("Real", "d"), ("Integer", "i")), ref[1:], got[1:]):
            xs, ys = struct.unpack(f"{len(a) // struct.calcsize(fmt_)}{fmt_}", a), struct.unpack(f"{len(b) // struct.calcsize(fmt_)}{fmt_}", b)
            diff = [(v.name, x, y) for v, x, y in zip(self.b.vars[typ], xs, ys) if x != y and not (x != x and y != y)]
            if diff:
                return f"{len(diff)} {typ} outputs differ, e.g. " + ", ".join(f"{n} = {y!r} instead of {x!r}" for n, x, y in diff[:3])
        return "no difference?"

    def bisect(self, seeds, ref) -> list[dict]:
        """Replays each seed on a fresh thread, followed by a canary on that thread."""

        def on_fresh_thread(fn):
            box = {}
            th = threading.Thread(target=lambda: box.setdefault("r", fn()))
            th.start()
            th.join()
            return box.get("r")

        if on_fresh_thread(self.canary) != ref:
            return [{"seed": seeds[0], "kind": "cross-instance", "call": -1, "calls": [], "log": [],
                     "message": f"a default run in a fresh instance differs from the worker's first (even on a fresh thread) "
                                f"after the sequences of seeds {seeds[0]}..{seeds[-1]}: state left behind process-wide"}]
        found = []
        for s in seeds:
            trace, self.trace = self.trace, False
            box = on_fresh_thread(lambda: (self.run_sequence(s), self.canary(), list(self.calls)))
            self.trace = trace
            if box and box[1] != ref:
                found.append({"seed": s, "kind": "cross-instance", "call": len(box[2]) - 1, "calls": box[2], "log": [],
                              "message": "after this sequence (its instance freed), a default run of a fresh instance on the same thread "
                                         f"differs from the one at start: {self.canary_diff(ref, box[1])}"})
        if not found:
            found.append({"seed": seeds[0], "kind": "cross-instance", "call": -1, "calls": [], "log": [],
                          "message": f"a default run in a fresh instance differed after seeds {seeds[0]}..{seeds[-1]}, "
                                     "but no single one of them reproduces it on a fresh thread"})
        return found


# --- the worker (a child process) -----------------------------------------------------------------


def worker(args) -> int:
    """Runs the seeds in chunks of `canary_every`, each chunk on a fresh thread and followed by a canary on
    that thread (state a sequence leaves in thread-local storage then stays within its chunk)."""
    b = Binary(args.fmu, args.fmu_file)
    try:
        prog = Progress(args.progress) if args.progress else None
        fz = Fuzzer(b, args.budget, prog, args.trace, args.lenient_error_state)
        every = args.canary_every or args.sequences
        ref = fz.canary() if args.canary_every else None
        bisections = 0
        seeds = list(range(args.seed, args.seed + args.sequences))
        for k in range(0, len(seeds), every):
            chunk = seeds[k:k + every]
            box = {}

            def run_chunk():
                for seed in chunk:
                    emit(fz.run_sequence(seed))
                if ref is not None:
                    box["canary"] = fz.canary()

            th = threading.Thread(target=run_chunk)
            th.start()
            th.join()
            if ref is not None and box.get("canary") != ref:
                if bisections < MAX_BISECTIONS:
                    bisections += 1
                    found = fz.bisect(chunk, ref)
                else:
                    found = [{"seed": chunk[0], "kind": "cross-instance", "call": -1, "calls": [], "log": [],
                              "message": f"after the sequences of seeds {chunk[0]}..{chunk[-1]}, a default run of a fresh instance on "
                                         f"the same thread differs from the one at start: {fz.canary_diff(ref, box.get('canary', ()))} "
                                         f"(not bisected: already {MAX_BISECTIONS} bisections in this worker)"}]
                for f in found:
                    emit({"fail": f})
                global_ = any("process-wide" in f["message"] for f in found)
                if global_ and k + every < len(seeds):
                    emit({"restart": chunk[-1] + 1})  # a fresh process for the rest
                    break
        emit({"done": True, "stats": [[f, s, n] for (f, s), n in fz.stats.items()]})
        return 0
    finally:
        b.cleanup()


# --- the parent: lanes of workers, crash and hang detection, the summary ----------------------------


class Summary:
    def __init__(self, name: str, seed: int, sequences: int):
        self.name, self.seed, self.requested = name, seed, sequences
        self.replay_args = ""
        self.sequences = 0
        self.calls = 0
        self.failures: list[dict] = []
        self.stats: Counter = Counter()
        self.elapsed = 0.0

    def by_kind(self) -> Counter:
        return Counter(f["kind"] for f in self.failures)

    def report(self, show: int = 5, one_line: int = 50) -> str:
        out = [f"fmi_fuzz {self.name}: {self.sequences} sequences (seeds {self.seed}..{self.seed + self.requested - 1}), "
               f"{self.calls} calls, {self.elapsed:.1f} s; {len(self.failures)} failures"]
        for kind, n in self.by_kind().most_common():
            out.append(f"  {kind:32s} {n}")
        shown: Counter = Counter()
        for f in sorted(self.failures, key=lambda f: (f["kind"], f["seed"])):
            shown[f["kind"]] += 1
            k = shown[f["kind"]]
            if k > one_line and show >= 0:
                continue
            out.append(f"seed {f['seed']}: {f['kind']} at call {f['call']}: {f['message']}")
            if show < 0 or k <= show:
                for i, (desc, st, state) in enumerate(f.get("calls", [])):
                    out.append(f"    {i:3d} [{state}] {desc} -> {st}")
                for m in f.get("log", []):
                    out.append(f"        log: {m}")
        for kind, n in shown.items():
            if n > one_line and show >= 0:
                rest = sorted(x["seed"] for x in self.failures if x["kind"] == kind)[one_line:]
                out.append(f"  ... {n - one_line} more {kind}: seeds {' '.join(map(str, rest[:200]))}{' ...' if len(rest) > 200 else ''}")
        if self.failures:
            out.append(f"replay one: python tests/fmi_fuzz.py --fmu {self.name}{self.replay_args} --replay SEED")
        return "\n".join(out)


def _worker_cmd(name, fmu_file, seed, n, budget, canary_every, progress=None, trace=False, python=None, lenient=False):
    cmd = [python or sys.executable, str(Path(__file__).resolve()), "--worker", "--fmu", name, "--seed", str(seed),
           "--sequences", str(n), "--budget", str(budget), "--canary-every", str(canary_every)]
    if lenient:
        cmd.append("--lenient-error-state")
    if fmu_file:
        cmd += ["--fmu-file", str(fmu_file)]
    if progress:
        cmd += ["--progress", progress]
    if trace:
        cmd.append("--trace")
    return cmd


def trace_seed(name, seed, budget, fmu_file=None, echo=None, lenient=False) -> tuple[list, dict | None, str]:
    """Runs one seed in a tracing child: (calls as [desc, status, state], its failure or None, what became of the child)."""
    cmd = _worker_cmd(name, fmu_file, seed, 1, budget, 1, trace=True, lenient=lenient)
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL, text=True, start_new_session=True)
    calls, failure, fails, done = [], None, [], False
    timed_out = []

    def kill():
        timed_out.append(True)
        os.killpg(p.pid, signal.SIGKILL)

    timer = threading.Timer(2 * budget + 20, kill)
    timer.start()
    try:
        for line in p.stdout:
            try:
                m = json.loads(line)
            except ValueError:
                continue
            if "t" in m:
                calls.append([m["call"], None, m["state"]])
                if echo:
                    echo(f"{m['t']:3d} [{m['state']}] {m['call']}")
            elif "r" in m and calls:
                calls[-1][1] = m["status"]
                if echo:
                    echo(f"      -> {m['status']}")
            elif "s" in m:
                failure = m["f"]
            elif "fail" in m:
                fails.append(m["fail"])
            elif m.get("done"):
                done = True
        p.wait()
    finally:
        timer.cancel()
    err = p.stderr.read()
    if done:
        what = "completed"
    elif p.returncode is not None and p.returncode < 0:
        what = f"was killed by {signal.Signals(-p.returncode).name}" + (f" (after {2 * budget + 20:g} s: a hang)" if timed_out else "")
    else:
        what = f"exited with status {p.returncode}: {err.strip()[-500:]}"
    return calls, failure or (fails[0] if fails else None), what


class Lane:
    """A contiguous range of seeds run by one worker process at a time (restarted after a crash or hang)."""

    def __init__(self, run, start: int, end: int):
        self.run, self.next, self.end = run, start, end
        self.proc = None
        self.buf = b""
        self.done = False

    def start(self):
        r = self.run
        self.progress_path = os.path.join(r.tmp, f"progress-{self.next}")
        self.progress = Progress(self.progress_path, create=True)
        self.err = tempfile.TemporaryFile()
        cmd = _worker_cmd(r.name, r.fmu_file, self.next, self.end - self.next, r.budget, r.canary_every, self.progress_path,
                          python=r.python, lenient=r.lenient)
        self.proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=self.err, stdin=subprocess.DEVNULL, start_new_session=True)
        os.set_blocking(self.proc.stdout.fileno(), False)
        r.sel.register(self.proc.stdout, selectors.EVENT_READ, self)
        self.done = False

    def read(self):
        try:
            data = os.read(self.proc.stdout.fileno(), 1 << 16)
        except BlockingIOError:
            return
        if not data:
            self.run.sel.unregister(self.proc.stdout)
            return
        self.buf += data
        *lines, self.buf = self.buf.split(b"\n")
        for line in lines:
            self.handle(line)

    def handle(self, line: bytes):
        try:
            m = json.loads(line)
        except ValueError:
            return
        s = self.run.summary
        if "s" in m:
            s.sequences += 1
            s.calls += m["n"]
            if m["f"]:
                s.failures.append(m["f"])
            self.next = m["s"] + 1
        elif "fail" in m:
            s.failures.append(m["fail"])
        elif "restart" in m:
            self.next = m["restart"]
        elif m.get("done"):
            self.done = True
            for f, st, n in m["stats"]:
                s.stats[(f, st)] += n

    def drain(self):
        fd = self.proc.stdout.fileno()
        os.set_blocking(fd, True)
        for chunk in iter(lambda: os.read(fd, 1 << 16), b""):
            self.buf += chunk
        *lines, self.buf = self.buf.split(b"\n")
        for line in lines:
            self.handle(line)

    def stderr_tail(self) -> str:
        self.err.seek(0)
        return self.err.read().decode("utf-8", "replace").strip()[-1500:]

    def poll(self):
        """Called regularly: notices a worker that died or hangs."""
        r = self.run
        seed, call, t0 = self.progress.read()
        hung = t0 > 0 and time.monotonic() - t0 > r.budget
        if hung and self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGKILL)
        rc = self.proc.poll()
        if rc is None:
            return
        try:
            r.sel.unregister(self.proc.stdout)
        except (KeyError, ValueError):
            pass
        self.drain()
        self.proc.stdout.close()
        finished = self.done and self.next >= self.end
        if not finished and (rc != 0 or not self.done):
            in_call = t0 > 0
            canary = in_call and seed == -1
            if canary:
                seed, where = self.next - 1, f"the canary run (a default run of a fresh instance) after seed {self.next - 1}"
            else:
                seed = seed if in_call and seed >= self.next else self.next
                where = f"call {call} of seed {seed}" if in_call else f"seed {seed}, outside any FMI call"
            if hung:
                kind, msg = "hang", f"{where} ran longer than the budget of {r.budget:g} s (worker killed)"
            elif rc < 0:
                kind, msg = "crash", f"the worker died of {signal.Signals(-rc).name} in {where}"
            else:
                kind, msg = "worker-error", f"the worker exited with status {rc} in {where} (a bug of the fuzzer? see its stderr)"
            tail = self.stderr_tail()
            calls, what = [], ""
            if seed >= 0:
                calls, _, what = trace_seed(r.name, seed, r.budget, r.fmu_file, lenient=r.lenient)
                what = f"; replayed alone, the sequence {what}"
            r.summary.failures.append({"seed": seed, "kind": kind, "call": call if in_call and not canary else -1,
                                       "message": msg + what, "calls": calls, "log": [tail] if tail else []})
            if not canary:
                r.summary.sequences += 1
                self.next = seed + 1
        self.progress.close()
        self.err.close()
        self.proc = None


class Run:
    def __init__(self, name, sequences, seed, jobs, budget, canary_every, fmu_file, python, lenient):
        self.name, self.budget, self.canary_every, self.fmu_file, self.lenient = name, budget, canary_every, fmu_file, lenient
        self.python = python
        self.summary = Summary(name, seed, sequences)
        self.summary.replay_args = (f" --fmu-file {fmu_file}" if fmu_file else "") + (" --lenient-error-state" if lenient else "")
        self.tmp = tempfile.mkdtemp(prefix="fmi-fuzz-run-")
        self.sel = selectors.DefaultSelector()
        jobs = max(1, min(jobs, sequences))
        bounds = [seed + (sequences * j) // jobs for j in range(jobs + 1)]
        self.lanes = [Lane(self, a, b) for a, b in zip(bounds, bounds[1:]) if b > a]

    def go(self) -> Summary:
        t0 = time.monotonic()
        try:
            while True:
                for lane in self.lanes:
                    if lane.proc is None and lane.next < lane.end:
                        lane.start()
                active = [l for l in self.lanes if l.proc is not None]
                if not active:
                    break
                for key, _ in self.sel.select(timeout=0.2):
                    key.data.read()
                for lane in active:
                    lane.poll()
        finally:
            for lane in self.lanes:
                if lane.proc is not None and lane.proc.poll() is None:
                    os.killpg(lane.proc.pid, signal.SIGKILL)
            shutil.rmtree(self.tmp, ignore_errors=True)
        self.summary.elapsed = time.monotonic() - t0
        return self.summary


def run(name: str, sequences: int = 1000, seed: int = 1, jobs: int = 2, budget: float = 10.0, canary_every: int = 25,
        fmu_file: str | None = None, python: str | None = None, lenient_error_state: bool = False) -> Summary:
    """Fuzzes `sequences` sequences (seeds seed .. seed + sequences - 1) in `jobs` child processes."""
    return Run(name, sequences, seed, jobs, budget, canary_every, fmu_file, python, lenient_error_state).go()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--fmu", required=True, help=f"the FMU's name ({', '.join(NAMES)}): target/fmu/<NAME>.fmu")
    ap.add_argument("--fmu-file", help="another .fmu file than target/fmu/<NAME>.fmu")
    ap.add_argument("--sequences", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=1, help="the first sequence's seed; sequence k uses seed + k")
    ap.add_argument("--replay", type=int, metavar="SEED", help="run just this sequence, printing every call")
    ap.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1), help="child processes (default 2)")
    ap.add_argument("--budget", type=float, default=10.0, help="seconds a single call may take (default 10)")
    ap.add_argument("--canary-every", type=int, default=25, help="sequences between default runs of a fresh instance (0: none)")
    ap.add_argument("--show", type=int, default=5, help="failures per kind printed with their calls (-1: all)")
    ap.add_argument("--lenient-error-state", action="store_true",
                    help="accept an FMU that keeps its state after an fmi2Error (see accepted-after-error)")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--progress", help=argparse.SUPPRESS)
    ap.add_argument("--trace", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.worker:
        return worker(args)
    if args.replay is not None:
        print(f"replaying {args.fmu} seed {args.replay}:")
        calls, failure, what = trace_seed(args.fmu, args.replay, args.budget, args.fmu_file, echo=print, lenient=args.lenient_error_state)
        print(f"the sequence {what}")
        if failure:
            print(f"FAILURE {failure['kind']} at call {failure['call']}: {failure['message']}")
            for m in failure.get("log", []):
                print(f"    log: {m}")
            return 1
        if what != "completed":
            print("FAILURE: the child did not complete")
            return 1
        print("no failure")
        return 0
    s = run(args.fmu, args.sequences, args.seed, args.jobs, args.budget, args.canary_every, args.fmu_file,
            lenient_error_state=args.lenient_error_state)
    print(s.report(show=args.show))
    return 1 if s.failures or s.sequences < args.sequences else 0


if __name__ == "__main__":
    sys.exit(main())
