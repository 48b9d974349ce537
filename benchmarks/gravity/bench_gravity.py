"""Force error versus cost of the tree self-gravity (sph.gravity.tree), against direct summation.

Usage (from the repository root):

    NUMBA_NUM_THREADS=2 .venv/bin/python benchmarks/gravity/bench_gravity.py \
        [--quick] [--max-n 1000000] [-o benchmarks/gravity/results.json]

Sections
--------
compile   first call of every kernel in a fresh process with an empty Numba cache
          (compile time) and with the warm on-disk cache (load time)
theta     median / 99th-percentile / maximum relative force error
          |a_tree - a_direct| / |a_direct| and wall time versus theta, N = 1e4, for
          (a) a uniform sphere (sph.setup.bodies shells) and (b) a clumpy debris field
tuning    leaf_size / group_size at N = 1e4 and the default theta, one thread, CPU time
threads   N = 1e4 and 1e5 at the default theta with 1 and 2 threads
scaling   N = 1e4 .. max_n at the default theta; the direct reference is computed for a
          random subset of 1000 particles (all N when N <= 2e4); the direct-sum time for all
          N is extrapolated from the subset as t_subset N / 1000 when not measured

Distributions (SI: R = 10 km, rho = 2700 kg/m^3)
-------------------------------------------------
uniform  shells generator, equal density, h = 1.2 (V_i)^(1/3) (sph.kernels eta)
clumpy   70 % of the particles in 5 Plummer spheres (scale radii 0.02-0.1 R, truncated at
         10 scale radii, centres uniform within 0.7 R), 30 % scattered uniformly in a sphere
         of radius R; equal masses; h = half the distance to the 58th neighbour (the mean
         number of neighbours inside 2h of a 3D cubic-spline SPH run with eta = 1.2)
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, ROOT)

from sph.gravity import tree as gravity  # noqa: E402
from sph.setup.bodies import particle_spacing, sphere_particles  # noqa: E402

RADIUS = 1.0e4
DENSITY = 2700.0
G = gravity.GRAVITATIONAL_CONSTANT
THETAS = (0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 1.0)
N_NEIGHBOURS = 58


def uniform_sphere(n, seed=0):
    position, volume = sphere_particles(RADIUS, n, dim=3, method="shells", seed=seed)
    mass = DENSITY * volume
    smoothing_length = 1.2 * volume ** (1.0 / 3.0)
    return position, mass, smoothing_length


def clumpy_field(n, seed=0):
    from scipy.spatial import cKDTree
    rng = np.random.default_rng(seed)
    n_clumped = int(0.7 * n)
    n_clumps = 5
    scale = RADIUS * rng.uniform(0.02, 0.1, n_clumps)
    centre_dir = rng.normal(size=(n_clumps, 3))
    centre_dir /= np.linalg.norm(centre_dir, axis=1)[:, None]
    centres = centre_dir * (0.7 * RADIUS * rng.random(n_clumps) ** (1.0 / 3.0))[:, None]
    which = rng.integers(0, n_clumps, n_clumped)
    # Plummer radii by inverting the cumulative mass M(<r)/M = r^3 / (r^2 + a^2)^(3/2),
    # truncated at 10 a
    u_max = 10.0**3 / (10.0**2 + 1.0) ** 1.5
    u = rng.random(n_clumped) * u_max
    r = scale[which] / np.sqrt(u ** (-2.0 / 3.0) - 1.0)
    direction = rng.normal(size=(n_clumped, 3))
    direction /= np.linalg.norm(direction, axis=1)[:, None]
    clumped = centres[which] + direction * r[:, None]
    n_field = n - n_clumped
    direction = rng.normal(size=(n_field, 3))
    direction /= np.linalg.norm(direction, axis=1)[:, None]
    field = direction * (RADIUS * rng.random(n_field) ** (1.0 / 3.0))[:, None]
    position = np.vstack((clumped, field))
    mass = np.full(n, DENSITY * 4.0 / 3.0 * np.pi * RADIUS**3 / n)
    distance, _ = cKDTree(position).query(position, k=N_NEIGHBOURS + 1, workers=1)
    smoothing_length = 0.5 * distance[:, -1]
    return position, mass, smoothing_length


DISTRIBUTIONS = {"uniform_sphere": uniform_sphere, "clumpy_debris": clumpy_field}


def relative_errors(acc, acc_ref):
    return np.linalg.norm(acc - acc_ref, axis=1) / np.linalg.norm(acc_ref, axis=1)


def error_summary(acc, acc_ref, pot, pot_ref):
    e = relative_errors(acc, acc_ref)
    ep = np.abs(pot - pot_ref) / np.abs(pot_ref)
    return {"force_median": float(np.median(e)), "force_p99": float(np.percentile(e, 99)),
            "force_max": float(e.max()), "potential_median": float(np.median(ep)),
            "potential_max": float(ep.max())}


def timed_tree(position, mass, h, theta, repeats, cpu_times=None, **options):
    """Wall times of repeated tree calls; CPU times (all threads) go to ``cpu_times``."""
    n = position.shape[0]
    acc = np.empty((n, 3))
    pot = np.empty(n)
    times = []
    for _ in range(repeats):
        c0 = time.process_time()
        t0 = time.perf_counter()
        gravity.compute_gravity(position, mass, h, G, theta, acc, pot, **options)
        times.append(time.perf_counter() - t0)
        if cpu_times is not None:
            cpu_times.append(time.process_time() - c0)
    return acc, pot, times


def compile_times():
    """First call in fresh processes: empty cache (compile) and warm cache (load)."""
    code = ("import time, numpy as np; t0 = time.perf_counter(); "
            "from sph.gravity import tree as g; t1 = time.perf_counter(); "
            "x = np.random.default_rng(0).random((2000, 3)); m = np.ones(2000); "
            "h = np.full(2000, 0.05); a = np.empty((2000, 3)); p = np.empty(2000); "
            "t2 = time.perf_counter(); g.compute_gravity(x, m, h, 1.0, 0.5, a, p); "
            "t3 = time.perf_counter(); g.compute_gravity(x, m, h, 1.0, 0.5, a, p); "
            "t4 = time.perf_counter(); g.direct_gravity(x, m, h, 1.0, a, p); "
            "t5 = time.perf_counter(); g.direct_gravity(x, m, h, 1.0, a, p); "
            "t6 = time.perf_counter(); "
            "print(t1 - t0, t3 - t2, t4 - t3, t5 - t4, t6 - t5)")
    out = {}
    with tempfile.TemporaryDirectory() as cache:
        for label in ("empty_cache", "warm_cache"):
            env = dict(os.environ, NUMBA_CACHE_DIR=cache, PYTHONPATH=ROOT)
            res = subprocess.run([sys.executable, "-c", code], env=env, cwd=ROOT,
                                 capture_output=True, text=True, check=True)
            t = [float(v) for v in res.stdout.split()]
            out[label] = {"import_s": t[0], "tree_first_call_s": t[1],
                          "tree_second_call_s": t[2], "direct_first_call_s": t[3],
                          "direct_second_call_s": t[4], "n": 2000}
    return out


def machine():
    model = "unknown"
    try:
        lscpu = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
        for line in lscpu.splitlines():
            if line.startswith("Model name"):
                model = line.split(":", 1)[1].strip()
    except OSError:
        pass
    import numba
    return {"cpu_model": model, "nproc": os.cpu_count(), "platform": platform.platform(),
            "python": platform.python_version(), "numba": numba.__version__,
            "numba_threads": numba.get_num_threads(),
            "note": "shared machine: other jobs ran at the same time; wall times are the "
                    "median of repeats and can vary by ~30 % between runs"}


def theta_scan(n, repeats):
    results = []
    for name, make in DISTRIBUTIONS.items():
        position, mass, h = make(n)
        acc_ref = np.empty((n, 3))
        pot_ref = np.empty(n)
        gravity.direct_gravity(position, mass, h, G, acc_ref, pot_ref)  # warm-up
        t0 = time.perf_counter()
        gravity.direct_gravity(position, mass, h, G, acc_ref, pot_ref)
        t_direct = time.perf_counter() - t0
        for theta in THETAS:
            cpu = []
            acc, pot, times = timed_tree(position, mass, h, theta, repeats, cpu)
            row = {"distribution": name, "n": n, "theta": theta,
                   "tree_time_median_s": float(np.median(times)),
                   "tree_cpu_median_s": float(np.median(cpu)),
                   "tree_time_min_s": float(np.min(times)), "direct_time_s": t_direct}
            row.update(error_summary(acc, acc_ref, pot, pot_ref))
            results.append(row)
            print(json.dumps(row), flush=True)
    return results


def thread_scan(sizes, repeats):
    import numba
    results = []
    max_threads = numba.get_num_threads()
    for n in sizes:
        position, mass, h = uniform_sphere(n)
        for threads in sorted({1, max_threads}):
            numba.set_num_threads(threads)
            cpu = []
            _, _, times = timed_tree(position, mass, h, gravity.DEFAULT_THETA, repeats, cpu)
            row = {"distribution": "uniform_sphere", "n": n, "threads": threads,
                   "theta": gravity.DEFAULT_THETA,
                   "tree_time_median_s": float(np.median(times)),
                   "tree_cpu_median_s": float(np.median(cpu))}
            results.append(row)
            print(json.dumps(row), flush=True)
        numba.set_num_threads(max_threads)
    return results


def tuning(n, repeats):
    """leaf_size / group_size at N = 1e4, default theta, one thread: CPU time and error."""
    import numba
    results = []
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    for name, make in DISTRIBUTIONS.items():
        position, mass, h = make(n)
        acc_ref = np.empty((n, 3))
        pot_ref = np.empty(n)
        gravity.direct_gravity(position, mass, h, G, acc_ref, pot_ref)
        for leaf_size, group_size in ((8, 1), (16, 1), (8, 32), (16, 32), (16, 64), (32, 64),
                                      (16, 128)):
            cpu = []
            acc, pot, _ = timed_tree(position, mass, h, gravity.DEFAULT_THETA, repeats, cpu,
                                     leaf_size=leaf_size, group_size=group_size)
            row = {"distribution": name, "n": n, "theta": gravity.DEFAULT_THETA,
                   "leaf_size": leaf_size, "group_size": group_size, "threads": 1,
                   "tree_cpu_median_s": float(np.median(cpu))}
            row.update(error_summary(acc, acc_ref, pot, pot_ref))
            results.append(row)
            print(json.dumps(row), flush=True)
    numba.set_num_threads(threads)
    return results


def scaling(sizes, n_subset=1000):
    results = []
    rng = np.random.default_rng(1)
    for name, make in DISTRIBUTIONS.items():
        for n in sizes:
            position, mass, h = make(n)
            repeats = 5 if n <= 1e5 else 2
            cpu = []
            acc, pot, times = timed_tree(position, mass, h, gravity.DEFAULT_THETA, repeats, cpu)
            if n <= 20000:
                subset = np.arange(n)
            else:
                subset = np.sort(rng.choice(n, n_subset, replace=False))
            t0 = time.perf_counter()
            acc_ref, pot_ref = gravity.direct_gravity_at(subset, position, mass, h, G)
            t_subset = time.perf_counter() - t0
            row = {"distribution": name, "n": n, "theta": gravity.DEFAULT_THETA,
                   "tree_time_median_s": float(np.median(times)),
                   "tree_cpu_median_s": float(np.median(cpu)),
                   "n_reference": int(subset.size),
                   "direct_time_s": t_subset * n / subset.size,
                   "direct_time_measured": bool(subset.size == n)}
            row.update(error_summary(acc[subset], acc_ref, pot[subset], pot_ref))
            results.append(row)
            print(json.dumps(row), flush=True)
    return results


# --- issue 13 item 3: thread scaling, tree reuse, active particles -----------------------

def debris_state(path):
    """Positions, masses, h and velocities of a post-impact snapshot (sph run impact)."""
    from sph.io.snapshot import read_snapshot
    p, attrs = read_snapshot(path)
    return (np.ascontiguousarray(p.position), np.ascontiguousarray(p.mass),
            np.ascontiguousarray(p.smoothing_length), np.ascontiguousarray(p.velocity),
            float(attrs["time"]))


def static_split_share(group_work):
    """Share of the work that numba's default (static, contiguous halves) prange schedule
    gives the busier of 2 threads: 0.5 is perfect balance, the speed-up limit is 1/share."""
    w = np.asarray(group_work, dtype=float)
    first = w[: (w.size + 1) // 2].sum() / w.sum()
    return max(first, 1.0 - first)


def timed_walks(position, mass, h, threads_list, repeats, chunk):
    """Interleaved wall times of full evaluations (build + walk) per thread count."""
    import numba
    acc = np.empty((position.shape[0], 3))
    pot = np.empty(position.shape[0])
    saved = gravity._WALK_CHUNK, gravity._MOMENTS_CHUNK
    gravity._WALK_CHUNK, gravity._MOMENTS_CHUNK = chunk, (chunk and saved[1])
    times = {t: [] for t in threads_list}
    cpu = {t: [] for t in threads_list}
    try:
        for _ in range(repeats):
            for t in threads_list:
                numba.set_num_threads(t)
                c0 = time.process_time()
                t0 = time.perf_counter()
                gravity.compute_gravity(position, mass, h, G, gravity.DEFAULT_THETA, acc, pot)
                times[t].append(time.perf_counter() - t0)
                cpu[t].append(time.process_time() - c0)
    finally:
        gravity._WALK_CHUNK, gravity._MOMENTS_CHUNK = saved
        numba.set_num_threads(max(threads_list))
    return times, cpu


def thread_scaling(n, repeats, debris_path=None):
    """1 vs 2 threads, interleaved, with the dynamic chunked schedule and with numba's
    static one (the schedule before issue 13); best and median wall time, and the
    machine-independent balance of the static split from the per-group work."""
    import numba
    fields = {"uniform_sphere": uniform_sphere(n)[:3], "clumpy_debris": clumpy_field(n)[:3]}
    if debris_path:
        fields["impact_debris"] = debris_state(debris_path)[:3]
    threads_list = [1, 2] if numba.get_num_threads() >= 2 else [1]
    results = []
    for name, (position, mass, h) in fields.items():
        solver = gravity.GravitySolver(G, gravity.DEFAULT_THETA)
        solver(position, mass, h)
        share = static_split_share(solver.last_group_work)
        for schedule, chunk in (("dynamic", gravity._WALK_CHUNK), ("static", 0)):
            times, cpu = timed_walks(position, mass, h, threads_list, repeats, chunk)
            for t in threads_list:
                row = {"distribution": name, "n": int(position.shape[0]), "threads": t,
                       "schedule": schedule, "repeats": repeats,
                       "wall_best_s": float(np.min(times[t])),
                       "wall_median_s": float(np.median(times[t])),
                       "cpu_median_s": float(np.median(cpu[t])),
                       "static_split_busier_share": share,
                       "interactions": int(solver.last_group_work.sum()),
                       "load_average_1min": os.getloadavg()[0]}
                results.append(row)
                print(json.dumps(row), flush=True)
    return results


def _errors_against(acc, reference):
    e = relative_errors(acc, reference)
    return float(np.median(e)), float(np.percentile(e, 99))


def reuse_scan(n, debris_path=None, fractions=(0.0, 0.1, 0.25, 0.5, 1.0, 2.0)):
    """Force error and cost of a refitted tree against how far the particles moved.

    The tree is built at t = 0; the particles then move as x0 + v t with t chosen so that
    the largest displacement is ``fraction`` leaf cells (TreeTopology.relative_displacement).
    Uniform sphere: random isotropic velocities (every particle leaves its cell in a random
    direction: the worst case for node overlap). Debris: the snapshot's own velocities.
    Reference: the direct sum at the moved positions; cost: interactions and CPU time of the
    refitted walk against a tree built at the moved positions.
    """
    fields = {}
    position, mass, h = uniform_sphere(n)
    velocity = np.random.default_rng(4).normal(size=position.shape)
    fields["uniform_sphere_random_motion"] = (position, mass, h, velocity)
    if debris_path:
        fields["impact_debris"] = debris_state(debris_path)[:4]
    results = []
    for name, (x0, mass, h, velocity) in fields.items():
        topology = gravity.TreeTopology.build(x0)
        unit = topology.relative_displacement(x0 + velocity)   # displacement per unit t
        nn = x0.shape[0]
        acc, pot = np.empty((nn, 3)), np.empty(nn)
        for fraction in fractions:
            moved = x0 + velocity * (fraction / unit)
            reference, pot_ref = np.empty((nn, 3)), np.empty(nn)
            gravity.direct_gravity(moved, mass, h, G, reference, pot_ref)
            row = {"distribution": name, "n": int(nn), "max_displacement_leaf_cells":
                   topology.relative_displacement(moved)}
            for label, topo in (("refit", topology), ("rebuilt", gravity.TreeTopology.build(moved))):
                c0 = time.process_time()
                work = gravity._evaluate(topo, moved, mass, h, G, gravity.DEFAULT_THETA, None,
                                         acc, pot)
                row[f"{label}_cpu_s"] = time.process_time() - c0
                row[f"{label}_interactions"] = int(work.sum())
                row[f"{label}_force_median"], row[f"{label}_force_p99"] = _errors_against(
                    acc, reference)
            results.append(row)
            print(json.dumps(row), flush=True)
    return results


def stage_costs(n, repeats):
    """CPU time of a fresh build + evaluation against a refit-only evaluation, and of an
    evaluation for 10 % / 1 % of the particles (targets), one thread, uniform sphere."""
    import numba
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    position, mass, h = uniform_sphere(n)
    acc, pot = np.empty((n, 3)), np.empty(n)
    rng = np.random.default_rng(6)
    solver = gravity.GravitySolver(G, gravity.DEFAULT_THETA, rebuild_displacement=np.inf)
    solver(position, mass, h)
    rows = {}
    cases = {"build_and_walk": lambda: gravity.compute_gravity(
                 position, mass, h, G, gravity.DEFAULT_THETA, acc, pot),
             "build_only": lambda: gravity.TreeTopology.build(position),
             "refit_and_walk": lambda: solver(position, mass, h)}
    for share in (0.1, 0.01):
        targets = np.sort(rng.choice(n, int(share * n), replace=False))
        cases[f"refit_and_walk_targets_{share:g}"] = (
            lambda t=targets: solver(position, mass, h, targets=t))
    for label, call in cases.items():
        cpu = []
        for _ in range(repeats):
            c0 = time.process_time()
            call()
            cpu.append(time.process_time() - c0)
        rows[label] = {"cpu_median_s": float(np.median(cpu)), "cpu_best_s": float(np.min(cpu))}
        print(label, json.dumps(rows[label]), flush=True)
    numba.set_num_threads(threads)
    return {"n": n, "threads": 1, "repeats": repeats, "cases": rows}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("-o", "--output",
                        default=os.path.join(ROOT, "benchmarks", "gravity", "results.json"))
    parser.add_argument("--quick", action="store_true", help="N <= 3e4 only, fewer repeats")
    parser.add_argument("--max-n", type=float, default=1e6)
    parser.add_argument("--sections", default="compile,theta,tuning,threads,scaling",
                        help="comma list; also: parallel (1 vs 2 threads, schedules), reuse "
                             "(error vs displacement since the build), stages (build / refit "
                             "/ targets cost)")
    parser.add_argument("--debris", help="post-impact snapshot (final.h5 of "
                                         "'sph run impact --set impact.n_target=3000')")
    parser.add_argument("--n-threads-test", type=float, default=1e5)
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    sections = args.sections.split(",")
    sizes = [n for n in (10_000, 30_000, 100_000, 300_000, 1_000_000) if n <= args.max_n]
    if args.quick:
        sizes = [n for n in sizes if n <= 30_000]
    report = {"machine": machine(), "default_theta": gravity.DEFAULT_THETA,
              "leaf_size": gravity.DEFAULT_LEAF_SIZE, "group_size": gravity.DEFAULT_GROUP_SIZE,
              "units": "SI", "timing": "wall = time.perf_counter; cpu = time.process_time "
                                       "summed over threads",
              "relative_force_error": "|a_tree - a_direct| / |a_direct| per particle",
              "example_spacing_m_at_1e4": particle_spacing(RADIUS, 10_000)}
    # warm every kernel once (compile or cache load) before anything is timed
    x, m, h = uniform_sphere(2000)
    gravity.compute_gravity(x, m, h, G, 0.5, np.empty((2000, 3)), np.empty(2000))
    gravity.direct_gravity(x, m, h, G, np.empty((2000, 3)), np.empty(2000))
    if "compile" in sections:
        report["compile"] = compile_times()
        print(json.dumps(report["compile"]), flush=True)
    if "theta" in sections:
        report["theta_scan"] = theta_scan(10_000, 3 if args.quick else 7)
    if "tuning" in sections:
        report["tuning"] = tuning(10_000, 3 if args.quick else 7)
    if "threads" in sections:
        report["threads"] = thread_scan([10_000] if args.quick else [10_000, 100_000], 5)
    if "scaling" in sections:
        report["scaling"] = scaling(sizes)
    if "parallel" in sections:
        report["thread_scaling"] = thread_scaling(int(args.n_threads_test), args.repeats,
                                                  args.debris)
    if "reuse" in sections:
        report["reuse"] = reuse_scan(10_000, args.debris)
    if "stages" in sections:
        report["stages"] = stage_costs(int(args.n_threads_test), args.repeats)
    with open(args.output, "w") as fh:
        json.dump(report, fh, indent=1)
    print("wrote", args.output)


if __name__ == "__main__":
    main()
