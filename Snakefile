# Root workflow of the CDPR direct-collocation benchmark.
#   full reproduction:  snakemake --cores 2
#   CI-sized run:       snakemake --cores 2 --configfile workflow/config/ci.yaml
# Rules live in workflow/rules/*.smk; thin scripts in workflow/scripts/.

configfile: "workflow/config/config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/solve.smk"
include: "workflow/rules/tables.smk"


rule all:
    input:
        TABLES,
    default_target: True
