"""Run a scene: build the simulation, step it, write snapshots, checkpoints and the summary.

``run_scene(scene, outdir)`` is what ``sph run`` calls. It writes

* ``snapshot_NNNN.h5`` at the scene's ``output.snapshot_interval`` (plus an XDMF sidecar),
* ``final.h5`` -- the end state, the input of the handoff,
* ``diagnostics.csv`` -- conserved quantities and their errors at an interval of steps,
* ``checkpoint.npz`` -- the full integrator state at a cadence, for ``sph run --resume``,
* ``summary.json`` -- what happened: counts, errors, wall time, why it stopped.

Numerical trouble raises :class:`~sph.diagnostics.NumericalInstability` (a neighbour
overflow is turned into one, naming the particle); the run then keeps the state of the last
good step as ``last_good.h5`` (stamped with that state's own time), writes the summary with
``termination = "unstable: ..."`` and the CLI exits 3. SIGINT (Ctrl-C) ends the run after the
step in progress: a checkpoint, the summary with ``termination = "interrupted"``, exit 130.

The loop is :class:`RunLoop`, a list of small steps: start (restore or initialise), then per
step the stop rules, the step, the checks, the outputs due; at the end the summary
(:func:`build_summary`). Directory ownership (refusing another run's directory, resume
fingerprints) is :mod:`sph.run_directory`; checkpoints are :mod:`sph.checkpoint`.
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
from sph.checkpoint import CHECKPOINT_NAME, load_checkpoint, save_checkpoint
from sph.io.snapshot import read_snapshot, write_snapshot

log = logging.getLogger("sph")


def make_initial_particles(scene: dict, materials):
    ic = scene["initial_conditions"]
    if isinstance(ic, str):
        # dim, material ids and values were checked when the scene was loaded
        particles, _ = read_snapshot(ic)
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
    if scene["artificial_viscosity"].get("switch", "none") == "morris_monaghan":
        from sph.scheme.viscosity_switch import ViscositySwitch
        processes.append(ViscositySwitch(scene))
    if scene["porosity"]["enabled"]:
        from sph.porosity.process import PorosityProcess
        processes.append(PorosityProcess(scene))
    if scene["damage"]["enabled"]:
        from sph.damage.process import DamageProcess
        processes.append(DamageProcess(scene))
    gravity = scene["gravity"]
    if gravity.get("self_gravity"):
        from sph.gravity.process import SelfGravity
        processes.append(SelfGravity(gravity["G"], gravity["theta"],
                                     rebuild_displacement=gravity["rebuild_displacement"],
                                     rebuild_interval=gravity["rebuild_interval"],
                                     substeps=gravity["substeps"],
                                     per_cycle=bool(gravity.get("per_cycle", False))))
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
        density_mode=DENSITY_MODES[scene["density"]],
        density_grad_h=scene["density"] == "continuity_grad_h", av_alpha=av["alpha"],
        av_beta=av["beta"], balsara=av["balsara"],
        conductivity=scene["artificial_conductivity"]["alpha"], courant=t["courant"],
        accel_factor=t["acceleration_factor"], energy_factor=t["energy_factor"],
        dt_min=t["dt_min"], dt_max=t.get("dt_max", np.inf),
        max_neighbours=smoothing["max_neighbours"],
        neighbour_skin=smoothing["neighbour_skin"], scheme=scheme,
        processes=processes, individual_steps=t.get("individual_steps", False),
        max_level=t.get("max_level"), max_level_difference=t.get("max_level_difference"))
    sim.scene = scene
    ic = scene["initial_conditions"]
    if isinstance(ic, dict):
        from sph.setup.generators import get_generator, resolved_parameters
        module = get_generator(ic["generator"])
        if hasattr(module, "summary"):
            sim.scene_summary = module.summary(resolved_parameters(scene), scene, materials)
        if hasattr(module, "outcome_summary"):
            # measured on the end state when the summary is written
            params = resolved_parameters(scene)
            sim.outcome_summary = lambda s: module.outcome_summary(params, scene, s)
    sim.expected_neighbours = expected_neighbours(kernel, scene["dim"], eta)
    return sim


# -- progress -----------------------------------------------------------------------------
#: seconds between progress lines when stderr is not a terminal (a log file, a batch job)
LOG_INTERVAL_S = 10.0


class Progress:
    """A one-line progress display on a terminal; a log line every LOG_INTERVAL_S otherwise.

    It shows the model time against ``t_end`` and, when the settling rule is on, how far the
    settling test is from passing (a settled run ends long before ``t_end``).
    """

    def __init__(self, t_end: float, settle=None):
        self.t_end = t_end
        self.settle = settle
        self.tty = sys.stderr.isatty()
        self.last = -np.inf

    def update(self, sim, force=False):
        now = _time.perf_counter()
        if not force and now - self.last < (0.5 if self.tty else LOG_INTERVAL_S):
            return
        self.last = now
        frac = min(1.0, sim.time / self.t_end)
        text = (f"t = {sim.time:.4g} / {self.t_end:.4g} s ({100 * frac:5.1f} %)  "
                f"step {sim.step_count}  dt = {sim.dt:.3g} s [{sim.limiter}]")
        if self.settle is not None:
            text += "  " + self.settle.progress_text()
        if self.tty:
            bar = "#" * int(30 * frac)
            sys.stderr.write(f"\r[{bar:<30}] {text}   ")
            sys.stderr.flush()
        else:
            log.info(text)

    def close(self):
        if self.tty:
            sys.stderr.write("\n")


class _InterruptFlag:
    """SIGINT sets a flag that the loop checks after each step (a compiled kernel cannot be
    interrupted mid-pass anyway); a second Ctrl-C interrupts at once."""

    def __init__(self):
        self.raised = False
        self._previous = None

    def __enter__(self):
        import signal
        import threading
        if threading.current_thread() is threading.main_thread():
            self._previous = signal.signal(signal.SIGINT, self._handle)
        return self

    def _handle(self, signum, frame):
        if self.raised:
            raise KeyboardInterrupt
        self.raised = True

    def __exit__(self, *exc):
        import signal
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)
        return False


DIAGNOSTICS_HEADER = ("time,step,dt,limiter,total_energy,kinetic_energy,internal_energy,"
                      "potential_energy,energy_error,momentum_error,"
                      "angular_momentum_error,mass_error\n")

#: below this many particles a run uses one thread: the compiled loops then take well under
#: a millisecond and the start-up of a parallel region would dominate the step
SERIAL_BELOW_PARTICLES = 3000


def run_scene(scene: dict, outdir: str, resume: bool = False) -> dict:
    """Run a validated scene into ``outdir``; returns the summary dict."""
    import numba
    threads_before = numba.get_num_threads()
    try:
        return RunLoop(scene, outdir, resume).run()
    finally:
        numba.set_num_threads(threads_before)


class RunLoop:
    """One run of a scene: the state it carries between the small steps of the loop."""

    def __init__(self, scene: dict, outdir: str, resume: bool):
        from sph.run_directory import scene_fingerprint
        self.scene, self.outdir, self.resume = scene, outdir, resume
        self.stop, self.out = scene["stop"], scene["output"]
        self.t_end = float(self.stop["t_end"])
        self.scene_yaml = scene_to_yaml(scene)
        self.fingerprint = scene_fingerprint(scene)
        self.checkpoint_path = os.path.join(outdir, CHECKPOINT_NAME)
        self.snapshot_interval = self.out.get("snapshot_interval", self.t_end)
        self.snapshot_index = 0
        self.termination = None
        self.last_good = None            # (particles, time, step) before the current step
        self.conservation = None
        self.wall_before = 0.0           # wall time of earlier segments (a resumed run)
        self.segments = 1
        self.sim = self.settle = self.diag_file = None
        # set when the loop proper starts (after the restore or the first rate evaluation);
        # None if the run stopped before it, e.g. a neighbour overflow at t = 0
        self.steps_at_start = self.loop_start = None

    # -- the loop -------------------------------------------------------------------------
    def run(self) -> dict:
        import numba
        from sph.resources import check_memory, describe
        # memory (and steps where the generator can say) before any compute; a run that
        # cannot fit is refused here too when run_scene is called without the CLI
        self.estimate = check_memory(self.scene)
        log.info("%s", describe(self.estimate))
        os.makedirs(self.outdir, exist_ok=True)
        self.wall_start = _time.perf_counter()
        self.sim = build_simulation(self.scene)
        if self.sim.particles.n < SERIAL_BELOW_PARTICLES:
            numba.set_num_threads(1)
        if self.stop.get("settle", {}).get("enabled"):
            from sph.settling import SettlingMonitor
            self.settle = SettlingMonitor(self.stop["settle"], self.sim)
        self.progress = Progress(self.t_end, self.settle)
        with _InterruptFlag() as interrupt:
            try:
                self._start()
                while self.termination is None:
                    self.termination = self._stop_rule(interrupt)
                    if self.termination is None:
                        self._advance()
            except (NumericalInstability, NeighbourOverflow) as exc:
                self._record_instability(exc)
        self.progress.close()
        return self._finish()

    def _start(self) -> None:
        """Restore the checkpoint or initialise; open the diagnostics; the first snapshot."""
        sim = self.sim
        if self.resume:
            self._restore()
        else:
            sim.initialise()
            sim.check()
            self.conservation = ConservationLog(sim.conserved())
        self.steps_at_start = sim.step_count
        if sim.dt > 0:
            # the step count if the first step held to t_end (shocks shorten it, a settling
            # stop ends earlier): an order of magnitude, reported beside the real count
            self.estimate["steps_at_first_dt"] = int(np.ceil((self.t_end - sim.time) / sim.dt))
            log.info("first step dt = %.3g s: %d steps to t_end = %.4g s at this step", sim.dt,
                     self.estimate["steps_at_first_dt"], self.t_end)
        self.initial_json = {k: (v.tolist() if isinstance(v, np.ndarray) else v)
                             for k, v in self.conservation.initial.items()}
        self.diag_file = open(os.path.join(self.outdir, "diagnostics.csv"),
                              "a" if self.resume else "w")
        if not self.resume or self.diag_file.tell() == 0:
            self.diag_file.write(DIAGNOSTICS_HEADER)
        if self.out.get("snapshots") and self.snapshot_index == 0:
            self._snapshot(f"snapshot_{self.snapshot_index:04d}.h5")
            self.snapshot_index += 1
        self.last_checkpoint_wall = _time.perf_counter()
        self.loop_start = _time.perf_counter()

    def _restore(self) -> None:
        sim = self.sim
        meta = load_checkpoint(sim, self.checkpoint_path)
        self.snapshot_index = meta["snapshot_index"]
        initial = meta["initial_conserved"]
        self.conservation = ConservationLog(initial | {
            "momentum": np.array(initial["momentum"]),
            "angular_momentum": np.array(initial["angular_momentum"])})
        if self.settle is not None and "settle" in meta:
            self.settle.restore(meta["settle"])
        if "kinetic_energy_max" in meta:
            sim.kinetic_energy_max = meta["kinetic_energy_max"]
        self.wall_before = float(meta.get("wall_time_s", 0.0))
        self.segments = int(meta.get("segments", 1)) + 1
        log.info("resumed from %s at t = %g s, step %d", self.checkpoint_path, sim.time,
                 sim.step_count)

    def _stop_rule(self, interrupt) -> str | None:
        """The termination reason if the run must stop before the next step, else None."""
        sim, stop = self.sim, self.stop
        if interrupt.raised:
            return "interrupted"
        if sim.time >= self.t_end * (1 - 1e-12):
            return "t_end"
        if sim.step_count >= stop["max_steps"]:
            return "max_steps"
        if ("max_wall_time_s" in stop
                and _time.perf_counter() - self.wall_start > stop["max_wall_time_s"]):
            return "max_wall_time"
        return None

    def _advance(self) -> None:
        """One step, its checks, and the outputs and stop tests that follow it."""
        sim, out = self.sim, self.out
        next_output = self.snapshot_index * self.snapshot_interval if out.get("snapshots") else np.inf
        target = min(self.t_end, next_output)
        clipped = sim.time + sim.dt > target
        self.last_good = (sim.particles.copy(), sim.time, sim.step_count)
        sim.landing_time = target     # gravity cycles (gravity.substeps) end on it
        sim.step(max(target - sim.time, 0.0) if clipped else None)
        sim.check()
        if sim.step_count % out["diagnostics_interval_steps"] == 0:
            self._diagnostics_row()
        if (out.get("snapshots") and sim.time >= next_output * (1 - 1e-12)
                and next_output < self.t_end * (1 - 1e-12)):
            self._snapshot(f"snapshot_{self.snapshot_index:04d}.h5")
            self.snapshot_index += 1
        self.termination = self._measured_stop()
        if self.termination is None:
            self._checkpoint_if_due()
        self.progress.update(sim)

    def _measured_stop(self) -> str | None:
        """Stop rules that measure the state: settling, kinetic energy at rest."""
        if self.settle is not None and self.settle.update(self.sim):
            return f"settled: {self.settle.reason}"
        threshold = self.stop.get("kinetic_energy_threshold")
        if threshold is not None:
            from sph.settling import kinetic_energy_at_rest
            if kinetic_energy_at_rest(self.sim, threshold):
                return "at_rest"
        return None

    # -- outputs ----------------------------------------------------------------------------
    def _snapshot(self, name: str, particles=None, time=None, step=None) -> None:
        sim = self.sim
        path = os.path.join(self.outdir, name)
        particles = sim.particles if particles is None else particles
        write_snapshot(path, particles, sim.time if time is None else time, sim.dim,
                       self.scene_yaml, sim.materials,
                       step=sim.step_count if step is None else step)
        if self.out.get("xdmf"):
            from sph.io.xdmf import write_xdmf
            write_xdmf(path, particles.n, sim.dim, list(particles.fields))

    def _diagnostics_row(self) -> dict:
        sim = self.sim
        row = self.conservation.record(sim.time, sim.step_count, sim.conserved())
        self.diag_file.write(
            f"{row['time']:.10g},{row['step']},{sim.dt:.6g},{sim.limiter},"
            f"{row['total_energy']:.12g},{row['kinetic_energy']:.12g},"
            f"{row['internal_energy']:.12g},{row['potential_energy']:.12g},"
            f"{row['energy_error']:.6g},{row['momentum_error']:.6g},"
            f"{row['angular_momentum_error']:.6g},{row['mass_error']:.6g}\n")
        self.diag_file.flush()   # readable while the run goes on
        return row

    def _checkpoint_if_due(self, force: bool = False) -> None:
        sim, out = self.sim, self.out
        due_steps = sim.step_count % out["checkpoint_interval_steps"] == 0
        due_wall = ("checkpoint_interval_s" in out and _time.perf_counter()
                    - self.last_checkpoint_wall > out["checkpoint_interval_s"])
        if not (force or due_steps or due_wall):
            return
        extra = {"snapshot_index": self.snapshot_index, "initial_conserved": self.initial_json,
                 "fingerprint": self.fingerprint, "segments": self.segments,
                 "wall_time_s": self.wall_before + _time.perf_counter() - self.wall_start}
        if self.settle is not None:
            extra["settle"] = self.settle.state()
        if hasattr(sim, "kinetic_energy_max"):
            extra["kinetic_energy_max"] = sim.kinetic_energy_max
        save_checkpoint(sim, self.checkpoint_path, extra)
        self.last_checkpoint_wall = _time.perf_counter()

    def _record_instability(self, exc) -> None:
        sim = self.sim
        if isinstance(exc, NeighbourOverflow):
            p = sim.particles
            i = exc.particle
            exc = NumericalInstability(
                "neighbour overflow", i, int(p.id[i]), p.position[i],
                sim.materials.names[int(p.material_id[i])], "neighbour count", exc.count,
                sim.step_count, sim.time,
                detail=f"limit smoothing.max_neighbours = {exc.limit}")
        self.termination = exc.summary_text
        log.error("%s", exc)
        if self.last_good is not None:
            particles, time, step = self.last_good
            self._snapshot("last_good.h5", particles, time, step)

    def _finish(self) -> dict:
        sim = self.sim
        loop_seconds = _time.perf_counter() - (self.loop_start or self.wall_start)
        if self.termination != "interrupted" and not self.termination.startswith("unstable"):
            sim.close_cycles()     # an interrupted run keeps its open cycle for --resume
        final_row = self._diagnostics_row() if self.conservation is not None else None
        if self.diag_file is not None:
            self.diag_file.close()
        if self.termination == "interrupted":
            self._checkpoint_if_due(force=True)
            log.warning("interrupted at t = %g s, step %d: checkpoint written; continue with "
                        "`sph run --resume %s`", sim.time, sim.step_count, self.outdir)
        elif not self.termination.startswith("unstable"):
            self._snapshot("final.h5")
        wall_segment = _time.perf_counter() - self.wall_start
        steps_run = sim.step_count - (sim.step_count if self.steps_at_start is None
                                      else self.steps_at_start)
        summary = build_summary(self.scene, sim, self.termination, final_row, timing={
            "wall_time_s": self.wall_before + wall_segment,
            "wall_time_this_segment_s": wall_segment, "segments": self.segments,
            "particle_steps_per_s": sim.particles.n * steps_run / max(loop_seconds, 1e-12),
            "model_time_per_wall_s": sim.time / max(self.wall_before + wall_segment, 1e-12)})
        if self.settle is not None:
            summary["settling"] = self.settle.report()
        import resource
        from sph.citations import scene_citations
        # the estimate made before the run beside what the process reached (peak RSS)
        summary["estimate"] = dict(self.estimate, peak_rss_bytes=resource.getrusage(
            resource.RUSAGE_SELF).ru_maxrss * 1024)
        summary["citations"] = scene_citations(self.scene)
        tmp = os.path.join(self.outdir, "summary.json.tmp")
        with open(tmp, "w") as f:
            json.dump(summary, f, indent=2, default=float)
        os.replace(tmp, os.path.join(self.outdir, "summary.json"))
        return summary


def build_summary(scene: dict, sim, termination: str, final_row: dict | None,
                  timing: dict) -> dict:
    """What happened in a run: counts, conservation errors, wall time, why it stopped.

    ``timing`` carries the wall times and rates; for a resumed run ``wall_time_s`` and
    ``model_time_per_wall_s`` are totals over all segments, ``particle_steps_per_s`` and
    ``pair_interactions_per_s`` are those of the last segment (``rates_of``).
    """
    import numba
    errors = {k: (final_row[k] if final_row is not None else None) for k in (
        "energy_error", "momentum_error", "angular_momentum_error", "mass_error")}
    summary = {
        "scene": scene["name"], "n_particles": sim.particles.n, "dim": sim.dim,
        "steps": sim.step_count, "t_end": sim.time, "termination": termination,
        **timing, **errors,
        "rates_of": "last segment" if timing.get("segments", 1) > 1 else "whole run",
        "pair_interactions": sim.pair_interactions,
        "pair_interactions_per_s": sim.pair_interactions / max(sim.sph_seconds, 1e-12),
        "sph_seconds": sim.sph_seconds,
        "process_seconds": dict(sim.process_seconds),
        "mean_neighbours": float(sim.pair_count.mean()) if sim.pair_count.size else 0.0,
        # a cold solid's u may dip below 0 by the work-discretisation error
        # (sph.diagnostics.energy_tolerances); the end state's minimum says by how much
        "min_specific_internal_energy": (float(sim.particles.specific_internal_energy.min())
                                         if sim.particles.n else 0.0),
        "neighbour_builds": int(sim.neighbours.builds),
        "neighbour_repairs": int(sim.neighbours.repairs),
        "neighbour_row_widenings": int(sim.neighbours.widenings),
        # the lists' memory at the end (4-byte slots, each row sized to its list)
        "neighbour_list_bytes_per_particle": (4.0 * sim.neighbours.slots / sim.particles.n
                                              if sim.particles.n else 0.0),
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
    for proc in [sim.scheme] + sim.processes + ([sim.stepper] if sim.stepper else []):
        if hasattr(proc, "summary"):
            summary.update(proc.summary(sim))
    if hasattr(sim, "scene_summary"):
        summary.update(sim.scene_summary)
    if hasattr(sim, "outcome_summary") and not termination.startswith("unstable"):
        summary.update(sim.outcome_summary(sim))
    return summary
