"""Snakemake script: the scaling study -> scaling.csv, scaling_slopes.csv, provenance JSON."""
import sys

from methods.benchmarks.scaling import main

with open(snakemake.log[0], "w") as log:  # noqa: F821 (snakemake global)
    sys.stderr = log
    main(snakemake.output.csv, snakemake.output.slopes, snakemake.output.provenance,  # noqa: F821
         dict(snakemake.params.options), stream=log)  # noqa: F821
