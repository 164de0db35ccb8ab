"""The gait co-simulation against the monolithic model, both run by the project's master (movesim.master) on
systems described by movesim.ssp:

* cosimulate(): the SSP gait system, ten Musculotendon FMUs + GaitSkeleton (muscles = external) + two TibiaStress
  (the contact and the net reading of the stance tibia's loads, movesim.gait.tibia), Gauss-Seidel in that order (or
  Jacobi): each step the muscles get the skeleton's l_mt, v_mt at t_n (each FMU extrapolates l_mt with v_mt over
  the step), the skeleton gets their F_t at t_n+1, the TibiaStress instances the skeleton's stance tibia loads at
  t_n+1. With input order 1 the masters also pass first derivatives where the FMUs declare them (docs/master.md).
* monolithic(): GaitSkeleton with muscles = internal (the same ten massless musculotendons integrated inside the
  skeleton's own ODE), optionally with the same TibiaStress instances; its excitations u(t_n) set at each
  communication point.

Excitations: a constant (one number for all ten muscles), a function u(t) returning the ten excitations in the
order of MUSCLES, or any object with such a method `u` (a movesim.gait.controls.Controls): see
excitation_function(). They are sampled at each communication point t_n and held over the step, in both runs;
u(0) is also the muscles' start excitation in the .ssd (and a_start its steady activation).

Both return {"time", <joint angle>..., "F_t_norm_<m>"..., and with stress the TibiaStress extremes (MPa): STRESS,
contact_max / contact_min (with muscles) and net_max / net_min (NM), the keys of movesim.gait.walk's series}.
`stress` may also name the readings (e.g. ("contact", "net", "chapter"): the chapter's adds sigma_max, ...,
sigma_nm_min).
"""

from __future__ import annotations

import numpy as np

from movesim import master, ssp
from movesim.gait.names import JOINTS, MUSCLES

STRESS = list(ssp.stress_columns().values())  # the extremes the system records: contact_max, ..., net_min


class StepFailed(RuntimeError):
    """A discarded or refused step. `rows`: the arrays recorded up to the last communication point reached (the
    keys of the run's result); `time`: the simulated time of the failing call."""

    def __init__(self, message: str, rows: dict | None = None, time: float | None = None):
        super().__init__(message)
        self.rows, self.time = rows, time


def excitation_function(excitation):
    """u(t) -> the ten excitations (numpy array, order of MUSCLES) from a constant, a function of t, or an
    object with a method u(t) (a Controls). Values are checked to lie in [0, 1]."""
    if isinstance(excitation, (int, float)):
        const = np.full(len(MUSCLES), float(excitation))
        fn = lambda t: const  # noqa: E731
    elif callable(getattr(excitation, "u", None)):
        fn = excitation.u
    elif callable(excitation):
        fn = excitation
    else:
        raise TypeError(f"an excitation is a number, a function u(t) or an object with a method u(t), "
                        f"not {type(excitation).__name__}")

    def u(t: float) -> np.ndarray:
        v = np.asarray(fn(t), dtype=float).reshape(-1)
        if v.shape != (len(MUSCLES),):
            raise ValueError(f"u({t:g}) has {v.size} values, not one per muscle ({len(MUSCLES)})")
        if not np.all(np.isfinite(v)) or v.min() < 0.0 or v.max() > 1.0:
            raise ValueError(f"u({t:g}) is not in [0, 1]: {v}")
        return v

    return u


def _system(root, fmu_dir) -> master.System:
    return master.System.from_ssd(root, lambda source: fmu_dir / source.split("/")[-1])


def _run(system, t_end, h, u_of, targets, shorten_last, scheme, input_order, names) -> dict:
    """The master's run, its columns renamed by `names` {master column: our key}; F_t/F0 where asked."""
    def inputs(t):
        return dict(zip(targets, u_of(t)))

    try:
        res = master.run(None, h, stop=t_end, start=0.0, scheme=scheme, input_order=input_order, inputs=inputs,
                         shorten_last=shorten_last, system=system)
    except master.RunFailed as e:
        rows = _rename(e.rows, names) if e.rows is not None and len(e.rows) else None
        raise StepFailed(str(e), rows, e.time) from None
    return _rename(res, names)


def _rename(res: master.Result, names: dict) -> dict:
    out = {"time": res["time"].copy()}
    for col, (key, scale) in names.items():
        out[key] = res[col] / scale
    return out


def cosimulate(t_end: float = 0.3, h: float = 1e-3, excitation=0.1, stress=True, shorten_last: bool = False,
               scheme: str = "gauss-seidel", input_order: int = 1, fmu_dir=ssp.FMU_DIR) -> dict:
    """The co-simulation of the SSP gait system (see the module). input_order 1 (the default, as the masters'):
    first-order input polynomials, second-order coupling (docs/master.md); 0: values only, first order."""
    u_of = excitation_function(excitation)
    u0 = u_of(0.0)
    skeleton = ssp.skeleton_values(fmu_dir)
    system = _system(ssp.build_ssd(fmu_dir, excitation=u0, skeleton=skeleton, tibia=stress), fmu_dir)
    names = {f"{ssp.SKELETON}.{j}": (j, 1.0) for j in JOINTS}
    names.update({f"{m}.F_t": (f"F_t_norm_{m}", skeleton[f"F0_{m}"]) for m in MUSCLES})
    names.update({col: (key, 1.0) for col, key in ssp.stress_columns(stress).items()})
    return _run(system, t_end, h, u_of, [(m, "u") for m in MUSCLES], shorten_last, scheme, input_order, names)


def monolithic(t_end: float = 0.3, h: float = 1e-3, excitation=0.1, stress=False,
               shorten_last: bool = False, fmu_dir=ssp.FMU_DIR) -> dict:
    """GaitSkeleton with muscles = internal (and TibiaStress on its loads with stress=True), its excitations
    u(t_n) set at each communication point and held over the step; the skeleton's own error-controlled
    integrator does the work. Same keys as cosimulate() (`stress` as there)."""
    u_of = excitation_function(excitation)
    system = _system(ssp.build_ssd(fmu_dir, excitation=u_of(0.0), tibia=stress, muscles="internal"), fmu_dir)
    names = {f"{ssp.SKELETON}.{j}": (j, 1.0) for j in [*JOINTS, *[f"F_t_norm_{m}" for m in MUSCLES]]}
    names.update({col: (key, 1.0) for col, key in ssp.stress_columns(stress).items()})
    return _run(system, t_end, h, u_of, [(ssp.SKELETON, f"u_{m}") for m in MUSCLES], shorten_last, "gauss-seidel",
                0, names)


def differences(co: dict, mono: dict) -> dict:
    """Largest |co-sim - monolithic| over time: per joint angle (deg) and per F_t/F0."""
    if len(co["time"]) != len(mono["time"]) or not np.allclose(co["time"], mono["time"]):
        raise ValueError("the two runs are not on the same time grid")
    d = {j: float(np.degrees(np.max(np.abs(co[j] - mono[j])))) for j in JOINTS}
    d.update({m: float(np.max(np.abs(co[f"F_t_norm_{m}"] - mono[f"F_t_norm_{m}"]))) for m in MUSCLES})
    return d
