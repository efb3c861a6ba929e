"""Interleaved build timing in one process: the baseline, our build (vectorised) and the per-interval build; medians.

    python -m methods.benchmarks.interleaved_build N REPEATS [--vec-only] [--nostruct] [METHOD ...]

METHOD ``lgr@10``: segmented LGR with 10 collocation points per segment (N // 10 segments), as
the scaling study's ``seg10`` series.

``--vec-only``: our (vectorised) build only, not the per-interval reference build. ``--nostruct``:
also our build with ``CasadiNLP.use_structure = False`` (nlpsol's own derivatives). Each of our
builds is also split into the expression graph (``transcription.build``) and ``nlpsol``
(CasADi's derivative functions). A measurement script for docs/performance.md (loaded
machines: read the ratios, not the seconds).
"""
import sys, time, statistics
from methods.backends import get_solver
from methods.backends.casadi_ipopt import CasadiPrepared
from methods.backends.casadi_nlp import CasadiNLP
from methods.backends.base import solver_options
from methods.benchmarks import baseline
from methods.problems import make_problem
from methods.transcriptions import METHODS


def main():
    args = sys.argv[1:]
    vec_only = "--vec-only" in args
    args = [a for a in args if a not in ("--vec-only", "--nostruct")]
    N = int(args[0]); reps = int(args[1]); methods = args[2:] or ["hermite_simpson"]
    ocp = make_problem("cdpr", objective="tension")
    def make(m):
        """METHOD, or lgr@P: segmented LGR, P points per segment, N // P segments (N = P S + 1)."""
        if "@" in m:
            m, p = m.split("@"); S = max(1, N // int(p))
            return METHODS[m](ocp, int(p) * S + 1, segments=S)
        return METHODS[m](ocp, N)

    variants = ("vec",) if vec_only else ("vec", "scalar")
    if "--nostruct" in sys.argv:  # also our build without the block-structured derivatives
        variants = variants + ("nostruct",)
    times, split = {}, {}
    for r in range(reps):
        for name in ["baseline"] + [f"{m}:{v}" for m in methods for v in variants]:
            t0 = time.perf_counter()
            if name == "baseline":
                baseline.build(N)
            else:
                m, v = name.split(":")
                tr = make(m); tr.vectorised = (v != "scalar")
                nlp = CasadiNLP(); nlp.use_structure = (v != "nostruct"); tr.build(nlp); t1 = time.perf_counter()
                CasadiPrepared(nlp, solver_options("tight", "ipopt"))
                split.setdefault(name, []).append((t1 - t0, time.perf_counter() - t1))
            times.setdefault(name, []).append(time.perf_counter() - t0)
    b = statistics.median(times["baseline"])
    for k, v in times.items():
        extra = ""
        if k in split:
            extra = (f"  graph {statistics.median(s[0] for s in split[k]):7.3f} s"
                     f"  nlpsol {statistics.median(s[1] for s in split[k]):7.3f} s")
        print(f"N={N} {k:32s} median {statistics.median(v):8.3f} s  ratio/baseline {statistics.median(v)/b:6.3f}{extra}"
              f"  ({', '.join(f'{x:.2f}' for x in v)})", flush=True)


if __name__ == "__main__":
    main()
