#!/usr/bin/env python3
"""Profile of the gait hot path: perf on a release build of biomech/examples/gait_bench.rs, flame graph into out/.

The workload is the walk: `gait_bench --only controls_sim` (the FMU's doStep code, the monolithic model with the
ten muscles inside) under the committed controls data/gait_controls.json, u(t_n) held over 1 ms steps at the FMU's
rtol 1e-6, as movesim.gait.simulate runs it for the optimiser; --repeats half cycles in one process.

Build: its own target directory (target/profile/, so target/release/ is left as it is) with the release profile
plus frame pointers (RUSTFLAGS -C force-frame-pointers=yes, for perf's call graphs) and line-table debug info
(CARGO_PROFILE_RELEASE_DEBUG=line-tables-only); the code is otherwise the release build (opt-level 3, thin LTO).
Frame pointers cost a few percent; inlined functions are counted in the function they are inlined into.

Record: `perf record -F --freq -g` (user space only: perf_event_paranoid 2 in this container allows that).
Fold and draw: inferno (`cargo install inferno`, crates.io) if inferno-collapse-perf and inferno-flamegraph are on
PATH or in ~/.cargo/bin, else the folded stacks are written by this script from `perf script` and no SVG is
drawn (it says so).

Output: out/flame_gait.svg (the flame graph), out/flame_gait.folded (folded stacks), out/profile_gait.txt (the
top functions by self share and by inclusive share, from the folded stacks, and the right-hand sides per step
counted by callgrind on one half cycle, if valgrind is installed, and per phase of the walk the stiffest eigenvalue
of the right-hand side's Jacobian and the state it sits on, gait_bench --eigen-every), printed too.

Usage:
    .venv/bin/python scripts/profile_gait.py [--repeats 40] [--freq 4000] [--top 25] [--step 0.001] [--rtol 1e-6]
"""
from __future__ import annotations

import collections
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
from movesim.cli import Parser, positive, positive_int  # noqa: E402
from movesim.bench import Fail, last_line  # noqa: E402

PROG = "profile_gait.py"
TARGET = ROOT / "target" / "profile"
EXE = TARGET / "release" / "examples" / "gait_bench"
# Phases of the half cycle [s] for the stiffness summary (swing heel strike at 44.7 %, t = 0.45 s)
PHASES = [(0.0, 0.05), (0.05, 0.15), (0.15, 0.3), (0.3, 0.45), (0.45, 0.6)]


def tool(name: str) -> str | None:
    found = shutil.which(name)
    if found:
        return found
    p = Path.home() / ".cargo" / "bin" / name
    return str(p) if p.exists() else None


def build() -> None:
    env = dict(os.environ, CARGO_TARGET_DIR=str(TARGET), CARGO_PROFILE_RELEASE_DEBUG="line-tables-only",
               RUSTFLAGS=(os.environ.get("RUSTFLAGS", "") + " -C force-frame-pointers=yes").strip())
    b = subprocess.run(["cargo", "build", "--release", "-q", "-p", "biomech", "--example", "gait_bench"], cwd=ROOT,
                       env=env, capture_output=True, text=True)
    if b.returncode != 0:
        raise Fail(f"cargo build (profile) failed: {last_line(b.stderr)}")


def fold(perf_script: str) -> collections.Counter:
    """Folded stacks (root;...;leaf -> samples) from `perf script` text (one block per sample, leaf first)."""
    stacks: collections.Counter = collections.Counter()
    frames: list[str] = []
    for line in perf_script.splitlines() + [""]:
        s = line.strip()
        if not s:
            if frames:
                stacks[";".join(reversed(frames))] += 1
            frames = []
            continue
        m = re.match(r"\s+[0-9a-f]+\s+(.+?)\s+\(.*\)$", line)
        if m:  # a frame line (indented); the sample's header line is not
            frames.append(re.sub(r"\+0x[0-9a-f]+$", "", m.group(1)))
    return stacks


def shares(stacks: collections.Counter):
    """(total samples, self share by function, inclusive share by function) from folded stacks."""
    total = sum(stacks.values())
    own: collections.Counter = collections.Counter()
    incl: collections.Counter = collections.Counter()
    for st, n in stacks.items():
        fr = st.split(";")
        own[fr[-1]] += n
        for f in set(fr):
            incl[f] += n
    return total, own, incl


def rhs_calls(annotate: str):
    """Calls of the monolithic right-hand side by the integrator (through TryRhs::try_diff) in callgrind_annotate
    --tree=caller output: the caller lines just above the function's own '*' line; None if not found."""
    lines = annotate.splitlines()
    for i, line in enumerate(lines):
        if re.search(r"\*\s+\S*GaitModel::monolithic_rhs\b", line):
            for prev in reversed(lines[max(0, i - 8):i]):
                m = re.search(r"<\s+.*try_diff \(([\d,]+)x\)", prev)
                if m:
                    return int(m.group(1).replace(",", ""))
    return None


def count_rhs(cf: Path, tmp: str, rtol: float):
    """(integrator right-hand sides, communication steps) of one half cycle under callgrind (exact call counts),
    or None without valgrind."""
    vg, ann = tool("valgrind"), tool("callgrind_annotate")
    if vg is None or ann is None:
        return None
    out = Path(tmp) / "callgrind.out"
    r = subprocess.run([vg, "--tool=callgrind", f"--callgrind-out-file={out}", str(EXE), "--only", "controls_sim",
                        "--controls", str(cf), "--repeats", "1", "--rtol", f"{rtol:g}"], capture_output=True, text=True)
    if r.returncode != 0:
        raise Fail(f"callgrind failed: {last_line(r.stderr)}")
    a = subprocess.run([ann, "--tree=caller", str(out)], capture_output=True, text=True)
    steps = sum(1 for line in cf.read_text().splitlines() if line.strip()) - 1
    n = rhs_calls(a.stdout)
    return None if n is None else (n, steps)


STATE_NAMES = [f"q{i}" for i in range(1, 9)] + [f"qd{i}" for i in range(1, 9)]  # the monolithic state's order


def state_name(k: int) -> str:
    """Name of monolithic state k: q, qd, then the ten activations a_<m> and tendon forces F_t_<m>."""
    from movesim.gait.names import MUSCLES

    if k < 16:
        return STATE_NAMES[k]
    return f"a_{MUSCLES[k - 16]}" if k < 26 else f"F_t_{MUSCLES[k - 26]}"


def stiffness(exe: Path, cf: Path, phases) -> list[str]:
    """Per phase of the walk: the median and max of the Jacobian's largest |eigenvalue| (gait_bench --eigen-every 1,
    every communication step), Dopri5's stability limit ~3.3 / |lambda| on its step, and the states whose diagonal
    entry is the most negative there (how often)."""
    r = subprocess.run([str(exe), "--only", "controls_sim", "--controls", str(cf), "--eigen-every", "1", "--repeats",
                        "1"], capture_output=True, text=True)
    if r.returncode != 0:
        raise Fail(f"gait_bench --eigen-every failed: {last_line(r.stderr)}")
    pts = [json.loads(x) for x in r.stdout.splitlines() if '"controls_eigen"' in x]
    out = []
    for a, b in phases:
        sel = [d for d in pts if a <= d["t"] < b]
        if not sel:
            continue
        lam = sorted(math.hypot(*d["eigenvalues"][0]) for d in sel)
        med = lam[len(lam) // 2]
        who = collections.Counter(state_name(d["diagonal"][0][0]) for d in sel).most_common(3)
        out.append(f"{a:4.2f}-{b:4.2f} s: max |lambda| median {med:7.0f} 1/s, max {lam[-1]:7.0f}; Dopri5 step <= ~3.3/|lambda| "
                   f"= {3.3e3 / med:5.2f} ms; stiffest state {', '.join(f'{n} ({c})' for n, c in who)}")
    return out


def short(name: str, width: int = 110) -> str:
    """A Rust symbol without its hash and generic noise, cut to width."""
    name = re.sub(r"::h[0-9a-f]{16}$", "", name)
    return name if len(name) <= width else name[: width - 3] + "..."


def main(argv=None) -> int:
    ap = Parser(prog=PROG, description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=positive_int, default=40, help="half cycles in the profiled process (default 40)")
    ap.add_argument("--freq", type=positive_int, default=4000, help="perf sampling frequency [Hz] (default 4000)")
    ap.add_argument("--top", type=positive_int, default=25, help="functions listed (default 25)")
    ap.add_argument("--step", type=positive, default=1e-3, help="communication step [s] (default 0.001)")
    ap.add_argument("--rtol", type=positive, default=1e-6, help="the integrator's rtol (default 1e-6, the FMU's)")
    ap.add_argument("--out", default=str(ROOT / "out"), help="output directory (default out/)")
    args = ap.parse_args(argv)
    out = Path(args.out)
    try:
        perf = tool("perf")
        if perf is None:
            raise Fail("perf is not installed (Debian: apt-get install linux-perf)")
        from movesim.gait.controls import Controls
        from movesim.bench import controls_file, grid

        build()
        out.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryDirectory(prefix="profile-gait-") as tmp:
            c = Controls.load(ROOT / "data" / "gait_controls.json")
            cf = Path(tmp) / "controls.txt"
            controls_file(cf, c, grid(c.duration, args.step), rates=False)
            data = Path(tmp) / "perf.data"
            cmd = [perf, "record", "-q", "-F", str(args.freq), "-g", "-o", str(data), "--", str(EXE), "--only",
                   "controls_sim", "--controls", str(cf), "--repeats", str(args.repeats), "--rtol", f"{args.rtol:g}"]
            r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
            if r.returncode != 0:
                raise Fail(f"perf record failed (perf_event_paranoid {Path('/proc/sys/kernel/perf_event_paranoid').read_text().strip()}): "
                           f"{last_line(r.stderr)}")
            run = next((x for x in r.stdout.splitlines() if x.startswith("{")), "")
            counted = count_rhs(cf, tmp, args.rtol)
            stiff = stiffness(EXE, cf, PHASES)
            s = subprocess.run([perf, "script", "-i", str(data), "--no-inline"], capture_output=True, text=True)
            if s.returncode != 0:
                raise Fail(f"perf script failed: {last_line(s.stderr)}")
            n_samples = sum(1 for x in s.stdout.splitlines() if x.strip() and not x[0].isspace())
            collapse, flame = tool("inferno-collapse-perf"), tool("inferno-flamegraph")
            folded = out / "flame_gait.folded"
            if collapse:
                f = subprocess.run([collapse], input=s.stdout, capture_output=True, text=True)
                if f.returncode != 0:
                    raise Fail(f"inferno-collapse-perf failed: {last_line(f.stderr)}")
                folded.write_text(f.stdout)
                stacks = collections.Counter()
                for line in f.stdout.splitlines():
                    st, _, n = line.rpartition(" ")
                    stacks[st] += int(n)
            else:
                stacks = fold(s.stdout)
                folded.write_text("".join(f"{k} {v}\n" for k, v in stacks.items()))
        svg = out / "flame_gait.svg"
        if flame:
            g = subprocess.run([flame, "--title", "GaitSkeleton monolithic walk (gait_bench controls_sim), perf",
                                str(folded)], capture_output=True, text=True)
            if g.returncode != 0:
                raise Fail(f"inferno-flamegraph failed: {last_line(g.stderr)}")
            svg.write_text(g.stdout)
    except Fail as e:
        sys.stderr.write(f"{PROG}: error: {e}\n")
        return 1

    total, own, incl = shares(stacks)
    lines = [f"{PROG}: {n_samples} samples at {args.freq} Hz (user space), {args.repeats} half cycles of the walk at "
             f"{args.step * 1e3:g} ms steps, rtol {args.rtol:g}", f"gait_bench: {run}"]
    if counted:
        n, steps = counted
        lines.append(f"callgrind, one half cycle: {n} right-hand sides by the integrator over {steps} communication "
                     f"steps, {n / steps:.1f} per step (plus one checked evaluation at each step's end)")
    else:
        lines.append("(no valgrind/callgrind_annotate, or its output not understood: right-hand sides not counted)")
    lines += ["", "stiffness along the walk (the monolithic Jacobian by forward differences at every step):"] + stiff
    lines += ["",
             f"top {args.top} by self share (the function's own code, inlined callees included):"]
    lines += [f"{100 * n / total:6.2f} %  {short(k)}" for k, n in own.most_common(args.top)]
    lines += ["", f"top {args.top} by inclusive share (the function and everything it calls):"]
    lines += [f"{100 * n / total:6.2f} %  {short(k)}" for k, n in incl.most_common(args.top)]
    text = "\n".join(lines) + "\n"
    (out / "profile_gait.txt").write_text(text)
    print(text)
    print(f"wrote {out / 'profile_gait.txt'}, {out / 'flame_gait.folded'}"
          + (f", {out / 'flame_gait.svg'}" if flame else " (no inferno-flamegraph: no SVG; `cargo install inferno`)"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
