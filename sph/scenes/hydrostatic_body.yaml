name: hydrostatic_body
description: "A self-gravitating soft elastic ball (R = 100 km) in lithostatic equilibrium, left alone; it must stay put: at these defaults (2000 particles, 4.2 dynamical times) rms radius and central pressure change by 0.05 % and 1.1 % (tested 2 %), ~1 min on one core."
# The material is soft on purpose: its sound-crossing time R/c (~630 s) is comparable to the
# dynamical time sqrt(R^3/GM) (~1300 s), so gravity, not stiffness, holds the profile
# (central compression ~ 10 %) and a few dynamical times take a few hundred steps. A rock
# of this size would be ~1e4 times stiffer than its own weight, and "staying put" would
# test the elasticity, not the balance of pressure and gravity.
# hcp lattice and eta = 1.5 (~125 neighbours): with the default eta = 1.2 the SPH pressure
# gradient of the lattice is ~3 % off in the interior (measured at t = 0), which sets off a
# slow core oscillation of ~5 % in pressure; at eta = 1.5 it is 0.3 %.
dim: 3
kernel: cubic_spline
smoothing: {eta: 1.5}
density: continuity
strength: {enabled: true}
gravity: {self_gravity: true, theta: 0.5}
materials:
  body:
    eos: murnaghan
    yield_model: elastic
    rho0: 2000.0            # kg/m^3 (test material)
    murnaghan_K0: 5.0e+7    # Pa: P_c / K0 ~ 0.1
    murnaghan_n: 4.0
    bulk_modulus: 5.0e+7
    shear_modulus: 2.5e+7
initial_conditions:
  generator: self_gravitating_body
  parameters: {radius: 100000.0, n_particles: 2000, method: hcp, lithostatic: true}
stop: {t_end: 5500.0}
output: {snapshot_interval: 500.0, diagnostics_interval_steps: 10}
