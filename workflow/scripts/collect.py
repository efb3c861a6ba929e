"""Snakemake script: every run record -> results/tables/runs.csv and runs.parquet."""
import sys

from methods.tables import collect_records

with open(snakemake.log[0], "w") as log:  # noqa: F821 (snakemake global)
    sys.stderr = log
    table = collect_records(snakemake.input.records)  # noqa: F821
    table.to_csv(snakemake.output.csv, index=False)  # noqa: F821
    table.to_parquet(snakemake.output.parquet, index=False)  # noqa: F821
    print(f"{len(table)} records -> {snakemake.output.csv}", file=log)  # noqa: F821
