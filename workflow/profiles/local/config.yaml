# Local execution on this machine, the README's default:
#   snakemake --workflow-profile workflow/profiles/local   ==   snakemake --cores 2
# (for a SLURM cluster use workflow/profiles/slurm instead).
cores: 2
