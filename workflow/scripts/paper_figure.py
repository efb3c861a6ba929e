"""Figs. 6-8 from run records and their trajectory files; the convergence, timing and
performance-profile figures from the sweep's tidy table (runs.csv).

Reads records, NPZ trajectories and tables only (methods/paper.py draws); never solves.
Saved with methods.plotting.save_figure (deterministic bytes). Run by Snakemake (rules
fig6, fig7, fig8, fig_convergence, fig_timing, fig_profile in workflow/rules/paper.smk) or
standalone:

    python workflow/scripts/paper_figure.py fig8 --records A.json B.json --out fig8.pdf fig8.png
    python workflow/scripts/paper_figure.py convergence --table results/tables/runs.csv --out conv.pdf conv.png
"""

import argparse

import pandas as pd

from methods import paper as P
from methods.plotting import save_figure

CELL_FIGURES = {"fig6": P.fig6, "fig7": P.fig7, "fig8": P.fig8}
SWEEP_FIGURES = {"convergence": P.fig_convergence, "timing": P.fig_timing, "profile": P.fig_profile}


def main(figure, outputs, records=None, table=None):
    if figure in CELL_FIGURES:
        runs = P.load_runs(records)
        fig = CELL_FIGURES[figure](runs, P.load_trajectories(records))
        print(f"{figure}: {len(runs)} records")
    else:
        runs = pd.read_csv(table)
        fig = SWEEP_FIGURES[figure](runs)
        if isinstance(fig, tuple):  # the convergence figure also returns its data
            fig, data = fig
            print(data.to_string(index=False))
        print(f"{figure}: {len(runs)} rows of {table}")
    for path in save_figure(fig, outputs):
        print(f"{figure} -> {path}")


if "snakemake" in globals():
    _sm = globals()["snakemake"]
    with P.log_to(_sm.log[0]):
        main(_sm.params.figure, list(_sm.output), records=list(_sm.input.get("records", [])) or None,
             table=_sm.input.get("table"))
elif __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("figure", choices=sorted(CELL_FIGURES) + sorted(SWEEP_FIGURES))
    ap.add_argument("--records", nargs="+", help="run record JSON files (NPZ beside each): fig6, fig7, fig8")
    ap.add_argument("--table", help="the tidy table runs.csv: convergence, timing, profile")
    ap.add_argument("--out", nargs="+", required=True, help="figure files to write (.pdf, .png, .svg)")
    a = ap.parse_args()
    if a.figure in CELL_FIGURES and not a.records:
        ap.error(f"{a.figure} needs --records")
    if a.figure in SWEEP_FIGURES and not a.table:
        ap.error(f"{a.figure} needs --table")
    main(a.figure, a.out, records=a.records, table=a.table)
