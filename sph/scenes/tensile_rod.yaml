name: tensile_rod
description: "Basalt bar (1D, uniaxial strain) pulled apart at a constant strain rate v = eps_dot (x - x_c); Grady-Kipp fragments, more at higher rates: 28 at these defaults (100 1/s, 200 particles) and 12 at 30 1/s, a count exponent 0.70 against Grady-Kipp's m/(m+3) = 0.75 (tested within 0.35), seconds."
dim: 1
seed: 7
kernel: cubic_spline
density: continuity
strength: {enabled: true, corrected_gradients: true}
damage: {enabled: true, damage_factor: 0.15}
artificial_viscosity: {alpha: 1.0, beta: 2.0, balsara: false}
materials:
  rod:
    library: basalt
    # 1D: flaws per metre with activation strain below eps are k eps^m; with this k the
    # weakest flaw of the 0.1 m bar sits at (1 / (k L))^(1/m) = 1e-4 (basalt's m = 9 kept)
    weibull_k: 1.0e+37
initial_conditions:
  generator: tensile_rod
  parameters: {length: 0.1, n_along: 200, strain_rate: 100.0}
stop: {t_end: 2.0e-5}
output: {snapshot_interval: 5.0e-6, diagnostics_interval_steps: 20}
