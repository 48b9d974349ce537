# Jutzi (2015) Fig. 5 with the one-body EOS of targets 1-2 (issue 14, benchmarks/paper/README.md):
# Q*_RD of the four target types of sec. 3.2 at R_t = 1, 10 and 100 km, at two resolutions
# (n_target = 1000 and 2000), so that every Q*_RD in results/qstar.json carries a resolution
# term beside its bracketing half-width.
#
#   4 types x 3 radii x 2 resolutions x (5 + 2) energies = 168 collisions (fewer where energies
#   merge at the v^2/8 cap), sized for one core of the 2-core development machine (~2 h).
#
#   snakemake -s workflows/Snakefile --configfile workflows/config/paper_fig5.yaml \
#             --cores 1 --directory benchmarks/paper/run/fig5_onebody --rerun-incomplete --keep-going
#
# First guesses: LS2012 (c* = 1.9) times the factor below; the factors are the friction/hydro and
# crushing/hydro ratios measured with the earlier stiff EOS at n_target = 1000-2000 (2-3 and 6-7,
# benchmarks/paper/README.md, git history), not the paper's 5 and 15: the first pass spans
# 2 dex, so either choice brackets, and the measured ones put the crossing nearer the middle.
# At 1000-2000 target particles (6-8 across a radius) these are low-resolution estimates.

impact:
  speed: 3000.0
  angle_deg: 45.0

target_types: [hydro, friction, friction_crushing, friction_crushing_cohesion]
radii: [1000.0, 10000.0, 100000.0]
resolutions: [1000, 2000]

first_guess:
  friction: {law: ls2012, factor: 2.5}
  friction_crushing: {law: ls2012, factor: 6.0}
  friction_crushing_cohesion: {law: ls2012, factor: 6.0}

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
    # a safety cap per SPH run; a capped run says so and is excluded from Q*_RD
    stop.max_wall_time_s: 1200

handoff:
  args: ""
reaccumulate:
  args: "--no-progress --ensemble 3"

resources:
  sph: {threads: 1, mem_mb: 2000, runtime: 20}
  handoff: {threads: 1, mem_mb: 1000, runtime: 5}
  reaccumulate: {threads: 1, mem_mb: 1000, runtime: 10}
