# Low-resolution check of intact basalt against Benz & Asphaug (1999) at 3 km/s
# (benchmarks/paper/README.md; Jutzi 2015 sec. 3.1): target type basalt_intact at R_t = 100 m,
# 1 km and 10 km, one resolution (n_target = 1000), 5 first-pass energies over 2 dex around
# the B&A 1999 basalt 3 km/s law plus an automatic refinement pass (2 more per radius).
#
#   1 type x 3 radii x (5 + 2) energies = 21 collisions, sized for one core of a shared
#   2-core machine (see benchmarks/paper/README.md for the measured cost).
#
#   snakemake -s workflows/Snakefile --configfile workflows/config/paper_basalt_lowres.yaml \
#             --cores 1 --directory benchmarks/paper/run/basalt --rerun-incomplete
#
# Same settings as paper_lowres.yaml; a separate file because the grid is the product of
# target types and radii. Q*_RD here is reported next to B&A's Q*_D (their Q_D at the
# target radius, head-on convention); see the README for the comparison caveats.

impact:
  speed: 3000.0
  angle_deg: 45.0

target_types: [basalt_intact]
radii: [100.0, 1000.0, 10000.0]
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
