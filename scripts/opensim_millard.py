#!/usr/bin/env python3
"""Millard et al. (2013) musculotendon benchmark in OpenSim 4.6 with Thelen2003Muscle.

A single musculotendon runs from the ground origin to the origin of a body that
slides along ground X on a SliderJoint whose coordinate is *prescribed*, so the
path length is exactly

    l_mt(t) = l0 cos(alpha0) + l_ts + 0.5 l0 sin(2 pi t),   0 <= t <= T (1 s)

Generic muscle: F0 = 1 N, l0 = 0.02 m, alpha0 = 30 deg, l_ts = 0.20 m,
vmax = 10 l0/s, elastic tendon (ignore_tendon_compliance = false).

Activation is held constant through Thelen's own first-order activation
dynamics: a PrescribedController supplies a Constant excitation u = a and the
activation state starts at default_activation = a.  Since da/dt = (u - a)/tau
is zero at u = a, activation stays at a for the whole run (checked: the CSV's
activation column is the muscle's activation state).  The alternative,
ignore_activation_dynamics = true, is rejected by OpenSim 4.6 at initSystem
("Thelen2003Muscle::ignore_activation_dynamics flag is not currently
implemented").  Thelen also clamps activation from below at minimum_activation
because its force-velocity inversion divides by activation, and 4.6 rejects
values below 0.01 ("Minimum activation cannot be less than 0.01"; min_control
must be >= it too), so a = 0 actually runs at a = 0.01: a small active force on
top of the passive one.

The fibre length starts from Model.equilibrateMuscles at t = 0.

Integration runs in communication steps of --step (1 ms): manager.integrate(t_k)
is called for every reporting time and only those calls are timed
(time.perf_counter), i.e. the same granularity as an FMU stepped at 1 ms.
Reading the outputs (realizeDynamics, getters) is outside the timed region.

Usage:
    .venv/bin/python scripts/opensim_millard.py --out out --activations 0,0.5,1 --step 0.001
Writes OUT/opensim_millard_thelen.csv with columns
    time,activation,l_mt,tendon_force,fibre_length,fibre_velocity
(SI units: s, -, m, N, m, m/s; fibre velocity positive when lengthening) and
prints one summary line per activation.

The runner is movesim.opensim_millard.run_millard(activation, ...) -> (dict of numpy arrays, wall seconds).
"""
from __future__ import annotations

import os
import sys

from movesim.cli import Parser as _Parser, activation_list as _activation_list, positive as _positive
from movesim.opensim_millard import run_millard, write_csv


def main(argv=None):
    ap = _Parser(prog="opensim_millard.py",
                 description="Millard 2013 benchmark, OpenSim Thelen2003Muscle, constant activation.")
    ap.add_argument("--out", default="out", help="output directory (created)")
    ap.add_argument("--activations", type=_activation_list,
                    default=[round(0.1 * i, 1) for i in range(11)],
                    help="comma-separated activations in [0,1] (default 0,0.1,...,1)")
    ap.add_argument("--step", type=_positive, default=1e-3, help="reporting interval [s] (default 0.001)")
    ap.add_argument("--t-end", type=_positive, default=1.0, help="end time [s] (default 1)")
    ap.add_argument("--accuracy", type=_positive, default=1e-7, help="integrator accuracy (default 1e-7)")
    ap.add_argument("--min-activation", type=_positive, default=0.01,
                    help="Thelen minimum_activation clamp (default and OpenSim's lower bound: 0.01)")
    a = ap.parse_args(argv)
    if a.step > a.t_end:
        ap.error("--step must not exceed --t-end")
    try:
        os.makedirs(a.out, exist_ok=True)
        import opensim  # noqa: F401  (fail early with a clear message)
        opensim.Logger.setLevelString("warn")
    except (OSError, ImportError) as e:
        sys.stderr.write(f"opensim_millard.py: error: {e}\n")
        return 1

    runs = []
    try:
        for act in a.activations:
            series, wall = run_millard(act, step=a.step, t_end=a.t_end, accuracy=a.accuracy,
                                       min_activation=a.min_activation)
            runs.append(series)
            f = series["tendon_force"]
            print(f"a={act:.2f} peak_force={f.max():.4f} N min_force={f.min():.4f} N "
                  f"F(t=0)={f[0]:.4f} N wall={wall * 1e3:.1f} ms", flush=True)
    except Exception as e:  # OpenSim raises RuntimeError with multi-line text
        msg = " ".join(str(e).split())
        sys.stderr.write(f"opensim_millard.py: error: {msg}\n")
        return 1
    path = os.path.join(a.out, "opensim_millard_thelen.csv")
    write_csv(path, runs)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
