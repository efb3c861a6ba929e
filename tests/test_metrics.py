"""The metrics (methods/run/metrics.py) against closed forms.

Each check uses a trajectory whose defect, integrals or re-simulation are known by hand:
the exact block-move optimum (x = 3t^2 - 2t^3, u = 6 - 12t: zero defect, exact
re-simulation, J = 12), a deliberately wrong trajectory with a hand-computed defect, the
bang-bang minimum-time solution (a control jump at a mesh point), polynomials and
exponentials the Gauss-Legendre rule must integrate exactly, and a blow-up the integrator
must report instead of raising. Then the metrics of real solutions of the transcriptions.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from methods.backends import get_solver
from methods.run.metrics import (
    DENSE_PER_INTERVAL,
    METRIC_KEYS,
    _worst,
    compute_metrics,
    defects,
    dense_cost,
    dense_grid,
    dense_integrals,
    integral_residual,
    local_resim_errors,
    min_tensions,
    quadrature,
    relative_errors,
    resimulate,
    state_scales,
    trajectory_from_functions,
)
from methods.ocp import OCP
from methods.problems import make_problem
from methods.problems.suite.block_move import block_move
from methods.problems.suite.min_time_block_move import min_time_block_move
from methods.transcriptions import METHODS


def rows(*fns):
    """t -> array (n, T) from scalar functions of an array t."""
    return lambda t: np.vstack([np.broadcast_to(np.asarray(f(np.asarray(t, float)), float), np.shape(t)) for f in fns])


def one_control_ocp(integrands, tension=False, dynamics=None, x0=(0.0,), xf=(None,), tf=1.0):
    return OCP(
        name="hand", state_names=("x",), control_names=("u",),
        dynamics=dynamics or (lambda t, x, u, ops: (u[0],)), x0=x0, xf=xf, tf=tf,
        lagrange=lambda t, x, u, ud, ops: u[0] ** 2, integrands=integrands,
        cost_integrand=next(iter(integrands), None), tension_controls=(0,) if tension else (),
    )


def exact_block_move(n_mesh=5):
    mesh = np.linspace(0.0, 1.0, n_mesh)
    return trajectory_from_functions(
        "exact", 0.0, 1.0, mesh, mesh,
        x=rows(lambda t: 3 * t**2 - 2 * t**3, lambda t: 6 * t - 6 * t**2),
        xdot=rows(lambda t: 6 * t - 6 * t**2, lambda t: 6 - 12 * t),
        u=rows(lambda t: 6 - 12 * t), udot=rows(lambda t: -12 + 0 * t),
    )


# ---------------------------------------------------------------------------------------
# closed forms
# ---------------------------------------------------------------------------------------


def test_exact_block_move_has_zero_defect_exact_resimulation_and_J_12():
    ocp, traj = block_move(), exact_block_move()
    m = compute_metrics(traj, ocp)
    assert tuple(m) == METRIC_KEYS
    assert m["defect_max"] <= 1e-13 and m["defect_int"] <= 1e-13
    assert m["resim_err"] <= 1e-11 and m["resim_final_err"] <= 1e-11 and m["resim_message"] == ""
    assert m["cost_dense"] == pytest.approx(12.0, rel=1e-14)  # int_0^1 (6 - 12 t)^2 dt = 12
    assert math.isnan(m["J1_dense"]) and math.isnan(m["J2_dense"])  # block move has neither
    assert math.isnan(m["min_tension_nodes"]) and math.isnan(m["min_tension_dense"])  # no tension controls


def test_wrong_trajectory_defect_matches_hand_computation():
    """x = t^2, v = t, u = 0 under x' = v, v' = u: residual (2t - t, 1 - 0) = (t, 1).

    inf-norm max over [0, 1] = 1; integral of the 2-norm = int_0^1 sqrt(1 + t^2) dt
    = (sqrt 2 + asinh 1) / 2. Re-simulating u = 0 from rest stays at 0, so the
    re-simulation error is max(t^2, t) = 1 and the final error |0 - 1| = 1.
    """
    mesh = np.linspace(0.0, 1.0, 4)
    traj = trajectory_from_functions("wrong", 0.0, 1.0, mesh, mesh, x=rows(lambda t: t**2, lambda t: t),
                                     xdot=rows(lambda t: 2 * t, lambda t: 1 + 0 * t), u=rows(lambda t: 0 * t),
                                     udot=rows(lambda t: 0 * t))
    ocp = block_move()
    dmax, dint = defects(traj, ocp)
    assert dmax == pytest.approx(1.0, abs=1e-15)
    assert dint == pytest.approx((math.sqrt(2.0) + math.asinh(1.0)) / 2, rel=1e-13)
    sim = resimulate(traj, ocp)
    assert sim["resim_err"] == pytest.approx(1.0, abs=1e-12)
    assert sim["resim_final_err"] == pytest.approx(1.0, abs=1e-12)
    assert np.abs(sim["x_sim"]).max() <= 1e-14
    assert dense_cost(traj, ocp) == 0.0


def test_bang_bang_with_a_jump_at_a_mesh_point_resimulates_exactly():
    """Minimum-time block move, tf = 2: u = +1 then -1, switch at t = 1 (a mesh point).

    The integration restarts at mesh points and evaluates each piece's own control, so the
    jump is never stepped over. cost_dense is the Mayer term tf = 2 (no integrand).
    """
    mesh = np.linspace(0.0, 2.0, 5)
    x = rows(lambda t: np.where(t < 1, t**2 / 2, 1 - (2 - t) ** 2 / 2), lambda t: np.where(t < 1, t, 2 - t))
    u = rows(lambda t: np.where(t < 1, 1.0, -1.0))
    traj = trajectory_from_functions("bang", 0.0, 2.0, mesh, mesh, x=x, xdot=lambda t: np.vstack([x(t)[1], u(t)[0]]),
                                     u=u, udot=rows(lambda t: 0 * t))
    ocp = min_time_block_move()
    m = compute_metrics(traj, ocp)
    assert m["cost_dense"] == 2.0
    assert m["defect_max"] <= 1e-15
    assert m["resim_err"] <= 1e-11 and m["resim_final_err"] <= 1e-11


def test_quadrature_is_exact_for_polynomials_and_accurate_for_exponentials():
    mesh = np.linspace(0.0, 2.0, 5)
    t9 = rows(lambda t: t**9)
    traj = trajectory_from_functions("poly", 0.0, 2.0, mesh, mesh, x=t9, xdot=t9, u=t9, udot=rows(lambda t: 9 * t**8))
    ocp = one_control_ocp({"u2": lambda t, x, u, ud, ops: u[0] ** 2, "ud2": lambda t, x, u, ud, ops: ud[0] ** 2,
                           "exp": lambda t, x, u, ud, ops: ops.exp(3 * t)}, tf=2.0)
    got = dense_integrals(traj, ocp)
    assert got["u2"] == pytest.approx(2.0**19 / 19, rel=1e-14)  # int_0^2 t^18
    assert got["ud2"] == pytest.approx(81 * 2.0**17 / 17, rel=1e-14)  # int_0^2 81 t^16
    assert got["exp"] == pytest.approx((math.exp(6.0) - 1) / 3, rel=1e-14)
    tq, wq = quadrature(traj)
    assert wq.sum() == pytest.approx(2.0, rel=1e-15) and np.all((tq > 0) & (tq < 2))


def test_quadrature_grows_with_the_points_of_a_single_high_degree_segment():
    """A single interval holding 40 NLP points (single-segment LGR) gets >= 44 Gauss points:
    u = t^39 squared (degree 78) is integrated exactly, and the dense grid has >= 200 points."""
    pts = np.linspace(0.0, 1.0, 40)
    p = rows(lambda t: t**39)
    traj = trajectory_from_functions("lgr_like", 0.0, 1.0, [0.0, 1.0], pts, x=p, xdot=p, u=p, udot=p)
    ocp = one_control_ocp({"u2": lambda t, x, u, ud, ops: u[0] ** 2})
    assert dense_integrals(traj, ocp)["u2"] == pytest.approx(1.0 / 79, rel=1e-13)
    assert quadrature(traj)[0].size >= 44
    assert dense_grid(traj).size >= 200


def test_dense_grid_has_at_least_50_points_per_mesh_interval():
    traj = exact_block_move(n_mesh=7)
    g = dense_grid(traj)
    counts, _ = np.histogram(g[:-1], bins=traj.mesh)
    assert counts.min() >= DENSE_PER_INTERVAL and g[0] == 0.0 and g[-1] == 1.0


def test_min_tension_between_nodes_is_caught_on_the_dense_grid():
    """u = 10 + 4 (t - 1/2)^2 on one interval with nodes at 0 and 1: 11 at the nodes, 10 at t = 1/2."""
    u = rows(lambda t: 10 + 4 * (t - 0.5) ** 2)
    traj = trajectory_from_functions("dip", 0.0, 1.0, [0.0, 1.0], [0.0, 1.0], x=u, xdot=u, u=u,
                                     udot=rows(lambda t: 8 * (t - 0.5)))
    nodes, dense = min_tensions(traj, one_control_ocp({}, tension=True))
    assert nodes == pytest.approx(11.0, abs=1e-14)
    assert dense == pytest.approx(10.0, abs=1e-12)


def test_failed_integration_is_recorded_not_raised():
    """x' = x^2 from x = 1 blows up at t = 1 < tf = 2: NaN errors and the solver's message."""
    one, zero = rows(lambda t: 1 + 0 * t), rows(lambda t: 0 * t)
    traj = trajectory_from_functions("blow", 0.0, 2.0, [0.0, 1.0, 2.0], [0.0, 1.0, 2.0], x=one, xdot=zero, u=zero,
                                     udot=zero)
    ocp = one_control_ocp({}, dynamics=lambda t, x, u, ops: (x[0] ** 2,), x0=(1.0,), xf=(None,), tf=2.0)
    sim = resimulate(traj, ocp)
    assert math.isnan(sim["resim_err"]) and math.isnan(sim["resim_final_err"])
    assert "solve_ivp failed" in sim["resim_message"]
    m = compute_metrics(traj, ocp)  # the other metrics are still computed
    assert m["defect_max"] == pytest.approx(1.0) and m["resim_message"]


def test_non_finite_controls_are_not_simulated():
    nan = rows(lambda t: np.nan + 0 * t)
    traj = replace(exact_block_move(), u=nan)
    sim = resimulate(traj, block_move())
    assert math.isnan(sim["resim_err"]) and "not finite" in sim["resim_message"]


# ---------------------------------------------------------------------------------------
# real solutions: the metrics read the methods' own interpolants
# ---------------------------------------------------------------------------------------


def _solve(method, ocp, N):
    tr = METHODS[method](ocp, N)
    prep = get_solver("casadi_ipopt").prepare(tr, "tight")
    res = prep.solve()
    assert res.converged
    return tr.trajectory(prep.nlp.unpack(res.w)), res


def test_hermite_simpson_represents_the_block_move_optimum_exactly():
    """Its cubic states and quadratic controls contain the exact solution: the NLP's optimum
    is it, so every metric is at solver precision."""
    ocp = block_move()
    traj, res = _solve("hermite_simpson", ocp, 5)
    m, arrays = compute_metrics(traj, ocp, with_arrays=True)
    assert m["cost_dense"] == pytest.approx(12.0, rel=1e-8) and res.cost == pytest.approx(12.0, rel=1e-8)
    assert m["defect_max"] < 1e-7 and m["resim_final_err"] < 1e-7
    assert arrays["x_dense"].shape == (2, arrays["t_dense"].size) == arrays["x_sim_dense"].shape
    assert list(arrays["state_names"]) == ["x", "v"] and list(arrays["control_names"]) == ["u"]


def test_trapezoid_dense_cost_is_the_exact_integral_of_its_linear_control():
    """Trapezoid's NLP cost is the trapezoid rule of u^2 at the nodes; cost_dense integrates
    the piecewise-linear interpolant exactly: h/3 (u_k^2 + u_k u_{k+1} + u_{k+1}^2) per interval."""
    ocp = block_move()
    traj, res = _solve("trapezoid", ocp, 6)
    u = traj.u_points[0]
    h = np.diff(traj.t_points)
    exact = float(np.sum(h / 3 * (u[:-1] ** 2 + u[:-1] * u[1:] + u[1:] ** 2)))
    m = compute_metrics(traj, ocp)
    assert m["cost_dense"] == pytest.approx(exact, rel=1e-13)
    assert m["defect_max"] > 1e-3  # the quadratic state does not satisfy v' = u between nodes


def test_cdpr_resimulation_uses_the_methods_own_control_interpolant():
    """docs/problem.md, finding 5: separated Hermite-Simpson re-simulated under its quadratic
    control reaches the target closely; under linear node controls it misses by ~1."""
    ocp = make_problem("cdpr", objective="tension")
    traj, _ = _solve("hermite_simpson", ocp, 10)
    m = compute_metrics(traj, ocp)
    assert m["resim_final_err"] < 1e-2
    U, tn = traj.u_points[:, ::2], traj.t_points[::2]  # nodes only (the odd points are midpoints)
    linear = replace(traj, u=lambda s: np.vstack([np.interp(s, tn, U[i]) for i in range(U.shape[0])]))
    assert resimulate(linear, ocp)["resim_final_err"] > 100 * m["resim_final_err"]
    # J1 from the interpolant; min tension at the nodes is the bound F_allow = 10 N
    assert m["J1_dense"] == pytest.approx(m["cost_dense"]) and m["J2_dense"] > 0
    assert m["min_tension_nodes"] == pytest.approx(10.0, abs=1e-6) and m["min_tension_dense"] <= m["min_tension_nodes"]


def test_piece_control_reproduces_the_interpolant_or_falls_back():
    """The re-simulation's per-piece evaluator of u equals traj.u to rounding: exactly for a
    polynomial (degree 39 needs p = 64), to 1e-12 for a smooth function, and a kink inside
    one piece (not representable) falls back to traj.u itself."""
    from methods.run.metrics import PieceControl

    t = np.linspace(0.0, 1.0, 101)
    for fn in (lambda s: s**39, lambda s: np.exp(np.sin(3 * s)), lambda s: np.abs(s - 0.37)):
        u = rows(fn)
        traj = trajectory_from_functions("u", 0.0, 1.0, [0.0, 1.0], [0.0, 1.0], x=u, xdot=u, u=u, udot=u)
        pc = PieceControl(traj, 0.0, 1.0)
        got = np.array([pc(v)[0] for v in t[:-1]])
        np.testing.assert_allclose(got, fn(t[:-1]), rtol=0, atol=1e-12 * max(1.0, np.abs(fn(t)).max()))
    assert pc.coef is None  # the kink


# ---------------------------------------------------------------------------------------
# closed forms for the pieces behind `verified` (each kills a mutation the run left alive)
# ---------------------------------------------------------------------------------------


def _wrong_on_0_2(n_intervals=4):
    """x = t^2, v = t, u = 0 on [0, 2] under the block move's x' = v, v' = u (tf = 2): the
    residual is (t, 1), its integral (t^2/2, t); the states' ranges over the plan (with
    x0 = (0, 0) and the fixed x_f = (1, 0)) are 4 and 2."""
    mesh = np.linspace(0.0, 2.0, n_intervals + 1)
    traj = trajectory_from_functions("wrong", 0.0, 2.0, mesh, mesh, x=rows(lambda t: t**2, lambda t: t),
                                     xdot=rows(lambda t: 2 * t, lambda t: 1 + 0 * t), u=rows(lambda t: 0 * t),
                                     udot=rows(lambda t: 0 * t))
    return traj, replace(block_move(), tf=2.0)


def test_bolza_dense_cost_in_closed_form():
    """L = t + x + u u' with x = t^2, u = t (u' = 1) on [0, 2]: int (t + t^2 + t) dt = 4 + 8/3;
    M = tf x(tf) + 1 = 9. Every argument of L and M enters, and the Mayer term adds to the integral."""
    ocp = OCP(name="bolza", state_names=("x",), control_names=("u",), dynamics=lambda t, x, u, ops: (u[0],),
              x0=(0.0,), xf=(None,), tf=2.0, lagrange=lambda t, x, u, ud, ops: t + x[0] + u[0] * ud[0],
              mayer=lambda tf, xf, ops: tf * xf[0] + 1.0)
    mesh = np.linspace(0.0, 2.0, 3)
    traj = trajectory_from_functions("poly", 0.0, 2.0, mesh, mesh, x=rows(lambda t: t**2), xdot=rows(lambda t: 2 * t),
                                     u=rows(lambda t: t), udot=rows(lambda t: 1 + 0 * t))
    assert dense_cost(traj, ocp) == pytest.approx(4.0 + 8.0 / 3.0 + 9.0, rel=1e-13)


def test_relative_errors_are_per_state_over_each_states_range():
    """Re-simulating u = 0 from rest stays at 0: errors (4, 2) over ranges (4, 2) = (1, 1); the
    integral-form defect's maxima (2, 2) over the same ranges = (0.5, 1)."""
    traj, ocp = _wrong_on_0_2()
    assert np.allclose(state_scales(traj, ocp), [4.0, 2.0], rtol=1e-14)
    t = dense_grid(traj)
    rel = relative_errors(traj, ocp, t, resimulate(traj, ocp, t)["x_sim"])
    assert rel["resim_rel_err"] == pytest.approx([1.0, 1.0], abs=1e-11)
    assert rel["defect_rel_err"] == pytest.approx([0.5, 1.0], rel=1e-9)  # Simpson on a quadratic: exact
    assert np.asarray(integral_residual(traj, ocp, t)).shape == (2, t.size)
    m = compute_metrics(traj, ocp)
    assert m["resim_rel_err"] == pytest.approx(1.0, abs=1e-11) and m["defect_rel_err"] == pytest.approx(1.0, rel=1e-9)


def test_local_resimulation_adds_each_intervals_error_from_the_plans_own_start():
    """Restarted at each mesh point a from (a^2, a) under u = 0: x_sim = a^2 + a (t - a), v_sim = a,
    so the errors at an interval's end b are (b - a) b and b - a. Four intervals of 0.5 on
    [0, 2]: x 0.5 (0.5 + 1 + 1.5 + 2) = 2.5, v 4 x 0.5 = 2; over the ranges (4, 2): (0.625, 1)."""
    traj, ocp = _wrong_on_0_2()
    local = local_resim_errors(traj, ocp, dense_grid(traj))
    assert local == pytest.approx([0.625, 1.0], rel=1e-9)
    m = compute_metrics(traj, ocp)  # resim_rel_err 1 > verify_tol: the local one is computed
    assert m["resim_local_rel_err"] == pytest.approx(1.0, rel=1e-9)


def test_the_local_resimulation_is_skipped_below_the_verify_tolerance():
    m = compute_metrics(exact_block_move(), block_move())
    assert m["resim_rel_err"] <= 1e-11 and math.isnan(m["resim_local_rel_err"])


def test_worst_is_nan_when_any_state_is_unmeasured():
    assert _worst(np.array([0.5, 2.0])) == 2.0
    assert math.isnan(_worst(np.array([0.5, np.nan]))) and math.isnan(_worst(np.array([])))


def test_with_arrays_gives_the_trajectory_the_figures_read():
    traj, ocp = exact_block_move(), block_move()
    m, arrays = compute_metrics(traj, ocp, with_arrays=True)
    for key in ("t_points", "x_points", "u_points", "mesh"):
        assert np.array_equal(arrays[key], np.asarray(getattr(traj, key), float)), key
    t = arrays["t_dense"]
    assert np.array_equal(t, dense_grid(traj))
    for key, fn in (("x_dense", traj.x), ("xdot_dense", traj.xdot), ("u_dense", traj.u), ("udot_dense", traj.udot)):
        assert np.array_equal(arrays[key], fn(t)), key
    assert np.abs(arrays["x_sim_dense"] - arrays["x_dense"]).max() <= 1e-11
    assert list(arrays["state_names"]) == list(ocp.state_names)
    assert list(arrays["control_names"]) == list(ocp.control_names)


def _exponential():
    """x' = x from x(0) = 1 on [0, 2], the plan x = e^t exactly (three mesh intervals)."""
    ocp = OCP(name="exp", state_names=("x",), control_names=("u",), dynamics=lambda t, x, u, ops: (x[0],),
              x0=(1.0,), xf=(None,), tf=2.0, lagrange=lambda t, x, u, ud, ops: u[0] ** 2)
    mesh = np.linspace(0.0, 2.0, 4)
    traj = trajectory_from_functions("exp", 0.0, 2.0, mesh, mesh, x=rows(np.exp), xdot=rows(np.exp),
                                     u=rows(lambda t: 0 * t), udot=rows(lambda t: 0 * t))
    return traj, ocp


def test_resimulation_is_accurate_beyond_polynomials():
    """DOP853 at rtol 1e-10, atol 1e-12 on e^t: the error stays near rtol x e^2 (7e-10), where
    SciPy's default tolerances (rtol 1e-3) would leave about 1e-4."""
    traj, ocp = _exponential()
    sim = resimulate(traj, ocp)
    assert sim["resim_message"] == "" and sim["resim_err"] <= 5e-9
    assert np.all(np.isfinite(sim["x_sim"]))


def test_resimulation_counts_its_work_and_stops_exactly_at_the_bound(monkeypatch):
    from methods.run import metrics

    traj, ocp = _exponential()
    evals = resimulate(traj, ocp)["resim_evals"]
    assert evals > 0
    monkeypatch.setattr(metrics, "RESIM_MAX_EVALS", evals)  # exactly enough: it completes
    done = resimulate(traj, ocp)
    assert done["resim_message"] == "" and done["resim_evals"] == evals
    monkeypatch.setattr(metrics, "RESIM_MAX_EVALS", evals - 1)  # one short: cut, and says where
    cut = resimulate(traj, ocp)
    assert cut["resim_evals"] == evals - 1 and math.isnan(cut["resim_err"])
    assert cut["resim_message"].startswith(f"cut short: the re-simulation reached its bound of {evals - 1} evaluations")
    assert cut["resim_message"].endswith("(of [0, 2])")
