"""The project's Python master (movesim.master, docs/master.md) on the gait system's SSP package: what it records,
that the package and the in-memory system are the same run, Gauss-Seidel and Jacobi against the monolithic model
and against libcosim, the command line, and bad packages and failing FMUs."""

from __future__ import annotations

import csv
import json
import math
import re
import subprocess
import sys
import zipfile

import numpy as np
import pytest
from lxml import etree

from support import ROOT, Slave

from movesim import master, ssp
from movesim.gait import cosim
from movesim.gait.names import JOINTS, MUSCLES

T = 0.1
H = 1e-3


@pytest.fixture(scope="module")
def runs(gait_ssp):
    return {s: master.run(gait_ssp, H, stop=T, scheme=s, input_order=0) for s in master.SCHEMES}


@pytest.fixture(scope="module")
def mono():
    return {h: cosim.monolithic(T, h, 0.1) for h in (2e-3, 1e-3, 5e-4)}


def ssd_of(package):
    with zipfile.ZipFile(package) as z:
        return etree.fromstring(z.read("SystemStructure.ssd"))


def test_records_every_output_connector_in_element_order(gait_ssp, runs):
    root = ssd_of(gait_ssp)
    want = ["time"]
    for c in root.iter(ssp.ssd("Component")):
        want += [f"{c.get('name')}.{k.get('name')}" for k in c.iter(ssp.ssd("Connector")) if k.get("kind") == "output"]
    res = runs["gauss-seidel"]
    assert res.names == want
    assert len(res) == round(T / H) + 1
    assert np.array_equal(res["time"], np.arange(len(res)) * H)
    assert np.all(np.isfinite(res.rows))
    assert np.degrees(np.ptp(res["skeleton.knee_flexion_st"])) > 5.0  # it moved


def test_the_package_and_the_in_memory_system_are_the_same_run(runs):
    """movesim.gait.cosim builds the same .ssd in memory (with the same default excitation) and runs it on the FMUs
    of target/fmu; the package carries copies of them: the results are identical to the bit."""
    co = cosim.cosimulate(T, H, 0.1, stress=True, input_order=0)
    res = runs["gauss-seidel"]
    for j in JOINTS:
        assert np.array_equal(co[j], res[f"skeleton.{j}"]), j
    columns = ssp.stress_columns()
    assert sorted(columns) == ["tibia_contact.sigma_max", "tibia_contact.sigma_min", "tibia_net.sigma_max",
                               "tibia_net.sigma_min"]
    for col, key in columns.items():
        assert np.array_equal(co[key], res[col]), col
    f0 = ssp.skeleton_values()
    for m in MUSCLES:
        assert np.array_equal(co[f"F_t_norm_{m}"], res[f"{m}.F_t"] / f0[f"F0_{m}"]), m


def angle_error(res, mono, every: int = 1) -> float:
    """Largest joint-angle difference (deg) from the monolithic run on its grid."""
    return max(math.degrees(np.abs(res[f"skeleton.{j}"][::every] - mono[j]).max()) for j in JOINTS)


def test_both_schemes_converge_to_the_monolithic_model(gait_ssp, runs, mono):
    """First-order coupling (values only): halving h about halves the joint-angle error of either scheme. Measured
    over 0.1 s (h = 2, 1, 0.5 ms, largest joint-angle error, the swing ankle): Gauss-Seidel 1.80, 1.06, 0.57 deg
    (ratios 0.59, 0.54); Jacobi 3.87, 1.50, 0.68 deg (0.39, 0.45: not yet in the asymptotic range at 2 ms).
    Gauss-Seidel, whose skeleton sees the muscles' forces of the step's end, is the more accurate at every h."""
    err = {}
    for s in master.SCHEMES:
        e = {}
        for h, every in ((2e-3, 1), (1e-3, 1), (5e-4, 2)):
            res = runs[s] if h == H else master.run(gait_ssp, h, stop=T, scheme=s, input_order=0)
            e[h] = angle_error(res, mono[2e-3 if h == 2e-3 else 1e-3], 1 if h == 2e-3 else every)
        err[s] = e
        print(f"\n{s}: " + ", ".join(f"h = {h * 1e3:g} ms {v:.3f} deg" for h, v in e.items()), end="")
        assert 0.3 < e[1e-3] / e[2e-3] < 0.65 and 0.35 < e[5e-4] / e[1e-3] < 0.65, e
    for h in err["jacobi"]:
        assert err["gauss-seidel"][h] < 0.85 * err["jacobi"][h], h


def test_input_order_1_is_second_order(gait_ssp, mono):
    """Gauss-Seidel with input order 1 (docs/master.md): the muscles get the skeleton's path with its derivatives
    (extrapolated from t_n), the skeleton the muscles' forces as the secant from t_n to t_n+1. Measured over 0.1 s
    (h = 2, 1, 0.5 ms): 0.084, 0.0175, 0.0039 deg (ratios 0.21, 0.22), against 1.80, 1.06, 0.57 deg with values
    only."""
    e = {}
    for h, every in ((2e-3, 1), (1e-3, 1), (5e-4, 2)):
        res = master.run(gait_ssp, h, stop=T, input_order=1)
        e[h] = angle_error(res, mono[2e-3 if h == 2e-3 else 1e-3], every)
    print("\ninput order 1: " + ", ".join(f"h = {h * 1e3:g} ms {v:.3g} deg" for h, v in e.items()), end="")
    assert 0.15 < e[1e-3] / e[2e-3] < 0.35 and 0.15 < e[5e-4] / e[1e-3] < 0.35, e
    order0 = angle_error(master.run(gait_ssp, H, stop=T, input_order=0), mono[1e-3])
    assert e[1e-3] < order0 / 20


LIBCOSIM = """
import json, sys
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimObserver import CosimObserver
log_output_level(CosimLogLevel.ERROR)
ex = CosimExecution.from_ssp_file(ssp_path=sys.argv[1], step_size=int(sys.argv[2]))
obs = CosimObserver.create_time_series(buffer_size=int(sys.argv[3]) + 10)
ex.add_observer(observer=obs)
index = {i.name.decode(): i.index for i in ex.slave_infos()}
names = sys.argv[4].split(",")
vr = {v.name.decode(): v.reference for v in ex.slave_variables(index["skeleton"])}
for n in names:
    obs.start_time_series(index["skeleton"], value_reference=vr[n], variable_type=CosimVariableType.REAL)
ok = ex.step(step_count=int(sys.argv[3]))
out = {}
for n in names:
    times_ns, steps, values = obs.time_series_real_samples(index["skeleton"], value_reference=vr[n], from_step=0,
                                                           sample_count=int(sys.argv[3]) + 1)
    out[n] = {"time_ns": list(times_ns), "value": list(values)}
print("result", json.dumps({"ok": ok, "series": out}), flush=True)
"""


def test_libcosim_runs_the_package_as_our_jacobi_master_does(gait_ssp, runs):
    """libcosim's fixed-step algorithm is Jacobi (every slave steps on the values of the step's start), so it must
    follow our Jacobi master, not only the monolithic model. Measured over 100 ms at 1 ms: the joint angles of the
    two agree to 4e-13 deg, rounding (libcosim initialises its own way, reading outputs in initialization mode,
    and ends in the same state); our Gauss-Seidel master differs from both by 2.6 deg."""
    n = round(T / H)
    r = subprocess.run([sys.executable, "-c", LIBCOSIM, str(gait_ssp), str(round(H * 1e9)), str(n), ",".join(JOINTS)],
                       capture_output=True, text=True, timeout=180)
    assert r.returncode == 0, r.stderr[-2000:]
    res = json.loads(next(line for line in r.stdout.splitlines() if line.startswith("result "))[7:])
    assert res["ok"]
    ja, gs = runs["jacobi"], runs["gauss-seidel"]
    dev_j = dev_gs = 0.0
    for j in JOINTS:
        s = res["series"][j]
        steps, v = np.round(np.array(s["time_ns"]) / (H * 1e9)).astype(int), np.array(s["value"])
        # libcosimpy's sample trimming drops the last sample: points 0 .. n-1 come back
        assert np.array_equal(steps, np.arange(n)) and np.all(np.isfinite(v)), j
        ours = ja[f"skeleton.{j}"][steps]
        dev_j = max(dev_j, math.degrees(np.abs(v - ours).max()))
        dev_gs = max(dev_gs, math.degrees(np.abs(v - gs[f"skeleton.{j}"][steps]).max()))
    print(f"\nlibcosim vs our Jacobi master: {dev_j:.2g} deg; vs our Gauss-Seidel: {dev_gs:.3f} deg", end="")
    assert dev_j < LIBCOSIM_VS_JACOBI_DEG
    assert dev_gs > 4 * dev_j  # the comparison can tell the schemes apart


LIBCOSIM_VS_JACOBI_DEG = 1e-9


# the command line -------------------------------------------------------------------------------------------------
def cli(*args, timeout=180):
    return subprocess.run([sys.executable, "-m", "movesim.master", *map(str, args)], capture_output=True, text=True,
                          timeout=timeout, cwd=ROOT)


def test_command_line_writes_the_csv(gait_ssp, tmp_path, runs):
    out = tmp_path / "x.csv"
    r = cli("run", gait_ssp, "--stop", T, "--step", H, "--input-order", 0, "--out", out)
    assert r.returncode == 0, r.stderr
    assert "100 steps" in r.stdout and str(out) in r.stdout
    with open(out) as f:
        rows = list(csv.reader(f))
    assert rows[0] == runs["gauss-seidel"].names
    got = np.array([[float(x) for x in row] for row in rows[1:]])
    assert np.array_equal(got, runs["gauss-seidel"].rows)  # written exactly (shortest round-trip form)


def test_a_failing_fmu_stops_the_run_with_who_what_when_and_keeps_the_rows(gait_ssp, tmp_path):
    """At h = 20 ms the first-order coupling overstretches the swing dorsiflexors' tendon in the third step (the
    FMU discards: tendon strain above the rupture strain). The run stops there and writes t = 0, 20, 40 ms."""
    out = tmp_path / "fail.csv"
    r = cli("run", gait_ssp, "--stop", 0.2, "--step", 0.02, "--input-order", 0, "--out", out)
    assert r.returncode == 1
    err = r.stderr.strip()
    assert len(err.splitlines()) == 1, err
    assert "component 'sw_dorsiflexors'" in err and "fmi2DoStep" in err and "t = 0.04 s" in err
    assert "fmi2Discard" in err and "rupture strain" in err and "3 rows written" in err
    with open(out) as f:
        rows = list(csv.reader(f))
    assert [float(r[0]) for r in rows[1:]] == [0.0, 0.02, 0.04]

    with pytest.raises(master.RunFailed) as e:
        master.run(gait_ssp, 0.02, stop=0.2, input_order=0)
    assert e.value.component == "sw_dorsiflexors" and e.value.function == "fmi2DoStep" and e.value.time == 0.04
    assert len(e.value.rows) == 3 and np.all(np.isfinite(e.value.rows.rows))


def test_a_refused_input_stops_the_run(gait_ssp):
    """An excitation out of [0, 1] from the caller's inputs at t = 30 ms: the muscle FMU refuses fmi2SetReal."""
    def inputs(t):
        return {("st_soleus", "u"): 0.1 if t < 0.0295 else 1.5}

    with pytest.raises(master.RunFailed) as e:
        master.run(gait_ssp, H, stop=0.05, inputs=inputs)
    assert e.value.component == "st_soleus" and e.value.function == "fmi2SetReal"
    assert e.value.time == pytest.approx(0.03) and len(e.value.rows) == 31
    assert "u" in str(e.value)


@pytest.mark.parametrize("args, message", [
    (("--stop", 0.0105, "--step", 0.001), "not a whole number of steps"),
    (("--stop", 0.01, "--step", -1), "positive"),
    (("--stop", 0.01, "--step", 0.001, "--scheme", "newton"), "invalid choice"),
])
def test_command_line_refuses_bad_arguments(gait_ssp, tmp_path, args, message):
    r = cli("run", gait_ssp, *args, "--out", tmp_path / "x.csv")
    assert r.returncode != 0 and message in r.stderr, r.stderr
    assert not (tmp_path / "x.csv").exists()


# bad packages: a clear error naming the element, and no FMU instantiated ---------------------------------------
def edit(text: str, old: str, new: str, count: int = 1) -> str:
    assert text.count(old) >= count, old
    return text.replace(old, new, count)


def dup_connection(text: str) -> str:
    extra = ('<ssd:Connection startElement="skeleton" startConnector="l_mt_st_gastrocnemius" endElement="st_soleus" '
             'endConnector="l_mt"/>')
    return edit(text, "</ssd:Connections>", extra + "</ssd:Connections>")


BROKEN = {
    "missing FMU": (lambda t: edit(t, 'name="st_vasti" type="application/x-fmu-sharedlibrary" source="resources/Musculotendon.fmu"',
                                   'name="st_vasti" type="application/x-fmu-sharedlibrary" source="resources/Nope.fmu"'),
                    "component 'st_vasti': its FMU resources/Nope.fmu is not in the package"),
    "unknown component": (lambda t: edit(t, 'startElement="st_soleus"', 'startElement="st_solues"'),
                          "there is no component 'st_solues'"),
    "unknown variable": (lambda t: edit(t, '<ssd:Connector name="sigma_max"', '<ssd:Connector name="sigma_maxx"'),
                         "component 'tibia_contact': connector 'sigma_maxx': resources/TibiaStress.fmu has no variable 'sigma_maxx'"),
    "unknown connector": (lambda t: edit(t, 'endElement="st_soleus" endConnector="v_mt"', 'endElement="st_soleus" endConnector="vmt"'),
                          "component 'st_soleus' has no connector 'vmt'"),
    "causality": (lambda t: edit(t, '<ssd:Connector name="F_t_st_soleus" kind="input">', '<ssd:Connector name="F_t_st_soleus" kind="output">'),
                  "component 'skeleton': connector 'F_t_st_soleus': kind 'output' but the FMU's variable has causality 'input'"),
    "unit": (lambda t: edit(t, 'startConnector="v_mt_st_soleus" endElement="st_soleus" endConnector="v_mt"',
                            'startConnector="v_mt_st_soleus" endElement="st_soleus" endConnector="l_mt"'),
             "connection skeleton.v_mt_st_soleus -> st_soleus.l_mt: joins unit 'm/s' to unit 'm'"),
    "duplicated input": (dup_connection, "input st_soleus.l_mt is already fed by connection skeleton.l_mt_st_soleus"),
    "unknown parameter": (lambda t: edit(t, '<ssv:Parameter name="alpha0">', '<ssv:Parameter name="alpha_0">'),
                          "parameter 'alpha_0': resources/Musculotendon.fmu has no variable 'alpha_0'"),
    "calculated parameter": (lambda t: edit(t, '<ssv:Parameter name="muscles">',
                                            '<ssv:Parameter name="F0_st_soleus"><ssv:Real value="1.0"/></ssv:Parameter>'
                                            '<ssv:Parameter name="muscles">'),
                             "component 'skeleton': parameter 'F0_st_soleus': the variable is a fixed calculatedParameter"),
    "parameter type": (lambda t: re.sub(r'(<ssv:Parameter name="reactions">\s*)<ssv:Integer', r"\1<ssv:Real", t),
                       "component 'tibia_contact': parameter 'reactions': a Real value for a Integer variable"),
    "not XML": (lambda t: t[:200], "is not well-formed XML"),
}


@pytest.mark.parametrize("case", sorted(BROKEN))
def test_a_bad_package_is_refused_before_any_fmu_is_instantiated(gait_ssp, tmp_path, monkeypatch, case):
    mutate, message = BROKEN[case]
    with zipfile.ZipFile(gait_ssp) as z:
        members = {n: z.read(n) for n in z.namelist()}
    text = mutate(members["SystemStructure.ssd"].decode())
    bad = tmp_path / "bad.ssp"
    with zipfile.ZipFile(bad, "w") as z:
        for n, data in members.items():
            z.writestr(n, text.encode() if n == "SystemStructure.ssd" else data)

    from fmpy.fmi2 import FMU2Slave

    def no_instance(*a, **k):
        raise AssertionError("an FMU was instantiated")

    monkeypatch.setattr(FMU2Slave, "instantiate", no_instance)
    with pytest.raises(master.SspError) as e:
        master.run(bad, H, stop=0.01)
    assert message in str(e.value)
    r = cli("run", bad, "--stop", 0.01, "--step", H, "--out", tmp_path / "x.csv", timeout=60)
    assert r.returncode == 1 and len(r.stderr.strip().splitlines()) == 1 and message in r.stderr, r.stderr


def test_the_monolithic_system_is_the_skeletons_own_run():
    """cosim.monolithic on the master (a one-component system) against the FMU stepped by hand with the master's calls:
    the excitations bound before initialization and set again at every communication point (the FMU restarts its
    integrator when an input is set, so leaving them alone would be another, equally valid, run)."""
    res = cosim.monolithic(0.02, H, 0.1)
    s = Slave("GaitSkeleton", "by-hand")
    try:
        s.init(stop=0.02, muscles="internal", **{f"u_{m}": 0.1 for m in MUSCLES})
        q = [s.get(*JOINTS)]
        times = np.arange(21) * H  # the master's grid: t_n = t0 + n h, steps t_n+1 - t_n (docs/master.md)
        for k in range(20):
            s.set(**{f"u_{m}": 0.1 for m in MUSCLES})
            s.t = float(times[k])
            s.step(float(times[k + 1] - times[k]))
            q.append(s.get(*JOINTS))
    finally:
        s.close()
    q = np.array(q)
    for k, j in enumerate(JOINTS):
        assert np.array_equal(res[j], q[:, k]), j


# FMPy's simulate_ssp (fmpy 0.3.32) -----------------------------------------------------------------------------------
def test_fmpy_simulate_ssp_cannot_run_the_system(gait_ssp, tmp_path, monkeypatch):
    """What FMPy's simulate_ssp lacks, measured (README, "The gait system as SSP"). Within its documented interface
    (the .ssp, start/stop/step, a ParameterSet of "component.variable" start values):
    1. an input connector without a connection (our muscles' bound excitation u) stops it before anything runs:
       its get_connections() raises UnboundLocalError;
    2. without such connectors, and with every binding of the .ssd given as its ParameterSet, it sets every input
       from its connector's value before each step, and starts every connector at 0.0: the first step feeds each
       muscle l_mt = 0 m, which the FMU discards (no geometry). There is no argument for connectors' start values.
    If a later FMPy runs the system, this test fails and the README's statement must change."""
    import tempfile

    from fmpy.ssp import ssd as fssd
    from fmpy.ssp.simulation import simulate_ssp

    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))  # FMPy leaves its extractions behind when it fails
    with pytest.raises(UnboundLocalError):
        simulate_ssp(str(gait_ssp), stop_time=0.01, step_size=H)

    with zipfile.ZipFile(gait_ssp) as z:
        members = {n: z.read(n) for n in z.namelist()}
    text = members["SystemStructure.ssd"].decode()
    text = re.sub(r'<ssd:Connector name="u" kind="input">\s*<ssc:Real unit="1"/>\s*</ssd:Connector>', "", text)
    assert 'name="u" kind="input"' not in text
    no_u = tmp_path / "no-u.ssp"
    with zipfile.ZipFile(no_u, "w") as z:
        for n, data in members.items():
            z.writestr(n, text.encode() if n == "SystemStructure.ssd" else data)
    with master.open_package(gait_ssp) as system:
        params = [fssd.Parameter(name=f"{c.name}.{n}", type=t, value=v) for c in system.components
                  for n, t, v in c.parameters]
    from fmpy.fmi1 import FMICallException

    with pytest.raises(FMICallException) as e:
        simulate_ssp(str(no_u), stop_time=0.01, step_size=H, parameter_set=fssd.ParameterSet(parameters=params))
    assert "fmi2DoStep" in str(e.value) and e.value.status == 2  # discard: l_mt = 0 m
