name: gypsum_impact_run1
description: Okamoto & Arakawa (2009) run 1 (Jutzi 2015 Table 1) - nylon projectile on a porous gypsum sphere, M_t = 12.1 g, D = 28.8 mm, V_i = 3330.0 m/s; published m_l/M_t = 0.377, V_a = 5.08 m/s; measured at these defaults (12000 target particles, the calibration point of the library Weibull k) 0.372, ~1 min on two idle cores (benchmarks/gypsum), 13 min on one core under load.
dim: 3
seed: 1
kernel: cubic_spline
density: continuity
strength: {enabled: true}
damage: {enabled: true, damage_factor: 0.15}
porosity: {enabled: true, distention_factor: 0.01, elastic_unloading: reversible}   # Jutzi et al. 2008
artificial_viscosity: {alpha: 1.0, beta: 2.0, balsara: true}
materials:
  target:
    library: gypsum        # Tillotson matrix, pressure-dependent yield (eqs. 3-6), P-alpha, Grady-Kipp
  projectile:
    library: nylon
    # hydrodynamic projectile: the ~GPa shock exceeds nylon's ~70 MPa strength by far, and
    # nylon has no fracture model, so with strength its spalled rear (expanded ~200x) kept
    # MPa deviatoric stresses whose elastic work drained u below zero (3000 particles)
    yield_model: none
initial_conditions:
  generator: gypsum_impact
  parameters:
    run: 1
    target_mass: 12.1e-3          # kg (Table 1)
    target_diameter: 28.8e-3      # m (Table 1)
    impact_speed: 3330.0         # m/s (Table 1)
    specific_energy: 3210.0      # J/kg (Table 1); fixes the projectile mass 2 Q M_t / V_i^2 = 7.0 mg
    n_target: 12000          # the resolution the library Weibull k was fitted at (benchmarks/gypsum)
stop: {t_end: 6.0e-5}
output: {snapshot_interval: 2.0e-5, diagnostics_interval_steps: 20}
