"""Write the gait co-simulation system as SSP 1.0: target/ssp/Gait.ssp (SystemStructure.ssd + the FMUs).

GaitSkeleton (muscles = external) + one Musculotendon per muscle, configured from the skeleton's calculated
parameters, + two TibiaStress (the contact and the net reading, movesim.gait.tibia): components, connectors, connections and parameter values as movesim.ssp builds them
from the FMUs in target/fmu/ (run `cargo xtask fmu` first). The .ssd is checked against the SSP 1.0 schema
(data/ssp-1.0-schema/) before the package is written.

    .venv/bin/python scripts/make_ssp.py [--out target/ssp/Gait.ssp] [--fmus target/fmu]
"""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

from movesim.cli import Parser, run_main  # noqa: E402

PROG = "make_ssp"


def main() -> int:
    from lxml import etree

    from movesim import ssp

    ap = Parser(prog=PROG, description=__doc__.split("\n")[0])
    ap.add_argument("--out", type=Path, default=ssp.SSP_PATH, help="the .ssp to write (default target/ssp/Gait.ssp)")
    ap.add_argument("--fmus", type=Path, default=ssp.FMU_DIR, help="folder of the FMUs (default target/fmu)")
    a = ap.parse_args()
    root = ssp.build_ssd(a.fmus)
    schema = etree.XMLSchema(etree.parse(str(ssp.SCHEMA_DIR / "SystemStructureDescription.xsd")))
    if not schema.validate(root):
        raise ValueError(f"the generated .ssd is not valid SSP 1.0: {schema.error_log.last_error}")
    out = ssp.write_ssp(a.out, a.fmus, root=root)
    n_comp = len(root.findall(f".//{ssp.ssd('Component')}"))
    n_conn = len(root.findall(f".//{ssp.ssd('Connector')}"))
    n_link = len(root.findall(f".//{ssp.ssd('Connection')}"))
    n_par = len(root.findall(f".//{ssp.ssv('Parameter')}"))
    print(f"{PROG}: wrote {out} ({out.stat().st_size} bytes): {ssp.SSD_NAME} with {n_comp} components, "
          f"{n_conn} connectors, {n_link} connections, {n_par} parameter values; "
          f"resources/{{{', '.join(sorted({c.get('source').split('/')[-1] for c in root.iter(ssp.ssd('Component'))}))}}}")
    return 0


if __name__ == "__main__":
    run_main(main, PROG)
