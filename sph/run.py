"""Run a scene: build the simulation, step it, write snapshots, checkpoints and the summary.

``run_scene(scene, outdir)`` is what ``sph run`` calls. It writes

* ``snapshot_NNNN.h5`` at the scene's ``output.snapshot_interval`` (plus an XDMF sidecar),
* ``final.h5`` -- the end state, the input of the handoff,
* ``diagnostics.csv`` -- conserved quantities and their errors at an interval of steps,
* ``checkpoint.npz`` -- the full integrator state at a cadence, for ``sph run --resume``,
* ``summary.json`` -- what happened: counts, errors, wall time, why it stopped.

Numerical trouble raises :class:`~sph.diagnostics.NumericalInstability`; the run then keeps
the state of the last good step as ``last_good.h5``, writes the summary with
``termination = "unstable: ..."`` and exits non-zero from the CLI.
"""
from __future__ import annotations

import json
import logging
import os
import sys
import time as _time

import numpy as np

from sph import __version__
from sph.diagnostics import ConservationLog, NumericalInstability
from sph.kernels import DEFAULT_ETA, KERNELS, expected_neighbours
from sph.scheme.fluid import DENSITY_MODES
from sph.neighbours import NeighbourOverflow
from sph.scene import build_materials, scene_to_yaml
from sph.simulation import Simulation
from sph.io.snapshot import read_snapshot, write_snapshot

log = logging.getLogger("sph")


def make_initial_particles(scene: dict, materials):
    ic = scene["initial_conditions"]
    if isinstance(ic, str):
        particles, attrs = read_snapshot(ic)
        if int(attrs["dim"]) != scene["dim"]:
            from sph.errors import SceneError
            raise SceneError(f"scene key initial_conditions: {ic} has dim = {attrs['dim']}, "
                             f"the scene has dim = {scene['dim']}")
        if particles.material_id.max() >= len(materials):
            from sph.errors import SceneError
            raise SceneError(f"scene key initial_conditions: {ic} uses material_id up to "
                             f"{int(particles.material_id.max())} but the scene defines "
                             f"{len(materials)} material(s)")
        return particles
    from sph.setup.generators import get_generator, resolved_parameters
    module = get_generator(ic["generator"])
    rng = np.random.default_rng(scene.get("seed", 1))
    return module.make(resolved_parameters(scene), scene, materials, rng)


def build_processes(scene: dict, particles, materials):
    """The scheme and the list of processes that the scene's switches turn on."""
    processes = []
    scheme = None
    if scene["strength"]["enabled"]:
        from sph.scheme.solid import SolidScheme
        scheme = SolidScheme(scene)
    if scene["porosity"]["enabled"]:
        from sph.porosity.process import PorosityProcess
        processes.append(PorosityProcess(scene))
    if scene["damage"]["enabled"]:
        from sph.damage.process import DamageProcess
        processes.append(DamageProcess(scene))
    gravity = scene["gravity"]
    if gravity.get("self_gravity"):
        from sph.gravity.process import SelfGravity
        processes.append(SelfGravity(gravity["G"], gravity["theta"]))
    if gravity.get("external"):
        from sph.boundaries import ExternalGravity
        processes.append(ExternalGravity(gravity["external"]))
    if scene["walls"]:
        from sph.boundaries import RigidWalls
        processes.append(RigidWalls(scene["walls"]))
    return scheme, processes


def build_simulation(scene: dict, particles=None) -> Simulation:
    materials = build_materials(scene)
    if particles is None:
        particles = make_initial_particles(scene, materials)
    kernel = KERNELS[scene["kernel"]]
    smoothing = scene["smoothing"]
    eta = smoothing.get("eta", DEFAULT_ETA[kernel])
    scheme, processes = build_processes(scene, particles, materials)
    t = scene["time"]
    av = scene["artificial_viscosity"]
    sim = Simulation(
        particles, materials, scene["dim"], kernel=kernel, eta=eta,
        h_min=smoothing["h_min"], h_max=smoothing.get("h_max", np.inf),
        density_mode=DENSITY_MODES[scene["density"]], av_alpha=av["alpha"],
        av_beta=av["beta"], balsara=av["balsara"], courant=t["courant"],
        accel_factor=t["acceleration_factor"], energy_factor=t["energy_factor"],
        dt_min=t["dt_min"], dt_max=t.get("dt_max", np.inf),
        max_neighbours=smoothing["max_neighbours"],
        neighbour_skin=smoothing["neighbour_skin"], scheme=scheme,
        processes=processes)
    sim.scene = scene
    ic = scene["initial_conditions"]
    if isinstance(ic, dict):
        from sph.setup.generators import get_generator, resolved_parameters
        module = get_generator(ic["generator"])
        if hasattr(module, "summary"):
            sim.scene_summary = module.summary(resolved_parameters(scene), scene, materials)
    sim.expected_neighbours = expected_neighbours(kernel, scene["dim"], eta)
    return sim


# -- checkpoints ------------------------------------------------------------------------
def save_checkpoint(sim: Simulation, path: str, extra: dict) -> None:
    data = {f"particle/{k}": v for k, v in sim.particles.fields.items()}
    data.update({f"array/{k}": v for k, v in sim.arrays.items()})
    data["neighbour_order"] = sim.neighbours.order
    for k, v in sim.neighbours.checkpoint_state().items():
        data[f"neighbours/{k}"] = v
    for proc in sim.processes:
        if hasattr(proc, "checkpoint_state"):
            for k, v in proc.checkpoint_state(sim).items():
                data[f"process/{type(proc).__name__}/{k}"] = v
    meta = {"time": sim.time, "step": sim.step_count, "dt": sim.dt, "limiter": sim.limiter,
            "limiter_particle": sim.limiter_particle,
            "limiter_counts": dict(sim.limiter_counts),
            "pair_interactions": sim.pair_interactions, "code_version": __version__, **extra}
    data["meta"] = np.array(json.dumps(meta))
    tmp = path + ".tmp.npz"
    np.savez(tmp, **data)
    os.replace(tmp, path)


def load_checkpoint(sim: Simulation, path: str) -> dict:
    with np.load(path, allow_pickle=False) as f:
        meta = json.loads(str(f["meta"]))
        for key in f.files:
            if key.startswith("particle/"):
                sim.particles.fields[key[9:]] = f[key].copy()
            elif key.startswith("array/"):
                sim.arrays[key[6:]] = f[key].copy()
        sim.neighbours.restore_state({k[11:]: f[k].copy() for k in f.files
                                      if k.startswith("neighbours/")}, sim.dim)
        sim.neighbours.order = f["neighbour_order"].copy()
        for proc in sim.processes:
            prefix = f"process/{type(proc).__name__}/"
            state = {k[len(prefix):]: f[k].copy() for k in f.files if k.startswith(prefix)}
            if state and hasattr(proc, "restore_state"):
                proc.restore_state(sim, state)
    sim._refresh_aliases()
    sim.time = meta["time"]
    sim.step_count = meta["step"]
    sim.dt = meta["dt"]
    sim.limiter = meta["limiter"]
    sim.limiter_particle = meta["limiter_particle"]
    sim.limiter_counts.update(meta["limiter_counts"])
    sim.pair_interactions = meta["pair_interactions"]
    return meta


# -- the run loop -------------------------------------------------------------------------
class Progress:
    """A one-line progress display on a terminal; periodic log lines otherwise."""

    def __init__(self, t_end: float):
        self.t_end = t_end
        self.tty = sys.stderr.isatty()
        self.last = 0.0

    def update(self, sim, force=False):
        now = _time.perf_counter()
        if not force and now - self.last < (0.5 if self.tty else 30.0):
            return
        self.last = now
        frac = min(1.0, sim.time / self.t_end)
        text = (f"t = {sim.time:.4g} / {self.t_end:.4g} s ({100 * frac:5.1f} %)  "
                f"step {sim.step_count}  dt = {sim.dt:.3g} s [{sim.limiter}]")
        if self.tty:
            bar = "#" * int(30 * frac)
            sys.stderr.write(f"\r[{bar:<30}] {text}   ")
            sys.stderr.flush()
        else:
            log.info(text)

    def close(self):
        if self.tty:
            sys.stderr.write("\n")


def _write_xdmf(h5_path: str, n: int, dim: int, fields: list[str]) -> None:
    from sph.io.xdmf import write_xdmf
    write_xdmf(h5_path, n, dim, fields)


#: below this many particles a run uses one thread: the compiled loops then take well under
#: a millisecond and the start-up of a parallel region would dominate the step
SERIAL_BELOW_PARTICLES = 3000


def run_scene(scene: dict, outdir: str, resume: bool = False) -> dict:
    """Run a validated scene into ``outdir``; returns the summary dict."""
    import numba
    threads_before = numba.get_num_threads()
    try:
        return _run_scene(scene, outdir, resume)
    finally:
        numba.set_num_threads(threads_before)


def _run_scene(scene: dict, outdir: str, resume: bool) -> dict:
    import numba
    os.makedirs(outdir, exist_ok=True)
    wall_start = _time.perf_counter()
    scene_yaml = scene_to_yaml(scene)
    sim = build_simulation(scene)
    if sim.particles.n < SERIAL_BELOW_PARTICLES:
        numba.set_num_threads(1)
    stop = scene["stop"]
    out = scene["output"]
    t_end = float(stop["t_end"])
    checkpoint_path = os.path.join(outdir, "checkpoint.npz")
    snapshot_interval = out.get("snapshot_interval", t_end)
    snapshot_index = 0
    settle = None
    if stop.get("settle", {}).get("enabled"):
        from sph.settling import SettlingMonitor
        settle = SettlingMonitor(stop["settle"], sim)
    if resume and os.path.exists(checkpoint_path):
        meta = load_checkpoint(sim, checkpoint_path)
        snapshot_index = meta["snapshot_index"]
        conservation = ConservationLog(meta["initial_conserved"] | {
            "momentum": np.array(meta["initial_conserved"]["momentum"]),
            "angular_momentum": np.array(meta["initial_conserved"]["angular_momentum"])})
        if settle is not None and "settle" in meta:
            settle.restore(meta["settle"])
        if "kinetic_energy_max" in meta:
            sim.kinetic_energy_max = meta["kinetic_energy_max"]
        log.info("resumed from %s at t = %g s, step %d", checkpoint_path, sim.time, sim.step_count)
    else:
        sim.initialise()
        sim.check()
        conservation = ConservationLog(sim.conserved())
    initial = conservation.initial
    initial_json = {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in initial.items()}
    diag_path = os.path.join(outdir, "diagnostics.csv")
    diag_file = open(diag_path, "a" if resume else "w")
    if not resume or diag_file.tell() == 0:
        diag_file.write("time,step,dt,limiter,total_energy,kinetic_energy,internal_energy,"
                        "potential_energy,energy_error,momentum_error,"
                        "angular_momentum_error,mass_error\n")

    def snapshot(path):
        write_snapshot(path, sim.particles, sim.time, sim.dim, scene_yaml, sim.materials,
                       step=sim.step_count)
        if out.get("xdmf"):
            _write_xdmf(path, sim.particles.n, sim.dim, list(sim.particles.fields))

    def diagnostics_row():
        row = conservation.record(sim.time, sim.step_count, sim.conserved())
        diag_file.write(f"{row['time']:.10g},{row['step']},{sim.dt:.6g},{sim.limiter},"
                        f"{row['total_energy']:.12g},{row['kinetic_energy']:.12g},"
                        f"{row['internal_energy']:.12g},{row['potential_energy']:.12g},"
                        f"{row['energy_error']:.6g},{row['momentum_error']:.6g},"
                        f"{row['angular_momentum_error']:.6g},{row['mass_error']:.6g}\n")
        diag_file.flush()   # readable while the run goes on
        return row

    if out.get("snapshots") and snapshot_index == 0:
        snapshot(os.path.join(outdir, f"snapshot_{snapshot_index:04d}.h5"))
        snapshot_index += 1
    progress = Progress(t_end)
    termination = "t_end"
    last_good = None
    last_checkpoint_wall = _time.perf_counter()
    steps_at_start = sim.step_count
    loop_start = _time.perf_counter()
    try:
        while True:
            if sim.time >= t_end * (1 - 1e-12):
                termination = "t_end"
                break
            if sim.step_count >= stop["max_steps"]:
                termination = "max_steps"
                break
            if "max_wall_time_s" in stop and _time.perf_counter() - wall_start > stop["max_wall_time_s"]:
                termination = "max_wall_time"
                break
            next_output = snapshot_index * snapshot_interval if out.get("snapshots") else np.inf
            target = min(t_end, next_output)
            dt = sim.dt
            clipped = False
            if sim.time + dt > target:
                dt = max(target - sim.time, 0.0)
                clipped = True
            last_good = sim.particles.copy()
            sim.step(dt if clipped else None)
            sim.check()
            if sim.step_count % out["diagnostics_interval_steps"] == 0:
                diagnostics_row()
            if out.get("snapshots") and sim.time >= next_output * (1 - 1e-12) and next_output < t_end * (1 - 1e-12):
                snapshot(os.path.join(outdir, f"snapshot_{snapshot_index:04d}.h5"))
                snapshot_index += 1
            if settle is not None and settle.update(sim):
                termination = f"settled: {settle.reason}"
                break
            if stop.get("kinetic_energy_threshold") is not None:
                from sph.settling import kinetic_energy_at_rest
                if kinetic_energy_at_rest(sim, stop["kinetic_energy_threshold"]):
                    termination = "at_rest"
                    break
            due_steps = sim.step_count % out["checkpoint_interval_steps"] == 0
            due_wall = ("checkpoint_interval_s" in out and
                        _time.perf_counter() - last_checkpoint_wall > out["checkpoint_interval_s"])
            if due_steps or due_wall:
                extra = {"snapshot_index": snapshot_index, "initial_conserved": initial_json}
                if settle is not None:
                    extra["settle"] = settle.state()
                if hasattr(sim, "kinetic_energy_max"):
                    extra["kinetic_energy_max"] = sim.kinetic_energy_max
                save_checkpoint(sim, checkpoint_path, extra)
                last_checkpoint_wall = _time.perf_counter()
            progress.update(sim)
    except (NumericalInstability, NeighbourOverflow) as exc:
        if isinstance(exc, NeighbourOverflow):
            p = sim.particles
            i = exc.particle
            exc = NumericalInstability(
                "neighbour overflow", i, int(p.id[i]), p.position[i],
                sim.materials.names[int(p.material_id[i])], "neighbour count", exc.count,
                sim.step_count, sim.time, detail=f"limit {exc.limit}")
        termination = exc.summary_text
        log.error("%s", exc)
        if last_good is not None:
            write_snapshot(os.path.join(outdir, "last_good.h5"), last_good, sim.time - sim.dt,
                           sim.dim, scene_yaml, sim.materials, step=sim.step_count - 1)
    progress.close()
    loop_seconds = _time.perf_counter() - loop_start
    final_row = diagnostics_row()
    diag_file.close()
    stable = not termination.startswith("unstable")
    if stable:
        snapshot(os.path.join(outdir, "final.h5"))
    steps_run = sim.step_count - steps_at_start
    wall = _time.perf_counter() - wall_start
    summary = {
        "scene": scene["name"],
        "n_particles": sim.particles.n,
        "dim": sim.dim,
        "steps": sim.step_count,
        "t_end": sim.time,
        "wall_time_s": wall,
        "termination": termination,
        "energy_error": final_row["energy_error"],
        "momentum_error": final_row["momentum_error"],
        "angular_momentum_error": final_row["angular_momentum_error"],
        "mass_error": final_row["mass_error"],
        "pair_interactions": sim.pair_interactions,
        "pair_interactions_per_s": sim.pair_interactions / max(sim.sph_seconds, 1e-12),
        "particle_steps_per_s": sim.particles.n * steps_run / max(loop_seconds, 1e-12),
        "model_time_per_wall_s": sim.time / max(wall, 1e-12),
        "sph_seconds": sim.sph_seconds,
        "process_seconds": dict(sim.process_seconds),
        "mean_neighbours": float(sim.pair_count.mean()),
        "neighbour_builds": int(sim.neighbours.builds),
        "neighbour_repairs": int(sim.neighbours.repairs),
        "expected_neighbours": sim.expected_neighbours,
        "time_step_limiters": dict(sim.limiter_counts),
        "dominant_limiter": (max(sim.limiter_counts, key=sim.limiter_counts.get)
                             if sim.limiter_counts else ""),
        "processes": [type(p).__name__ for p in sim.processes],
        "scheme": sim.scheme.name,
        "threads": numba.get_num_threads(),
        "units": "SI",
        "code_version": __version__,
    }
    for proc in [sim.scheme] + sim.processes:
        if hasattr(proc, "summary"):
            summary.update(proc.summary(sim))
    if hasattr(sim, "scene_summary"):
        summary.update(sim.scene_summary)
    if settle is not None:
        summary["settling"] = settle.report()
    with open(os.path.join(outdir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2, default=float)
    return summary
