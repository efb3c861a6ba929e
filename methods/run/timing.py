"""Clocks and repeated-solve timing, shared by the sweep's runner and the benchmarks.

A solve time is the median of repeated solves of the same prepared NLP from the same initial
guess, after one warm-up solve (docs/record.md); min, max and the count are kept beside it. Every
time is taken as wall time (``time.perf_counter``) and as this process's CPU time
(``time.process_time``).

At large N one solve can take many seconds, so ``time_solves`` runs at most ``repeats``
timed solves and no more than fit in ``budget_s`` judged by the warm-up (at least one).
"""

from __future__ import annotations

import math
import statistics
import time
from typing import Any, Callable


def timed(fn: Callable[[], Any]) -> tuple[Any, float, float]:
    """(fn(), wall seconds, CPU seconds of this process)."""
    w0, c0 = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - w0, time.process_time() - c0


def _median(values):
    vals = [v for v in values if v is not None]
    return statistics.median(vals) if vals else None


def time_solves(solve: Callable[[], Any], repeats: int = 5, budget_s: float = math.inf,
                single_solve_above_s: float | None = None, own_time: Callable[[Any], float | None] | None = None,
                warmup: bool = True, prior: tuple | None = None) -> dict:
    """Warm-up solve, then up to ``repeats`` timed solves within ``budget_s``; medians.

    ``own_time(result)`` extracts the solver's own reported time (e.g. IPOPT's), if any.
    ``warmup=False``: the caller has already solved once (e.g. rockit's first solve, which
    creates its solver, or the mesh-refinement loop's solve of its final mesh), so there is no
    warm-up here and ``t_first_s`` is the first timed solve; ``prior`` = (result, wall s,
    CPU s) of that solve then stands in for the warm-up: it judges how many repeats fit in
    ``budget_s``, and above ``single_solve_above_s`` it is the one measurement.
    Returns wall/CPU medians, min/max, counts, the first solve's time, every timed solve's wall
    and solver-own time (key ``series``) and the last result (key ``result``, not
    serialisable); pop those two before writing a table row.
    """
    own_time = own_time or (lambda r: getattr(r, "solver_time_s", None))
    walls, cpus, owns = [], [], []
    last, w0, single = None, None, False
    if warmup:
        last, w0, c0 = timed(solve)
    elif prior is not None:
        last, w0, c0 = prior
    if w0 is not None:
        single = single_solve_above_s is not None and w0 > single_solve_above_s
        if single:  # the warm-up (or the prior solve) is the one measurement
            walls, cpus, owns = [w0], [c0], [own_time(last)]
    if not single:
        # how many fit in the budget, judged by the warm-up or the prior solve (or, without
        # either, as they run)
        n = int(repeats) if w0 is None or not math.isfinite(budget_s) else int(budget_s // max(w0, 1e-9))
        n = max(1, min(int(repeats), n))
        while len(walls) < n:
            last, w, c = timed(solve)
            walls.append(w)
            cpus.append(c)
            owns.append(own_time(last))
            if w0 is None and sum(walls) > budget_s:
                break
    return {
        "t_solve_s": statistics.median(walls), "t_solve_min_s": min(walls), "t_solve_max_s": max(walls),
        "t_solve_cpu_s": statistics.median(cpus), "t_solver_own_s": _median(owns),
        "t_first_s": w0 if w0 is not None else walls[0], "n_timed": len(walls),
        "warmup": bool((warmup or prior is not None) and not single),
        "series": {"t_solve_s": walls, "t_solver_own_s": owns}, "result": last,
    }
