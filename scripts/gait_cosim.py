"""Gait co-simulation: GaitSkeleton (external muscles) + ten Musculotendon FMUs + TibiaStress, against the monolithic model.

The co-simulation master is a fixed-step Gauss-Seidel scheme over twelve FMU instances:

* GaitSkeleton with muscles = external (tendon forces F_t_<m> are its inputs, held over each step);
* one Musculotendon per muscle m, configured with the skeleton's calculated parameters F0_<m>, l0_<m>,
  alpha0_<m>, l_ts_<m>, its excitation u_m(0) and a_start = the steady activation of u_m(0),
  a = u / (beta + (1 - beta) u) with the muscle FMU's own beta; its start l_mt / v_mt are the skeleton's
  outputs after the skeleton's initialization, so each muscle starts in static equilibrium with its path;
* TibiaStress (reactions = chapter) fed with the stance tibia loads the skeleton outputs.

Initialization: skeleton -> read l_mt_<m>, v_mt_<m> -> initialize the muscles -> read F_t -> set the skeleton's
F_t_<m> -> set TibiaStress's inputs -> initialize TibiaStress -> record t = 0.

Each communication step t_n -> t_n+1 = t_n + h:

1. read the skeleton's l_mt_<m>, v_mt_<m> (at t_n);
2. set them and the excitations u(t_n) on the ten muscles (each FMU extrapolates l_mt with v_mt over the step
   and holds u);
3. step the ten muscles t_n -> t_n+1;
4. read their F_t (at t_n+1);
5. set the skeleton's F_t_<m> to them (Gauss-Seidel: the skeleton sees the muscles' new forces);
6. step the skeleton t_n -> t_n+1;
7. set TibiaStress's inputs to the skeleton's tibia_* outputs (at t_n+1) and step it (it has no state: the
   step only moves its clock; its outputs follow its inputs);
8. read the stresses and record the row for t_n+1.

The excitations are a constant (one number for all ten muscles, the command line's --excitation), a function
u(t) returning the ten excitations in the order of MUSCLES, or any object with such a method `u` (a
movesim.gait.controls.Controls): see excitation_function(). Either way they are sampled at each communication
point t_n and held over the step, in the co-simulation and in the monolithic run alike.

The coupling error of this scheme is first order in h. The monolithic reference is GaitSkeleton with
muscles = internal (the same ten massless musculotendons integrated inside the skeleton's own ODE), the same
excitations, sampled at the same communication points.

Writes out/gait_cosim.png and out/gait_cosim.csv and prints the largest co-sim vs monolithic differences.

    .venv/bin/python scripts/gait_cosim.py [--out out] [--t-end 0.3] [--step 0.001] [--excitation 0.1]
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "scripts"))
if str(ROOT) not in sys.path:  # movesim, also before scripts/setup_venv.sh has written movesim.pth
    sys.path.append(str(ROOT))

from cli import Parser, positive, run_main  # noqa: E402
from gait_names import JOINTS, MUSCLES, STANCE_J, SWING_J  # noqa: E402,F401

PROG = "gait_cosim"
COMP = ("zeta", "eta", "xi")
# TibiaStress input <- GaitSkeleton output (same tibia frame; the skeleton's documentation says so)
TIBIA_LINKS = ([(f"{q}_{j}_{c}", f"tibia_{q}_{j}_{c}") for q in ("F", "M") for j in ("knee", "ankle") for c in COMP]
               + [(f"muscle[{k}].{q}_{c}", f"tibia_muscle[{k}].{q}_{c}") for k in range(1, 5) for q in ("F", "r")
                  for c in COMP])
STRESS = ["sigma_max", "sigma_min", "sigma_nm_max", "sigma_nm_min"]


class StepFailed(RuntimeError):
    """A discarded or refused step. cosimulate() attaches `rows`, the arrays recorded up to the last
    communication point reached (the keys of its result), and `time`, the start of the failed step."""

    rows: dict | None = None
    time: float | None = None


def unit(text: str) -> float:
    v = positive(text)
    if v > 1.0:
        raise argparse.ArgumentTypeError(f"an excitation must be in (0, 1]: {text!r}")
    return v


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


def steady_activation(u: float, beta: float) -> float:
    """Activation a in equilibrium with a constant excitation u: da/dt = 0 for a = u / (beta + (1 - beta) u)."""
    return u / (beta + (1.0 - beta) * u)


# Every Slave made, for the FMUs' messages: FMPy's logger proxy keeps one logger per process (a static
# in its logging.so), so each FMU's messages land in the log of the instance instantiated last.
_MADE: list = []


def _step(slave, h: float, what: str) -> None:
    """fmi2DoStep; a discard or error becomes a StepFailed naming the FMU, the time and the last message."""
    try:
        slave.fmu.doStep(currentCommunicationPoint=slave.t, communicationStepSize=h)
    except Exception as e:
        msgs = [m for s in _MADE for m in s.log.messages(2)]
        raise StepFailed(f"{what} failed its step at t = {slave.t:.4f} s: {(msgs or [str(e)])[-1]}") from None
    slave.t += h


class _Vector:
    """Value references of a list of Real variables of one slave, read or written in one call."""

    def __init__(self, slave, names):
        self.slave, self.vrs = slave, [slave.vr(n) for n in names]

    def get(self) -> list[float]:
        return self.slave.fmu.getReal(self.vrs)

    def set(self, values) -> None:
        self.slave.fmu.setReal(self.vrs, [float(x) for x in values])


def n_steps(t_end: float, h: float) -> int:
    n = int(round(t_end / h))
    if n < 1 or abs(n * h - t_end) > 1e-9 * max(1.0, t_end):
        raise ValueError(f"--t-end {t_end:g} s is not a whole number of --step {h:g} s")
    return n


def time_grid(t_end: float, h: float, shorten_last: bool = False) -> np.ndarray:
    """The communication points 0, h, 2h, ..., t_end. t_end must be a whole number of steps unless
    shorten_last, which ends with a shorter step exactly at t_end (as movesim.gait.simulate does)."""
    if not shorten_last:
        return np.arange(n_steps(t_end, h) + 1) * h
    n = max(1, int(math.ceil(t_end / h - 1e-9)))
    t = np.arange(n + 1) * h
    t[-1] = t_end
    return t


def cosimulate(t_end: float = 0.3, h: float = 1e-3, excitation=0.1, stress: bool = True,
               shorten_last: bool = False) -> dict:
    """The co-simulation; returns arrays over the n+1 communication points: time, the joint angles (rad),
    F_t_norm_<m> = F_t/F0 of the muscle FMUs, and (stress=True) the TibiaStress extremes (MPa).
    `excitation`: a constant, u(t) or a Controls (excitation_function()); shorten_last: see time_grid()."""
    from support import Slave

    times = time_grid(t_end, h, shorten_last)
    n = len(times) - 1
    u_of = excitation_function(excitation)
    u0 = u_of(0.0)
    made = _MADE
    made.clear()
    try:
        sk = Slave("GaitSkeleton", "skeleton")
        made.append(sk)
        sk.init(stop=t_end, muscles="external")
        params = {m: dict(zip(("F0", "l0", "alpha0", "l_ts"),
                              sk.get(f"F0_{m}", f"l0_{m}", f"alpha0_{m}", f"l_ts_{m}"))) for m in MUSCLES}
        path = _Vector(sk, [f"l_mt_{m}" for m in MUSCLES] + [f"v_mt_{m}" for m in MUSCLES])
        f_in = _Vector(sk, [f"F_t_{m}" for m in MUSCLES])
        angles = _Vector(sk, JOINTS)
        lv = path.get()
        mus, mvr = [], []
        for k, m in enumerate(MUSCLES):
            s = Slave("Musculotendon", m)
            made.append(s)
            beta = float(s.vars["beta"].start)  # the muscle FMU's own default
            a0 = steady_activation(u0[k], beta)
            s.init(stop=t_end, **params[m], u=u0[k], a_start=a0, l_mt=lv[k], v_mt=lv[10 + k])
            if abs(s["beta"] - beta) > 1e-15 or abs(s["a"] - a0) > 1e-12:
                raise RuntimeError(f"muscle {m}: beta {s['beta']} / start activation {s['a']} are not the configured "
                                   f"{beta} / {a0}")
            mus.append(s)
            mvr.append((s.vr("l_mt"), s.vr("v_mt"), s.vr("F_t"), s.vr("u")))
        f0 = np.array([params[m]["F0"] for m in MUSCLES])

        def read_forces():
            return [s.fmu.getReal([vf])[0] for s, (_, _, vf, _) in zip(mus, mvr)]

        ts = tin = tout = None
        if stress:
            ts = Slave("TibiaStress", "tibia")
            made.append(ts)
            tin = _Vector(ts, [a for a, _ in TIBIA_LINKS])
            tsrc = _Vector(sk, [b for _, b in TIBIA_LINKS])
            tout = _Vector(ts, STRESS)

        ft = read_forces()
        f_in.set(ft)
        if stress:
            ts.fmu.setupExperiment(startTime=0.0, stopTime=t_end)
            ts.set(reactions="chapter")
            tin.set(tsrc.get())
            ts.fmu.enterInitializationMode()
            ts.fmu.exitInitializationMode()

        rows = np.empty((n + 1, 1 + len(JOINTS) + len(MUSCLES) + (len(STRESS) if stress else 0)))

        def record(i, t, ft):
            row = [t, *angles.get(), *(np.asarray(ft) / f0)]
            if stress:
                row += tout.get()
            rows[i] = row

        names = ["time", *JOINTS, *[f"F_t_norm_{m}" for m in MUSCLES]] + (STRESS if stress else [])
        record(0, 0.0, ft)
        i = 0
        try:
            for i in range(n):
                hi = times[i + 1] - times[i]
                lv = path.get()                                        # 1. skeleton path at t_n
                un = u_of(times[i]) if i else u0
                for k, (s, (vl, vv, _, vu)) in enumerate(zip(mus, mvr)):  # 2. to the muscles, with u(t_n)
                    s.fmu.setReal([vl, vv, vu], [lv[k], lv[10 + k], float(un[k])])
                for k, s in enumerate(mus):                            # 3. step the muscles
                    _step(s, hi, f"Musculotendon {MUSCLES[k]}")
                ft = read_forces()                                     # 4. F_t at t_n+1
                f_in.set(ft)                                           # 5. to the skeleton
                _step(sk, hi, "GaitSkeleton")                          # 6. step the skeleton
                if stress:                                             # 7. tibia loads at t_n+1
                    tin.set(tsrc.get())
                    _step(ts, hi, "TibiaStress")
                record(i + 1, times[i + 1], ft)                        # 8. stresses, angles, forces
        except StepFailed as e:  # keep what was reached: points 0..i
            e.rows = {k: rows[:i + 1, j].copy() for j, k in enumerate(names)}
            e.time = float(times[i])
            raise
    finally:
        for s in made:
            s.close()
        made.clear()
    return {k: rows[:, j].copy() for j, k in enumerate(names)}


def monolithic(t_end: float = 0.3, h: float = 1e-3, excitation=0.1, stress: bool = False,
               shorten_last: bool = False) -> dict:
    """GaitSkeleton with muscles = internal, its excitations u(t_n) set before each step (held over it) and
    sampled every h (the skeleton's own error-controlled integrator does the work); same keys as cosimulate()."""
    from support import Slave

    times = time_grid(t_end, h, shorten_last)
    n = len(times) - 1
    u_of = excitation_function(excitation)
    made = _MADE
    made.clear()
    try:
        sk = Slave("GaitSkeleton", "monolithic")
        made.append(sk)
        sk.init(stop=t_end, muscles="internal", **{f"u_{m}": x for m, x in zip(MUSCLES, u_of(0.0))})
        u_in = _Vector(sk, [f"u_{m}" for m in MUSCLES])
        names = [*JOINTS, *[f"F_t_norm_{m}" for m in MUSCLES]]
        out = _Vector(sk, names)
        if stress:
            ts = Slave("TibiaStress", "tibia-monolithic")
            made.append(ts)
            tin = _Vector(ts, [a for a, _ in TIBIA_LINKS])
            tsrc = _Vector(sk, [b for _, b in TIBIA_LINKS])
            tout = _Vector(ts, STRESS)
            ts.fmu.setupExperiment(startTime=0.0, stopTime=t_end)
            ts.set(reactions="chapter")
            tin.set(tsrc.get())
            ts.fmu.enterInitializationMode()
            ts.fmu.exitInitializationMode()
            names += STRESS
        rows = np.empty((n + 1, 1 + len(names)))
        rows[0] = [0.0, *out.get(), *(tout.get() if stress else [])]
        i = 0
        try:
            for i in range(n):
                hi = times[i + 1] - times[i]
                if i:
                    u_in.set(u_of(times[i]))
                _step(sk, hi, "GaitSkeleton (internal muscles)")
                if stress:
                    tin.set(tsrc.get())
                    _step(ts, hi, "TibiaStress")
                rows[i + 1] = [times[i + 1], *out.get(), *(tout.get() if stress else [])]
        except StepFailed as e:  # keep what was reached: points 0..i
            e.rows = {k: rows[:i + 1, j].copy() for j, k in enumerate(["time", *names])}
            e.time = float(times[i])
            raise
    finally:
        for s in made:
            s.close()
        made.clear()
    return {k: rows[:, j].copy() for j, k in enumerate(["time", *names])}


def differences(co: dict, mono: dict) -> dict:
    """Largest |co-sim - monolithic| over time: per joint angle (deg) and per F_t/F0."""
    assert np.allclose(co["time"], mono["time"])
    d = {j: float(np.degrees(np.max(np.abs(co[j] - mono[j])))) for j in JOINTS}
    d.update({m: float(np.max(np.abs(co[f"F_t_norm_{m}"] - mono[f"F_t_norm_{m}"]))) for m in MUSCLES})
    return d


def write_csv(path: Path, co: dict, mono: dict) -> None:
    header = ["time_s"]
    cols = [co["time"]]
    for j in JOINTS:
        header += [f"cosim_{j}_deg", f"monolithic_{j}_deg"]
        cols += [np.degrees(co[j]), np.degrees(mono[j])]
    for m in MUSCLES:
        header += [f"cosim_F_t_norm_{m}", f"monolithic_F_t_norm_{m}"]
        cols += [co[f"F_t_norm_{m}"], mono[f"F_t_norm_{m}"]]
    for s in STRESS:
        header += [f"cosim_{s}_MPa"] + ([f"monolithic_{s}_MPa"] if s in mono else [])
        cols += [co[s]] + ([mono[s]] if s in mono else [])
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(np.column_stack(cols).tolist())


def plot(path: Path, co: dict, mono: dict, h: float, excitation, diff: dict) -> None:
    """The comparison figure; `excitation` is the constant of all ten muscles or a text naming the controls."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = co["time"]
    fig = plt.figure(figsize=(12, 15), layout="constrained")
    gs = fig.add_gridspec(8, 2, height_ratios=[1.7, 0.85, 0.85, 0.85, 0.85, 0.85, 0.15, 1.5])
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for c, (joints, leg) in enumerate(((STANCE_J, "stance (right) leg"), (SWING_J, "swing (left) leg"))):
        ax = fig.add_subplot(gs[0, c])
        for k, (j, label) in enumerate(joints):
            ax.plot(t, np.degrees(mono[j]), color=colors[k], lw=3.0, alpha=0.35)
            ax.plot(t, np.degrees(co[j]), color=colors[k], lw=1.1, ls="--",
                    label=f"{label} (max diff {diff[j]:.2g} deg)")
        ax.plot([], [], color="0.4", lw=3.0, alpha=0.35, label="monolithic (wide, light)")
        ax.plot([], [], color="0.2", lw=1.1, ls="--", label="co-simulation (dashed)")
        ax.set_title(f"Joint angles, {leg}")
        ax.set_ylabel("deg (flexion, dorsiflexion, abduction +)")
        ax.legend(fontsize=7.5, loc="best")
        ax.grid(alpha=0.3)
    for k, m in enumerate(MUSCLES):
        r, c = k % 5, k // 5
        ax = fig.add_subplot(gs[1 + r, c])
        key = f"F_t_norm_{m}"
        ax.plot(t, mono[key], color="tab:green", lw=3.0, alpha=0.35, label="monolithic")
        ax.plot(t, co[key], color="k", lw=1.0, ls="--", label="co-simulation")
        ax.set_ylabel("F_t / F0", fontsize=8)
        ax.set_title(f"{m.replace('st_', 'stance ').replace('sw_', 'swing ')} (max diff {diff[m]:.2g})", fontsize=9)
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
        if k == 0:
            ax.legend(fontsize=7.5, loc="best")
    ax = fig.add_subplot(gs[7, :])
    style = [("sigma_max", "tab:red", "-", "peak tension, with muscles"),
             ("sigma_nm_max", "tab:red", ":", "peak tension, no muscles (NM)"),
             ("sigma_min", "tab:blue", "-", "peak compression, with muscles"),
             ("sigma_nm_min", "tab:blue", ":", "peak compression, no muscles (NM)")]
    for s, col, ls, label in style:
        ax.plot(t, co[s], color=col, ls=ls, lw=1.4, label=label)
    if "sigma_max" in mono:
        ax.plot(t, mono["sigma_max"], color="0.3", lw=0.8, ls="--", label="with muscles, monolithic loads")
        ax.plot(t, mono["sigma_min"], color="0.3", lw=0.8, ls="--")
    ax.axhline(0, color="0.6", lw=0.6)
    ax.set_title("Stance tibia (TibiaStress, reactions = chapter): largest tensile and compressive axial stress "
                 "over the 51 sections and four cortices")
    ax.set_ylabel("sigma_zeta (MPa)")
    ax.set_xlabel("time from 14 % of the gait cycle (s)")
    ax.legend(fontsize=8, ncol=3, loc="best")
    ax.grid(alpha=0.3)
    jmax = max(diff[j] for j in JOINTS)
    fmax = max(diff[m] for m in MUSCLES)
    fig.suptitle(f"Gait co-simulation: GaitSkeleton + 10 Musculotendon FMUs + TibiaStress, Gauss-Seidel, h = {h * 1e3:g} ms, "
                 f"{excitation if isinstance(excitation, str) else f'all excitations {excitation:g}'}\nvs the monolithic GaitSkeleton (muscles inside): "
                 f"max |diff| {jmax:.2g} deg (joint angles), {fmax:.2g} (F_t/F0)", fontsize=11)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> int:
    ap = Parser(prog=PROG, description=__doc__.split("\n")[0])
    ap.add_argument("--out", type=Path, default=ROOT / "out", help="output directory (default: out/)")
    ap.add_argument("--t-end", type=positive, default=0.3, help="simulated time, s (default 0.3)")
    ap.add_argument("--step", type=positive, default=1e-3, help="communication step, s (default 0.001)")
    ap.add_argument("--excitation", type=unit, default=0.1, help="constant excitation of all ten muscles (default 0.1)")
    a = ap.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    co = cosimulate(a.t_end, a.step, a.excitation)
    t1 = time.perf_counter()
    mono = monolithic(a.t_end, a.step, a.excitation, stress=True)
    t2 = time.perf_counter()
    diff = differences(co, mono)
    write_csv(a.out / "gait_cosim.csv", co, mono)
    plot(a.out / "gait_cosim.png", co, mono, a.step, a.excitation, diff)
    jw = max(JOINTS, key=diff.get)
    mw = max(MUSCLES, key=diff.get)
    print(f"{PROG}: t = 0..{a.t_end:g} s, h = {a.step * 1e3:g} ms: max joint-angle difference co-sim vs monolithic "
          f"{diff[jw]:.3g} deg ({jw}); max F_t/F0 difference {diff[mw]:.3g} ({mw}); "
          f"co-sim {t1 - t0:.2f} s, monolithic {t2 - t1:.2f} s")
    print(f"{PROG}: tibia peak stress with muscles {co['sigma_max'].max():.1f} / {co['sigma_min'].min():.1f} MPa, "
          f"without (NM) {co['sigma_nm_max'].max():.1f} / {co['sigma_nm_min'].min():.1f} MPa (tension / compression)")
    print(f"{PROG}: wrote gait_cosim.png, gait_cosim.csv to {a.out}/")
    return 0


if __name__ == "__main__":
    run_main(main, PROG)
