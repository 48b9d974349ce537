"""Impact outcome diagnostics (sph.analysis.impact_outcome) against closed forms.

References: kinetic energy in the centre-of-mass frame, (1/2) m_p (v M_t / M_tot)^2 for the
projectile before contact (exact: the projectile's KE fraction is 1 to round-off); the two-body
escape speed sqrt(2 G M_tot / (R_t + R_p)) written out here; a state in which every particle
moves at a known speed has its mass-weighted quantiles at that speed.
"""
import math

import numpy as np
import pytest

from sph.analysis.impact_outcome import impact_outcome

G = 6.67430e-11          # CODATA 2018 (docs/references.md), written out as the reference


def _bodies(n_t=400, n_p=40, v=3000.0, seed=1):
    rng = np.random.default_rng(seed)
    mass = np.concatenate([np.full(n_t, 1e15), np.full(n_p, 2e13)])
    velocity = np.zeros((n_t + n_p, 3))
    velocity[n_t:, 0] = -v
    material = np.concatenate([np.zeros(n_t, int), np.ones(n_p, int)])
    return mass, velocity, material, rng


def test_before_contact_projectile_keeps_all_and_nothing_escapes():
    mass, velocity, material, _ = _bodies()
    M_t, m_p = mass[material == 0].sum(), mass[material == 1].sum()
    out = impact_outcome(mass, velocity, material, G=G, M_t=M_t, m_p=m_p, R_t=1e4, R_p=2e3,
                         impact_speed=3000.0)
    assert out["projectile_kinetic_energy_fraction"] == pytest.approx(1.0, rel=1e-12)
    assert out["escape_speed"] == pytest.approx(math.sqrt(2 * G * (M_t + m_p) / 1.2e4), rel=1e-15)
    # in the COM frame the resting target moves at v m_p / M_tot = 3000 x 8e14 / 4.008e17
    # = 5.99 m/s, below v_esc = sqrt(2 G 4.008e17 / 1.2e4) = 66.8 m/s: none of it escapes
    assert out["escape_speed"] == pytest.approx(66.77, rel=1e-3)
    assert out["target_mass_fraction_above_escape"] == 0.0


def test_uniform_expansion_quantiles_and_cumulative_mass():
    mass, _, material, rng = _bodies()
    mass[:] = 1e15
    M_t, m_p = mass[material == 0].sum(), mass[material == 1].sum()
    v_esc = math.sqrt(2 * G * (M_t + m_p) / 1.2e4)
    directions = rng.normal(size=(mass.size, 3))
    directions /= np.linalg.norm(directions, axis=1)[:, None]
    # balanced pairs (+d, -d) so the centre of mass is at rest and every speed is exactly 5 v_esc
    half = mass.size // 2
    directions[half:] = -directions[:half]
    velocity = 5.0 * v_esc * directions
    out = impact_outcome(mass, velocity, material, G=G, M_t=M_t, m_p=m_p, R_t=1e4, R_p=2e3,
                         impact_speed=3000.0)
    assert out["escape_speed"] == pytest.approx(v_esc, rel=1e-15)
    ej = out["ejecta"]
    assert ej["mass_fraction"] == pytest.approx(1.0, rel=1e-12)
    assert out["target_mass_fraction_above_escape"] == pytest.approx(1.0, rel=1e-12)
    assert ej["speed_quantiles_10_50_90"] == pytest.approx([5.0 * v_esc] * 3, rel=1e-9)
    # M(> v) is the total mass below 5 v_esc and zero above the fastest particle
    assert ej["cumulative_mass_above"][0] == pytest.approx(mass.sum(), rel=1e-12)
    assert ej["cumulative_mass_above"][-1] == 0.0
