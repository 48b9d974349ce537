# Jutzi (2015) Fig. 5 at R_t = 10 and 100 km with the Morris & Monaghan (1997) viscosity switch
# (issue 21 items 3-4; benchmarks/paper/README.md section 3b): paper_fig5_1e4.yaml with
# `artificial_viscosity.switch: morris_monaghan` (alpha between 0.1 and 1 per particle,
# docs/shocks.md). On the Fig. 4 collision the switch and the constant alpha converge to one
# limit (0.114) and the switch is closer to it at every resolution (0.199 against 0.437 at
# 1e4; benchmarks/paper/README.md section 1b), so the finite-N Q*_RD with the switch is the
# better estimate of the converged one: this config measures how far that moves the
# friction/hydro ratio (paper 5-10) from the 4.2 and 3.2 of paper_fig5_1e4.yaml.
# The energies of the first pass are those of paper_fig5_1e4.yaml (the same first guesses),
# so every collision pairs with one at constant alpha.
#
#   types 1-2 x 2 radii x 2 resolutions x (5 + 2) energies = 56 collisions; run one type at a
#   time with --config target_types='[hydro]' (then friction):
#
#   snakemake -s workflows/Snakefile --configfile workflows/config/paper_fig5_1e4_switch.yaml \
#             --cores 1 --directory benchmarks/paper/run/fig5_1e4_switch --rerun-incomplete --keep-going

impact:
  speed: 3000.0
  angle_deg: 45.0

target_types: [hydro, friction]
radii: [10000.0, 100000.0]
resolutions: [2000, 10000]

first_guess:
  hydro: {law: ls2012, factor: 1.0}
  friction: {law: ls2012, factor: 3.0}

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
    artificial_viscosity.switch: morris_monaghan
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
