"""Run one sweep cell: build, time, solve, measure; always return exactly one run record.

    record, arrays = run_cell({"problem": "cdpr", "objective": "tension", "method": "hermite_simpson",
                               "solver": "casadi_ipopt", "nodes": 10})
    write_outputs(record, arrays, "run.json")

Spec keys are the CLI's options (``SPEC_DEFAULTS``; ``N`` is accepted for ``nodes``).

Setup (parameters, problem, transcription) happens in the caller's process and raises
``ConfigError`` / ``ValueError`` on bad input: that is a usage error, not a run. Everything
after it, the build, the warm-up and timed solves and the metrics, runs in a forked child
process under a wall-clock limit (``timeout``, seconds), so that every outcome is a record:

- a cell above the solver's node cap (``max_nodes``): status ``not_attempted``, nothing run
  (an adaptive method's N is its initial mesh; the cap also bounds its refined meshes:
  ``methods.transcriptions.mesh_refinement``);
- the limit is exceeded: the child is killed, status ``timeout``, error "exceeded N s";
- any exception: status ``error``, error = stage, the raising frame and the exception;
  the fields measured before it (size, build time, solver outcome) are kept;
- the child dies (e.g. a segfault in a solver library): status ``error`` with its exit code.

Timing (docs/record.md): ``t_build_s`` times ``backend.prepare`` (transcription, back-end model,
derivative set-up, solver creation); then one warm-up solve and ``repeats`` timed solves of
``prepared.solve()``, from the same initial guess (with ``repeat_budget`` S, no more timed
solves than fit in S seconds judged by the warm-up, at least one; a warm-up longer than S is
the one measurement; an adaptive method's warm-up is its refinement loop's solve of the final
mesh (so that one too is the measurement when longer than S); the record's ``repeats`` is the number timed); ``t_solve_s`` is their median (min and max
recorded, all of them in ``diagnostics``), ``t_solver_own_s`` the median of the solver's own
reported time. The last solve is the one measured. The verdicts are computed the same way
for every solver (``methods.run.record.verdict``, docs/record.md "Verdicts"): ``nlp_success``
= converged AND ``nlp.violation(w, g)`` <= 1e-6 AND the KKT stationarity residual
(``methods.run.kkt``, recorded as ``kkt_residual``) <= ``kkt_tol`` of the tolerance setting;
``verified`` = the relative re-simulation error and integral-form defect (``methods.run.metrics``)
<= ``verify_tol`` and, for an adaptive method, the mesh converged; ``success`` = both.
Limits (``timeout``) are positive seconds up to ``MAX_TIMEOUT_S`` or ``inf`` (none).
"""

from __future__ import annotations

import ctypes
import inspect
import math
import multiprocessing as mp
import re
import signal
import time
import traceback
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from methods.run import kkt
from methods.run.checks import check_ocp
from methods.backends import SOLVERS, TOLERANCES, get_solver
from methods.problems.cdpr.parameters import ConfigError, load_params, nest_overrides
from methods.run.metrics import compute_metrics
from methods.ocp import OCP
from methods.problems import OBJECTIVES, make_problem, problem_factory
from methods.run.provenance import provenance
from methods.run.timing import time_solves
from methods.run.record import (NAME_RULE, STATUS_ERROR, STATUS_NOT_ATTEMPTED, STATUS_TIMEOUT, VARIANT_NAME, jsonable,
                                new_record, verdict)
from methods.transcriptions import METHODS, Transcription

#: every spec key, with its default (None: not given; the parameter file or defaults decide)
SPEC_DEFAULTS: dict[str, Any] = {
    "problem": "cdpr",
    "objective": "tension",
    "method": None,
    "solver": None,
    "nodes": None,
    "cable_sign": None,
    "kinematics": None,
    "tolerances": "tight",
    "repeats": 5,
    "repeat_budget": None,  # seconds of timed solves, judged by the warm-up (None: no limit)
    "timeout": 600.0,
    "max_nodes": None,
    "params": None,
    "T_max": None,
    "Fz_min": None,
    "Fz_max": None,
    "inertia": None,
    "z_min": None,  # state bounds on z, m (None: the parameter file's, else unbounded)
    "z_max": None,
    "overrides": None,  # further parameter overrides, {name: value} (``--set``)
    "variant": "",  # a label for the record: the sweep variant the cell belongs to
    "segments": None,
    "degree": None,
    "options": None,  # further method options, {name: value}
    "param_values": None,  # values of the OCP's fixed parameters, {name: value} (``--param``)
}
#: the largest finite wall-clock limit accepted (seconds; about 11.6 days); ``inf`` means no limit
MAX_TIMEOUT_S = 1e6
#: options that only the CDPR problem has
CDPR_ONLY = ("params", "T_max", "Fz_min", "Fz_max", "inertia", "z_min", "z_max", "overrides")
#: spelling of a spec key on the command line, for messages
CLI_NAMES = {"params": "--params", "T_max": "--T-max", "Fz_min": "--Fz-min", "Fz_max": "--Fz-max",
             "inertia": "--inertia", "nodes": "--nodes", "repeats": "--repeats",
             "repeat_budget": "--repeat-budget", "timeout": "--timeout",
             "max_nodes": "--max-nodes", "z_min": "--z-min", "z_max": "--z-max", "overrides": "--set",
             "param_values": "--param"}


@dataclass
class Cell:
    """A validated cell: its record keys, its OCP and its (not yet built) transcription."""

    spec: dict
    keys: dict
    ocp: OCP
    transcription: Transcription
    parameters: dict = field(default_factory=dict)


def _choice(spec: dict, key: str, allowed) -> str:
    val = spec[key]
    if val not in allowed:
        raise ConfigError(f"unknown {key} {val!r}; choose one of: {', '.join(allowed)}")
    return val


def normalize_spec(spec: dict) -> dict:
    """Defaults filled in, ``N`` -> ``nodes``, unknown keys rejected."""
    spec = dict(spec)
    if "N" in spec:
        n = spec.pop("N")
        if spec.get("nodes") not in (None, n):
            raise ConfigError(f"spec gives both N = {n} and nodes = {spec['nodes']}")
        spec["nodes"] = n
    unknown = set(spec) - set(SPEC_DEFAULTS)
    if unknown:
        raise ConfigError(f"unknown spec key '{sorted(unknown)[0]}'; allowed: {', '.join(SPEC_DEFAULTS)}")
    return {**SPEC_DEFAULTS, **spec}


def _check_limit(name: str, value, allow_none: bool = True) -> float | None:
    """A positive number of seconds, at most ``MAX_TIMEOUT_S``, or ``inf`` meaning no limit (-> None)."""
    if value is None and allow_none:
        return None
    ok = not isinstance(value, bool) and isinstance(value, (int, float)) and not math.isnan(value) and value > 0
    if not ok or (math.isfinite(value) and value > MAX_TIMEOUT_S):
        raise ConfigError(f"{name} must be a positive number of seconds up to {MAX_TIMEOUT_S:g}, or inf for no limit; "
                          f"got {value!r}")
    return None if math.isinf(value) else float(value)


def check_method_options(method: str, cls, opts: dict) -> dict:
    """Every option must be one the method's constructor takes, with a value of its default's type;
    returns the options with integral floats of integer options as ints (2.0 -> 2).

    A method's options are the keyword parameters of its class's ``__init__`` (e.g. LGR's
    ``segments`` and ``final_control``); an option it does not take would be recorded as
    applied without having any effect.
    """
    params = {name: p.default for name, p in inspect.signature(cls.__init__).parameters.items()
              if name not in ("self", "ocp", "N") and p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)}
    for name, val in opts.items():
        if name not in params:
            takes = f"takes only {', '.join(params)}" if params else "takes no options"
            raise ConfigError(f"method '{method}' has no option '{name}': it {takes}")
        default = params[name]
        if isinstance(default, bool):
            if not isinstance(val, bool):
                raise ConfigError(f"option '{name}' of method '{method}' must be true or false, got {val!r}")
        elif isinstance(default, int):
            integral = isinstance(val, int) or (isinstance(val, float) and math.isfinite(val) and val.is_integer())
            if isinstance(val, bool) or not integral:
                raise ConfigError(f"option '{name}' of method '{method}' must be an integer, got {val!r}")
            opts = {**opts, name: int(val)}
        elif isinstance(default, float):
            number = val
            if isinstance(val, str):  # YAML reads 1e-5 (no dot) as text
                try:
                    number = float(val)
                except ValueError:
                    pass
            if isinstance(number, bool) or not isinstance(number, (int, float)) or not math.isfinite(number):
                raise ConfigError(f"option '{name}' of method '{method}' must be a finite number, got {val!r}")
            opts = {**opts, name: float(number)}
        elif isinstance(default, str) and not isinstance(val, str):
            raise ConfigError(f"option '{name}' of method '{method}' must be a name, got {val!r}")
    return opts


def method_options(spec: dict) -> dict:
    opts = dict(spec.get("options") or {})
    for key in ("segments", "degree"):
        if spec.get(key) is not None:
            opts[key] = spec[key]
    return opts


def resolve(spec: dict) -> Cell:
    """Validate a spec and set up its cell. Raises ``ConfigError``/``ValueError`` on bad input."""
    spec = normalize_spec(spec)
    problem = str(spec["problem"])
    try:
        problem_factory(problem)  # a registered name or package.module:factory
    except ValueError as exc:
        raise ConfigError(f"--problem: {exc}") from None
    method = _choice(spec, "method", tuple(METHODS))
    solver = _choice(spec, "solver", tuple(SOLVERS))
    tolerances = _choice(spec, "tolerances", tuple(TOLERANCES))
    N = spec["nodes"]
    if isinstance(N, bool) or not isinstance(N, int):
        raise ConfigError(f"--nodes must be an integer, got {N!r}")
    cls = METHODS[method]
    opts = method_options(spec)
    opts = check_method_options(method, cls, opts)
    # the class's minimum; with method options (e.g. a B-spline degree) the constructor
    # knows better and raises its own ValueError below
    if not opts and N < cls.min_nodes:
        raise ConfigError(f"method '{method}' needs --nodes >= {cls.min_nodes}, got {N}")
    v = spec["repeats"]
    if isinstance(v, bool) or not isinstance(v, int) or v < 1:
        raise ConfigError(f"--repeats must be an integer >= 1, got {v!r}")
    b = spec["repeat_budget"]
    if b is not None and (isinstance(b, bool) or not isinstance(b, (int, float)) or not b > 0):
        raise ConfigError(f"--repeat-budget must be a positive number of seconds, got {b!r}")
    spec["timeout"] = _check_limit("--timeout", spec["timeout"])
    cap = spec["max_nodes"]
    if cap is not None and (isinstance(cap, bool) or not isinstance(cap, int) or cap < 0):
        raise ConfigError(f"--max-nodes must be an integer >= 0 (0: no N is attempted, as a config's "
                          f"per-problem cap 0), got {spec['max_nodes']!r}")
    variant = str(spec["variant"] or "")
    if variant and not re.fullmatch(VARIANT_NAME, variant):
        raise ConfigError(f"--variant '{variant}': a variant name is {NAME_RULE}")
    keys: dict = {"problem": problem, "method": method, "solver": solver, "N": N, "tolerances": tolerances,
                  "objective": spec["objective"], "cable_sign": spec["cable_sign"], "kinematics": spec["kinematics"],
                  "variant": str(spec["variant"] or "")}
    parameters: dict = {}
    if problem == "cdpr":
        objective = _choice(spec, "objective", OBJECTIVES)
        model = {k: spec[k] for k in ("cable_sign", "kinematics") if spec[k] is not None}
        # the parameter file, then --set NAME=VALUE, then the dedicated options below
        over = nest_overrides(spec["overrides"] or {})
        if model:
            over.setdefault("model", {}).update(model)
        params = load_params(spec["params"], overrides=over or None)
        # CLI bounds and inertia override the parameter file (validated again: lower <= upper)
        repl = {name: float(spec[key]) for key, name in (("T_max", "T_max"), ("Fz_min", "Fz_min"),
                                                         ("Fz_max", "Fz_max"), ("inertia", "I"),
                                                         ("z_min", "z_min"), ("z_max", "z_max")) if spec[key] is not None}
        if repl:
            params = params.replace(**repl)
        ocp = make_problem("cdpr", params, objective)
        parameters = params.as_tree()
        keys.update(objective=objective, cable_sign=params.cable_sign, kinematics=params.kinematics,
                    T_max=params.T_max, Fz_min=params.Fz_min, Fz_max=params.Fz_max, I=params.I,
                    z_min=params.z_min, z_max=params.z_max,
                    params_file=str(spec["params"]) if spec["params"] else "")
    else:
        given = [CLI_NAMES[k] for k in CDPR_ONLY if spec[k] is not None]
        if given:
            raise ConfigError(f"{', '.join(given)} {'applies' if len(given) == 1 else 'apply'} only to --problem cdpr, "
                              f"not to '{problem}'")
        # objective/cable sign are recorded as given (they keep the sweep's cell keys) but a
        # known-optimum problem has its own cost and model
        try:
            ocp = make_problem(problem)
        except SystemExit as exc:  # a factory that exits would end the solve (or a batch) with no record
            raise ConfigError(f"problem '{problem}': its factory raised SystemExit({exc.code!r})") from None
        check_ocp(problem, ocp)
    if spec["param_values"]:  # new values of the OCP's fixed parameters (docs/ocp.md)
        try:
            ocp = ocp.with_parameter_values(dict(spec["param_values"]))
        except ValueError as exc:
            raise ConfigError(f"--param: {exc}") from None
    if ocp.fixed_parameters and problem != "cdpr":  # the values solved with, in the record
        parameters = {par.name: np.asarray(par.value, float).tolist() for par in ocp.fixed_parameters}
    transcription = cls(ocp, N, **opts)  # raises ValueError on a bad N or option
    # the options in effect (a method stores its defaults in ``options`` too, e.g. LGR's segments = 1)
    effective = {**opts, **dict(getattr(transcription, "options", None) or {})}
    keys.update(segments=effective.pop("segments", None), degree=effective.pop("degree", None),
                method_options=",".join(f"{k}={v}" for k, v in sorted(effective.items())))
    return Cell(spec=spec, keys=keys, ocp=ocp, transcription=transcription, parameters=parameters)


# --- the child: build, solve, measure -------------------------------------------------------
def _error_message(stage: str, exc: BaseException) -> str:
    frames = traceback.extract_tb(exc.__traceback__)
    where = ""
    if frames:
        fr = frames[-1]
        where = f'File "{fr.filename}", line {fr.lineno}, in {fr.name}: '
    text = str(exc).strip().splitlines()
    return f"{stage}: {where}{type(exc).__name__}" + (f": {text[0]}" if text else "")


def execute(cell: Cell, report=None, prepared=None) -> tuple[dict, dict | None]:
    """Build, solve and measure a cell in this process; ``report(fields)`` gets partial results.

    ``prepared``: a solver built for another cell of this one's structure (``casadi_ipopt`` with
    ``reusable``), given this cell's numbers (``Prepared.update``) instead of a build; then
    ``t_build_s`` is that update, ``diagnostics.reused_build_s`` the solver's own build. Where
    the solver cannot take this cell, the cell is built as without it.

    Never raises for a failure of the run: returns (fields, arrays or None), with
    ``status = 'error'`` and the message when something raised.
    """
    spec = cell.spec
    out: dict = {"repeats": spec["repeats"], "diagnostics": {}}
    arrays = None
    stage = "build"

    def tell():
        if report is not None:
            report(dict(out))

    try:
        backend = get_solver(spec["solver"])  # imports the back end: not timed
        tr, mesh_arrays, prior = cell.transcription, {}, None
        adaptive = bool(getattr(tr, "adaptive", False))
        if adaptive:  # mesh iterations first; the final mesh is timed below
            from methods.transcriptions.mesh_refinement import adaptive_stage
            prepared, tr, mesh_arrays, prior = adaptive_stage(tr, backend, spec["tolerances"], out, tell,
                                                       max_nodes=spec["max_nodes"])
            out["mesh_converged"] = bool(out["diagnostics"]["mesh_converged"])
        else:
            t0 = time.perf_counter()
            prepared = _reuse(prepared, tr, out)
            if prepared is None:
                prepared = backend.prepare(tr, spec["tolerances"])
            out["t_build_s"] = time.perf_counter() - t0
        out["n_var"], out["n_con"] = int(prepared.nlp.n_var), int(prepared.nlp.n_con)
        out["diagnostics"]["stage"] = stage = "solve"
        tell()
        # one warm-up, then up to ``repeats`` timed solves, as many as fit in the repeat budget
        # judged by the warm-up (at least one); ``repeats`` records how many were timed. A
        # warm-up longer than the budget is the one measurement; an adaptive method's warm-up
        # is the refinement loop's solve of its final mesh (diagnostics.warmup, docs/record.md)
        budget = math.inf if spec["repeat_budget"] is None else float(spec["repeat_budget"])
        tim = time_solves(prepared.solve, spec["repeats"], budget, single_solve_above_s=budget,
                          warmup=not adaptive, prior=prior)
        res = tim["result"]
        out.update(t_solve_s=tim["t_solve_s"], t_solve_min_s=tim["t_solve_min_s"], t_solve_max_s=tim["t_solve_max_s"],
                   t_solver_own_s=tim["t_solver_own_s"], repeats=tim["n_timed"], status=str(res.status), converged=bool(res.converged),
                   iterations=int(res.iterations), cost=float(res.cost))
        out["diagnostics"].update(t_solve_all_s=tim["series"]["t_solve_s"],
                                  t_solver_own_all_s=tim["series"]["t_solver_own_s"],
                                  t_warmup_s=tim["t_first_s"], warmup=tim["warmup"], repeats_requested=spec["repeats"],
                                  repeat_budget_s=spec["repeat_budget"], solver_extra=jsonable(res.extra))
        if cell.ocp.parameters:  # the parameters of the solution: free ones optimised (docs/ocp.md)
            solved = tr.parameter_solution(prepared.nlp.unpack(res.w))
            out["diagnostics"].update(parameters_opt=solved["free"], parameters_fixed=solved["fixed"])
        if cell.ocp.known_optimum is not None:
            J = float(cell.ocp.known_optimum)
            out.update(known_optimum=J, cost_rel_err=abs(float(res.cost) - J) / (abs(J) if J != 0 else 1.0))
        out["diagnostics"]["stage"] = stage = "check"
        t_stage = time.perf_counter()
        out["max_violation"] = prepared.nlp.violation(res.w, res.g)
        stat = kkt.check(prepared.kkt_data(res))
        out["kkt_residual"], out["kkt_tol"] = stat["kkt_residual"], kkt.KKT_TOL[spec["tolerances"]]
        out["diagnostics"]["kkt_multipliers"] = stat["kkt_multipliers"]
        # the wall time of the measurement stages after the solves (what a sweep cell costs
        # beyond build and solves; docs/record.md)
        stages = out["diagnostics"]["t_stages_s"] = {"check": time.perf_counter() - t_stage}
        out["diagnostics"]["stage"] = stage = "metrics"
        tell()
        t_stage = time.perf_counter()
        traj = tr.trajectory(prepared.nlp.unpack(res.w))
        details: dict = {}
        metrics, arrays = compute_metrics(traj, cell.ocp, with_arrays=True, details=details)
        out["diagnostics"]["verification"] = details
        arrays.update(mesh_arrays)
        out.update(metrics)
        stages["metrics"] = time.perf_counter() - t_stage
        if cell.keys.get("problem") == "cdpr":  # the plan replayed on the independent MuJoCo model
            t_stage = time.perf_counter()
            from methods.physics.replay import replay_fields

            out.update(replay_fields(traj, cell.parameters, cell.ocp, out["diagnostics"]))
            stages["replay"] = time.perf_counter() - t_stage
        out["diagnostics"]["stage"] = "done"
    except Exception as exc:  # noqa: BLE001 - every failure becomes a record
        if "status" in out:
            out["diagnostics"]["solver_status"] = out["status"]
        out.update(status=STATUS_ERROR, error=_error_message(stage, exc))
        out["diagnostics"]["traceback"] = traceback.format_exc()
        arrays = None
    out.update(verdict({**cell.keys, "tolerances": spec["tolerances"], **out}))
    return out, arrays


def _reuse(prepared, tr, out):
    """``prepared`` given this transcription's numbers (its build on ``DataNLP``), or None where
    there is none or it cannot take them (another structure, another scaling)."""
    if prepared is None or not hasattr(prepared, "update"):
        return None
    from methods.nlp import DataNLP

    data = DataNLP()
    tr.build(data)
    try:
        prepared.update(data)
    except ValueError as exc:
        out["diagnostics"]["reuse_declined"] = str(exc)
        return None
    out["diagnostics"]["reused_build_s"] = getattr(prepared, "t_build_s", None)
    return prepared


def _die_with_parent() -> None:
    """Linux: have the kernel kill this child if the parent dies (PR_SET_PDEATHSIG)."""
    try:
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL, 0, 0, 0)
    except (OSError, AttributeError):
        pass


def _child(cell: Cell, conn, prepared=None) -> None:
    _die_with_parent()
    try:
        out, arrays = execute(cell, report=lambda fields: conn.send(("partial", fields)), prepared=prepared)
        conn.send(("done", out, arrays))
    finally:
        conn.close()


def _signal_name(code: int) -> str:
    try:
        return f" ({signal.Signals(-code).name})" if code < 0 else ""
    except ValueError:
        return ""


class MeshProgress:
    """Prints each mesh iteration of an adaptive solve as it finishes (the partial records a
    run sends): iteration, N, intervals, largest error estimate, cost, seconds. Pass one as
    ``run_cell(..., progress=MeshProgress())``; fixed-mesh runs print nothing."""

    def __init__(self, file=None):
        self.file, self.shown = file, 0

    def __call__(self, fields: dict) -> None:
        import sys

        history = (fields.get("diagnostics") or {}).get("mesh_history") or []
        for h in history[self.shown:]:
            print(f"  mesh iteration {h['iteration']}: N = {h['N']}, {h['n_intervals']} intervals, "
                  f"error estimate {h['error_max']:.3g}, cost {h['cost']:.6g}, {h['t_iteration_s']:.2f} s"
                  + ("" if h.get("converged", True) else f" (solve: {h.get('status')})"),
                  file=self.file or sys.stdout, flush=True)
        self.shown = max(self.shown, len(history))


def run_isolated(cell: Cell, timeout: float | None, progress=None, prepared=None) -> tuple[dict, dict | None]:
    """``execute`` in a forked child under a wall-clock limit; a timeout or crash is a record.
    ``progress(fields)``, if given, gets the child's partial results as they arrive;
    ``prepared``: see ``execute`` (the fork hands the child this process's solver)."""
    ctx = mp.get_context("fork")
    recv, send = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(cell, send, prepared), daemon=True, name="methods-cell")
    start = time.monotonic()
    proc.start()
    send.close()
    partial: dict = {}
    result = None
    timed_out = False
    try:
        while True:
            remaining = None if timeout is None else timeout - (time.monotonic() - start)
            if remaining is not None and remaining <= 0:
                timed_out = True
                break
            if not recv.poll(remaining):
                timed_out = True
                break
            try:
                msg = recv.recv()
            except EOFError:
                break  # the child died without a result
            if msg[0] == "partial":
                partial = msg[1]
                if progress is not None:
                    progress(partial)
            else:
                result = (msg[1], msg[2])
                break
    finally:
        if proc.is_alive() and result is None:
            proc.kill()
        proc.join(30 if result is not None else None)
        if proc.is_alive():  # pragma: no cover - a child stuck after sending its result
            proc.kill()
            proc.join()
        recv.close()
    if result is not None:
        return result
    out = dict(partial)
    out.setdefault("repeats", cell.spec["repeats"])
    diag = dict(out.get("diagnostics") or {})
    stage = diag.get("stage", "build")
    if "status" in out:
        diag["solver_status"] = out["status"]
    if timed_out:
        out.update(status=STATUS_TIMEOUT, error=f"exceeded {timeout:g} s (during {stage})")
    else:
        code = proc.exitcode
        out.update(status=STATUS_ERROR, error=f"{stage}: the solve process died with exit code {code}{_signal_name(code)}")
        diag["exit_code"] = code
    out["diagnostics"] = diag
    out.update(verdict({**cell.keys, "tolerances": cell.spec["tolerances"], **out}))
    return out, None


def run_cell(spec: dict | Cell, isolate: bool = True, progress=None, prepared=None) -> tuple[dict, dict | None]:
    """One record (and the trajectory arrays, or None) for a cell spec (or a resolved ``Cell``).

    Raises ``ConfigError``/``ValueError`` only for a bad spec; every outcome of the run is a
    record. ``isolate=False`` runs in this process, without the time limit (for debugging).
    ``progress(fields)`` gets the partial results as the run goes (``MeshProgress`` prints
    an adaptive method's mesh iterations).
    ``prepared``: a built solver to reuse (``execute``).
    """
    cell = spec if isinstance(spec, Cell) else resolve(spec)
    # the problem's optimum in every record, a cell that is not attempted or fails included
    rec = new_record(**cell.keys, parameters=cell.parameters, repeats=cell.spec["repeats"],
                     known_optimum=cell.ocp.known_optimum)
    cap = cell.spec["max_nodes"]
    if cap is not None and cell.keys["N"] > cap:
        rec.update(status=STATUS_NOT_ATTEMPTED, verify_failed=verdict({"status": STATUS_NOT_ATTEMPTED})["verify_failed"],
                   diagnostics={"note": f"N = {cell.keys['N']} is above the node cap {cap} of {cell.keys['solver']}"},
                   provenance=provenance(cell.keys["solver"], cell.keys["method"]))
        return rec, None
    timeout = cell.spec["timeout"]
    if isolate:
        fields, arrays = run_isolated(cell, None if timeout is None else float(timeout), progress, prepared)
    else:
        fields, arrays = execute(cell, report=progress, prepared=prepared)
    rec.update(fields)
    rec["provenance"] = provenance(cell.keys["solver"], cell.keys["method"])
    return rec, arrays


__all__ = ["SPEC_DEFAULTS", "Cell", "MeshProgress", "execute", "normalize_spec", "resolve", "run_cell", "run_isolated"]
