"""The sweep: Snakemake config -> validated list of cells (one solve each) and their paths.

Used by the Snakefile (``workflow/rules/common.smk``) and by the tests. The registries
are the source of truth for names, so a new method or solver needs no edit here.
Every check raises ``ConfigError`` with one sentence naming the field and the allowed
values, before any job starts.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import re
import shlex
from pathlib import Path
from typing import Any, Mapping

import yaml

from methods.backends import SOLVERS, TOLERANCES
from methods.problems.cdpr.parameters import CABLE_SIGNS, CDPRParams, ConfigError, load_params, nest_overrides
from methods.problems import OBJECTIVES, PROBLEMS, is_import_path, problem_factory
from methods.run.record import NAME_RULE, VARIANT_NAME
from methods.transcriptions import METHODS

TOP_KEYS = {"problem", "results", "suite", "repeats", "timeout_s", "node_caps", "sweeps", "resources", "params", "paper_artifacts",
            "repeat_budget_s", "allow_results_outside", "batch_s", "batch_by", "variants", "sensitivity", "equal_accuracy",
            "robustness",  # the study of workflow/rules/robustness.smk
            "findings", "quiet_timing",  # findings.md's optional inputs; the quiet timings' options
            "scaling", "peers", "breakdown", "work_precision",  # benchmark options (workflow/rules/benchmarks.smk)
            "multistart"}  # the multistart (workflow/rules/multistart.smk)
# ("suite": the problem suite's sweep, methods/sweep/suite.py and workflow/rules/suite.smk)
#: the largest finite per-cell limit (seconds), as on the command line; .inf means no limit
MAX_LIMIT_S = 1e6
SWEEP_AXES = {
    "methods": tuple(METHODS),
    "solvers": tuple(SOLVERS),
    "objectives": OBJECTIVES,
    "nodes": None,
    "cable_sign": CABLE_SIGNS,
    "tolerances": tuple(TOLERANCES),
}
#: axes a sweep may leave out, and what they then are: a problem of your own has neither an
#: objective nor a cable sign to choose (its record keeps these values as keys); ``problems``
#: (registered names or package.module:factory) defaults to the config's ``problem``
AXIS_DEFAULTS = {"objectives": ["tension"], "cable_sign": ["paper"]}
#: the problem axis of a sweep (optional; checked apart, as it also takes import paths)
PROBLEMS_AXIS = "problems"
#: the key columns of a cell, in table order (``variant``: absent, i.e. '', for the reproduction default)
CELL_KEYS = ("problem", "objective", "method", "solver", "cable_sign", "tolerances", "N", "variant")
#: keys of a variant (config ``variants.<name>``) and of a sensitivity setting
VARIANT_KEYS = ("params", "options")
SETTING_KEYS = ("assumption", "setting", "default", "params", "options", "cable_sign", "tolerances", "methods",
                "requires", "envelope")
SENSITIVITY_KEYS = ("methods", "solvers", "objectives", "nodes", "settings", "other_signs", "repeats",
                    "repeat_budget_s")
#: the assumptions a sensitivity setting may vary (the table's ``assumption`` column)
ASSUMPTIONS = ("default", "cable_sign", "kinematics", "I", "I_z", "Fz_bounds", "T_max", "stroke", "quadrature",
               "tolerances")


def check_name(kind: str, name: Any) -> str:
    """``name`` if it is a valid variant or sweep name (``methods.run.record.VARIANT_NAME``: an
    identifier, never a path component that can climb); ``ConfigError`` otherwise."""
    if not isinstance(name, str) or not re.fullmatch(VARIANT_NAME, name):
        raise ConfigError(f"config '{kind}.{name}': a {kind[:-1]} name is {NAME_RULE}; got {name!r}")
    return name


def _allowed(values) -> str:
    return ", ".join(str(v) for v in values)


def _check_problem(where: str, problem) -> None:
    if problem not in PROBLEMS and not (isinstance(problem, str) and is_import_path(problem)):
        raise ConfigError(f"config '{where}' must be one of {_allowed(PROBLEMS)} or package.module:factory; "
                          f"got {problem!r}")
    if problem not in PROBLEMS:
        try:
            problem_factory(problem)  # imports the module: a name that does not import fails here, not per cell
        except ValueError as exc:
            raise ConfigError(f"config '{where}': {exc}") from None


def check_node_caps(caps, where: str = "node_caps") -> None:
    """Caps by solver or method (an integer >= 2), or by problem (a mapping of solver or method
    to an integer >= 0; 0: not attempted at any N)."""
    if not isinstance(caps, Mapping):
        raise ConfigError(f"config '{where}' must be a mapping of solver, method or problem to caps")
    for name, cap in caps.items():
        if isinstance(cap, Mapping) and name not in SOLVERS and name not in METHODS:
            _check_problem(f"{where}.{name}", name)
            for key, sub in cap.items():
                if key not in SOLVERS and key not in METHODS:
                    raise ConfigError(f"config '{where}.{name}.{key}': unknown solver or method; "
                                      f"allowed: {_allowed([*SOLVERS, *METHODS])}")
                if isinstance(sub, bool) or not isinstance(sub, int) or sub < 0:
                    raise ConfigError(f"config '{where}.{name}.{key}' must be an integer >= 0; got {sub!r}")
            continue
        if name not in SOLVERS and name not in METHODS:
            raise ConfigError(f"config '{where}.{name}': unknown solver or method (or a problem with a mapping "
                              f"of caps); allowed: {_allowed([*SOLVERS, *METHODS])}")
        if isinstance(cap, bool) or not isinstance(cap, int) or cap < 2:
            raise ConfigError(f"config '{where}.{name}' must be an integer >= 2; got {cap!r}")


def check_config(config: Mapping[str, Any]) -> None:
    unknown = set(config) - TOP_KEYS
    if unknown:
        raise ConfigError(f"unknown config key '{sorted(unknown)[0]}'; allowed: {_allowed(sorted(TOP_KEYS))}")
    _check_problem("problem", config.get("problem", "cdpr"))
    val = config.get("repeats", 1)
    if isinstance(val, bool) or not isinstance(val, int) or val < 1:
        raise ConfigError(f"config 'repeats' must be a positive integer; got {val!r}")
    for key in ("timeout_s", "repeat_budget_s"):
        val = config.get(key, 1)
        if isinstance(val, bool) or not isinstance(val, (int, float)) or math.isnan(val) or val <= 0 \
                or (math.isfinite(val) and val > MAX_LIMIT_S):
            raise ConfigError(f"config '{key}' must be a positive number of seconds up to {MAX_LIMIT_S:g}, "
                              f"or .inf for no limit; got {val!r}")
    if config.get("batch_by", "method") not in BATCH_BY:
        raise ConfigError(f"config 'batch_by' must be one of {_allowed(BATCH_BY)}; got {config.get('batch_by')!r}")
    val = config.get("batch_s", 0)
    if isinstance(val, bool) or not isinstance(val, (int, float)) or not 0 <= val <= 3600:
        raise ConfigError(f"config 'batch_s' must be a number of seconds from 0 (one job per cell) to 3600; got {val!r}")
    check_results(config.get("results", "results"), bool(config.get("allow_results_outside", False)))
    check_node_caps(config.get("node_caps", {}) or {})
    sweeps = config.get("sweeps")
    if not isinstance(sweeps, Mapping) or not sweeps:
        raise ConfigError("config 'sweeps' must be a non-empty mapping of sweep name to axes")
    for name, sweep in sweeps.items():
        check_name("sweeps", name)
        if not isinstance(sweep, Mapping):
            raise ConfigError(f"config 'sweeps.{name}' must be a mapping of axes")
        extra = set(sweep) - set(SWEEP_AXES) - {"variant", PROBLEMS_AXIS} - set(TIMING_KEYS)
        if extra:
            raise ConfigError(f"unknown key 'sweeps.{name}.{sorted(extra)[0]}'; "
                              f"allowed: {_allowed([*SWEEP_AXES, PROBLEMS_AXIS, 'variant', *TIMING_KEYS])}")
        _check_timing(f"sweeps.{name}", sweep)
        if PROBLEMS_AXIS in sweep:
            given = sweep[PROBLEMS_AXIS]
            if not isinstance(given, list) or not given:
                raise ConfigError(f"config 'sweeps.{name}.{PROBLEMS_AXIS}' must be a non-empty list")
            for v in given:
                _check_problem(f"sweeps.{name}.{PROBLEMS_AXIS}", v)
        for axis, allowed in SWEEP_AXES.items():
            values = sweep.get(axis, AXIS_DEFAULTS.get(axis))
            where = f"sweeps.{name}.{axis}"
            if not isinstance(values, list) or not values:
                raise ConfigError(f"config '{where}' must be a non-empty list")
            for v in values:
                if axis == "nodes":
                    if isinstance(v, bool) or not isinstance(v, int) or v < 2:
                        raise ConfigError(f"config '{where}' must hold integers N >= 2; got {v!r}")
                elif v not in allowed:
                    raise ConfigError(f"config '{where}' has unknown value {v!r}; allowed: {_allowed(allowed)}")
        for m in sweep["methods"]:
            lo = METHODS[m].min_nodes
            small = [n for n in sweep["nodes"] if n < lo]
            if small:
                raise ConfigError(f"config 'sweeps.{name}.nodes' has N = {small[0]}, below method '{m}''s minimum of {lo}")
    # parameter overrides (bounds, inertia, ...): validated by the parameter object itself
    params = config.get("params") or {}
    if not isinstance(params, Mapping):
        raise ConfigError("config 'params' must be a mapping of parameter overrides")
    load_params(overrides=params)
    table = variants(config)  # validates 'variants' and 'sensitivity'
    for name, sweep in sweeps.items():
        v = sweep.get("variant")
        if v is not None and v not in table:
            raise ConfigError(f"config 'sweeps.{name}.variant' names no variant: {v!r}; defined: "
                              f"{_allowed(sorted(config.get('variants') or {})) or 'none'}")
        for m in sweep["methods"]:
            _check_options(f"sweeps.{name}", m, table.get(v, {}).get("options", {}) if v else {})


#: per-sweep (and sensitivity) overrides of the timed repeats: cells whose timings no artifact reads
#: need not pay for five of them (docs/performance.md, "Reproduction cost")
TIMING_KEYS = ("repeats", "repeat_budget_s")


def _check_timing(where: str, spec: Mapping) -> None:
    val = spec.get("repeats", 1)
    if isinstance(val, bool) or not isinstance(val, int) or val < 1:
        raise ConfigError(f"config '{where}.repeats' must be a positive integer; got {val!r}")
    val = spec.get("repeat_budget_s", 1)
    if isinstance(val, bool) or not isinstance(val, (int, float)) or math.isnan(val) or val <= 0 \
            or (math.isfinite(val) and val > MAX_LIMIT_S):
        raise ConfigError(f"config '{where}.repeat_budget_s' must be a positive number of seconds up to "
                          f"{MAX_LIMIT_S:g}, or .inf; got {val!r}")


def cell_timing(config: Mapping[str, Any], cell: Mapping[str, Any]) -> tuple[int, float | None]:
    """(repeats, repeat budget) of a cell: the config's, unless every sweep (or the sensitivity
    study) that holds the cell sets its own, then the most of theirs (a cell in two sweeps is
    timed as the more demanding one asks)."""
    default = (int(config.get("repeats", 1)), config.get("repeat_budget_s"))
    key = tuple(str(cell.get(k, "")) for k in CELL_KEYS)
    found = []
    for sweep in (config.get("sweeps") or {}).values():
        sw = {**AXIS_DEFAULTS, PROBLEMS_AXIS: [config.get("problem", "cdpr")], **sweep}
        # the sweep's own problems and variant (as ``cells`` makes them), not the cell's
        if str(sw.get("variant") or "") != key[7] or key[0] not in map(str, sw[PROBLEMS_AXIS]):
            continue
        if (key[1] in map(str, sw["objectives"]) and key[2] in map(str, sw["methods"]) and key[3] in map(str, sw["solvers"])
                and key[4] in map(str, sw["cable_sign"]) and key[5] in map(str, sw["tolerances"])
                and key[6] in map(str, sw["nodes"])):
            found.append(sw)
    sens = config.get("sensitivity") or {}
    if not found and sens and any(k in sens for k in TIMING_KEYS) and key in _sensitivity_keys(config):
        found.append(sens)
    if not found:
        return default
    reps = max(int(sw.get("repeats", default[0])) for sw in found)
    budgets = [sw.get("repeat_budget_s", default[1]) for sw in found]
    budget = None if any(b is None for b in budgets) else max(float(b) for b in budgets)
    return reps, budget


def _sensitivity_keys(config: Mapping[str, Any]) -> set:
    return {tuple(str(c.get(k, "")) for k in CELL_KEYS) for c in sensitivity_cells(config)}


def _check_variant(where: str, spec: Any, keys=VARIANT_KEYS) -> dict:
    """A variant's parameter overrides and method options, validated (not yet merged)."""
    if not isinstance(spec, Mapping):
        raise ConfigError(f"config '{where}' must be a mapping with {' and/or '.join(keys)}")
    extra = set(spec) - set(keys)
    if extra:
        raise ConfigError(f"unknown key '{where}.{sorted(extra)[0]}'; allowed: {_allowed(keys)}")
    params = spec.get("params") or {}
    options = spec.get("options") or {}
    for key, val in (("params", params), ("options", options)):
        if not isinstance(val, Mapping):
            raise ConfigError(f"config '{where}.{key}' must be a mapping")
    for k, v in options.items():
        if not isinstance(v, (str, int, float, bool)):
            raise ConfigError(f"config '{where}.options.{k}' must be a single value, got {v!r}")
    return {"params": dict(params), "options": dict(options)}


def _check_options(where: str, method: str, options: Mapping) -> None:
    """Method options are the method's business: construct it once on a small problem."""
    if not options:
        return
    from methods.problems import make_problem

    cls = METHODS[method]
    try:
        cls(make_problem("cdpr", load_params(), "tension"), max(cls.min_nodes, 10), **options)
    except ValueError as exc:
        raise ConfigError(f"config '{where}': method '{method}' rejects the options {dict(options)}: {exc}") from None


def merged_params(config: Mapping[str, Any], variant: Mapping | None = None) -> dict:
    """The parameter overrides of a cell: the config's ``params``, then its variant's, as a tree."""
    tree = nest_overrides(config.get("params") or {})
    for section, sub in nest_overrides((variant or {}).get("params") or {}).items():
        tree.setdefault(section, {}).update(sub)
    return tree


def has_parameter(name: str) -> bool:
    """Does this version's parameter object know ``name`` (e.g. a parameter added later)?"""
    return name in {f.name for f in dataclasses.fields(CDPRParams)}


def _setting_name(assumption: str, setting: str) -> str:
    return "sens-" + re.sub(r"[^A-Za-z0-9_.-]+", "_", f"{assumption}-{setting}")


def sensitivity_plan(config: Mapping[str, Any]) -> list[dict]:
    """The sensitivity study of the config, one entry per (setting, cell).

    Each entry: ``assumption``, ``setting``, ``default`` (the default's value in words),
    ``cell`` (a sweep cell, or None), ``note`` (why there is no cell: a method the
    setting does not apply to, or a parameter this version lacks) and ``envelope`` (False
    for a setting that combines changes, reported beside the one-at-a-time envelope). The
    first setting is always ``default``: the reproduction default; every other setting
    changes one thing. With ``other_signs`` ({sign: [N, ...]}) every setting that does not fix
    its own sign is also run under that sign at those N; ``block`` says which sign's envelope an
    entry belongs to ("paper" for the study's own entries; the `cable_sign` setting is the
    other sign's default).
    """
    study = config.get("sensitivity")
    if not study:
        return []
    if not isinstance(study, Mapping):
        raise ConfigError("config 'sensitivity' must be a mapping")
    extra = set(study) - set(SENSITIVITY_KEYS)
    if extra:
        raise ConfigError(f"unknown key 'sensitivity.{sorted(extra)[0]}'; allowed: {_allowed(SENSITIVITY_KEYS)}")
    _check_timing("sensitivity", study)
    axes = {"methods": tuple(METHODS), "solvers": tuple(SOLVERS), "objectives": OBJECTIVES, "nodes": None}
    for axis, allowed in axes.items():
        values = study.get(axis)
        if not isinstance(values, list) or not values:
            raise ConfigError(f"config 'sensitivity.{axis}' must be a non-empty list")
        for v in values:
            if axis == "nodes":
                if isinstance(v, bool) or not isinstance(v, int) or v < 2:
                    raise ConfigError(f"config 'sensitivity.nodes' must hold integers N >= 2; got {v!r}")
            elif v not in allowed:
                raise ConfigError(f"config 'sensitivity.{axis}' has unknown value {v!r}; allowed: {_allowed(allowed)}")
    settings = study.get("settings")
    if not isinstance(settings, list) or not settings:
        raise ConfigError("config 'sensitivity.settings' must be a non-empty list")
    problem = config.get("problem", "cdpr")
    out: list[dict] = []
    seen = set()
    for i, st in enumerate([{"assumption": "default", "setting": "default"}] + list(settings)):
        where = f"sensitivity.settings[{i - 1}]"
        if not isinstance(st, Mapping):
            raise ConfigError(f"config '{where}' must be a mapping")
        extra = set(st) - set(SETTING_KEYS)
        if extra:
            raise ConfigError(f"unknown key '{where}.{sorted(extra)[0]}'; allowed: {_allowed(SETTING_KEYS)}")
        a, label = st.get("assumption"), str(st.get("setting", ""))
        if a not in ASSUMPTIONS or (i > 0 and a == "default"):
            raise ConfigError(f"config '{where}.assumption' must be one of {_allowed(ASSUMPTIONS[1:])}; got {a!r}")
        if not label or (a, label) in seen:
            raise ConfigError(f"config '{where}.setting' must be a non-empty label, unique per assumption; got {label!r}")
        seen.add((a, label))
        sign, tol = st.get("cable_sign", "paper"), st.get("tolerances", "tight")
        if sign not in CABLE_SIGNS:
            raise ConfigError(f"config '{where}.cable_sign' must be one of {_allowed(CABLE_SIGNS)}; got {sign!r}")
        if tol not in TOLERANCES:
            raise ConfigError(f"config '{where}.tolerances' must be one of {_allowed(TOLERANCES)}; got {tol!r}")
        only = st.get("methods")
        if only is not None and (not isinstance(only, list) or any(m not in METHODS for m in only)):
            raise ConfigError(f"config '{where}.methods' must be a list of methods; allowed: {_allowed(METHODS)}")
        requires = st.get("requires") or []
        if not isinstance(requires, list):
            raise ConfigError(f"config '{where}.requires' must be a list of parameter names")
        missing = [r for r in requires if not has_parameter(r)]
        var = {"params": st.get("params") or {}, "options": st.get("options") or {}}
        name = ""
        if (var["params"] or var["options"]) and not missing:
            var = _check_variant(where, var)
            load_params(overrides=merged_params(config, var))
            name = _setting_name(a, label)
        # ``other_signs`` (sign -> nodes): every setting that does not fix its own sign is also run
        # under each other sign at those N (the default there is the `cable_sign` setting's cell)
        # ``block``: the envelope an entry belongs to: "paper" for the study's own runs, the other
        # sign's name for those crossed with it
        runs = [(sign, n, "paper") for n in study["nodes"]]
        if i > 0 and "cable_sign" not in st:
            runs += [(o, n, o) for o, ns in _other_signs(study).items() for n in ns]
        for obj, m, s, (sign, n, block) in itertools.product(study["objectives"], study["methods"], study["solvers"],
                                                             runs):
            entry = dict(assumption=a, setting=label, default=str(st.get("default", "")), objective=obj, method=m,
                         solver=s, N=int(n), tolerances=tol, cable_sign=sign, cell=None, note="",
                         envelope=bool(st.get("envelope", True)), block=block)
            if only is not None and m not in only:
                entry["note"] = f"N/A: applies only to {', '.join(only)}"
            elif missing:
                entry["note"] = (f"skipped: this version's parameters have no {', '.join(missing)} "
                                 "(methods/problems/cdpr/parameters.py CDPRParams)")
            else:
                if n < METHODS[m].min_nodes:
                    raise ConfigError(f"config 'sensitivity.nodes' has N = {n}, below method '{m}''s minimum")
                if name:
                    _check_options(where, m, var["options"])
                entry["cell"] = dict(problem=problem, objective=obj, method=m, solver=s, cable_sign=sign, tolerances=tol,
                                     N=int(n), **({"variant": name} if name else {}))
            out.append(entry)
    return out


def _other_signs(study: Mapping[str, Any]) -> dict[str, list[int]]:
    """The study's ``other_signs``: {cable sign: [N, ...]} (empty without the key)."""
    given = study.get("other_signs") or {}
    if not isinstance(given, Mapping):
        raise ConfigError("config 'sensitivity.other_signs' must map a cable sign to a list of N")
    for sign, ns in given.items():
        if sign not in CABLE_SIGNS or sign == "paper":
            raise ConfigError(f"config 'sensitivity.other_signs' has {sign!r}; allowed: "
                              f"{_allowed([c for c in CABLE_SIGNS if c != 'paper'])}")
        if not isinstance(ns, list) or not ns or any(isinstance(n, bool) or not isinstance(n, int) or n < 2 for n in ns):
            raise ConfigError(f"config 'sensitivity.other_signs.{sign}' must be a non-empty list of integers N >= 2")
    return {str(k): [int(n) for n in v] for k, v in given.items()}


def variants(config: Mapping[str, Any]) -> dict[str, dict]:
    """Every named variant: the config's ``variants`` and the sensitivity study's settings.

    name -> {"params": overrides (names or a partial tree), "options": method options}.
    """
    out: dict[str, dict] = {}
    given = config.get("variants") or {}
    if not isinstance(given, Mapping):
        raise ConfigError("config 'variants' must be a mapping of variant name to params/options")
    for name, spec in given.items():
        check_name("variants", name)
        if name.startswith("sens-"):
            raise ConfigError(f"config 'variants.{name}': names starting with 'sens-' belong to the sensitivity study")
        out[str(name)] = v = _check_variant(f"variants.{name}", spec)
        load_params(overrides=merged_params(config, v))
    for entry in sensitivity_plan(config):
        cell = entry["cell"]
        if cell and cell.get("variant") and cell["variant"] not in out:
            st = next(s for s in config["sensitivity"]["settings"]
                      if s.get("assumption") == entry["assumption"] and str(s.get("setting")) == entry["setting"])
            out[cell["variant"]] = {"params": dict(st.get("params") or {}), "options": dict(st.get("options") or {})}
    return out


def sensitivity_cells(config: Mapping[str, Any]) -> list[dict]:
    """The distinct cells the sensitivity study reads."""
    seen, out = set(), []
    for entry in sensitivity_plan(config):
        c = entry["cell"]
        if c is not None:
            key = tuple(c.get(k, "") for k in CELL_KEYS)
            if key not in seen:
                seen.add(key)
                out.append(c)
    return out


def _flat(tree: Mapping) -> list[tuple[str, Any]]:
    return [(leaf, val) for sub in tree.values() for leaf, val in sub.items()]


def solve_arguments(config: Mapping[str, Any], variant: str = "") -> str:
    """The ``python -m methods solve`` options of a cell's variant: ``--variant``, one
    ``--set NAME=VALUE`` per parameter override (the config's ``params`` and the variant's),
    one ``--option NAME=VALUE`` per method option. '' for the default with no ``params``."""
    table = variants(config) if variant else {}
    if variant and variant not in table:
        raise ConfigError(f"unknown variant {variant!r}; defined: {_allowed(sorted(table)) or 'none'}")
    spec = table.get(variant, {})
    args = [f"--variant {shlex.quote(variant)}"] if variant else []
    for leaf, val in _flat(merged_params(config, spec)):
        text = yaml.safe_dump(val, default_flow_style=True, width=10**6).strip()
        if text.endswith("..."):  # a YAML scalar document end marker
            text = text[: -3].strip()
        args.append(f"--set {shlex.quote(f'{leaf}={text}')}")
    for k, v in (spec.get("options") or {}).items():
        args.append(f"--option {shlex.quote(f'{k}={v}')}")
    return (" " + " ".join(args)) if args else ""


def check_results(results, allow_outside: bool = False) -> None:
    """The results directory: a non-empty path inside the working directory, unless
    ``allow_results_outside: true`` (an empty path would plan outputs at the filesystem root)."""
    if not isinstance(results, str) or not results.strip():
        raise ConfigError(f"config 'results' must be a non-empty directory name, got {results!r}")
    if allow_outside:
        return
    path = Path(results)
    inside = not path.is_absolute() and ".." not in path.parts
    if not inside:
        raise ConfigError(f"config 'results' = {results!r} is outside the working directory; give a relative path "
                          "such as results/full, or set allow_results_outside: true")


def node_cap(config: Mapping[str, Any], method: str, solver: str, problem: str | None = None) -> int:
    """The largest N a cell may solve: the smallest of its solver's and its method's caps and,
    where the config caps its problem (``node_caps.<problem>.<solver or method>``), of those.
    Cells above it are recorded as not_attempted."""
    caps = config.get("node_caps", {}) or {}
    own = caps.get(problem) if problem is not None and isinstance(caps.get(problem), Mapping) else {}
    return min(caps.get(solver, 10**9), caps.get(method, 10**9), own.get(solver, 10**9), own.get(method, 10**9))


def cells(config: Mapping[str, Any]) -> list[dict]:
    """Every cell of every sweep, deduplicated, in a stable order."""
    check_config(config)
    seen, out = set(), []
    for sweep in config["sweeps"].values():
        sweep = {**AXIS_DEFAULTS, PROBLEMS_AXIS: [config.get("problem", "cdpr")], **sweep}
        for problem, obj, m, s, sign, tol, n in itertools.product(
            sweep[PROBLEMS_AXIS], sweep["objectives"], sweep["methods"], sweep["solvers"], sweep["cable_sign"],
            sweep["tolerances"], sweep["nodes"]
        ):
            cell = dict(problem=problem, objective=obj, method=m, solver=s, cable_sign=sign, tolerances=tol, N=int(n))
            if sweep.get("variant"):  # the reproduction default's cells have no 'variant' key
                cell["variant"] = sweep["variant"]
            key = tuple(cell.get(k, "") for k in CELL_KEYS)
            if key not in seen:
                seen.add(key)
                out.append(cell)
    return out


#: record path of a cell, relative to the results directory (Snakemake wildcards match it)
CELL_PATH = "runs/{problem}/{objective}/{method}/{solver}/{cable_sign}-{tolerances}/N{N}.json"
#: ... and of a cell of a named variant (parameter overrides, method options)
VARIANT_CELL_PATH = "variants/{variant}/" + CELL_PATH


def cell_path(cell: Mapping[str, Any], results: str = "results", suffix: str = ".json") -> str:
    """Where a cell's record (or, with ``suffix='.npz'``, its trajectories) lives."""
    path = (VARIANT_CELL_PATH if cell.get("variant") else CELL_PATH).format(**cell)
    return f"{results}/" + path[: -len(".json")] + suffix


def solve_argv(config: Mapping[str, Any], cell: Mapping[str, Any], out: str,
               variant_args: Mapping[str, str] | None = None) -> list[str]:
    """The ``python -m methods solve`` arguments of one sweep cell (rule solve and the batches
    pass exactly these): its key, the node cap, repeats, repeat budget, time limit, the
    variant's options (``solve_arguments``, or the variant's entry of ``variant_args`` where
    the caller has them computed) and the record's path."""
    argv = ["--problem", str(cell["problem"]), "--objective", str(cell["objective"]), "--method", str(cell["method"]),
            "--solver", str(cell["solver"]), "--nodes", str(cell["N"]), "--cable-sign", str(cell["cable_sign"]),
            "--tolerances", str(cell["tolerances"]),
            "--max-nodes", str(node_cap(config, str(cell["method"]), str(cell["solver"]), str(cell["problem"])))]
    repeats, budget = cell_timing(config, cell)
    argv += ["--repeats", str(repeats)]
    if budget and math.isfinite(budget):  # .inf: no budget
        argv += ["--repeat-budget", str(budget)]
    argv += ["--timeout", str(config.get("timeout_s", 600))]
    variant = str(cell.get("variant") or "")
    argv += shlex.split(variant_args[variant] if variant_args is not None else solve_arguments(config, variant))
    return argv + ["--out", out]


#: rough CPU seconds of one cell at N = 10, per back end (measured medians: build plus the
#: warm-up and the timed repeats); used only to pack cells into jobs, never reported
_COST_N10 = {"casadi_ipopt": 0.3, "pyomo_ipopt": 0.55, "scipy_slsqp": 1.0}


def cell_cost(config: Mapping[str, Any], cell: Mapping[str, Any]) -> float:
    """A rough estimate of a cell's CPU seconds (for packing cells into batches only): a cell
    above its node cap costs almost nothing; otherwise ~N^1.3 from the N = 10 median, times
    4 for an adaptive method (several meshes) and N/40 more for single-segment LGR (dense)."""
    method, solver, n = str(cell["method"]), str(cell["solver"]), int(cell["N"])
    if n > node_cap(config, method, solver, str(cell.get("problem"))):
        return 0.02
    cost = _COST_N10.get(solver, 1.0) * (n / 10) ** 1.3
    if getattr(METHODS.get(method), "adaptive", False):
        cost *= 4
    if method == "lgr" and n > 40:
        cost *= n / 40
    return cost


#: what a batch holds (config ``batch_by``): ``method``, the cells of one back end, method and N
#: (the reproduction default's apart from the variants'); ``solver``, the cells of one back end
#: (fewer, larger jobs: each job's process start and imports, 1.2-2 s of CPU, paid fewer times;
#: editing one method's code then re-runs every batch of its back end)
BATCH_BY = ("method", "solver")


def batches(config: Mapping[str, Any], cell_list: list[Mapping[str, Any]], target_s: float,
            readers=None) -> list[list[dict]]:
    """The cells packed into jobs of about ``target_s`` estimated CPU seconds each
    (``cell_cost``), so that a job's process start and imports (about 1 s, more than an
    N = 10 solve) are paid once per job, not once per cell. Cells of one back end go together
    and, with ``batch_by: method`` (the default), of one method and N, the reproduction
    default's apart from the named variants' (cells above their node cap: one job per back
    end, default and variants apart); a cell costlier than ``target_s`` is a job of its own.
    ``readers(cell)``, if given, names the targets that read a cell (a tuple): only cells with
    the same readers share a job, so a target that asks for its cells never runs a job that
    solves a cell it does not read. Deterministic: the same config gives the same jobs."""
    by_method = config.get("batch_by", "method") == "method"
    groups: dict[tuple, list[dict]] = {}
    for c in cell_list:
        over = int(c["N"]) > node_cap(config, str(c["method"]), str(c["solver"]), str(c["problem"]))
        if not by_method:
            key = (str(c["solver"]), "not_attempted" if over else "")
        else:
            key = ("variants" if c.get("variant") else "", str(c["solver"])) + (("not_attempted",) if over else
                                                                      (str(c["method"]), int(c["N"])))
        key += (tuple(readers(c)) if readers else (),)
        groups.setdefault(key, []).append(dict(c))
    out = []
    for key in sorted(groups, key=lambda k: tuple(str(x) for x in k)):
        chunk, total = [], 0.0
        for c in groups[key]:
            cost = cell_cost(config, c)
            if chunk and total + cost > target_s:
                out.append(chunk)
                chunk, total = [], 0.0
            chunk.append(c)
            total += cost
        if chunk:
            out.append(chunk)
    return out
