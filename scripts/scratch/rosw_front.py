"""Scratch: interleaved sweep of RKC and the W-method (du/dt), fronts at 0.1..1e-4 deg (CPU mean and wall median)."""
import sys, random, json
sys.argv = ['x']
exec(open(str(__import__('pathlib').Path(__file__).with_name('rosw_harness.py'))).read().split('if __name__')[0])
from movesim.bench import front, time_at
steps = [1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 4e-3, 8e-3]
rtols = [1e-2, 1e-3, 1e-4, 1e-5, 1e-6]
solvers = sys.argv_solvers if hasattr(sys, 'argv_solvers') else ["rkc", "rosw"]
import os
reps = int(os.environ.get("REPS", "5"))
settings = [(s, h, r) for s in solvers for h in steps for r in rtols]
res = {}
for s, h, r in settings:
    d, q, t = run(h, r, True, s, 1, duration=controls.duration)
    res[(s, h, r)] = dict(err=err(q, h), rhs=d.get('rhs_per_step'), cpu=[], wall=[], reached=d['t_reached'],
                          wsk=d.get('w_skeleton_accels', 0) / d['steps'], wmu=d.get('w_muscle_sets', 0) / d['steps'])
for rnd in range(reps):
    order = settings[:]
    random.Random(rnd).shuffle(order)
    for key in order:
        d, q, t = run(key[1], key[2], True, key[0], 3, duration=controls.duration)
        res[key]['cpu'].append(np.mean(d['cpu_s']) / d['t_reached'])
        res[key]['wall'].append(d['median_s'] / d['t_reached'])
rows = []
for key, v in res.items():
    v['cpu_m'] = float(np.mean(v['cpu'])); v['wall_m'] = float(np.median(v['wall']))
    rows.append(dict(solver=key[0], step=key[1], rtol=key[2], **{k: v[k] for k in ('err', 'rhs', 'cpu_m', 'wall_m', 'reached', 'wsk', 'wmu')}))
json.dump(rows, open('out/rosw_front_rows.json', 'w'), indent=0)
for s in solvers:
    for r in rows:
        if r['solver'] == s:
            print(f"{s:5s} h={r['step']*1e3:5.2f}ms rtol={r['rtol']:.0e} err={r['err']:.2e} rhs/step={r['rhs']:.2f} W={r['wsk']:.2f}sk+{r['wmu']:.2f}mu cpu={r['cpu_m']*1e3:.2f}ms wall={r['wall_m']*1e3:.2f}ms reached={r['reached']:.3f}")
for metric in ('cpu_m', 'wall_m'):
    fr = {s: front([(r['err'], r[metric]) for r in rows if r['solver'] == s and np.isfinite(r['err'])]) for s in solvers}
    print(metric, " ".join(f"{lv:g}: " + " / ".join(f"{s} {time_at(fr[s], lv)[0]*1e3 if time_at(fr[s], lv)[0] else float('nan'):.1f}" for s in solvers) for lv in (0.1, 0.01, 0.001, 0.0001)))
