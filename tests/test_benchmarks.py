"""The benchmark machinery (methods.benchmarks): small, fast, and never a wall-clock threshold.

Speed targets live in the benchmarks themselves, which print medians, ratios and slopes;
these tests check only that the machinery measures what it says: the repeat policy, the
child-process runner (result, timeout, peak RSS of the child itself), the study's cells and
caps, the slope fit, that the peers are the same problem, and that the variants behind the
proposed patches build the identical NLP.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from methods.run import timing
from methods.benchmarks import common, peers, scaling
from methods.benchmarks.variants import CasadiPreparedOptions, same_nlp
from methods.problems.cdpr.parameters import load_params
from methods.problems import make_problem
from methods.transcriptions import METHODS

ROOT = Path(__file__).resolve().parent.parent


# --- repeats and clocks -----------------------------------------------------------------
class _Solve:
    """A fake solve that returns its call number (the fake clock maps it to a duration)."""

    def __init__(self):
        self.calls = 0

    def __call__(self):
        self.calls += 1
        return self.calls


@pytest.fixture
def fake_timed(monkeypatch):
    """Make ``methods.run.timing.timed`` report scripted durations, so the policy is tested exactly."""
    script = {}

    def timed(fn):
        out = fn()
        d = script["durations"][out - 1]
        return out, d, d / 2

    monkeypatch.setattr(timing, "timed", timed)
    return script


def test_time_solves_warmup_then_repeats(fake_timed):
    fake_timed["durations"] = [0.5, 0.1, 0.3, 0.2]
    solve = _Solve()
    out = common.time_solves(solve, repeats=3)
    assert solve.calls == 4 and out["n_timed"] == 3 and out["warmup"]
    assert out["t_first_s"] == 0.5 and out["t_solve_s"] == 0.2 and out["t_solve_cpu_s"] == 0.1
    assert (out["t_solve_min_s"], out["t_solve_max_s"]) == (0.1, 0.3)


def test_time_solves_budget_and_single_solve(fake_timed):
    fake_timed["durations"] = [4.0] * 10
    out = common.time_solves(_Solve(), repeats=5, budget_s=10.0)
    assert out["n_timed"] == 2  # 10 s budget / 4 s warm-up
    out = common.time_solves(_Solve(), repeats=5, budget_s=1.0)
    assert out["n_timed"] == 1  # at least one
    solve = _Solve()
    out = common.time_solves(solve, repeats=5, single_solve_above_s=3.0)
    assert solve.calls == 1 and out["n_timed"] == 1 and not out["warmup"] and out["t_solve_s"] == 4.0


def test_time_solves_without_warmup(fake_timed):
    fake_timed["durations"] = [0.2, 0.4, 0.6]
    solve = _Solve()
    out = common.time_solves(solve, repeats=3, warmup=False)
    assert solve.calls == 3 and out["t_first_s"] == 0.2 and out["t_solve_s"] == 0.4


def test_time_solves_prior_solve_stands_in_for_the_warm_up(fake_timed):
    """Without a warm-up, the caller's prior solve (an adaptive method's final-mesh solve)
    decides how many repeats fit in the budget, as a warm-up would (10 s / 4 s -> 2), and
    above ``single_solve_above_s`` it is the one measurement (no solve here at all)."""
    fake_timed["durations"] = [4.0] * 10
    solve = _Solve()
    out = common.time_solves(solve, repeats=5, budget_s=10.0, warmup=False, prior=("prior", 4.0, 2.0))
    assert solve.calls == 2 and out["n_timed"] == 2 and out["warmup"] and out["t_first_s"] == 4.0
    solve = _Solve()
    out = common.time_solves(solve, repeats=5, budget_s=1.0, warmup=False, prior=("prior", 4.0, 2.0))
    assert solve.calls == 1 and out["n_timed"] == 1  # at least one
    solve = _Solve()
    out = common.time_solves(solve, repeats=5, budget_s=1.0, single_solve_above_s=1.0, warmup=False,
                             prior=("prior", 4.0, 2.0))
    assert solve.calls == 0 and out["result"] == "prior" and out["t_solve_s"] == 4.0 and not out["warmup"]


def test_loglog_slope():
    n = np.array([10, 20, 40, 80])
    assert common.loglog_slope(n, 3e-3 * n ** 1.5) == pytest.approx(1.5)
    assert math.isnan(common.loglog_slope([10], [1.0]))
    assert common.loglog_slope([10, 20, 40], [1.0, float("nan"), 4.0]) == pytest.approx(1.0)


# --- child processes ----------------------------------------------------------------------
def test_run_child_result_and_own_peak_rss():
    out = common.run_child({"kind": "echo", "alloc_mb": 64, "x": [1, 2]}, timeout_s=120)
    assert out["status"] == "ok" and out["task"]["x"] == [1, 2]
    # the child's own high-water mark grows by what it allocated (VmHWM, not ru_maxrss,
    # which would start at this test process's size)
    assert out["rss_peak_mb"] - out["rss_start_mb"] >= 0.9 * 64
    assert out["rss_start_mb"] < out["rss_peak_mb"] <= out["ru_maxrss_mb"] + 1


def test_run_child_timeout_and_error_are_results():
    out = common.run_child({"kind": "echo", "sleep_s": 30}, timeout_s=0.5)
    assert out["status"] == "timeout" and "exceeded" in out["error"]
    out = common.run_child({"kind": "no_such_kind"}, timeout_s=60)
    assert out["status"] == "error" and "KeyError" in out["error"]


def test_child_pins_threads():
    env = common.child_env()
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        assert env[var] == "1"


# --- the scaling study ----------------------------------------------------------------------
def test_scaling_cells_caps_and_lgr_series():
    opts = scaling.options({"nodes": [10, 160, 640]})
    cells = scaling.cells(opts)
    assert [c["N_nominal"] for c in cells] == sorted(c["N_nominal"] for c in cells)  # N ascending
    seg = [c for c in cells if c["method"] == "lgr" and c["variant"] == "seg10"]
    assert {(c["N"], c["segments"]) for c in seg} == {(11, 1), (161, 16), (641, 64)}
    assert all((c["N"] - 1) % 10 == 0 for c in seg)
    notes = {(c["method"], c["variant"], c["solver"], c["N"]): scaling._cap_note(c, opts) for c in cells}
    assert notes[("hermite_simpson", "", "scipy_slsqp", 160)] and not notes[("hermite_simpson", "", "scipy_slsqp", 10)]
    assert notes[("lgr", "single", "casadi_ipopt", 640)] and not notes[("lgr", "single", "casadi_ipopt", 160)]
    assert not notes[("lgr", "seg10", "casadi_ipopt", 641)]
    # every fixed-mesh method (an adaptive method's N is its initial mesh, not a size to scale)
    # (and the hand-written baseline beside them)
    assert {c["method"] for c in cells} == ({m for m, cls in METHODS.items() if not getattr(cls, "adaptive", False)}
                                            | {scaling.BASELINE, scaling.MAPPED})
    with pytest.raises(ValueError, match="unknown scaling option"):
        scaling.options({"node": [10]})


def test_scaling_run_one_real_cell(tmp_path):
    rows, prov = scaling.run({"nodes": [5], "methods": ["trapezoid"], "solvers": ["casadi_ipopt", "scipy_slsqp"],
                              "caps": {"scipy_slsqp": 4}, "repeats": 2, "baseline": False}, tmp_path / "s.csv")
    ok, capped = rows
    assert ok["status"] == "Solve_Succeeded" and ok["success"] and ok["iterations"] > 0 and ok["n_timed"] == 2
    assert ok["t_build_s"] > 0 and ok["t_solve_s"] > 0 and ok["rss_peak_mb"] >= ok["rss_start_mb"]
    assert ok["t_callbacks_s"] is not None and ok["prov_threads"].count("=1") == 3
    assert capped["status"] == "not_attempted" and "cap" in capped["note"]
    table = pd.read_csv(tmp_path / "s.csv")
    assert len(table) == 2 and prov["cpu_model"]


def test_fit_slopes_on_a_synthetic_table():
    N = np.array([80, 160, 320, 640, 1280])
    rows = [{"method": "m", "variant": "", "solver": "casadi_ipopt", "N": n, "success": True, "t_solve_s": 1e-4 * n,
             "t_solve_cpu_s": 1e-4 * n, "t_per_iter_cpu_s": 1e-6 * n, "t_build_s": 1e-3 * n ** 1.2,
             "rss_peak_mb": 100 + 0.5 * n, "rss_start_mb": 100.0, "iterations": 30} for n in N]
    rows.append({**rows[0], "N": 2560, "success": False, "t_solve_s": 1e9})
    s = scaling.fit_slopes(pd.DataFrame(rows), fit_points=4).iloc[0]
    assert s["N_max"] == 1280 and s["top_N_min"] == 160  # failures are not fitted
    assert s["slope_top_t_solve_s"] == pytest.approx(1.0) and s["slope_top_t_build_s"] == pytest.approx(1.2)
    assert s["slope_top_rss_above_start_mb"] == pytest.approx(1.0)


# --- peers: the same problem ------------------------------------------------------------------
@pytest.fixture(scope="module")
def ocp():
    return make_problem("cdpr", load_params(), "tension")


def test_pyomo_dae_model_has_the_problem(ocp):
    import pyomo.environ as pyo

    m, T = peers.build_pyomo_dae(ocp, nfe=3, ncp=3)
    assert len(T) == 10 and T[0] == ocp.t0 and T[-1] == ocp.tf
    assert [m.x[T[-1], i].value for i in range(6)] == list(ocp.xf) and m.x[T[-1], 0].fixed
    assert (m.u[T[3], 0].lb, m.u[T[3], 0].ub, m.u[T[3], 3].ub) == (ocp.u_lb[0], ocp.u_ub[0], ocp.u_ub[3])
    assert m.u[T[5], 3].value == pytest.approx(ocp.u_guess[3])  # Eq. 3: F_z = m g
    assert m.x[T[5], 0].value == pytest.approx(ocp.x0[0] + (T[5] / ocp.tf) * (ocp.xf[0] - ocp.x0[0]))
    n_ode = sum(1 for _ in m.ode.values())
    assert n_ode == 6 * 9  # collocated at every point but t0


def test_peers_solve_the_same_problem_coarsely():
    """Pyomo.DAE (3 x 3 Radau) and rockit (3 x 3 Radau) reach J1 near ours (different discretisations)."""
    base = {"objective": "tension", "tolerances": "tight", "repeats": 1, "budget_s": 0.0, "single_solve_above_s": None,
            "ncp": 3, "elements": 3}
    dae = peers.measure_peer({"tool": "pyomo.dae", "route": "pynumero", **base})
    rk = peers.measure_peer({"tool": "rockit", **base})
    ours = peers.measure_peer({"tool": "ours", "method": "hermite_simpson", "solver": "casadi_ipopt", "route": "nlpsol",
                               "N_points": 10, **base})
    for r in (dae, rk, ours):
        assert r["success"], r
    assert dae["N_points"] == rk["N_points"] == 10
    for r in (dae, rk):  # within the discretisation difference at 10 points (measured 1 % and 7 %)
        assert abs(r["cost"] / ours["cost"] - 1) < 0.1


def test_peers_pose_the_papers_bounds():
    """The coarse cost comparison above cannot tell a slightly different problem from another
    discretisation (a tension bound of 10.4 N instead of 10 moves J1 by ~4 %). This can: at the
    J1 optimum the lower tension bound F_allow is active on arcs (every method's min tension
    is F_allow to ~1e-12: results/reference/runs_ci.csv, min_tension_nodes), so each peer's own
    solution must touch F_allow, read here from the parameter file itself, to within IPOPT's
    bound relaxation (1e-8 relative), and never go below it."""
    import numpy as np
    import pyomo.environ as pyo

    from methods.backends.pyomo_ipopt import floating_point_environment_kept

    F_allow = float(yaml.safe_load((ROOT / "methods" / "problems" / "cdpr" / "cdpr.yaml").read_text())["ocp"]["F_allow"])
    ocp = peers._problem({"objective": "tension"})
    opts = peers._ipopt_options({"tolerances": "tight"})
    m, T = peers.build_pyomo_dae(ocp, 3, 3)
    with floating_point_environment_kept():
        pyo.SolverFactory("cyipopt", options=opts).solve(m)
    dae = [m.u[t, j].value for t in T[1:] for j in ocp.tension_controls]  # u(t0) is fixed: no equation
    r = peers.build_rockit(ocp, 3, 3, opts)
    _, U = r.solve().sample(r.controls[0], grid="control")
    rk = np.asarray(U)[:, list(ocp.tension_controls)].ravel()
    for tensions in (dae, rk):
        assert min(tensions) == pytest.approx(F_allow, rel=1e-7)


# --- the variants behind the proposed patches --------------------------------------------------
def test_casadi_options_variant_is_the_same_solver(ocp):
    from methods.backends import solver_options
    from methods.backends.casadi_ipopt import CasadiPrepared
    from methods.backends.casadi_nlp import CasadiNLP

    tr = METHODS["hermite_simpson"](ocp, 6)
    a, b = CasadiNLP(), CasadiNLP()
    tr.build(a)
    tr.build(b)
    ra = CasadiPrepared(a, solver_options("tight", "ipopt")).solve()
    rb = CasadiPreparedOptions(b, solver_options("tight", "ipopt"), {}, cse_problem=True).solve()
    assert rb.converged and rb.cost == pytest.approx(ra.cost, rel=1e-10)
    # two builds (cse on, off) agree to round-off, not bitwise: the counts are bounded, not matched
    assert abs(rb.iterations - ra.iterations) <= max(2, ra.iterations // 10)


def test_bounds_scaled_variant_keeps_the_optimum(ocp):
    """The bounds-scaled NLP (a change of variables and positive row factors) returns the
    original NLP's optimum, in the original variables, when its constraint tolerance is taken
    in original units (the cost to 1e-7 relative; the constraints to 1e-8, plus IPOPT's final move
    of x inside the bounds, honor_original_bounds, of the order of bound_relax_factor = 1e-8).
    Not the variables themselves: J1 does not weigh F_z, so the optimum is not unique in it."""
    from methods.backends import solver_options
    from methods.backends.casadi_ipopt import CasadiPrepared
    from methods.backends.casadi_nlp import CasadiNLP
    from methods.benchmarks.variants import CasadiPreparedScaled

    tr = METHODS["hermite_simpson"](ocp, 8)
    a, b = CasadiNLP(), CasadiNLP()
    tr.build(a)
    tr.build(b)
    ra = CasadiPrepared(a, solver_options("tight", "ipopt")).solve()
    rb = CasadiPreparedScaled(b, {**solver_options("tight", "ipopt"), "tol": 1e-10}, original_units=True).solve()
    assert ra.converged and rb.converged
    assert rb.cost == pytest.approx(ra.cost, rel=1e-7)
    assert b.violation(rb.w, rb.g) <= 2e-8


def test_pyomo_named_elementary_is_the_same_nlp(ocp):
    """Naming sin/cos/sqrt/... (the default) changes the representation, not the NLP."""
    from methods.backends import solver_options
    from methods.backends.pyomo_ipopt import PyomoPrepared
    from methods.backends.pyomo_nlp import PyomoNLP

    tr = METHODS["hermite_simpson"](ocp, 5)
    a, b = PyomoNLP(named_elementary=False), PyomoNLP()
    assert b.named_elementary and not a.named_elementary
    tr.build(a)
    tr.build(b)
    pa, pb = (PyomoPrepared(n, solver_options("tight", "ipopt")) for n in (a, b))
    x = a.bounds()[2] * 1.01 + 0.001
    ea, eb = pa.evaluate(x), pb.evaluate(x)
    for k in ("f", "grad_f", "g", "jac_g"):
        np.testing.assert_allclose(eb[k], ea[k], rtol=1e-12, atol=1e-12)


def test_breakdown_bare_nlpsol_call_is_the_solve_itself():
    """The breakdown's bare nlpsol call passes the solve's own arguments (IPOPT's scaled
    variables), so it takes the solve's iterations (measure_case raises otherwise; with the
    original-unit bounds it took more, and timed another solve)."""
    from methods.benchmarks import breakdown

    task = {**breakdown.tasks(breakdown.options({}))[0], "N": 10, "repeats": 2}
    out = breakdown.measure_case(task)
    # the bare call's own count (IPOPT's stats after it), not a number of this machine
    assert out["status"] == "Solve_Succeeded" and out["bare_iterations"] == out["iterations"] > 0
