"""Would a symmetric force pass pay? A measured prototype (issue 24 item 1).

The solid force pass (:func:`sph.scheme.solid.solid_force_pass`) is a gather: every pair
is evaluated twice, once from each end. Its arithmetic vectorises (sph.scheme.gather), so
at ~14 ns per candidate it is close to the arithmetic the pair needs, and the obvious
remaining factor is to evaluate each pair once for both particles. That needs writes to
the other particle, so it cannot stay a race-free gather; this prototype uses the scheme
the issue names, per-block buffers:

* the particles are split into ``B`` contiguous blocks (one per thread); block ``b``
  handles the pairs (i, j) with j > i of its own particles i, from half lists (each list
  partitioned so that its j > i entries come first; the partition is timed separately,
  in production it would be a by-product of the list fill);
* stage 1 (gather) and stage 2 (vectorised evaluate) as in the gather pass, the evaluate
  also writing j's share of each pair (acceleration, du/dt) into scratch rows;
* stage 3 (scalar scatter) adds j's shares into block b's own buffer, so no two threads
  write the same memory;
* a final pass sums the B buffers per particle (the particle's own sum included).

Without artificial stress (the basalt impact does not use it). The result is compared
with the gather pass (acceleration, du/dt: round-off; signal speed: exact) and both are
timed on the mid-impact state of ``bench_pair_loops.py`` (the issue-24 impact, 100 steps),
best of 15 calls x 3.

    NUMBA_NUM_THREADS=1 python benchmarks/core/bench_symmetric_force.py [--steps 100]
        [-o benchmarks/core/symmetric_force.json]

This is a measurement, not a code path of the solver.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import platform
import sys
import time

import numba
import numpy as np
from numba import njit, prange

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))      # benchmarks/: bench_machine
from bench_machine import cpu_model  # noqa: E402

from sph.kernels import PAIR_LOOP_FASTMATH, SUPPORT, kernel_value_and_gradient_factor, per_kernel  # noqa: E402
from sph.numerics import bits_float, float_bits  # noqa: E402
from sph.scheme.artificial_viscosity import viscosity_pair  # noqa: E402

# scratch rows: the neighbour's fields, then j's share of the pair
X, Y, Z, VX, VY, VZ, H, MASS, RHO, SPEED, VFAC = range(11)
SIG = 11                       # 6 rows: sigma_j / rho_j^2
AXJ, AYJ, AZJ, DUJ, VSJ = range(17, 22)
N_ROWS = 22


@njit(cache=True, parallel=True)
def partition_upper(neighbours, neighbour_count, upper_count):
    """Reorder each list in place so that its entries j > i come first; their number in
    ``upper_count``. Writes only row i (race-free)."""
    n = neighbour_count.shape[0]
    for i in prange(n):
        c = neighbour_count[i]
        front = 0
        for k in range(c):
            j = neighbours[i, k]
            if j > i:
                neighbours[i, k] = neighbours[i, front]
                neighbours[i, front] = j
                front += 1
        upper_count[i] = front


def _make_symmetric_force(kernel, scatter):
    """``scatter`` False drops stage 3 (a timing of stages 1-2 only: wrong forces)."""
    def symmetric_force(dim, position, velocity, mass, smoothing_length, density,
                        effective_pressure, deviatoric_stress, longitudinal_speed, balsara,
                        neighbours, upper_count, av_alpha, av_beta, n_blocks,
                        acceleration_out, energy_rate_out, signal_speed_out):
        n = position.shape[0]
        support2 = SUPPORT * SUPPORT
        s_rho2 = np.empty((n, 6))
        for i in prange(n):
            inv_rho2 = 1.0 / (density[i] * density[i])
            p = effective_pressure[i]
            s_rho2[i, 0] = (deviatoric_stress[i, 0, 0] - p) * inv_rho2
            s_rho2[i, 1] = (deviatoric_stress[i, 1, 1] - p) * inv_rho2
            s_rho2[i, 2] = (deviatoric_stress[i, 2, 2] - p) * inv_rho2
            s_rho2[i, 3] = deviatoric_stress[i, 0, 1] * inv_rho2
            s_rho2[i, 4] = deviatoric_stress[i, 0, 2] * inv_rho2
            s_rho2[i, 5] = deviatoric_stress[i, 1, 2] * inv_rho2
        # per-block buffers: ax, ay, az, du, and the signal speed's bit pattern (max)
        buf = np.zeros((n_blocks, n, 4))
        vbuf = np.zeros((n_blocks, n), dtype=np.int64)
        width = neighbours.shape[1]
        for b in prange(n_blocks):
            nbr = np.empty((N_ROWS, width))
            i0 = b * n // n_blocks
            i1 = (b + 1) * n // n_blocks
            for i in range(i0, i1):
                count = upper_count[i]
                for k in range(count):
                    j = neighbours[i, k]
                    nbr[X, k] = position[j, 0]
                    nbr[Y, k] = position[j, 1]
                    nbr[Z, k] = position[j, 2]
                    nbr[VX, k] = velocity[j, 0]
                    nbr[VY, k] = velocity[j, 1]
                    nbr[VZ, k] = velocity[j, 2]
                    nbr[H, k] = smoothing_length[j]
                    nbr[MASS, k] = mass[j]
                    nbr[RHO, k] = density[j]
                    nbr[SPEED, k] = longitudinal_speed[j]
                    nbr[VFAC, k] = balsara[j]
                    for c in range(6):
                        nbr[SIG + c, k] = s_rho2[j, c]
                hi = smoothing_length[i]
                rho_i = density[i]
                mi = mass[i]
                s00 = s_rho2[i, 0]
                s11 = s_rho2[i, 1]
                s22 = s_rho2[i, 2]
                s01 = s_rho2[i, 3]
                s02 = s_rho2[i, 4]
                s12 = s_rho2[i, 5]
                ci = longitudinal_speed[i]
                fi = balsara[i]
                xi = position[i, 0]
                yi = position[i, 1]
                zi = position[i, 2]
                vxi = velocity[i, 0]
                vyi = velocity[i, 1]
                vzi = velocity[i, 2]
                ax = 0.0
                ay = 0.0
                az = 0.0
                du = 0.0
                vmax = float_bits(ci)
                for k in range(count):
                    dx = xi - nbr[X, k]
                    dy = yi - nbr[Y, k]
                    dz = zi - nbr[Z, k]
                    r2 = dx * dx + dy * dy + dz * dz
                    h_ij = 0.5 * (hi + nbr[H, k])
                    inside = r2 < support2 * h_ij * h_ij
                    r = math.sqrt(r2)
                    w, f = kernel_value_and_gradient_factor(kernel, dim, r, 1.0 / h_ij)
                    gx = f * dx
                    gy = f * dy
                    gz = f * dz
                    vx = vxi - nbr[VX, k]
                    vy = vyi - nbr[VY, k]
                    vz = vzi - nbr[VZ, k]
                    vdotx = vx * dx + vy * dy + vz * dz
                    cj = nbr[SPEED, k]
                    visc, mu = viscosity_pair(vdotx, r2, h_ij, 0.5 * (ci + cj),
                                              0.5 * (rho_i + nbr[RHO, k]), av_alpha, av_beta)
                    visc *= 0.5 * (fi + nbr[VFAC, k])
                    vsig = ci + cj - 3.0 * min(vdotx, 0.0) / max(r, 1e-300)
                    vsig = vsig if inside else 0.0
                    t00 = s00 + nbr[SIG, k] - visc
                    t11 = s11 + nbr[SIG + 1, k] - visc
                    t22 = s22 + nbr[SIG + 2, k] - visc
                    t01 = s01 + nbr[SIG + 3, k]
                    t02 = s02 + nbr[SIG + 4, k]
                    t12 = s12 + nbr[SIG + 5, k]
                    tx = t00 * gx + t01 * gy + t02 * gz
                    ty = t01 * gx + t11 * gy + t12 * gz
                    tz = t02 * gx + t12 * gy + t22 * gz
                    vgx = vx * gx
                    vgy = vy * gy
                    vgz = vz * gz
                    cxy = vx * gy + vy * gx
                    cxz = vx * gz + vz * gx
                    cyz = vy * gz + vz * gy
                    own_i = s00 * vgx + s11 * vgy + s22 * vgz + s01 * cxy + s02 * cxz + s12 * cyz
                    own_j = (nbr[SIG, k] * vgx + nbr[SIG + 1, k] * vgy + nbr[SIG + 2, k] * vgz
                             + nbr[SIG + 3, k] * cxy + nbr[SIG + 4, k] * cxz
                             + nbr[SIG + 5, k] * cyz)
                    e_extra = 0.5 * visc * (vgx + vgy + vgz)
                    mj = nbr[MASS, k]
                    ax += mj * tx
                    ay += mj * ty
                    az += mj * tz
                    du += mj * (e_extra - own_i)
                    # j's share: grad_j W_ji = -grad_i W_ij, v_ji = -v_ij
                    nbr[AXJ, k] = -mi * tx
                    nbr[AYJ, k] = -mi * ty
                    nbr[AZJ, k] = -mi * tz
                    nbr[DUJ, k] = mi * (e_extra - own_j)
                    nbr[VSJ, k] = vsig
                    vmax = max(vmax, float_bits(vsig))
                for k in range(count if scatter else 0):
                    j = neighbours[i, k]
                    buf[b, j, 0] += nbr[AXJ, k]
                    buf[b, j, 1] += nbr[AYJ, k]
                    buf[b, j, 2] += nbr[AZJ, k]
                    buf[b, j, 3] += nbr[DUJ, k]
                    vbuf[b, j] = max(vbuf[b, j], float_bits(nbr[VSJ, k]))
                buf[b, i, 0] += ax
                buf[b, i, 1] += ay
                buf[b, i, 2] += az
                buf[b, i, 3] += du
                vbuf[b, i] = max(vbuf[b, i], vmax)
        for i in prange(n):
            ax = 0.0
            ay = 0.0
            az = 0.0
            du = 0.0
            vmax = float_bits(longitudinal_speed[i])
            for b in range(n_blocks):
                ax += buf[b, i, 0]
                ay += buf[b, i, 1]
                az += buf[b, i, 2]
                du += buf[b, i, 3]
                vmax = max(vmax, vbuf[b, i])
            acceleration_out[i, 0] = ax
            acceleration_out[i, 1] = ay
            acceleration_out[i, 2] = az
            energy_rate_out[i] = du
            signal_speed_out[i] = bits_float(vmax)
    return symmetric_force


#: symmetric_force(kernel, scatter, dim, position, ...): one compiled loop per kernel (a constant
#: kernel lets the evaluate stage vectorise, sph.kernels.per_kernel)
symmetric_force = per_kernel(_make_symmetric_force, n_flags=1, parallel=True, fastmath=PAIR_LOOP_FASTMATH)


def mid_impact_state(steps):
    from sph.scene import load_scene
    from sph.run import build_simulation
    scene = load_scene("impact", [
        "impact.target_type=basalt_intact", "impact.target_radius=10000",
        "impact.projectile_radius=2000", "impact.speed=5000", "impact.angle_deg=45",
        "impact.n_target=10000", "output.snapshots=false", "output.xdmf=false",
        "stop.settle.enabled=false", "gravity.self_gravity=false"])
    sim = build_simulation(scene)
    sim.initialise()
    for _ in range(steps):
        sim.step()
    sim.compute_rates()
    return sim


def best(f, calls=15, rounds=3):
    b = np.inf
    for _ in range(rounds):
        for _ in range(calls):
            s = time.perf_counter()
            f()
            b = min(b, time.perf_counter() - s)
    return b


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=100)
    ap.add_argument("-o", "--output", default=os.path.join(HERE, "symmetric_force.json"))
    args = ap.parse_args(argv)
    sim = mid_impact_state(args.steps)
    assert not sim.scheme.use_artificial_stress, "the prototype has no artificial stress"
    p = sim.particles
    nb = sim.neighbours
    n = p.n
    gather_acc = sim.acceleration.copy()
    gather_du = sim.energy_rate.copy()
    gather_vs = sim.signal_speed.copy()
    t_gather = best(lambda: sim.scheme.force_pass(sim))
    # the per-particle viscosity factor as the gather pass forms it (no switch here)
    if sim.balsara:
        from sph.scheme.artificial_viscosity import balsara_factor as bf
        balsara = np.array([bf(sim.divergence[i], sim.curl[i],
                               sim.arrays["longitudinal_speed"][i], p.smoothing_length[i])
                            for i in range(n)])
    else:
        balsara = np.ones(n)
    # the prototype works on fixed-width rows: the compressed lists padded to the longest
    width = int(nb.neighbour_count.max()) + 1
    neighbours = np.zeros((n, width), dtype=np.int32)
    for i in range(n):
        neighbours[i, :nb.neighbour_count[i]] = nb.row(i)
    upper = np.zeros(n, dtype=np.int64)
    partition_upper(neighbours, nb.neighbour_count, upper)
    t_partition = best(lambda: partition_upper(neighbours, nb.neighbour_count, upper))
    acc = np.empty((n, 3))
    du = np.empty(n)
    vs = np.empty(n)
    blocks = numba.get_num_threads()

    def call(scatter=True):
        symmetric_force(sim.kernel, scatter, sim.dim, p.position, p.velocity, p.mass,
                        p.smoothing_length, p.density, sim.arrays["effective_pressure"],
                        p.deviatoric_stress, sim.arrays["longitudinal_speed"], balsara,
                        neighbours, upper, sim.av_alpha, sim.av_beta, blocks, acc, du, vs)
    call()
    scale_a = np.abs(gather_acc).max()
    scale_u = np.abs(gather_du).max()
    err_a = float(np.abs(acc - gather_acc).max() / scale_a)
    err_u = float(np.abs(du - gather_du).max() / scale_u)
    err_v = float(np.abs(vs - gather_vs).max())
    # alternate the two passes, best of each over the rounds
    t_sym = np.inf
    t_no_scatter = np.inf
    for _ in range(3):
        t_sym = min(t_sym, best(call, rounds=1))
        t_no_scatter = min(t_no_scatter, best(lambda: call(False), rounds=1))
        t_gather = min(t_gather, best(lambda: sim.scheme.force_pass(sim), rounds=1))
    row = {"threads": numba.get_num_threads(), "n": int(n), "t": float(sim.time),
           "candidates_per_particle": float(nb.neighbour_count.mean()),
           "upper_candidates_per_particle": float(upper.mean()),
           "gather_force_ms": 1e3 * t_gather, "symmetric_force_ms": 1e3 * t_sym,
           "symmetric_without_scatter_ms": 1e3 * t_no_scatter,
           "partition_ms": 1e3 * t_partition, "speedup": t_gather / t_sym,
           "speedup_with_partition": t_gather / (t_sym + t_partition),
           "max_rel_diff_acceleration": err_a, "max_rel_diff_energy_rate": err_u,
           "max_abs_diff_signal_speed": err_v}
    print(json.dumps(row), flush=True)
    out = args.output
    rows = json.load(open(out))["rows"] if os.path.exists(out) else []
    rows = [r for r in rows if r["threads"] != row["threads"]] + [row]
    json.dump({"benchmark": "symmetric solid force pass prototype against the gather pass",
               "machine": {"cpu": cpu_model(), "nproc": os.cpu_count(),
                           "python": platform.python_version()},
               "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
               "state": f"issue-24 impact, {args.steps} steps", "rows": rows},
              open(out, "w"), indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
