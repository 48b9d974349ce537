"""Session 17 probe (issue 24; results in benchmarks/impact/profile_s17_1e6.json). CHECKPOINT=path of a
1e6 Fig. 4 run's checkpoint.npz (from `sph run`; not in the repository, 670 MB).
The fluid density pass on the 1e6 state (t = 39.6 s), all particles active, with the lists
in rows of the run's fixed width 985 against rows sized to their lists (the same code)."""
import os, sys, time
import numpy as np
sys.path.insert(0, os.environ.get("TREE", "."))
from sph.scene import load_scene
from sph.run import build_simulation
from sph.scheme import fluid
from sph.neighbours import row_layout, ROW_HEADROOM, ROW_SLACK
small = build_simulation(load_scene("impact", ["impact.n_target=300", "impact.target_type=hydro"]))
z = np.load(os.environ["CHECKPOINT"])
g = lambda k: np.ascontiguousarray(z[k])
pos, vel, m, h, rho = (g("particle/" + k) for k in ("position", "velocity", "mass", "smoothing_length", "density"))
count = g("neighbours/count"); flat = g("neighbours/lists"); cap = int(z["neighbours/capacity"])
n = pos.shape[0]
rows = np.repeat(np.arange(n), count); off = np.concatenate([[0], np.cumsum(count)])
col = np.arange(flat.size) - off[rows]
active = np.arange(n)
for tag, caps in (("fixed 985", np.full(n, cap, np.int64)), ("sized", (count * ROW_HEADROOM).astype(np.int64) + ROW_SLACK),
                  ("fixed 985", np.full(n, cap, np.int64)), ("sized", (count * ROW_HEADROOM).astype(np.int64) + ROW_SLACK)):
    start = row_layout(caps); nb = np.zeros(int(start[-1]), np.int32); nb[start[rows] + col] = flat
    out = [np.zeros(n) for _ in range(3)] + [np.zeros(n, np.int64)]
    args = (small.kernel, small.density_grad_h, 3, small.density_mode, pos, vel, m, h, rho.copy(), nb, start, count,
            np.zeros(n), out[0], out[1], out[2], out[3], active)
    fluid.fluid_density_pass(*args)
    best = 1e9
    for _ in range(3):
        s = time.perf_counter(); fluid.fluid_density_pass(*args); best = min(best, time.perf_counter() - s)
    print(f"{tag}: {best:.3f} s  (div sum {out[1].sum():.6e})")
    del nb
