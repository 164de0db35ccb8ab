"""Our four FMUs through the Modelica Association's reference importer `fmusim` (Reference-FMUs).

fmusim is strict and plain: it instantiates, sets start values, calls fmi2SetupExperiment (no tolerance, no
stop time unless asked), enters and leaves initialization with the inputs of t0, then for each
communication point sets the inputs interpolated linearly from the input CSV and calls fmi2DoStep. Each
case here runs the same FMU through FMPy's simulate_fmu with the same step, start values and input table
and compares every output fmusim recorded. Both masters step the same binary through the same sequence
of calls with the same input values at the same times (the input rows lie on the communication points, so
both interpolations return the table's values), so the results must be the same doubles, up to fmusim's
printing of its CSV with 16 significant digits (PRINT_REL).

The --log-fmi-calls trace is replayed against the FMI 2.0 co-simulation state machine (the "Co-Simulation
state machine" table of FMI 2.0.4, section 4.2.4): every call in a state that allows it, every call -> OK
(for the bad-input case: the error at the call that carries it, then only what the error state allows).

    python scripts/fmusim_check.py --fmusim /path/to/fmusim      (or FMUSIM=/path/to/fmusim)

One line per case, exit 1 if any case fails. fmusim is built outside this repository (README, "In fmusim, the reference importer").
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
FMU_DIR = ROOT / "target" / "fmu"

# fmusim writes its CSV with %.16g: a double comes back to within 5e-16 of itself (relative). Both masters run
# the same binary through the same calls with the same doubles, so each output must agree with FMPy's to that
# printing, with a factor 2 margin; any difference in the computation itself (a step, an input) is far larger.
PRINT_REL = 1e-15

# Musculotendon defaults (the FMU's start values): l_mt at 10 % beyond the fibres' optimum along the tendon
L0, ALPHA0, L_TS = 0.02, math.pi / 6, 0.2
L_MT = L0 * math.cos(ALPHA0) + L_TS + 0.1 * L0


@dataclass
class Case:
    name: str
    fmu: str
    stop_time: float
    output_interval: float
    start_values: dict = field(default_factory=dict)
    inputs: dict | None = None  # name -> function of the time array; written as the input CSV
    expect_error: str | None = None  # substring of our message that fmusim must log
    xfail: str | None = None  # a known conformance problem: the case must fail, with this reason
    log_calls: bool = True  # False: fmusim cannot log this case's calls (see FMUSIM_LOG_HANG)
    restart_at: float | None = None  # also: stop here saving the FMU state to a file, restart from it, compare


def _ramp(t: np.ndarray, t0: float, t1: float) -> np.ndarray:
    return np.clip((t - t0) / (t1 - t0), 0.0, 1.0)


def musculotendon_inputs() -> dict:
    # excitation ramped 0 -> 1 over 0.1-0.2 s while the musculotendon is stretched and shortened sinusoidally
    # (2 mm, 2 Hz) with v_mt its exact derivative
    amp, omega = 0.002, 2 * math.pi * 2.0
    return {
        "u": lambda t: _ramp(t, 0.1, 0.2),
        "l_mt": lambda t: L_MT + amp * np.sin(omega * t),
        "v_mt": lambda t: amp * omega * np.cos(omega * t),
    }


def gait_inputs() -> dict:
    # muscles = internal: the ten excitations are the inputs; the stance triceps surae and vasti ramp up
    names = ["st_soleus", "st_gastrocnemius", "st_vasti", "st_gluteus", "st_iliopsoas"]
    names += ["sw_dorsiflexors", "sw_hamstrings", "sw_vasti", "sw_gluteus", "sw_iliopsoas"]
    out = {f"u_{m}": (lambda t: 0.05 + 0.0 * t) for m in names}
    for m in ("st_soleus", "st_gastrocnemius", "st_vasti"):
        out[f"u_{m}"] = lambda t: 0.05 + 0.25 * _ramp(t, 0.0, 0.05)
    return out


def tibia_inputs() -> dict:
    # a stance-like load in the tibia frame (zeta along the shaft): an axial ankle force of about 2.5 body
    # weights, a shear and bending moments, and two muscle forces, all ramped in over the first 50 ms
    def r(scale):
        return lambda t: scale * _ramp(t, 0.0, 0.05)

    return {
        "F_ankle_zeta": r(1800.0),
        "F_ankle_eta": r(150.0),
        "F_ankle_xi": r(-60.0),
        "F_knee_zeta": r(-1700.0),
        "F_knee_eta": r(-120.0),
        "F_knee_xi": r(40.0),
        "M_ankle_eta": r(20.0),
        "M_ankle_xi": r(-8.0),
        "M_knee_eta": r(-35.0),
        "M_knee_xi": r(5.0),
        "muscle[1].F_zeta": r(-400.0),
        "muscle[1].F_eta": r(30.0),
        "muscle[2].F_zeta": r(-250.0),
        "muscle[2].F_xi": r(-20.0),
    }


# fmusim v0.0.39 (and v0.0.41, the newest tag) loops forever in FMIAppendArrayToLogMessageBuffer
# (src/FMI.c) when, with --log-fmi-calls, a value's text leaves exactly its length + 3 bytes free in the log
# buffer: the fit test is `required < free`, the growth loop `size < position + required`, so at equality
# neither grows the buffer and the same value is printed again and again. Which case hits it depends only
# on the digits of the values logged; GaitSkeleton with muscles = internal does, from its first fmi2GetReal.
# Changing the loop's `<` to `<=` ends it (checked with a patched build, not committed). Such a case runs
# without the call log: its status is then fmusim's exit code (non-zero on any status above OK).
FMUSIM_LOG_HANG = (
    "fmusim v0.0.39 --log-fmi-calls hangs in FMIAppendArrayToLogMessageBuffer (src/FMI.c buffer-growth off-by-one)"
)
HANG_GUARD_S = 900  # not a timing check: only so that a hang in fmusim ends as a failure, not a stuck run

CASES = [
    Case("Musculotendon", "Musculotendon", 1.0, 1e-3, inputs=musculotendon_inputs(), restart_at=0.5),
    Case("OcularPlant", "OcularPlant", 0.3, 1e-4, restart_at=0.15),  # its default pulse-step: a 10 deg saccade at 0.1 s
    Case(
        "GaitSkeleton_internal",
        "GaitSkeleton",
        0.55,
        1e-3,
        start_values={"muscles": 2},
        inputs=gait_inputs(),
        log_calls=False,
        restart_at=0.3,
    ),  # fmt: skip
    Case("TibiaStress", "TibiaStress", 0.1, 1e-3, inputs=tibia_inputs()),
    # bad input: a parameter out of range before initialization, and an input out of range during the run
    Case("Musculotendon_l0_negative", "Musculotendon", 0.01, 1e-3, start_values={"l0": -1.0}, expect_error="'l0'"),
    Case(
        "Musculotendon_u_above_1",
        "Musculotendon",
        0.1,
        1e-3,
        inputs={"u": lambda t: np.where(t < 0.05, 0.5, 1.5)},
        expect_error="'u'",
    ),
]


# ---------------------------------------------------------------------------------------------------------
# FMI 2.0 co-simulation state machine (FMI 2.0.4 section 4.2.4), for the calls fmusim can make
ALL_AFTER = {"instantiated", "init", "stepComplete", "stepFailed", "stepCanceled", "terminated", "error"}
GETTERS = {"init", "stepComplete", "stepFailed", "stepCanceled", "terminated", "error"}
ALLOWED = {
    "fmi2GetTypesPlatform": ALL_AFTER | {"start"},
    "fmi2GetVersion": ALL_AFTER | {"start"},
    "fmi2Instantiate": {"start"},
    "fmi2SetDebugLogging": ALL_AFTER,
    "fmi2SetupExperiment": {"instantiated"},
    "fmi2EnterInitializationMode": {"instantiated"},
    "fmi2ExitInitializationMode": {"init"},
    "fmi2Terminate": {"stepComplete", "stepFailed"},
    "fmi2Reset": ALL_AFTER,
    "fmi2FreeInstance": ALL_AFTER,
    "fmi2GetReal": GETTERS,
    "fmi2GetInteger": GETTERS,
    "fmi2GetBoolean": GETTERS,
    "fmi2GetString": GETTERS,
    "fmi2SetReal": {"instantiated", "init", "stepComplete"},
    "fmi2SetInteger": {"instantiated", "init", "stepComplete"},
    "fmi2SetBoolean": {"instantiated", "init", "stepComplete"},
    "fmi2SetString": {"instantiated", "init", "stepComplete"},
    "fmi2GetFMUstate": ALL_AFTER,
    "fmi2SetFMUstate": ALL_AFTER,
    "fmi2FreeFMUstate": ALL_AFTER,
    "fmi2SerializedFMUstateSize": ALL_AFTER,
    "fmi2SerializeFMUstate": ALL_AFTER,
    "fmi2DeSerializeFMUstate": ALL_AFTER,
    "fmi2SetRealInputDerivatives": {"instantiated", "init", "stepComplete"},
    "fmi2GetRealOutputDerivatives": {"stepComplete", "stepFailed", "stepCanceled", "terminated", "error"},
    "fmi2DoStep": {"stepComplete"},
    "fmi2GetStatus": {"stepComplete", "stepFailed", "terminated"},
    "fmi2GetRealStatus": {"stepComplete", "stepFailed", "terminated"},
    "fmi2GetIntegerStatus": {"stepComplete", "stepFailed", "terminated"},
    "fmi2GetBooleanStatus": {"stepComplete", "stepFailed", "terminated"},
    "fmi2GetStringStatus": {"stepComplete", "stepFailed", "terminated"},
}
# in the error state only these (the table's "error" column)
IN_ERROR = {"fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Reset", "fmi2FreeInstance"}
IN_ERROR |= {"fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString"}
IN_ERROR |= {"fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize"}
IN_ERROR |= {"fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate", "fmi2GetRealOutputDerivatives"}

CALL = re.compile(r"^(fmi2\w+)\((.*)\)(?: -> (\w+))?\s*$")


def model_variables(fmu: Path) -> dict:
    """valueReference, type -> (name, causality, variability) from the FMU's modelDescription.xml."""
    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    out = {}
    for sv in root.iter("ScalarVariable"):
        kind = next(c.tag for c in sv if c.tag in ("Real", "Integer", "Boolean", "String", "Enumeration"))
        kind = "Integer" if kind == "Enumeration" else kind
        out[(kind, int(sv.get("valueReference")))] = (
            sv.get("name"),
            sv.get("causality", "local"),
            sv.get("variability", "continuous"),
        )
    return out


def check_sequence(lines: list[str], variables: dict, expect_error: bool) -> list[str]:
    """Problems with the logged call sequence (empty list: conformant)."""
    problems, state, errors = [], "start", 0
    fmu_states, deserialized = {}, False
    for n, line in enumerate(lines, 1):
        m = CALL.match(line.strip())
        if not m:
            continue  # a continuation line of a long argument list
        fn, args, status = m.group(1), m.group(2), m.group(3) or "OK"  # fmi2Instantiate logs no status
        allowed = IN_ERROR if state == "error" else ALLOWED.get(fn)
        if allowed is None:
            problems.append(f"line {n}: unknown call {fn}")
        elif state == "fatal" or (fn not in allowed if state == "error" else state not in allowed):
            problems.append(f"line {n}: {fn} in state {state}")
        # after initialization only inputs (and tunable parameters, which our FMUs do not have) may be set
        setter = re.match(r"fmi2Set(Real|Integer|Boolean|String)$", fn)
        if setter and state in ("stepComplete",):
            vrs = re.search(r"vr=\{([^}]*)\}", args)
            for vr in (int(v) for v in vrs.group(1).split(",")) if vrs else ():
                name, causality, variability = variables.get((setter.group(1), vr), ("?", "?", "?"))
                if causality != "input" and variability != "tunable":
                    problems.append(f"line {n}: {fn} of {name} ({causality}, {variability}) after initialization")
        if status not in ("OK",):
            errors += 1
            if not expect_error:
                problems.append(f"line {n}: {fn} -> {status}")
        if status in ("Error",):
            state = "error"
        elif status == "Fatal":
            state = "fatal"
        elif status == "OK" or status == "Warning":
            state = {
                "fmi2Instantiate": "instantiated",
                "fmi2EnterInitializationMode": "init",
                "fmi2ExitInitializationMode": "stepComplete",
                "fmi2Terminate": "terminated",
                "fmi2FreeInstance": "freed",
                "fmi2Reset": "instantiated",
            }.get(fn, state)
        elif status == "Discard" and fn == "fmi2DoStep":
            state = "stepFailed"
        if status == "OK" and fn in ("fmi2GetFMUstate", "fmi2DeSerializeFMUstate", "fmi2SetFMUstate"):
            # an FMU state holds the state machine's state too (ours and Reference-FMUs' copy the instance):
            # taken here, the current one; deserialized, that of fmusim's --final-fmu-state-file, which it
            # writes after its last step (stepComplete)
            ptr = re.findall(r"FMUstate=(0x[0-9a-fA-Fx]+)", args)
            if fn == "fmi2GetFMUstate" and ptr:
                fmu_states[ptr[0]] = state
            elif fn == "fmi2DeSerializeFMUstate":
                deserialized = True
            elif fn == "fmi2SetFMUstate" and ptr:
                state = fmu_states.get(ptr[0], "stepComplete" if deserialized else state)
    if state != "freed":
        problems.append(f"the instance ends in state {state}, not freed")
    if expect_error and errors == 0:
        problems.append("no call returned an error status")
    return problems


# ---------------------------------------------------------------------------------------------------------
def input_starts(fmu: Path) -> dict:
    """name -> start value of every Real input, in modelDescription order."""
    with zipfile.ZipFile(fmu) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    out = {}
    for sv in root.iter("ScalarVariable"):
        real = sv.find("Real")
        if sv.get("causality") == "input" and real is not None:
            out[sv.get("name")] = float(real.get("start", "0"))
    return out


def input_table(case: Case) -> np.ndarray | None:
    """Every Real input on the communication points t_k = k h: the case's signals, the others at their start
    value (so neither master is left to its own default for a missing column)."""
    if not case.inputs:
        return None
    n = int(round(case.stop_time / case.output_interval))
    t = np.arange(n + 1) * case.output_interval
    starts = input_starts(FMU_DIR / f"{case.fmu}.fmu")
    unknown = set(case.inputs) - set(starts)
    if unknown:
        raise KeyError(f"{case.fmu} has no Real inputs {sorted(unknown)}")
    table = np.zeros(n + 1, dtype=[("time", float)] + [(k, float) for k in starts])
    table["time"] = t
    for k, v in starts.items():
        table[k] = case.inputs[k](t) if k in case.inputs else v
    return table


def write_csv(table: np.ndarray, path: Path) -> None:
    with open(path, "w", newline="") as f:
        w = csv.writer(f, quoting=csv.QUOTE_NONNUMERIC)
        w.writerow(table.dtype.names)
        for row in table:
            w.writerow([float(x) for x in row])  # repr: shortest round-trip, both masters read the same doubles


def read_csv(path: Path) -> dict:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head, body = rows[0], np.array([[float(x) for x in r] for r in rows[1:]])
    return {h: body[:, i] for i, h in enumerate(head)}


def run_fmusim(fmusim: str, case: Case, workdir: Path, log_all: bool = False, tag: str = "", extra: tuple = ()) -> dict:
    fmu = FMU_DIR / f"{case.fmu}.fmu"
    stem = case.name + tag
    out, calls, log = workdir / f"{stem}.csv", workdir / f"{stem}.calls.txt", workdir / f"{stem}.log"
    cmd = [fmusim, "--interface-type", "cs", "--output-interval", repr(case.output_interval), *extra]
    if "--stop-time" not in extra:
        cmd += ["--stop-time", repr(case.stop_time)]
    cmd += ["--logging-on", "--log-file", str(log), "--output-file", str(out)]
    if case.log_calls or log_all:
        cmd += ["--log-fmi-calls", "--fmi-log-file", str(calls)]
    if "--initial-fmu-state-file" not in extra:
        # fmusim would set them after fmi2SetFMUstate, in stepComplete, where a fixed parameter cannot be set
        # (our FMUs answer fmi2Error); the restored state holds them anyway
        for k, v in case.start_values.items():
            cmd += ["--start-value", k, repr(v)]
    table = input_table(case)
    if table is not None:
        write_csv(table, workdir / f"{case.name}.in.csv")
        cmd += ["--input-file", str(workdir / f"{case.name}.in.csv")]
    try:
        proc = subprocess.run([*cmd, str(fmu)], capture_output=True, text=True, timeout=HANG_GUARD_S)
    except subprocess.TimeoutExpired:
        raise RuntimeError(
            f"fmusim did not end within {HANG_GUARD_S} s (with --log-fmi-calls: {FMUSIM_LOG_HANG})"
        ) from None
    return {
        "returncode": proc.returncode,
        "stdout": proc.stdout + proc.stderr,
        "log": log.read_text(errors="replace") if log.exists() else "",
        "calls": calls.read_text(errors="replace").splitlines() if calls.exists() else [],
        "result": read_csv(out) if out.exists() and out.stat().st_size and proc.returncode == 0 else None,
        "fmu": fmu,
    }


def run_fmpy(case: Case, names: list[str]) -> dict:
    from fmpy import simulate_fmu

    res = simulate_fmu(
        str(FMU_DIR / f"{case.fmu}.fmu"), fmi_type="CoSimulation", stop_time=case.stop_time,
        output_interval=case.output_interval, start_values=dict(case.start_values), input=input_table(case), output=names,
    )  # fmt: skip
    return {n: res[n] for n in res.dtype.names}


def check_case(fmusim: str, case: Case, workdir: Path, log_all: bool = False) -> tuple[bool, str]:
    try:
        r = run_fmusim(fmusim, case, workdir, log_all)
    except RuntimeError as e:
        return False, str(e)
    logged = case.log_calls or log_all
    problems = check_sequence(r["calls"], model_variables(r["fmu"]), case.expect_error is not None) if logged else []
    if case.expect_error is not None:
        if r["returncode"] == 0:
            problems.append("fmusim exited 0 on a bad start value")
        if r["returncode"] < 0 or r["returncode"] > 128:
            problems.append(f"fmusim crashed (return code {r['returncode']})")
        text = r["log"] + r["stdout"]
        msg = next((ln.strip() for ln in text.splitlines() if case.expect_error in ln and "rror" in ln), None)
        if msg is None:
            problems.append(f"no error message naming {case.expect_error!r} in fmusim's log")
        failed = next((ln.strip() for ln in r["calls"] if ln.rstrip().endswith("-> Error")), "")
        detail = f"exit {r['returncode']}; {failed.split('(')[0]} -> Error; log: {msg}"
        return not problems, detail + ("" if not problems else " | " + "; ".join(problems[:5]))
    if r["returncode"] != 0 or r["result"] is None:
        problems.append(f"fmusim exit {r['returncode']}: {r['stdout'].strip()[-300:]} {r['log'].strip()[-300:]}")
        return False, "; ".join(problems[:5])
    ours = r["result"]
    t = ours.pop("time")
    if not math.isclose(t[-1], case.stop_time, rel_tol=1e-12):
        problems.append(f"fmusim stopped at {t[-1]}, not {case.stop_time}")
    bad = [k for k, v in ours.items() if not np.all(np.isfinite(v))]
    if bad:
        problems.append(f"non-finite outputs {bad[:5]}")
    ref = run_fmpy(case, list(ours))
    if len(ref["time"]) != len(t) or np.max(np.abs(ref["time"] - t)) > 1e-12:
        problems.append(f"time grids differ: fmusim {len(t)} rows, FMPy {len(ref['time'])}")
        return False, "; ".join(problems[:5])
    worst, worst_name = 0.0, ""  # in units of |value|
    for k, v in ours.items():
        d = np.abs(v - ref[k])
        rel = float(np.max(d / np.maximum(np.abs(ref[k]), 1e-300)))
        if rel > worst:
            worst, worst_name = rel, k
    if worst > PRINT_REL:
        problems.append(f"fmusim and FMPy differ: {worst_name} by {worst:.3g} of its value")
    n_calls = sum(1 for ln in r["calls"] if CALL.match(ln.strip()))
    calls = (
        f"{n_calls} FMI calls in sequence, all OK" if logged else "exit 0 (calls not logged: fmusim's log-buffer hang)"
    )
    detail = f"{len(t)} rows to t = {t[-1]:g} s, {len(ours)} outputs finite, {calls}; "
    detail += f"max |fmusim - FMPy| = {worst:.2g} of the value" + (f" ({worst_name})" if worst_name else "")
    if case.restart_at is not None:
        restart, worst_restart = check_restart(fmusim, case, workdir, r["fmu"], t, ours, log_all)
        problems += restart
        detail += f"; restarted at {case.restart_at:g} s from its FMU state file: {worst_restart:.2g} of the largest value apart"
    return not problems, detail + ("" if not problems else " | " + "; ".join(problems[:5]))


RESTART_REL = 1e-12  # of an output's largest magnitude; see check_restart


def check_restart(
    fmusim: str, case: Case, workdir: Path, fmu: Path, t: np.ndarray, straight: dict, log_all: bool = False
) -> tuple[list[str], float]:
    """fmusim to restart_at saving the FMU state (fmi2GetFMUstate + fmi2SerializeFMUstate to a file), then a
    second fmusim process from that file (fmi2DeSerializeFMUstate + fmi2SetFMUstate, no initialization) to
    the stop time: its rows must continue the straight run. The second run's grid is restart_at + k h, the
    straight one's k h: they differ by round-off in the times and step sizes only (RESTART_REL)."""
    state = workdir / f"{case.name}.state.bin"
    first = run_fmusim(
        fmusim,
        case,
        workdir,
        log_all,
        tag="_first",
        extra=("--stop-time", repr(case.restart_at), "--final-fmu-state-file", str(state)),
    )
    if first["returncode"] != 0 or not state.exists():
        return [f"saving the FMU state: fmusim exit {first['returncode']}: {first['stdout'].strip()[-300:]}"], math.inf
    extra = ("--start-time", repr(case.restart_at), "--initial-fmu-state-file", str(state))
    second = run_fmusim(fmusim, case, workdir, log_all, tag="_second", extra=extra)
    variables = model_variables(fmu)
    problems = []
    for run, name in ((first, "first"), (second, "restarted")):
        if case.log_calls or log_all:
            problems += [f"{name} run: {p}" for p in check_sequence(run["calls"], variables, expect_error=False)]
    if second["returncode"] != 0 or second["result"] is None:
        return problems + [
            f"restarting from the FMU state: fmusim exit {second['returncode']}: {second['stdout'].strip()[-300:]}"
        ], math.inf
    res = second["result"]
    k0 = int(np.argmin(np.abs(t - case.restart_at)))
    if len(res["time"]) != len(t) - k0:
        return problems + [f"the restarted run has {len(res['time'])} rows, not {len(t) - k0}"], math.inf
    worst = 0.0
    for k, v in straight.items():
        d = float(np.max(np.abs(res[k] - v[k0:]))) / max(float(np.max(np.abs(v))), 1e-300)
        worst = max(worst, d)
        if d > RESTART_REL:
            problems.append(f"the restarted run differs from the straight one: {k} by {d:.3g} of its largest value")
    return problems, worst


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fmusim", default=os.environ.get("FMUSIM"), help="the fmusim binary (default: $FMUSIM)")
    ap.add_argument("--case", action="append", help="run only these cases (by name)")
    ap.add_argument("--keep", help="keep the CSVs, logs and call traces in this directory")
    ap.add_argument(
        "--log-all-calls",
        action="store_true",
        help="log and check the calls of every case (an fmusim with the log fix)",
    )
    args = ap.parse_args(argv)
    if not args.fmusim:
        ap.error("give --fmusim PATH or set FMUSIM (built outside this repository, see the README)")
    cases = [c for c in CASES if not args.case or c.name in args.case]
    failed = 0
    with tempfile.TemporaryDirectory(prefix="fmusim_check_") as tmp:
        work = Path(args.keep) if args.keep else Path(tmp)
        work.mkdir(parents=True, exist_ok=True)
        for case in cases:
            ok, detail = check_case(args.fmusim, case, work, args.log_all_calls)
            if case.xfail:
                verdict = "XFAIL" if not ok else "XPASS"
                failed += ok
            else:
                verdict = "PASS" if ok else "FAIL"
                failed += not ok
            print(f"{verdict} {case.name}: {detail}", flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
