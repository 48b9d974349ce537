"""Memory (and step) estimate of a run before any compute (issue 25, item 1).

The particle count comes from the scene's generator before a particle is made
(``particle_count`` of each module in :mod:`sph.setup.generators`; for the impact, from
``impact.n_target`` and the projectile: :func:`sph.setup.generators.impact.geometry`), or
from the dataset shape of an ``initial_conditions`` file. The memory of the run is

    M = M_0 + N b(physics)

with ``M_0`` the process baseline (interpreter, NumPy, Numba, h5py, the kernels) and ``b``
the bytes per particle of the enabled physics, both *measured*: ``b`` is the peak resident
set size of ``sph run impact`` (Jutzi 2015 Fig. 4 geometry, self-gravity, 4 steps with a
checkpoint and snapshots, so the run loop's copy of the last good state and the writes are
in) at 1e5 target particles minus the same at 2000, divided by the difference in
particles; ``M_0`` is the peak of a first run at 2000 particles that compiles every kernel
(634 MB; one that loads them from the Numba cache needs 280 MB, so small runs are
over-estimated by up to ~350 MB). ``benchmarks/memory/bench_memory.py --full-run``; the
numbers, the machine and a check of the linearity at 3e5 particles (made with the numbers of
2026-12-18: 700 MB measured, 697 MB estimated from the 1e5 slope) are in
``benchmarks/memory/README.md``. The measured scenes are 3D with self-gravity; a 1D or 2D
scene has far fewer neighbours per particle (the lists are about half of ``b``) and a scene
without gravity no tree, so for them the estimate is an upper bound.

A run whose estimate exceeds the memory available is refused before anything is written
(:class:`ResourceError`, exit 2), naming the key that sets the particle count. The limit
is ``MemAvailable`` of ``/proc/meminfo`` (what the kernel can give without swapping,
page cache included), or the environment variable ``SPH_MEMORY_LIMIT`` (bytes, or with a
suffix K, M, G, T: powers of 1024; ``none`` switches the check off), e.g. for a batch job
whose memory is granted by the scheduler.

Steps are estimated only where the generator can say how (``step_estimate``: the impact,
from the target's Courant step at rest); the run loop adds the step count at the first
step's dt (``t_end / dt_0``). Wall time is not predicted before the run: it depends on the
machine, the threads and how much the steps shrink during the impact (see
``benchmarks/``); ``summary.json`` reports the rates the run reached.
"""
from __future__ import annotations

import os

#: process baseline M_0 (bytes): the peak RSS of a first run, which compiles every kernel
#: (strength, porosity, damage, gravity) at 2039 particles with an empty Numba cache:
#: benchmarks/memory/results_run_friction_crushing_cohesion_cold.json, "cold_reference"
#: (a run that loads its kernels from the cache peaks at 278-285 MB there instead)
BASELINE_BYTES = 633_716_736

#: bytes per particle b by (strength, porosity, damage), measured with self-gravity at
#: 101,968 particles: benchmarks/memory/results_run_<target type>.json, "bytes_per_particle"
BYTES_PER_PARTICLE = {
    (False, False, False): 1297,      # hydro
    (True, False, False): 1795,       # friction
    (True, True, False): 1861,        # friction_crushing
    (True, False, True): 2229,        # basalt_intact
    (True, True, True): 2301,         # friction_crushing_cohesion
}

#: individual time steps (levels, per-particle step state, the active lists): b x this, the
#: hydro run with time.individual_steps measured against the global-step one (1338 / 1297 B:
#: benchmarks/memory/results_run_hydro_individual.json and results_run_hydro.json), applied
#: to every physics (only the hydro pair was measured)
INDIVIDUAL_STEPS_FACTOR = 1338 / 1297

#: environment variable that replaces MemAvailable as the limit ("none": no check)
LIMIT_VARIABLE = "SPH_MEMORY_LIMIT"

_SUFFIXES = {"": 1, "K": 1024, "M": 1024**2, "G": 1024**3, "T": 1024**4}


class ResourceError(ValueError):
    """A run that cannot fit the memory available; the message names the key that sets
    its particle count, the estimate and the limit."""


def physics_key(scene: dict) -> tuple[bool, bool, bool]:
    """(strength, porosity, damage) switches of a resolved scene."""
    return (bool(scene["strength"]["enabled"]), bool(scene["porosity"]["enabled"]),
            bool(scene["damage"]["enabled"]))


def bytes_per_particle(physics: tuple[bool, bool, bool]) -> float:
    """b of the switches: the measured combination itself, else the cheapest measured one
    that includes every enabled process (an upper bound: e.g. porosity without strength
    is priced as porosity with strength)."""
    covering = [b for key, b in BYTES_PER_PARTICLE.items()
                if all(k or not p for k, p in zip(key, physics))]
    return min(covering)


def particle_count(scene: dict) -> tuple[int | None, list]:
    """(N, [(key, value), ...] that set it) before any particle is made; (None, []) if the
    generator cannot tell."""
    ic = scene["initial_conditions"]
    if isinstance(ic, str):
        import h5py
        with h5py.File(ic, "r") as f:
            return int(f["particles"]["mass"].shape[0]), [("initial_conditions", ic)]
    from sph.setup.generators import get_generator, resolved_parameters
    module = get_generator(ic["generator"])
    if not hasattr(module, "particle_count"):
        return None, []
    n, keys = module.particle_count(resolved_parameters(scene), scene)
    return int(n), list(keys)


def _human(n_bytes: float) -> str:
    for unit, size in (("PB", 1e15), ("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if n_bytes >= size:
            return f"{n_bytes / size:.3g} {unit}"
    return f"{n_bytes:.0f} B"


def memory_limit() -> tuple[float | None, str]:
    """(bytes, where it came from); (None, ...) when the check is switched off or the
    machine does not say (no /proc/meminfo)."""
    text = os.environ.get(LIMIT_VARIABLE, "").strip()
    if text:
        if text.lower() == "none":
            return None, f"{LIMIT_VARIABLE}=none"
        number, suffix = text.rstrip("KMGTkmgtB").strip(), text[len(text.rstrip("KMGTkmgtB")):]
        suffix = suffix.upper().rstrip("B")
        try:
            value = float(number) * _SUFFIXES[suffix]
        except (ValueError, KeyError):
            raise ResourceError(f"{LIMIT_VARIABLE}={text!r}: expected bytes, optionally with a "
                                f"suffix K, M, G or T (e.g. 64G), or 'none'") from None
        if not value > 0:
            raise ResourceError(f"{LIMIT_VARIABLE}={text!r}: expected a positive size")
        return value, f"{LIMIT_VARIABLE}={text}"
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024, "MemAvailable in /proc/meminfo"
    except OSError:
        pass
    return None, "no /proc/meminfo: not checked"


def estimate(scene: dict) -> dict:
    """The memory estimate (and steps where the generator can say) of a resolved scene."""
    n, keys = particle_count(scene)
    physics = physics_key(scene)
    per_particle = bytes_per_particle(physics)
    if (scene.get("time") or {}).get("individual_steps"):
        per_particle *= INDIVIDUAL_STEPS_FACTOR
    out = {"n_particles": n, "set_by": [f"{k} = {v:g}" if isinstance(v, (int, float))
                                         else f"{k} = {v}" for k, v in keys],
           "physics": dict(zip(("strength", "porosity", "damage"), physics)),
           "bytes_per_particle": per_particle, "baseline_bytes": BASELINE_BYTES,
           "memory_bytes": None if n is None else BASELINE_BYTES + n * per_particle,
           "basis": "baseline_bytes + n_particles x bytes_per_particle: the peak RSS of "
                    "sph run impact measured at 1e5 target particles with self-gravity, and "
                    "of a first run that compiles its kernels (benchmarks/memory/README.md); "
                    "an upper bound in 1D/2D and without gravity",
           "units": "SI (bytes)"}
    ic = scene["initial_conditions"]
    if isinstance(ic, dict):
        from sph.setup.generators import get_generator, resolved_parameters
        module = get_generator(ic["generator"])
        if hasattr(module, "step_estimate"):
            out["steps"] = module.step_estimate(resolved_parameters(scene), scene)
    return out


def check_memory(scene: dict) -> dict:
    """The estimate, or :class:`ResourceError` when it exceeds the memory available."""
    est = estimate(scene)
    limit, source = memory_limit()
    est["limit_bytes"], est["limit_source"] = limit, source
    if limit is not None and est["memory_bytes"] is not None and est["memory_bytes"] > limit:
        key = est["set_by"][0] if est["set_by"] else "the scene"
        raise ResourceError(
            f"{key}: the run needs about {_human(est['memory_bytes'])} ({est['n_particles']:.3g}"
            f" particles x {est['bytes_per_particle']:.0f} B + {_human(BASELINE_BYTES)}), more "
            f"than the {_human(limit)} available ({source}); lower it, or set "
            f"{LIMIT_VARIABLE} (e.g. {LIMIT_VARIABLE}=64G) where more is granted")
    return est


def describe(est: dict) -> str:
    """One line for the start of a run."""
    if est.get("memory_bytes") is None:
        text = "memory estimate: unknown (the generator does not give its particle count)"
    else:
        text = (f"memory estimate: {_human(est['memory_bytes'])} for {est['n_particles']} "
                f"particles ({est['bytes_per_particle']:.0f} B each + "
                f"{_human(est['baseline_bytes'])})")
        if est.get("limit_bytes") is not None:
            text += f" of {_human(est['limit_bytes'])} available"
    steps = est.get("steps")
    if steps:
        text += (f"; steps to t_end at the Courant step at rest: {steps['steps_to_t_end_at_rest']}"
                 f" (dt = {steps['dt_at_rest_s']:.3g} s)")
    return text
