"""Copy Blocks A and B of the generated Tables 3 and 4 into the README, between its marks.

Run by Snakemake (rule readme_tables) or standalone:

    python workflow/scripts/readme_tables.py --readme README.md paper_figures/table3.md paper_figures/table4.md
"""

import argparse
from pathlib import Path

from methods import paper as P


def main(readme, tables):
    path = Path(readme)
    md = {Path(t).stem: Path(t).read_text() for t in tables}
    path.write_text(P.embed_in_readme(path.read_text(), md))
    print(f"{readme}: {', '.join(md)} (Blocks {', '.join(P.README_BLOCKS)}) copied")


if "snakemake" in globals():
    _sm = globals()["snakemake"]
    with P.log_to(_sm.log[0]):
        main(_sm.params.readme, [_sm.input.table3, _sm.input.table4])
elif __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--readme", default="README.md")
    ap.add_argument("tables", nargs="+", help="generated table Markdown files (table3.md, table4.md)")
    a = ap.parse_args()
    main(a.readme, a.tables)
