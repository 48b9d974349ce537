name: compaction
description: "Planar compaction wave in porous gypsum (1D symmetric collision at +-v_p = piston problem); plateau and front speed against the Rankine-Hugoniot solution on the crush curve: at these defaults (750 particles, t = 30 us) plateau density, distention and pressure within 0.25 % (tested 0.5 %), front speed +1.4 % (tested 3 %), ~10 s."
dim: 1
kernel: cubic_spline
density: continuity
porosity: {enabled: true, distention_factor: 0.01}
artificial_viscosity: {alpha: 1.0, beta: 2.0, balsara: false}
materials:
  gypsum:
    library: gypsum
    # elastic compaction below P_e off (sph.porosity: off when c_e >= c_s = sqrt(K/rho0),
    # 3.9 km/s here), so the precursor is one jump at alpha_0 (see the generator)
    porous_sound_speed: 1.0e+4
initial_conditions:
  generator: compaction
  parameters: {slab_length: 0.15, n_per_slab: 375, piston_speed: 250.0}
stop: {t_end: 3.0e-5}
output: {snapshot_interval: 1.0e-5, diagnostics_interval_steps: 20}
