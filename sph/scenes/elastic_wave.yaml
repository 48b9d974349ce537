name: elastic_wave
description: Longitudinal elastic wave in a rubber bar (1D uniaxial strain); pulse speed between t = 1 and 3 ms against c_l = sqrt((K + 4G/3) / rho) = 145.0 m/s within 3 % at these defaults (400 particles, measured +1.9 %), a few seconds.
dim: 1
kernel: cubic_spline
density: continuity
strength: {enabled: true, corrected_gradients: true}
artificial_viscosity: {alpha: 0.5, beta: 1.0, balsara: false}
materials:
  bar:
    library: rubber
initial_conditions:
  generator: elastic_wave
  parameters: {length: 1.0, n_along: 400, amplitude: 1.0e-3, pulse_width: 0.02}
# t_end 3 ms: the right-moving pulse starts at x = 0.5 m and reaches the free end (x = 1 m)
# at ~3.4 ms, after which its reflection spoils the speed measurement
stop: {t_end: 0.003}
output: {snapshot_interval: 0.001}
