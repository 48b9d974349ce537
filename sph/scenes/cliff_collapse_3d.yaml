name: cliff_collapse_3d
description: "Granular column collapse in 3D (Lajeunesse et al. 2005 channel), fully damaged glass beads between free-slip side walls; run-out against 1.8 a NOT validated (at these defaults, 12 particles across H_0 and 6 across the width, 1728 particles: -37 %; -43 % at 10; short like the coarse 2D runs; the 2D scene is the validated one), ~3 min on one core."
dim: 3
kernel: cubic_spline
density: continuity
strength: {enabled: true}
artificial_viscosity: {alpha: 0.5, beta: 1.0, balsara: true}
gravity: {external: [0.0, -9.81, 0.0]}
walls:
  - {axis: 1, position: 0.0, side: lower, friction: no_slip}
  - {axis: 0, position: 0.0, side: lower, friction: free_slip}
  # the channel's side walls (Lajeunesse et al. 2005 used a narrow channel): z in [0, width]
  - {axis: 2, position: 0.0, side: lower, friction: free_slip}
  - {axis: 2, position: 0.05, side: upper, friction: free_slip}
materials:
  beads:
    library: glass_beads
initial_conditions:
  generator: cliff_collapse
  parameters: {height: 0.1, aspect_ratio: 0.5, width: 0.05, n_height: 12, gravity: 9.81, sound_speed_factor: 10.0}
stop: {t_end: 3.0, kinetic_energy_threshold: 1.0e-4}
output: {snapshot_interval: 0.1}
