"""Benchmarks: speed studies that print medians and ratios (never pass/fail tests).

Speed goals are kept out of the test suite (docs/record.md, "Timing rules"); they live here. Each benchmark runs
every measured configuration in a fresh child process (``python -m methods.benchmarks.child``)
with BLAS/OpenMP threads pinned to 1, so that

- imports and Python start-up are never timed (the child starts its clocks after them),
- the peak resident set size of a configuration is the child's own high-water mark (``VmHWM``;
  ``ru_maxrss`` survives ``execve`` and would start at the parent's size, see ``common.peak_rss_mb``),
- one configuration never warms caches or leaks memory into the next,

and all ratios come from one run on one machine, in one table, with the CPU model, the
library versions, the thread settings and the load average recorded beside them.

Modules:

- ``common``: clocks (wall and CPU), repeated-solve timing, the child-process runner,
  machine/provenance record, log-log slope fit, CSV helpers.
- ``scaling``: solve and build time and peak RSS against N, per method and back end.
- ``peers``: the same CDPR problem in Pyomo.DAE and rockit, beside our own NLPs.
- ``breakdown``: the paper's case (Hermite-Simpson, J1, N = 10) in detail: CasADi's
  per-phase timings, IPOPT's own time, the Pyomo/CasADi ratio, CasADi's ``jit`` and ``cse``
  options, and where the build time goes at large N.
- ``work_precision``: solve and build + solve time against the relative cost error, J1 and
  J2, every method of ours and every peer, against one converged reference.
- ``variants``: the measured variants behind the patches proposed in ``breakdown``'s
  report (benchmark-local subclasses; the project's own back ends are never changed here).

Peers (Pyomo.DAE is part of Pyomo; rockit is the ``bench`` extra of pyproject.toml) are
imported only inside the functions that use them.
"""

from __future__ import annotations

BENCHMARKS = ("scaling", "peers", "breakdown", "work_precision")

__all__ = ["BENCHMARKS"]
