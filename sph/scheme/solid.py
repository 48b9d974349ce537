"""Solid-body SPH: the full stress tensor, Hooke's law with a Jaumann rate, and yielding.

Stress ``sigma = -P_eff I + S`` (Libersky & Petschek 1991; Benz & Asphaug 1994), where
``P_eff`` is the EOS pressure with tension removed in proportion to damage
(:func:`sph.strength.yield_strength.damaged_pressure`).

Velocity gradient (gather, optionally with the Randles & Libersky 1996 correction
``L_i = [sum_j V_j (x_j - x_i) (x) grad_i W_ij]^-1``, which makes it exact for linear
velocity fields and improves elastic wave speeds at free surfaces):

    (grad v)_i^ab = sum_j V_j (v_j - v_i)^a (L_i grad_i W_ij)^b,   V_j = m_j / rho_j

Deviatoric stress rate, Hooke's law with the Jaumann (co-rotational) derivative
(Libersky & Petschek 1991; Gray et al. 2001 eq. 9):

    dS/dt = 2 G (eps_dot - tr(eps_dot)/3 I) + Omega S - S Omega
    eps_dot = (grad v + grad v^T) / 2,   Omega = (grad v - grad v^T) / 2

Momentum and energy (Benz & Asphaug 1994 eqs. 4-5, in the pairwise-conservative form):

    dv_i^a/dt = sum_j m_j (sigma_i^ab / rho_i^2 + sigma_j^ab / rho_j^2 - Pi_ij delta^ab
                + (R_i + R_j)^ab f_ij^n) d_b W_ij
    du_i/dt   = - sum_j m_j (sigma_i^ab / rho_i^2) v_ij^a d_b W_ij
                + 1/2 sum_j m_j (Pi_ij delta^ab - (R_i + R_j)^ab f_ij^n) v_ij^a d_b W_ij

whose pair sums cancel exactly against the kinetic energy change. ``R`` is the artificial
stress of :mod:`sph.scheme.artificial_stress` (off unless the scene switches it on).

After every update the deviatoric stress is returned to the yield surface of its material
(:func:`sph.strength.yield_strength.yield_stress`, Jutzi 2015 eqs. 3-9): ``S *= min(1, Y/sqrt(J2))``.

The signal speed and the artificial viscosity use the longitudinal (P-wave) speed
``c_l = sqrt(c^2 + 4 G / (3 rho))``, so the Courant condition covers elastic waves.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from sph.scheme import fluid
from sph.scheme.artificial_stress import artificial_stress_tensors
from sph.scheme.artificial_viscosity import balsara_factor, viscosity_pair
from sph.scheme.gather import (H, MASS, N_KINEMATIC, VX, VY, VZ, X, Y, Z, gather_kinematics,
                               n_tasks, task_particles, task_width)
from sph.kernels import (PAIR_LOOP_FASTMATH, SUPPORT, kernel_value,
                      kernel_value_and_gradient_factor, per_kernel)
from sph.numerics import bits_float, float_bits
from sph.materials import RHO0, SHEAR_MODULUS, YIELD_NONE
from sph.strength.yield_strength import apply_yield_limit, damaged_pressure, shear_rate_invariant, yield_stress


#: row of the density pass's scratch block after the kinematics: the neighbour's volume m/rho
VOLUME = N_KINEMATIC


def _make_solid_density_pass(kernel, summation, corrected):
    def solid_density_pass(dim, position, velocity, mass,
                           smoothing_length, density, neighbours, neighbour_start, neighbour_count,
                           density_rate_out, velocity_gradient_out, divergence_out, curl_out,
                           pair_count_out, active):
        """Density (or its rate), the (corrected) velocity gradient, div v and |curl v|
        of the particles ``active`` (``arange(n)`` with global steps, the active ones of a
        sub-step with individual steps, :mod:`sph.individual_steps`); only their rows are
        written.

        Two stages (:mod:`sph.scheme.gather`): the candidates' fields are copied into a
        contiguous block, then evaluated in one branch-free loop; candidates beyond the
        support (the skin of a reused list) get zero weight, and ``pair_count_out[i]``
        counts the pairs inside it. The 3x3 sums are kept in scalars
        (no per-particle allocation inside the parallel loop). ``summation`` (density by
        summation rather than continuity) and ``corrected`` (the Randles & Libersky
        correction) are compile-time constants, so a run without them does not pay for
        the kernel value, the density sum or the moment matrix (the impacts use neither:
        the pass took 19 % less time without them, benchmarks/core/pair_loops.json).
        """
        support2 = SUPPORT * SUPPORT
        n_active = active.shape[0]
        for task in prange(n_tasks(n_active)):
            # scratch block of the two-stage loop (sph.scheme.gather)
            first, end = task_particles(task, n_active)
            nbr = np.empty((N_KINEMATIC + 1, task_width(active, first, end, neighbour_count)))
            for a in range(first, end):
                i = active[a]
                count = neighbour_count[i]
                base = neighbour_start[i]
                gather_kinematics(nbr, neighbours, base, count, position, velocity,
                                  smoothing_length, mass)
                for k in range(count):
                    nbr[VOLUME, k] = nbr[MASS, k] / density[neighbours[base + k]]
                hi = smoothing_length[i]
                xi = position[i, 0]
                yi = position[i, 1]
                zi = position[i, 2]
                vxi = velocity[i, 0]
                vyi = velocity[i, 1]
                vzi = velocity[i, 2]
                rho_sum = mass[i] * kernel_value(kernel, dim, 0.0, hi)
                drho = 0.0
                # velocity gradient sum_j V_j (v_j - v_i)^a g^b
                l00 = l01 = l02 = l10 = l11 = l12 = l20 = l21 = l22 = 0.0
                # moment matrix sum_j V_j (x_j - x_i)^a g^b
                m00 = m01 = m02 = m10 = m11 = m12 = m20 = m21 = m22 = 0.0
                pairs = 0
                for k in range(count):
                    dx0 = xi - nbr[X, k]
                    dx1 = yi - nbr[Y, k]
                    dx2 = zi - nbr[Z, k]
                    r2 = dx0 * dx0 + dx1 * dx1 + dx2 * dx2
                    h_ij = 0.5 * (hi + nbr[H, k])
                    # no branch on the support: beyond it (the skin of a reused list) both
                    # kernels and their gradients are exactly zero, so such a candidate adds
                    # nothing; the test only counts the pairs
                    inside = r2 < support2 * h_ij * h_ij
                    pairs += 1 if inside else 0
                    r = math.sqrt(r2)
                    w, f = kernel_value_and_gradient_factor(kernel, dim, r, 1.0 / h_ij)
                    mj = nbr[MASS, k]
                    # compile-time switches: a branch on a run-time mode here stops LLVM
                    # from vectorising the loop
                    if summation:
                        rho_sum += mj * w
                    g0 = f * dx0
                    g1 = f * dx1
                    g2 = f * dx2
                    v0 = nbr[VX, k] - vxi
                    v1 = nbr[VY, k] - vyi
                    v2 = nbr[VZ, k] - vzi
                    drho -= mj * (v0 * g0 + v1 * g1 + v2 * g2)
                    vol = nbr[VOLUME, k]
                    a0 = vol * v0
                    a1 = vol * v1
                    a2 = vol * v2
                    l00 += a0 * g0
                    l01 += a0 * g1
                    l02 += a0 * g2
                    l10 += a1 * g0
                    l11 += a1 * g1
                    l12 += a1 * g2
                    l20 += a2 * g0
                    l21 += a2 * g1
                    l22 += a2 * g2
                    if corrected:
                        # x_j - x_i = -dx
                        b0 = -vol * dx0
                        b1 = -vol * dx1
                        b2 = -vol * dx2
                        m00 += b0 * g0
                        m01 += b0 * g1
                        m02 += b0 * g2
                        m10 += b1 * g0
                        m11 += b1 * g1
                        m12 += b1 * g2
                        m20 += b2 * g0
                        m21 += b2 * g1
                        m22 += b2 * g2
                if summation:
                    density[i] = rho_sum
                if corrected:
                    # invert the dim x dim block; fall back to no correction when ill-conditioned
                    ok = True
                    i00 = i01 = i02 = i10 = i11 = i12 = i20 = i21 = i22 = 0.0
                    if dim == 1:
                        if abs(m00) > 1e-3:
                            i00 = 1.0 / m00
                        else:
                            ok = False
                    elif dim == 2:
                        det = m00 * m11 - m01 * m10
                        if det > 1e-3:
                            i00 = m11 / det
                            i11 = m00 / det
                            i01 = -m01 / det
                            i10 = -m10 / det
                        else:
                            ok = False
                    else:
                        det = (m00 * (m11 * m22 - m12 * m21) - m01 * (m10 * m22 - m12 * m20)
                               + m02 * (m10 * m21 - m11 * m20))
                        if det > 1e-3:
                            i00 = (m11 * m22 - m12 * m21) / det
                            i01 = (m02 * m21 - m01 * m22) / det
                            i02 = (m01 * m12 - m02 * m11) / det
                            i10 = (m12 * m20 - m10 * m22) / det
                            i11 = (m00 * m22 - m02 * m20) / det
                            i12 = (m02 * m10 - m00 * m12) / det
                            i20 = (m10 * m21 - m11 * m20) / det
                            i21 = (m01 * m20 - m00 * m21) / det
                            i22 = (m00 * m11 - m01 * m10) / det
                        else:
                            ok = False
                    if ok:
                        # L <- L M^-1
                        c00 = l00 * i00 + l01 * i10 + l02 * i20
                        c01 = l00 * i01 + l01 * i11 + l02 * i21
                        c02 = l00 * i02 + l01 * i12 + l02 * i22
                        c10 = l10 * i00 + l11 * i10 + l12 * i20
                        c11 = l10 * i01 + l11 * i11 + l12 * i21
                        c12 = l10 * i02 + l11 * i12 + l12 * i22
                        c20 = l20 * i00 + l21 * i10 + l22 * i20
                        c21 = l20 * i01 + l21 * i11 + l22 * i21
                        c22 = l20 * i02 + l21 * i12 + l22 * i22
                        l00, l01, l02 = c00, c01, c02
                        l10, l11, l12 = c10, c11, c12
                        l20, l21, l22 = c20, c21, c22
                velocity_gradient_out[i, 0, 0] = l00
                velocity_gradient_out[i, 0, 1] = l01
                velocity_gradient_out[i, 0, 2] = l02
                velocity_gradient_out[i, 1, 0] = l10
                velocity_gradient_out[i, 1, 1] = l11
                velocity_gradient_out[i, 1, 2] = l12
                velocity_gradient_out[i, 2, 0] = l20
                velocity_gradient_out[i, 2, 1] = l21
                velocity_gradient_out[i, 2, 2] = l22
                density_rate_out[i] = drho
                divergence_out[i] = l00 + l11 + l22
                c0 = l21 - l12
                c1 = l02 - l20
                c2 = l10 - l01
                curl_out[i] = math.sqrt(c0 * c0 + c1 * c1 + c2 * c2)
                pair_count_out[i] = pairs

    return solid_density_pass


#: solid_density_pass(kernel, summation, corrected, dim, position, ...): one compiled loop
#: per kernel, density mode and gradient correction
solid_density_pass = per_kernel(_make_solid_density_pass, n_flags=2, parallel=True,
                                fastmath=PAIR_LOOP_FASTMATH)


@njit(cache=True, parallel=True)
def solid_particle_update(params, material_id, yield_model, density, pressure, sound_speed,
                          deviatoric_stress, velocity_gradient, damage, has_damage,
                          effective_pressure_out, longitudinal_speed_out, stress_rate_out):
    """Per particle: effective pressure, P-wave speed and the Jaumann stress rate."""
    n = density.shape[0]
    for i in prange(n):
        m = material_id[i]
        d = damage[i] if has_damage else 0.0
        effective_pressure_out[i] = damaged_pressure(pressure[i], d)
        shear = params[m, SHEAR_MODULUS] if yield_model[m] != YIELD_NONE else 0.0
        c = sound_speed[i]
        # the shear term uses rho >= rho0 / 2: an ejected, strongly expanded particle
        # (rho ~ 1e-6 rho0) would otherwise claim c_l ~ 1e7 m/s and stall every neighbour's
        # time step, although its material is long broken
        rho_shear = max(density[i], 0.5 * params[m, RHO0])
        longitudinal_speed_out[i] = math.sqrt(c * c + 4.0 * shear / (3.0 * rho_shear))
        if shear == 0.0:
            for a in range(3):
                for b in range(3):
                    stress_rate_out[i, a, b] = 0.0
            continue
        L = velocity_gradient[i]
        trace = (L[0, 0] + L[1, 1] + L[2, 2]) / 3.0
        S = deviatoric_stress[i]
        for a in range(3):
            for b in range(3):
                strain = 0.5 * (L[a, b] + L[b, a])
                if a == b:
                    strain -= trace
                rot = 0.0
                for c in range(3):
                    # (Omega S - S Omega)_ab with Omega_ac = (L_ac - L_ca) / 2
                    rot += 0.5 * (L[a, c] - L[c, a]) * S[c, b] - S[a, c] * 0.5 * (L[c, b] - L[b, c])
                stress_rate_out[i, a, b] = 2.0 * shear * strain + rot


# rows of the force pass's scratch block after the kinematics (sph.scheme.gather)
RHO, SPEED, VISCOSITY_FACTOR = N_KINEMATIC, N_KINEMATIC + 1, N_KINEMATIC + 2
#: first of the six rows of sigma / rho^2 (xx, yy, zz, xy, xz, yz)
SIGMA = N_KINEMATIC + 3
N_FORCE_ROWS = SIGMA + 6
#: with artificial stress: the particle spacing and the six components of R
SPACING = N_FORCE_ROWS
ART = SPACING + 1
N_ARTIFICIAL_STRESS_ROWS = 7
_ROW = np.array([0, 1, 2, 0, 0, 1])
_COL = np.array([0, 1, 2, 1, 2, 2])


def _make_solid_force_pass(kernel, use_artificial_stress):
    def solid_force_pass(dim, position, velocity, mass, smoothing_length, density,
                         effective_pressure, deviatoric_stress, longitudinal_speed, divergence,
                         curl, neighbours, neighbour_start, neighbour_count, av_alpha, av_beta, use_balsara,
                         use_switch, viscosity_alpha, artificial_stress,
                         artificial_stress_exponent,
                         acceleration_out, energy_rate_out, signal_speed_out, active):
        """Acceleration, du/dt and the largest pair signal speed of the particles
        ``active`` (every particle with global steps); only those rows are written. The
        per-particle factors are computed for all particles (inactive neighbours enter
        with their predicted state). With ``use_switch`` each particle's viscosity factor
        is scaled by its own ``viscosity_alpha`` / ``av_alpha``
        (:mod:`sph.scheme.viscosity_switch`)."""
        n = position.shape[0]
        support2 = SUPPORT * SUPPORT
        # per-particle factors every neighbour reads: sigma / rho^2 (6 components), the Balsara
        # factor and the particle spacing, computed once instead of once per pair
        sigma_over_rho2 = np.empty((n, 6))
        balsara = np.ones(n)
        spacing = np.empty(n)
        inv_alpha = 1.0 / av_alpha if av_alpha > 0.0 else 0.0
        for i in prange(n):
            inv_rho2 = 1.0 / (density[i] * density[i])
            p_eff = effective_pressure[i]
            sigma_over_rho2[i, 0] = (deviatoric_stress[i, 0, 0] - p_eff) * inv_rho2
            sigma_over_rho2[i, 1] = (deviatoric_stress[i, 1, 1] - p_eff) * inv_rho2
            sigma_over_rho2[i, 2] = (deviatoric_stress[i, 2, 2] - p_eff) * inv_rho2
            sigma_over_rho2[i, 3] = deviatoric_stress[i, 0, 1] * inv_rho2
            sigma_over_rho2[i, 4] = deviatoric_stress[i, 0, 2] * inv_rho2
            sigma_over_rho2[i, 5] = deviatoric_stress[i, 1, 2] * inv_rho2
            if use_balsara:
                balsara[i] = balsara_factor(divergence[i], curl[i], longitudinal_speed[i],
                                            smoothing_length[i])
            if use_switch:
                balsara[i] *= viscosity_alpha[i] * inv_alpha
            spacing[i] = (mass[i] / density[i]) ** (1.0 / dim) if use_artificial_stress else 0.0
        n_active = active.shape[0]
        n_rows = N_FORCE_ROWS + (N_ARTIFICIAL_STRESS_ROWS if use_artificial_stress else 0)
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
                    nbr[SPEED, k] = longitudinal_speed[j]
                    nbr[VISCOSITY_FACTOR, k] = balsara[j]
                    for c in range(6):
                        nbr[SIGMA + c, k] = sigma_over_rho2[j, c]
                    if use_artificial_stress:
                        nbr[SPACING, k] = spacing[j]
                        for c in range(6):
                            nbr[ART + c, k] = artificial_stress[j, _ROW[c], _COL[c]]
                hi = smoothing_length[i]
                rho_i = density[i]
                s00 = sigma_over_rho2[i, 0]
                s11 = sigma_over_rho2[i, 1]
                s22 = sigma_over_rho2[i, 2]
                s01 = sigma_over_rho2[i, 3]
                s02 = sigma_over_rho2[i, 4]
                s12 = sigma_over_rho2[i, 5]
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
                    inv_h = 1.0 / h_ij
                    w, f = kernel_value_and_gradient_factor(kernel, dim, r, inv_h)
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
                    vsig = ci + cj - 3.0 * min(vdotx, 0.0) / max(r, 1e-300)
                    vsig = vsig if inside else 0.0
                    t00 = s00 + nbr[SIGMA, k] - visc
                    t11 = s11 + nbr[SIGMA + 1, k] - visc
                    t22 = s22 + nbr[SIGMA + 2, k] - visc
                    t01 = s01 + nbr[SIGMA + 3, k]
                    t02 = s02 + nbr[SIGMA + 4, k]
                    t12 = s12 + nbr[SIGMA + 5, k]
                    # energy: own stress (-sigma_i/rho_i^2 v_ij . dW) plus half the viscous work
                    own = (s00 * vx * gx + s11 * vy * gy + s22 * vz * gz
                           + s01 * (vx * gy + vy * gx) + s02 * (vx * gz + vz * gx)
                           + s12 * (vy * gz + vz * gy))
                    e_extra = 0.5 * visc * (vx * gx + vy * gy + vz * gz)
                    if use_artificial_stress:
                        spacing_ij = 0.5 * (spacing[i] + nbr[SPACING, k])
                        w_ratio = w / kernel_value(kernel, dim, spacing_ij, h_ij)
                        if artificial_stress_exponent == 4.0:
                            # the usual n = 4 (Monaghan 2000): two products instead of pow()
                            fn = w_ratio * w_ratio
                            fn *= fn
                        else:
                            fn = w_ratio ** artificial_stress_exponent
                        r00 = (artificial_stress[i, 0, 0] + nbr[ART, k]) * fn
                        r11 = (artificial_stress[i, 1, 1] + nbr[ART + 1, k]) * fn
                        r22 = (artificial_stress[i, 2, 2] + nbr[ART + 2, k]) * fn
                        r01 = (artificial_stress[i, 0, 1] + nbr[ART + 3, k]) * fn
                        r02 = (artificial_stress[i, 0, 2] + nbr[ART + 4, k]) * fn
                        r12 = (artificial_stress[i, 1, 2] + nbr[ART + 5, k]) * fn
                        t00 += r00
                        t11 += r11
                        t22 += r22
                        t01 += r01
                        t02 += r02
                        t12 += r12
                        e_extra -= 0.5 * (r00 * vx * gx + r11 * vy * gy + r22 * vz * gz
                                          + r01 * (vx * gy + vy * gx) + r02 * (vx * gz + vz * gx)
                                          + r12 * (vy * gz + vz * gy))
                    mj = nbr[MASS, k]
                    ax += mj * (t00 * gx + t01 * gy + t02 * gz)
                    ay += mj * (t01 * gx + t11 * gy + t12 * gz)
                    az += mj * (t02 * gx + t12 * gy + t22 * gz)
                    du += mj * (-own + e_extra)
                    vsig_max_bits = max(vsig_max_bits, float_bits(vsig))
                acceleration_out[i, 0] = ax
                acceleration_out[i, 1] = ay
                acceleration_out[i, 2] = az
                energy_rate_out[i] = du
                signal_speed_out[i] = bits_float(vsig_max_bits)

    return solid_force_pass


#: solid_force_pass(kernel, use_artificial_stress, dim, position, ...): one compiled loop per
#: kernel and artificial-stress switch
solid_force_pass = per_kernel(_make_solid_force_pass, n_flags=1, parallel=True,
                              fastmath=PAIR_LOOP_FASTMATH)


@njit(cache=True, parallel=True)
def return_to_yield_surface(params, material_id, yield_model, friction_law, pressure,
                            specific_internal_energy, damage, has_damage, distention,
                            has_porosity, density, velocity_gradient, smoothing_length,
                            deviatoric_stress, yield_out):
    n = density.shape[0]
    for i in prange(n):
        m = material_id[i]
        model = yield_model[m]
        d = damage[i] if has_damage else 0.0
        p_eff = damaged_pressure(pressure[i], d)
        alpha = distention[i] if has_porosity else 1.0
        rho_s = alpha * density[i]
        gamma_dot = 0.0
        if friction_law[m] != 0:
            gamma_dot = shear_rate_invariant(velocity_gradient[i])
        y = yield_stress(model, friction_law[m], params[m], p_eff, specific_internal_energy[i],
                         d, gamma_dot, rho_s, smoothing_length[i])
        yield_out[i] = y
        apply_yield_limit(deviatoric_stress[i], y)


class SolidScheme:
    """Stress-tensor SPH; replaces the fluid scheme when a scene switches strength on."""

    name = "solid"

    def __init__(self, scene: dict):
        strength = scene["strength"]
        self.corrected = bool(strength.get("corrected_gradients", False))
        art = scene["artificial_stress"]
        self.use_artificial_stress = bool(art.get("enabled", False))
        self.epsilon = float(art.get("epsilon", 0.3))
        self.exponent = float(art.get("exponent", 4.0))

    def setup(self, sim):
        p = sim.particles
        n = p.n
        p.add_field("deviatoric_stress")
        self._sim = sim
        sim.register("velocity_gradient", np.zeros((n, 3, 3)))
        sim.register("stress_rate", np.zeros((n, 3, 3)))
        sim.register("effective_pressure", np.zeros(n))
        sim.register("longitudinal_speed", np.zeros(n))
        sim.register("yield_stress", np.zeros(n))
        if self.use_artificial_stress:
            sim.register("artificial_stress", np.zeros((n, 3, 3)))
        self._dummy = np.zeros(1)
        self._dummy_tensor = np.zeros((1, 3, 3))
        sim._refresh_aliases()

    def evolved(self, sim):
        return [("deviatoric_stress", "stress_rate")]

    @property
    def has_damage(self) -> bool:
        # looked up at every call: a damage process may add the field after this setup
        return self._sim.particles.has("damage")

    def _damage(self, sim):
        return sim.particles.damage if self.has_damage else self._dummy

    def density_pass(self, sim):
        p = sim.particles
        nb = sim.neighbours
        solid_density_pass(sim.kernel, sim.density_mode == fluid.DENSITY_SUMMATION,
                           self.corrected, sim.dim, p.position,
                           p.velocity, p.mass, p.smoothing_length, p.density, nb.neighbours,
                           nb.neighbour_start, nb.neighbour_count, sim.density_rate, sim.arrays["velocity_gradient"],
                           sim.divergence, sim.curl, sim.pair_count, sim.active)

    def force_pass(self, sim):
        p = sim.particles
        nb = sim.neighbours
        mt = sim.materials
        solid_particle_update(mt.params, p.material_id, mt.yield_model, p.density, p.pressure,
                              p.sound_speed, p.deviatoric_stress, sim.arrays["velocity_gradient"],
                              self._damage(sim), self.has_damage, sim.arrays["effective_pressure"],
                              sim.arrays["longitudinal_speed"], sim.arrays["stress_rate"])
        if self.use_artificial_stress:
            artificial_stress_tensors(p.deviatoric_stress, sim.arrays["effective_pressure"],
                                      p.density, self.epsilon, sim.arrays["artificial_stress"])
        solid_force_pass(sim.kernel, self.use_artificial_stress, sim.dim, p.position,
                         p.velocity, p.mass, p.smoothing_length,
                         p.density, sim.arrays["effective_pressure"], p.deviatoric_stress,
                         sim.arrays["longitudinal_speed"], sim.divergence, sim.curl,
                         nb.neighbours, nb.neighbour_start, nb.neighbour_count, sim.av_alpha,
                         sim.av_beta,
                         sim.balsara, sim.use_switch, sim.viscosity_alpha,
                         sim.arrays.get("artificial_stress", self._dummy_tensor),
                         self.exponent, sim.acceleration, sim.energy_rate, sim.signal_speed,
                         sim.active)

    def constrain(self, sim):
        p = sim.particles
        mt = sim.materials
        has_porosity = p.has("distention")
        return_to_yield_surface(mt.params, p.material_id, mt.yield_model, mt.friction_law,
                                p.pressure, p.specific_internal_energy, self._damage(sim),
                                self.has_damage, p.distention if has_porosity else self._dummy,
                                has_porosity, p.density, sim.arrays["velocity_gradient"],
                                p.smoothing_length, p.deviatoric_stress, sim.arrays["yield_stress"])
