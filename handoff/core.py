"""The handoff: SPH snapshot -> REBOUND simulation file, body table and handoff.json.

Outputs in the output directory:

- ``handoff.bin``: a REBOUND simulation (Simulationarchive format, one snapshot) with
  ``sim.units = ('m', 's', 'kg')`` written into the file and ``sim.G`` set explicitly to
  CODATA 2018. Particle k is body k of ``bodies.h5``, whose ``name`` is the SPH particle
  id (``"1234"``) or the intact fragment (``"frag0"``, ``"frag1"``, ... by decreasing
  size) and whose particle table maps every SPH id to its body: REBOUND 5 has no integer
  hashes, and its string names are slow to register and were seen scrambled when read
  back (5.2.2), so particle order is the exact map. Gravity and
  collision search are set to REBOUND's tree with an open box, so the file runs as is;
  ``reaccumulate`` reconfigures them.
- ``bodies.h5``: per body (name, mass, radius, position, velocity, spin, particle count,
  SPH volume) and per SPH particle (id, body index, dropped flag), so every body can be
  traced back to its particles.
- ``handoff.json``: totals, conservation, what was dropped, fragments and the
  energy-balance largest remnant (keys in docs/handoff_reaccumulation.md).
"""
from __future__ import annotations

import contextlib
import json
import logging
import math
import os
import shutil
import tempfile
import time
import warnings
from pathlib import Path

import h5py
import numpy as np

from . import __version__
from .bodies import RADIUS_RULES, build_bodies, radius_density
from .citations import handoff_citations
from .constants import G_SI, UNITS
from .energy_balance import POTENTIAL_METHODS, energy_balance
from .errors import InputError, NumericalError
from .snapshot import read_snapshot

log = logging.getLogger(__name__)

#: Default time-step factor: dt = DT_FACTOR / sqrt(G rho_max) (see reaccumulation.run).
DT_FACTOR = 0.01
#: Default Barnes-Hut opening angle written into handoff.bin (pkdgrav's usual 0.5).
OPENING_ANGLE = 0.5


def _momentum(m, v):
    return (m[:, None] * v).sum(axis=0)


def _angular_momentum(m, x, v, spin=None):
    L = (m[:, None] * np.cross(x, v)).sum(axis=0)
    return L if spin is None else L + spin.sum(axis=0)


def write_rebound(path, bodies, opening_angle=OPENING_ANGLE, dt_factor=DT_FACTOR):
    import rebound
    sim = rebound.Simulation()
    sim.units = ("m", "s", "kg")          # stored in the file (python_unit_* fields)
    sim.G = G_SI                          # explicit: REBOUND's SI shortcut is CODATA 2014
    sim.integrator = "leapfrog"
    sim.gravity = "tree"
    sim.collision = "tree"
    sim.boundary = "open"
    sim.opening_angle2 = opening_angle ** 2
    extent = float(np.abs(bodies.position).max()) if bodies.n else 1.0
    sim.root_size = 2.2 * max(extent, float(bodies.radius.max(initial=1.0)))
    rho_max = float((bodies.mass / (4.0 / 3.0 * np.pi * bodies.radius ** 3)).max())
    sim.dt = dt_factor / np.sqrt(G_SI * rho_max)
    for i in range(bodies.n):
        x, v = bodies.position[i], bodies.velocity[i]
        sim.add(m=float(bodies.mass[i]), r=float(bodies.radius[i]), x=x[0], y=x[1], z=x[2],
                vx=v[0], vy=v[1], vz=v[2])
    # no REBOUND names: particle k is row k of bodies.h5 (registering names costs O(N)
    # each, and REBOUND 5.2.2 was seen to return scrambled names from a file)
    sim.save_to_file(str(path), delete_file=True)
    return {"root_size": sim.root_size, "dt": sim.dt, "opening_angle": opening_angle,
            "rho_max": rho_max}


def write_bodies(path, bodies, snap):
    with h5py.File(path, "w") as f:
        f.attrs["units"] = "SI"
        f.attrs["description"] = ("bodies handed to REBOUND and the map from SPH particles "
                                  "to bodies")
        f.attrs["G"] = G_SI
        f.attrs["source_snapshot"] = snap.path
        g = f.create_group("bodies")
        for key, data, unit, desc in [
            ("name", np.array(bodies.name, dtype="S"), "1", "REBOUND particle name"),
            ("mass", bodies.mass, "kg", "body mass"),
            ("radius", bodies.radius, "m", "sphere radius"),
            ("position", bodies.position, "m", "centre of mass"),
            ("velocity", bodies.velocity, "m/s", "centre-of-mass velocity"),
            ("spin", bodies.spin, "kg m^2/s", "spin angular momentum about the body centre"),
            ("n_particles", bodies.n_particles, "1", "SPH particles in the body"),
            ("volume", bodies.volume, "m^3", "SPH volume sum(m / rho) of the body"),
            ("is_fragment", bodies.is_fragment, "1", "body is an intact fragment"),
        ]:
            d = g.create_dataset(key, data=data)
            d.attrs["units"], d.attrs["description"] = unit, desc
        p = f.create_group("particles")
        for key, data, unit, desc in [
            ("id", snap.id, "1", "SPH particle id"),
            ("body", bodies.particle_body, "1", "index into bodies (-1: dropped)"),
            ("dropped", bodies.dropped, "1", "vaporised, not handed over"),
        ]:
            d = p.create_dataset(key, data=data)
            d.attrs["units"], d.attrs["description"] = unit, desc


def check_options(radius_rule="particle_density", damage_threshold=0.5, link_factor=1.0,
                  min_fragment_particles=2, energy_balance_seed="potential",
                  max_iterations=200, opening_angle=OPENING_ANGLE, dt_factor=DT_FACTOR,
                  fragments=False, potential="auto"):
    """:class:`InputError` naming the first option out of range (before anything is read)."""
    def number(name, value, low, inclusive):
        ok = isinstance(value, (int, float, np.floating, np.integer)) \
            and not isinstance(value, bool) and math.isfinite(value) \
            and (value >= low if inclusive else value > low)
        if not ok:
            raise InputError(f"{name} (--{name.replace('_', '-')}) = {value!r}: expected a "
                             f"finite number {'>=' if inclusive else '>'} {low:g}")

    if radius_rule not in RADIUS_RULES:
        raise InputError(f"radius_rule (--radius-rule) = {radius_rule!r}: expected one of "
                         f"{RADIUS_RULES}")
    if potential not in POTENTIAL_METHODS:
        raise InputError(f"potential (--potential) = {potential!r}: expected one of "
                         f"{POTENTIAL_METHODS}")
    if energy_balance_seed not in ("potential", "fragment"):
        raise InputError(f"energy_balance_seed (--seed) = {energy_balance_seed!r}: expected "
                         "'potential' or 'fragment'")
    if energy_balance_seed == "fragment" and not fragments:
        raise InputError("energy_balance_seed (--seed) = 'fragment' needs fragments "
                         "(--fragments)")
    number("damage_threshold", damage_threshold, 0.0, False)
    number("link_factor", link_factor, 0.0, False)
    number("opening_angle", opening_angle, 0.0, False)
    number("dt_factor", dt_factor, 0.0, False)
    for name, value in (("min_fragment_particles", min_fragment_particles),
                        ("max_iterations", max_iterations)):
        if not isinstance(value, (int, np.integer)) or isinstance(value, bool) or value < 1:
            raise InputError(f"{name} (--{name.replace('_', '-')}) = {value!r}: expected an "
                             "integer >= 1")


def input_state(snapshot_path, snap):
    """Is the snapshot the end state of its run? Evidence: the file name and summary.json.

    A warning (not an error) when the file is ``last_good.h5`` (written only when a run
    stops on numerical trouble), when the ``summary.json`` beside it says the run ended
    ``unstable: ...``, or when the snapshot's time is before the run's ``t_end`` (an
    intermediate snapshot). Without a summary.json the state is "unknown", not a warning
    (a snapshot from another code). ``settled`` is true when the run ended settled or at
    rest.
    """
    path = Path(snapshot_path)
    state = {"file": path.name, "time": snap.time, "summary": None, "termination": None,
             "t_end": None, "final": None, "settled": None, "warning": None}
    reasons = []
    if path.name == "last_good.h5":
        reasons.append("it is last_good.h5, the last good state of a run stopped by "
                       "numerical trouble")
    summary_path = path.parent / "summary.json"
    summary = None
    if summary_path.is_file():
        try:
            with open(summary_path) as f:
                summary = json.load(f)
        except (OSError, ValueError):
            summary = None
        state["summary"] = str(summary_path) if isinstance(summary, dict) else "unreadable"
    if isinstance(summary, dict):
        termination = str(summary.get("termination", ""))
        t_end = summary.get("t_end")
        state["termination"], state["t_end"] = termination, t_end
        state["settled"] = termination.startswith(("settled", "at_rest"))
        if termination.startswith("unstable"):
            reasons.append(f"{summary_path} says termination = {termination!r}")
        if isinstance(t_end, (int, float)) and math.isfinite(t_end) \
                and snap.time < t_end - 1e-9 * max(abs(t_end), 1.0):
            reasons.append(f"its time {snap.time:.6g} s is before the run's end "
                           f"t_end = {t_end:.6g} s")
    if reasons:
        state["final"] = False
        state["warning"] = (f"{path} is not the final state of its run ({'; '.join(reasons)}):"
                            " the remnant found here describes that moment, not the outcome")
    elif isinstance(summary, dict):
        state["final"] = True
    return state


def _energy_balance(snap, bodies, radius_rule, seed_kind, max_iterations, potential="auto"):
    """The energy-balance remnant of the particles handed over (vapour excluded, as in the
    N-body run), seeded at the lowest potential or on the largest fragment."""
    keep = ~bodies.dropped
    m_k = snap.mass[keep]
    s_k = np.cbrt(3.0 * m_k / (4.0 * np.pi * radius_density(snap, radius_rule)[keep]))
    seed = None
    if seed_kind == "fragment":
        if not bodies.is_fragment.any():
            raise InputError(f"{snap.path}: energy_balance_seed (--seed) = 'fragment', but "
                             "no intact fragment was found")
        seed = np.flatnonzero(bodies.particle_body[keep] == 0)
    return energy_balance(snap.position[keep], snap.velocity[keep], m_k, s_k, seed=seed,
                          max_iterations=max_iterations, potential_method=potential)


def _budgets(snap, bodies, radius_rule):
    """Mass, momentum and angular momentum: snapshot = handed over + dropped; volumes."""
    keep = ~bodies.dropped
    m_tot = float(snap.mass.sum())
    p_tot = _momentum(snap.mass, snap.velocity)
    L_tot = _angular_momentum(snap.mass, snap.position, snap.velocity)
    m_d = snap.mass[bodies.dropped]
    p_drop = _momentum(m_d, snap.velocity[bodies.dropped])
    L_drop = _angular_momentum(m_d, snap.position[bodies.dropped],
                               snap.velocity[bodies.dropped])
    m_b = float(bodies.mass.sum())
    p_b = _momentum(bodies.mass, bodies.velocity)
    L_b = _angular_momentum(bodies.mass, bodies.position, bodies.velocity, bodies.spin)
    p_scale = float((snap.mass * np.linalg.norm(snap.velocity, axis=1)).sum()) or 1.0
    L_scale = float((snap.mass * np.linalg.norm(np.cross(snap.position, snap.velocity),
                                                axis=1)).sum()) or 1.0
    v_sph = float((snap.mass / radius_density(snap, radius_rule))[keep].sum())
    v_bod = float((4.0 / 3.0 * np.pi * bodies.radius ** 3).sum())
    return {
        "dropped": {"n": int(bodies.dropped.sum()), "mass": float(m_d.sum()),
                    "momentum": p_drop.tolist(), "angular_momentum": L_drop.tolist()},
        "handed_over": {"n_bodies": bodies.n, "n_particles": int(keep.sum()), "mass": m_b,
                        "momentum": p_b.tolist(),
                        "angular_momentum": L_b.tolist(),
                        "angular_momentum_note": "orbital about the origin plus body spins"},
        "snapshot_totals": {"mass": m_tot, "momentum": p_tot.tolist(),
                            "angular_momentum": L_tot.tolist()},
        "conservation": {
            "mass_relative_error": abs(m_b + float(m_d.sum()) - m_tot) / m_tot,
            "momentum_error_over_sum_m_abs_v": float(np.linalg.norm(p_b + p_drop - p_tot))
            / p_scale,
            "angular_momentum_error_over_sum_m_abs_xv":
                float(np.linalg.norm(L_b + L_drop - L_tot)) / L_scale},
        "volumes": (v_sph, v_bod),
    }


def _fragment_list(bodies, limit=20):
    return [{"name": bodies.name[k], "n_particles": int(bodies.n_particles[k]),
             "mass": float(bodies.mass[k]), "radius": float(bodies.radius[k]),
             "position": bodies.position[k].tolist(),
             "momentum": (bodies.mass[k] * bodies.velocity[k]).tolist(),
             "spin": bodies.spin[k].tolist()} for k in np.flatnonzero(bodies.is_fragment)[:limit]]


def _check_bodies_finite(snap, bodies):
    """:class:`NumericalError` if a body's number came out non-finite from finite input."""
    for name in ("mass", "radius", "position", "velocity", "spin"):
        values = getattr(bodies, name).reshape(bodies.n, -1)
        bad = ~np.isfinite(values).all(axis=1)
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            raise NumericalError(f"{snap.path}: body {k} ({bodies.name[k]}) has {name} "
                                 f"{getattr(bodies, name)[k].tolist()}")


@contextlib.contextmanager
def staged_output(out: Path):
    """A temporary folder beside ``out`` to write into; moved into place on success.

    On success its files replace those of the same name in ``out`` (or the folder is
    renamed to ``out`` if that does not exist). On any failure the temporary folder is
    removed, and so are the parent folders this call created: a failed handoff leaves
    nothing behind.
    """
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise InputError(f"{out}: exists and is not a directory")
    created = [p for p in (out.parent, *out.parent.parents) if not p.exists()]
    out.parent.mkdir(parents=True, exist_ok=True)
    try:
        tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.", suffix=".partial", dir=out.parent))
        umask = os.umask(0)
        os.umask(umask)
        tmp.chmod(0o777 & ~umask)       # mkdtemp makes it private; out gets the usual mode
    except OSError:
        _remove_empty(created)
        raise
    try:
        yield tmp
        if out.is_dir():
            for item in tmp.iterdir():
                os.replace(item, out / item.name)
            tmp.rmdir()
        else:
            os.rename(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        _remove_empty(created)
        raise


def _remove_empty(folders):
    for folder in folders:           # deepest first
        try:
            folder.rmdir()
        except OSError:
            break


def run_handoff(snapshot_path, out_dir, *, radius_rule="particle_density", drop_vapour=True,
                fragments=False, damage_threshold=0.5, link_factor=1.0,
                min_fragment_particles=2, energy_balance_seed="potential",
                max_iterations=200, opening_angle=OPENING_ANGLE, dt_factor=DT_FACTOR,
                potential="auto"):
    """Run the whole handoff; returns the ``handoff.json`` dictionary.

    Options and snapshot are checked first (:class:`InputError`); everything is computed
    before anything is written, and the files are written into a temporary folder beside
    ``out_dir`` that replaces it at the end (:func:`staged_output`).
    """
    t0 = time.perf_counter()
    check_options(radius_rule, damage_threshold, link_factor, min_fragment_particles,
                  energy_balance_seed, max_iterations, opening_angle, dt_factor, fragments,
                  potential)
    snap = read_snapshot(snapshot_path)
    log.info("read %s: %d particles at t = %.6g s", snapshot_path, snap.n, snap.time)
    state = input_state(snapshot_path, snap)
    if state["warning"]:
        log.warning("warning: %s", state["warning"])
    if fragments and "damage" not in snap.fields_present:
        warnings.warn("fragments requested but the snapshot has no 'damage' field: every "
                      "particle counts as intact (damage 0)", RuntimeWarning)
    bodies = build_bodies(snap, radius_rule, drop_vapour, fragments, damage_threshold,
                          link_factor, min_fragment_particles)
    log.info("%d bodies (%d intact fragments), %d vaporised particles dropped",
             bodies.n, int(bodies.is_fragment.sum()), int(bodies.dropped.sum()))
    eb = _energy_balance(snap, bodies, radius_rule, energy_balance_seed, max_iterations,
                         potential)
    _check_bodies_finite(snap, bodies)
    budgets = _budgets(snap, bodies, radius_rule)
    with staged_output(Path(out_dir)) as tmp:
        reb = write_rebound(tmp / "handoff.bin", bodies, opening_angle, dt_factor)
        write_bodies(tmp / "bodies.h5", bodies, snap)
        result = _result(snapshot_path, snap, bodies, eb, reb, budgets, state, dict(
            radius_rule=radius_rule, drop_vapour=drop_vapour, fragments=fragments,
            damage_threshold=damage_threshold, link_factor=link_factor,
            min_fragment_particles=min_fragment_particles,
            energy_balance_seed=energy_balance_seed, dt_factor=dt_factor))
        result["wall_time_s"] = time.perf_counter() - t0
        result["citations"] = handoff_citations(       # the SPH run's + the handoff's
            snapshot_path, tree_potential=eb.potential != "direct sum")
        with open(tmp / "handoff.json", "w") as f:
            json.dump(result, f, indent=1)
    log.info("handoff written to %s: M_lr/M_tot (energy balance) = %.4f", out_dir,
             result["energy_balance"]["M_lr_over_M_tot"])
    return result


def _result(snapshot_path, snap, bodies, eb, reb, budgets, state, opt):
    """The handoff.json dictionary (keys in docs/handoff_reaccumulation.md)."""
    m_tot = float(snap.mass.sum())
    v_sph, v_bod = budgets["volumes"]
    dropped = dict(rule="specific_internal_energy > material vaporisation_energy "
                        "(0 = never)" if opt["drop_vapour"] else "none dropped",
                   **budgets["dropped"])
    return {
        "units": dict(UNITS, note="all values SI"),
        "G": G_SI,
        "code_version": __version__,
        "source": {"snapshot": str(snapshot_path), "time": snap.time,
                   "code_version": snap.code_version, "n_particles": snap.n,
                   "fields": list(snap.fields_present)},
        "input_state": state,
        "M_tot": m_tot,
        "n_particles": snap.n,
        "n_bodies": bodies.n,
        "n_fragment_bodies": int(bodies.is_fragment.sum()),
        "n_dropped": int(bodies.dropped.sum()),
        "M_dropped": budgets["dropped"]["mass"],
        "dropped": dropped,
        "handed_over": budgets["handed_over"],
        "snapshot_totals": budgets["snapshot_totals"],
        "conservation": budgets["conservation"],
        "radius": {"rule": opt["radius_rule"] + ": r = (3 m / (4 pi rho))^(1/3)",
                   "sph_volume": v_sph, "sphere_volume": v_bod,
                   "volume_relative_error": abs(v_bod - v_sph) / v_sph if v_sph else 0.0,
                   "min": float(bodies.radius.min()), "max": float(bodies.radius.max())},
        "fragments": {"enabled": bool(opt["fragments"]),
                      "damage_threshold": opt["damage_threshold"],
                      "link_length": f"{opt['link_factor']} * (h_i + h_j) / 2",
                      "min_particles": opt["min_fragment_particles"],
                      "n": int(bodies.is_fragment.sum()),
                      "largest": _fragment_list(bodies)},
        "energy_balance": dict(eb.to_dict(m_tot_reference=m_tot, ids=snap.id[~bodies.dropped]),
                               applied_to="particles handed over (vaporised ones excluded); "
                                          "ratios are over M_tot of the whole snapshot",
                               seed=opt["energy_balance_seed"]),
        "rebound": dict(reb, file="handoff.bin", integrator="leapfrog", gravity="tree",
                        collision="tree", boundary="open",
                        dt_rule=f"dt = {opt['dt_factor']} / sqrt(G rho_max)"),
        "files": {"simulation": "handoff.bin", "bodies": "bodies.h5"},
    }
