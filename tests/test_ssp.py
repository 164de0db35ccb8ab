"""The gait system as SSP 1.0 (movesim/ssp.py, scripts/make_ssp.py): schema, endpoints, wiring, parameter values,
the package, and (in a child process) libcosim reading it.

The .ssd is the only description of the wiring (every master reads it), so the connection set is compared with
an explicit derivation from the variable names written out here.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from lxml import etree

from support import ROOT, Slave, fmu_path

from movesim import ssp
from movesim.gait import tibia as tibia_loads
from movesim.gait.names import JOINTS, MUSCLES

SCHEMAS = ROOT / "data" / "ssp-1.0-schema"
FMUS = {"GaitSkeleton", "Musculotendon", "TibiaStress"}


@pytest.fixture(scope="module")
def skeleton():
    """The GaitSkeleton's calculated parameters and start path, read from the FMU here."""
    sk = Slave("GaitSkeleton", "skeleton")
    try:
        sk.init(stop=0.55, muscles="external")
        out = {}
        for m in MUSCLES:
            names = [f"F0_{m}", f"l0_{m}", f"alpha0_{m}", f"l_ts_{m}", f"l_mt_{m}", f"v_mt_{m}"]
            out.update(zip(names, sk.get(*names)))
        return out
    finally:
        sk.close()


@pytest.fixture(scope="module")
def root():
    return ssp.build_ssd()  # reads the skeleton's values itself, through FMPy


@pytest.fixture(scope="module")
def package(tmp_path_factory):
    out = tmp_path_factory.mktemp("ssp") / "Gait.ssp"
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "make_ssp.py"), "--out", str(out)],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith(f"make_ssp: wrote {out}") and "13 components" in r.stdout, r.stdout
    return out


def mds():
    from fmpy import read_model_description

    return {n: {v.name: v for v in read_model_description(str(fmu_path(n))).modelVariables} for n in FMUS}


def components(root) -> dict:
    """{name: (FMU name, {connector: (kind, type tag, unit)})}"""
    out = {}
    for c in root.iter(ssp.ssd("Component")):
        conns = {}
        for k in c.iter(ssp.ssd("Connector")):
            t = k[0]
            conns[k.get("name")] = (k.get("kind"), etree.QName(t).localname, t.get("unit"))
        out[c.get("name")] = (Path(c.get("source")).stem, conns)
    return out


def links(root) -> set:
    return {(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
            for c in root.iter(ssp.ssd("Connection"))}


def bound(root) -> dict:
    """{component: {parameter: (type tag, value, unit)}} from the inline ssv:ParameterSets."""
    out = {}
    for c in root.iter(ssp.ssd("Component")):
        vals = {}
        for p in c.iter(ssp.ssv("Parameter")):
            t = p[0]
            vals[p.get("name")] = (etree.QName(t).localname, t.get("value"), t.get("unit"))
        out[c.get("name")] = vals
    return out


# (a) ---------------------------------------------------------------------------------------------------------
def test_ssd_is_valid_ssp_1_0(root):
    schema = etree.XMLSchema(etree.parse(str(SCHEMAS / "SystemStructureDescription.xsd")))
    assert schema.validate(root), schema.error_log
    # the inline parameter sets are lax in the SSD schema: check them against their own
    values = etree.XMLSchema(etree.parse(str(SCHEMAS / "SystemStructureParameterValues.xsd")))
    sets = list(root.iter(ssp.ssv("ParameterSet")))
    assert len(sets) == 13
    for s in sets:
        assert values.validate(etree.fromstring(etree.tostring(s))), values.error_log
    assert root.nsmap == {"ssd": ssp.SSD_NS, "ssc": ssp.SSC_NS, "ssv": ssp.SSV_NS}
    assert ssp.SSD_NS == "http://ssp-standard.org/SSP1/SystemStructureDescription"
    assert root.get("version") == "1.0"
    # every unit a connector or value names is defined in ssd:Units
    units = {u.get("name") for u in root.iter(ssp.ssc("Unit"))}
    used = {e.get("unit") for e in root.iter(ssp.ssc("Real"), ssp.ssv("Real")) if e.get("unit")}
    assert used and used <= units


def test_schemas_are_vendored():  # (tests/test_self_contained.py checks that nothing reads outside the repository)
    assert ssp.SCHEMA_DIR == SCHEMAS and SCHEMAS.is_relative_to(ROOT)
    assert sorted(p.name for p in SCHEMAS.glob("*.xsd")) == [
        "SystemStructureCommon.xsd", "SystemStructureDescription.xsd", "SystemStructureParameterMapping.xsd",
        "SystemStructureParameterValues.xsd", "SystemStructureSignalDictionary.xsd"]


# (b) ---------------------------------------------------------------------------------------------------------
def test_endpoints_exist_with_matching_causality_and_unit(root):
    comps = components(root)
    var = mds()
    assert {fmu for fmu, _ in comps.values()} == FMUS
    kinds = {"input", "output", "parameter", "calculatedParameter"}
    for name, (fmu, conns) in comps.items():
        for c, (kind, tag, unit) in conns.items():
            v = var[fmu][c]  # a connector is a variable of its FMU
            assert kind in kinds and kind == v.causality, (name, c)
            assert tag == v.type and unit == (v.unit or None), (name, c)
    ls = links(root)
    assert len(ls) == len(list(root.iter(ssp.ssd("Connection"))))  # no duplicate
    inputs = [(b, bc) for _, _, b, bc in ls]
    assert len(inputs) == len(set(inputs))  # each input fed once
    for a, ac, b, bc in ls:
        fa, ca = comps[a]
        fb, cb = comps[b]
        assert ca[ac][0] == "output" and var[fa][ac].causality == "output", (a, ac)
        assert cb[bc][0] == "input" and var[fb][bc].causality == "input", (b, bc)
        assert ca[ac][1:] == cb[bc][1:] == ("Real", var[fa][ac].unit), (a, ac, b, bc)
    # nothing more than what is connected, bound, or recorded (outputs only)
    par = bound(root)
    # the tibias record the extremes of their reading's load case; sigma_nm_* (sigma without the muscle forces) is
    # none: in the net reading it repeats sigma_*, in the contact reading it is contact forces without the muscles
    extra = {"skeleton": set(JOINTS), "tibia_contact": {"sigma_max", "sigma_min"}, "tibia_net": {"sigma_max", "sigma_min"}}
    for name, (_, conns) in comps.items():
        used = {ac for a, ac, _, _ in ls if a == name} | {bc for _, _, b, bc in ls if b == name} | set(par[name])
        assert set(conns) == used | extra.get(name, set()), name
        assert all(conns[c][0] == "output" for c in extra.get(name, set())), name


# (c) ---------------------------------------------------------------------------------------------------------
def test_connections(root):
    """Written out from the variable names (README, "The stance tibia's loads, three readings"), not from
    movesim.gait.tibia: the contact tibia gets the skeleton's tibia_contact_* joint loads and the four muscles' forces
    and attachment points, the net tibia the joint reaction forces tibia_F_* with the net moments tibia_net_M_* and
    no muscle force (the attachment points alone, which a zero force leaves out)."""
    comp = ("zeta", "eta", "xi")
    expected = set()
    for m in MUSCLES:  # path -> muscle, muscle F_t -> skeleton F_t_<m>
        expected |= {("skeleton", f"l_mt_{m}", m, "l_mt"), ("skeleton", f"v_mt_{m}", m, "v_mt"),
                     (m, "F_t", "skeleton", f"F_t_{m}")}
    for j in ("knee", "ankle"):
        for q in ("F", "M"):
            expected |= {("skeleton", f"tibia_contact_{q}_{j}_{c}", "tibia_contact", f"{q}_{j}_{c}") for c in comp}
        expected |= {("skeleton", f"tibia_F_{j}_{c}", "tibia_net", f"F_{j}_{c}") for c in comp}
        expected |= {("skeleton", f"tibia_net_M_{j}_{c}", "tibia_net", f"M_{j}_{c}") for c in comp}
    for k in range(1, 5):
        for q in ("F", "r"):
            expected |= {("skeleton", f"tibia_muscle[{k}].{q}_{c}", "tibia_contact", f"muscle[{k}].{q}_{c}")
                         for c in comp}
        expected |= {("skeleton", f"tibia_muscle[{k}].r_{c}", "tibia_net", f"muscle[{k}].r_{c}") for c in comp}
    assert len(expected) == 3 * 10 + (12 + 24) + (12 + 12)
    assert links(root) == expected
    # the one rule, which the walk uses too (movesim.gait.walk reads the same loads)
    for r in ssp.TIBIA_READINGS:
        assert {("skeleton", b, f"tibia_{r}", a) for a, b in tibia_loads.reading_links(r)} == {
            x for x in expected if x[2] == f"tibia_{r}"}
    # the element order is the masters' Gauss-Seidel order (docs/master.md): muscles, skeleton, the tibias
    assert [c.get("name") for c in root.iter(ssp.ssd("Component"))] == [*MUSCLES, "skeleton", "tibia_contact",
                                                                        "tibia_net"]


def test_the_chapters_reading_can_be_added():
    """tibia = the readings named: the chapter's as a third TibiaStress, its own links, reactions = chapter with
    residual = uniform (as the walk reads it), and its NM extremes recorded too."""
    root = ssp.build_ssd(tibia=("contact", "net", "chapter"))
    comps = components(root)
    assert list(comps)[-3:] == ["tibia_contact", "tibia_net", "tibia_chapter"]
    ls = links(root)
    # the contact tibia's 36 inputs, each from the skeleton's output of the same name with tibia_ before it
    contact_inputs = {bc for _, _, b, bc in ls if b == "tibia_contact"}
    assert len(contact_inputs) == 36
    assert {x for x in ls if x[2] == "tibia_chapter"} == {("skeleton", f"tibia_{i}", "tibia_chapter", i)
                                                          for i in contact_inputs}
    assert {c for c, (kind, _, _) in comps["tibia_chapter"][1].items() if kind == "output"} == {
        "sigma_max", "sigma_min", "sigma_nm_max", "sigma_nm_min"}
    var = mds()["TibiaStress"]
    par = bound(root)["tibia_chapter"]
    assert par["reactions"][1] == str(ssp.item(var["reactions"], "chapter"))
    assert par["residual"][1] == str(ssp.item(var["residual"], "uniform"))
    with pytest.raises(ValueError, match="reading"):
        ssp.build_ssd(tibia=("contact", "muscles"))


# (d) ---------------------------------------------------------------------------------------------------------
def test_muscle_parameters_are_the_skeletons(root, skeleton):
    var = mds()
    beta = float(var["Musculotendon"]["beta"].start)
    par = bound(root)
    for m in MUSCLES:
        p = par[m]
        assert set(p) == {"F0", "l0", "alpha0", "l_ts", "u", "a_start", "l_mt", "v_mt"}, m
        for q in ("F0", "l0", "alpha0", "l_ts", "l_mt", "v_mt"):
            tag, value, unit = p[q]
            assert tag == "Real" and float(value) == skeleton[f"{q}_{m}"], (m, q)  # exactly (repr round-trips)
            assert unit == var["Musculotendon"][q].unit
        u = float(p["u"][1])
        assert u == 0.1  # the default excitation
        assert float(p["a_start"][1]) == pytest.approx(u / (beta + (1.0 - beta) * u), rel=1e-15)
    muscles = var["GaitSkeleton"]["muscles"]
    assert str(ssp.item(muscles, "external")) == par["skeleton"]["muscles"][1]
    # both tibias as the walk sets up its with-muscles (contact) and NM (net) cases: reactions = included,
    # residual = distribute, written out here
    reactions, residual = var["TibiaStress"]["reactions"], var["TibiaStress"]["residual"]
    for t in ("tibia_contact", "tibia_net"):
        assert set(par[t]) == {"reactions", "residual"}, t
        assert par[t]["reactions"] == ("Integer", str(ssp.item(reactions, "included")), None), t
        assert par[t]["residual"] == ("Integer", str(ssp.item(residual, "distribute")), None), t
    assert par["skeleton"]["muscles"][0] == "Integer"


# (e) ---------------------------------------------------------------------------------------------------------
def test_package(package, root):
    with zipfile.ZipFile(package) as z:
        names = set(z.namelist())
        assert names == {"SystemStructure.ssd", *(f"resources/{n}.fmu" for n in FMUS)}
        for n in FMUS:
            assert z.read(f"resources/{n}.fmu") == fmu_path(n).read_bytes()
        text = z.read("SystemStructure.ssd")
    assert text == ssp.ssd_bytes(root)  # the same document the tests check
    ssd = etree.fromstring(text)
    assert {c.get("source") for c in ssd.iter(ssp.ssd("Component"))} == {f"resources/{n}.fmu" for n in FMUS}


def test_fmpy_reads_the_package_with_its_own_schema(package):
    """FMPy's SSP reader validates the .ssd against the SSP 1.0 schema it ships (validate=True) and reads the
    system: the thirteen components and the 90 connections (tests/test_master.py has what its simulate_ssp cannot
    do with them)."""
    from fmpy.ssp.ssd import read_ssd

    system = read_ssd(str(package), validate=True).system
    assert [e.name for e in system.elements] == [*MUSCLES, "skeleton", "tibia_contact", "tibia_net"]
    assert len(system.connections) == 90


# (f) libcosim, in a child process (it can abort the process) -------------------------------------------------
LIBCOSIM = """
import json, sys
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy._internal import get_last_error_message
log_output_level(CosimLogLevel.ERROR)
ex = CosimExecution.from_ssp_file(ssp_path=sys.argv[1], step_size=1_000_000)  # 1 ms; without it: segfault
print("slaves", ex.num_slaves(), flush=True)
if sys.argv[2] == "step":
    last = CosimObserver.create_last_value()
    ex.add_observer(observer=last)
    ok = ex.step(step_count=int(sys.argv[3]))
    index = {i.name.decode(): i.index for i in ex.slave_infos()}
    def read(instance, names):
        vr = {v.name.decode(): v.reference for v in ex.slave_variables(index[instance])}
        return dict(zip(names, last.last_real_values(index[instance], [vr[n] for n in names])))
    muscles = sys.argv[4].split(",")
    out = {"ok": ok, "error": get_last_error_message(), "time_ns": ex.status().current_time,
           "skeleton": read("skeleton", [f"q[{i}]" for i in range(1, 9)] + [f"F_t_{m}" for m in muscles]),
           "F_t": {m: read(m, ["F_t"])["F_t"] for m in muscles}}
    print("result", json.dumps(out), flush=True)
"""


def libcosim(package, what: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", LIBCOSIM, str(package), what, *args], capture_output=True, text=True,
                          timeout=120)


def test_libcosim_loads_the_ssp(package):
    r = libcosim(package, "load")
    assert r.returncode == 0, r.stderr
    assert "slaves 13" in r.stdout


LIBCOSIM_STEPS = 100  # of 1 ms
# libcosim's fixed-step algorithm hands each output to its input between steps (the skeleton sees the muscles'
# forces a step late). Measured here after 100 ms at 1 ms: the generalized coordinates within 0.46 deg of the
# monolithic GaitSkeleton (muscles inside, the same excitation); with the soleus and vasti forces crossed in the
# .ssd, 12 deg. A missing connection leaves an F_t input at its start value 0.
Q_DEV_DEG = 1.0


def test_libcosim_steps_the_ssp_like_the_monolithic_model(package):
    """The .ssd is all libcosim needs: it loads, initialises (the muscles' outputs read in initialization mode
    before the bound start values are applied are a warning, see the export layer) and steps the thirteen FMUs,
    and the result follows the monolithic model."""
    r = libcosim(package, "step", str(LIBCOSIM_STEPS), ",".join(MUSCLES))
    assert r.returncode == 0, r.stderr[-2000:]
    res = json.loads(next(line for line in r.stdout.splitlines() if line.startswith("result "))[7:])
    assert res["ok"], res["error"]
    assert res["time_ns"] == LIBCOSIM_STEPS * 1_000_000
    sk = res["skeleton"]
    for m in MUSCLES:
        ft = res["F_t"][m]
        assert math.isfinite(ft) and ft > 0.0, m
        assert sk[f"F_t_{m}"] > 0.0, f"skeleton input F_t_{m} was never fed"
    mono = Slave("GaitSkeleton", "monolithic")
    try:
        mono.init(muscles="internal", **{f"u_{m}": 0.1 for m in MUSCLES})
        for _ in range(LIBCOSIM_STEPS):
            mono.step(1e-3)
        q_mono = [mono[f"q[{i}]"] for i in range(1, 9)]
    finally:
        mono.close()
    dev = max(abs(sk[f"q[{i}]"] - q_mono[i - 1]) for i in range(1, 9))
    print(f"\nlibcosim vs monolithic after {LIBCOSIM_STEPS} ms: max |dq| = {math.degrees(dev):.3f} deg")
    assert math.degrees(dev) <= Q_DEV_DEG
