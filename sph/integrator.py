"""Time integration: kick-drift-kick leapfrog with predicted rates, and the step-size control.

One step of size dt (second order; Springel 2005 sec. 2.5 for the KDK form; the other
evolved fields, u, rho (continuity), S, D^(1/3), alpha, are advanced like the velocity):

    q_half = q + dt/2 qdot(t)            for v and every evolved field q
    x     += dt v_half
    q_pred = q_half + dt/2 qdot(t)       prediction at t + dt, used to evaluate the rates
    qdot(t + dt) = rates(x, q_pred)
    q      = q_half + dt/2 qdot(t + dt)

The step size is the minimum over particles and over the limiters of the processes that
are on; the limiter that set it is recorded for every step:

* ``courant``:      dt = C_cfl h_i / v_sig,i (v_sig from the pair signal speeds, Monaghan 1997)
* ``displacement``: dt = C_cfl h_i / |v_i|: no particle moves more than C_cfl of its own h in
                    a step, whatever its neighbours. The signal speed sees only relative
                    motion of *pairs*, so a projectile that has no pair with the target yet
                    could otherwise step across it before contact (tunnelling; at 1e6 m/s it
                    passed through the target untouched). It binds only where |v| > v_sig.
* ``acceleration``: dt = C_a sqrt(h_i / |a_i|)
* ``energy``:       dt = C_u (u_i + u_floor,i) / |du_i/dt| for cooling particles, with the
                    floor u_floor = 1e-4 c_i^2 (a change of u that small does not move the
                    pressure; without it a cold elastic body, u ~ 0, would stall the step)
* processes (strength, damage, porosity, ...) add their own relative-change limiters.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

#: Default limiter factors (scene keys time.courant, time.acceleration_factor,
#: time.energy_factor; the scene defaults and Simulation's take them from here). Courant 0.6,
#: i.e. dt = 0.3 h / c at rest (the signal speed counts c_i + c_j): the largest that kept an
#: intact-basalt impact's M_lr, damage field and energy error (2-4e-4) inside their error bars
#: (benchmarks/timestep/README.md; it was 0.3, the linearised leapfrog limit is 3.6).
DEFAULT_COURANT = 0.6
DEFAULT_ACCELERATION_FACTOR = 0.25
DEFAULT_ENERGY_FACTOR = 0.3

#: u_floor = ENERGY_FLOOR_FRACTION * c^2 in the energy limiter
ENERGY_FLOOR_FRACTION = 1.0e-4
#: when a scene sets no dt_min, the run stops if dt falls below this fraction of its
#: first time step (a collapsing step is reported, not waited out)
DT_COLLAPSE_FRACTION = 1.0e-8


@njit(cache=True)
def kick(target, source, rate, half_dt):
    """target = source + half_dt * rate (any shape; first axis = particle).

    Serial on purpose: a memory-bound O(N) update gains little from threads and pays their
    start-up on every call (measured ~0.5 ms per call on a busy 2-core machine).
    """
    n = target.shape[0]
    t = target.reshape(n, -1)
    s = source.reshape(n, -1)
    r = rate.reshape(n, -1)
    m = t.shape[1]
    for i in prange(n):
        for k in range(m):
            t[i, k] = s[i, k] + half_dt * r[i, k]


@njit(cache=True)
def drift(position, velocity, dt):
    n = position.shape[0]
    for i in prange(n):
        for d in range(3):
            position[i, d] += dt * velocity[i, d]


@njit(cache=True)
def hydro_time_step(smoothing_length, signal_speed, sound_speed, velocity, acceleration,
                    energy, energy_rate, courant, accel_factor, energy_factor):
    """Minimum dt of the Courant, displacement, acceleration and energy limiters, and which
    one bound.

    Returns (dt, limiter, particle) with limiter 0 courant, 1 acceleration, 2 energy,
    3 displacement (the order of :data:`HYDRO_LIMITERS`).
    """
    n = smoothing_length.shape[0]
    best = np.inf
    which = 0
    particle = -1
    for i in range(n):
        h = smoothing_length[i]
        vs = signal_speed[i]
        if vs > 0.0:
            dt = courant * h / vs
            if dt < best:
                best, which, particle = dt, 0, i
        v2 = velocity[i, 0] ** 2 + velocity[i, 1] ** 2 + velocity[i, 2] ** 2
        if v2 > vs * vs:
            dt = courant * h / math.sqrt(v2)
            if dt < best:
                best, which, particle = dt, 3, i
        a2 = acceleration[i, 0] ** 2 + acceleration[i, 1] ** 2 + acceleration[i, 2] ** 2
        if a2 > 0.0 and accel_factor > 0.0:
            dt = accel_factor * math.sqrt(h / math.sqrt(a2))
            if dt < best:
                best, which, particle = dt, 1, i
        du = energy_rate[i]
        if du < 0.0 and energy_factor > 0.0:
            floor = ENERGY_FLOOR_FRACTION * sound_speed[i] * sound_speed[i]
            dt = energy_factor * (max(energy[i], 0.0) + floor) / -du
            if dt < best:
                best, which, particle = dt, 2, i
    return best, which, particle


HYDRO_LIMITERS = ("courant", "acceleration", "energy", "displacement")


@njit(cache=True)
def particle_time_steps(active, smoothing_length, signal_speed, sound_speed, velocity,
                        acceleration, energy, energy_rate, courant, accel_factor,
                        energy_factor, dt_out, limiter_out):
    """Each particle's own step: the limiters of :func:`hydro_time_step` evaluated per
    particle, for the particles ``active`` only (individual time steps,
    :mod:`sph.individual_steps`). Writes ``dt_out[i]`` and ``limiter_out[i]`` (the index
    into :data:`HYDRO_LIMITERS`; -1 where no limiter binds and dt is infinite)."""
    for a in range(active.shape[0]):
        i = active[a]
        dt, which, _ = hydro_time_step(
            smoothing_length[i:i + 1], signal_speed[i:i + 1], sound_speed[i:i + 1],
            velocity[i:i + 1], acceleration[i:i + 1], energy[i:i + 1], energy_rate[i:i + 1],
            courant, accel_factor, energy_factor)
        dt_out[i] = dt
        limiter_out[i] = which if dt < np.inf else -1
