"""Snakemake script: the work-precision study -> work_precision.{csv,md}, provenance JSON."""
from methods.benchmarks.common import tee_log
from methods.benchmarks.work_precision import main

with tee_log(snakemake.log[0]) as log:  # noqa: F821 (snakemake global): progress to the log and the terminal
    main(snakemake.output.csv, snakemake.output.md, snakemake.output.provenance,  # noqa: F821
         dict(snakemake.params.options), stream=log)  # noqa: F821
