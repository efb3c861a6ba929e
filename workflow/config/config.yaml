# The full reproduction. Every cell of every sweep below is one solve and one run record.
# Cells are the union of the sweeps' Cartesian products (duplicates run once).
# Validated against workflow/schemas/config.schema.yaml before any job starts.
problem: cdpr
results: results          # where run records and tables go (relative to the repo root)
repeats: 5                # R: timed solves after one warm-up, median reported (docs/record.md)
# ... but no more timed solves than fit in this many seconds, judged by the warm-up (at least
# one; the record's `repeats` says how many ran). Every N = 10 cell gets all 5. At large N a
# solve takes seconds, so 5 repeats of every large-N cell would dominate the run
# (docs/performance.md, "Repeats at large N").
repeat_budget_s: 5
timeout_s: 900            # per-cell wall-clock limit; beyond it the record says "timeout"
# Cells per job: a process start with its imports costs ~1 s, more than most N = 10 solves, so
# the cells are packed into jobs of about this many estimated CPU seconds
# (workflow/rules/batches.smk); each cell is still its own solve, record and log.
batch_s: 60
# ... the cells of one back end (`batch_by: solver`; `method`: of one back end, method and N, finer
# jobs for re-runs after editing one method): 1.2-2 s of CPU per job for the process start and
# imports (measured), paid by ~80 jobs instead of ~240 (docs/performance.md, "Reproduction cost")
batch_by: solver
# Per-solver node caps: a cell above its cap is recorded as not_attempted, not dropped.
# SLSQP is dense (O(n^3) per iteration in the number of variables), so it is capped low:
# measured on this 2-core machine, Hermite-Simpson/tension at N = 40 (556 variables) took
# 1448 SLSQP iterations and ~600 s per solve; at N = 20 (276 variables) 614 iterations and
# 27 s per solve (x 6 with the warm-up), against ~1 s at N = 10. At 20 the SLSQP cells
# alone would take ~15 min of the full run, so the sweep stops SLSQP at the paper's N = 10.
# A cap also bounds the meshes an adaptive method refines to (docs/adaptive.md): under SLSQP
# lgr_adaptive and hermite_simpson_adaptive stay on their N = 10 initial mesh (refined, one
# lgr_adaptive J2 cell at tight tolerances took over 2.5 min here, its final meshes ~60 nodes).
node_caps:
  casadi_ipopt: 320
  pyomo_ipopt: 320
  scipy_slsqp: 10
  # Single-segment LGR has a dense differentiation matrix (O(N^2) NLP; CasADi's derivative
  # generation grows faster still). Measured on this 2-core machine, casadi_ipopt at N = 160:
  # build 16 s (J1) and 54-60 s (J2, whose u' = D u couples all nodes in the Hessian), solve
  # 7 s (J1) and 31 s (J2), each solved 1 + repeats times.
  # At N = 80: build 2-7 s, solve 0.5-2.8 s. So the full run caps LGR at 80 (its convergence
  # is visible well before; `segments` gives h-meshes at large N, see `snakemake scaling`).
  # A cap may name a solver or a method; the smaller applies.
  lgr: 80
# Named variants of the problem: parameter overrides (names of methods/problems/cdpr/cdpr.yaml, or a
# partial tree of it) and method options. A sweep names one with `variant:`; its records go
# to results/variants/<name>/ and carry `variant: <name>`. A top-level `params:` mapping
# (none here) would override the parameters of every cell, variants included.
variants:
  real:                   # the physically meaningful robot: cables pull, the true angular
    params:               # velocity, and the cylinder's stroke (d_0 = 0.5 m plus 1 m)
      kinematics: exact
      z_min: 0.5
      z_max: 1.5
# A sweep may set its own `repeats` and `repeat_budget_s` (a cell in several sweeps is timed as the
# most demanding asks): the N = 10 cells, whose timings Tables 3-5 print, get the full 5 repeats in
# 5 s; the N sweep's timings are read only by the timing and profile figures and the equal-accuracy
# table (medians, 1 s of repeats); the sensitivity study reads no timing (one solve, its budget
# below any solve's time). docs/performance.md, "Repeats at large N". The `real` variant's N sweep, which no
# artifact reads (~7 CPU-minutes), is not part of the full run: add it with
#   snakemake --cores 2 --configfile workflow/config/config.yaml workflow/config/real_n.yaml --replace-workflow-config
sweeps:
  main:                   # method x N x solver x objective, the paper's sign and tight tolerances
    methods: [trapezoid, hermite_simpson, hermite_simpson_compressed, lgr, bspline]
    solvers: [casadi_ipopt, pyomo_ipopt, scipy_slsqp]
    objectives: [tension, tension_rate, tension_rate_reg]
    nodes: [10]
    cable_sign: [paper]
    tolerances: [tight]
  main_n:                 # the same beyond the paper's N
    methods: [trapezoid, hermite_simpson, hermite_simpson_compressed, lgr, bspline]
    solvers: [casadi_ipopt, pyomo_ipopt, scipy_slsqp]
    objectives: [tension, tension_rate, tension_rate_reg]
    nodes: [20, 40, 80, 160, 320]
    cable_sign: [paper]
    tolerances: [tight]
    repeat_budget_s: 1
  variants:               # both cable signs and both tolerance settings at the paper's N = 10
    # (the adaptive methods: N = 10 is their initial mesh; docs/adaptive.md)
    methods: [trapezoid, hermite_simpson, hermite_simpson_compressed, lgr, bspline, lgr_adaptive,
              hermite_simpson_adaptive]
    solvers: [casadi_ipopt, pyomo_ipopt, scipy_slsqp]
    objectives: [tension, tension_rate, tension_rate_reg]
    nodes: [10]
    cable_sign: [paper, physical]
    tolerances: [tight, paper]
  real:                   # the `real` variant, as the main block: F_z in [0, 2000], T in [10, 500]
    variant: real
    methods: [trapezoid, hermite_simpson, hermite_simpson_compressed, lgr, bspline]
    solvers: [casadi_ipopt, pyomo_ipopt, scipy_slsqp]
    objectives: [tension, tension_rate, tension_rate_reg]
    nodes: [10]
    cable_sign: [physical]
    tolerances: [tight]
# How far the paper's numbers move under what it left unstated (snakemake sensitivity):
# from the reproduction default, one assumption at a time. `setting` is the value as written
# in a config, `default` the reproduction default's. N = 80 is converged and is LGR's node
# cap: measured (casadi_ipopt, tight), the three methods' J1 at N = 80 (416.737-416.756) and
# J2 (18.663-18.675) lie within 0.06 % of Hermite-Simpson's N = 160 values (416.746, 18.664),
# against 0.02-3 % at N = 10; the settings below move the costs by 1-180 % (T_max = 100 and
# the paper's tolerances by < 0.01 %). Each setting gives parameter overrides (`params`), method options
# (`options`), or another cell key (`cable_sign`, `tolerances`); `methods` limits it to the
# methods it applies to (N/A for the others); `requires` names parameters a setting needs,
# skipped with a note where this version lacks them.
sensitivity:
  methods: [hermite_simpson, lgr, bspline]
  solvers: [casadi_ipopt]
  objectives: [tension, tension_rate]
  nodes: [10, 80]
  repeats: 1              # its table reads costs and states, no timing: a budget below any
  repeat_budget_s: 0.001  # solve's time makes the first solve the one measurement (no warm-up)
  # every setting also under the physical sign, at the paper's N (each paper number's verdict says
  # inside or outside each sign's envelope; the physical default is the `cable_sign` setting)
  other_signs: {physical: [10]}
  settings:
    - {assumption: cable_sign, setting: physical, default: paper, cable_sign: physical}
    - {assumption: kinematics, setting: exact, default: paper, params: {kinematics: exact}}
    - {assumption: I, setting: "0.5", default: "1", params: {I: 0.5}}
    - {assumption: I, setting: "2", default: "1", params: {I: 2.0}}
    # I_z about the platform normal: 2 I is a thin disc (I = 1 here); it enters only with exact kinematics
    - {assumption: I_z, setting: 2I, default: I, params: {kinematics: exact, I_z: 2.0}, requires: [I_z]}
    - {assumption: Fz_bounds, setting: 900-1100, default: 0-2000, params: {Fz_min: 900.0, Fz_max: 1100.0}}
    - {assumption: Fz_bounds, setting: 0-1500, default: 0-2000, params: {Fz_min: 0.0, Fz_max: 1500.0}}
    - {assumption: T_max, setting: "100", default: "500", params: {T_max: 100.0}}
    - {assumption: stroke, setting: 0.5-1.5, default: none, params: {z_min: 0.5, z_max: 1.5}}
    # two changes at once, so outside the envelope: the stroke under the physical sign (z excursion)
    - {assumption: stroke, setting: 0.5-1.5 physical sign, default: none, cable_sign: physical,
       params: {z_min: 0.5, z_max: 1.5}, envelope: false}
    - {assumption: quadrature, setting: nodes, default: simpson, options: {quadrature: nodes},
       methods: [hermite_simpson]}
    - {assumption: tolerances, setting: paper, default: tight, tolerances: paper}
# The problem suite (`snakemake --cores 2 suite`, not part of `all`; docs/suite.md): every method
# x back end x N, and two mesh tolerances of the adaptive methods, on every problem of
# methods/problems/suite/ (each with its published optimum), plus the trapezoid at
# OptimalControlProblems.jl's grid on the problems that package also has. Records go to
# results/suite/, artifacts to paper_figures/suite/. Sized for about 10 min on 2 cores: one
# timed solve per cell and node caps (a cell above one is recorded as not_attempted). Measured
# on a loaded 2-core machine (docs/suite.md, "What it costs"): lgr_adaptive at mesh_tol 1e-7 took
# 33 s a cell (timeouts at 60 s), hence 1e-3 (GPOPS-II's default) and 1e-5; the B-spline at
# N = 160 11 s a cell, hence N <= 80; Pyomo builds the same NLP as CasADi (a check of the back
# end, not of the method), hence N = 10 only; SLSQP is dense (docs: the CDPR sweep's caps).
suite:
  problems: all
  methods: [trapezoid, hermite_simpson, hermite_simpson_compressed, lgr, bspline]
  solvers: [casadi_ipopt, pyomo_ipopt, scipy_slsqp]
  nodes: [10, 20, 40, 80]
  adaptive:
    methods: [lgr_adaptive, hermite_simpson_adaptive]
    solvers: [casadi_ipopt]
    nodes: [10]
    mesh_tols: ["1e-3", "1e-5"]
    mesh_max_iter: 10
  cross_references: true
  repeats: 1
  repeat_budget_s: 5
  timeout_s: 150           # the space shuttle's trapezoid at 500 steps takes ~90 s (two solves of ~45 s)
  batch_s: 20
  node_caps:
    pyomo_ipopt: 10
    scipy_slsqp: 10
    lgr: 40                 # dense: at N = 80 up to 55 s a cell (glider), 40 s (orbit raising)
    # problems whose NLP is large or slow to converge: no SLSQP (dense), fewer of the meshes that
    # cannot resolve them (hypersensitive_long: every uniform mesh is off by > 10 %)
    space_shuttle: {scipy_slsqp: 0, hermite_simpson_compressed: 10}
    alp_rider: {scipy_slsqp: 0}
    hypersensitive_long: {trapezoid: 40, hermite_simpson: 40, hermite_simpson_compressed: 40, bspline: 40, lgr: 20}
resources:
  solve: {runtime: 20, mem_mb: 2000}    # minutes, MB per solve job (for cluster executors)
# The robustness study (`snakemake --cores 2 robustness`, not part of `all`): J1 from the paper's
# start to random reachable rest-to-rest targets, every method x IPOPT back end x N x model, one
# solve each (methods/studies/robustness.py; keys and defaults in its DEFAULTS). Cost, from the CPU time
# of a 20-target run (800 solves) on a loaded 2-core machine: about 21 CPU-seconds per target for
# the 40 combinations (0.22 s a solve at N = 10, 0.85 s at N = 40, mostly building the NLP), i.e.
# on a quiet 2-core machine about 20 min for 100 targets and about 40 min for the full 200 (each
# with ~3 min of per-job overhead). The default is 100; the full study is `targets: 200`.
robustness:
  targets: 100              # full study: 200
  seed: 20240612
  # the fixed-mesh methods; the adaptive ones (lgr_adaptive, hermite_simpson_adaptive) solve several
  # meshes per target and can be added here at that cost
  methods: [trapezoid, hermite_simpson, hermite_simpson_compressed, lgr, bspline]
  solvers: [casadi_ipopt, pyomo_ipopt]
  nodes: [10, 40]
  models: [paper, physical]   # paper: the equations as printed; physical: cable_sign physical, kinematics exact
  objective: tension
  tolerances: tight
  timeout_s: 60             # per solve; beyond it the row says "timeout" (a solve takes about 1 s)
  # z, alpha, beta: the box targets are drawn in; null = from the geometry (methods/studies/robustness.py):
  # z in [d_0, 3 d_0], |alpha|, |beta| <= atan(3 d_0 / r_b) = 1.081 rad
  z: null
  alpha: null
  beta: null
# Multistart (`snakemake --cores 2 multistart`, part of `all`): each paper cell (J1, J2 x both cable
# signs x with and without the stroke bound z in [0.5, 1.5] m) from `starts` random feasible guesses
# (boundary conditions and bounds met), Hermite-Simpson, casadi_ipopt, tight, N = 10; the distinct
# local optima and their basins (methods/studies/multistart.py; keys and defaults in its DEFAULTS).
# 8 x (1 + starts) solves (the paper's guess and K random ones): 168 at starts: 20, about 0.4 CPU-s each
# (measured on a loaded 2-core machine), i.e. about 1 CPU-minute.
multistart:
  starts: 20
  seed: 20241222
