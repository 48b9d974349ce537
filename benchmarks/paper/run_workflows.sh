#!/bin/bash
# Runs the two low-resolution Q*_RD studies of benchmarks/paper/README.md, one after the other,
# on one core (NUMBA_NUM_THREADS=1, --cores 1). Outputs under benchmarks/paper/run/ (git-ignored).
# Usage (from the repository root): bash benchmarks/paper/run_workflows.sh
set -euo pipefail
export NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1
for study in fig5:paper_lowres basalt:paper_basalt_lowres; do
  dir=benchmarks/paper/run/${study%%:*}
  cfg=workflows/config/${study##*:}.yaml
  echo "$(date -u +%FT%TZ) start $cfg -> $dir"
  start=$(date +%s)
  snakemake -s workflows/Snakefile --configfile "$cfg" --cores 1 --directory "$dir" \
            --rerun-incomplete --keep-going
  echo "$(date -u +%FT%TZ) done $cfg in $(( $(date +%s) - start )) s"
done
