executor: slurm
jobs: 8
default-resources:
  runtime: 10
  mem_mb: 1000
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 1
groups:
  solve: sweep
group-components:
  sweep: 20
