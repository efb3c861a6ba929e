"""Thin Snakemake script of rule j2_optima_build (workflow/rules/sensitivity.smk): methods/report/j2_optima.py solves and writes."""

import sys

from methods.report import j2_optima

if "snakemake" in globals():
    sm = globals()["snakemake"]
    with open(sm.log[0], "w") as log:
        sys.stdout = sys.stderr = log
        code = j2_optima.main([sm.output.md, sm.output.csv])
    sys.exit(code)
