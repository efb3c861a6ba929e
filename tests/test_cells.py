"""The sweep's cell planning in-process (methods/sweep/cells.py): the command each cell is
solved by, the node caps, the timing of a cell and the config validation's every branch.

These run in this process (no Snakemake, no CLI subprocess), so a mutation tool that mutates
the package in memory (scripts/mutation.sh) sees them fail; the end-to-end checks of the same
paths, through Snakemake and the CLI, are in test_batch.py, test_workflow.py and
test_reliability.py."""

import copy
import math
from pathlib import Path

import pytest
import yaml

from methods.cli import build_parser, spec_from_args
from methods.problems.cdpr.parameters import ConfigError
from methods.sweep.cells import (MAX_LIMIT_S, _setting_name as variant_name, batches as _pack, cell_cost, cell_path,
                                 cell_timing, cells, check_config,
                                 check_node_caps, has_parameter, node_cap, sensitivity_cells, sensitivity_plan,
                                 solve_argv, solve_arguments)

ROOT = Path(__file__).resolve().parent.parent
CI = yaml.safe_load((ROOT / "workflow" / "config" / "ci.yaml").read_text())
FULL = yaml.safe_load((ROOT / "workflow" / "config" / "config.yaml").read_text())


def _parsed(argv: list[str]) -> dict:
    return spec_from_args(build_parser().parse_args(["solve", *argv]))


# --- the command of a cell ------------------------------------------------------------------
@pytest.mark.parametrize("pick", [
    lambda c: c["N"] == 10 and c["solver"] == "scipy_slsqp" and c["method"] == "lgr" and c["cable_sign"] == "physical",
    lambda c: c["N"] == 320 and c["method"] == "bspline" and c["solver"] == "pyomo_ipopt",
    lambda c: c["method"] == "lgr_adaptive" and c["tolerances"] == "paper",
    lambda c: c.get("variant") == "real" and c["objective"] == "tension_rate",
])
def test_solve_argv_parses_back_to_its_cell(pick):
    """Every field of the cell, its node cap, repeats, repeat budget and time limit arrive in
    the CLI's spec under their own names: the argv is the cell's, flag by flag."""
    cell = next(c for c in cells(FULL) if pick(c))
    spec = _parsed(solve_argv(FULL, cell, "out/x.json"))
    assert (spec["problem"], spec["objective"], spec["method"], spec["solver"], spec["nodes"], spec["cable_sign"],
            spec["tolerances"]) == (cell["problem"], cell["objective"], cell["method"], cell["solver"], cell["N"],
                                     cell["cable_sign"], cell["tolerances"])
    assert spec["max_nodes"] == node_cap(FULL, cell["method"], cell["solver"], cell["problem"])
    repeats, budget = cell_timing(FULL, cell)
    assert (spec["repeats"], spec["repeat_budget"]) == (repeats, budget)
    assert spec["timeout"] == FULL["timeout_s"]
    assert (spec["variant"] or "") == (cell.get("variant") or "")


def test_solve_argv_without_a_budget_or_timeout_uses_the_defaults():
    cfg = {k: v for k, v in CI.items() if k not in ("repeat_budget_s", "timeout_s")}
    cell = cells(cfg)[0]
    argv = solve_argv(cfg, cell, "o.json")
    assert "--repeat-budget" not in argv and argv[argv.index("--timeout") + 1] == "600"
    assert argv[-2:] == ["--out", "o.json"]


# --- node caps --------------------------------------------------------------------------------
def test_node_cap_is_the_smallest_of_solver_method_and_problem_caps():
    cfg = {"node_caps": {"casadi_ipopt": 320, "lgr": 80, "glider": {"casadi_ipopt": 40, "bspline": 20}}}
    assert node_cap(cfg, "trapezoid", "casadi_ipopt") == 320
    assert node_cap(cfg, "lgr", "casadi_ipopt") == 80
    assert node_cap(cfg, "trapezoid", "casadi_ipopt", "glider") == 40  # the problem's solver cap
    assert node_cap(cfg, "bspline", "pyomo_ipopt", "glider") == 20  # the problem's method cap
    assert node_cap(cfg, "bspline", "pyomo_ipopt", "cdpr") == node_cap(cfg, "bspline", "pyomo_ipopt") == 10**9
    assert node_cap({}, "lgr", "casadi_ipopt") == 10**9


@pytest.mark.parametrize("caps, words", [
    ([1, 2], ["node_caps", "mapping"]),
    ({"casadi_ipopt": 1}, ["node_caps.casadi_ipopt", ">= 2", "1"]),
    ({"casadi_ipopt": True}, ["node_caps.casadi_ipopt", ">= 2"]),
    ({"casadi_ipopt": 2.5}, ["node_caps.casadi_ipopt", ">= 2"]),
    ({"rk4": 10}, ["rk4"]),
    ({"cdpr": {"rk4": 10}}, ["node_caps.cdpr.rk4", "unknown solver or method", "casadi_ipopt"]),
    ({"cdpr": {"lgr": -1}}, ["node_caps.cdpr.lgr", ">= 0", "-1"]),
    ({"cdpr": {"lgr": False}}, ["node_caps.cdpr.lgr", ">= 0"]),
    ({"cdpr": {"casadi_ipopt": 1.5}}, ["node_caps.cdpr.casadi_ipopt", ">= 0"]),
])
def test_bad_node_caps_are_named(caps, words):
    with pytest.raises(ConfigError) as err:
        check_node_caps(caps)
    for w in words:
        assert w in str(err.value)


def test_node_caps_boundaries_and_later_entries_are_checked():
    check_node_caps({"casadi_ipopt": 2, "cdpr": {"lgr": 0, "scipy_slsqp": 1}, "lgr": 80})
    # an entry after a valid problem block is still checked (the loop goes on past it)
    with pytest.raises(ConfigError, match="node_caps.lgr"):
        check_node_caps({"cdpr": {"lgr": 10}, "lgr": 1})
    with pytest.raises(ConfigError, match="sub.casadi_ipopt"):
        check_node_caps({"casadi_ipopt": 0}, where="sub")


# --- the timing of a cell -------------------------------------------------------------------
def test_cell_timing_defaults_and_the_most_demanding_sweep():
    axes = {k: v for k, v in CI["sweeps"]["ci"].items() if k not in ("repeats", "repeat_budget_s", "variant")}
    bare = {"sweeps": {"a": axes}}
    cell = cells(bare)[0]
    assert cell_timing(bare, cell) == (1, None)  # no top-level repeats or budget: one, unlimited
    two = copy.deepcopy(bare)
    two.update(repeats=5, repeat_budget_s=5)
    two["sweeps"]["b"] = {**two["sweeps"]["a"], "repeats": 2, "repeat_budget_s": 1}
    assert cell_timing(two, cell) == (5, 5.0)  # sweep a takes the top level's: the larger wins
    two["sweeps"]["a"].update(repeats=3, repeat_budget_s=0.5)
    assert cell_timing(two, cell) == (3, 1.0)
    other = {**cell, "problem": "glider"}
    assert cell_timing(two, other) == (5, 5)  # no sweep holds it (another problem): the top level's
    two["sweeps"]["b"]["problems"] = ["cdpr", "glider"]
    assert cell_timing(two, other) == (2, 1.0)  # only sweep b holds it
    del two["sweeps"]["b"]["problems"]
    unlimited = copy.deepcopy(two)
    del unlimited["sweeps"]["b"]["repeat_budget_s"]
    del unlimited["repeat_budget_s"]
    assert cell_timing(unlimited, cell) == (3, None)  # one sweep without a budget: none


def test_sensitivity_timing_applies_only_to_its_own_cells():
    sens = [c for c in sensitivity_cells(FULL) if str(c.get("variant", "")).startswith("sens-")]
    assert sens, "the full config has sensitivity cells"
    assert cell_timing(FULL, sens[0]) == (FULL["sensitivity"]["repeats"], FULL["sensitivity"]["repeat_budget_s"])
    no_keys = copy.deepcopy(FULL)
    for k in ("repeats", "repeat_budget_s"):
        no_keys["sensitivity"].pop(k, None)
    assert cell_timing(no_keys, sens[0]) == (FULL["repeats"], FULL["repeat_budget_s"])


# --- the config validation, key by key ------------------------------------------------------
def _with(**top):
    cfg = copy.deepcopy(CI)
    cfg.update(top)
    return cfg


@pytest.mark.parametrize("top, words", [
    ({"repeats": 0}, ["'repeats'", "positive integer", "0"]),
    ({"repeats": True}, ["'repeats'", "positive integer"]),
    ({"repeats": 2.0}, ["'repeats'", "positive integer"]),
    ({"timeout_s": 0}, ["'timeout_s'", "positive number of seconds"]),
    ({"timeout_s": float("nan")}, ["'timeout_s'"]),
    ({"timeout_s": True}, ["'timeout_s'"]),
    ({"timeout_s": "10"}, ["'timeout_s'"]),
    ({"timeout_s": MAX_LIMIT_S * 2}, ["'timeout_s'", f"{MAX_LIMIT_S:g}"]),
    ({"repeat_budget_s": -1}, ["'repeat_budget_s'", "positive number of seconds"]),
    ({"batch_by": "cell"}, ["'batch_by'", "solver", "'cell'"]),
    ({"batch_s": -1}, ["'batch_s'", "3600", "-1"]),
    ({"batch_s": 3601}, ["'batch_s'", "3600"]),
    ({"batch_s": True}, ["'batch_s'"]),
    ({"results": "/tmp/elsewhere"}, ["'results'", "outside the working directory"]),
    ({"results": "results/../../up"}, ["'results'", "outside"]),
    ({"results": ""}, ["'results'", "non-empty"]),
    ({"sweeps": {}}, ["'sweeps'", "non-empty mapping"]),
    ({"sweeps": ["ci"]}, ["'sweeps'", "non-empty mapping"]),
    ({"params": [1]}, ["'params'", "mapping of parameter overrides"]),
    ({"params": {"nosuch": 1.0}}, ["nosuch"]),
    ({"problem": "nosuchmod:factory"}, ["'problem'", "nosuchmod"]),
    ({"node_caps": {"nosuchmod:f": {"lgr": 10}}}, ["node_caps.nosuchmod:f", "nosuchmod"]),
    ({"node_caps": {"casadi_ipopt": 1}}, ["node_caps.casadi_ipopt"]),
])
def test_bad_top_level_values_are_named(top, words):
    with pytest.raises(ConfigError) as err:
        check_config(_with(**top))
    for w in words:
        assert w in str(err.value), (w, str(err.value))


@pytest.mark.parametrize("mutate, words", [
    (lambda s: s.update(variant="nope"), ["sweeps.ci.variant", "nope", "defined: real"]),
    (lambda s: s.update(nodes=[]), ["sweeps.ci.nodes", "non-empty list"]),
    (lambda s: s.update(nodes="10"), ["sweeps.ci.nodes", "non-empty list"]),
    (lambda s: s.update(nodes=[10, True]), ["sweeps.ci.nodes", "N >= 2"]),
    (lambda s: s.update(nodes=[2]), ["sweeps.ci.nodes", "N = 2", "minimum"]),
    (lambda s: s.update(problems=[]), ["sweeps.ci.problems", "non-empty list"]),
    (lambda s: s.update(problems=["nosuchmod:f"]), ["sweeps.ci.problems", "nosuchmod"]),
    (lambda s: s.update(repeat_budget_s=0), ["sweeps.ci.repeat_budget_s", "positive number"]),
    (lambda s: s.update(repeats=True), ["sweeps.ci.repeats", "positive integer"]),
])
def test_bad_sweep_values_are_named(mutate, words):
    cfg = copy.deepcopy(CI)
    mutate(cfg["sweeps"]["ci"])
    with pytest.raises(ConfigError) as err:
        check_config(cfg)
    for w in words:
        assert w in str(err.value), (w, str(err.value))


def test_a_variants_options_are_checked_for_each_method_of_its_sweeps():
    cfg = copy.deepcopy(CI)
    cfg["variants"]["quad"] = {"options": {"quadrature": "nope"}}
    cfg["sweeps"]["ci"].update(variant="quad", methods=["hermite_simpson"])
    with pytest.raises(ConfigError) as err:
        check_config(cfg)
    assert "sweeps.ci" in str(err.value) and "hermite_simpson" in str(err.value) and "rejects the options" in str(err.value)
    cfg["variants"]["quad"]["options"]["quadrature"] = "nodes"
    check_config(cfg)


def test_setting_names_and_parameters_by_name():
    assert variant_name("I", "2") == "sens-I-2" and variant_name("Fz_bounds", "900-1100") == "sens-Fz_bounds-900-1100"
    assert variant_name("stroke", "0.5-1.5 physical sign") == "sens-stroke-0.5-1.5_physical_sign"
    assert has_parameter("I") and has_parameter("T_max") and not has_parameter("nosuch")


def test_a_sweep_that_is_not_a_mapping_is_named():
    cfg = copy.deepcopy(CI)
    cfg["sweeps"]["ci"] = ["trapezoid"]
    with pytest.raises(ConfigError, match=r"'sweeps\.ci' must be a mapping"):
        check_config(cfg)


def test_boundary_values_are_accepted():
    """The limits themselves are valid: one repeat, batch_s 0 and 3600, a limit of exactly
    MAX_LIMIT_S or .inf, and the defaults of absent keys."""
    for top in ({"repeats": 1}, {"batch_s": 0}, {"batch_s": 3600}, {"timeout_s": MAX_LIMIT_S},
                {"timeout_s": math.inf}, {"repeat_budget_s": MAX_LIMIT_S}, {"results": "results/sub"},
                {"results": "/tmp/elsewhere", "allow_results_outside": True}):
        check_config(_with(**top))
    bare = {k: v for k, v in CI.items() if k not in ("repeats", "timeout_s", "repeat_budget_s", "batch_by", "batch_s",
                                                   "results", "node_caps", "params", "problem")}
    check_config(bare)
    assert [c["N"] for c in cells(bare)] == [c["N"] for c in cells(CI)]


# --- the sensitivity plan -------------------------------------------------------------------
def test_sensitivity_plan_entries_follow_the_config_field_by_field():
    """Every entry of the full config's plan against its setting, read from the config here:
    the default first, each setting crossed with objectives x methods x solvers x N (and the
    other signs' N for a setting that does not fix its own sign), its sign, tolerances,
    envelope flag and `default` words, its cell (or the N/A note of a method it does not apply
    to), and the cell's variant carrying exactly the setting's parameter overrides."""
    study = FULL["sensitivity"]
    plan = sensitivity_plan(FULL)
    settings = [{"assumption": "default", "setting": "default"}] + study["settings"]
    others = study.get("other_signs") or {}
    expected = 0
    for i, st in enumerate(settings):
        runs = [(st.get("cable_sign", "paper"), n, "paper") for n in study["nodes"]]
        if i > 0 and "cable_sign" not in st:
            runs += [(o, n, o) for o, ns in others.items() for n in ns]
        got = [e for e in plan if (e["assumption"], e["setting"]) == (st["assumption"], str(st["setting"]))]
        assert len(got) == len(study["objectives"]) * len(study["methods"]) * len(study["solvers"]) * len(runs)
        expected += len(got)
        assert {(e["cable_sign"], e["N"], e["block"]) for e in got} == set(runs)
        assert {(e["objective"], e["method"], e["solver"]) for e in got} == {
            (o, m, s) for o in study["objectives"] for m in study["methods"] for s in study["solvers"]}
        for e in got:
            assert e["tolerances"] == st.get("tolerances", "tight")
            assert e["envelope"] is bool(st.get("envelope", True)) and e["default"] == str(st.get("default", ""))
            only = st.get("methods")
            if only is not None and e["method"] not in only:
                assert e["cell"] is None and e["note"] == f"N/A: applies only to {', '.join(only)}"
                continue
            if any(not has_parameter(r) for r in st.get("requires") or []):
                assert e["cell"] is None and e["note"].startswith("skipped: this version's parameters have no")
                continue
            cell = e["cell"]
            assert e["note"] == "" and cell["problem"] == FULL.get("problem", "cdpr")
            assert (cell["objective"], cell["method"], cell["solver"], cell["N"], cell["cable_sign"],
                    cell["tolerances"]) == (e["objective"], e["method"], e["solver"], e["N"], e["cable_sign"],
                                            e["tolerances"])
            if st.get("params") or st.get("options"):
                name = cell["variant"]
                assert name.startswith("sens-") and name == variant_name(st["assumption"], str(st["setting"]))
                args = solve_arguments(FULL, name)
                for leaf, val in (st.get("params") or {}).items():
                    assert f"--set {leaf}=" in args, (name, leaf, args)
                for key in st.get("options") or {}:
                    assert f"--option {key}=" in args, (name, key, args)
            else:
                assert "variant" not in cell
    assert len(plan) == expected
    assert plan[0]["assumption"] == "default"
    assert sum(e["cell"] is not None for e in plan) == len({tuple(sorted(e["cell"].items())) for e in plan
                                                            if e["cell"] is not None})


def _sens(**change):
    cfg = copy.deepcopy(FULL)
    cfg["sensitivity"].update(change)
    return cfg


@pytest.mark.parametrize("cfg, words", [
    (lambda: {**FULL, "sensitivity": [1]}, ["'sensitivity' must be a mapping"]),
    (lambda: _sens(colour=1), ["sensitivity.colour", "allowed"]),
    (lambda: _sens(repeats=0), ["sensitivity.repeats", "positive integer"]),
    (lambda: _sens(repeats=True), ["sensitivity.repeats", "positive integer"]),
    (lambda: _sens(repeat_budget_s=0), ["sensitivity.repeat_budget_s", "positive number"]),
    (lambda: _sens(repeat_budget_s=-1.0), ["sensitivity.repeat_budget_s", "positive number"]),
    (lambda: _sens(repeat_budget_s=float("nan")), ["sensitivity.repeat_budget_s"]),
    (lambda: _sens(repeat_budget_s=2 * MAX_LIMIT_S), ["sensitivity.repeat_budget_s"]),
    (lambda: _sens(nodes=[10, 2.5]), ["sensitivity.nodes", "N >= 2"]),
    (lambda: _sens(other_signs={"physical": [10, 1]}), ["sensitivity.other_signs.physical", "N >= 2"]),
    (lambda: _sens(other_signs={"physical": [True]}), ["sensitivity.other_signs.physical"]),
    (lambda: _sens(settings=[{"assumption": "quadrature", "setting": "x", "options": {"quadrature": "nope"}}]),
     ["sensitivity.settings[0]", "rejects the options"]),
    (lambda: _sens(methods=[]), ["sensitivity.methods", "non-empty list"]),
    (lambda: _sens(methods=["rk4"]), ["sensitivity.methods", "rk4", "allowed"]),
    (lambda: _sens(nodes=[1]), ["sensitivity.nodes", "N >= 2", "1"]),
    (lambda: _sens(nodes=[10, True]), ["sensitivity.nodes"]),
    (lambda: _sens(settings=[]), ["sensitivity.settings", "non-empty list"]),
    (lambda: _sens(settings=[3]), ["sensitivity.settings[0]", "mapping"]),
    (lambda: _sens(settings=[{"assumption": "I", "setting": "2", "colour": 1}]), ["sensitivity.settings[0].colour"]),
    (lambda: _sens(settings=[{"assumption": "default", "setting": "x"}]), ["sensitivity.settings[0].assumption"]),
    (lambda: _sens(settings=[{"assumption": "I", "setting": ""}]), ["sensitivity.settings[0].setting", "non-empty"]),
    (lambda: _sens(settings=[{"assumption": "I", "setting": "2", "params": {"I": 2.0}},
                             {"assumption": "I", "setting": "2", "params": {"I": 3.0}}]),
     ["sensitivity.settings[1].setting", "unique"]),
    (lambda: _sens(settings=[{"assumption": "cable_sign", "setting": "x", "cable_sign": "up"}]),
     ["sensitivity.settings[0].cable_sign", "physical", "'up'"]),
    (lambda: _sens(settings=[{"assumption": "tolerances", "setting": "x", "tolerances": "loose"}]),
     ["sensitivity.settings[0].tolerances", "'loose'"]),
    (lambda: _sens(settings=[{"assumption": "quadrature", "setting": "x", "methods": "hermite_simpson"}]),
     ["sensitivity.settings[0].methods", "list of methods"]),
    (lambda: _sens(settings=[{"assumption": "I", "setting": "x", "requires": "I_z"}]),
     ["sensitivity.settings[0].requires", "list"]),
    (lambda: _sens(settings=[{"assumption": "I", "setting": "x", "params": {"nosuch": 1.0}}]), ["nosuch"]),
    (lambda: _sens(other_signs={"paper": [10]}), ["sensitivity.other_signs", "'paper'", "physical"]),
    (lambda: _sens(other_signs={"physical": []}), ["sensitivity.other_signs.physical", "N >= 2"]),
    (lambda: _sens(other_signs=[10]), ["sensitivity.other_signs", "map a cable sign"]),
])
def test_bad_sensitivity_configs_are_named(cfg, words):
    with pytest.raises(ConfigError) as err:
        sensitivity_plan(cfg())
    for w in words:
        assert w in str(err.value), (w, str(err.value))


def test_no_sensitivity_study_is_an_empty_plan():
    assert sensitivity_plan({k: v for k, v in FULL.items() if k != "sensitivity"}) == []


# --- record paths and the packing of cells into jobs ------------------------------------------
def test_cell_path_of_a_default_and_a_variant_cell():
    cell = dict(problem="cdpr", objective="tension", method="lgr", solver="casadi_ipopt", cable_sign="paper",
                tolerances="tight", N=10)
    assert cell_path(cell) == "results/runs/cdpr/tension/lgr/casadi_ipopt/paper-tight/N10.json"
    assert cell_path(cell, "out", ".npz") == "out/runs/cdpr/tension/lgr/casadi_ipopt/paper-tight/N10.npz"
    assert cell_path({**cell, "variant": "real"}, "r") == "r/variants/real/runs/cdpr/tension/lgr/casadi_ipopt/paper-tight/N10.json"


@pytest.mark.parametrize("by", ["method", "solver"])
def test_packing_puts_every_cell_in_one_job_of_one_back_end_within_its_estimate(by):
    """Every cell exactly once; one back end (and with `method` one method and N, the default
    apart from the variants) per job, cells above their cap apart; a job's estimated cost
    within the target unless it is one costlier cell; readers keep their cells apart."""
    cfg = {**copy.deepcopy(FULL), "batch_by": by}
    cs = cells(cfg)
    packed = _pack(cfg, cs, 20.0)
    assert sorted(cell_path(c) for b in packed for c in b) == sorted(cell_path(c) for c in cs)
    for b in packed:
        assert len({c["solver"] for c in b}) == 1
        over = {c["N"] > node_cap(cfg, c["method"], c["solver"], c["problem"]) for c in b}
        assert len(over) == 1
        if by == "method" and not over.pop():
            assert len({(c["method"], c["N"], bool(c.get("variant"))) for c in b}) == 1
        costs = [cell_cost(cfg, c) for c in b]
        assert len(b) == 1 or sum(costs) <= 20.0 + 1e-12
    assert len(packed) < len(cs) / 2
    split = _pack(cfg, cs, 20.0, readers=lambda c: ("fig",) if c["N"] == 10 else ())
    assert all(len({c["N"] == 10 for c in b}) == 1 for b in split)
    assert all(len(b) == 1 for b in _pack(cfg, cs[:20], 0.0))


def test_cell_cost_estimates_grow_with_n_and_are_tiny_above_the_cap():
    base = dict(problem="cdpr", objective="tension", method="hermite_simpson", solver="casadi_ipopt",
                cable_sign="paper", tolerances="tight", N=10)
    assert cell_cost(FULL, base) == pytest.approx(0.3)
    assert cell_cost(FULL, {**base, "N": 80}) == pytest.approx(0.3 * 8 ** 1.3)
    assert cell_cost(FULL, {**base, "solver": "pyomo_ipopt"}) == pytest.approx(0.55)
    assert cell_cost(FULL, {**base, "method": "lgr_adaptive"}) == pytest.approx(4 * 0.3)
    assert cell_cost(FULL, {**base, "method": "lgr", "N": 80}) == pytest.approx(0.3 * 8 ** 1.3 * 2)
    assert cell_cost(FULL, {**base, "method": "lgr", "N": 40}) == pytest.approx(0.3 * 4 ** 1.3)
    assert cell_cost(FULL, {**base, "solver": "scipy_slsqp", "N": 20}) == 0.02  # above SLSQP's cap
