"""Fluid SPH equations: density, velocity divergence/curl, momentum and energy.

Gather form over the symmetric neighbour lists of :mod:`sph.neighbours`, with the
symmetrised kernel ``W_ij = W(r_ij, h_ij)``, ``h_ij = (h_i + h_j)/2`` (Hernquist & Katz
1989), so that ``grad_i W_ij = -grad_j W_ji`` exactly and the pair forces cancel.

Density (Monaghan 1992, eqs. 2.7 and 2.9):

    summation:   rho_i = sum_j m_j W_ij  (+ self term m_i W(0, h_i))
    continuity:  d rho_i / dt = sum_j m_j v_ij . grad_i W_ij

Momentum and energy (Monaghan 1992, eqs. 3.6 and 3.13 with the viscosity of
:mod:`sph.scheme.artificial_viscosity`):

    dv_i/dt = - sum_j m_j (P_i / rho_i^2 + P_j / rho_j^2 + Pi_ij) grad_i W_ij
    du_i/dt =   sum_j m_j (P_i / rho_i^2 + Pi_ij / 2) v_ij . grad_i W_ij

The pair sum of m_i dv_i/dt vanishes term by term (momentum to round-off), and the pair
sums of the kinetic and internal energy changes cancel (total energy conserved by the
semi-discrete equations; the time integrator sets the remaining error).

These loops serve fluid scenes; :mod:`sph.scheme.solid` holds the stress-tensor variants, so a
hydro-only scene never touches a deviatoric stress array.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from sph.scheme.artificial_conductivity import conduction_pair
from sph.scheme.artificial_viscosity import balsara_factor, viscosity_pair
from sph.scheme.gather import (H, MASS, N_KINEMATIC, VX, VY, VZ, X, Y, Z, gather_kinematics,
                               n_tasks, task_particles, task_width)
from sph.kernels import (PAIR_LOOP_FASTMATH, SUPPORT, kernel_gradient_factor, kernel_value,
                      kernel_value_and_gradient_factor, per_kernel)
from sph.numerics import bits_float, float_bits

DENSITY_SUMMATION = 0
DENSITY_CONTINUITY = 1
#: scene key ``density`` -> the integration mode; ``continuity_grad_h`` integrates the
#: continuity density with the dh/dt term of a variable h (below), a compiled variant
DENSITY_MODES = {"summation": DENSITY_SUMMATION, "continuity": DENSITY_CONTINUITY,
                 "continuity_grad_h": DENSITY_CONTINUITY}


#: row of the density pass's scratch block with grad-h: the neighbour's dh/dt
H_RATE = N_KINEMATIC


def _make_fluid_density_pass(kernel, use_grad_h):
    def fluid_density_pass(dim, density_mode, position, velocity, mass, smoothing_length,
                           density, neighbours, neighbour_start, neighbour_count, previous_density_rate,
                           density_rate_out, divergence_out, curl_out, pair_count_out, active):
        """Density (summation, written into ``density``) or its rate (continuity),
        div v and |curl v|, of the particles ``active`` (all of them, ``arange(n)``, with
        global steps; the active ones of a sub-step with individual steps,
        :mod:`sph.individual_steps`). Only those rows are written.

        ``density`` is read (continuity) or overwritten (summation). The neighbour lists may
        hold candidates beyond the support (a list reused over several steps carries a
        skin); they get zero weight in the two-stage loop (:mod:`sph.scheme.gather`), and
        ``pair_count_out[i]`` counts the pairs inside it.

        With ``use_grad_h`` (a compiled variant; scene ``density: continuity_grad_h``) the
        rate is the time derivative of the summation density with its variable h:
        d rho_i/dt = sum_j m_j [v_ij . grad_i W_ij + dW_ij/dh_ij (dh_i/dt + dh_j/dt) / 2]
        + m_i dW(0, h_i)/dh_i dh_i/dt, with dW/dh = -(dim W + r dW/dr) / h and
        dh/dt = -(h / (dim rho)) d rho/dt from h = eta (m / rho)^(1/dim). The particle's own
        dh_i/dt is solved for (the rate is linear in it); the neighbours' come from
        ``previous_density_rate`` (the last evaluation's, a copy, so the parallel loop reads
        no row another iteration writes).
        """
        support2 = SUPPORT * SUPPORT
        n_active = active.shape[0]
        n_rows = N_KINEMATIC + (2 if use_grad_h else 0)
        for task in prange(n_tasks(n_active)):
            # scratch block of the two-stage loop (sph.scheme.gather)
            first, end = task_particles(task, n_active)
            nbr = np.empty((n_rows, task_width(active, first, end, neighbour_count)))
            for a in range(first, end):
                i = active[a]
                count = neighbour_count[i]
                base = neighbour_start[i]
                gather_kinematics(nbr, neighbours, base, count, position, velocity,
                                  smoothing_length, mass)
                if use_grad_h:
                    for k in range(count):
                        j = neighbours[base + k]
                        nbr[H_RATE, k] = (-smoothing_length[j] * previous_density_rate[j]
                                          / (dim * density[j]))
                hi = smoothing_length[i]
                xi = position[i, 0]
                yi = position[i, 1]
                zi = position[i, 2]
                vxi = velocity[i, 0]
                vyi = velocity[i, 1]
                vzi = velocity[i, 2]
                w_self = kernel_value(kernel, dim, 0.0, hi)
                rho_sum = mass[i] * w_self
                drho = 0.0
                # grad-h: sum_j m_j dW_ij/dh_ij / 2 (own-rate coefficient, with the self term's
                # m_i dW(0, h_i)/dh_i) and sum_j m_j dW_ij/dh_ij dh_j/dt / 2 (neighbours' rates)
                wh_self = -mass[i] * dim * w_self / hi
                wh_own = 0.0
                wh_neighbours = 0.0
                cx = 0.0
                cy = 0.0
                cz = 0.0
                pairs = 0
                for k in range(count):
                    dx = xi - nbr[X, k]
                    dy = yi - nbr[Y, k]
                    dz = zi - nbr[Z, k]
                    r2 = dx * dx + dy * dy + dz * dz
                    h_ij = 0.5 * (hi + nbr[H, k])
                    # no branch on the support: beyond it (the skin of a reused list) both
                    # kernels and their gradients are exactly zero, so such a candidate adds
                    # nothing; the test only counts the pairs
                    inside = r2 < support2 * h_ij * h_ij
                    pairs += 1 if inside else 0
                    r = math.sqrt(r2)
                    w, f = kernel_value_and_gradient_factor(kernel, dim, r, 1.0 / h_ij)
                    mj = nbr[MASS, k]
                    # accumulated in either mode: a branch on the mode here stops LLVM from
                    # vectorising the loop
                    rho_sum += mj * w
                    gx = f * dx
                    gy = f * dy
                    gz = f * dz
                    vx = vxi - nbr[VX, k]
                    vy = vyi - nbr[VY, k]
                    vz = vzi - nbr[VZ, k]
                    drho += mj * (vx * gx + vy * gy + vz * gz)
                    if use_grad_h:
                        dw_dh = -(dim * w + r2 * f) / h_ij
                        wh_own += 0.5 * mj * dw_dh
                        wh_neighbours += 0.5 * mj * dw_dh * nbr[H_RATE, k]
                    # curl v_i = -(1/rho_i) sum_j m_j v_ij x grad_i W_ij
                    cx += mj * (vy * gz - vz * gy)
                    cy += mj * (vz * gx - vx * gz)
                    cz += mj * (vx * gy - vy * gx)
                if density_mode == DENSITY_SUMMATION:
                    density[i] = rho_sum
                rho = density[i]
                if use_grad_h:
                    # drho = A + (wh_own + wh_self) hdot_i + wh_neighbours,
                    # hdot_i = -h drho / (dim rho)
                    drho = (drho + wh_neighbours) / (1.0 + (wh_own + wh_self) * hi / (dim * rho))
                density_rate_out[i] = drho
                divergence_out[i] = -drho / rho
                curl_out[i] = math.sqrt(cx * cx + cy * cy + cz * cz) / rho
                pair_count_out[i] = pairs

    return fluid_density_pass


#: fluid_density_pass(kernel, use_grad_h, dim, density_mode, ...): one compiled loop per
#: kernel and grad-h switch
fluid_density_pass = per_kernel(_make_fluid_density_pass, n_flags=1, parallel=True,
                                fastmath=PAIR_LOOP_FASTMATH)


# rows of the force pass's scratch block after the kinematics (sph.scheme.gather); the last
# two only with the artificial conductivity
RHO, SPEED, VISCOSITY_FACTOR, P_OVER_RHO2 = range(N_KINEMATIC, N_KINEMATIC + 4)
N_FLUID_FORCE_ROWS = N_KINEMATIC + 4
PRESSURE, ENERGY = N_FLUID_FORCE_ROWS, N_FLUID_FORCE_ROWS + 1


def _make_fluid_force_pass(kernel, use_conductivity):
    def fluid_force_pass(dim, position, velocity, mass, smoothing_length, density,
                         pressure, sound_speed, divergence, curl, neighbours, neighbour_start, neighbour_count,
                         av_alpha, av_beta, use_balsara, use_switch, viscosity_alpha,
                         specific_internal_energy, conductivity_alpha,
                         acceleration_out, energy_rate_out, signal_speed_out, active):
        """Acceleration, du/dt and the maximum pair signal speed of the particles
        ``active`` (every particle with global steps); only those rows are written.
        With ``use_switch`` each particle's viscosity factor is scaled by its own
        ``viscosity_alpha`` / ``av_alpha`` (:mod:`sph.scheme.viscosity_switch`). With
        ``use_conductivity`` (a compiled variant) du/dt gains the artificial conductivity
        of :mod:`sph.scheme.artificial_conductivity`."""
        n = position.shape[0]
        support2 = SUPPORT * SUPPORT
        # per-particle factors the pair loop reads for every neighbour: computed once here
        p_over_rho2 = np.empty(n)
        balsara = np.ones(n)
        inv_alpha = 1.0 / av_alpha if av_alpha > 0.0 else 0.0
        for i in prange(n):
            p_over_rho2[i] = pressure[i] / (density[i] * density[i])
            if use_balsara:
                balsara[i] = balsara_factor(divergence[i], curl[i], sound_speed[i],
                                            smoothing_length[i])
            if use_switch:
                balsara[i] *= viscosity_alpha[i] * inv_alpha
        n_active = active.shape[0]
        n_rows = N_FLUID_FORCE_ROWS + (2 if use_conductivity else 0)
        for task in prange(n_tasks(n_active)):
            # scratch block of the two-stage loop (sph.scheme.gather)
            first, end = task_particles(task, n_active)
            nbr = np.empty((n_rows, task_width(active, first, end, neighbour_count)))
            for a in range(first, end):
                i = active[a]
                count = neighbour_count[i]
                base = neighbour_start[i]
                gather_kinematics(nbr, neighbours, base, count, position, velocity,
                                  smoothing_length, mass)
                for k in range(count):
                    j = neighbours[base + k]
                    nbr[RHO, k] = density[j]
                    nbr[SPEED, k] = sound_speed[j]
                    nbr[VISCOSITY_FACTOR, k] = balsara[j]
                    nbr[P_OVER_RHO2, k] = p_over_rho2[j]
                    if use_conductivity:
                        nbr[PRESSURE, k] = pressure[j]
                        nbr[ENERGY, k] = specific_internal_energy[j]
                hi = smoothing_length[i]
                rho_i = density[i]
                p_over_rho2_i = p_over_rho2[i]
                p_i = pressure[i]
                u_i = specific_internal_energy[i]
                ci = sound_speed[i]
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
                # running max of the (non-negative) pair signal speed, on the bit patterns
                vsig_max_bits = float_bits(ci)
                for k in range(count):
                    dx = xi - nbr[X, k]
                    dy = yi - nbr[Y, k]
                    dz = zi - nbr[Z, k]
                    r2 = dx * dx + dy * dy + dz * dz
                    h_ij = 0.5 * (hi + nbr[H, k])
                    # no branch on the support: beyond it (the skin of a reused list) the
                    # kernel gradient is exactly zero, so such a candidate adds nothing; the
                    # test (a select) only keeps it out of the signal speed
                    inside = r2 < support2 * h_ij * h_ij
                    r = math.sqrt(r2)
                    f = kernel_gradient_factor(kernel, dim, r, 1.0 / h_ij)
                    gx = f * dx
                    gy = f * dy
                    gz = f * dz
                    vx = vxi - nbr[VX, k]
                    vy = vyi - nbr[VY, k]
                    vz = vzi - nbr[VZ, k]
                    vdotx = vx * dx + vy * dy + vz * dz
                    cj = nbr[SPEED, k]
                    # branch-free (zero for receding pairs), so that the loop vectorises
                    visc, mu = viscosity_pair(vdotx, r2, h_ij, 0.5 * (ci + cj),
                                              0.5 * (rho_i + nbr[RHO, k]), av_alpha, av_beta)
                    visc *= 0.5 * (fi + nbr[VISCOSITY_FACTOR, k])
                    # signal speed (Monaghan 1997): c_i + c_j - 3 w_ij for approaching pairs
                    # (w_ij = v_ij . x_ij / r < 0); r > 0 whenever v_ij . x_ij < 0
                    vsig = ci + cj - 3.0 * min(vdotx, 0.0) / max(r, 1e-300)
                    vsig = vsig if inside else 0.0
                    mj = nbr[MASS, k]
                    term = mj * (p_over_rho2_i + nbr[P_OVER_RHO2, k] + visc)
                    ax -= term * gx
                    ay -= term * gy
                    az -= term * gz
                    du += mj * (p_over_rho2_i + 0.5 * visc) * (vx * gx + vy * gy + vz * gz)
                    if use_conductivity:
                        # f r = r_ij-hat . grad_i W_ij <= 0: heat flows from the hotter particle
                        du += mj * conduction_pair(p_i, nbr[PRESSURE, k], u_i, nbr[ENERGY, k],
                                                   0.5 * (rho_i + nbr[RHO, k]),
                                                   conductivity_alpha) * (f * r)
                    vsig_max_bits = max(vsig_max_bits, float_bits(vsig))
                acceleration_out[i, 0] = ax
                acceleration_out[i, 1] = ay
                acceleration_out[i, 2] = az
                energy_rate_out[i] = du
                signal_speed_out[i] = bits_float(vsig_max_bits)

    return fluid_force_pass


#: fluid_force_pass(kernel, use_conductivity, dim, position, ...): one compiled loop per kernel
#: and conductivity switch
fluid_force_pass = per_kernel(_make_fluid_force_pass, n_flags=1, parallel=True,
                              fastmath=PAIR_LOOP_FASTMATH)


@njit(cache=True)
def remove_damaged_tension(pressure, damage):
    """P -> (1 - D) P where P < 0 (damaged material carries no tension)."""
    for i in range(pressure.shape[0]):
        if pressure[i] < 0.0:
            d = min(max(damage[i], 0.0), 1.0)
            pressure[i] *= 1.0 - d


@njit(cache=True)
def apply_density_floor(density, material_id, floor):
    """rho >= floor[material] (miluphcuda keeps ~1 % of rho0): an expanding fragment cloud
    may otherwise drive the continuity density towards zero or below."""
    for i in range(density.shape[0]):
        f = floor[material_id[i]]
        if density[i] < f:
            density[i] = f
