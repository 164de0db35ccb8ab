"""What the benchmark scripts (scripts/bench_*.py, scripts/wp_*.py, scripts/profile_gait.py) share: their one-line
error, step bookkeeping, and the work-precision reading: each runner's lower envelope of (error, time) points, read at
equal error. Nothing here times anything or asserts on timings."""

from __future__ import annotations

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
