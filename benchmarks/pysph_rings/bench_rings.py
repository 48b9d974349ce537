"""Side-by-side throughput: our ``rubber_rings`` scene against PySPH's colliding-rings example.

PySPH: ``pysph/examples/solid_mech/rings.py`` (Gray, Monaghan & Swift 2001), unchanged:
inner radius 0.03, outer 0.04, dx = 0.0005, hdx = 1.5, cubic spline, E = 1e7, nu = 0.3975,
rho = 1, fixed dt = 1e-8, its ElasticSolidsScheme (EPEC integrator, 2 force evaluations per
step). This gives N = 17592.

Ours: ``sph run rubber_rings`` (the same code path, ``sph.run.run_scene``) set to the same
lattice in units of the spacing: ``spacing = 0.05`` (outer/spacing = 80, inner/spacing = 60,
like PySPH's 0.04/0.0005 and 0.03/0.0005), ``smoothing.eta = 1.5`` (PySPH's hdx: the same
kernel support, 2h = 3 dx), ``separation = 8.2`` (PySPH's centre distance 0.082 = 2.05 outer
radii). This gives N = 17608 (our lattice keeps r <= outer and is symmetric; PySPH's keeps
r < outer on a grid from -ro to ro - dx).

Both run a fixed number of steps (``--steps``) from t = 0. Only the time-stepping loop is
timed: from the start of the first step to the end of the last (PySPH: around
``Integrator.step``; ours: around ``Simulation.step``), so the set-up, code generation /
compilation, the initial force evaluation and the output are excluded. particle-steps/s =
N * steps / loop wall time. PySPH's set-up time (which includes generating and compiling its
Cython code on the first run in a fresh cache) is reported separately; so is our first
process with an empty Numba cache (``NUMBA_CACHE_DIR`` set to a new folder: every kernel
compiles). The timed runs of ours load the kernels from the on-disk cache (a warm-up process
per thread count fills it first), and PySPH's load its compiled modules from its cache.

Each configuration runs in a fresh process, ``--repeats`` times, interleaved (ours, PySPH,
ours, PySPH, ...) so that both codes see the same load from other jobs on the machine; the
best and the median are reported, with the load average (``uptime``) at each run.

Extra row (not PySPH's example as shipped): PySPH's same scheme with its ``PECIntegrator``
(one force evaluation per step, like our kick-drift-kick), to separate the integrator's cost
from the per-evaluation cost.

    python benchmarks/pysph_rings/bench_rings.py [--steps 50] [--repeats 3] [--threads 1 2]
        [--pysph-python /work/pysph_venv/bin/python] [--ours-python PYTHON]

Writes benchmarks/pysph_rings/results.json.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
DEFAULT_PYSPH_PYTHON = "/work/pysph_venv/bin/python"
PYSPH_INSTALL = ("python3.11 -m venv /work/pysph_venv && /work/pysph_venv/bin/pip install pysph "
                 "&& /work/pysph_venv/bin/pip install 'numpy<2.4'")

# our scene set to PySPH's rings geometry in units of the lattice spacing
OURS_OVERRIDES = ["initial_conditions.parameters.spacing=0.05",
                  "initial_conditions.parameters.separation=8.2",
                  "smoothing.eta=1.5",
                  "output.snapshots=false", "output.xdmf=false"]

OURS_CHILD = r"""
import json, os, sys, tempfile, time
import numba, numpy
import sph
import sph.simulation as simmod
from sph.scene import load_scene
from sph.run import run_scene

steps = int(sys.argv[1])
overrides = sys.argv[2:] + [f"stop.max_steps={steps}"]
marks = {}
_step = simmod.Simulation.step

def step(self, dt=None):
    if "t0" not in marks:
        marks["t0"] = time.perf_counter()
        marks["c0"] = time.process_time()
    _step(self, dt)
    marks["t1"] = time.perf_counter()
    marks["c1"] = time.process_time()

simmod.Simulation.step = step
t_start = time.perf_counter()
scene = load_scene("rubber_rings", overrides)
s = run_scene(scene, tempfile.mkdtemp(prefix="bench_rings_ours_"))
loop = marks["t1"] - marks["t0"]
print("RESULT " + json.dumps({
    "n": s["n_particles"], "steps": s["steps"], "t_end": s["t_end"],
    "loop_s": loop, "loop_cpu_s": marks["c1"] - marks["c0"],
    "startup_s": marks["t0"] - t_start,
    "summary_wall_time_s": s["wall_time_s"],
    "summary_particle_steps_per_s": s["particle_steps_per_s"],
    "threads": s["threads"], "numba_threads": numba.get_num_threads(),
    "mean_neighbours": s["mean_neighbours"], "termination": s["termination"],
    "energy_error": s["energy_error"], "sph_file": sph.__file__,
    "numba_version": numba.__version__, "numpy_version": numpy.__version__}))
"""

PYSPH_CHILD = r"""
import json, os, sys, time
t_start = time.perf_counter()
import numpy, pysph
from pysph.examples.solid_mech.rings import Rings
from pysph.sph.solid_mech.basic import ElasticSolidsScheme
from pysph.sph.integrator import PECIntegrator

steps, outdir, openmp, integrator = int(sys.argv[1]), sys.argv[2], sys.argv[3] == "1", sys.argv[4]


class RingsPEC(Rings):
    # PySPH's rings with its one-evaluation predictor-corrector (the example uses EPEC)
    def create_scheme(self):
        s = ElasticSolidsScheme(elastic_solids=["solid"], solids=[], dim=2)
        s.configure_solver(dt=self.dt, tf=self.tf, pfreq=500, integrator_cls=PECIntegrator)
        return s


app = Rings() if integrator == "epec" else RingsPEC()
argv = ["-q", "--disable-output", "-d", outdir, "--max-steps", str(steps), "--tf", "1.0",
        "--openmp" if openmp else "--no-openmp"]
t0 = time.perf_counter()
app.setup(argv)          # particles, scheme, code generation + compilation (or cache load)
t1 = time.perf_counter()
marks = {}
integ = app.solver.integrator
_step = integ.step

def step(t, dt):
    if "t0" not in marks:
        marks["t0"] = time.perf_counter()
        marks["c0"] = time.process_time()
    _step(t, dt)
    marks["t1"] = time.perf_counter()
    marks["c1"] = time.process_time()

integ.step = step
app.solver.solve(False)
pa = app.particles[0]
print("RESULT " + json.dumps({
    "n": int(pa.get_number_of_particles()), "steps": int(app.solver.count),
    "t_end": float(app.solver.t), "dt": float(app.solver.dt),
    "loop_s": marks["t1"] - marks["t0"], "loop_cpu_s": marks["c1"] - marks["c0"],
    "setup_s": t1 - t0, "import_s": t0 - t_start, "integrator": type(integ).__name__,
    "openmp": openmp, "omp_num_threads": os.environ.get("OMP_NUM_THREADS"),
    "pysph_version": pysph.__version__, "numpy_version": numpy.__version__}))
"""


def load_average():
    try:
        return os.getloadavg()[0]
    except OSError:
        return None


def uptime():
    try:
        return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    except OSError:
        return ""


def machine():
    model = ""
    try:
        for line in subprocess.run(["lscpu"], capture_output=True, text=True).stdout.splitlines():
            if line.startswith("Model name"):
                model = line.split(":", 1)[1].strip()
    except OSError:
        pass
    gcc = ""
    try:
        gcc = subprocess.run(["gcc", "--version"], capture_output=True, text=True).stdout.splitlines()[0]
    except (OSError, IndexError):
        pass
    return {"cpu": model or platform.processor(), "nproc": os.cpu_count(),
            "python": platform.python_version(), "gcc": gcc, "platform": platform.platform()}


def child(cmd, env, timeout=900):
    before, load_before = uptime(), load_average()
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=timeout)
    lines = [l for l in proc.stdout.splitlines() if l.startswith("RESULT ")]
    if proc.returncode != 0 or not lines:
        raise RuntimeError(f"{cmd[0]} failed (rc {proc.returncode}):\n{proc.stdout[-2000:]}\n"
                           f"{proc.stderr[-4000:]}")
    row = json.loads(lines[-1][len("RESULT "):])
    row["particle_steps_per_s"] = row["n"] * row["steps"] / row["loop_s"]
    row["uptime_before"] = before
    row["load1_before"] = load_before
    row["load1_after"] = load_average()
    return row


def ours(python, threads, steps, cache_dir=None):
    env = dict(os.environ, PYTHONPATH=REPO, NUMBA_NUM_THREADS=str(threads),
               OMP_NUM_THREADS=str(threads))
    if cache_dir:   # an empty Numba cache: the first process compiles every kernel
        env["NUMBA_CACHE_DIR"] = cache_dir
    return child([python, "-c", OURS_CHILD, str(steps)] + OURS_OVERRIDES, env)


def pysph(python, threads, steps, home, integrator="epec"):
    # a private HOME holds PySPH's (and compyle's) cache of generated and compiled code
    env = dict(os.environ, HOME=home, OMP_NUM_THREADS=str(threads))
    env.pop("PYTHONPATH", None)
    out = tempfile.mkdtemp(prefix="bench_rings_pysph_")
    return child([python, "-c", PYSPH_CHILD, str(steps), out, "1" if threads > 1 else "0",
                  integrator], env)


def pysph_versions(python):
    code = ("import json, importlib.metadata as m\n"
            "v = {}\n"
            "for p in ('pysph', 'compyle', 'cyarray', 'Cython', 'numpy', 'mako'):\n"
            "    try: v[p] = m.version(p)\n"
            "    except m.PackageNotFoundError: v[p] = None\n"
            "print(json.dumps(v))")
    proc = subprocess.run([python, "-c", code], capture_output=True, text=True)
    return json.loads(proc.stdout) if proc.returncode == 0 else {"error": proc.stderr[-2000:]}


def stats(rows):
    rates = [r["particle_steps_per_s"] for r in rows]
    return {"best_particle_steps_per_s": max(rates),
            "median_particle_steps_per_s": statistics.median(rates),
            "best_loop_s": min(r["loop_s"] for r in rows),
            "median_loop_cpu_s": statistics.median(r["loop_cpu_s"] for r in rows),
            "n": rows[0]["n"], "steps": rows[0]["steps"],
            "load1_before": [r["load1_before"] for r in rows],
            "load1_after": [r["load1_after"] for r in rows]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=50)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--pysph-python", default=DEFAULT_PYSPH_PYTHON)
    ap.add_argument("--ours-python", default=sys.executable)
    ap.add_argument("--no-cold-compile", action="store_true",
                    help="skip timing our first process with an empty Numba cache")
    ap.add_argument("--no-pec", action="store_true", help="skip the extra PySPH PEC row")
    ap.add_argument("--pysph-home", help="reuse this HOME (PySPH's code cache) instead of a "
                    "fresh one; the first-run set-up then does not include compilation")
    ap.add_argument("--out", default=os.path.join(HERE, "results.json"))
    args = ap.parse_args()

    result = {"benchmark": "pysph_rings", "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
              "machine": machine(), "uptime_start": uptime(), "steps": args.steps,
              "repeats": args.repeats, "ours_overrides": OURS_OVERRIDES}
    result["ours_versions"] = json.loads(subprocess.run(
        [args.ours_python, "-c", "import json, numba, numpy; print(json.dumps({'numba': "
         "numba.__version__, 'numpy': numpy.__version__}))"],
        capture_output=True, text=True, env=dict(os.environ, PYTHONPATH=REPO)).stdout)

    have_pysph = os.path.exists(args.pysph_python)
    if have_pysph:
        result["pysph_versions"] = pysph_versions(args.pysph_python)
        have_pysph = result["pysph_versions"].get("pysph") is not None
    if not have_pysph:
        msg = (f"PySPH is NOT installed at {args.pysph_python}: only our code is timed. "
               f"Install it with: {PYSPH_INSTALL}")
        print(msg, file=sys.stderr)
        result["pysph_error"] = msg

    if args.pysph_home:
        home = args.pysph_home
        result["pysph_cache_home"] = f"reused {home}: first-run set-up may be a cache load"
    else:
        home = tempfile.mkdtemp(prefix="bench_rings_pysph_home_")
        result["pysph_cache_home"] = "fresh temporary HOME (code generated and compiled in this run)"

    # warm-up / compile: one process per configuration, 1 step; PySPH's set-up here includes
    # generating and compiling its code (fresh cache); ours fills the Numba cache if empty
    configs = [("ours", t, "kdk") for t in args.threads]
    if have_pysph:
        configs += [("pysph", t, "epec") for t in args.threads]
        if not args.no_pec:
            configs.append(("pysph", 1, "pec"))
    compile_rows = []
    if not args.no_cold_compile:
        t0 = time.perf_counter()
        row = ours(args.ours_python, 1, 1, tempfile.mkdtemp(prefix="bench_rings_numba_"))
        row.update({"code": "ours", "threads": 1, "integrator": "kdk", "cold_numba_cache": True,
                    "process_wall_s": time.perf_counter() - t0})
        compile_rows.append(row)
        print("cold compile ours 1 kdk", f"process {row['process_wall_s']:.1f} s",
              f"setup {row['startup_s']:.1f} s", flush=True)
    for code, t, integ in configs:
        t0 = time.perf_counter()
        row = ours(args.ours_python, t, 1) if code == "ours" else \
            pysph(args.pysph_python, t, 1, home, integ)
        row.update({"code": code, "threads": t, "integrator": integ,
                    "process_wall_s": time.perf_counter() - t0})
        compile_rows.append(row)
        print("warm-up", code, t, integ, f"process {row['process_wall_s']:.1f} s",
              f"setup {row.get('setup_s', row.get('startup_s')):.1f} s", flush=True)
    result["first_run"] = compile_rows

    runs = {f"{c}_{integ}_{t}t": [] for c, t, integ in configs}
    for rep in range(args.repeats):
        for code, t, integ in configs:
            row = ours(args.ours_python, t, args.steps) if code == "ours" else \
                pysph(args.pysph_python, t, args.steps, home, integ)
            runs[f"{code}_{integ}_{t}t"].append(row)
            print(f"rep {rep} {code:5s} {integ} {t}t: N={row['n']} steps={row['steps']} "
                  f"loop {row['loop_s']:.2f} s -> {row['particle_steps_per_s']:.4g} "
                  f"particle-steps/s (load {row['load1_before']:.2f})", flush=True)
            result["runs"] = runs
            with open(args.out, "w") as f:
                json.dump(result, f, indent=2)
    result["summary"] = {k: stats(v) for k, v in runs.items()}
    result["uptime_end"] = uptime()
    with open(args.out, "w") as f:
        json.dump(result, f, indent=2)
    print(json.dumps(result["summary"], indent=2))
    if not have_pysph:
        print("PySPH was not run (not installed); see pysph_error in results.json", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
