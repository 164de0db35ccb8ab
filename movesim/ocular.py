"""Running the OcularPlant FMU and measuring its saccades (the velocity-threshold metrics and Inchingolo's main
sequence), for tests/test_ocular.py and scripts/saccade_figures.py."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import csv
import math

from movesim.slave import ROOT, Slave

NAME = "OcularPlant"
H = 1e-4  # communication step [s]
THRESHOLD = 30.0  # deg/s, the end of a saccade in the project's reference data (the landing is measured there)
# The main sequence's duration: onset to end at this fraction of the saccade's own peak velocity. Inchingolo's
# published durations cannot be 30 deg/s-threshold ones (see `main_sequence_duration`); which criterion he used is
# not in the project's material, so a relative one, 10 % of the peak, stands for "from onset to end".
RELATIVE_THRESHOLD = 0.10
REC = ("theta", "theta_dot", "F_t1", "F_t2", "a1", "a2", "l_m1", "l_m2", "n1_applied", "n2_applied")


@dataclass
class Run:
    t: np.ndarray
    y: dict  # name -> array over t
    used: dict  # calculated parameters and start outputs
    start: dict  # outputs after initialization

    @property
    def theta(self):
        return self.y["theta"]

    @property
    def vel(self):
        return self.y["theta_dot"]


START_OUTPUTS = ("theta", "theta_dot", "l_m1", "v_m1", "l_m2", "v_m2", "F_t1", "F_t2", "a1", "a2")
PARAMS = ("J_g", "B_g", "K_g", "F0", "M", "B_pm", "tau_act", "tau_deact", "primary_innervation",
          "onset", "antagonist_pulse", "burst_half_amplitude", "slide_fraction", "slide_tau")
USED = ("pulse_width_used", "pulse_height_used", "step1_used", "step2_used", "antagonist_pulse_used", "slide_used")

# The two fixation-tension sets of the same plant (biomech/src/ocular/params.rs): the default follows Collins et
# al. (1975) (11.3 gf at primary); "chapter" gives the chapter's initial state, 20 gt at primary.
TENSION_SETS = {
    "collins": {"primary_innervation": 0.06},
    "chapter": {"primary_innervation": 0.1246},
}


def run_fmu(t_end: float = 0.3, h: float = H, record=REC, **values) -> Run:
    """Initializes a fresh OcularPlant with `values`, steps it to t_end and records `record`."""
    s = Slave(NAME)
    try:
        s.init(**values)
        used = dict(zip(USED + PARAMS, s.get(*(USED + PARAMS))))
        start = dict(zip(START_OUTPUTS, s.get(*START_OUTPUTS)))
        vrs = [s.vr(k) for k in record]
        n = int(round(t_end / h))
        out = np.empty((n + 1, len(record)))
        out[0] = s.fmu.getReal(vrs)
        for i in range(1, n + 1):
            s.fmu.doStep(currentCommunicationPoint=(i - 1) * h, communicationStepSize=h)
            out[i] = s.fmu.getReal(vrs)
        return Run(np.arange(n + 1) * h, {k: out[:, j] for j, k in enumerate(record)}, used, start)
    finally:
        s.close()


def metrics(t, theta, vel, threshold=THRESHOLD):
    """Saccade metrics by the velocity threshold, crossings interpolated linearly between samples."""
    k = int(np.argmax(vel))
    if vel[k] < threshold:
        raise AssertionError(f"no saccade: peak velocity {vel[k]} deg/s")
    i = k
    while i > 0 and vel[i - 1] >= threshold:
        i -= 1
    j = k
    while j + 1 < len(vel) and vel[j + 1] >= threshold:
        j += 1
    if j + 1 >= len(vel):
        raise AssertionError("the saccade had not ended at the last sample")

    def cross(a, b):
        return t[a] + (t[b] - t[a]) * (threshold - vel[a]) / (vel[b] - vel[a])

    start = t[0] if i == 0 else cross(i - 1, i)
    end = cross(j, j + 1)
    return dict(start=start, end=end, duration=end - start, peak_velocity=float(vel[k]), peak_time=float(t[k]),
                max_excursion=float(theta.max()), final=float(theta[-1]))


def main_sequence_duration(t, theta, vel, fraction=RELATIVE_THRESHOLD):
    """The duration [s] compared with Inchingolo's main sequence: from onset to end at `fraction` of the peak velocity.

    Why not the 30 deg/s threshold: with his own peak velocity 1000 A/(18 + 1.2 A), his duration 1.38 A + 35.5 ms
    means peak x duration / A = 1.92 at 1 deg, 1.88 at 2, 1.64 at 10 and 1.37 at 40 deg, the peak-to-mean velocity
    ratio of a whole bell-shaped profile. Above 30 deg/s a 1 deg saccade can last at most 33 ms (it covers at least
    30 deg/s x the duration), not his 36.9 ms, and for bell-shaped profiles the time above a fixed threshold falls
    short by a fraction that grows as the amplitude shrinks (at 1 deg 30 deg/s is 58 % of his peak, at 40 deg 5 %).
    A threshold at a fixed fraction of the peak cuts the same part of the profile at every amplitude."""
    return metrics(t, theta, vel, threshold=fraction * float(np.max(vel)))["duration"]


def inchingolo(a):
    """Main sequence of Inchingolo et al. (1985): peak velocity [deg/s], duration [s] of an A-degree saccade."""
    a = np.asarray(a, dtype=float)
    return 1000 * a / (18 + 1.2 * a), (1.38 * a + 35.5) * 1e-3


def line_duration(a):
    """The second main sequence's duration [s]: the line usually drawn through normal subjects' saccades,
    2.2 A + 21 ms (commonly attributed to Carpenter 1988; not Bahill, Clark & Stark's own fit, whose numbers were not
    found in public material; data/main_sequence_published.csv)."""
    return (2.2 * np.asarray(a, dtype=float) + 21.0) * 1e-3


def published_main_sequences():
    """data/main_sequence_published.csv as {(name, quantity): (a, b)}."""
    with open(ROOT / "data" / "main_sequence_published.csv") as f:
        rows = csv.DictReader(line for line in f if not line.startswith("#"))
        return {(r["name"], r["quantity"]): (float(r["a"]), float(r["b"])) for r in rows}


def collins_band(theta):
    """Fixation tension band [g] of a rectus at gaze theta (its own frame, + into its field) from Collins et al. 1975
    (data/collins1975_fixation_tension.csv): the envelope of the parabolas T_min + c (theta - theta_min)^2 with the
    minimum T_min and its place theta_min inside the published ranges and T at extreme gaze inside its range."""
    with open(ROOT / "data" / "collins1975_fixation_tension.csv") as f:
        rows = {r["statement"]: r for r in csv.DictReader(line for line in f if not line.startswith("#"))}
    mn, ex = rows["minimum"], rows["extreme_gaze"]
    lo, hi = math.inf, -math.inf
    for t_min in np.linspace(float(mn["tension_low_g"]), float(mn["tension_high_g"]), 5):
        for th_min in np.linspace(float(mn["gaze_low_deg"]), float(mn["gaze_high_deg"]), 5):
            for t_ex in np.linspace(float(ex["tension_low_g"]), float(ex["tension_high_g"]), 5):
                c = (t_ex - t_min) / (float(ex["gaze_deg"]) - th_min) ** 2
                t = t_min + c * (theta - th_min) ** 2
                lo, hi = min(lo, t), max(hi, t)
    return lo, hi
