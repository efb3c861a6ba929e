# The paper's figures and tables, one target each (e.g. `snakemake --cores 2 fig5`).
# Figure scripts read the tables and stored trajectories; they never import a solver.


localrules:
    fig5,


rule fig5:
    """Fig. 5: the model check under the Eq. 22 inputs, both cable signs (no solver)."""
    input:
        model=[str(PKG / "cdpr.py"), str(PKG / "verification.py"), str(PKG / "data" / "cdpr.yaml")],
    output:
        pdf=report("paper_figures/fig5.pdf", category="Figures", caption="../report/fig5.rst"),
        png="paper_figures/fig5.png",
    conda:
        "../envs/benchmark.yaml"
    log:
        "paper_figures/logs/fig5.log",
    script:
        "../scripts/fig5.py"
