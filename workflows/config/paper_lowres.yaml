# Low-resolution comparison with Jutzi (2015) sec. 3.2 / Fig. 5 (benchmarks/paper/README.md):
# the four target types at R_t = 10 km and 100 km, one resolution (n_target = 1000), 5
# first-pass energies over 2 dex around the first guess plus an automatic refinement pass
# (2 more energies per type and radius).
#
#   4 types x 2 radii x (5 + 2) energies = 56 collisions, sized for one core of a shared
#   2-core machine (about 1 h 15 min; see benchmarks/paper/README.md for the measured cost).
#
#   snakemake -s workflows/Snakefile --configfile workflows/config/paper_lowres.yaml \
#             --cores 1 --directory benchmarks/paper/run/fig5 --rerun-incomplete
#
# With one resolution the error bars hold only the bracketing half-width (no resolution term).
# At 1000 target particles (~6 across a radius) the numbers are a low-resolution estimate,
# not a converged measurement. The intact-basalt check is a separate config
# (paper_basalt_lowres.yaml) because the grid is the product of types and radii.

impact:
  speed: 3000.0
  angle_deg: 45.0

target_types: [hydro, friction, friction_crushing, friction_crushing_cohesion]
radii: [10000.0, 100000.0]
resolutions: [1000]

energies:
  n: 5
  span_dex: 2.0

refine:
  enabled: true
  n_new: 2

analysis:
  method: interpolate
  measure: nbody

fit:
  radius: R_C1
  terms: auto

sph:
  scene: impact
  set:
    # a safety cap per SPH run; a run that hits it says so in its termination reason
    stop.max_wall_time_s: 600

handoff:
  args: ""
reaccumulate:
  args: "--no-progress --ensemble 3"

resources:
  sph: {threads: 1, mem_mb: 2000, runtime: 15}
  handoff: {threads: 1, mem_mb: 1000, runtime: 5}
  reaccumulate: {threads: 1, mem_mb: 1000, runtime: 10}
