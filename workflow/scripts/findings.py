"""findings.md: each claim of the paper (and of the problem statement), whether this run
confirms it, and the numbers, all computed by methods/paper.py from the N = 10 records.

Run by Snakemake (rule findings) or standalone:

    python workflow/scripts/findings.py --paper paper_figures/paper_values.csv --records ... --out findings.md
"""

import argparse

from methods import paper as P


def main(records, paper_csv, out):
    runs = P.load_runs(records)
    found = P.all_findings(runs, P.load_trajectories(records), P.load_paper_values(paper_csv))
    P.write_text(out, P.findings_markdown(found, runs))
    for f in found:
        print(f"[{f.verdict}] {f.claim}")
    print(f"{len(found)} findings from {len(runs)} records -> {out}")
    return found


if "snakemake" in globals():
    _sm = globals()["snakemake"]
    with P.log_to(_sm.log[0]):
        main(list(_sm.input.records), _sm.input.paper, _sm.output.md)
elif __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--paper", required=True, help="the paper's values (paper_figures/paper_values.csv)")
    ap.add_argument("--records", nargs="+", required=True, help="run record JSON files (NPZ beside each)")
    ap.add_argument("--out", required=True, help="the Markdown file to write")
    a = ap.parse_args()
    main(a.records, a.paper, a.out)
