"""The mesh-iteration loop of the adaptive methods (``lgr_adaptive``, ``hermite_simpson_adaptive``).

    result = refine(transcription, backend, "tight")

Starting from the transcription's initial mesh: build the NLP (``backend.prepare``), solve
it, estimate the error on every interval (``transcription.mesh_errors``), and, while the
largest estimate is above ``transcription.mesh_tol`` (or, with the option ``junctions``,
an interval where the active set of the bounds and path constraints changes is still longer
than the criterion allows: docs/adaptive.md, "Junctions and switches") and fewer than
``mesh_max_iter`` refinements were made, refine the mesh (``transcription.refined``,
warm-started from the solution) and repeat. The loop also stops when a solve does not converge (its solution is
no basis for a refinement), and before a refined mesh above the solver's node cap (the
sweep's ``node_caps``, the CLI's ``--max-nodes``): the cap bounds every mesh a cell solves.

The result carries the final mesh's prepared NLP, which the runner then times as it times
every method (one warm-up, then the repeats); ``t_build_s`` is the final mesh's build time
alone and ``t_total_s`` the whole loop (every build, solve and error estimate), which is
what a user of an adaptive method waits for, and what GPOPS-II reports.

``record_fields`` gives the run record's mesh fields, ``history_arrays`` the mesh history
for the trajectory file: one row per (mesh iteration, interval), in long form.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from methods.run.timing import timed


@dataclass
class Refinement:
    transcription: object  # the final mesh's transcription
    prepared: object  # its prepared NLP (solved once, in the loop)
    result: object  # the loop's solve of the final mesh
    t_build_s: float  # the final mesh's build time
    t_total_s: float  # every build, solve and error estimate of the loop
    mesh_converged: bool  # the final mesh meets the tolerance
    history: list[dict] = field(default_factory=list)  # one entry per mesh iteration
    #: why the loop ended: "tolerance", "mesh_max_iter", "not_converged" or "node_cap"
    stop: str | None = None
    #: the loop's solve of the final mesh: wall and CPU seconds (the runner's warm-up, or its
    #: one measurement when longer than the repeat budget)
    t_solve_s: float = float("nan")
    t_solve_cpu_s: float = float("nan")


def refine(transcription, backend, tolerances: str = "tight", report=None, max_nodes: int | None = None
           ) -> Refinement:
    """Run the loop; ``report(summary)`` gets the history so far after every mesh iteration.

    ``max_nodes``: the node cap of the cell's solver (the sweep's ``node_caps``); a refined
    mesh with more nodes (``N``, in the fixed method's sense) is not solved, and the loop ends
    on the last mesh within the cap (``stop = "node_cap"``)."""
    tr = transcription
    history: list[dict] = []
    stop = None
    t_total = 0.0
    it = 0
    while True:
        start = time.perf_counter()
        prepared = backend.prepare(tr, tolerances)
        t_build = time.perf_counter() - start
        res, t_solve, c_solve = timed(prepared.solve)
        values = prepared.nlp.unpack(res.w)
        errors = tr.mesh_errors(values)
        # the junction criterion (option ``junctions``): None when off or without multipliers
        split = tr.junction_splits(values, res, prepared.nlp) if getattr(tr, "junctions", False) else None
        t_iter = time.perf_counter() - start
        t_total += t_iter
        table = tr.mesh_table(values)
        history.append({"iteration": it, "N": int(tr.N), "n_intervals": int(tr.n_intervals),
                        "error_max": float(np.max(errors)), "status": str(res.status),
                        "converged": bool(res.converged), "nlp_iterations": int(res.iterations),
                        "cost": float(res.cost), "t_build_s": t_build, "t_solve_s": t_solve,
                        "t_iteration_s": t_iter,
                        "junction_splits": None if split is None else int(np.count_nonzero(split)),
                        "mesh": {**{k: np.asarray(v) for k, v in table.items()}, "error": np.asarray(errors, float)}})
        if report is not None:
            report(summary(history))
        done = bool(np.max(errors) <= tr.mesh_tol) and (split is None or not split.any())
        if done or it >= tr.mesh_max_iter or not res.converged:
            stop = "tolerance" if done else ("mesh_max_iter" if res.converged else "not_converged")
            break
        new = tr.refined(values, errors) if split is None else tr.refined(values, errors, split=split)
        if max_nodes is not None and new.N > max_nodes:
            stop = "node_cap"
            break
        tr = new
        it += 1
    return Refinement(transcription=tr, prepared=prepared, result=res, t_build_s=t_build, t_total_s=t_total,
                      mesh_converged=done, history=history, stop=stop, t_solve_s=t_solve, t_solve_cpu_s=c_solve)


def summary(history: list[dict]) -> list[dict]:
    """The history without the per-interval arrays (for the record's diagnostics)."""
    return [{k: v for k, v in h.items() if k != "mesh"} for h in history]


def record_fields(ref: Refinement) -> dict:
    """The run record's mesh fields (``docs/adaptive.md``)."""
    last = ref.history[-1]
    return {"mesh_iterations": len(ref.history), "n_intervals": last["n_intervals"], "N_final": last["N"],
            "mesh_error_max": last["error_max"], "t_total_s": ref.t_total_s,
            # false: the loop stopped (mesh_max_iter, a node cap, a failed solve) above its tolerance
            "mesh_converged": bool(ref.mesh_converged)}


def history_arrays(ref: Refinement) -> dict[str, np.ndarray]:
    """The mesh history for the trajectory file, one row per (iteration, interval)."""
    rows = [h["mesh"] for h in ref.history]
    its = [np.full(len(m["error"]), h["iteration"]) for h, m in zip(ref.history, rows)]
    cat = lambda key, dtype: np.concatenate([np.asarray(m[key], dtype) for m in rows])  # noqa: E731
    return {"mesh_iteration": np.concatenate(its).astype(int), "mesh_t_start": cat("t_start", float),
            "mesh_t_end": cat("t_end", float), "mesh_points": cat("points", int), "mesh_degree": cat("degree", int),
            "mesh_error": cat("error", float)}


def adaptive_stage(transcription, backend, tolerances: str, out: dict, tell=None, max_nodes: int | None = None):
    """The runner's stage for an adaptive method: run the loop and fill ``out`` (the record
    fields so far) with the mesh fields; returns (the final mesh's prepared NLP, its
    transcription, the mesh history arrays, the loop's solve of it as ``time_solves``' ``prior``:
    (result, wall s, CPU s))."""
    diag = out.setdefault("diagnostics", {})

    def progress(hist):
        diag["mesh_history"] = hist
        if tell is not None:
            tell()

    diag["stage"] = "mesh_refinement"
    ref = refine(transcription, backend, tolerances, report=progress, max_nodes=max_nodes)
    out["t_build_s"] = ref.t_build_s
    out.update(record_fields(ref))
    diag.update(mesh_history=summary(ref.history), mesh_converged=ref.mesh_converged,
                mesh_tol=float(ref.transcription.mesh_tol), mesh_stop=ref.stop)
    if ref.stop == "node_cap":
        diag["note"] = (f"mesh refinement stopped at N = {ref.transcription.N}: the next mesh is above the node cap "
                        f"{max_nodes} of the solver")
    return ref.prepared, ref.transcription, history_arrays(ref), (ref.result, ref.t_solve_s, ref.t_solve_cpu_s)
