name: rubber_rings
description: Two colliding elastic rubber rings in 2D (Gray, Monaghan & Swift 2001); with artificial stress they bounce and separate as two intact rings by t = 160 (spacing 0.2, 1120 particles, energy drift 1.7e-6 against the tested 1e-4), ~10-30 s on one core.
dim: 2
kernel: cubic_spline
density: continuity
strength: {enabled: true, corrected_gradients: false}
artificial_stress: {enabled: true, epsilon: 0.3, exponent: 4}
artificial_viscosity: {alpha: 1.0, beta: 1.0, balsara: false}
materials:
  rubber:
    # Gray et al. (2001) units: rho0 = 1, K = 1, G = 0.22 (here read as SI)
    library: rubber_dimensionless
initial_conditions:
  generator: rubber_rings
  parameters: {inner_radius: 3.0, outer_radius: 4.0, separation: 10.0, speed_fraction: 0.059, spacing: 0.2}
time: {courant: 0.3}
# t_end 160: contact at t ~ 17, the rings rebound and are apart again, moving away, well before 160
stop: {t_end: 160.0}
output: {snapshot_interval: 40.0}
