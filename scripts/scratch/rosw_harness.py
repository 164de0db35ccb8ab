# Scratch (prototype, not shipped): ROS34PW2 with the structured W against RKC on the walk; see the README, "A W-method with a structured W".
"""Scratch: the W-method vs RKC on the walk's first 0.2 s (error vs converged reference, RHS/step, CPU)."""
import sys, json, subprocess, tempfile, itertools
from pathlib import Path
import numpy as np
ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
import wp_gait as wg
from movesim.gait.controls import Controls
from movesim.bench import grid, controls_file

controls = Controls.load(wg.CONTROLS)
W = 0.2
T = 0.21  # a little past the window
tmp = tempfile.mkdtemp(prefix="gaitw-")
ref_path = Path(tempfile.gettempdir()) / "rosw_gait_ref.npy"

def run(step, rtol, rates, solver, repeats=1, env=None, duration=T):
    t = grid(duration, step)
    cf = Path(tmp) / "controls.txt"
    controls_file(cf, controls, t, rates)
    import os
    e = dict(os.environ); e.update(env or {})
    p = subprocess.run([str(wg.EXE), "--only", "controls_sim", "--controls", str(cf), "--rtol", f"{rtol:g}", "--repeats",
                        str(repeats), "--solver", solver, "--dump", str(Path(tmp) / "run_")], capture_output=True, text=True, env=e)
    if p.returncode != 0:
        raise RuntimeError(p.stderr[-500:])
    d = next(json.loads(x) for x in p.stdout.splitlines() if x.startswith("{"))
    q = np.loadtxt(Path(tmp) / "run_controls_sim.txt", ndmin=2)
    return d, q, t

if not ref_path.exists():
    d, q, t = run(1e-5, 1e-11, True, "dopri5", duration=T)
    np.save(ref_path, q)
qr = np.load(ref_path)
tr = grid(T, 1e-5)

def err(q, step):
    t = grid(controls.duration, step)[1:len(q) + 1]
    m = t <= W + 1e-12
    k = wg.on_ref(t[m], tr, 1e-5)
    if t[m][-1] < W - 1e-9: return float("nan")
    return float(np.max(wg.joint_error_deg(q[m], qr[k - 1])))

if __name__ == "__main__":
    solvers = sys.argv[1].split(",")
    steps = [float(x) for x in sys.argv[2].split(",")]
    rtols = [float(x) for x in sys.argv[3].split(",")]
    rates_l = [r == "1" for r in sys.argv[4].split(",")] if len(sys.argv) > 4 else [True]
    reps = int(sys.argv[5]) if len(sys.argv) > 5 else 3
    for solver, h, rtol, rates in itertools.product(solvers, steps, rtols, rates_l):
        try:
            d, q, t = run(h, rtol, rates, solver, reps, duration=controls.duration)
        except RuntimeError as ex:
            print(solver, h, rtol, rates, "FAIL", str(ex)[-200:]); continue
        n = d["steps"]
        print(f"{solver:6s} h={h*1e3:g}ms rtol={rtol:.0e} rates={int(rates)} err={err(q, h):.3e} deg  cpu/sim-s={np.mean(d['cpu_s'])/d['t_reached']*1e3:.2f} ms wall/sim-s={d['median_s']/d['t_reached']*1e3:.2f} ms "
              f"rhs/step={d.get('rhs_per_step', float('nan')):.2f} acc={d.get('accepted')} rej={d.get('rejected')} W={d.get('rho_estimates')} "
              f"Wskel={d.get('w_skeleton_accels', 0)/n:.2f}/step Wmusc={d.get('w_muscle_sets', 0)/n:.2f}/step err_msg={d['error'][:80]}", flush=True)
