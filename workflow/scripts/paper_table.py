"""Tables 3, 4 and 5 (Markdown, LaTeX, CSV) from the N = 10 run records and the paper's values.

Reads records only (methods/paper.py builds the tables); never solves. Run by Snakemake
(rules table3, table4, table5 in workflow/rules/paper.smk) or standalone:

    python workflow/scripts/paper_table.py table3 --paper paper_figures/paper_values.csv \
        --records results/runs/.../N10.json ... --out paper_figures/table3.md paper_figures/table3.tex paper_figures/table3.csv
"""

import argparse
from pathlib import Path

from methods import paper as P


def main(table, records, paper_csv, outputs):
    runs = P.load_runs(records)
    values = P.load_paper_values(paper_csv)
    if table == "table5":
        long = P.cross_evaluation_table(runs, values)
        md, tex = P.cross_evaluation_markdown(long, runs), P.cross_evaluation_latex(long, runs)
    else:
        long = P.comparison_table(runs, values, table)
        md, tex = P.comparison_markdown(long, runs, values), P.comparison_latex(long, runs, values)
    for out in map(Path, outputs):
        if out.suffix == ".md":
            P.write_text(out, md)
        elif out.suffix == ".tex":
            P.write_text(out, tex)
        elif out.suffix == ".csv":
            P.write_csv(out, long)
        else:
            raise SystemExit(f"unsupported table format '{out.suffix}' for {out}; use .md, .tex or .csv")
        print(f"{table}: {len(runs)} records -> {out}")
    failed = long[~long["success"]]
    print(f"{table}: {len(failed)} of {len(long)} cells did not succeed")
    return long


if "snakemake" in globals():
    _sm = globals()["snakemake"]
    with P.log_to(_sm.log[0]):
        main(_sm.params.table, list(_sm.input.records), _sm.input.paper, list(_sm.output))
elif __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("table", choices=["table3", "table4", "table5"])
    ap.add_argument("--paper", required=True, help="the paper's values (paper_figures/paper_values.csv)")
    ap.add_argument("--records", nargs="+", required=True, help="run record JSON files")
    ap.add_argument("--out", nargs="+", required=True, help="files to write (.md, .tex, .csv)")
    a = ap.parse_args()
    main(a.table, a.records, a.paper, a.out)
