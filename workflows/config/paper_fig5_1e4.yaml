# Jutzi (2015) Fig. 5 at R_t = 10 and 100 km, targets 1-3 (hydro, friction, friction +
# crushing) at n_target = 1e4 beside a repeat at 2000 (issue 14, benchmarks/paper/README.md
# section 3): the friction/hydro and crushing/friction ratios of Q*_RD measured at a third, 5x
# finer resolution than paper_fig5.yaml's 1000 and 2000, where that config's friction/hydro
# ratio (2.7 and 2.5) rises with N because the hydro Q*_RD falls.
#
#   3 types x 2 radii x 2 resolutions x (5 + 2) energies = 84 collisions; ~25 min per radius and
#   type pair on the 2-core development machine (the 1e4 runs dominate: 40-150 s each on one
#   core for types 1-2, more for the crushing type).
#
#   snakemake -s workflows/Snakefile --configfile workflows/config/paper_fig5_1e4.yaml \
#             --cores 2 --directory benchmarks/paper/run/fig5_1e4 --rerun-incomplete --keep-going
#
# (Run in three parts: types 1-2 at 100 km, then at 10 km, then type 3 at both.)
# First guesses: factors on LS2012 near the n_target = 2000 Q*_RD of paper_fig5.yaml (hydro
# 2.9e3 and 8.4e4, friction 7.8e3 and 2.1e5, crushing 2.6e4 and 6.3e5 J/kg at 10 and 100 km);
# the first pass spans 1.2 dex (0.3 dex apart), enough for the hydro Q*_RD to fall by the
# factor ~2 that the Fig. 4 resolution study suggests.

impact:
  speed: 3000.0
  angle_deg: 45.0

target_types: [hydro, friction, friction_crushing]
radii: [10000.0, 100000.0]
resolutions: [2000, 10000]

first_guess:
  hydro: {law: ls2012, factor: 1.0}
  friction: {law: ls2012, factor: 3.0}
  friction_crushing: {law: ls2012, factor: 8.0}

energies:
  n: 5
  span_dex: 1.2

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
    stop.max_wall_time_s: 1800

handoff:
  args: ""
reaccumulate:
  args: "--no-progress --ensemble 3"

resources:
  sph: {threads: 1, mem_mb: 2000, runtime: 30}
  handoff: {threads: 1, mem_mb: 1000, runtime: 5}
  reaccumulate: {threads: 1, mem_mb: 1000, runtime: 10}
