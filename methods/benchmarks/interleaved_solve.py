"""Interleaved solve timing in one process: baseline, ours, and the solve-time options measured; medians.

    python -m methods.benchmarks.interleaved_solve N REPEATS [VARIANT ...]

Wall time, iterations and time per iteration of Hermite-Simpson/J1 on casadi_ipopt beside the
hand-written baseline, and CasADi's callback split of one solve (``record_time``: f, g, grad f,
Jacobian of g, Hessian of the Lagrangian, and the rest, IPOPT itself: MUMPS and the algorithm).
Variants (all by default): ``ours``; ``scaling_none`` (IPOPT ``nlp_scaling_method = none``);
``cse`` (CasADi common subexpression elimination); ``lean`` (the solver call alone, no
re-evaluation of f and g); ``bounds_scaled`` / ``bounds_scaled_grad`` (variables and
constraints scaled from bounds and magnitudes, ``variants.CasadiPreparedScaled``, with IPOPT's
own scaling off / on; ``bounds_scaled_tol1e-10``: the same with IPOPT ``tol = 1e-10``; ``bounds_scaled_strict``: also
``constr_viol_tol`` in the original units);
``mu_adaptive`` (IPOPT ``mu_strategy = adaptive``); ``nostruct`` (nlpsol's own derivatives of the
whole problem, ``CasadiNLP.use_structure = False``). A measurement
script for docs/performance.md (loaded machines: read the ratios, not the seconds).
"""
import sys, time, statistics
from methods.backends import get_solver, base
from methods.backends.casadi_ipopt import CasadiPrepared
from methods.benchmarks import baseline
from methods.benchmarks.variants import CasadiPreparedOptions, CasadiPreparedScaled
from methods.problems import make_problem
from methods.transcriptions import METHODS

CALLBACKS = ("nlp_f", "nlp_g", "nlp_grad_f", "nlp_jac_g", "nlp_hess_l")


def split(st) -> str:
    """CasADi's per-callback wall times of the last solve, and IPOPT's own remainder."""
    parts = {k: float(st.get(f"t_wall_{k}", 0.0)) for k in CALLBACKS}
    rest = float(st.get("t_wall_total", float("nan"))) - sum(parts.values())
    return " ".join(f"{k[4:]} {v * 1e3:.0f}" for k, v in parts.items()) + f" ipopt {rest * 1e3:.0f} (ms)"


def main():
    N = int(sys.argv[1]); reps = int(sys.argv[2]); chosen = sys.argv[3:]
    ocp = make_problem("cdpr", objective="tension")
    opts = base.solver_options("tight", "ipopt")

    def nlp():
        return get_solver("casadi_ipopt").prepare(METHODS["hermite_simpson"](ocp, N)).nlp

    def unstructured(n):
        n.use_structure = False  # nlpsol's own derivatives of the whole problem
        return n

    class Lean:
        """The solver call alone: IPOPT's own f (no re-evaluation of f and g at the returned x)."""
        def __init__(self, p): self.p = p; self.solver = p.solver
        def solve(self):
            p = self.p; sol = p.solver(**p.nlpsol_arguments()); st = p.solver.stats()
            return float(sol["f"]), int(st["iter_count"])

    makers = {
        "ours": lambda: CasadiPrepared(nlp(), opts),
        "scaling_none": lambda: CasadiPrepared(nlp(), {**opts, "nlp_scaling_method": "none"}),
        "cse": lambda: CasadiPreparedOptions(nlp(), opts, {}, cse_problem=True),
        "lean": lambda: Lean(CasadiPrepared(nlp(), opts)),
        "bounds_scaled": lambda: CasadiPreparedScaled(nlp(), opts, {"nlp_scaling_method": "none"}),
        "bounds_scaled_grad": lambda: CasadiPreparedScaled(nlp(), opts),
        "mu_adaptive": lambda: CasadiPrepared(nlp(), {**opts, "mu_strategy": "adaptive"}),
        "bounds_scaled_tol1e-10": lambda: CasadiPreparedScaled(nlp(), {**opts, "tol": 1e-10}),
        "bounds_scaled_strict": lambda: CasadiPreparedScaled(nlp(), {**opts, "tol": 1e-10}, original_units=True),
        "nostruct": lambda: CasadiPrepared(unstructured(nlp()), opts),
    }
    B = baseline.build(N)
    variants = {"baseline": None, **{k: makers[k]() for k in (chosen or makers)}}
    res = {k: [] for k in variants}
    stats = {}
    for r in range(reps + 1):
        for k, v in variants.items():
            t0 = time.perf_counter()
            if k == "baseline":
                out = baseline.solve(B); cost, it = out["cost"], out["iterations"]; solver = B["solver"]
            elif k == "lean":
                cost, it = v.solve(); solver = v.solver
            else:
                s = v.solve(); cost, it = s.cost, s.iterations; solver = v.solver
            w = time.perf_counter() - t0
            if r:  # first round: warm-up
                res[k].append((w, it, cost))
                stats[k] = split(solver.stats())
    b = statistics.median(x[0] for x in res["baseline"])
    cb = res["baseline"][0][2]
    for k, v in res.items():
        m = statistics.median(x[0] for x in v); it = v[0][1]
        print(f"N={N} {k:20s} solve {m:8.4f} s ratio {m/b:6.3f}  it {it:4d}  per-it {m/it*1e3:8.3f} ms  "
              f"cost {v[0][2]:.12g} (rel diff {abs(v[0][2]-cb)/abs(cb):.1e})  [{stats[k]}]", flush=True)


if __name__ == "__main__":
    main()
