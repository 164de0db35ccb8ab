"""What the benchmark scripts (scripts/bench_*.py, scripts/wp_*.py, scripts/profile_gait.py) share: their one-line
error, step bookkeeping, and the work-precision reading: each runner's lower envelope of (error, time) points, read at
equal error. Nothing here times anything or asserts on timings."""

from __future__ import annotations

import json
import subprocess
import tempfile
from pathlib import Path

import numpy as np


class Fail(Exception):
    """A one-line error for the user (the scripts print it through movesim.cli and exit non-zero)."""


def last_line(text: str) -> str:
    """The last line of a tool's output (what it said when it failed)."""
    return (text.strip().splitlines() or ["?"])[-1]


def every(step: float, base: float) -> int:
    """How many base steps make one step; Fail unless a whole number."""
    k = step / base
    if abs(k - round(k)) > 1e-9 or round(k) < 1:
        raise Fail(f"step {step:g} is not a whole multiple of {base:g}")
    return int(round(k))


def max_err(a, b) -> float:
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))))


def front(points):
    """Lower envelope of (error, time) points: sorted by error, each point cheaper than every more accurate one."""
    out = []
    for e, t in sorted(points):
        if not out or t < out[-1][1]:
            out.append((e, t))
    return out


def time_at(fr, level: float):
    """(time, note) of front `fr` at error `level`, log-log interpolated; note '' if bracketed, 'not reached' if the
    front's best error is above the level (time None), 'cheapest' if every point is below it (the cheapest point's
    time: an upper bound on the time needed)."""
    if not fr:
        return None, "no points"
    es = np.log([p[0] for p in fr])
    ts = np.log([p[1] for p in fr])
    if level < fr[0][0]:
        return None, f"not reached (best {fr[0][0]:.1e})"
    if level >= fr[-1][0]:
        return fr[-1][1], "cheapest"
    return float(np.exp(np.interp(np.log(level), es, ts))), ""


def fmu_steps(exe, fmu_dir, sets: dict, step, t_end, repeats, record=("theta",), inputs=None):
    """Runs fmu-steps (fmu-bench/src/bin/fmu-steps.rs: any FMU in-process, its inputs from a CSV) on the unpacked FMU
    fmu_dir; returns (list of JSON dicts, one per repeat, and {name: array} of the last repeat)."""
    with tempfile.TemporaryDirectory(prefix="fmu-steps-") as d:
        out = Path(d) / "rec.csv"
        cmd = [str(exe), str(fmu_dir), "--step", repr(step), "--t-end", repr(t_end), "--repeats", str(repeats),
               "--record", ",".join(record), "--csv", str(out)]
        for k, v in sets.items():
            cmd += ["--set", f"{k}={float(v)!r}"]
        if inputs is not None:
            names, rows = inputs
            f = Path(d) / "in.csv"
            f.write_text(",".join(names) + "\n" + "".join(",".join(repr(float(x)) for x in r) + "\n" for r in rows))
            cmd += ["--inputs", str(f)]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            raise Fail(f"fmu-steps failed: {last_line(p.stderr)}")
        runs = [json.loads(line) for line in p.stdout.splitlines() if line.startswith("{")]
        if any(r["warnings"] for r in runs):
            raise Fail(f"fmu-steps: the FMU logged warnings ({p.stderr.strip()[:200]})")
        header = out.read_text().split("\n", 1)[0].split(",")
        data = np.atleast_2d(np.loadtxt(out, delimiter=",", skiprows=1))
        return runs, {k: data[:, header.index(k)] for k in record}


ROOT = Path(__file__).resolve().parents[1]
# Release binaries the benchmarks run: name -> (cargo arguments that build it, its path under target/release).
BINARIES = {"fmu-steps": (["-p", "fmu-bench", "--bin", "fmu-steps"], "fmu-steps"),
            "ocular_bench": (["-p", "biomech", "--example", "ocular_bench"], "examples/ocular_bench")}


def release_binaries(names, no_build: bool) -> list[Path]:
    """The paths of the release binaries `names` (BINARIES), built first unless no_build; Fail if one is missing."""
    exes = []
    for name in names:
        args, rel = BINARIES[name]
        if not no_build:
            cmd = ["cargo", "build", "--release", "-q", *args]
            p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
            if p.returncode != 0:
                raise Fail(f"{' '.join(cmd)} failed: {last_line(p.stderr)}")
        exe = ROOT / "target" / "release" / rel
        if not exe.exists():
            raise Fail(f"{exe} does not exist (run without --no-build)")
        exes.append(exe)
    return exes


# --- the gait runner's inputs (biomech/examples/gait_bench.rs --controls) ----------------------------------
def grid(duration: float, step: float) -> np.ndarray:
    """The communication points of movesim.gait.simulate.time_grid: whole steps, the last one shortened."""
    from movesim.gait.simulate import time_grid

    return time_grid(duration, step)


def controls_file(path: Path, controls, t: np.ndarray, rates: bool) -> None:
    """gait_bench --controls: t_n, u(t_n) [, du/dt(t_n)] per communication point (u as the FMU gets it, clipped)."""
    u = controls.u(t)
    cols = [t[:, None], u]
    if rates:
        cols.append(pchip_rates(controls, t))  # the FMU clamps u + du (t - t_n) to [0, 1]
    np.savetxt(path, np.hstack(cols), fmt="%.17e")


def pchip_rates(controls, t: np.ndarray) -> np.ndarray:
    """du/dt at t (points x 10) of the PCHIP through the nodes that movesim.gait.controls evaluates."""
    from scipy.interpolate import PchipInterpolator

    return PchipInterpolator(controls.node_times, controls.nodes, axis=1).derivative()(t).T
