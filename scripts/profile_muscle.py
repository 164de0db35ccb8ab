#!/usr/bin/env python3
"""Annotated profile of one Musculotendon communication step (curves = thelen2003), counted by callgrind.

The workload is wp_muscle.py's in-process runner: fmu-bench on the packaged FMU (target/fmu/Musculotendon.fmu),
the Millard 2013 benchmark for one simulated second, u = a, the path's acceleration and jerk given as v_mt's first
and second derivatives (--derivatives 1: the acceleration only).
Callgrind collects only inside the four calls a master makes per step (fmi2SetReal of l_mt and v_mt,
fmi2SetRealInputDerivatives, fmi2DoStep, fmi2GetReal of F_t; `--toggle-collect`), so loading and initialisation
are left out. Instruction counts, not time: they do not depend on the machine's load.

Output: out/profile_muscle.txt (per setting: instructions per step, the top functions inclusive and exclusive, and
how often the right-hand side `OpenSimMuscle::eval` is called from where), printed too.

Usage:
    .venv/bin/python scripts/profile_muscle.py [--settings 0.01:1e-4,0.02:1e-7,0.01:1e-7,0.01:1e-8] [--activation 0.5]
        [--derivatives 2] [--top 25]
"""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
from movesim.bench import Fail, report_error, runner_binary  # noqa: E402
from movesim.cli import Parser  # noqa: E402

PROG = "profile_muscle.py"
CALLS = ("fmi2DoStep", "fmi2SetReal", "fmi2GetReal", "fmi2SetRealInputDerivatives")


def settings(text: str) -> list[tuple[float, float]]:
    try:
        return [(float(h), float(r)) for h, r in (s.split(":") for s in text.split(","))]
    except ValueError:
        raise SystemExit(f"{PROG}: --settings: expected step:rtol,... got {text!r}")


def profile(exe: Path, unzipdir: str, step: float, rtol: float, a: float, top: int, work: str, order: int) -> str:
    out = os.path.join(work, f"callgrind_{step:g}_{rtol:g}.out")
    cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", *(f"--toggle-collect={c}" for c in CALLS),
           str(exe), unzipdir, "--set", "curves=2", "--u-is-a", "--path-acceleration", "--rtol", f"{rtol:g}",
           "--activations", f"{a:g}", "--step", f"{step:g}", "--t-end", "1"] + (["--path-jerk"] if order == 2 else [])
    r = subprocess.run(cmd, capture_output=True, text=True, env={**os.environ, "LC_ALL": "C"})
    if r.returncode != 0:
        raise Fail(f"fmu-bench under callgrind failed: {r.stderr.strip().splitlines()[-1:]}")
    total = int(re.search(r"Collected : (\d+)", r.stderr).group(1))
    steps = round(1.0 / step)
    ann = lambda *o: subprocess.run(["callgrind_annotate", *o, out], capture_output=True, text=True).stdout  # noqa: E731
    strip = lambda line: re.sub(r" \[/[^]]*\]$", "", line.rstrip())[:170]  # noqa: E731
    skip = r"(PROGRAM TOTALS|main|lang_start|backtrace|libc_start|fmu_bench::|0x0000)"
    rows = lambda text: [strip(x) for x in text.splitlines() if re.match(r"^\s*[\d,]+ \(", x) and not re.search(skip, x)][:top]  # noqa: E731
    incl = rows(ann("--inclusive=yes"))
    callers = ann("--tree=caller")
    m = re.search(r"((?:^\s*[\d,]+ \([^)]*\)\s+<[^\n]*\n)+)\s*[\d,]+ \([^)]*\)\s+\*\s+\S*OpenSimMuscle::eval ", callers, re.M)
    lines = [f"step {step * 1e3:g} ms, rtol {rtol:g}, a = {a:g}, path derivatives to order {order}: {total:,} instructions per simulated second, "
             f"{total / steps:,.0f} per communication step ({steps} steps)",
             "  inclusive:", *("    " + x for x in incl), "  exclusive:", *("    " + x for x in rows(ann()))]
    if m:
        lines += ["  OpenSimMuscle::eval (the right-hand side) called from:", *("    " + strip(x) for x in m.group(1).splitlines() if x.strip())]
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = Parser(prog=PROG, description=__doc__.split("\n")[0])
    ap.add_argument("--settings", default="0.01:1e-4,0.02:1e-7,0.01:1e-7,0.01:1e-8", help="step:rtol,... (default: "
                    "wp_muscle's lower envelope near 1e-4, 1e-5, 1e-6 and 5e-7 F0 with the path's jerk given)")
    ap.add_argument("--derivatives", type=int, choices=(1, 2), default=2, help="highest path derivative given (default 2)")
    ap.add_argument("--activation", type=float, default=0.5)
    ap.add_argument("--top", type=int, default=25)
    ap.add_argument("--out", default=str(ROOT / "out"))
    args = ap.parse_args(argv)
    try:
        if not (shutil.which("valgrind") and shutil.which("callgrind_annotate")):
            raise Fail("needs valgrind (Debian package valgrind)")
        fmu = ROOT / "target" / "fmu" / "Musculotendon.fmu"
        if not fmu.is_file():
            raise Fail(f"{fmu} is missing (run `cargo xtask fmu`)")
        exe = runner_binary(build=True)
        with tempfile.TemporaryDirectory(prefix="profile-muscle-") as work:
            unzipdir = os.path.join(work, "fmu")
            with zipfile.ZipFile(fmu) as z:
                z.extractall(unzipdir)
            text = "\n\n".join(profile(exe, unzipdir, h, r, args.activation, args.top, work, args.derivatives) for h, r in settings(args.settings))
    except Exception as e:  # Fail, valgrind errors: one line
        return report_error(PROG, e)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "profile_muscle.txt").write_text(text + "\n")
    print(text)
    print(f"\nwrote {out / 'profile_muscle.txt'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
