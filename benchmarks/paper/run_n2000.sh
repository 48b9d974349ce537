#!/bin/bash
# The n_target = 2000 resolution check of benchmarks/paper/README.md (one core).
# Usage (from the repository root): bash benchmarks/paper/run_n2000.sh
set -euo pipefail
export NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1
start=$(date +%s)
echo "$(date -u +%FT%TZ) start"
snakemake -s workflows/Snakefile --configfile workflows/config/paper_lowres_n2000.yaml \
          --cores 1 --directory benchmarks/paper/run/fig5_n2000 --rerun-incomplete --keep-going
echo "$(date -u +%FT%TZ) done in $(( $(date +%s) - start )) s"
