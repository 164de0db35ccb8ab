"""Excitation controls of the ten GaitSkeleton musculotendons over a half gait cycle.

Each muscle's excitation is given at ``n_nodes`` nodes equally spaced over [0, T] (T = ``duration``, the
simulated half cycle, node k at t_k = k T / (n_nodes - 1)) and interpolated between them with a PCHIP
(monotone piecewise-cubic Hermite) curve: it is C1 and never overshoots the node values, so an excitation
stays within the range of its nodes. Outside [0, T] the end values are held. The value handed to the FMU is
clipped to [0, 1] (see U_MIN for why the floor is 0).

The file format (JSON)::

    {"muscles": {"st_soleus": [u_0, ..., u_{N-1}], ... all ten ...},
     "duration": T, "n_nodes": N,
     "model": {"fmu": "GaitSkeleton", "guid": "{...}", "version": "..."},
     "cost": ..., "provenance": ...}

``model``, ``cost`` and ``provenance`` are free JSON values (null when unknown). Node values must be finite
and in [0, 1]; every muscle must be present, no other name, with exactly N nodes. A file that breaks a rule
is refused with a ControlsError naming the muscle.

The optimiser's vector form is the node array flattened muscle by muscle (``to_vector``: the N nodes of
MUSCLES[0], then those of MUSCLES[1], ...).
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
from scipy.interpolate import PchipInterpolator

from movesim.gait.names import MUSCLES

# The range handed to the FMU. The floor is 0, not 0.01: with this model's activation dynamics (beta = 0.16,
# Schutte's rates) an excitation of 0.01 holds the activation at 0.06, which on the 3000 N swing dorsiflexors
# is about 8 N m at the swing ankle, eight times the swing foot's weight moment, and the model has no swing
# plantarflexor to answer it: the light swing foot could not be plantarflexed at all (measured: swing ankle
# RMS error 32 deg with the floor at 0.01, 19 deg at 0 on the same optimiser). The singularity of f_v^-1 as
# a -> 0 is the FMU's to handle, and it does (activation floor a_min = 0.01 inside f_v^-1).
U_MIN, U_MAX = 0.0, 1.0
N_MUSCLES = len(MUSCLES)


class ControlsError(ValueError):
    """A controls file or node array that breaks the format's rules."""


def _is_number(v) -> bool:
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_))


def _check_duration(duration) -> float:
    if not _is_number(duration) or not math.isfinite(duration) or duration <= 0:
        raise ControlsError(f"duration must be a finite number > 0 (s), got {duration!r}")
    return float(duration)


def _check_n_nodes(n_nodes) -> int:
    if not isinstance(n_nodes, (int, np.integer)) or isinstance(n_nodes, (bool, np.bool_)) or n_nodes < 1:
        raise ControlsError(f"n_nodes must be an integer >= 1, got {n_nodes!r}")
    return int(n_nodes)


def _check_nodes(name: str, values, n_nodes: int) -> np.ndarray:
    """One muscle's node list: n_nodes finite numbers in [0, 1]."""
    if isinstance(values, (str, bytes, dict)) or not hasattr(values, "__len__"):
        raise ControlsError(f"muscle {name}: the nodes must be a list of {n_nodes} numbers, got {values!r}")
    if len(values) != n_nodes:
        raise ControlsError(f"muscle {name}: {len(values)} nodes, expected n_nodes = {n_nodes}")
    for k, v in enumerate(values):
        if not _is_number(v):
            raise ControlsError(f"muscle {name}: node {k} is not a number: {v!r}")
        if not math.isfinite(v):
            raise ControlsError(f"muscle {name}: node {k} is not finite: {v!r}")
        if not 0.0 <= v <= 1.0:
            raise ControlsError(f"muscle {name}: node {k} = {v!r} is outside [0, 1]")
    return np.asarray(values, dtype=float)


class Controls:
    """Excitation nodes of the ten muscles (array (10, n_nodes), rows in MUSCLES order) over [0, duration]."""

    def __init__(self, nodes, duration: float, model: Any = None, cost: Any = None, provenance: Any = None):
        duration = _check_duration(duration)
        arr = np.asarray(nodes, dtype=float)
        if arr.ndim != 2 or arr.shape[0] != N_MUSCLES:
            raise ControlsError(f"nodes must be an array ({N_MUSCLES}, n_nodes), got shape {arr.shape}")
        n = _check_n_nodes(arr.shape[1])
        self.nodes = np.array([_check_nodes(m, arr[i], n) for i, m in enumerate(MUSCLES)])
        self.nodes.setflags(write=False)  # the interpolant is built from it once
        self.duration = duration
        self.model = model
        self.cost = cost
        self.provenance = provenance
        self._interp = (PchipInterpolator(self.node_times, self.nodes, axis=1, extrapolate=False)
                        if n >= 2 else None)

    # construction --------------------------------------------------------------------------
    @classmethod
    def constant(cls, value: float | dict, duration: float, n_nodes: int = 2, **meta) -> "Controls":
        """Constant excitations: one value for all muscles, or {muscle: value}."""
        n = _check_n_nodes(n_nodes)
        vals = [value[m] for m in MUSCLES] if isinstance(value, dict) else [value] * N_MUSCLES
        return cls(np.repeat(np.asarray(vals, dtype=float)[:, None], n, axis=1), duration, **meta)

    @classmethod
    def from_vector(cls, vector, duration: float, n_nodes: int, **meta) -> "Controls":
        """Inverse of to_vector: a flat array of 10 * n_nodes values, muscle by muscle."""
        v = np.asarray(vector, dtype=float)
        n = _check_n_nodes(n_nodes)
        if v.shape != (N_MUSCLES * n,):
            raise ControlsError(f"a controls vector has {N_MUSCLES} x {n} = {N_MUSCLES * n} values, got shape {v.shape}")
        return cls(v.reshape(N_MUSCLES, n), duration, **meta)

    def with_vector(self, vector, **meta) -> "Controls":
        """The same duration, node count and model with new node values (cost and provenance from meta)."""
        return Controls.from_vector(vector, self.duration, self.n_nodes, model=meta.pop("model", self.model), **meta)

    # properties ----------------------------------------------------------------------------
    @property
    def n_nodes(self) -> int:
        return self.nodes.shape[1]

    @property
    def node_times(self) -> np.ndarray:
        return np.linspace(0.0, self.duration, self.n_nodes) if self.n_nodes > 1 else np.zeros(1)

    def to_vector(self) -> np.ndarray:
        return self.nodes.ravel().copy()

    def __getitem__(self, muscle: str) -> np.ndarray:
        """The nodes of one muscle."""
        return self.nodes[MUSCLES.index(muscle)].copy()

    def __repr__(self) -> str:
        return f"Controls(n_nodes={self.n_nodes}, duration={self.duration:g}, cost={self.cost!r})"

    # evaluation ----------------------------------------------------------------------------
    def u(self, t) -> np.ndarray:
        """Excitations at time t: array (10,) for a scalar t, (len(t), 10) for an array, clipped to [0, 1]."""
        scalar = np.ndim(t) == 0
        tt = np.clip(np.atleast_1d(np.asarray(t, dtype=float)), 0.0, self.duration)
        if self._interp is None:
            vals = np.repeat(self.nodes[:, :1].T, len(tt), axis=0)
        else:
            vals = self._interp(tt).T
        vals = np.clip(vals, U_MIN, U_MAX)
        return vals[0] if scalar else vals

    # files ---------------------------------------------------------------------------------
    def to_dict(self) -> dict:
        return {"muscles": {m: [float(x) for x in self.nodes[i]] for i, m in enumerate(MUSCLES)},
                "duration": self.duration, "n_nodes": self.n_nodes,
                "model": self.model, "cost": self.cost, "provenance": self.provenance}

    @classmethod
    def from_dict(cls, d) -> "Controls":
        if not isinstance(d, dict):
            raise ControlsError(f"a controls file holds a JSON object, got {type(d).__name__}")
        for key in ("muscles", "duration", "n_nodes"):
            if key not in d:
                raise ControlsError(f"the key {key!r} is missing")
        muscles = d["muscles"]
        if not isinstance(muscles, dict):
            raise ControlsError(f"'muscles' must be an object {{muscle: [nodes]}}, got {type(muscles).__name__}")
        unknown = [k for k in muscles if k not in MUSCLES]
        if unknown:
            raise ControlsError(f"unknown muscle {unknown[0]!r} (the muscles are {', '.join(MUSCLES)})")
        missing = [m for m in MUSCLES if m not in muscles]
        if missing:
            raise ControlsError(f"muscle {missing[0]} is missing" + (f" (and {', '.join(missing[1:])})" if missing[1:] else ""))
        duration = _check_duration(d["duration"])
        n = _check_n_nodes(d["n_nodes"])
        nodes = [_check_nodes(m, muscles[m], n) for m in MUSCLES]
        return cls(np.array(nodes), duration, model=d.get("model"), cost=d.get("cost"), provenance=d.get("provenance"))

    @classmethod
    def load(cls, path) -> "Controls":
        path = Path(path)
        try:
            text = path.read_text()
        except OSError as e:
            raise ControlsError(f"cannot read the controls file {path}: {e.strerror}") from None
        try:
            d = json.loads(text)  # accepts NaN / Infinity tokens, so that they are refused by name below
        except json.JSONDecodeError as e:
            raise ControlsError(f"{path} is not JSON: {e}") from None
        try:
            return cls.from_dict(d)
        except ControlsError as e:
            raise ControlsError(f"{path}: {e}") from None

    def save(self, path) -> None:
        """Write the JSON file atomically (a temporary file in the same folder, then os.replace)."""
        path = Path(path)
        text = json.dumps(self.to_dict(), indent=1, allow_nan=False) + "\n"
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent or ".")
        try:
            with os.fdopen(fd, "w") as f:
                f.write(text)
            os.replace(tmp, path)
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise
