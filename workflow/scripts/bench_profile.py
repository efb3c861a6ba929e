"""Snakemake script: the profile of the paper's case -> profile.csv, profile.md, provenance JSON."""
import sys

from methods.benchmarks.profile import main

with open(snakemake.log[0], "w") as log:  # noqa: F821 (snakemake global)
    sys.stderr = log
    main(snakemake.output.csv, snakemake.output.provenance, snakemake.output.report,  # noqa: F821
         dict(snakemake.params.options), stream=log)  # noqa: F821
