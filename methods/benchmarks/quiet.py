"""Quiet timings of the N = 10 cells of Tables 3 and 4, for the speed findings.

The sweep's solve times are taken with other solves running beside them (``--cores 2``), so
a ratio between two methods can flip from one run to the next. Here each cell is built and
solved in a fresh process (``methods.benchmarks.child``, task ``quiet_cell``), one process at
a time, BLAS/OpenMP pinned to one thread, and the whole list is timed ``runs`` times (twice
by default), each run in its own order, so the findings can say whether the ranking holds
from one run to the next. The Snakemake rule (``quiet_timing``, workflow/rules/paper.smk)
claims every core, so nothing of the workflow runs beside it.

What is timed is what a user of each method waits for (``t_answer_s``):

- a fixed mesh: building the NLP once (``t_build_s``) plus the median of ``repeats`` solves
  after a warm-up solve (``t_solve_s``);
- an adaptive method (``lgr_adaptive``, GPOPS-II's hp-adaptive LGR, and
  ``hermite_simpson_adaptive``): the whole mesh-refinement loop, every build, solve and error
  estimate (``methods.transcriptions.mesh_refinement.refine``), as GPOPS-II's reported run
  time includes its mesh refinement: a warm-up of the loop's first mesh (build, solve, error
  estimate), then the median of up to ``repeats`` loops, as many as fit in ``budget_s``
  judged by the first (at least one; ``t_total_s``). Its ``t_solve_s`` is the final mesh's last solve, for reference.
  ``node_caps`` (solver or method -> the largest N, the sweep's ``node_caps``) bound the
  refined meshes as in the sweep; a loop stopped by the cap or by ``mesh_max_iter``
  (``mesh_converged`` false) is not the refined answer, and the findings say so.

    python -m methods.benchmarks.quiet --out results/quiet_timing.csv
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path
from typing import Mapping

from methods.benchmarks.common import load_average, log, merge_config, run_child, write_table

DEFAULTS = {
    "methods": ["hermite_simpson", "lgr", "bspline", "lgr_adaptive", "hermite_simpson_adaptive"],
    "solvers": ["casadi_ipopt", "pyomo_ipopt", "scipy_slsqp"],
    "objectives": ["tension", "tension_rate"],
    "tolerances": ["tight", "paper"],
    "N": 10,
    # up to 3 timed solves (or loops) after the warm-up, within 2 s judged by it: a median of
    # three per cell and run, and two runs, for a ranking check (about 5 min in all, alone)
    "repeats": 3,
    "budget_s": 2.0,
    "runs": 2,
    "timeout_s": 300.0,
    # solver or method -> the largest N of any mesh (the sweep's node_caps); {} = none
    "node_caps": {},
}
COLUMNS = ("run", "order", "objective", "method", "solver", "tolerances", "N", "status", "success", "cost",
           "t_answer_s", "t_solve_s", "t_solve_min_s", "t_solve_max_s", "t_build_s", "t_total_s", "t_total_min_s",
           "t_total_max_s", "repeats", "n_var", "N_final", "mesh_iterations", "mesh_converged", "mesh_stop",
           "load_1min")


def options(given: Mapping | None = None) -> dict:
    return merge_config(DEFAULTS, given, "quiet_timing")


def node_cap(opts: Mapping, method: str, solver: str) -> int | None:
    """The smaller of the solver's and the method's cap (as ``methods.sweep.cells.node_cap``), or None."""
    caps = dict(opts.get("node_caps") or {})
    found = [int(caps[k]) for k in (solver, method) if k in caps]
    return min(found) if found else None


def cells(opts: Mapping) -> list[dict]:
    return [dict(objective=o, method=m, solver=s, tolerances=t, N=int(opts["N"]))
            for o in opts["objectives"] for t in opts["tolerances"] for s in opts["solvers"] for m in opts["methods"]]


def measure(task: Mapping) -> dict:
    """One cell in this (fresh) process (the child task ``quiet_cell``): a fixed mesh as
    ``methods.benchmarks.scaling.measure_cell`` times it, an adaptive method's whole
    refinement loop up to ``repeats`` times after a warm-up of its first mesh."""
    from methods.transcriptions import METHODS

    if not getattr(METHODS[task["method"]], "adaptive", False):
        from methods.benchmarks.scaling import measure_cell

        out = measure_cell({**task, "kind": "scaling_cell"})
        out["t_answer_s"] = out["t_build_s"] + out["t_solve_s"] if "t_solve_s" in out else None
        out["repeats"] = out.get("n_timed")
        return out
    from methods.backends import get_solver
    from methods.run.record import is_success
    from methods.run.runner import resolve
    from methods.transcriptions.mesh_refinement import refine

    cell = resolve({"problem": "cdpr", "objective": task["objective"], "method": task["method"],
                    "solver": task["solver"], "nodes": int(task["N"]), "tolerances": task["tolerances"]})
    backend = get_solver(task["solver"])  # imports the back end: not timed

    def loop():
        return refine(cell.transcription, backend, task["tolerances"], max_nodes=task.get("max_nodes"))

    # the warm-up: the loop's first mesh alone (build, solve, error estimate), so the first-call
    # costs of a fresh process (solver plug-ins, allocations) fall outside the timed loops
    # without a whole warm-up loop; then up to ``repeats`` loops, as many as fit in ``budget_s``
    # judged by the first (at least one)
    tr0 = cell.transcription
    warm = backend.prepare(tr0, task["tolerances"])
    tr0.mesh_errors(warm.nlp.unpack(warm.solve().w))
    ref = loop()
    totals = [ref.t_total_s]
    n = max(1, min(int(task["repeats"]), int(float(task["budget_s"]) // max(totals[0], 1e-9))))
    while len(totals) < n:
        ref = loop()
        totals.append(ref.t_total_s)
    res, prepared = ref.result, ref.prepared
    viol = prepared.nlp.violation(res.w, res.g)
    last = ref.history[-1]
    return {"status": str(res.status), "success": bool(is_success(res.converged, viol)), "cost": float(res.cost),
            "n_var": int(prepared.nlp.n_var), "t_build_s": ref.t_build_s, "t_solve_s": last["t_solve_s"],
            "t_total_s": statistics.median(totals), "t_total_min_s": min(totals), "t_total_max_s": max(totals), "t_answer_s": statistics.median(totals), "repeats": n,
            "N_final": int(last["N"]), "mesh_iterations": len(ref.history), "mesh_converged": bool(ref.mesh_converged),
            "mesh_stop": str(ref.stop), "max_violation": float(viol)}


def run(opts: Mapping, stream=None) -> list[dict]:
    """Every cell, ``runs`` times; run k visits the cells forwards (k odd) or backwards, so a
    drift of the machine over the run does not favour one method."""
    rows = []
    todo = cells(opts)
    for k in range(1, int(opts["runs"]) + 1):
        order = todo if k % 2 else list(reversed(todo))
        for i, c in enumerate(order):
            task = dict(kind="quiet_cell", **c, repeats=int(opts["repeats"]), budget_s=float(opts["budget_s"]),
                        single_solve_above_s=float(opts["budget_s"]),
                        max_nodes=node_cap(opts, c["method"], c["solver"]))
            res = run_child(task, timeout_s=float(opts["timeout_s"]))
            load = load_average()
            row = dict(run=k, order=i, **c, status=res.get("status", ""), success=bool(res.get("success", False)),
                       load_1min=load[0] if load else None)
            row.update({key: res.get(key) for key in COLUMNS if key not in row})
            rows.append(row)
            log(f"run {k} {c['objective']} {c['method']} {c['solver']} {c['tolerances']}: "
                f"{row['status']} t_answer {row['t_answer_s']}", stream)
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m methods.benchmarks.quiet", description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="the CSV to write")
    ap.add_argument("--runs", type=int, default=DEFAULTS["runs"], help="how many times to time every cell")
    ap.add_argument("--solvers", nargs="+", default=None, help="back ends (default: all three)")
    ap.add_argument("--methods", nargs="+", default=None, help="methods (default: " + ", ".join(DEFAULTS["methods"])
                    + ")")
    args = ap.parse_args(argv)
    if args.runs < 1:
        print("--runs must be at least 1.", file=sys.stderr)
        return 2
    given = {"runs": args.runs, **({"solvers": args.solvers} if args.solvers else {}),
             **({"methods": args.methods} if args.methods else {})}
    try:
        opts = options(given)
    except ValueError as exc:
        print(str(exc), file=sys.stderr)
        return 2
    rows = run(opts)
    write_table([{k: r.get(k) for k in COLUMNS} for r in rows], Path(args.out))
    print(f"{len(rows)} quiet timings -> {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
