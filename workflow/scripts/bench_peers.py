"""Snakemake script: the peers benchmark (Pyomo.DAE, rockit, ours) -> peers.csv, provenance JSON."""
import sys

from methods.benchmarks.peers import main

with open(snakemake.log[0], "w") as log:  # noqa: F821 (snakemake global)
    sys.stderr = log
    main(snakemake.output.csv, snakemake.output.provenance, dict(snakemake.params.options), stream=log)  # noqa: F821
