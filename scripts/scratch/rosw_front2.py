import sys, os
sys.argv = ['x']
exec(open(str(__import__('pathlib').Path(__file__).with_name('rosw_harness.py'))).read().split('if __name__')[0])
from movesim.bench import front, time_at
rows = []
for h in [5e-4, 1e-3, 2e-3, 4e-3, 8e-3]:
    for r in [1e-2, 1e-3, 1e-4]:
        d, q, t = run(h, r, True, os.environ.get("SOLVER", "rosw"), 10, duration=controls.duration)
        n = d['steps']
        rows.append((err(q, h), np.mean(d['cpu_s']) / d['t_reached'], d['rhs_per_step'] + 0.25 * d.get('w_skeleton_accels', 0) / n + 0.45 * d.get('w_muscle_sets', 0) / n, h, r, d['rejected']))
for x in rows: print(f"h={x[3]*1e3:g} rtol={x[4]:.0e} err={x[0]:.2e} cpu={x[1]*1e3:.1f} rhs_eq/step={x[2]:.2f} rej={x[5]}")
fr = front([(x[0], x[1]) for x in rows]); fe = front([(x[0], x[2] / x[3]) for x in rows])
print("cpu front", [f"{lv:g}: {(time_at(fr, lv)[0] or float('nan'))*1e3:.1f}" for lv in (0.1, 0.01, 0.001)], "rhs-eq/sim-s front", [f"{lv:g}: {(time_at(fe, lv)[0] or float('nan')):.0f}" for lv in (0.1, 0.01, 0.001)])
