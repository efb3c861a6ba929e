# The software of every rule, for `snakemake --use-conda` on machines that have conda.
# The project's own route is scripts/bootstrap.sh (.venv from requirements.lock); this file
# installs the same pinned versions through pip inside a conda Python 3.11.
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - -r ../../requirements.lock
      - -e ../..
