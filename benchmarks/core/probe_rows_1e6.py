"""Session 17 probe (issue 24; results in benchmarks/impact/profile_s17_1e6.json). CHECKPOINT=path of a
1e6 Fig. 4 run's checkpoint.npz (from `sph run`; not in the repository, 670 MB).
limit_level_contrast on the 1e6 state with the lists in their rows: fixed width 985
(as the run had them; old code) against rows sized to their lists (new code)."""
import os, sys, time
import numpy as np
tree, tag = sys.argv[1], sys.argv[2]      # usage: CHECKPOINT=... probe_rows_1e6.py TREE TAG
sys.path.insert(0, tree)
from sph import individual_steps as ist
from sph.kernels import SUPPORT
z = np.load(os.environ["CHECKPOINT"])
pos = z["particle/position"]; h = z["particle/smoothing_length"]
count = z["neighbours/count"]; flat = z["neighbours/lists"]; cap = int(z["neighbours/capacity"])
n = pos.shape[0]
rows = np.repeat(np.arange(n), count); off = np.concatenate([[0], np.cumsum(count)])
col = np.arange(flat.size) - off[rows]
new_api = "neighbour_start" in ist.limit_level_contrast.py_func.__code__.co_varnames
if new_api:
    from sph.neighbours import row_layout, ROW_HEADROOM, ROW_SLACK
    width = cap if tag.endswith("fixed") else None
    start = row_layout(np.full(n, cap, np.int64) if width else (count * ROW_HEADROOM).astype(np.int64) + ROW_SLACK)
    nb = np.zeros(int(start[-1]), np.int32); nb[start[rows] + col] = flat
    lists = (nb, start)
else:
    nb = np.zeros((n, cap + 1), np.int32); nb[rows, col] = flat
    lists = (nb,)
level0 = z["array/time_level"].copy()
active = np.flatnonzero(level0 >= 4); tick = ist.CYCLE_TICKS >> 4
rng = np.random.default_rng(1)
level = level0.copy(); sub = active[rng.random(active.size) < 0.05]; level[sub] = np.minimum(level[sub] + 1, 6)
starts = np.zeros(n, np.bool_); starts[active] = True
tb = np.zeros(n, np.int64); nl = (ist.CYCLE_TICKS >> level0).astype(np.int64)
ist.limit_level_contrast(active[:10], starts, tick, 2, level.copy(), tb, nl.copy(), pos, h, *lists, count, SUPPORT)
best = 1e9
for rep in range(3):
    lv, l2 = level.copy(), nl.copy()
    s = time.perf_counter()
    ist.limit_level_contrast(active, starts, tick, 2, lv, tb, l2, pos, h, *lists, count, SUPPORT)
    best = min(best, time.perf_counter() - s)
print(f"{tag}: {best:.3f} s, list slots {lists[0].size / n:.0f} per particle")
np.savez(os.path.join(os.environ.get("OUT", "."), f"lcr_{tag}.npz"), level=lv, length=l2)
