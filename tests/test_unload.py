"""Loading and unloading an FMU binary many times in one process (issue 13).

For each FMU a child process repeats: dlopen the .so (ctypes), fmi2Instantiate, fmi2SetupExperiment,
fmi2Enter/ExitInitializationMode, one fmi2DoStep, fmi2FreeInstance, dlclose (`_ctypes.dlclose`), and
records after every dlclose whether the .so is still in /proc/self/maps, and the heap in use (glibc's
mallinfo2: uordblks + hblkhd, i.e. arena and mmapped chunks in use) after cycles FIRST and LAST.

- test_dlclose_unloads: with the FMI calls on the main thread (as most masters make them), the .so
  must be gone from the address space after every dlclose (MAIN_CYCLES cycles). glibc keeps an object
  loaded while thread-local destructors it registered are pending on a live thread, or when it is
  NODELETE; the next dlopen then gets the old copy, with its old statics.
- test_unload_does_not_grow: with the FMI calls of each cycle on a helper thread that is joined
  (pthread_join, so its thread-local destructors have run) before dlclose, so that the .so can really
  unload and what each load allocates is seen: heap in use after cycle LAST minus after cycle FIRST
  < TOLERANCE (64 kB over 180 cycles, 40 for TibiaStress, whose initialization takes 0.14 s): less
  than 0.4 kB (1.6 kB) per load and unload, where a table left behind per load is kilobytes to a
  megabyte. The .so must have been unmapped after each of those dlcloses too, or the figure says nothing.
"""

from __future__ import annotations

import functools
import json
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

import pytest
from fmpy import read_model_description

from support import fmu_path

NAMES = ["Musculotendon", "OcularPlant", "GaitSkeleton", "TibiaStress"]
FIRST = 20
LAST = {"TibiaStress": 60}  # default 200
MAIN_CYCLES = 5
TOLERANCE = 64 * 1024  # bytes of growth allowed between cycle FIRST and cycle LAST

CHILD = r"""
import _ctypes, ctypes, gc, json, sys
from ctypes import CFUNCTYPE, POINTER, Structure, byref, c_char_p, c_double, c_int, c_size_t, c_void_p

so, guid, resources, step, first, last = sys.argv[1], sys.argv[2].encode(), sys.argv[3].encode(), float(sys.argv[4]), int(sys.argv[5]), int(sys.argv[6])
on_thread = sys.argv[7] == "thread"

class Mallinfo2(Structure):
    _fields_ = [(n, c_size_t) for n in "arena ordblks smblks hblks hblkhd usmblks fsmblks uordblks fordblks keepcost".split()]

libc = ctypes.CDLL("libc.so.6")
libc.mallinfo2.restype = Mallinfo2

def heap():
    m = libc.mallinfo2()
    return m.uordblks + m.hblkhd

messages = []
LOGGER = CFUNCTYPE(None, c_void_p, c_char_p, c_int, c_char_p, c_char_p)  # printf arguments after the format are not read
def log(env, name, status, category, fmt):
    if status > 1 and len(messages) < 5:
        messages.append((status, fmt.decode(errors="replace")))
logger = LOGGER(log)

class Callbacks(Structure):
    _fields_ = [("logger", c_void_p), ("allocateMemory", c_void_p), ("freeMemory", c_void_p), ("stepFinished", c_void_p), ("componentEnvironment", c_void_p)]
cb = Callbacks(ctypes.cast(logger, c_void_p), ctypes.cast(libc.calloc, c_void_p), ctypes.cast(libc.free, c_void_p), None, None)

START = CFUNCTYPE(c_void_p, c_void_p)
libc.pthread_create.argtypes = [POINTER(ctypes.c_ulong), c_void_p, START, c_void_p]
libc.pthread_join.argtypes = [ctypes.c_ulong, c_void_p]

def on_a_joined_thread(fn):
    # a pthread of our own, joined with pthread_join: it has fully ended (thread-local destructors
    # run) when this returns, which threading.Thread.join does not promise
    box = []
    start = START(lambda arg: box.append(fn()))
    tid = ctypes.c_ulong()
    assert libc.pthread_create(byref(tid), None, start, None) == 0
    assert libc.pthread_join(tid.value, None) == 0
    return box[0]

def mapped():
    with open("/proc/self/maps") as f:
        return so in f.read()

def cycle():
    lib = ctypes.CDLL(so)
    inst = lib.fmi2Instantiate
    inst.restype, inst.argtypes = c_void_p, [c_char_p, c_int, c_char_p, c_char_p, c_void_p, c_int, c_int]
    for name, args in (("fmi2SetupExperiment", [c_void_p, c_int, c_double, c_double, c_int, c_double]),
                       ("fmi2EnterInitializationMode", [c_void_p]), ("fmi2ExitInitializationMode", [c_void_p]),
                       ("fmi2DoStep", [c_void_p, c_double, c_double, c_int]), ("fmi2FreeInstance", [c_void_p])):
        getattr(lib, name).argtypes = args
    def calls():
        c = inst(b"unload", 1, guid, resources, byref(cb), 0, 0)
        status = [lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), lib.fmi2EnterInitializationMode(c),
                  lib.fmi2ExitInitializationMode(c), lib.fmi2DoStep(c, 0.0, step, 1)] if c else ["NULL"]
        if c:
            lib.fmi2FreeInstance(c)
        return status
    status = on_a_joined_thread(calls) if on_thread else calls()
    handle = lib._handle
    del lib, inst
    gc.collect()
    _ctypes.dlclose(handle)
    return status

out = {"still_mapped": [], "heap": {}, "status": None}
for k in range(1, last + 1):
    status = cycle()
    if out["status"] is None or status != [0, 0, 0, 0]:
        out["status"] = status
    if mapped():
        out["still_mapped"].append(k)
    if k in (first, last):
        gc.collect()
        out["heap"][k] = heap()
out["messages"] = messages
print(json.dumps(out))
"""


@functools.lru_cache(maxsize=None)
def unload_cycles(name: str, on_thread: bool) -> dict:
    path = fmu_path(name)
    md = read_model_description(str(path))
    mi = md.coSimulation.modelIdentifier
    step = md.defaultExperiment.stepSize if md.defaultExperiment and md.defaultExperiment.stepSize else 1e-3
    last = LAST.get(name, 200) if on_thread else MAIN_CYCLES
    first = FIRST if on_thread else 1
    with tempfile.TemporaryDirectory(prefix=f"unload-{name}-") as tmp:  # removed whatever happens
        d = Path(tmp)
        with zipfile.ZipFile(path) as z:
            z.extractall(d)
        so = d / "binaries" / "linux64" / f"{mi}.so"
        r = subprocess.run([sys.executable, "-c", CHILD, str(so), md.guid, (d / "resources").as_uri(), str(step), str(first), str(last),
                            "thread" if on_thread else "main"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, f"the unload child failed ({r.returncode}):\n{r.stderr[-3000:]}"
    out = json.loads(r.stdout.strip().splitlines()[-1])
    out["heap"] = {int(k): v for k, v in out["heap"].items()}
    out["last"] = last
    return out


@pytest.mark.parametrize("name", NAMES)
def test_dlclose_unloads(name):
    out = unload_cycles(name, on_thread=False)
    assert out["status"] == [0, 0, 0, 0], f"instantiate/setup/enter/exit/doStep gave {out['status']}: {out['messages']}"
    stuck = out["still_mapped"]
    assert not stuck, (
        f"{name}.so is still mapped after dlclose in {len(stuck)} of {out['last']} cycles (first: cycle {stuck[0]}), the FMI "
        "calls made on the main thread: glibc keeps an object loaded while thread-local destructors it registered are "
        "pending on a live thread, or when it is NODELETE; the next dlopen then reuses the old copy"
    )


@pytest.mark.parametrize("name", NAMES)
def test_unload_does_not_grow(name):
    out = unload_cycles(name, on_thread=True)
    assert out["status"] == [0, 0, 0, 0], f"instantiate/setup/enter/exit/doStep gave {out['status']}: {out['messages']}"
    last = out["last"]
    assert not out["still_mapped"], (
        f"{name}.so is still mapped after dlclose in cycles {out['still_mapped'][:10]}..., even with the FMI calls on a "
        "thread that has ended: the growth would not show what a load leaks"
    )
    grown = out["heap"][last] - out["heap"][FIRST]
    per = grown / (last - FIRST)
    assert grown < TOLERANCE, (
        f"heap in use grew by {grown} bytes from cycle {FIRST} to cycle {last} of load / instantiate / init / step / free / "
        f"unload ({per:.0f} bytes per cycle), tolerance {TOLERANCE} bytes"
    )
