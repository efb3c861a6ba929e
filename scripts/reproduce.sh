#!/usr/bin/env bash
# Reproduce everything from a fresh machine: bootstrap, then the full Snakemake DAG.
# Extra arguments go to snakemake, e.g.  scripts/reproduce.sh paper_figures/fig6.pdf
#                                       scripts/reproduce.sh --configfile workflow/config/ci.yaml --replace-workflow-config
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/bootstrap.sh --peers  # with the optional peers of the work-precision study

# Venv first on PATH, so shell rules calling `python` get the pinned environment.
export VIRTUAL_ENV=$PWD/.venv PATH=$PWD/.venv/bin:$PATH
# One BLAS/OpenMP thread per job: 2 jobs on 2 cores, and runtimes comparable across runs.
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1

exec snakemake --cores 2 "$@"
