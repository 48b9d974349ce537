name: sod
description: 1D Sod (1978) shock tube, ideal gas gamma = 1.4, against the exact Riemann solution at t = 0.2 s; these defaults (400 particles left of the interface) give an L1 density error of 0.0059 in |x| < 0.5 (tested below 0.0077) and a velocity total variation 3.6 % above the exact one (post-shock oscillations; tested below 5 %), under a second.
dim: 1
kernel: cubic_spline
density: summation
artificial_viscosity: {alpha: 1.0, beta: 2.0, balsara: false}
materials:
  gas:
    # dimensionless test problem written in SI: densities in kg/m^3, pressures in Pa
    eos: ideal_gas
    gamma: 1.4
initial_conditions:
  generator: shock_tube
  parameters:
    left: {density: 1.0, pressure: 1.0, velocity: 0.0}
    right: {density: 0.125, pressure: 0.1, velocity: 0.0}
    x_min: -1.0
    x_max: 1.0
    x_interface: 0.0
    n_left: 400
time: {courant: 0.3}
stop: {t_end: 0.2}
output: {snapshot_interval: 0.05}
