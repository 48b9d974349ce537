# Paper-scale study (Jutzi 2015 Fig. 5 plus the Benz & Asphaug 1999 intact-basalt check):
# the four target types of sec. 3.2 and intact basalt, R_t = 100 m ... 100 km, two
# resolutions (the difference of their Q*_RD is the resolution error in every error bar),
# 6 first-pass energies over 2 dex and an automatic refinement pass.
#
#   5 types x 7 radii x 2 resolutions x (6 + 2 refined) energies = 560 collisions.
#
# Meant for a cluster: snakemake -s workflows/Snakefile --configfile workflows/config/full.yaml
#                      --profile workflows/profiles/slurm
# A config file on the command line replaces config/config.yaml entirely (see the Snakefile),
# so nothing of the smoke-test grid (e.g. its SPH wall-time cap) leaks in here.

impact:
  speed: 3000.0
  angle_deg: 45.0

target_types: [hydro, friction, friction_crushing, friction_crushing_cohesion, basalt_intact]
radii: [100.0, 300.0, 1000.0, 3000.0, 10000.0, 30000.0, 100000.0]
resolutions: [100000, 500000]   # n_target: 500k has 1.71x finer particle spacing

energies:
  n: 6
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
  set: {}
handoff:
  args: ""
reaccumulate:
  args: "--no-progress --ensemble 3"

# Generic resources (threads, MB, minutes); the SLURM profile maps them onto the site.
# runtime and mem_mb double on a retry (--retries in the profile).
resources:
  sph:
    threads: 16
    mem_mb: 16000
    runtime: 1440
    by_resolution:
      - {n_target: 500000, threads: 32, mem_mb: 64000, runtime: 4320}
  handoff: {threads: 1, mem_mb: 8000, runtime: 60}
  reaccumulate:
    threads: 4
    mem_mb: 8000
    runtime: 720
    by_resolution:
      - {n_target: 500000, mem_mb: 32000, runtime: 2880}
