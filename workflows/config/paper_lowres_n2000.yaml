# Resolution check of paper_lowres.yaml (benchmarks/paper/README.md): targets 1-3 of Jutzi
# (2015) sec. 3.2 at R_t = 10 km and 100 km, n_target = 2000 (1.26x finer spacing than 1000), the
# same energy settings (5 first-pass energies over 2 dex + 2 refined). Target 4 is left out:
# it coincides with target 3 at this size in paper_lowres.yaml.
#
#   3 types x 2 radii x (5 + 2) energies = 42 collisions (minus energies merged at the
#   v^2/8 cap).
#
#   snakemake -s workflows/Snakefile --configfile workflows/config/paper_lowres_n2000.yaml \
#             --cores 1 --directory benchmarks/paper/run/fig5_n2000 --rerun-incomplete

impact:
  speed: 3000.0
  angle_deg: 45.0

target_types: [hydro, friction, friction_crushing]
radii: [10000.0, 100000.0]
resolutions: [2000]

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
