#!/usr/bin/env bash
# The project's test command (.ci/run calls exactly this): bootstrap, then the test suite.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/bootstrap.sh

# Put the venv first on PATH so subprocesses (snakemake shell rules, `python -m methods`) use it.
export VIRTUAL_ENV=$PWD/.venv PATH=$PWD/.venv/bin:$PATH
# One BLAS/OpenMP thread per process: reproducible numbers and no oversubscription on 2 cores.
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
export MPLBACKEND=Agg   # headless plotting

python -m pytest -q tests

# ---- CI workflow run + results diff: TO BE ADDED by the lead ------------------------------
# e.g. snakemake --cores 2 --configfile workflow/config/ci.yaml
#      python -m methods diff results/tables/runs.csv results/reference/runs_ci.csv
# --------------------------------------------------------------------------------------------
