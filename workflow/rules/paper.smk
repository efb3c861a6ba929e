# The paper's tables, figures and findings, one target and one named rule each, e.g.
#   snakemake --cores 2 table3        (or: snakemake --cores 2 paper_figures/table3.md)
#   snakemake --cores 2 paper         (every paper artifact)
# The N = 10 artifacts (Tables 3-5, Figs. 6-8, findings) take as input the exact run records
# they read (methods.paper.artifact_cells, paths from CELL_PATH under RES), so building one
# solves only its own cells. The convergence, timing and profile figures read the N sweep,
# i.e. the tidy table. Every rule here only reads files: no solver is imported, nothing is
# re-solved; methods/paper.py builds everything.
from methods.paper import artifact_paths

PAPER_VALUES = "paper_figures/paper_values.csv"  # copy of the paper's Tables 3-5 (shared/paper)
PAPER_CODE = [str(PKG / "paper.py"), str(PKG / "record.py"), str(PKG / "tables.py")]
FIGURE_CODE = PAPER_CODE + [str(PKG / "plotting.py")]
# record (.json) and trajectory (.npz) files per artifact, for every registered method and solver
PAPER_RECORDS = {
    a: artifact_paths(a, RES, METHODS, SOLVERS)
    for a in ("table3", "table4", "table5", "findings", "fig6", "fig7", "fig8")
}
PAPER_ARRAYS = {a: artifact_paths(a, RES, METHODS, SOLVERS, ".npz") for a in ("findings", "fig6", "fig7", "fig8")}

PAPER_TABLES = [f"paper_figures/{t}.{ext}" for t in ("table3", "table4", "table5") for ext in ("md", "tex", "csv")]
PAPER_FIGURES = [f"paper_figures/{f}.{ext}" for f in ("fig6", "fig7", "fig8", "convergence", "timing", "profile")
                 for ext in ("pdf", "png")]
PAPER_ARTIFACTS = PAPER_TABLES + PAPER_FIGURES + ["paper_figures/findings.md"]


localrules:
    paper,
    readme_tables,
    table3,
    table4,
    table5,
    findings,
    fig6,
    fig7,
    fig8,
    fig_convergence,
    fig_timing,
    fig_profile,


rule paper:
    """Every paper artifact (Tables 3-5, Figs. 6-8, findings, convergence, timing, profile)."""
    input:
        PAPER_ARTIFACTS,


rule table3:
    """Table 3 (J1): the paper's runtime and cost beside ours, N = 10, every method x solver x tolerances x sign."""
    input:
        records=PAPER_RECORDS["table3"],
        paper=PAPER_VALUES,
        code=PAPER_CODE,
    output:
        md=report("paper_figures/table3.md", category="Tables", caption="../report/table3.rst"),
        tex="paper_figures/table3.tex",
        csv=report("paper_figures/table3.csv", category="Tables", caption="../report/table3.rst"),
    params:
        table="table3",
    conda:
        "../envs/benchmark.yaml"
    log:
        "paper_figures/logs/table3.log",
    script:
        "../scripts/paper_table.py"


rule table4:
    """Table 4 (J2): as Table 3, for the minimum-tension-rate objective."""
    input:
        records=PAPER_RECORDS["table4"],
        paper=PAPER_VALUES,
        code=PAPER_CODE,
    output:
        md=report("paper_figures/table4.md", category="Tables", caption="../report/table4.rst"),
        tex="paper_figures/table4.tex",
        csv=report("paper_figures/table4.csv", category="Tables", caption="../report/table4.rst"),
    params:
        table="table4",
    conda:
        "../envs/benchmark.yaml"
    log:
        "paper_figures/logs/table4.log",
    script:
        "../scripts/paper_table.py"


rule table5:
    """Table 5: J1 and J2 of the Hermite-Simpson solution of each objective (cross-evaluation), both signs."""
    input:
        records=PAPER_RECORDS["table5"],
        paper=PAPER_VALUES,
        code=PAPER_CODE,
    output:
        md=report("paper_figures/table5.md", category="Tables", caption="../report/table5.rst"),
        tex="paper_figures/table5.tex",
        csv=report("paper_figures/table5.csv", category="Tables", caption="../report/table5.rst"),
    params:
        table="table5",
    conda:
        "../envs/benchmark.yaml"
    log:
        "paper_figures/logs/table5.log",
    script:
        "../scripts/paper_table.py"


rule findings:
    """findings.md: each claim of the paper and of problem.md, confirmed or not, with the numbers."""
    input:
        records=PAPER_RECORDS["findings"],
        arrays=PAPER_ARRAYS["findings"],
        paper=PAPER_VALUES,
        code=PAPER_CODE,
    output:
        md=report("paper_figures/findings.md", category="Findings", caption="../report/findings.rst"),
    conda:
        "../envs/benchmark.yaml"
    log:
        "paper_figures/logs/findings.log",
    script:
        "../scripts/findings.py"


rule fig6:
    """Fig. 6: J1 solutions per method (T1, T2, T3, Fz), N = 10, paper sign, tight, casadi_ipopt."""
    input:
        records=PAPER_RECORDS["fig6"],
        arrays=PAPER_ARRAYS["fig6"],
        code=FIGURE_CODE,
    output:
        pdf="paper_figures/fig6.pdf",
        png=report("paper_figures/fig6.png", category="Figures", caption="../report/fig6.rst"),
    params:
        figure="fig6",
    conda:
        "../envs/benchmark.yaml"
    log:
        "paper_figures/logs/fig6.log",
    script:
        "../scripts/paper_figure.py"


rule fig7:
    """Fig. 7: J2 solutions per method (T1, T2, T3, Fz, z, alpha, beta), same cell as Fig. 6."""
    input:
        records=PAPER_RECORDS["fig7"],
        arrays=PAPER_ARRAYS["fig7"],
        code=FIGURE_CODE,
    output:
        pdf="paper_figures/fig7.pdf",
        png=report("paper_figures/fig7.png", category="Figures", caption="../report/fig7.rst"),
    params:
        figure="fig7",
    conda:
        "../envs/benchmark.yaml"
    log:
        "paper_figures/logs/fig7.log",
    script:
        "../scripts/paper_figure.py"


rule fig8:
    """Fig. 8: Hermite-Simpson cable tensions under J1 vs J2."""
    input:
        records=PAPER_RECORDS["fig8"],
        arrays=PAPER_ARRAYS["fig8"],
        code=FIGURE_CODE,
    output:
        pdf="paper_figures/fig8.pdf",
        png=report("paper_figures/fig8.png", category="Figures", caption="../report/fig8.rst"),
    params:
        figure="fig8",
    conda:
        "../envs/benchmark.yaml"
    log:
        "paper_figures/logs/fig8.log",
    script:
        "../scripts/paper_figure.py"


rule fig_convergence:
    """Beyond the paper: max dense defect and |J_N - J_finest| vs N per method (main sweep), log-log, slopes."""
    input:
        table=f"{RES}/tables/runs.csv",
        code=FIGURE_CODE,
    output:
        pdf="paper_figures/convergence.pdf",
        png=report("paper_figures/convergence.png", category="Beyond the paper", caption="../report/convergence.rst"),
    params:
        figure="convergence",
    conda:
        "../envs/benchmark.yaml"
    log:
        "paper_figures/logs/convergence.log",
    script:
        "../scripts/paper_figure.py"


rule fig_timing:
    """Beyond the paper: median solve time vs N, one panel per solver and objective, log-log."""
    input:
        table=f"{RES}/tables/runs.csv",
        code=FIGURE_CODE,
    output:
        pdf="paper_figures/timing.pdf",
        png=report("paper_figures/timing.png", category="Beyond the paper", caption="../report/timing.rst"),
    params:
        figure="timing",
    conda:
        "../envs/benchmark.yaml"
    log:
        "paper_figures/logs/timing.log",
    script:
        "../scripts/paper_figure.py"


rule fig_profile:
    """Beyond the paper: Dolan-More performance profiles of solve time over the sweep (solvers; methods)."""
    input:
        table=f"{RES}/tables/runs.csv",
        code=FIGURE_CODE,
    output:
        pdf="paper_figures/profile.pdf",
        png=report("paper_figures/profile.png", category="Beyond the paper", caption="../report/profile.rst"),
    params:
        figure="profile",
    conda:
        "../envs/benchmark.yaml"
    log:
        "paper_figures/logs/profile.log",
    script:
        "../scripts/paper_figure.py"


rule readme_tables:
    """Copy Blocks A and B of Tables 3 and 4 into the README (between its marks)."""
    input:
        table3="paper_figures/table3.md",
        table4="paper_figures/table4.md",
        code=PAPER_CODE,
    output:
        touch(f"{RES}/logs/readme_tables.done"),
    params:
        readme="README.md",
    conda:
        "../envs/benchmark.yaml"
    log:
        f"{RES}/logs/readme_tables.log",
    script:
        "../scripts/readme_tables.py"
