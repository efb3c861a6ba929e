"""The command line and the runner: bad input is one sentence and exit 2; every run is a record.

Usage errors run ``python -m methods`` in a subprocess (exit code, the sentence names the
choices, no traceback). Failure modes (exception, crash, timeout) patch the CasADi back
end in this process and call ``run_cell``, whose forked child inherits the patch.
"""

from __future__ import annotations

import faulthandler
import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from methods import cli
from methods.backends import SOLVERS, casadi_ipopt
from methods.run.record import ARRAY_FIELDS, RECORD_FIELDS, read_arrays, read_record
from methods.run.runner import run_cell
from methods.transcriptions import METHODS
from methods.transcriptions.trapezoid import Trapezoid

ROOT = Path(__file__).resolve().parent.parent
CDPR10 = ["--problem", "cdpr", "--objective", "tension", "--method", "hermite_simpson", "--solver", "casadi_ipopt",
          "--nodes", "10"]
SMALL = {"problem": "block_move", "method": "trapezoid", "solver": "casadi_ipopt", "N": 5, "repeats": 1,
         "timeout": 120}


def run_cli(*args, cwd=None, timeout=300):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    return subprocess.run([sys.executable, "-m", "methods", *args], capture_output=True, text=True, env=env,
                          cwd=cwd or ROOT, timeout=timeout)


# ---------------------------------------------------------------------------------------
# bad input: exit 2, one sentence naming the choices, no traceback
# ---------------------------------------------------------------------------------------

BASE = ["solve", "--method", "trapezoid", "--solver", "casadi_ipopt"]


@pytest.mark.parametrize(
    "args, words",
    [
        (["solve", "--method", "rk4", "--solver", "casadi_ipopt", "--nodes", "5"],
         ["--method", "rk4", *METHODS]),
        (["solve", "--method", "trapezoid", "--solver", "snopt", "--nodes", "5"],
         ["--solver", "snopt", *SOLVERS]),
        (BASE + ["--nodes", "5", "--objective", "J3"], ["--objective", "J3", "tension", "tension_rate_reg"]),
        (BASE + ["--nodes", "5", "--problem", "moon"], ["--problem", "moon", "cdpr", "block_move"]),
        (BASE + ["--nodes", "5", "--tolerances", "loose"], ["--tolerances", "loose", "tight", "paper"]),
        (BASE + ["--nodes", "5", "--cable-sign", "up"], ["--cable-sign", "up", "paper", "physical"]),
        (BASE + ["--nodes", "1"], ["trapezoid", "--nodes >= 2", "got 1"]),
        (BASE + ["--nodes", "ten"], ["--nodes", "integer", "ten"]),
        (BASE, ["required", "--nodes"]),
        (BASE + ["--nodes", "5", "--params", "no/such/file.yaml"], ["cannot read parameter file", "no/such/file.yaml"]),
        (BASE + ["--nodes", "5", "--Fz-min", "3000"], ["Fz_min", "above", "Fz_max"]),
        (BASE + ["--nodes", "5", "--T-max", "5"], ["F_allow", "above", "T_max"]),
        (BASE + ["--nodes", "5", "--repeats", "0"], ["--repeats", ">= 1"]),
        (BASE + ["--nodes", "5", "--timeout", "-1"], ["--timeout", "positive"]),
        (["solve", "--problem", "block_move", "--method", "trapezoid", "--solver", "casadi_ipopt", "--nodes", "5",
          "--T-max", "600"], ["--T-max", "only", "cdpr"]),
    ],
)
def test_bad_input_is_one_sentence_and_exit_2(args, words, tmp_path):
    proc = run_cli(*args, "--out", str(tmp_path / "run.json"), cwd=tmp_path)
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    lines = [ln for ln in proc.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, proc.stderr
    for w in words:
        assert w in lines[0], (w, lines[0])
    assert not (tmp_path / "run.json").exists()


def test_bad_params_yaml_is_a_usage_error(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("ocp: [unclosed\n")
    unknown = tmp_path / "unknown.yaml"
    unknown.write_text("ocp: {T_maximum: 3}\n")
    for path, word in ((bad, "not valid YAML"), (unknown, "T_maximum")):
        proc = run_cli(*BASE, "--nodes", "5", "--params", str(path), cwd=tmp_path)
        assert proc.returncode == 2 and word in proc.stderr and "Traceback" not in proc.stderr


def test_help_documents_every_option():
    top = run_cli("--help")
    assert top.returncode == 0 and "solve" in top.stdout and "diff" in top.stdout
    sp = run_cli("solve", "--help")
    assert sp.returncode == 0
    for opt in ("--problem", "--objective", "--method", "--solver", "--nodes", "--cable-sign", "--kinematics",
                "--tolerances", "--repeats", "--timeout", "--max-nodes", "--params", "--T-max", "--Fz-min",
                "--Fz-max", "--inertia", "--segments", "--degree", "--option", "--out", *METHODS):
        assert opt in sp.stdout, opt


def test_diff_subcommand_dispatches_and_reports_a_missing_module(monkeypatch, capsys):
    if (ROOT / "methods" / "sweep" / "diff.py").exists():
        proc = run_cli("diff", "--help")
        assert proc.returncode == 0 and "reference" in proc.stdout
    monkeypatch.setitem(sys.modules, "methods.sweep.diff", None)  # import now fails as if the file were missing
    assert cli.main(["diff", "a.csv", "b.csv"]) == 2
    err = capsys.readouterr().err
    assert "diff" in err and "missing" in err and len(err.strip().splitlines()) == 1


# ---------------------------------------------------------------------------------------
# real runs through the command line
# ---------------------------------------------------------------------------------------


def test_a_real_solve_writes_the_record_and_the_trajectories(tmp_path):
    out = tmp_path / "cell" / "run.json"
    t0 = time.perf_counter()
    proc = run_cli("solve", *CDPR10, "--repeats", "2", "--out", str(out))
    wall = time.perf_counter() - t0
    assert proc.returncode == 0, proc.stderr
    summary = proc.stdout.strip().splitlines()
    assert len(summary) == 1 and summary[0].startswith("hermite_simpson/casadi_ipopt N=10: status Solve_Succeeded")
    raw = json.loads(out.read_text())
    assert list(raw) == list(RECORD_FIELDS)
    r = read_record(out)
    assert r["success"] is True and r["error"] == "" and r["repeats"] == 2
    # a regression reference, not an oracle: the same cell's cost in the diff baseline
    # (results/reference/runs_ci.csv), to the diff's own cost tolerance (rtol 1e-5,
    # workflow/config/diff_tolerances.yaml); the paper reports 399 for it (docs/problem.md, finding 4)
    import pandas as pd

    ref = pd.read_csv(ROOT / "results" / "reference" / "runs_ci.csv")
    row = ref[(ref.problem == "cdpr") & (ref.method == "hermite_simpson") & (ref.solver == "casadi_ipopt") & (ref.objective == "tension")
              & (ref.N == 10) & (ref.cable_sign == "paper") & ref.variant.isna()]
    assert len(row) == 1 and r["cost"] == pytest.approx(float(row.cost.iloc[0]), rel=1e-5)
    assert (r["cable_sign"], r["kinematics"], r["tolerances"], r["T_max"], r["Fz_min"], r["Fz_max"], r["I"]) == (
        "paper", "paper", "tight", 500.0, 0.0, 2000.0, 1.0)
    # node states and controls, midpoint controls and midpoint states
    assert r["n_var"] == 10 * 10 + 9 * 4 + 9 * 6 and r["iterations"] > 0
    assert 0 < r["t_solve_min_s"] <= r["t_solve_s"] <= r["t_solve_max_s"] < wall
    assert r["max_violation"] <= 1e-6
    for k in ("cost_dense", "J1_dense", "J2_dense", "defect_max", "defect_int", "resim_err", "resim_final_err",
              "min_tension_nodes", "min_tension_dense"):
        assert math.isfinite(r[k]), k
    assert r["provenance"]["threads"]["OMP_NUM_THREADS"] is not None
    arr = read_arrays(out.with_suffix(".npz"))
    assert set(ARRAY_FIELDS) <= set(arr)
    assert arr["x_points"].shape == (6, 19) and arr["u_points"].shape == (4, 19)  # 10 nodes + 9 midpoints
    assert arr["x_dense"].shape == (6, arr["t_dense"].size) and arr["udot_dense"].shape == (4, arr["t_dense"].size)
    assert list(arr["control_names"]) == ["T1", "T2", "T3", "Fz"]


def test_max_nodes_writes_not_attempted_without_solving(tmp_path):
    out = tmp_path / "run.json"
    proc = run_cli("solve", *CDPR10, "--max-nodes", "5", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    r = read_record(out)
    assert r["status"] == "not_attempted" and r["success"] is False and r["n_var"] is None
    assert math.isnan(r["cost"]) and "node cap" in r["diagnostics"]["note"]
    assert read_arrays(out.with_suffix(".npz"))["t_dense"].size == 0


def test_forced_timeout_writes_a_timeout_record(tmp_path):
    out = tmp_path / "run.json"
    proc = run_cli("solve", *CDPR10, "--timeout", "0.01", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    r = read_record(out)
    assert r["status"] == "timeout" and r["success"] is False and r["error"].startswith("exceeded 0.01 s")
    assert "status timeout" in proc.stdout


# ---------------------------------------------------------------------------------------
# failure modes, in process (the forked child inherits the patches)
# ---------------------------------------------------------------------------------------


def test_an_exception_in_the_solve_is_an_error_record(monkeypatch):
    def boom(self):
        raise RuntimeError("solver exploded\nsecond line")

    monkeypatch.setattr(casadi_ipopt.CasadiPrepared, "solve", boom)
    r, arrays = run_cell(SMALL)
    assert arrays is None
    assert r["status"] == "error" and r["success"] is False
    assert r["error"].startswith("solve: ") and "in boom" in r["error"] and r["error"].endswith(
        "RuntimeError: solver exploded")
    assert r["n_var"] == 15 and r["t_build_s"] > 0  # measured before the failure: kept
    assert "Traceback" in r["diagnostics"]["traceback"]
    assert list(r) == list(RECORD_FIELDS)


def test_an_exception_in_the_build_is_an_error_record(monkeypatch):
    def boom(self, transcription, tolerances="tight"):
        raise ValueError("cannot build")

    monkeypatch.setattr(casadi_ipopt.CasadiIpopt, "prepare", boom)
    r, _ = run_cell(SMALL)
    assert r["status"] == "error" and r["error"].startswith("build: ") and "ValueError: cannot build" in r["error"]


def test_an_exception_in_the_metrics_keeps_the_solve(monkeypatch):
    def boom(self, values):
        raise NotImplementedError("no interpolant")

    monkeypatch.setattr(Trapezoid, "trajectory", boom)
    r, _ = run_cell(SMALL)
    assert r["status"] == "error" and r["error"].startswith("metrics: ")
    assert r["diagnostics"]["solver_status"] == "Solve_Succeeded" and r["cost"] == pytest.approx(256 / 17)


def test_a_crash_of_the_solver_is_an_error_record_with_the_exit_code(monkeypatch):
    def segfault(self):
        faulthandler.disable()  # pytest's handler would print the child's stack
        os.kill(os.getpid(), signal.SIGSEGV)

    monkeypatch.setattr(casadi_ipopt.CasadiPrepared, "solve", segfault)
    r, _ = run_cell(SMALL)
    assert r["status"] == "error" and "exit code -11 (SIGSEGV)" in r["error"] and r["error"].startswith("solve: ")
    assert r["diagnostics"]["exit_code"] == -11 and r["n_var"] == 15


def test_a_slow_solve_is_killed_at_the_timeout(monkeypatch):
    def slow(self):
        time.sleep(60)

    monkeypatch.setattr(casadi_ipopt.CasadiPrepared, "solve", slow)
    t0 = time.perf_counter()
    r, _ = run_cell({**SMALL, "timeout": 1.0})
    assert time.perf_counter() - t0 < 20
    assert r["status"] == "timeout" and r["error"] == "exceeded 1 s (during solve)" and r["n_var"] == 15


def test_cli_exits_0_and_writes_the_error_record(monkeypatch, tmp_path, capsys):
    monkeypatch.setattr(casadi_ipopt.CasadiPrepared, "solve", lambda self: 1 / 0)
    out = tmp_path / "run.json"
    code = cli.main(["solve", "--problem", "block_move", "--method", "trapezoid", "--solver", "casadi_ipopt",
                     "--nodes", "5", "--repeats", "1", "--out", str(out)])
    assert code == 0
    assert "status error" in capsys.readouterr().out
    r = read_record(out)
    assert r["status"] == "error" and "ZeroDivisionError" in r["error"]
    assert out.with_suffix(".npz").exists()


def test_run_cell_accepts_the_sweep_cell_keys():
    """methods.sweep.cells cells use N; the record's keys are the sweep's keys."""
    r, arrays = run_cell({"problem": "cdpr", "objective": "tension_rate_reg", "method": "trapezoid",
                          "solver": "casadi_ipopt", "cable_sign": "physical", "tolerances": "paper", "N": 10,
                          "repeats": 1})
    assert (r["problem"], r["objective"], r["method"], r["solver"], r["cable_sign"], r["tolerances"], r["N"]) == (
        "cdpr", "tension_rate_reg", "trapezoid", "casadi_ipopt", "physical", "paper", 10)
    assert r["status"] not in ("error", "timeout") and arrays is not None
    # cost_dense is J2 + eps J1 of the interpolant: equal to the NLP's trapezoid cost up to
    # the J1 part (trapezoid's u'^2 quadrature is exact; its u^2 quadrature is not)
    eps = r["parameters"]["ocp"]["epsilon"]
    assert r["cost_dense"] == pytest.approx(r["J2_dense"] + eps * r["J1_dense"], rel=1e-12)
    assert np.isfinite(arrays["x_sim_dense"]).all()


@pytest.fixture
def solve_calls(monkeypatch):
    """The list that gains one entry per ``CasadiPrepared.solve`` call (the solve itself runs)."""
    calls = []
    real = casadi_ipopt.CasadiPrepared.solve

    def counted(self):
        calls.append(1)
        return real(self)

    monkeypatch.setattr(casadi_ipopt.CasadiPrepared, "solve", counted)
    return calls


def test_repeat_budget_limits_the_timed_solves(solve_calls):
    """With a budget smaller than one solve, the warm-up is the one measurement (one solve in
    all, ``diagnostics.warmup`` false); without one, a warm-up and all R."""
    calls = solve_calls
    r, _ = run_cell({**SMALL, "repeats": 4, "repeat_budget": 1e-9}, isolate=False)
    assert r["repeats"] == 1 and len(calls) == 1 and r["diagnostics"]["warmup"] is False
    assert r["diagnostics"]["repeats_requested"] == 4 and len(r["diagnostics"]["t_solve_all_s"]) == 1
    assert r["t_solve_s"] == r["diagnostics"]["t_warmup_s"]
    calls.clear()
    r, _ = run_cell({**SMALL, "repeats": 4}, isolate=False)
    assert r["repeats"] == 4 and len(calls) == 5 and r["diagnostics"]["warmup"] is True


def test_adaptive_final_mesh_solve_is_the_warm_up(solve_calls):
    """An adaptive cell's timed repeats follow the refinement loop's solve of its final mesh
    with no extra warm-up: solves = mesh iterations + repeats."""
    calls = solve_calls
    r, _ = run_cell({**SMALL, "method": "hermite_simpson_adaptive", "repeats": 2}, isolate=False)
    assert r["status"] == "Solve_Succeeded" and r["repeats"] == 2
    assert len(calls) == r["mesh_iterations"] + 2 and r["diagnostics"]["warmup"] is True
    # a budget below the final-mesh solve: that solve is the one measurement, nothing re-solved
    calls.clear()
    r, _ = run_cell({**SMALL, "method": "hermite_simpson_adaptive", "repeats": 2, "repeat_budget": 1e-9}, isolate=False)
    assert r["status"] == "Solve_Succeeded" and r["repeats"] == 1 and r["diagnostics"]["warmup"] is False
    assert len(calls) == r["mesh_iterations"]
    assert r["t_solve_s"] == r["diagnostics"]["mesh_history"][-1]["t_solve_s"]


def test_bad_repeat_budget_exits_2():
    proc = run_cli("solve", *CDPR10, "--repeat-budget", "0")
    assert proc.returncode == 2 and "--repeat-budget must be a positive number" in proc.stderr
