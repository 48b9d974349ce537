"""Impact-energy definitions and catastrophic-disruption scaling laws, in SI units.

Everything here is closed-form and imports only numpy, so the Snakemake workflow can use it
to plan a grid without slowing DAG construction. Functions accept floats or numpy arrays.

Definitions (Jutzi 2015, sec. 1 and eq. 1; Leinhardt & Stewart 2012, hereafter LS2012):

* specific impact energy          Q   = 0.5 m_p v^2 / M_t
* reduced mass                    mu  = m_p M_t / M_tot,  M_tot = m_p + M_t
* reduced specific impact energy  Q_R = 0.5 mu V_i^2 / M_tot                 (Jutzi 2015 eq. 1)
* combined radius                 R_C1 = (3 M_tot / (4 pi rho_1))^(1/3), rho_1 = 1000 kg/m^3
* LS2012 catastrophic disruption threshold for a head-on impact (LS2012 eqs. 22, 28)
      Q*_RD,gamma=1 = c* (4 pi / 5) rho_1 G R_C1^2
      Q*_RD = Q*_RD,gamma=1 ((1 + gamma)^2 / (4 gamma))^(2 / (3 mu-bar) - 1),  gamma = m_p / M_t
  with c* = 1.9 +- 0.3 and mu-bar = 0.36 +- 0.01 (LS2012 "small bodies" values).
  Note the brackets: (1+gamma)^2 / (4 gamma), not (1+gamma)^2 / 4 * gamma.
* oblique impacts (LS2012 eqs. 11-12, 23): the interacting mass fraction of the projectile
      alpha = (3 r l^2 - l^3) / (4 r^3),  l = (R + r)(1 - sin theta)   (alpha = 1 when l >= 2 r)
      mu_alpha = alpha m_p M_t / (alpha m_p + M_t)
      Q'*_RD = Q*_RD (mu / mu_alpha)^(2 - 3 mu-bar / 2)
* LS2012 universal law for the largest remnant (LS2012 eqs. 5 and 44)
      M_lr / M_tot = 1 - 0.5 Q_R / Q*_RD                 for Q_R / Q*_RD < 1.8
      M_lr / M_tot = 0.1 (Q_R / (1.8 Q*_RD))^(-1.5)       otherwise
* Benz & Asphaug (1999) strength + gravity law, in cgs in the paper:
      Q*_D = Q_0 (R / 1 cm)^a + B rho (R / 1 cm)^b      [erg/g; R in cm; rho in g/cm^3]
  evaluated here from SI arguments and returned in J/kg (1 erg/g = 1e-4 J/kg).
  Note: B&A 1999 use Q (not Q_R) and the target radius R_t.
"""
from __future__ import annotations

import math

import numpy as np

#: Newtonian constant of gravitation, m^3 kg^-1 s^-2 (CODATA 2018, via scipy.constants).
from handoff.constants import G_SI as G
#: Reference density of the combined radius R_C1, kg/m^3 (LS2012 sec. 2; Jutzi 2015 sec. 1).
RHO_1 = 1000.0
#: LS2012 dimensionless disruption-energy constant for small bodies, c* = 1.9 +- 0.3.
C_STAR = 1.9
#: LS2012 velocity exponent mu-bar = 0.36 +- 0.01 (point-source coupling parameter).
MU_BAR = 0.36
#: Upper end of the linear branch of the LS2012 universal law (Q_R / Q*_RD = 1.8).
UNIVERSAL_LAW_BREAK = 1.8

#: 1 erg/g in J/kg.
ERG_PER_G = 1.0e-4

#: Benz & Asphaug (1999) fit parameters (their Table III), cgs: Q_0 in erg/g, B in
#: erg cm^3 g^-2 (with R in cm); ``rho`` is the material density in kg/m^3 (Tillotson
#: rho_0 of their basalt and ice, see docs/references.md).
BENZ_ASPHAUG_1999 = {
    "basalt_3kms": {"Q_0": 3.5e7, "a": -0.38, "B": 0.3, "b": 1.36, "rho": 2700.0, "speed": 3.0e3},
    "basalt_5kms": {"Q_0": 9.0e7, "a": -0.36, "B": 0.5, "b": 1.36, "rho": 2700.0, "speed": 5.0e3},
    "ice_3kms": {"Q_0": 1.6e7, "a": -0.39, "B": 1.2, "b": 1.26, "rho": 917.0, "speed": 3.0e3},
    "ice_0.5kms": {"Q_0": 7.0e7, "a": -0.45, "B": 2.1, "b": 1.19, "rho": 917.0, "speed": 0.5e3},
}


# --- energies and masses -------------------------------------------------------------------

def sphere_mass(radius, density):
    """Mass of a uniform sphere, kg."""
    return 4.0 / 3.0 * math.pi * np.asarray(density, dtype=float) * np.asarray(radius, dtype=float) ** 3


def sphere_radius(mass, density):
    """Radius of a uniform sphere of the given mass, m."""
    return (3.0 * np.asarray(mass, dtype=float) / (4.0 * math.pi * np.asarray(density, dtype=float))) ** (1.0 / 3.0)


def reduced_mass(m_p, M_t):
    """mu = m_p M_t / (m_p + M_t), kg."""
    m_p = np.asarray(m_p, dtype=float)
    M_t = np.asarray(M_t, dtype=float)
    return m_p * M_t / (m_p + M_t)


def specific_impact_energy(m_p, M_t, v):
    """Q = 0.5 m_p v^2 / M_t, J/kg (Jutzi 2015 sec. 1)."""
    return 0.5 * np.asarray(m_p, dtype=float) * np.asarray(v, dtype=float) ** 2 / np.asarray(M_t, dtype=float)


def reduced_specific_impact_energy(m_p, M_t, v):
    """Q_R = 0.5 mu V_i^2 / M_tot, J/kg (Jutzi 2015 eq. 1; LS2012 eq. 1)."""
    m_p = np.asarray(m_p, dtype=float)
    M_t = np.asarray(M_t, dtype=float)
    return 0.5 * reduced_mass(m_p, M_t) * np.asarray(v, dtype=float) ** 2 / (m_p + M_t)


def combined_radius(M_tot, rho_1=RHO_1):
    """R_C1 = (3 M_tot / (4 pi rho_1))^(1/3), m: the radius of the combined mass at 1 g/cm^3."""
    return sphere_radius(M_tot, rho_1)


# --- Leinhardt & Stewart (2012) ------------------------------------------------------------

def qstar_rd_gamma1(R_C1, c_star=C_STAR, rho_1=RHO_1):
    """Q*_RD for equal masses: c* (4 pi / 5) rho_1 G R_C1^2, J/kg (LS2012 eq. 28)."""
    return c_star * (4.0 * math.pi / 5.0) * rho_1 * G * np.asarray(R_C1, dtype=float) ** 2


def qstar_rd_ls2012(R_C1, gamma, c_star=C_STAR, mu_bar=MU_BAR, rho_1=RHO_1):
    """Head-on Q*_RD for mass ratio gamma = m_p / M_t, J/kg (LS2012 eq. 23 with eq. 28).

    Q*_RD = Q*_RD,gamma=1 ((1 + gamma)^2 / (4 gamma))^(2 / (3 mu-bar) - 1)
    """
    gamma = np.asarray(gamma, dtype=float)
    mass_ratio_factor = (1.0 + gamma) ** 2 / (4.0 * gamma)   # brackets matter (see module doc)
    return qstar_rd_gamma1(R_C1, c_star, rho_1) * mass_ratio_factor ** (2.0 / (3.0 * mu_bar) - 1.0)


def interacting_mass_fraction(R_t, r_p, angle_deg):
    """Fraction alpha of the projectile mass that intersects the target (LS2012 eqs. 11-12).

    l = (R + r)(1 - sin theta) is the projected overlap length; alpha = (3 r l^2 - l^3) / (4 r^3)
    while l < 2 r, and alpha = 1 (the whole projectile interacts) once l >= 2 r.
    theta is the impact angle from the surface normal (0 = head-on), so b = sin theta.
    """
    R_t = np.asarray(R_t, dtype=float)
    r_p = np.asarray(r_p, dtype=float)
    b = np.sin(np.radians(np.asarray(angle_deg, dtype=float)))
    l = (R_t + r_p) * (1.0 - b)
    alpha = (3.0 * r_p * l ** 2 - l ** 3) / (4.0 * r_p ** 3)
    return np.where(l >= 2.0 * r_p, 1.0, alpha)


def oblique_qstar_correction(m_p, M_t, alpha, mu_bar=MU_BAR):
    """Factor (mu / mu_alpha)^(2 - 3 mu-bar / 2) turning head-on Q*_RD into Q'*_RD (LS2012 eq. 23)."""
    m_p = np.asarray(m_p, dtype=float)
    M_t = np.asarray(M_t, dtype=float)
    alpha = np.asarray(alpha, dtype=float)
    mu = reduced_mass(m_p, M_t)
    mu_alpha = alpha * m_p * M_t / (alpha * m_p + M_t)
    return (mu / mu_alpha) ** (2.0 - 1.5 * mu_bar)


def qstar_rd_ls2012_oblique(R_t, r_p, rho_t, rho_p, angle_deg, c_star=C_STAR, mu_bar=MU_BAR,
                            rho_1=RHO_1):
    """Q'*_RD for a given target, projectile and impact angle, J/kg (LS2012 eqs. 11-12, 23, 28)."""
    M_t = sphere_mass(R_t, rho_t)
    m_p = sphere_mass(r_p, rho_p)
    head_on = qstar_rd_ls2012(combined_radius(M_t + m_p, rho_1), m_p / M_t, c_star, mu_bar, rho_1)
    alpha = interacting_mass_fraction(R_t, r_p, angle_deg)
    return head_on * oblique_qstar_correction(m_p, M_t, alpha, mu_bar)


def largest_remnant_fraction(Q_R, Q_RD_star):
    """LS2012 universal law M_lr / M_tot as a function of Q_R / Q*_RD (LS2012 eqs. 5, 44)."""
    x = np.asarray(Q_R, dtype=float) / np.asarray(Q_RD_star, dtype=float)
    linear = 1.0 - 0.5 * x
    supercatastrophic = 0.1 * (np.maximum(x, 1e-300) / UNIVERSAL_LAW_BREAK) ** (-1.5)
    return np.where(x < UNIVERSAL_LAW_BREAK, linear, supercatastrophic)


def energy_for_remnant_fraction(fraction, Q_RD_star):
    """Inverse of :func:`largest_remnant_fraction`: the Q_R that gives M_lr / M_tot = fraction."""
    f = np.asarray(fraction, dtype=float)
    Q_RD_star = np.asarray(Q_RD_star, dtype=float)
    linear = 2.0 * (1.0 - f) * Q_RD_star
    supercatastrophic = UNIVERSAL_LAW_BREAK * Q_RD_star * (np.maximum(f, 1e-300) / 0.1) ** (-1.0 / 1.5)
    return np.where(f > 0.1, linear, supercatastrophic)


# --- Benz & Asphaug (1999) -----------------------------------------------------------------

def qstar_d_benz_asphaug(R, Q_0, a, B, b, rho):
    """Benz & Asphaug (1999) Q*_D(R) in J/kg from SI arguments.

    R in m, rho in kg/m^3; Q_0 (erg/g), a, B (cgs), b as in their Table III. The law is
    evaluated in cgs, Q*_D = Q_0 (R/1 cm)^a + B rho[g/cm^3] (R/1 cm)^b erg/g, then converted.
    """
    R_cm = 100.0 * np.asarray(R, dtype=float)
    rho_cgs = 1.0e-3 * np.asarray(rho, dtype=float)
    return ERG_PER_G * (Q_0 * R_cm ** a + B * rho_cgs * R_cm ** b)


def qstar_d_benz_asphaug_table(R, name="basalt_3kms"):
    """B&A 1999 Q*_D(R), J/kg, for one row of :data:`BENZ_ASPHAUG_1999`."""
    p = BENZ_ASPHAUG_1999[name]
    return qstar_d_benz_asphaug(R, p["Q_0"], p["a"], p["B"], p["b"], p["rho"])


# --- inverse problem: the projectile for a requested Q_R -----------------------------------

def mass_ratio_for_energy(Q_R, v):
    """Mass ratio gamma = m_p / M_t (<= 1) that gives reduced specific energy Q_R at speed v.

    From eq. 1, 2 Q_R / v^2 = mu / M_tot = gamma / (1 + gamma)^2 =: k, i.e. the quadratic
    k gamma^2 + (2k - 1) gamma + k = 0. Its roots are gamma and 1/gamma; the smaller is
    gamma = 2k / ((1 - 2k) + sqrt(1 - 4k)), written without the cancellation of the textbook
    form. Q_R cannot exceed v^2 / 8 (k = 1/4, equal masses); larger values raise ValueError.
    """
    k = 2.0 * np.asarray(Q_R, dtype=float) / np.asarray(v, dtype=float) ** 2
    if np.any(k > 0.25) or np.any(k <= 0.0):
        raise ValueError(f"Q_R must lie in (0, v^2/8]; got 2 Q_R / v^2 = {k} (at most 0.25)")
    return 2.0 * k / ((1.0 - 2.0 * k) + np.sqrt(np.maximum(1.0 - 4.0 * k, 0.0)))


def projectile_radius(Q_R, R_t, rho_t, rho_p, v):
    """Projectile radius r_p (m) that gives reduced specific energy Q_R (J/kg) at speed v (m/s).

    The target (radius R_t, density rho_t) and projectile (density rho_p) are uniform spheres;
    m_p = gamma(Q_R, v) M_t with gamma from :func:`mass_ratio_for_energy`.
    """
    M_t = sphere_mass(R_t, rho_t)
    m_p = mass_ratio_for_energy(Q_R, v) * M_t
    return sphere_radius(m_p, rho_p)


def ls2012_qstar_for_target(R_t, rho_t, rho_p, v, angle_deg=45.0, c_star=C_STAR, mu_bar=MU_BAR,
                            rho_1=RHO_1):
    """Self-consistent LS2012 Q'*_RD (J/kg) of a target hit at speed v and angle theta.

    Q*_RD depends on the projectile (through gamma, R_C1 and alpha), and the projectile that
    delivers a given Q_R depends on Q_R. This solves Q_R = Q'*_RD(projectile(Q_R)) by bisection
    in log Q_R on (0, v^2/8]; log Q_R - log Q'*_RD rises monotonically with Q_R. Returns nan
    where even equal masses (Q_R = v^2/8) do not reach the threshold. Scalar arguments.
    """
    q_max = v * v / 8.0

    def excess(log_q):
        # exp(log(v^2/8)) can round one ulp above v^2/8 (it does for v = 1e9 m/s), which
        # mass_ratio_for_energy rightly rejects; the bracket's top is v^2/8 itself
        q = min(math.exp(log_q), q_max)
        r_p = float(projectile_radius(q, R_t, rho_t, rho_p, v))
        return log_q - math.log(float(qstar_rd_ls2012_oblique(R_t, r_p, rho_t, rho_p, angle_deg,
                                                              c_star, mu_bar, rho_1)))

    hi = math.log(q_max)
    lo = hi - 80.0
    if excess(hi) < 0.0:
        return float("nan")
    for _ in range(200):          # 80 e-folds / 2^200: far below double precision
        mid = 0.5 * (lo + hi)
        if excess(mid) < 0.0:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-14:
            break
    return min(math.exp(0.5 * (lo + hi)), q_max)
