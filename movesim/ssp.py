"""The gait co-simulation system as SSP 1.0 (System Structure and Parameterization, Modelica Association).

The one description of the system that every master runs (docs/master.md; movesim.master, the Rust ssp-master,
libcosim): one Musculotendon per muscle of movesim.gait.names.MUSCLES (named by the muscle, e.g. "st_soleus"),
GaitSkeleton with muscles = external ("skeleton") and one TibiaStress per reading of the stance tibia's loads
(TIBIA_READINGS: "tibia_contact", the with-muscles case, and "tibia_net", the NM case, as the monolithic walk
movesim.gait.walk reads them), in that order (the Gauss-Seidel order):

* skeleton l_mt_<m>, v_mt_<m> -> <m> l_mt, v_mt; <m> F_t -> skeleton F_t_<m>;
* skeleton -> tibia_<reading> for the stance tibia's loads of that reading (movesim.gait.tibia.reading_links, the
  one rule that the walk uses too);
* output connectors beyond the connections, for the masters to record (recorded()): the joint angles, the
  TibiaStress extremes that are a load case of each reading (movesim.gait.tibia.EXTREMES);
* parameter values (inline ssv:ParameterSet per component): skeleton muscles = external; each tibia its
  reading's reactions and residual (movesim.gait.tibia.PARAMETERS; contact and net: included, distribute);
  every muscle F0, l0, alpha0, l_ts = the skeleton's calculated parameters F0_<m>, l0_<m>,
  alpha0_<m>, l_ts_<m>, its excitation u, a_start = the steady activation of u (with the muscle FMU's own beta),
  and start l_mt / v_mt = the skeleton's outputs after its initialization, so that each muscle starts in
  static equilibrium with its path.

The calculated parameters have no start values in modelDescription.xml: skeleton_values() instantiates the
GaitSkeleton FMU through FMPy, initializes it with muscles = external and reads them.

build_ssd() returns the SystemStructure.ssd as an lxml element, write_ssp() packages target/ssp/Gait.ssp (a zip:
SystemStructure.ssd at the root, the FMUs under resources/). The schemas are data/ssp-1.0-schema/.
"""

from __future__ import annotations

import tempfile
import zipfile
from pathlib import Path

from lxml import etree

from movesim.activation import steady_activation
from movesim.gait import tibia as tibia_loads
from movesim.gait.names import JOINTS, MUSCLES
from movesim.slave import enumeration_items

ROOT = Path(__file__).resolve().parents[1]
FMU_DIR = ROOT / "target" / "fmu"
SSP_PATH = ROOT / "target" / "ssp" / "Gait.ssp"
SCHEMA_DIR = ROOT / "data" / "ssp-1.0-schema"

SSD_NS = "http://ssp-standard.org/SSP1/SystemStructureDescription"
SSC_NS = "http://ssp-standard.org/SSP1/SystemStructureCommon"
SSV_NS = "http://ssp-standard.org/SSP1/SystemStructureParameterValues"
NSMAP = {"ssd": SSD_NS, "ssc": SSC_NS, "ssv": SSV_NS}
SSD_NAME = "SystemStructure.ssd"

SKELETON = "skeleton"
MUSCLE_PARAMETERS = ("F0", "l0", "alpha0", "l_ts")  # Musculotendon p <- GaitSkeleton calculated p_<m>
DEFAULT_EXCITATION = 0.1  # scripts/gait_cosim.py's --excitation default
# The readings of the stance tibia's loads the system runs, one TibiaStress each: the with-muscles (contact) and the
# NM (net joint moments) cases of the walk. The chapter's reading (movesim.gait.tibia) is left out: it is a comparison
# the walk draws from the monolithic run, and each TibiaStress costs about a quarter of the Rust master's stepping
# loop without them (0.13 s for the half cycle at 1 ms; 0.21-0.27 s with two, 0.27-0.31 s with three, 2 shared
# cores). build_ssd(tibia=(..., "chapter")) adds it.
TIBIA_READINGS = ("contact", "net")
BASE_UNITS = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")


def ssd(tag: str) -> str:
    return f"{{{SSD_NS}}}{tag}"


def ssc(tag: str) -> str:
    return f"{{{SSC_NS}}}{tag}"


def ssv(tag: str) -> str:
    return f"{{{SSV_NS}}}{tag}"


def tibia_readings(tibia=True) -> tuple[str, ...]:
    """The readings of the tibia's loads in a system: True is TIBIA_READINGS, False none, or the readings named
    (any of movesim.gait.tibia.READINGS, e.g. ("contact", "net", "chapter"))."""
    if tibia is True:
        return TIBIA_READINGS
    if tibia is False or tibia is None:
        return ()
    readings = tuple(tibia)
    for r in readings:
        tibia_loads.reading_parameters(r)  # a known reading
    if len(set(readings)) != len(readings):
        raise ValueError(f"a reading is named twice: {readings}")
    return readings


def tibia_component(reading: str) -> str:
    """The component name of the TibiaStress of a reading: tibia_contact, tibia_net, tibia_chapter."""
    return f"tibia_{reading}"


def components(tibia=True, muscles: str = "external") -> list[tuple[str, str]]:
    """(instance name, FMU name) of every component, in the order of the .ssd, which is the Gauss-Seidel order of
    the project's masters (docs/master.md): the muscles step first on the skeleton's path at t_n, the skeleton then
    on their forces at t_n+1, the TibiaStress instances last on the skeleton's loads at t_n+1. muscles = "internal":
    the monolithic system, the skeleton with its muscles inside (and the TibiaStress instances). `tibia`: see
    tibia_readings()."""
    out = [(m, "Musculotendon") for m in MUSCLES] if _external(muscles) else []
    return out + [(SKELETON, "GaitSkeleton")] + [(tibia_component(r), "TibiaStress") for r in tibia_readings(tibia)]


def _external(muscles: str) -> bool:
    if muscles not in ("external", "internal"):
        raise ValueError(f"muscles is external or internal, not {muscles!r}")
    return muscles == "external"


def recorded(tibia=True, muscles: str = "external") -> dict[str, list[str]]:
    """Output connectors declared beyond the connections, so that a master records them (docs/master.md): the
    joint angles of Figure 11, each TibiaStress's extremes that are a load case of its reading, and in the
    monolithic system F_t/F0 of its muscles."""
    out = {SKELETON: list(JOINTS) + ([] if _external(muscles) else [f"F_t_norm_{m}" for m in MUSCLES])}
    for r in tibia_readings(tibia):
        out[tibia_component(r)] = list(tibia_loads.EXTREMES[r])
    return out


def stress_columns(tibia=True) -> dict[str, str]:
    """{master column "<component>.<output>": key} of the recorded TibiaStress extremes, the keys of
    movesim.gait.tibia.extreme_key (contact_max, contact_min, net_max, net_min; the chapter's sigma_max, ...)."""
    return {f"{tibia_component(r)}.{o}": tibia_loads.extreme_key(r, o) for r in tibia_readings(tibia)
            for o in tibia_loads.EXTREMES[r]}


def connections(tibia=True, muscles: str = "external") -> list[tuple[str, str, str, str]]:
    """(start element, start connector, end element, end connector), output -> input: the muscle paths to the
    muscles, their tendon forces to the skeleton, the stance tibia's loads of each reading to its TibiaStress."""
    links = []
    for m in MUSCLES if _external(muscles) else ():
        links += [(SKELETON, f"l_mt_{m}", m, "l_mt"), (SKELETON, f"v_mt_{m}", m, "v_mt"), (m, "F_t", SKELETON, f"F_t_{m}")]
    for r in tibia_readings(tibia):
        links += [(SKELETON, src, tibia_component(r), dst) for dst, src in tibia_loads.reading_links(r)]
    return links


def item(var, name: str) -> int:
    """The integer of item `name` of an enumeration-like Integer variable, whose description ends
    "(1 = a, 2 = b)" (the FMUs' mode parameters)."""
    items = enumeration_items(var)
    if name not in items:
        raise ValueError(f"{var.name} has no item {name!r} (items: {items})")
    return items[name]


def model_descriptions(fmu_dir: Path = FMU_DIR) -> dict:
    from fmpy import read_model_description

    out = {}
    for _, name in components():
        if name not in out:
            path = Path(fmu_dir) / f"{name}.fmu"
            if not path.exists():
                raise FileNotFoundError(f"{path} is missing: run `cargo xtask fmu` first")
            out[name] = read_model_description(str(path))
    return out


def variables(md) -> dict:
    return {v.name: v for v in md.modelVariables}


def skeleton_values(fmu_dir: Path = FMU_DIR) -> dict[str, float]:
    """The GaitSkeleton's calculated parameters F0_<m>, l0_<m>, alpha0_<m>, l_ts_<m> and its path outputs
    l_mt_<m>, v_mt_<m> at t = 0, read through FMPy after its initialization with muscles = external (as
    scripts/gait_cosim.py reads them)."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    path = Path(fmu_dir) / "GaitSkeleton.fmu"
    md = read_model_description(str(path))
    var = variables(md)
    names = [f"{p}_{m}" for m in MUSCLES for p in (*MUSCLE_PARAMETERS, "l_mt", "v_mt")]
    with tempfile.TemporaryDirectory(prefix="GaitSkeleton-ssp-") as tmp:
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path), unzipdir=tmp),
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName=SKELETON)
        fmu.instantiate()
        try:
            stop = md.defaultExperiment.stopTime if md.defaultExperiment else None
            fmu.setupExperiment(startTime=0.0, stopTime=None if stop is None else float(stop))
            fmu.setInteger([var["muscles"].valueReference], [item(var["muscles"], "external")])
            fmu.enterInitializationMode()
            fmu.exitInitializationMode()
            values = fmu.getReal([var[n].valueReference for n in names])
            fmu.terminate()
        finally:
            fmu.freeInstance()
    return dict(zip(names, values))


def excitations(excitation) -> list[float]:
    """The ten excitations at t0 (order of MUSCLES) from one number or ten, each in [0, 1]."""
    u = [float(excitation)] * len(MUSCLES) if isinstance(excitation, (int, float)) else [float(x) for x in excitation]
    if len(u) != len(MUSCLES) or not all(0.0 <= x <= 1.0 for x in u):
        raise ValueError(f"the excitations are one number or one per muscle ({len(MUSCLES)}), each in [0, 1]: {u}")
    return u


def parameter_values(mds: dict, skeleton: dict[str, float] | None, excitation=DEFAULT_EXCITATION, tibia=True,
                     muscles: str = "external") -> dict:
    """{component: {variable: value}} set before initialization. `excitation`: one number or one per muscle;
    `skeleton`: skeleton_values() (not used for muscles = internal); `tibia`: see tibia_readings()."""
    sk = variables(mds["GaitSkeleton"])
    out = {SKELETON: {"muscles": item(sk["muscles"], muscles)}}
    if not _external(muscles):
        out[SKELETON].update({f"u_{m}": u for m, u in zip(MUSCLES, excitations(excitation))})
    else:
        mt = variables(mds["Musculotendon"])
        beta = float(mt["beta"].start)  # the muscle FMU's own default
        for m, u in zip(MUSCLES, excitations(excitation)):
            p = {q: skeleton[f"{q}_{m}"] for q in MUSCLE_PARAMETERS}
            p.update(u=u, a_start=steady_activation(u, beta), l_mt=skeleton[f"l_mt_{m}"], v_mt=skeleton[f"v_mt_{m}"])
            out[m] = p
    readings = tibia_readings(tibia)
    if readings:
        ts = variables(mds["TibiaStress"])
        for r in readings:
            out[tibia_component(r)] = {k: item(ts[k], v) for k, v in tibia_loads.reading_parameters(r).items()}
    return out


def _type_element(parent, ns, var, **extra):
    if var.type == "Real":
        e = etree.SubElement(parent, ns("Real"), **extra)
        if var.unit:
            e.set("unit", var.unit)
        return e
    if var.type in ("Integer", "Boolean", "String"):
        return etree.SubElement(parent, ns(var.type), **extra)
    raise ValueError(f"{var.name}: type {var.type} is not described here")


def _units(mds: dict, used: set[str]):
    """ssc:Units with the FMUs' definitions of the units used (the same name must mean the same unit)."""
    units = {}
    for name, md in mds.items():
        for u in md.unitDefinitions:
            b = u.baseUnit
            dims = tuple((k, int(getattr(b, k, 0) or 0)) for k in BASE_UNITS) + (
                ("factor", float(getattr(b, "factor", 1.0) or 1.0)), ("offset", float(getattr(b, "offset", 0.0) or 0.0)))
            if u.name in units and units[u.name] != dims:
                raise ValueError(f"unit {u.name!r} has different definitions in the FMUs ({name})")
            units[u.name] = dims
    missing = used - set(units)
    if missing:
        raise ValueError(f"units without a definition in the FMUs: {sorted(missing)}")
    el = etree.Element(ssd("Units"))
    for name in sorted(used):
        u = etree.SubElement(el, ssc("Unit"), name=name)
        b = etree.SubElement(u, ssc("BaseUnit"))
        for k, v in units[name]:
            if k in BASE_UNITS and v:
                b.set(k, str(v))
            elif k == "factor" and v != 1.0:
                b.set(k, repr(v))
            elif k == "offset" and v != 0.0:
                b.set(k, repr(v))
    return el


def build_ssd(fmu_dir: Path = FMU_DIR, excitation=DEFAULT_EXCITATION, skeleton: dict | None = None,
              tibia=True, muscles: str = "external"):
    """The gait system's SystemStructure.ssd as an lxml element (root ssd:SystemStructureDescription).
    `excitation`: one number or one per muscle (the muscles' u and a_start); `skeleton`: the values of
    skeleton_values() (read from the FMU when not given); tibia: the TibiaStress instances (tibia_readings(): True
    the system's two, False none, or the readings named); muscles =
    "internal": the monolithic system (components())."""
    mds = model_descriptions(fmu_dir)
    if skeleton is None and _external(muscles):
        skeleton = skeleton_values(fmu_dir)
    values = parameter_values(mds, skeleton, excitation, tibia, muscles)
    links = connections(tibia, muscles)
    comps = components(tibia, muscles)
    needed: dict[str, set[str]] = {c: set(values.get(c, {})) for c, _ in comps}
    for a, ac, b, bc in links:
        needed[a].add(ac)
        needed[b].add(bc)
    for c, outs in recorded(tibia, muscles).items():
        needed[c] |= set(outs)

    root = etree.Element(ssd("SystemStructureDescription"), nsmap=NSMAP, version="1.0", name="Gait",
                         generationTool="movesim.ssp (scripts/make_ssp.py)")
    system = etree.SubElement(root, ssd("System"), name="Gait")
    elements = etree.SubElement(system, ssd("Elements"))
    used_units = set()
    for comp, fmu in comps:
        var = variables(mds[fmu])
        unknown = needed[comp] - set(var)
        if unknown:
            raise ValueError(f"component {comp}: {fmu}.fmu has no variables {sorted(unknown)}")
        el = etree.SubElement(elements, ssd("Component"), name=comp, type="application/x-fmu-sharedlibrary",
                              source=f"resources/{fmu}.fmu", implementation="CoSimulation")
        conns = etree.SubElement(el, ssd("Connectors"))
        for v in mds[fmu].modelVariables:  # the FMU's order
            if v.name in needed[comp]:
                c = etree.SubElement(conns, ssd("Connector"), name=v.name, kind=v.causality)
                _type_element(c, ssc, v)
                if v.type == "Real" and v.unit:
                    used_units.add(v.unit)
        if values.get(comp):
            binding = etree.SubElement(etree.SubElement(el, ssd("ParameterBindings")), ssd("ParameterBinding"))
            pset = etree.SubElement(etree.SubElement(binding, ssd("ParameterValues")), ssv("ParameterSet"),
                                    version="1.0", name=comp)
            params = etree.SubElement(pset, ssv("Parameters"))
            for name, x in values[comp].items():
                p = etree.SubElement(params, ssv("Parameter"), name=name)
                v = var[name]
                if v.type == "Real":
                    _type_element(p, ssv, v, value=repr(float(x)))
                else:
                    _type_element(p, ssv, v, value=str(int(x)))

    cons = etree.SubElement(system, ssd("Connections"))
    for a, ac, b, bc in links:
        etree.SubElement(cons, ssd("Connection"), startElement=a, startConnector=ac, endElement=b, endConnector=bc)
    root.append(_units(mds, used_units))
    de = mds["GaitSkeleton"].defaultExperiment
    if de is not None and de.stopTime is not None:
        etree.SubElement(root, ssd("DefaultExperiment"), startTime=repr(float(de.startTime or 0.0)),
                         stopTime=repr(float(de.stopTime)))
    return root


def ssd_bytes(root) -> bytes:
    return etree.tostring(root, xml_declaration=True, encoding="UTF-8", pretty_print=True)


def write_ssp(out: Path = SSP_PATH, fmu_dir: Path = FMU_DIR, excitation: float = DEFAULT_EXCITATION,
              root=None) -> Path:
    """Gait.ssp: SystemStructure.ssd at the root and every FMU a component references under resources/."""
    if root is None:
        root = build_ssd(fmu_dir, excitation)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    sources = sorted({c.get("source") for c in root.iter(ssd("Component"))})
    tmp = out.with_name(out.name + ".tmp")
    with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as z:
        z.writestr(SSD_NAME, ssd_bytes(root))
        for src in sources:
            z.write(Path(fmu_dir) / Path(src).name, arcname=src)
    tmp.replace(out)
    return out
