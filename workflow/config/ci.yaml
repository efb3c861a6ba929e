# The CI run: a small slice of the full sweep, diffed against results/reference/runs_ci.csv.
problem: cdpr
results: results/ci          # kept apart from the full run
repeats: 1
# paper_figures/ are built from the full run only (they need its N = 10 variant cells and
# its repeats); the CI checks the artifact code on fixtures in tests/test_paper_artifacts.py
paper_artifacts: false
timeout_s: 300
node_caps:
  casadi_ipopt: 20
  pyomo_ipopt: 20
  scipy_slsqp: 10
sweeps:
  ci:
    methods: [trapezoid, hermite_simpson, hermite_simpson_compressed, lgr, bspline]
    solvers: [casadi_ipopt, pyomo_ipopt, scipy_slsqp]
    objectives: [tension, tension_rate_reg]
    nodes: [10, 20]
    cable_sign: [paper]
    tolerances: [tight]
  ci_variants:
    methods: [hermite_simpson]
    solvers: [casadi_ipopt]
    objectives: [tension, tension_rate]
    nodes: [10]
    cable_sign: [physical]
    tolerances: [tight, paper]
resources:
  solve: {runtime: 10, mem_mb: 1000}
