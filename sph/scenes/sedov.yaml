name: sedov
description: 3D Sedov-Taylor blast wave, E = 1 J in a uniform gas (rho = 1 kg/m^3, gamma = 5/3); shock radius against R = 1.152 (E t^2 / rho)^(1/5) within 5 % at these defaults (32^3 particles, measured -4.8 %; 24^3 gives -7 %), ~10-30 s on one core.
dim: 3
kernel: cubic_spline
density: summation
artificial_viscosity: {alpha: 1.0, beta: 2.0, balsara: false}
materials:
  gas:
    eos: ideal_gas
    gamma: 1.6666666666666667
initial_conditions:
  generator: sedov
  parameters:
    n_per_side: 32      # 32^3 is the smallest lattice within 5 % (benchmarks/README.md)
    half_width: 0.5
    density: 1.0
    energy: 1.0
    ambient_pressure: 1.0e-5
time: {courant: 0.3}
stop: {t_end: 0.05}
output: {snapshot_interval: 0.025}
