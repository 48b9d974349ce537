name: cliff_collapse
description: Granular column collapse (Lajeunesse et al. 2005), fully damaged glass beads with constant friction mu_d = tan(20.9 deg), 2D plane strain; run-out against 1.8 a within 5 % at these defaults (a = 0.5, 40 particles across H_0, 3200 particles; measured +1.1 %, -1.2 % in benchmarks/cliff), ~5 min on one core; for a = 2 set n_height=60 (-0.7 %).
dim: 2
kernel: cubic_spline
density: continuity
strength: {enabled: true}
artificial_viscosity: {alpha: 0.5, beta: 1.0, balsara: true}
gravity: {external: [0.0, -9.81]}
walls:
  # floor: no-slip = a rough bed; a Coulomb floor (friction: coulomb, friction_coefficient:
  # 0.3819 = mu_s) runs out farther and grows past the law with resolution
  # (benchmarks/cliff/README.md)
  - {axis: 1, position: 0.0, side: lower, friction: no_slip}
  - {axis: 0, position: 0.0, side: lower, friction: free_slip}
materials:
  beads:
    library: glass_beads
initial_conditions:
  generator: cliff_collapse
  parameters: {height: 0.1, aspect_ratio: 0.5, n_height: 40, gravity: 9.81, sound_speed_factor: 10.0}
stop: {t_end: 3.0, kinetic_energy_threshold: 1.0e-4}
output: {snapshot_interval: 0.1}
