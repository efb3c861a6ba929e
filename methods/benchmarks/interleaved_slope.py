"""Hermite-Simpson/J1 solves on casadi_ipopt at N = 320 ... 2560: wall (min of 2), iterations, time per
iteration and CasADi's callback split; log-log slopes over N.

    python -m methods.benchmarks.interleaved_slope [--scaled]

The default is the project's ``casadi_ipopt`` (variables scaled from their bounds,
``methods.backends.scaling``). ``--scaled``: the previous round's measured variant instead, variables
and rows scaled (``variants.CasadiPreparedScaled``, ``tol = 1e-10``, ``constr_viol_tol`` in
original units). A measurement script for docs/performance.md (loaded machines: read the
slopes with care).
"""
import sys, time, numpy as np
from methods.backends import get_solver
from methods.backends.base import solver_options
from methods.benchmarks.variants import CasadiPreparedScaled
from methods.problems import make_problem
from methods.transcriptions import METHODS

def main():
    scaled = "--scaled" in sys.argv[1:]
    ocp = make_problem("cdpr"); rows = []
    for N in (320, 640, 1280, 2560):
        p = get_solver("casadi_ipopt").prepare(METHODS["hermite_simpson"](ocp, N))
        if scaled:
            p = CasadiPreparedScaled(p.nlp, {**solver_options("tight", "ipopt"), "tol": 1e-10}, original_units=True)
        ws = []
        for r in range(2):
            t0 = time.perf_counter(); res = p.solve(); ws.append(time.perf_counter() - t0)
        w = min(ws); st = p.solver.stats()
        hess = st["t_wall_nlp_hess_l"]; jac = st["t_wall_nlp_jac_g"]; tot = st["t_wall_total"]
        rows.append((N, w, res.iterations))
        print(f"N={N} solve {w:.3f} s (min of 2) it {res.iterations} per-it {w/res.iterations*1e3:.2f} ms hess {hess:.2f} jac {jac:.2f} ipopt-internal {tot-hess-jac:.2f} cost {res.cost:.10g}", flush=True)
    N = np.array([r[0] for r in rows], float)
    for name, y in (("solve", [r[1] for r in rows]), ("iterations", [r[2] for r in rows]), ("per-iteration", [r[1] / r[2] for r in rows])):
        print(f"slope {name} N 320-2560: {np.polyfit(np.log(N), np.log(np.array(y, float)), 1)[0]:.2f}")


if __name__ == "__main__":
    main()
