# The adaptive meshes' figure: `snakemake --cores 2 mesh_history` (or paper_figures/mesh_history.png).
# It reads the trajectory files of four N = 10 CDPR cells (J1 and J2, lgr_adaptive and
# hermite_simpson_adaptive, CasADi + IPOPT, paper sign, tight tolerances), which rule solve
# makes; methods/report/mesh_history.py draws. Nothing is re-solved here.
import math

MESH_HISTORY_CELLS = [
    dict(problem="cdpr", objective=o, method=m, solver="casadi_ipopt", cable_sign="paper", tolerances="tight", N=10)
    for o in ("tension", "tension_rate")
    for m in ("lgr_adaptive", "hermite_simpson_adaptive")
]
MESH_HISTORY_RECORDS = [f"{RES}/{CELL_PATH}".format(**c) for c in MESH_HISTORY_CELLS]
MESH_HISTORY_FIGURES = built(["mesh_history.pdf", "mesh_history.png"])
EQUAL_ACCURACY = built(["equal_accuracy.md", "equal_accuracy.csv"])
if config["paper_artifacts"]:
    FIGURES += published(ADAPTIVE_ARTIFACTS)


localrules:
    mesh_history,
    mesh_history_build,
    equal_accuracy,
    equal_accuracy_build,


rule mesh_history:
    """`snakemake --cores 2 mesh_history`: the figure, under results/paper/."""
    input:
        MESH_HISTORY_FIGURES,


rule equal_accuracy:
    """`snakemake --cores 2 equal_accuracy`: the table, under results/paper/."""
    input:
        EQUAL_ACCURACY,


rule mesh_history_build:
    """Collocation points against time for every mesh iteration of the adaptive methods."""
    input:
        records=MESH_HISTORY_RECORDS,
        arrays=[p[: -len(".json")] + ".npz" for p in MESH_HISTORY_RECORDS],
        code=REPORT_CODE,
    output:
        pdf=f"{PAPER}/mesh_history.pdf",
        png=report(f"{PAPER}/mesh_history.png", category="Figures", caption="../report/mesh_history.rst"),
    conda:
        "../envs/benchmark.yaml"
    log:
        f"{RES}/logs/mesh_history.log",
    script:
        "../scripts/mesh_history.py"


# --- equal accuracy: `snakemake --cores 2 equal_accuracy` -----------------------------------------
# Fixed meshes: the main sweep's cells (CasADi + IPOPT, paper sign, tight tolerances, J1 and J2).
# Adaptive meshes: N = 10 initial, one cell per mesh tolerance, under their own path
# (the sweep's cell path has no method options), with up to 30 refinements. Reference: a
# Hermite-Simpson mesh of 1280 intervals and, for its own accuracy, one of 640.
EQ_OBJECTIVES = ("tension", "tension_rate")
# Both can be set in the config (`equal_accuracy: {mesh_tols: [...], reference_N: [coarse, fine]}`),
# e.g. to try the rules on a reduced configuration; the schema's defaults are the full run's. The mesh
# tolerances stop at 1e-6: measured on this 2-core machine (full run, --cores 2), lgr_adaptive
# on J2 took 26 s at 1e-5 (N_final 178), 107 s at 1e-6 (454 nodes, 31 meshes) and had not
# finished after 13 min at 1e-7 (J1 at 1e-8: over 5 min); add "1e-7", "1e-8" to measure them.
EQ_TOLS = tuple(config["equal_accuracy"]["mesh_tols"])  # defaults: workflow/schemas/config.schema.yaml
EQ_REF_N = tuple(config["equal_accuracy"]["reference_N"])
EQ_FIXED = [
    f"{RES}/{CELL_PATH}".format(**c)
    for c in CELLS
    if c["solver"] == "casadi_ipopt" and c["cable_sign"] == "paper" and c["tolerances"] == "tight"
    and c["objective"] in EQ_OBJECTIVES and not getattr(METHODS[c["method"]], "adaptive", False)
]
CELL_READERS["mesh_history"] = MESH_HISTORY_RECORDS
CELL_READERS["equal_accuracy"] = EQ_FIXED
EQ_ADAPTIVE = [f"{RES}/adaptive/{o}/{m}/tol{t}.json" for o in EQ_OBJECTIVES
               for m in ("lgr_adaptive", "hermite_simpson_adaptive") for t in EQ_TOLS]
EQ_REFERENCE = [f"{RES}/adaptive/{o}/reference/N{n}.json" for o in EQ_OBJECTIVES for n in EQ_REF_N]


rule solve_mesh_tol:
    """An adaptive cell at one mesh tolerance (N = 10 initial)."""
    input:
        code=lambda wc: solve_sources(wc.method, "casadi_ipopt"),
    output:
        record=f"{RES}/adaptive/{{objective}}/{{method}}/tol{{tol}}.json",
        arrays=f"{RES}/adaptive/{{objective}}/{{method}}/tol{{tol}}.npz",
    wildcard_constraints:
        method="lgr_adaptive|hermite_simpson_adaptive",
        tol=r"1e-\d+",
    conda:
        "../envs/benchmark.yaml"
    log:
        f"{RES}/logs/adaptive/{{objective}}/{{method}}/tol{{tol}}.log",
    benchmark:
        f"{BENCH}/solve_mesh_tol/{{objective}}/{{method}}/tol{{tol}}.tsv"
    threads: 1
    params:
        # the equal-accuracy table reads the refinement loop's time (t_total_s), not the final
        # mesh's timed repeats: a budget below any solve makes the loop's own solve of its
        # final mesh the one measurement, nothing re-solved (docs/performance.md, "Reproduction cost")
        repeats=1,
        budget=" --repeat-budget 0.001",
        timeout=config["timeout_s"],
        py=PY,
    shell:
        "OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1 {params.py} -m methods solve"
        " --problem cdpr --objective {wildcards.objective} --method {wildcards.method} --solver casadi_ipopt"
        " --nodes 10 --cable-sign paper --tolerances tight --option mesh_tol={wildcards.tol}"
        " --option mesh_max_iter=30 --repeats {params.repeats}{params.budget} --timeout {params.timeout}"
        " --out {output.record} > {log} 2>&1"


rule solve_reference:
    """The equal-accuracy reference: Hermite-Simpson on a fine uniform mesh."""
    input:
        code=solve_sources("hermite_simpson", "casadi_ipopt"),
    output:
        record=f"{RES}/adaptive/{{objective}}/reference/N{{N}}.json",
        arrays=f"{RES}/adaptive/{{objective}}/reference/N{{N}}.npz",
    conda:
        "../envs/benchmark.yaml"
    log:
        f"{RES}/logs/adaptive/{{objective}}/reference/N{{N}}.log",
    benchmark:
        f"{BENCH}/solve_reference/{{objective}}/N{{N}}.tsv"
    threads: 1
    params:
        timeout=config["timeout_s"],
        py=PY,
    shell:
        # the table reads the reference's cost only: one solve (a budget below any solve's time)
        "OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1 {params.py} -m methods solve"
        " --problem cdpr --objective {wildcards.objective} --method hermite_simpson --solver casadi_ipopt"
        " --nodes {wildcards.N} --cable-sign paper --tolerances tight --repeats 1 --repeat-budget 0.001"
        " --timeout {params.timeout}"
        " --out {output.record} > {log} 2>&1"


rule equal_accuracy_build:
    """Time to a relative cost error of 1e-3, 1e-5, 1e-7: fixed meshes against adaptive ones."""
    input:
        fixed=EQ_FIXED,
        adaptive=EQ_ADAPTIVE,
        reference=EQ_REFERENCE,
        code=REPORT_CODE,
    output:
        md=report(f"{PAPER}/equal_accuracy.md", category="Tables", caption="../report/equal_accuracy.rst"),
        csv=f"{PAPER}/equal_accuracy.csv",
    conda:
        "../envs/benchmark.yaml"
    log:
        f"{RES}/logs/equal_accuracy.log",
    script:
        "../scripts/equal_accuracy.py"
