"""The Rust master (crate ssp-master, docs/master.md) on the gait system's SSP package: the CSV it writes, Gauss-Seidel
and Jacobi against the monolithic GaitSkeleton, the same file as the Python master (movesim.master) byte for byte,
input derivatives where the FMUs declare them, bad packages refused with one line naming the element, and a run that
fails mid-way keeping its rows.

The binary: $SSP_MASTER_BIN if set, else target/release/ssp-master (scripts/test.sh builds it), built here if
missing; the tests skip only when it is missing and cannot be built. The package is the session's gait_ssp
(tests/conftest.py: what scripts/make_ssp.py writes, from the FMUs in target/fmu), not a target/ssp/Gait.ssp that
may be older than the FMUs.
"""

from __future__ import annotations

import csv
import math
import os
import re
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest
from lxml import etree

from support import ROOT, Slave

from movesim import master
from movesim.gait.names import JOINTS, MUSCLES

T = 0.1
H = 1e-3
SSD = "SystemStructure.ssd"
NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}

# Largest |joint angle - monolithic| over the 101 points of 0.1 s at 1 ms, measured here (both masters give the same
# bits): input order 0, Gauss-Seidel 1.06 deg (swing ankle; 0.47 deg at t = 0.1 s), Jacobi 1.50 deg; input order 1
# (slopes on the 30 connections into GaitSkeleton and the Musculotendons), Gauss-Seidel 0.017 deg, Jacobi 0.080 deg.
# The skeleton moves by up to 37 deg meanwhile, and two muscles' forces crossed in the .ssd give 12 deg
# (tests/test_ssp.py). Before docs/master.md anchored a Gauss-Seidel slope at the step's start, handing the skeleton
# the muscles' F_t at t_n+1 with their output derivative gave 2.28 deg.
DEV_DEG = {("gauss-seidel", 0): 1.5, ("jacobi", 0): 2.0, ("gauss-seidel", 1): 0.1, ("jacobi", 1): 0.3}
RUNS = sorted(DEV_DEG)


def _binary() -> Path:
    env = os.environ.get("SSP_MASTER_BIN")
    if env:
        exe = Path(env)
        assert exe.is_file(), f"SSP_MASTER_BIN={env} is not a file"
        return exe
    exe = ROOT / "target" / "release" / "ssp-master"
    sources = [*(ROOT / "ssp-master").rglob("*.rs"), ROOT / "ssp-master" / "Cargo.toml"]
    if not exe.is_file() or exe.stat().st_mtime < max(p.stat().st_mtime for p in sources):
        # missing, or older than its sources (a run of pytest without scripts/test.sh's build)
        r = subprocess.run(["cargo", "build", "--release", "--quiet", "-p", "ssp-master"], cwd=ROOT,
                           capture_output=True, text=True, timeout=1800)
        if not exe.is_file():
            last = (r.stderr.strip().splitlines() or ["(no output)"])[-1]
            pytest.fail(f"{exe} is missing and `cargo build --release -p ssp-master` failed: {last}")
    return exe


@pytest.fixture(scope="module")
def exe() -> Path:
    return _binary()


def rust(exe: Path, *args, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True, timeout=timeout)


def read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(x) for x in r] for r in rows[1:]]).reshape(len(rows) - 1, len(rows[0]))


def output_columns(package: Path) -> list[str]:
    """docs/master.md: `<component>.<connector>` of every output connector, element order, connector order."""
    with zipfile.ZipFile(package) as z:
        root = etree.fromstring(z.read(SSD))
    return [f"{c.get('name')}.{k.get('name')}"
            for c in root.iterfind("ssd:System/ssd:Elements/ssd:Component", NS)
            for k in c.iterfind("ssd:Connectors/ssd:Connector", NS) if k.get("kind") == "output"]


def repack(package: Path, out: Path, edit) -> Path:
    """A copy of `package` whose .ssd text is edit(text)."""
    with zipfile.ZipFile(package) as z:
        members = {n: z.read(n) for n in z.namelist()}
    with zipfile.ZipFile(out, "w") as z:
        for n, data in members.items():
            z.writestr(n, edit(data.decode()).encode() if n == SSD else data)
    return out


@pytest.fixture(scope="module")
def runs(exe, gait_ssp, tmp_path_factory):
    """Both schemes, both input orders, over 0.1 s at 1 ms: {(scheme, order): (completed process, csv path)}.
    Input order 1 is the default: no --input-order."""
    d = tmp_path_factory.mktemp("rust-master")
    out = {}
    for scheme, order in RUNS:
        csv_path = d / f"{scheme}-{order}.csv"
        order_args = ["--input-order", order] if order == 0 else []
        out[scheme, order] = (rust(exe, "run", gait_ssp, "--stop", T, "--step", H, "--scheme", scheme, *order_args,
                                   "--out", csv_path), csv_path)
    return out


@pytest.fixture(scope="module")
def monolithic():
    """GaitSkeleton with the ten muscles inside, the same constant excitation, stepped by hand: the joint angles at
    every communication point."""
    mono = Slave("GaitSkeleton", "monolithic")
    try:
        mono.init(stop=T, muscles="internal", **{f"u_{m}": 0.1 for m in MUSCLES})
        rows = [mono.get(*JOINTS)]
        for _ in range(round(T / H)):
            mono.step(H)
            rows.append(mono.get(*JOINTS))
        return np.array(rows)
    finally:
        mono.close()


def test_the_csv_is_what_the_spec_says(runs, gait_ssp):
    r, path = runs["gauss-seidel", 1]
    assert r.returncode == 0, r.stderr
    summary = r.stdout.strip()
    assert len(summary.splitlines()) == 1 and "100 steps" in summary and "stepping loop" in summary, summary
    assert r.stderr == ""
    names, rows = read_csv(path)
    assert names == ["time", *output_columns(gait_ssp)]
    assert len(names) > 1 + 2 * len(MUSCLES) and len(set(names)) == len(names)
    assert rows.shape == (101, len(names))
    assert np.all(np.isfinite(rows))
    assert np.array_equal(rows[:, 0], np.arange(101) * H)  # t_n = t0 + n h, written exactly
    assert path.read_bytes().count(b"\r\n") == 102  # header and rows, as Python's csv module ends lines
    moved = {j: math.degrees(abs(rows[-1, names.index(f"skeleton.{j}")] - rows[0, names.index(f"skeleton.{j}")]))
             for j in JOINTS}
    assert max(moved.values()) > 10.0, moved
    assert all(rows[:, names.index(f"{m}.F_t")].min() > 0.0 for m in MUSCLES)


@pytest.mark.parametrize("scheme, order", RUNS)
def test_both_schemes_follow_the_monolithic_model(runs, monolithic, scheme, order):
    r, path = runs[scheme, order]
    assert r.returncode == 0, r.stderr
    names, rows = read_csv(path)
    co = np.column_stack([rows[:, names.index(f"skeleton.{j}")] for j in JOINTS])
    dev = np.degrees(np.abs(co - monolithic)).max(axis=0)
    passed = re.search(r"derivatives on (\d+) connections", r.stdout)
    print(f"\nssp-master {scheme}, input order {order} ({passed.group(1) if passed else 'no'} derivatives) vs "
          f"monolithic over {T:g} s at {H * 1e3:g} ms: largest |d angle| "
          + ", ".join(f"{j} {d:.3f}" for j, d in zip(JOINTS, dev)) + " deg")
    assert dev.max() <= DEV_DEG[scheme, order]
    assert dev.max() > 1e-6  # a co-simulation, not the monolithic run


def test_gauss_seidel_and_jacobi_differ(runs):
    (_, a), (_, b) = runs["gauss-seidel", 1], runs["jacobi", 1]
    assert read_csv(a)[0] == read_csv(b)[0] and not np.array_equal(read_csv(a)[1], read_csv(b)[1])


@pytest.mark.parametrize("scheme, order", RUNS)
def test_the_same_file_as_the_python_master(runs, gait_ssp, tmp_path, scheme, order):
    """Same algorithm, same FMI calls in the same order: the same bits (docs/master.md)."""
    py = tmp_path / "python.csv"
    master.run(gait_ssp, H, stop=T, scheme=scheme, input_order=order).write_csv(py)
    assert runs[scheme, order][1].read_bytes() == py.read_bytes()


CHAIN = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="Chain">
  <ssd:System name="Chain">
    <ssd:Elements>
      <ssd:Component name="a" source="resources/Musculotendon.fmu">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"><ssc:Real unit="1"/></ssd:Connector>
          <ssd:Connector name="a" kind="output"><ssc:Real unit="1"/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
          <ssv:ParameterSet version="1.0" name="a"><ssv:Parameters>
            <ssv:Parameter name="u"><ssv:Real value="0.8"/></ssv:Parameter>
          </ssv:Parameters></ssv:ParameterSet>
        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="b" source="resources/Musculotendon.fmu">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"><ssc:Real unit="1"/></ssd:Connector>
          <ssd:Connector name="a" kind="output"><ssc:Real unit="1"/></ssd:Connector>
          <ssd:Connector name="F_t" kind="output"><ssc:Real unit="N"/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="a" startConnector="a" endElement="b" endConnector="u"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0.0" stopTime="0.2"/>
</ssd:SystemStructureDescription>
"""


def test_input_derivatives_pass_where_both_fmus_declare_them(exe, gait_ssp, tmp_path):
    """Two muscles, one's activation the other's excitation: the Musculotendon is both a source with output
    derivatives and an end that interpolates, so with input order 1 the derivative goes along (the gait system has
    no such pair until GaitSkeleton declares them too). Both masters again write the same bytes."""
    with zipfile.ZipFile(gait_ssp) as z:
        fmu = z.read("resources/Musculotendon.fmu")
    pkg = tmp_path / "chain.ssp"
    with zipfile.ZipFile(pkg, "w") as z:
        z.writestr(SSD, CHAIN)
        z.writestr("resources/Musculotendon.fmu", fmu)
    (tmp_path / "m.fmu").write_bytes(fmu)
    with zipfile.ZipFile(tmp_path / "m.fmu") as z:
        cs = etree.fromstring(z.read("modelDescription.xml")).find("CoSimulation")
    capable = int(cs.get("maxOutputDerivativeOrder", "0")) >= 1 and cs.get("canInterpolateInputs") == "true"
    out = {}
    for order in (0, 1):
        out[order] = tmp_path / f"rust{order}.csv"
        r = rust(exe, "run", pkg, "--step", 0.01, "--input-order", order, "--out", out[order])
        assert r.returncode == 0, r.stderr
        assert ("derivatives on 1 connections" in r.stdout) == (order == 1 and capable), r.stdout
        py = tmp_path / f"python{order}.csv"
        master.run(pkg, 0.01, input_order=order).write_csv(py)
        assert out[order].read_bytes() == py.read_bytes(), order
    assert (out[0].read_bytes() != out[1].read_bytes()) == capable


# bad packages: one line naming the element, exit code 1, nothing instantiated (no CSV) ----------------------------
def within(component: str, old: str, new: str):
    """An edit of the first `old` inside the ssd:Component named `component`."""
    def edit(text: str) -> str:
        a = text.index(f'<ssd:Component name="{component}"')
        b = text.index("</ssd:Component>", a)
        assert old in text[a:b], (component, old)
        return text[:a] + text[a:b].replace(old, new, 1) + text[b:]
    return edit


def replace(old: str, new: str):
    def edit(text: str) -> str:
        assert old in text, old
        return text.replace(old, new, 1)
    return edit


def duplicate(line: str):
    def edit(text: str) -> str:
        assert line in text, line
        return text.replace(line, line + "\n      " + line, 1)
    return edit


FEED = '<ssd:Connection startElement="st_soleus" startConnector="F_t" endElement="skeleton" endConnector="F_t_st_soleus"/>'
BROKEN = {
    "missing FMU": (within("tibia_net", 'source="resources/TibiaStress.fmu"', 'source="resources/Tibia.fmu"'),
                    'component "tibia_net": source "resources/Tibia.fmu": not in the package'),
    "unknown variable": (within("st_vasti", '<ssd:Connector name="F_t" kind="output">', '<ssd:Connector name="F_tendon" kind="output">'),
                         'connector "st_vasti"."F_tendon": the FMU Musculotendon has no variable "F_tendon"'),
    "unknown component": (replace('startElement="sw_vasti"', 'startElement="sw_vastus"'),
                          'connection sw_vastus.F_t -> skeleton.F_t_sw_vasti: no component named "sw_vastus"'),
    "unknown connector": (replace('endElement="st_soleus" endConnector="v_mt"', 'endElement="st_soleus" endConnector="vmt"'),
                          'connection skeleton.v_mt_st_soleus -> st_soleus.vmt: the component "st_soleus" has no connector "vmt"'),
    "causality": (within("skeleton", '<ssd:Connector name="F_t_st_soleus" kind="input">', '<ssd:Connector name="F_t_st_soleus" kind="output">'),
                  'connector "skeleton"."F_t_st_soleus": kind "output", but the variable\'s causality is "input"'),
    "crossed unit": (replace('startConnector="v_mt_st_soleus" endElement="st_soleus" endConnector="v_mt"',
                             'startConnector="v_mt_st_soleus" endElement="st_soleus" endConnector="l_mt"'),
                     'connection skeleton.v_mt_st_soleus -> st_soleus.l_mt: unit "m/s" to unit "m"'),
    "duplicated input": (duplicate(FEED), "connection st_soleus.F_t -> skeleton.F_t_st_soleus: the input skeleton.F_t_st_soleus "
                                          "is already the end of st_soleus.F_t -> skeleton.F_t_st_soleus"),
    "parameter type": (lambda t: re.sub(r'(<ssv:Parameter name="muscles">\s*)<ssv:Integer', r"\1<ssv:Real", t),
                       'parameter "skeleton"."muscles": a Real value for a Integer variable'),
    "parameter unit": (within("st_soleus", 'value="0.05" unit="m"', 'value="0.05" unit="mm"'),
                       'parameter "st_soleus"."l0": value in unit "mm", but the variable\'s unit is "m"'),
    "parameter file": (within("tibia_contact", "<ssd:ParameterBinding>", '<ssd:ParameterBinding source="tibia.ssv">'),
                       'component "tibia_contact": parameter binding with source "tibia.ssv": only inline values are '
                       'supported'),
}


@pytest.mark.parametrize("case", sorted(BROKEN))
def test_a_bad_package_is_refused_with_one_line_naming_the_element(exe, gait_ssp, tmp_path, case):
    edit, message = BROKEN[case]
    bad = repack(gait_ssp, tmp_path / "bad.ssp", edit)
    out = tmp_path / "x.csv"
    r = rust(exe, "run", bad, "--stop", 0.01, "--step", H, "--out", out)
    assert r.returncode == 1, r.stderr
    err = r.stderr.strip()
    assert len(err.splitlines()) == 1 and err.startswith("ssp-master: error: ") and message in err, err
    assert not out.exists()  # refused before the CSV, and before any FMU is instantiated
    c = rust(exe, "check", bad)
    assert c.returncode == 1 and message in c.stderr


def test_the_package_checks_as_valid(exe, gait_ssp):
    r = rust(exe, "check", gait_ssp)
    assert r.returncode == 0, r.stderr
    assert re.search(r"13 components, 90 connections, \d+ bound values", r.stdout), r.stdout


@pytest.mark.parametrize("args, message", [
    (("--stop", T, "--out", "x.csv"), "--step is required"),
    (("--stop", 0.0105, "--step", H, "--out", "x.csv"), "not a whole number of steps"),
    (("--stop", T, "--step", -1e-3, "--out", "x.csv"), "--step must be positive"),
    (("--stop", T, "--step", H, "--scheme", "newton", "--out", "x.csv"), "--scheme must be gauss-seidel or jacobi"),
    (("--stop", T, "--step", H, "--input-order", "2", "--out", "x.csv"), "--input-order must be 0 or 1"),
    (("--step", H, "--stop", T), "--out is required"),
    (("--stop", T, "--step", H, "--out", "x.csv", "--tolerance", 1e-6), "--tolerance"),
])
def test_bad_arguments_are_refused(exe, gait_ssp, tmp_path, args, message):
    r = rust(exe, "run", gait_ssp, *[tmp_path / a if a == "x.csv" else a for a in args])
    assert r.returncode in (1, 2) and message in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert not (tmp_path / "x.csv").exists()


# a run that fails mid-way -----------------------------------------------------------------------------------------
def failure(r: subprocess.CompletedProcess) -> tuple[str, str, float, int]:
    """(component, function, time, rows written) from the one-line error."""
    err = r.stderr.strip()
    assert r.returncode == 1 and len(err.splitlines()) == 1, err
    m = re.search(r'component "(\w+)": (fmi2\w+) at t = ([\d.e+-]+) s returned fmi2Discard: .+; (\d+) rows written to .+, '
                  r"the last at t = ([\d.e+-]+) s$", err)
    assert m, err
    assert float(m.group(3)) == float(m.group(5))
    return m.group(1), m.group(2), float(m.group(3)), int(m.group(4))


def test_a_failing_step_stops_the_run_and_keeps_the_rows(exe, gait_ssp, tmp_path):
    """At h = 20 ms the first-order coupling overstretches the swing dorsiflexors' tendon in the third step (the FMU
    discards: tendon strain above the rupture strain; tests/test_master.py has it for the Python master)."""
    out = tmp_path / "fail.csv"
    r = rust(exe, "run", gait_ssp, "--stop", 0.2, "--step", 0.02, "--input-order", 0, "--out", out)
    assert failure(r) == ("sw_dorsiflexors", "fmi2DoStep", 0.04, 3)
    assert "rupture strain" in r.stderr
    names, rows = read_csv(out)
    assert names == ["time", *output_columns(gait_ssp)]
    assert rows[:, 0].tolist() == [0.0, 0.02, 0.04] and np.all(np.isfinite(rows))
    with pytest.raises(master.RunFailed) as e:
        master.run(gait_ssp, 0.02, stop=0.2, input_order=0)
    assert np.array_equal(rows, e.value.rows.rows)


def test_a_bound_parameter_that_fails_later_keeps_the_rows_up_to_it(exe, gait_ssp, tmp_path):
    """A stance soleus bound with a tendon 42 mm longer (l_ts 0.298 m): the body sinks as it does with the
    fitted tendon, the soleus path shortens, and after some 200 steps it is shorter than the slack tendon plus the
    shortest fibre, where the FMU discards. The rows up to that step are written, and are the Python master's."""
    edit = lambda t: re.sub(r'(name="st_soleus">.*?<ssv:Parameter name="l_ts">\s*<ssv:Real value=")[^"]+', r"\g<1>0.298",
                            t, count=1, flags=re.S)
    bad = repack(gait_ssp, tmp_path / "long_tendon.ssp", edit)
    out = tmp_path / "fail.csv"
    r = rust(exe, "run", bad, "--stop", 0.4, "--step", H, "--out", out)
    component, function, t_fail, n = failure(r)
    assert (component, function) == ("st_soleus", "fmi2DoStep") and 0.05 < t_fail < 0.4, r.stderr
    assert "path length" in r.stderr
    names, rows = read_csv(out)
    assert len(rows) == n == round(t_fail / H) + 1 and rows[-1, 0] == t_fail and np.all(np.isfinite(rows))
    with pytest.raises(master.RunFailed) as e:
        master.run(bad, H, stop=0.4)
    assert (e.value.component, e.value.function, e.value.time) == (component, function, t_fail)
    assert np.array_equal(rows, e.value.rows.rows)
