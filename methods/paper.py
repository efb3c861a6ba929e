"""The paper's artifacts from run records: Tables 3-5, Figs. 6-8, the findings, and the
convergence, timing and performance-profile figures that go beyond the paper.

Everything here reads run records (JSON) and their trajectory files (NPZ) and nothing
else: no transcription, no solver is imported and nothing is re-solved. The functions are
pure (DataFrames and arrays in, DataFrames, strings and Matplotlib figures out); the thin
scripts in ``workflow/scripts/`` do the file I/O, and ``workflow/rules/paper.smk`` asks for
exactly the cells each artifact needs (``artifact_cells``).

Names: the paper's "GPOPS-II" row is this project's own LGR pseudospectral method, shown
as "LGR (GPOPS-II's method)", never as "GPOPS-II" (problem.md, "Paper values").
"""

from __future__ import annotations

import contextlib
import math
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Mapping, Sequence

import numpy as np
import pandas as pd

from .backends.base import TOLERANCES  # the options table only (pure data), not a solver
from .record import arrays_path, read_arrays, read_record
from .sweep import CELL_PATH
from .tables import flatten_record

# --- names and the cells each artifact needs --------------------------------------------
#: the paper's node count (Sec. 8: "The runtime is divided into ten nodes")
PAPER_N = 10
#: the paper's three methods, in its table order (our names)
PAPER_METHODS = ("hermite_simpson", "lgr", "bspline")
#: reference_values.csv method names -> ours
PAPER_METHOD_NAMES = {"hermite_simpson": "hermite_simpson", "gpops2": "lgr", "bspline": "bspline"}
METHOD_LABELS = {
    "hermite_simpson": "Hermite-Simpson",
    "lgr": "LGR (GPOPS-II's method)",
    "bspline": "B-spline",
    "trapezoid": "Trapezoid",
    "hermite_simpson_compressed": "Hermite-Simpson, compressed",
}
SOLVERS = ("casadi_ipopt", "pyomo_ipopt", "scipy_slsqp")
SIGNS = ("paper", "physical")
TOLERANCE_SETTINGS = ("paper", "tight")
#: paper table -> objective
TABLE_OBJECTIVE = {"table3": "tension", "table4": "tension_rate"}
OBJECTIVE_SYMBOL = {"tension": "J1", "tension_rate": "J2", "tension_rate_reg": "J2 + eps J1"}
OBJECTIVE_TITLE = {"tension": "minimum tension (J1)", "tension_rate": "minimum tension rate (J2)",
                   "tension_rate_reg": "minimum tension rate, regularised (J2 + eps J1)"}
#: the cell every single-solution artifact uses unless told otherwise (Figs. 6-8, Table 5)
REFERENCE = {"solver": "casadi_ipopt", "cable_sign": "paper", "tolerances": "tight", "N": PAPER_N}
#: columns that identify a cell in the tidy table
KEYS = ("objective", "method", "solver", "cable_sign", "tolerances", "N")

SIGN_TEXT = {
    "paper": "W = J_xᵀ, Eq. 16 as printed (a positive tension pushes the platform)",
    "physical": "W = [−J_cᵀ | e_z], the physically consistent wrench (a taut cable pulls)",
}
KINEMATICS_TEXT = {
    "paper": "the paper's angular velocity Ω = (dα/dt) I + (dβ/dt) J (exact only at β = 0)",
    "exact": "the exact angular velocity of R = R_y(β) R_x(α)",
}
#: how each method integrates the cost and where it imposes the bounds (from the modules'
#: docstrings in methods/transcriptions/; a method not listed here is shown by name only)
QUADRATURE = {
    "hermite_simpson": "Simpson's rule h/6 (L_k + 4 L̄_k + L_k+1) with the midpoint controls ū_k as NLP "
                       "variables; bounds and path constraints at the nodes and the midpoints",
    "hermite_simpson_compressed": "Simpson's rule with ū_k = (u_k + u_k+1)/2 (no midpoint variables); "
                                  "bounds at the nodes",
    "lgr": "LGR quadrature over the N − 1 collocation points of one segment (the end point has no weight); "
           "bounds at all N nodes",
    "bspline": "Gauss-Legendre quadrature with p + 1 points per knot span (exact for the splines); "
               "control bounds on the spline coefficients (so they hold on the whole horizon)",
    "trapezoid": "trapezoid rule over the nodes; bounds at the nodes",
}


def method_label(method: str) -> str:
    return METHOD_LABELS.get(method, method.replace("_", " "))


def ordered_methods(methods: Iterable[str]) -> list[str]:
    """The paper's three methods first (its table order), then the others as given."""
    methods = list(dict.fromkeys(methods))
    return [m for m in PAPER_METHODS if m in methods] + [m for m in methods if m not in PAPER_METHODS]


def cell(objective: str, method: str, solver: str = "casadi_ipopt", cable_sign: str = "paper",
         tolerances: str = "tight", N: int = PAPER_N, problem: str = "cdpr") -> dict:
    """One sweep cell, with the keys of ``methods.sweep.CELL_PATH``."""
    return dict(problem=problem, objective=objective, method=method, solver=solver, cable_sign=cable_sign,
                tolerances=tolerances, N=int(N))


def table_cells(objectives: Sequence[str], methods: Sequence[str], solvers: Sequence[str] = SOLVERS,
                signs: Sequence[str] = SIGNS, tolerances: Sequence[str] = TOLERANCE_SETTINGS,
                N: int = PAPER_N, problem: str = "cdpr") -> list[dict]:
    return [cell(o, m, s, sign, tol, N, problem) for o in objectives for sign in signs for tol in tolerances
            for m in ordered_methods(methods) for s in solvers]


#: artifacts built from single cells (the others read the sweep's tidy table)
CELL_ARTIFACTS = ("table3", "table4", "table5", "findings", "fig6", "fig7", "fig8")


def artifact_cells(artifact: str, methods: Sequence[str], solvers: Sequence[str] = SOLVERS,
                   problem: str = "cdpr") -> list[dict]:
    """The exact cells an artifact reads (the Snakemake rule's input, and the tests')."""
    ref = dict(REFERENCE, problem=problem)
    if artifact in ("table3", "table4"):
        return table_cells([TABLE_OBJECTIVE[artifact]], methods, solvers, problem=problem)
    if artifact == "findings":
        return table_cells(["tension", "tension_rate"], methods, solvers, problem=problem)
    if artifact == "table5":
        return [cell(o, "hermite_simpson", ref["solver"], sign, ref["tolerances"], ref["N"], problem)
                for sign in SIGNS for o in ("tension", "tension_rate")]
    if artifact in ("fig6", "fig7"):
        objective = "tension" if artifact == "fig6" else "tension_rate"
        return [cell(objective, m, **{k: ref[k] for k in ("solver", "cable_sign", "tolerances", "N")},
                     problem=problem) for m in ordered_methods(methods)]
    if artifact == "fig8":
        return [cell(o, "hermite_simpson", ref["solver"], ref["cable_sign"], ref["tolerances"], ref["N"], problem)
                for o in ("tension", "tension_rate")]
    raise ValueError(f"unknown artifact '{artifact}'; choose one of: {', '.join(CELL_ARTIFACTS)}")


def artifact_paths(artifact: str, results: str, methods: Sequence[str], solvers: Sequence[str] = SOLVERS,
                   suffix: str = ".json", problem: str = "cdpr") -> list[str]:
    """The record (``.json``) or trajectory (``.npz``) files of ``artifact_cells`` under ``results``:
    the input list of the artifact's Snakemake rule."""
    return [f"{results}/" + CELL_PATH.format(**c)[: -len(".json")] + suffix
            for c in artifact_cells(artifact, list(methods), list(solvers), problem)]


# --- loading ---------------------------------------------------------------------------
def record_row(rec: Mapping) -> dict:
    """One tidy row: the flat record (``methods.tables.flatten_record``, with the ``prov_``
    columns) plus the assumptions that live only in the nested parameter tree."""
    row = flatten_record(dict(rec))
    params = rec.get("parameters") or {}
    ocp, inertia = params.get("ocp") or {}, params.get("inertia") or {}
    for key, src in (("F_allow", ocp), ("t_f", ocp), ("m", inertia), ("g", inertia)):
        row.setdefault(key, src.get(key))
    prov = rec.get("provenance") or {}
    row.setdefault("prov_cpu_count", prov.get("cpu_count"))
    row.setdefault("prov_omp_threads", (prov.get("threads") or {}).get("OMP_NUM_THREADS"))
    return row


def load_runs(paths: Iterable[str | Path]) -> pd.DataFrame:
    """The records at ``paths`` as a tidy table (null floats -> NaN), with ``record_path``."""
    rows = []
    for p in paths:
        row = record_row(read_record(p))
        row["record_path"] = str(p)
        rows.append(row)
    runs = pd.DataFrame(rows)
    if len(runs):
        runs["N"] = runs["N"].astype(int)
        runs["success"] = runs["success"].fillna(False).astype(bool)
    return runs


def load_trajectories(paths: Iterable[str | Path]) -> dict[tuple, dict]:
    """{cell key: arrays} for the NPZ beside each record (records without one are skipped)."""
    out = {}
    for p in paths:
        npz = arrays_path(p)
        if npz.is_file():
            rec = read_record(p)
            out[tuple(rec[k] for k in KEYS)] = read_arrays(npz)
    return out


def load_paper_values(path: str | Path) -> pd.DataFrame:
    """reference_values.csv, with our method name beside the paper's (gpops2 -> lgr)."""
    paper = pd.read_csv(path)
    paper["method_ours"] = paper["method"].map(PAPER_METHOD_NAMES).fillna(paper["method"])
    return paper


def paper_value(paper: pd.DataFrame, table: str, method: str, quantity: str) -> float:
    hit = paper[(paper["table"] == table) & (paper["method_ours"] == method) & (paper["quantity"] == quantity)]
    return float(hit["value"].iloc[0]) if len(hit) else math.nan


def paper_hardware(paper: pd.DataFrame) -> str:
    """The paper's machine, from the note that names it (the part before the first ';')."""
    for note in paper["note"].dropna():
        if "GHz" in note:
            return note.split(";")[0].strip()
    return "not stated"


def our_hardware(runs: pd.DataFrame) -> str:
    cpus = sorted({str(c) for c in runs.get("prov_cpu_model", pd.Series(dtype=object)).dropna()})
    counts = sorted({int(c) for c in runs.get("prov_cpu_count", pd.Series(dtype=float)).dropna()})
    threads = sorted({str(c) for c in runs.get("prov_omp_threads", pd.Series(dtype=object)).dropna()})
    text = " / ".join(cpus) if cpus else "CPU not recorded"
    if counts:
        text += f", {'/'.join(map(str, counts))} logical CPUs"
    if threads:
        text += f", BLAS/OpenMP threads pinned to {'/'.join(threads)}"
    return text


def select(runs: pd.DataFrame, **crit) -> pd.DataFrame:
    """Rows of ``runs`` matching every ``column=value``."""
    if not len(runs):
        return runs
    mask = np.ones(len(runs), dtype=bool)
    for k, v in crit.items():
        mask &= (runs[k] == v).to_numpy()
    return runs[mask]


def one(runs: pd.DataFrame, **crit) -> pd.Series | None:
    hit = select(runs, **crit)
    return None if hit.empty else hit.iloc[0]


def get_run(runs: pd.DataFrame, objective: str, method: str, solver: str = "casadi_ipopt", cable_sign: str = "paper",
            tolerances: str = "tight", N: int = PAPER_N) -> pd.Series | None:
    return one(runs, objective=objective, method=method, solver=solver, cable_sign=cable_sign,
               tolerances=tolerances, N=N)


def _f(v) -> float:
    try:
        v = float(v)
    except (TypeError, ValueError):
        return math.nan
    return v


def _ok(r) -> bool:
    return r is not None and bool(r["success"])


# --- number formatting -----------------------------------------------------------------
def fmt(v, kind: str = "g4") -> str:
    """Numbers for the tables: ``time`` (3 significant), ``cost`` (4 significant, fixed where
    it reads better), ``ratio``, ``pct`` (signed, 1 decimal), ``g4``."""
    v = _f(v)
    if not math.isfinite(v):
        return "n/a"
    if kind == "time":
        return f"{v:.3g}"
    if kind == "ratio":
        return f"{v:.3g}"
    if kind == "pct":
        return f"{v:+.1f}" if abs(v) < 1e4 else f"{v:+.3g}"
    if kind == "cost":
        return f"{v:.1f}" if 100 <= abs(v) < 1e6 else f"{v:.4g}"
    if kind == "paper":  # the paper's own digits
        return f"{v:g}"
    return f"{v:.4g}"


FAIL_MARK = "‡"


# --- Tables 3 and 4 --------------------------------------------------------------------
def comparison_table(runs: pd.DataFrame, paper: pd.DataFrame, table: str, methods: Sequence[str] | None = None,
                     solvers: Sequence[str] = SOLVERS, signs: Sequence[str] = SIGNS,
                     tolerances: Sequence[str] = TOLERANCE_SETTINGS, N: int = PAPER_N) -> pd.DataFrame:
    """Table 3 or 4 in long form: one row per (cable sign, tolerances, method, solver).

    ``runtime_ratio`` = our median solve time / the paper's runtime; ``cost_diff_pct`` =
    100 (our cost - the paper's) / the paper's. Methods the paper does not have get
    ``in_paper = False`` and no paper values. A cell without a record has status "missing".
    """
    objective = TABLE_OBJECTIVE[table]
    if methods is None:
        methods = select(runs, objective=objective)["method"].unique() if len(runs) else PAPER_METHODS
    rows = []
    for sign in signs:
        for tol in tolerances:
            for m in ordered_methods(methods):
                p_rt, p_cost = paper_value(paper, table, m, "runtime"), paper_value(paper, table, m, "cost")
                for s in solvers:
                    r = get_run(runs, objective, m, s, sign, tol, N)
                    t_solve = _f(r["t_solve_s"]) if r is not None else math.nan
                    cost = _f(r["cost"]) if r is not None else math.nan
                    rows.append(dict(
                        table=table, objective=objective, cable_sign=sign, tolerances=tol, N=N, method=m,
                        label=method_label(m), in_paper=m in PAPER_METHODS, solver=s,
                        status="missing" if r is None else str(r["status"]),
                        success=_ok(r),
                        t_solve_s=t_solve,
                        t_solve_min_s=_f(r["t_solve_min_s"]) if r is not None else math.nan,
                        t_solve_max_s=_f(r["t_solve_max_s"]) if r is not None else math.nan,
                        t_build_s=_f(r["t_build_s"]) if r is not None else math.nan,
                        repeats=_f(r["repeats"]) if r is not None else math.nan,
                        max_violation=_f(r["max_violation"]) if r is not None else math.nan,
                        cost=cost, paper_runtime_s=p_rt, paper_cost=p_cost,
                        runtime_ratio=t_solve / p_rt if math.isfinite(p_rt) and p_rt > 0 else math.nan,
                        cost_diff_pct=100.0 * (cost - p_cost) / p_cost if math.isfinite(p_cost) and p_cost else math.nan,
                    ))
    return pd.DataFrame(rows)


def _unique(runs: pd.DataFrame, col: str) -> list:
    if col not in runs.columns:
        return []
    vals = [v for v in runs[col].tolist() if v is not None and not (isinstance(v, float) and math.isnan(v))]
    return sorted(set(vals), key=str)


def _num(v) -> str:
    v = _f(v)
    return f"{v:g}" if math.isfinite(v) else "n/a"


def _joined(vals, unit="") -> str:
    return " / ".join(f"{_num(v)}{unit}" for v in vals) if vals else "not recorded"


def assumptions(runs: pd.DataFrame, methods: Sequence[str] | None = None) -> list[str]:
    """The assumptions in force for these records, one sentence each, read from them."""
    out = []
    signs = _unique(runs, "cable_sign")
    out.append("Cable sign: " + "; ".join(f"`{s}`: {SIGN_TEXT.get(s, s)}" for s in signs)
               + (" (one block each)" if len(signs) > 1 else "") + ".")
    kins = _unique(runs, "kinematics")
    out.append("Kinematics: " + "; ".join(f"`{k}`, {KINEMATICS_TEXT.get(k, k)}" for k in kins) + ".")
    out.append(f"Cable tensions: F_allow = {_joined(_unique(runs, 'F_allow'), ' N')} ≤ T_i ≤ T_max = "
               f"{_joined(_unique(runs, 'T_max'), ' N')} (the paper gives the lower bound only).")
    out.append(f"Cylinder force: {_joined(_unique(runs, 'Fz_min'), ' N')} ≤ F_z ≤ "
               f"{_joined(_unique(runs, 'Fz_max'), ' N')} (the paper gives no bounds; F_z is in no cost).")
    out.append(f"Inertia: m = {_joined(_unique(runs, 'm'), ' kg')}, I = {_joined(_unique(runs, 'I'), ' kg m²')} "
               "(the paper prints \"I = I\").")
    ns, tfs = _unique(runs, "N"), _unique(runs, "t_f")
    out.append(f"Mesh: N = {_joined(ns)} uniform nodes on [0, {_joined(tfs)}] s "
               "(B-spline: N control points per variable).")
    methods = ordered_methods(methods if methods is not None else _unique(runs, "method"))
    quad = []
    for m in methods:
        text = QUADRATURE.get(m, "see its module")
        sub = select(runs, method=m) if len(runs) else runs
        if m == "bspline":
            text += f"; degree p = {_joined(_unique(sub, 'degree'))}"
            opts = [o for o in _unique(sub, "method_options") if o]
            if opts:
                text += f", {', '.join(opts)}"
        if m == "lgr":
            segs = _unique(sub, "segments")
            text += f"; segments = {_joined(segs) if segs else '1'}"
        quad.append(f"{method_label(m)}: {text}")
    if quad:
        out.append("Quadrature of the cost and where the bounds hold: " + "; ".join(quad) + ".")
    tol_parts = []
    for tol in _unique(runs, "tolerances"):
        opts = TOLERANCES.get(tol, {})
        tol_parts.append(f"`{tol}`: " + "; ".join(
            f"{fam.upper() if fam == 'slsqp' else 'IPOPT'} " + ", ".join(f"{k} = {v:g}" for k, v in o.items())
            for fam, o in opts.items()))
    if tol_parts:
        out.append("Tolerances: " + " | ".join(tol_parts)
                   + " (`paper` stands in for fmincon's TolX = TolFun = 1e-3, MaxIter = 30000).")
    reps = _unique(runs, "repeats")
    out.append(f"Timing: solve time is the median of R = {_joined(reps)} solves after one warm-up solve, "
               "build time (transcription, model, derivatives) apart; Python start-up and imports not counted.")
    return out


def _mark(text: str, ok: bool) -> str:
    return text if ok else f"{text}{FAIL_MARK}"


TABLE_TITLE = {
    "table3": "Table 3: minimum tension (J1, objective `tension`)",
    "table4": "Table 4: minimum tension rate (J2, objective `tension_rate`)",
}
COST_UNIT = {"tension": "N² s", "tension_rate": "N²/s"}


def _block_title(sign: str, tol: str) -> str:
    sign_part = "the paper's equations" if sign == "paper" else "sensitivity: the other cable sign"
    tol_part = "the paper's stopping rules" if tol == "paper" else "converged"
    return f"cable sign `{sign}` ({sign_part}), tolerances `{tol}` ({tol_part})"


def _failed_cells(long: pd.DataFrame) -> list[str]:
    bad = long[~long["success"]]
    return [f"{r.label} / {r.solver} / sign `{r.cable_sign}` / tolerances `{r.tolerances}`: status \"{r.status}\""
            + (f", max violation {r.max_violation:.2g}" if math.isfinite(r.max_violation) else "")
            for r in bad.itertuples()]


def comparison_notes(long: pd.DataFrame, runs: pd.DataFrame, paper: pd.DataFrame) -> list[str]:
    notes = []
    failed = _failed_cells(long)
    if failed:
        notes.append(f"{FAIL_MARK} the run did not succeed (solver not converged, or max violation > 1e-6): "
                     + "; ".join(failed) + ".")
    else:
        notes.append(f"Every run in this table succeeded (no {FAIL_MARK} marks).")
    extra = [method_label(m) for m in long.loc[~long["in_paper"], "method"].unique()]
    if extra:
        notes.append(f"Rows marked *not in the paper* ({', '.join(extra)}) are this project's additions; "
                     "they have no paper values.")
    notes.append("Ours: solve = median solver wall time (s), build = building the NLP (s), cost = the NLP's "
                 "own objective value; solve/paper = our solve time / the paper's runtime; "
                 "Δcost = (ours − paper) / paper in percent.")
    notes.append(f"Hardware. Paper: {paper_hardware(paper)}. Ours: {our_hardware(runs)}. Runtimes "
                 "measured on different machines, with different software, compare only as orders of "
                 "magnitude; what counts is the ratio between methods within one run (one column here).")
    return notes


def comparison_markdown(long: pd.DataFrame, runs: pd.DataFrame, paper: pd.DataFrame) -> str:
    table = long["table"].iloc[0]
    objective = long["objective"].iloc[0]
    solvers = list(dict.fromkeys(long["solver"]))
    unit = COST_UNIT.get(objective, "")
    lines = [f"# {TABLE_TITLE.get(table, table)}, N = {long['N'].iloc[0]}: the paper beside this run", ""]
    lines.append(f"Cost unit: {unit}. Paper values: Badrikouhi & Bamdad (2024), {table.replace('table', 'Table ')}.")
    lines.append("")
    head = ["Method", "paper runtime (s)", "paper cost"]
    for s in solvers:
        head += [f"{s} solve (s)", "build (s)", "cost", "solve/paper", "Δcost (%)"]
    letter = iter("ABCDEFGHIJKLMNOP")
    for (sign, tol), block in long.groupby(["cable_sign", "tolerances"], sort=False):
        lines += [f"## Block {next(letter)}: {_block_title(sign, tol)}", ""]
        lines.append("| " + " | ".join(head) + " |")
        lines.append("|" + "|".join([":--"] + ["--:"] * (len(head) - 1)) + "|")
        for m, rows in block.groupby("method", sort=False):
            first = rows.iloc[0]
            label = first["label"] if first["in_paper"] else f"{first['label']} (*not in the paper*)"
            cells = [label, fmt(first["paper_runtime_s"], "paper") if first["in_paper"] else "—",
                     fmt(first["paper_cost"], "paper") if first["in_paper"] else "—"]
            for s in solvers:
                r = rows[rows["solver"] == s].iloc[0]
                ok = bool(r["success"])
                cells += [_mark(fmt(r["t_solve_s"], "time"), ok), fmt(r["t_build_s"], "time"),
                          _mark(fmt(r["cost"], "cost"), ok),
                          fmt(r["runtime_ratio"], "ratio") if r["in_paper"] else "—",
                          fmt(r["cost_diff_pct"], "pct") if r["in_paper"] else "—"]
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
    lines += ["Notes:", ""]
    lines += [f"- {n}" for n in comparison_notes(long, runs, paper)]
    lines += ["", "Assumptions in force (read from the records):", ""]
    lines += [f"- {a}" for a in assumptions(runs, list(dict.fromkeys(long["method"])))]
    return "\n".join(lines) + "\n"


# --- LaTeX -----------------------------------------------------------------------------
_TEX_UNICODE = {
    "Δ": r"$\Delta$", "‡": r"$^{\ddagger}$", "≤": r"$\le$", "−": r"$-$", "²": r"$^2$", "×": r"$\times$",
    "ᵀ": r"$^{T}$", "α": r"$\alpha$", "β": r"$\beta$", "Ω": r"$\Omega$", "ū": r"$\bar u$", "L̄": r"$\bar L$",
    "ε": r"$\varepsilon$", "½": r"$\frac{1}{2}$", "∫": r"$\int$", "≈": r"$\approx$", "—": "---", "–": "--", "…": r"\dots{}", "·": r"$\cdot$",
}


def tex_escape(text: str) -> str:
    """Markdown-ish text -> LaTeX: specials escaped, `code` -> \\texttt, *x* -> \\emph, the
    few Unicode symbols used here -> math."""
    out = []
    for ch in str(text):
        if ch in "&%$#_{}":
            out.append("\\" + ch)
        elif ch == "\\":
            out.append(r"\textbackslash{}")
        elif ch == "^":
            out.append(r"\^{}")
        elif ch == "~":
            out.append(r"\~{}")
        elif ch == "|":
            out.append(r"$|$")
        else:
            out.append(ch)
    s = "".join(out)
    for k in sorted(_TEX_UNICODE, key=len, reverse=True):
        s = s.replace(k, _TEX_UNICODE[k])
    s = re.sub(r"`([^`]*)`", r"\\texttt{\1}", s)
    s = re.sub(r"\*([^*]+)\*", r"\\emph{\1}", s)
    return s


def comparison_latex(long: pd.DataFrame, runs: pd.DataFrame, paper: pd.DataFrame) -> str:
    table = long["table"].iloc[0]
    solvers = list(dict.fromkeys(long["solver"]))
    ncol = 3 + 5 * len(solvers)
    lines = [r"% generated by workflow/scripts/paper_table.py from the run records; do not edit; needs booktabs",
             r"\begin{table}[htbp]", r"\centering", r"\scriptsize",
             r"\caption{" + tex_escape(f"{TABLE_TITLE.get(table, table)}, N = {long['N'].iloc[0]}: "
                                       "the paper beside this run") + "}",
             r"\label{tab:" + table + "}",
             r"\begin{tabular}{l" + "rr" + "rrrrr" * len(solvers) + "}", r"\toprule",
             " & \\multicolumn{2}{c}{paper}" + "".join(f" & \\multicolumn{{5}}{{c}}{{{tex_escape(s)}}}"
                                                      for s in solvers) + r" \\",
             r"\cmidrule(lr){2-3}" + "".join(f"\\cmidrule(lr){{{4 + 5 * i}-{8 + 5 * i}}}" for i in range(len(solvers))),
             "Method & runtime (s) & cost" + " & solve (s) & build (s) & cost & solve/paper & $\\Delta$cost (\\%)"
             * len(solvers) + r" \\", r"\midrule"]
    for (sign, tol), block in long.groupby(["cable_sign", "tolerances"], sort=False):
        lines.append(f"\\multicolumn{{{ncol}}}{{l}}{{\\emph{{{tex_escape(_block_title(sign, tol))}}}}} \\\\")
        for m, rows in block.groupby("method", sort=False):
            first = rows.iloc[0]
            label = first["label"] if first["in_paper"] else f"{first['label']} (*not in the paper*)"
            cells = [tex_escape(label), fmt(first["paper_runtime_s"], "paper") if first["in_paper"] else "---",
                     fmt(first["paper_cost"], "paper") if first["in_paper"] else "---"]
            for s in solvers:
                r = rows[rows["solver"] == s].iloc[0]
                ok = bool(r["success"])
                cells += [tex_escape(_mark(fmt(r["t_solve_s"], "time"), ok)), fmt(r["t_build_s"], "time"),
                          tex_escape(_mark(fmt(r["cost"], "cost"), ok)),
                          fmt(r["runtime_ratio"], "ratio") if r["in_paper"] else "---",
                          tex_escape(fmt(r["cost_diff_pct"], "pct")) if r["in_paper"] else "---"]
            lines.append(" & ".join(cells) + r" \\")
        lines.append(r"\midrule")
    lines[-1] = r"\bottomrule"
    lines += [r"\end{tabular}", r"\par\smallskip", r"\begin{minipage}{\linewidth}\raggedright"]
    for n in comparison_notes(long, runs, paper):
        lines.append(tex_escape(n) + r"\par")
    lines.append(r"\smallskip\textbf{Assumptions in force (read from the records).}\par")
    for a in assumptions(runs, list(dict.fromkeys(long["method"]))):
        lines.append(r"\textbullet{} " + tex_escape(a) + r"\par")
    lines += [r"\end{minipage}", r"\end{table}"]
    return "\n".join(lines) + "\n"


# --- Table 5 ---------------------------------------------------------------------------
def cross_evaluation_table(runs: pd.DataFrame, paper: pd.DataFrame, signs: Sequence[str] = SIGNS,
                           method: str = "hermite_simpson", solver: str = REFERENCE["solver"],
                           tolerances: str = REFERENCE["tolerances"], N: int = PAPER_N) -> pd.DataFrame:
    """Table 5 in long form: the solution of each objective evaluated with J1 and J2
    (dense Gauss-Legendre quadrature of the method's own interpolant, the same code for
    every method), beside the paper's values."""
    rows = []
    for sign in signs:
        for objective in ("tension", "tension_rate"):
            r = get_run(runs, objective, method, solver, sign, tolerances, N)
            sub = paper[(paper["table"] == "table5") & (paper["objective"] == objective)]
            p1 = float(sub.loc[sub["quantity"] == "J1", "value"].iloc[0]) if (sub["quantity"] == "J1").any() else math.nan
            p2 = float(sub.loc[sub["quantity"] == "J2", "value"].iloc[0]) if (sub["quantity"] == "J2").any() else math.nan
            j1 = _f(r["J1_dense"]) if r is not None else math.nan
            j2 = _f(r["J2_dense"]) if r is not None else math.nan
            rows.append(dict(table="table5", cable_sign=sign, objective=objective,
                             selection=OBJECTIVE_SYMBOL[objective], method=method, solver=solver,
                             tolerances=tolerances, N=N, status="missing" if r is None else str(r["status"]),
                             success=_ok(r), cost=_f(r["cost"]) if r is not None else math.nan,
                             paper_J1=p1, paper_J2=p2, J1_dense=j1, J2_dense=j2,
                             J1_diff_pct=100 * (j1 - p1) / p1 if math.isfinite(p1) and p1 else math.nan,
                             J2_diff_pct=100 * (j2 - p2) / p2 if math.isfinite(p2) and p2 else math.nan))
    return pd.DataFrame(rows)


def _table5_notes(long: pd.DataFrame, runs: pd.DataFrame) -> list[str]:
    notes = []
    failed = [f"{r.selection} / sign `{r.cable_sign}`: status \"{r.status}\"" for r in long.itertuples()
              if not r.success]
    if failed:
        notes.append(f"{FAIL_MARK} the run did not succeed: " + "; ".join(failed) + ".")
    r0 = long.iloc[0]
    notes.append(f"Ours: the {method_label(r0['method'])} solution ({r0['solver']}, N = {r0['N']}, tolerances "
                 f"`{r0['tolerances']}`) of each objective, evaluated with J1 = ½∫(T1² + T2² + T3²) dt (N² s) and "
                 "J2 = ½∫(dT1/dt² + dT2/dt² + dT3/dt²) dt (N²/s) by dense Gauss-Legendre quadrature of the "
                 "method's own interpolant (the record's J1_dense, J2_dense); Δ = (ours − paper) / paper in percent.")
    return notes


def cross_evaluation_markdown(long: pd.DataFrame, runs: pd.DataFrame) -> str:
    lines = ["# Table 5: cross-evaluation of the Hermite-Simpson solutions (J1 and J2 of each), N = 10", ""]
    head = ["Cost function selection", "paper J1", "paper J2", "ours J1", "ours J2", "ΔJ1 (%)", "ΔJ2 (%)",
            "NLP cost", "status"]
    letter = iter("ABCD")
    for sign, block in long.groupby("cable_sign", sort=False):
        what = "the paper's equations" if sign == "paper" else "sensitivity: the other cable sign"
        lines += [f"## Block {next(letter)}: cable sign `{sign}` ({what})", ""]
        lines.append("| " + " | ".join(head) + " |")
        lines.append("|" + "|".join([":--"] + ["--:"] * (len(head) - 1)) + "|")
        for r in block.itertuples():
            lines.append("| " + " | ".join([
                r.selection, fmt(r.paper_J1, "paper"), fmt(r.paper_J2, "paper"),
                _mark(fmt(r.J1_dense, "cost"), r.success), _mark(fmt(r.J2_dense, "cost"), r.success),
                fmt(r.J1_diff_pct, "pct"), fmt(r.J2_diff_pct, "pct"), fmt(r.cost, "cost"), r.status]) + " |")
        lines.append("")
    lines += ["Notes:", ""] + [f"- {n}" for n in _table5_notes(long, runs)]
    lines += ["", "Assumptions in force (read from the records):", ""]
    lines += [f"- {a}" for a in assumptions(runs, ["hermite_simpson"])]
    return "\n".join(lines) + "\n"


def cross_evaluation_latex(long: pd.DataFrame, runs: pd.DataFrame) -> str:
    lines = [r"% generated by workflow/scripts/paper_table.py from the run records; do not edit; needs booktabs",
             r"\begin{table}[htbp]", r"\centering", r"\small",
             r"\caption{" + tex_escape("Table 5: cross-evaluation of the Hermite-Simpson solutions, N = 10") + "}",
             r"\label{tab:table5}", r"\begin{tabular}{lrrrrrrrl}", r"\toprule",
             r"Selection & paper $J_1$ & paper $J_2$ & ours $J_1$ & ours $J_2$ & $\Delta J_1$ (\%) & "
             r"$\Delta J_2$ (\%) & NLP cost & status \\", r"\midrule"]
    for sign, block in long.groupby("cable_sign", sort=False):
        lines.append(f"\\multicolumn{{9}}{{l}}{{\\emph{{cable sign \\texttt{{{sign}}}}}}} \\\\")
        for r in block.itertuples():
            lines.append(" & ".join([
                tex_escape(r.selection), fmt(r.paper_J1, "paper"), fmt(r.paper_J2, "paper"),
                tex_escape(_mark(fmt(r.J1_dense, "cost"), r.success)),
                tex_escape(_mark(fmt(r.J2_dense, "cost"), r.success)),
                tex_escape(fmt(r.J1_diff_pct, "pct")), tex_escape(fmt(r.J2_diff_pct, "pct")),
                fmt(r.cost, "cost"), tex_escape(r.status)]) + r" \\")
        lines.append(r"\midrule")
    lines[-1] = r"\bottomrule"
    lines += [r"\end{tabular}", r"\par\smallskip", r"\begin{minipage}{\linewidth}\raggedright"]
    lines += [tex_escape(n) + r"\par" for n in _table5_notes(long, runs)]
    lines.append(r"\smallskip\textbf{Assumptions in force (read from the records).}\par")
    lines += [r"\textbullet{} " + tex_escape(a) + r"\par" for a in assumptions(runs, ["hermite_simpson"])]
    lines += [r"\end{minipage}", r"\end{table}"]
    return "\n".join(lines) + "\n"


# --- findings --------------------------------------------------------------------------
CONFIRMED, PARTLY, NOT_CONFIRMED, NO_DATA = "confirmed", "partly confirmed", "not confirmed", "no data"


@dataclass
class Finding:
    source: str  # where the claim comes from ("paper, Table 3 and Sec. 8", "problem.md, finding 3")
    claim: str
    verdict: str
    summary: str  # one plain sentence: what the evidence says
    evidence: list[str] = field(default_factory=list)


def _pv(paper: pd.DataFrame | None, table: str, method: str, quantity: str, objective: str | None = None) -> str:
    """A paper value as the paper prints it (from reference_values.csv), or '?' without it."""
    if paper is None:
        return "?"
    hit = paper[(paper["table"] == table) & (paper["quantity"] == quantity)]
    hit = hit[hit["objective"] == objective] if objective else hit[hit["method_ours"] == method]
    return fmt(hit["value"].iloc[0], "paper") if len(hit) else "?"


def _pf(paper, table, method, quantity, objective=None) -> float:
    v = _pv(paper, table, method, quantity, objective)
    return float(v) if v != "?" else math.nan


def _verdict(n_yes: int, n_total: int) -> str:
    if n_total == 0:
        return NO_DATA
    return CONFIRMED if n_yes == n_total else (PARTLY if n_yes else NOT_CONFIRMED)


def _settings(runs: pd.DataFrame, objective: str, sign: str = "paper", N: int = PAPER_N) -> list[tuple[str, str]]:
    sub = select(runs, objective=objective, cable_sign=sign, N=N)
    if sub.empty:
        return []
    pairs = sub[["solver", "tolerances"]].drop_duplicates().itertuples(index=False)
    order = {s: i for i, s in enumerate(SOLVERS)}
    return sorted(((p.solver, p.tolerances) for p in pairs), key=lambda p: (order.get(p[0], 99), p[0], p[1]))


def _ms(t) -> str:
    return f"{1e3 * _f(t):.3g} ms"


def _status_text(r) -> str:
    if r is None:
        return "missing"
    if _ok(r):
        return "succeeded"
    viol = _f(r.get("max_violation", math.nan))
    return f"did not succeed ({r['status']}" + (f"; max violation {viol:.2g})" if math.isfinite(viol) else ")")


def finding_hs_fastest(runs: pd.DataFrame, objective: str = "tension", rivals: Sequence[str] = ("lgr", "bspline"),
                       source: str = "paper, Table 3, Sec. 8 and Sec. 9", claim: str | None = None,
                       paper: pd.DataFrame | None = None) -> Finding:
    """Is Hermite-Simpson's median solve time below each rival's, per (solver, tolerances)?"""
    table = "table3" if objective == "tension" else "table4"
    times = ", ".join(f"{method_label(m)} {_pv(paper, table, m, 'runtime')} s" for m in ("hermite_simpson", *rivals))
    if claim is None:
        claim = (f"Hermite-Simpson is the fastest method ({OBJECTIVE_SYMBOL[objective]}, paper: {times})."
                 if len(rivals) > 1 else
                 f"Under {OBJECTIVE_SYMBOL[objective]}, Hermite-Simpson is faster than "
                 f"{method_label(rivals[0])} (paper: {times}).")
    ev, yes, total = [], 0, 0
    for solver, tol in _settings(runs, objective):
        hs = get_run(runs, objective, "hermite_simpson", solver, "paper", tol)
        others = {m: get_run(runs, objective, m, solver, "paper", tol) for m in rivals}
        others = {m: r for m, r in others.items() if _ok(r)}
        if hs is None or not others:
            continue
        total += 1
        times = {m: _f(r["t_solve_s"]) for m, r in others.items()}
        t_hs = _f(hs["t_solve_s"]) if _ok(hs) else math.inf
        fastest = min(times, key=times.get)
        won = _ok(hs) and t_hs < times[fastest]
        yes += won
        parts = ", ".join(f"{method_label(m)} {_ms(t)}" for m, t in times.items())
        rel = (f"fastest, {times[fastest] / t_hs:.3g}× quicker than {method_label(fastest)}" if won else
               (f"{t_hs / times[fastest]:.3g}× slower than {method_label(fastest)}" if _ok(hs)
                else f"HS {_status_text(hs)}"))
        if _ok(hs):  # do the min-max ranges of the repeats overlap? then the order is within the noise
            r_best = others[fastest]
            lo_hs, hi_hs = _f(hs["t_solve_min_s"]), _f(hs["t_solve_max_s"])
            lo_b, hi_b = _f(r_best["t_solve_min_s"]), _f(r_best["t_solve_max_s"])
            if all(map(math.isfinite, (lo_hs, hi_hs, lo_b, hi_b))) and lo_hs <= hi_b and lo_b <= hi_hs:
                rel += " (the min-max ranges of the repeats overlap: within the run-to-run spread)"
        tot = {m: _f(r["t_solve_s"]) + _f(r["t_build_s"]) for m, r in others.items()}
        tot_hs = _f(hs["t_solve_s"]) + _f(hs["t_build_s"]) if _ok(hs) else math.inf
        ev.append(f"{solver}, tolerances `{tol}`: Hermite-Simpson {_ms(t_hs) if _ok(hs) else _status_text(hs)} vs "
                  f"{parts}: HS {rel}; with build time added HS is "
                  f"{'the fastest' if tot_hs < min(tot.values()) else 'not the fastest'} "
                  f"({_ms(tot_hs)} vs best rival {_ms(min(tot.values()))}).")
    verdict = _verdict(yes, total)
    summary = {CONFIRMED: "Hermite-Simpson has the lowest median solve time in every solver/tolerance setting.",
               PARTLY: f"Hermite-Simpson is the fastest in {yes} of {total} solver/tolerance settings only.",
               NOT_CONFIRMED: "Not confirmed: Hermite-Simpson is never the fastest here; the evidence contradicts "
                              "the paper's ranking.",
               NO_DATA: "No records to compare."}[verdict]
    return Finding(source, claim, verdict, summary, ev)


def finding_hs_cost_below_bspline(runs: pd.DataFrame, paper: pd.DataFrame | None = None) -> Finding:
    ev, yes, total, gaps = [], 0, 0, []
    for solver, tol in _settings(runs, "tension"):
        hs, bs = (get_run(runs, "tension", m, solver, "paper", tol) for m in ("hermite_simpson", "bspline"))
        if not (_ok(hs) and _ok(bs)):
            if hs is not None and bs is not None:
                ev.append(f"{solver}, `{tol}`: not compared (HS {_status_text(hs)}, B-spline {_status_text(bs)}).")
            continue
        total += 1
        c_hs, c_bs = _f(hs["cost"]), _f(bs["cost"])
        yes += c_hs < c_bs
        gaps.append(100 * (c_hs - c_bs) / c_bs)
        line = (f"{solver}, tolerances `{tol}`: J1 Hermite-Simpson {c_hs:.2f} vs B-spline {c_bs:.2f} "
                f"({100 * (c_hs - c_bs) / c_bs:+.2f} %)")
        lgr = get_run(runs, "tension", "lgr", solver, "paper", tol)
        if _ok(lgr):
            line += f"; LGR {_f(lgr['cost']):.2f}"
        ev.append(line + ".")
    p_hs, p_lgr, p_bs = (_pf(paper, "table3", m, "cost") for m in PAPER_METHODS)
    p_gap = 100 * (p_hs - p_bs) / p_bs
    ev.append(f"Paper: Hermite-Simpson {fmt(p_hs, 'paper')}, LGR (GPOPS-II) {fmt(p_lgr, 'paper')}, B-spline "
              f"{fmt(p_bs, 'paper')} (HS {fmt(p_gap, 'pct')} % against B-spline).")
    verdict = _verdict(yes, total)
    largest = max((abs(g) for g in gaps), default=math.nan)
    summary = {CONFIRMED: f"Hermite-Simpson's J1 is below B-spline's in every setting, by at most {largest:.2g} % "
                          f"(the paper: {abs(p_gap):.2g} %).",
               PARTLY: f"Hermite-Simpson's J1 is below B-spline's in {yes} of {total} settings, by at most "
                       f"{largest:.2g} % either way (the paper: {abs(p_gap):.2g} %).",
               NOT_CONFIRMED: "Not confirmed: B-spline reaches a J1 at or below Hermite-Simpson's here.",
               NO_DATA: "No pair of successful runs to compare."}[verdict]
    return Finding("paper, Table 3 and Sec. 8",
                   f"Hermite-Simpson's J1 is below B-spline's ({fmt(p_hs, 'paper')} vs {fmt(p_bs, 'paper')}).",
                   verdict, summary, ev)


def finding_lgr_fails_j2(runs: pd.DataFrame, factor: float = 10.0, paper: pd.DataFrame | None = None) -> Finding:
    """'GPOPS-II could not minimise J2' (272640): does our LGR fail where the other methods
    succeed, or end above ``factor`` x the best of them?"""
    ev, yes, total = [], 0, 0
    for solver, tol in _settings(runs, "tension_rate"):
        lgr = get_run(runs, "tension_rate", "lgr", solver, "paper", tol)
        if lgr is None:
            continue
        others = {m: _f(r["cost"]) for m in ("hermite_simpson", "bspline")
                  if _ok(r := get_run(runs, "tension_rate", m, solver, "paper", tol))}
        head = f"{solver}, tolerances `{tol}`: LGR J2 = {fmt(lgr['cost'], 'g4')} ({_status_text(lgr)})"
        if not others:
            ev.append(head + "; Hermite-Simpson and B-spline do not succeed here either, so this setting says "
                      "nothing about LGR in particular (not counted).")
            continue
        total += 1
        best = min(others.values())
        failed = (not _ok(lgr)) or _f(lgr["cost"]) > factor * max(best, 1e-12)
        yes += failed
        ev.append(head + "; " + ", ".join(f"{method_label(m)} {fmt(c, 'g4')}" for m, c in others.items())
                  + (" -> LGR fails." if failed else " -> LGR minimises J2 as well as the others."))
    verdict = _verdict(yes, total)
    p_lgr = _pv(paper, "table4", "lgr", "cost")
    summary = {CONFIRMED: "Our LGR method fails on J2 in every setting, as the paper's GPOPS-II did.",
               PARTLY: f"Our LGR method fails on J2 in {yes} of {total} settings.",
               NOT_CONFIRMED: "Refuted for the method: LGR collocation itself minimises J2 to the same level as "
                              f"Hermite-Simpson and B-spline wherever they succeed; the paper's {p_lgr} is a property "
                              "of its GPOPS-II run (set-up, mesh refinement or scaling), not of LGR collocation.",
               NO_DATA: "No LGR records for J2 in a setting where the other methods succeed."}[verdict]
    return Finding("paper, Table 4, Sec. 8 and Sec. 9",
                   f"GPOPS-II (LGR) could not minimise J2 ({p_lgr} vs {_pv(paper, 'table4', 'hermite_simpson', 'cost')} "
                   "for Hermite-Simpson).", verdict, summary, ev)


def finding_hs_j2_vs_bspline(runs: pd.DataFrame, paper: pd.DataFrame | None = None) -> Finding:
    ev, yes, total = [], 0, 0
    for solver, tol in _settings(runs, "tension_rate"):
        hs, bs = (get_run(runs, "tension_rate", m, solver, "paper", tol) for m in ("hermite_simpson", "bspline"))
        if not (_ok(hs) and _ok(bs)):
            continue
        total += 1
        c_hs, c_bs = _f(hs["cost"]), _f(bs["cost"])
        better = c_hs < 0.5 * c_bs  # "significantly": 0.95 vs 10.61 in the paper, a factor of 11
        yes += better
        ev.append(f"{solver}, tolerances `{tol}`: J2 Hermite-Simpson {c_hs:.4g} vs B-spline {c_bs:.4g} "
                  f"(ratio {c_hs / c_bs:.3g}).")
    p_hs, p_bs = _pf(paper, "table4", "hermite_simpson", "cost"), _pf(paper, "table4", "bspline", "cost")
    ev.append(f"Paper: Hermite-Simpson {fmt(p_hs, 'paper')} vs B-spline {fmt(p_bs, 'paper')} "
              f"(ratio {p_hs / p_bs:.2g}).")
    verdict = _verdict(yes, total)
    summary = {CONFIRMED: "Hermite-Simpson's J2 is well below B-spline's (less than half) in every setting.",
               PARTLY: f"Hermite-Simpson's J2 is well below B-spline's in {yes} of {total} settings only.",
               NOT_CONFIRMED: "Not confirmed: under the paper's equations the two methods reach J2 values of the "
                              f"same size; neither reproduces the paper's {fmt(p_hs, 'paper')}.",
               NO_DATA: "No pair of successful runs to compare."}[verdict]
    return Finding("paper, Table 4 and Sec. 8",
                   f"Under J2, Hermite-Simpson is significantly superior to B-spline in cost ({fmt(p_hs, 'paper')} vs "
                   f"{fmt(p_bs, 'paper')}).",
                   verdict, summary, ev)


def _tension_stats(arrays: Mapping | None) -> dict | None:
    """Tension and F_z statistics of one trajectory: on the dense interpolant, and at the NLP points."""
    if arrays is None or np.size(arrays.get("u_dense", [])) == 0:
        return None
    u, t = np.asarray(arrays["u_dense"]), np.asarray(arrays["t_dense"])
    up = np.asarray(arrays["u_points"]) if np.size(arrays.get("u_points", [])) else u
    T = u[:3]
    return dict(max=float(T.max()), min=float(T.min()), mean=float(np.trapezoid(T, t, axis=1).mean() / (t[-1] - t[0])),
                lo=[float(v) for v in T.min(axis=1)], hi=[float(v) for v in T.max(axis=1)],
                Fz_min=float(u[3].min()), Fz_max=float(u[3].max()),
                Fz_pts_min=float(up[3].min()), Fz_pts_max=float(up[3].max()),
                Fz_tv=float(np.abs(np.diff(u[3])).sum()), T_tv=float(np.abs(np.diff(T, axis=1)).sum()))


def _key(objective, method, solver="casadi_ipopt", sign="paper", tol="tight", N=PAPER_N) -> tuple:
    return (objective, method, solver, sign, tol, N)


def finding_j2_higher_tensions(runs: pd.DataFrame, trajectories: Mapping[tuple, Mapping],
                               paper: pd.DataFrame | None = None) -> Finding:
    r1, r2 = get_run(runs, "tension", "hermite_simpson"), get_run(runs, "tension_rate", "hermite_simpson")
    p11, p12, p21, p22 = (_pf(paper, "table5", "hermite_simpson", q, o)
                          for o in ("tension", "tension_rate") for q in ("J1", "J2"))
    claim = ("Minimising J2 gives smaller tension changes but higher tensions than minimising J1 "
             f"(Table 5: J1 of the J2 solution {fmt(p21, 'paper')} vs {fmt(p11, 'paper')}; Fig. 8).")
    src = "paper, Table 5, Fig. 8, Sec. 8 and Sec. 9"
    if not (_ok(r1) and _ok(r2)):
        return Finding(src, claim, NO_DATA, "The two Hermite-Simpson solutions are not both available.",
                       [f"J1 solution {_status_text(r1)}, J2 solution {_status_text(r2)}."])
    s1 = _tension_stats(trajectories.get(_key("tension", "hermite_simpson")))
    s2 = _tension_stats(trajectories.get(_key("tension_rate", "hermite_simpson")))
    j1a, j1b, j2a, j2b = (_f(r1["J1_dense"]), _f(r2["J1_dense"]), _f(r1["J2_dense"]), _f(r2["J2_dense"]))
    ev = [f"J1 of the J1 solution {j1a:.1f}, of the J2 solution {j1b:.1f} ({j1b / j1a:.2f}×; paper {fmt(p11, 'paper')} "
          f"and {fmt(p21, 'paper')}, {p21 / p11:.2f}×).",
          f"J2 of the J1 solution {j2a:.4g}, of the J2 solution {j2b:.4g} (paper {fmt(p12, 'paper')} and "
          f"{fmt(p22, 'paper')})."]
    # (what the paper says of the J2 solution, the measured truth)
    checks = [("its J1 (the squared tensions) is larger", j1b > j1a), ("its J2 (the tension rates) is smaller", j2b < j2a)]
    if s1 and s2:
        ev.append(f"Largest cable tension (dense): {s1['max']:.1f} N under J1 vs {s2['max']:.1f} N under J2; "
                  f"time-averaged tension {s1['mean']:.1f} N vs {s2['mean']:.1f} N.")
        checks += [("its time-averaged tension is higher", s2["mean"] > s1["mean"]),
                   ("its largest tension is higher", s2["max"] > s1["max"])]
    verdict = _verdict(sum(ok for _, ok in checks), len(checks))
    held = [k for k, ok in checks if ok]
    failed = [k for k, ok in checks if not ok]
    if not held:
        summary = "Not confirmed: of the J2 solution, none of these holds: " + "; ".join(failed) + "."
    elif failed:
        summary = (f"Of the J2 solution, compared with the J1 solution: {'; '.join(held)}; but it is not true that "
                   f"{' or that '.join(failed)}.")
    else:
        summary = f"Confirmed: of the J2 solution, compared with the J1 solution: {'; '.join(held)}."
    ev.append("Solutions: Hermite-Simpson, casadi_ipopt, N = 10, cable sign `paper`, tolerances `tight`. The paper's "
              f"J1 ratio ({p21 / p11:.2f}×) is not reproduced: ours is {j1b / j1a:.2f}×.")
    return Finding(src, claim, verdict, summary, ev)


def finding_j2_degenerate_physical(runs: pd.DataFrame, trajectories: Mapping[tuple, Mapping],
                                   tiny: float = 1e-6, rel: float = 1e-2, flat: float = 1.0) -> Finding:
    """problem.md finding 3: under the physical sign J2 -> ~0 with (near) constant tensions.

    A successful run counts as collapsed when its J2 is below ``tiny`` or below ``rel`` x the
    paper-sign J2 of the same method, solver and tolerances, and each tension varies by less
    than ``flat`` N over the horizon."""
    ev, yes, total, levels, refs = [], 0, 0, [], []
    src = "problem.md, finding 3"
    claim = ("Under the physical cable sign J2 is degenerate: it falls to about 0 with constant tensions whose "
             "levels depend on the solver's path; under the paper's sign it does not collapse.")
    methods = ordered_methods(select(runs, objective="tension_rate")["method"].unique()) if len(runs) else []
    for m in methods:
        for solver, tol in _settings(runs, "tension_rate", sign="physical"):
            r = get_run(runs, "tension_rate", m, solver, "physical", tol)
            if r is None:
                continue
            st = _tension_stats(trajectories.get(_key("tension_rate", m, solver, "physical", tol)))
            rp = get_run(runs, "tension_rate", m, solver, "paper", tol)
            line = f"{method_label(m)}, {solver}, `{tol}`: J2 = {fmt(r['cost'], 'g4')}"
            if not _ok(r):
                line += f" ({_status_text(r)}, not counted)"
            if rp is not None:
                line += f" (paper sign: {fmt(rp['cost'], 'g4')})"
            if st:
                line += "; T1, T2, T3 in " + ", ".join(f"[{lo:.1f}, {hi:.1f}]" for lo, hi in zip(st["lo"], st["hi"])) + " N"
                if _ok(r):
                    total += 1
                    ref = _f(rp["cost"]) if _ok(rp) else math.nan
                    small = _f(r["cost"]) < tiny or (math.isfinite(ref) and _f(r["cost"]) < rel * ref)
                    ok = small and max(hi - lo for lo, hi in zip(st["lo"], st["hi"])) < flat
                    yes += ok
                    if ok:
                        levels.append(st["lo"])
                    if math.isfinite(ref):
                        refs.append(ref)
            ev.append(line + ".")
    if levels:
        lv = np.array(levels)
        ev.append(f"The constant levels differ between collapsed runs: T1 from {lv[:, 0].min():.1f} to "
                  f"{lv[:, 0].max():.1f} N, T2 from {lv[:, 1].min():.1f} to {lv[:, 1].max():.1f} N, T3 from "
                  f"{lv[:, 2].min():.1f} to {lv[:, 2].max():.1f} N: the minimum is not unique, and what a run returns "
                  "depends on the method, the solver and its tolerances.")
    verdict = _verdict(yes, total)
    crit = (f"J2 below {tiny:g} or below {100 * rel:g} % of the same run's paper-sign J2, with every tension constant "
            f"to within {flat:g} N")
    keep = (f", while the paper sign keeps J2 at {min(refs):.3g} to {max(refs):.3g} for the same runs" if refs
            else "")
    summary = {CONFIRMED: f"Confirmed: every successful physical-sign J2 run collapses ({crit}){keep}.",
               PARTLY: f"Partly confirmed: {yes} of {total} successful physical-sign J2 runs collapse ({crit}).",
               NOT_CONFIRMED: f"Not confirmed: no physical-sign J2 run collapses ({crit}).",
               NO_DATA: "No physical-sign J2 records with trajectories."}[verdict]
    return Finding(src, claim, verdict, summary, ev)


def finding_midpoint_controls(runs: pd.DataFrame, F_allow: float | None = None) -> Finding:
    """problem.md finding 1: node-only quadrature is not used; report the midpoint effect that remains."""
    src = "problem.md, finding 1"
    claim = ("In separated Hermite-Simpson the midpoint controls are free NLP variables: with node-only quadrature "
             "J1 collapses to 300 (10 nodes' worth of 10 N).")
    hs, hc = get_run(runs, "tension", "hermite_simpson"), get_run(runs, "tension", "hermite_simpson_compressed")
    ev = ["This project never uses node-only quadrature: separated Hermite-Simpson integrates the cost with "
          "Simpson's rule h/6 (L_k + 4 L̄_k + L_k+1), which includes the midpoint controls, and imposes the control "
          "bounds and path constraints at the midpoints too; the compressed form ties ū_k = (u_k + u_k+1)/2."]
    if not (_ok(hs) and _ok(hc)):
        return Finding(src, claim, NO_DATA, "The separated and compressed J1 runs are not both available.", ev)
    fa = F_allow if F_allow is not None else _f(hs.get("F_allow", 10.0))
    if not math.isfinite(fa):
        fa = 10.0
    t_f = _f(hs.get("t_f", 2.0)) if math.isfinite(_f(hs.get("t_f", 2.0))) else 2.0
    floor = 0.5 * 3 * fa ** 2 * t_f
    c_s, c_c = _f(hs["cost"]), _f(hc["cost"])
    ev.append(f"J1 (casadi_ipopt, N = 10, sign `paper`, `tight`): separated {c_s:.2f}, compressed {c_c:.2f} "
              f"({100 * (c_s - c_c) / c_c:+.2f} %); the all-at-the-bound floor ½·3·F_allow²·t_f = {floor:.0f} is "
              "not reached, so the midpoints do not carry the effort.")
    dips = []
    for m in ordered_methods(select(runs, objective="tension", cable_sign="paper", solver="casadi_ipopt",
                                    tolerances="tight", N=PAPER_N)["method"].unique()):
        r = get_run(runs, "tension", m)
        if _ok(r):
            dips.append(f"{method_label(m)} {_f(r['min_tension_nodes']):.3f} / {_f(r['min_tension_dense']):.3f} N")
    ev.append(f"min T at the NLP points / on the dense grid (J1, bound F_allow = {fa:g} N): " + "; ".join(dips) + ".")
    dip = _f(hs["min_tension_dense"])
    ev.append(f"Separated Hermite-Simpson's quadratic control interpolant through u_k, ū_k, u_k+1 dips to {dip:.3f} N "
              f"between the points, {fa - dip:.3f} N below the bound that holds at every node and midpoint; the "
              f"compressed form's linear interpolant stays at {_f(hc['min_tension_dense']):.3f} N.")
    collapsed = abs(c_s - floor) < 1e-3 * floor
    below = dip < fa - 1e-6
    verdict = CONFIRMED if (not collapsed and below) else (PARTLY if not collapsed else NOT_CONFIRMED)
    summary = ("The node-only collapse is avoided by construction (Simpson quadrature and bounds at the midpoints); "
               "what remains of the midpoint freedom is a small cost difference to the compressed form and a dip of "
               "the interpolated tension below F_allow between the points." if verdict == CONFIRMED else
               "The midpoint effect is avoided; the interpolated tension does not dip below the bound."
               if verdict == PARTLY else "The separated form sits at the node-only floor: the collapse is present.")
    return Finding(src, claim, verdict, summary, ev)


def finding_fz_bounds(runs: pd.DataFrame, trajectories: Mapping[tuple, Mapping]) -> Finding:
    src = "problem.md, finding 2"
    claim = "F_z appears in no cost, so with bounds it runs from bound to bound."
    ev, yes, total, misses = [], 0, 0, []
    for objective in ("tension", "tension_rate"):
        for m in ordered_methods(select(runs, objective=objective, solver="casadi_ipopt", cable_sign="paper",
                                        tolerances="tight", N=PAPER_N)["method"].unique() if len(runs) else []):
            r = get_run(runs, objective, m)
            st = _tension_stats(trajectories.get(_key(objective, m)))
            if not (_ok(r) and st):
                continue
            lo, hi = _f(r["Fz_min"]), _f(r["Fz_max"])
            tol = 1e-3 * (hi - lo)
            touch = [abs(st["Fz_pts_min"] - lo) < tol, abs(st["Fz_pts_max"] - hi) < tol]
            total += 1
            yes += all(touch)
            if not all(touch):
                misses.append(f"{OBJECTIVE_SYMBOL[objective]} {method_label(m)}")
            out = max(lo - st["Fz_min"], st["Fz_max"] - hi, 0.0)
            ev.append(f"{OBJECTIVE_SYMBOL[objective]}, {method_label(m)}: F_z at the NLP points in "
                      f"[{st['Fz_pts_min']:.1f}, {st['Fz_pts_max']:.1f}] N (bounds [{lo:g}, {hi:g}] N, "
                      f"{'both bounds reached' if all(touch) else 'lower bound reached' if touch[0] else 'upper bound reached' if touch[1] else 'no bound reached'}); "
                      f"dense interpolant in [{st['Fz_min']:.1f}, {st['Fz_max']:.1f}] N"
                      + (f", leaving the bounds by up to {out:.1f} N between the points." if out > tol else "."))
    ev.append("casadi_ipopt, N = 10, cable sign `paper`, tolerances `tight`.")
    verdict = _verdict(yes, total)
    summary = {CONFIRMED: "Confirmed: at the NLP points F_z switches between its two bounds in every solution (the "
                          "bounds shape the solution, so they are part of the problem); where a method's control "
                          "interpolant is a polynomial through those points it overshoots the bounds between them.",
               PARTLY: f"Partly confirmed: F_z reaches both bounds at the NLP points in {yes} of {total} solutions; "
                       f"not in: {'; '.join(misses)}.",
               NOT_CONFIRMED: "F_z does not reach both bounds in any solution here.", NO_DATA: "No trajectories."}[verdict]
    return Finding(src, claim, verdict, summary, ev)


def finding_hs_most_accurate(runs: pd.DataFrame) -> Finding:
    """'Hermite-Simpson is the most accurate' (Sec. 9): the smallest dense dynamics defect of the three."""
    src = "paper, Sec. 9"
    claim = "Hermite-Simpson is the most accurate of the three methods."
    ev, yes, total = [], 0, 0
    for objective in ("tension", "tension_rate"):
        rows = {m: get_run(runs, objective, m) for m in PAPER_METHODS}
        rows = {m: r for m, r in rows.items() if _ok(r)}
        if "hermite_simpson" not in rows or len(rows) < 2:
            continue
        total += 1
        d = {m: _f(r["defect_max"]) for m, r in rows.items()}
        e = {m: _f(r["resim_final_err"]) for m, r in rows.items()}
        best = min(d, key=d.get)
        yes += best == "hermite_simpson"
        ev.append(f"{OBJECTIVE_SYMBOL[objective]}: max dense defect " + ", ".join(f"{method_label(m)} {v:.3g}" for m, v in d.items())
                  + "; re-simulation final-state error " + ", ".join(f"{method_label(m)} {v:.2g}" for m, v in e.items())
                  + f" -> smallest defect: {method_label(best)}.")
        extra = {m: _f(r["defect_max"]) for m in ("hermite_simpson_compressed", "trapezoid")
                 if _ok(r := get_run(runs, objective, m))}
        if extra:
            ev.append(f"{OBJECTIVE_SYMBOL[objective]}, not in the paper: " + ", ".join(
                f"{method_label(m)} {v:.3g}" for m, v in extra.items()) + ".")
    ev.append("casadi_ipopt, N = 10, cable sign `paper`, tolerances `tight`; defect = max over a dense grid of "
              "|dx_interp/dt - f(x_interp, u_interp)|, the same code for every method.")
    verdict = _verdict(yes, total)
    summary = {CONFIRMED: "Confirmed among the paper's three methods: Hermite-Simpson has the smallest dense defect "
                          "for both objectives.",
               PARTLY: f"Hermite-Simpson has the smallest dense defect for {yes} of {total} objectives.",
               NOT_CONFIRMED: "Not confirmed: another method has a smaller dense defect than Hermite-Simpson.",
               NO_DATA: "No records."}[verdict]
    return Finding(src, claim, verdict, summary, ev)


def finding_lgr_fz_drastic(runs: pd.DataFrame, trajectories: Mapping[tuple, Mapping]) -> Finding:
    """'In the GPOPS-II method there are drastic changes of the cylinder force' (Sec. 8)."""
    src = "paper, Sec. 8 (Figs. 6 and 7)"
    claim = "GPOPS-II (LGR) gives drastic changes of the cylinder force F_z (J1 and J2)."
    ev, yes, total = [], 0, 0
    for objective in ("tension", "tension_rate"):
        tv = {}
        for m in PAPER_METHODS:
            st = _tension_stats(trajectories.get(_key(objective, m)))
            if _ok(get_run(runs, objective, m)) and st:
                tv[m] = st["Fz_tv"]
        if "lgr" not in tv or len(tv) < 2:
            continue
        total += 1
        top = max(tv, key=tv.get)
        yes += top == "lgr"
        ev.append(f"{OBJECTIVE_SYMBOL[objective]}: total variation of F_z over [0, t_f] (dense) "
                  + ", ".join(f"{method_label(m)} {v:.0f} N" for m, v in tv.items())
                  + f" -> largest: {method_label(top)}.")
    ev.append("casadi_ipopt, N = 10, cable sign `paper`, tolerances `tight`. F_z is in no cost (see the finding "
              "on F_z below).")
    verdict = _verdict(yes, total)
    summary = {CONFIRMED: "Confirmed: LGR's F_z varies the most of the three methods for both objectives.",
               PARTLY: f"LGR's F_z varies the most for {yes} of {total} objectives.",
               NOT_CONFIRMED: "Not confirmed: LGR's F_z does not vary more than the other methods'; F_z is in no "
                              "cost, so every method drives it between (or towards) its bounds.",
               NO_DATA: "No trajectories."}[verdict]
    return Finding(src, claim, verdict, summary, ev)


def finding_bspline_smoother(runs: pd.DataFrame) -> Finding:
    """'The changes of the cable forces are less with B-splines' (Sec. 8, J1): J2 of the J1 solutions."""
    src = "paper, Sec. 8 (Fig. 6)"
    claim = "Under J1, B-spline gives the smoothest cable forces (the smallest changes in time)."
    rows = {m: get_run(runs, "tension", m) for m in PAPER_METHODS}
    rows = {m: r for m, r in rows.items() if _ok(r)}
    if "bspline" not in rows or len(rows) < 2:
        return Finding(src, claim, NO_DATA, "No records.", [])
    j2 = {m: _f(r["J2_dense"]) for m, r in rows.items()}
    best = min(j2, key=j2.get)
    ev = ["J2 (½∫ of the squared tension rates, dense quadrature) of the J1 solutions: "
          + ", ".join(f"{method_label(m)} {v:.4g}" for m, v in j2.items()) + f" -> smoothest: {method_label(best)}.",
          "casadi_ipopt, N = 10, cable sign `paper`, tolerances `tight`."]
    verdict = CONFIRMED if best == "bspline" else NOT_CONFIRMED
    summary = ("Confirmed: B-spline's J1 solution has the smallest tension rates." if verdict == CONFIRMED else
               f"Not confirmed: {method_label(best)}'s J1 solution has smaller tension rates than B-spline's.")
    return Finding(src, claim, verdict, summary, ev)


def finding_cable_sign(runs: pd.DataFrame, big: float = 10.0, paper: pd.DataFrame | None = None) -> Finding:
    """problem.md finding 4: J1 under both signs."""
    src = "problem.md, finding 4"
    costs = [_pf(paper, "table3", m, "cost") for m in PAPER_METHODS]
    p_range = (min(costs), max(costs)) if paper is not None else (math.nan, math.nan)
    claim = ("The cable sign moves J1 by tens of percent (347 physical vs 417 paper sign, Hermite-Simpson, N = 10), "
             "against the paper's " + "-".join(fmt(v, "paper") for v in p_range) + ".")
    ev, moves = [], []
    methods = ordered_methods(select(runs, objective="tension")["method"].unique()) if len(runs) else []
    for m in methods:
        rp, rf = get_run(runs, "tension", m, cable_sign="paper"), get_run(runs, "tension", m, cable_sign="physical")
        if _ok(rp) and _ok(rf):
            d = 100 * (_f(rf["cost"]) - _f(rp["cost"])) / _f(rp["cost"])
            moves.append(d)
            ev.append(f"{method_label(m)}: J1 = {_f(rp['cost']):.1f} (sign `paper`) vs {_f(rf['cost']):.1f} "
                      f"(sign `physical`), {d:+.1f} %.")
    if not moves:
        return Finding(src, claim, NO_DATA, "No J1 pairs under both signs.", ev)
    ev.append(f"casadi_ipopt, N = 10, tolerances `tight`. Paper (Table 3): {fmt(p_range[0], 'paper')} to "
              f"{fmt(p_range[1], 'paper')}.")
    largest = max(abs(d) for d in moves)
    verdict = CONFIRMED if largest >= big else (PARTLY if largest >= 1 else NOT_CONFIRMED)
    summary = (f"The cable sign moves J1 by up to {largest:.0f} %, more than the spread between the paper's methods; "
               "a reproduction of Table 3 must state which sign it uses." if verdict != NOT_CONFIRMED else
               "The cable sign hardly moves J1 here.")
    return Finding(src, claim, verdict, summary, ev)


def all_findings(runs: pd.DataFrame, trajectories: Mapping[tuple, Mapping], paper: pd.DataFrame | None = None
                 ) -> list[Finding]:
    """Every claim, in the order of findings.md: the paper's, then problem.md's."""
    return [
        finding_hs_fastest(runs, paper=paper),
        finding_hs_fastest(runs, "tension_rate", rivals=("bspline",), source="paper, Table 4 and Sec. 9",
                           paper=paper),
        finding_hs_cost_below_bspline(runs, paper),
        finding_hs_most_accurate(runs),
        finding_bspline_smoother(runs),
        finding_lgr_fz_drastic(runs, trajectories),
        finding_lgr_fails_j2(runs, paper=paper),
        finding_hs_j2_vs_bspline(runs, paper),
        finding_j2_higher_tensions(runs, trajectories, paper),
        finding_midpoint_controls(runs),
        finding_fz_bounds(runs, trajectories),
        finding_j2_degenerate_physical(runs, trajectories),
        finding_cable_sign(runs, paper=paper),
    ]


def findings_markdown(findings: Sequence[Finding], runs: pd.DataFrame) -> str:
    lines = ["# Findings: the paper's claims and the problem's, checked against this run", "",
             "Generated by `workflow/scripts/findings.py` from the N = 10 run records (every method, every solver, "
             "both tolerance settings, both cable signs); every number below is read from a record or its "
             f"trajectory file by `methods/paper.py`. Hardware: {our_hardware(runs)}. Unless a line says "
             "otherwise: cable sign `paper` (Eq. 16 as printed).", "",
             "| # | claim | source | verdict |", "|--:|:--|:--|:--|"]
    for i, f in enumerate(findings, 1):
        lines.append(f"| {i} | {f.claim} | {f.source} | **{f.verdict}** |")
    lines.append("")
    for i, f in enumerate(findings, 1):
        lines += [f"## {i}. {f.claim}", "", f"*Source:* {f.source}. *Verdict:* **{f.verdict}**. {f.summary}", ""]
        lines += [f"- {e}" for e in f.evidence]
        lines.append("")
    return "\n".join(lines)


# --- figures ---------------------------------------------------------------------------
METHOD_STYLE = {
    "hermite_simpson": {"color": "#1f77b4", "marker": "o", "linestyle": "-"},
    "lgr": {"color": "#d62728", "marker": "s", "linestyle": "--"},
    "bspline": {"color": "#2ca02c", "marker": "^", "linestyle": "-."},
    "trapezoid": {"color": "#9467bd", "marker": "v", "linestyle": ":"},
    "hermite_simpson_compressed": {"color": "#ff7f0e", "marker": "D", "linestyle": (0, (5, 1, 1, 1))},
}
_FALLBACK = [{"color": c, "marker": mk, "linestyle": "-"} for c, mk in
             zip(("#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"), ("P", "X", "*", "h", "<"))]
SOLVER_STYLE = {
    "casadi_ipopt": {"color": "#1f77b4", "marker": "o", "linestyle": "-"},
    "pyomo_ipopt": {"color": "#ff7f0e", "marker": "s", "linestyle": "--"},
    "scipy_slsqp": {"color": "#2ca02c", "marker": "^", "linestyle": "-."},
}
OBJECTIVE_STYLE = {
    "tension": {"color": "#1f77b4", "marker": "o", "linestyle": "-"},
    "tension_rate": {"color": "#d62728", "marker": "s", "linestyle": "--"},
}


def style_for(name: str, table: Mapping[str, dict], others: Sequence[str] = ()) -> dict:
    if name in table:
        return dict(table[name])
    extra = [n for n in others if n not in table]
    idx = extra.index(name) if name in extra else 0
    return dict(_FALLBACK[idx % len(_FALLBACK)])


#: (array, row, y label, scale) of the trajectory panels
CONTROL_PANELS = [("u", 0, "$T_1$ (N)", 1.0), ("u", 1, "$T_2$ (N)", 1.0), ("u", 2, "$T_3$ (N)", 1.0),
                  ("u", 3, "$F_z$ (N)", 1.0)]
STATE_PANELS = [("x", 0, "$z$ (m)", 1.0), ("x", 2, r"$\alpha$ (deg)", 180 / np.pi),
                ("x", 4, r"$\beta$ (deg)", 180 / np.pi)]


@dataclass
class Curve:
    """One solution to draw: its label, line style, trajectory arrays and record row."""
    label: str
    style: dict
    arrays: Mapping
    record: Mapping


def curves_by(runs: pd.DataFrame, trajectories: Mapping[tuple, Mapping], by: str, styles: Mapping[str, dict],
              labels: Mapping[str, str] | None = None, **crit) -> list[Curve]:
    """One curve per value of column ``by`` among the rows matching ``crit``."""
    sub = select(runs, **crit)
    names = list(sub[by].unique()) if len(sub) else []
    if by == "method":
        names = ordered_methods(names)
    out = []
    for name in names:
        r = sub[sub[by] == name].iloc[0]
        arrays = trajectories.get(tuple(r[k] for k in KEYS), {})
        label = (labels or {}).get(name, method_label(name) if by == "method" else name)
        if not _ok(r):
            label += f" (did not succeed: {r['status']})"
        out.append(Curve(label, style_for(name, styles, names), arrays, r))
    return out


def _has(arrays: Mapping, key: str) -> bool:
    return key in arrays and np.size(arrays[key]) > 0


def draw_trajectories(curves: Sequence[Curve], panels: Sequence[tuple], title: str, ncols: int = 2,
                      figsize=(7.2, 6.0), panel_letters: bool = True):
    """Panels of controls/states vs time: the dense interpolant as a line, the NLP points as
    markers, the tension bound F_allow as a grey line in the tension panels."""
    from .plotting import new_figure, style

    with style():
        fig = new_figure(figsize=figsize)
        nrows = int(math.ceil(len(panels) / ncols))
        axes = np.atleast_1d(fig.subplots(nrows, ncols, sharex=True, squeeze=False)).ravel()
        for i, (ax, (kind, row, ylabel, scale)) in enumerate(zip(axes, panels)):
            for c in curves:
                a = c.arrays
                if not _has(a, f"{kind}_dense"):
                    continue
                st = c.style
                ax.plot(a["t_dense"], scale * np.asarray(a[f"{kind}_dense"])[row], color=st["color"],
                        linestyle=st["linestyle"], linewidth=1.3, label=c.label)
                if _has(a, f"{kind}_points"):
                    ax.plot(a["t_points"], scale * np.asarray(a[f"{kind}_points"])[row], linestyle="none",
                            marker=st["marker"], markersize=3.5, color=st["color"], markerfacecolor="none",
                            markeredgewidth=0.9)
            rec = curves[0].record if curves else {}
            if kind == "u" and row < 3:
                fa = _f(rec.get("F_allow", math.nan)) if len(rec) else math.nan
                if math.isfinite(fa):
                    ax.axhline(fa, color="0.35", linewidth=0.9, linestyle=(0, (2, 2)),
                               label=f"bound $F_{{allow}}$ = {fa:g} N")
            if kind == "u" and row == 3 and len(rec):
                for b in (_f(rec.get("Fz_min", math.nan)), _f(rec.get("Fz_max", math.nan))):
                    if math.isfinite(b):
                        ax.axhline(b, color="0.55", linewidth=0.8, linestyle=(0, (1, 2)))
            letter = f"({chr(97 + i)}) " if panel_letters else ""
            ax.set_title(f"{letter}{ylabel.split(' (')[0]}", loc="left")
            ax.set_ylabel(ylabel)
        spare = list(axes[len(panels):])
        for ax in spare:
            ax.axis("off")
        for ax in axes[max(0, len(panels) - ncols):len(panels)]:  # the lowest panel of each column
            ax.set_xlabel("time $t$ (s)")
            ax.xaxis.set_tick_params(labelbottom=True)
        axes[0].set_xlim(0.0, 2.0)
        handles, labels = axes[0].get_legend_handles_labels()
        if handles and spare:  # the legend goes into the empty panel slot
            spare[0].legend(handles, labels, loc="center", frameon=False)
        elif handles:
            fig.legend(handles, labels, loc="outside lower center", ncol=2 if len(handles) > 3 else len(handles),
                       frameon=False)
        fig.suptitle(title, fontsize=9)
    return fig


def _cell_text(rec: Mapping) -> str:
    return (f"{rec['solver']}, N = {rec['N']}, cable sign `{rec['cable_sign']}`, tolerances `{rec['tolerances']}`"
            .replace("`", ""))


def _with_costs(curves: Sequence[Curve], symbol: str) -> list[Curve]:
    for c in curves:
        c.label = f"{c.label}: {symbol} = {fmt(c.record['cost'], 'cost' if symbol == 'J1' else 'g4')}"
    return list(curves)


def fig6(runs: pd.DataFrame, trajectories: Mapping[tuple, Mapping], **ref):
    crit = dict(REFERENCE, objective="tension", **ref)
    curves = _with_costs(curves_by(runs, trajectories, "method", METHOD_STYLE, **crit), "J1")
    sub = curves[0].record if curves else crit
    title = (f"Fig. 6 reproduction: minimum-tension (J1) solutions per method\n{_cell_text(sub)}; "
             "lines: each method's own interpolant, markers: NLP points")
    return draw_trajectories(curves, CONTROL_PANELS, title, figsize=(7.4, 6.4))


def fig7(runs: pd.DataFrame, trajectories: Mapping[tuple, Mapping], **ref):
    crit = dict(REFERENCE, objective="tension_rate", **ref)
    curves = _with_costs(curves_by(runs, trajectories, "method", METHOD_STYLE, **crit), "J2")
    sub = curves[0].record if curves else crit
    title = (f"Fig. 7 reproduction: minimum-tension-rate (J2) solutions per method\n{_cell_text(sub)}; "
             "lines: each method's own interpolant, markers: NLP points")
    return draw_trajectories(curves, CONTROL_PANELS + STATE_PANELS, title, figsize=(7.4, 8.8))


def fig8(runs: pd.DataFrame, trajectories: Mapping[tuple, Mapping], method: str = "hermite_simpson", **ref):
    crit = dict(REFERENCE, method=method, **ref)
    sub = select(runs, **crit)
    labels = {}
    for r in sub.itertuples():
        labels[r.objective] = (f"{OBJECTIVE_TITLE.get(r.objective, r.objective)} solution: J1 = {fmt(r.J1_dense, 'cost')}, "
                               f"J2 = {fmt(r.J2_dense, 'g4')}")
    curves = curves_by(runs, trajectories, "objective", OBJECTIVE_STYLE, labels, **crit)
    rec = curves[0].record if curves else crit
    title = (f"Fig. 8 reproduction: {method_label(method)} cable tensions under J1 vs J2\n{_cell_text(rec)}\n"
             "J1, J2: dense quadrature of each solution's own interpolant (Table 5)")
    return draw_trajectories(curves, CONTROL_PANELS[:3], title, ncols=2, figsize=(7.4, 5.6))


# --- convergence, timing, performance profile (the N sweep) ----------------------------
def loglog_slope(x, y) -> float:
    """Least-squares slope of log y on log x over the finite positive points (NaN if < 2)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    if ok.sum() < 2:
        return math.nan
    return float(np.polyfit(np.log(x[ok]), np.log(y[ok]), 1)[0])


def convergence_table(runs: pd.DataFrame, objective: str = "tension", solver: str = "casadi_ipopt",
                      cable_sign: str = "paper", tolerances: str = "tight") -> pd.DataFrame:
    """Per method and N: defect_max, the NLP cost and |J_N - J_finest| (the method's own
    finest successful N; that N itself gets NaN)."""
    sub = select(runs, objective=objective, solver=solver, cable_sign=cable_sign, tolerances=tolerances)
    rows = []
    for m in ordered_methods(sub["method"].unique() if len(sub) else []):
        s = sub[sub["method"] == m].sort_values("N")
        good = s[s["success"].astype(bool)]
        finest = good.iloc[-1] if len(good) else None
        for r in s.itertuples():
            ok = bool(r.success)
            err = (abs(_f(r.cost) - _f(finest["cost"])) if ok and finest is not None and r.N != finest["N"]
                   else math.nan)
            rows.append(dict(method=m, N=int(r.N), success=ok, status=str(getattr(r, "status", "")),
                             defect_max=_f(r.defect_max) if ok else math.nan,
                             cost=_f(r.cost) if ok else math.nan, cost_err=err,
                             N_finest=int(finest["N"]) if finest is not None else math.nan))
    return pd.DataFrame(rows, columns=["method", "N", "success", "status", "defect_max", "cost", "cost_err",
                                       "N_finest"])


def _n_ticks(ax, ns) -> None:
    """Tick marks at the node counts of the sweep (log axis, plain labels)."""
    ns = sorted({int(n) for n in ns})
    if ns:
        ax.set_xticks(ns, [str(n) for n in ns])
        ax.xaxis.set_minor_locator(_null_locator())
        ax.set_xlim(ns[0] / 1.25, ns[-1] * 1.25)


def _null_locator():
    from matplotlib.ticker import NullLocator

    return NullLocator()


def fig_convergence(runs: pd.DataFrame, objective: str = "tension", solver: str = "casadi_ipopt",
                    cable_sign: str = "paper", tolerances: str = "tight"):
    from .plotting import new_figure, style

    conv = convergence_table(runs, objective, solver, cable_sign, tolerances)
    cols = (("defect_max", "(a) max dense defect", "defect"),
            ("cost_err", r"(b) $|J_N - J_{N_{finest}}|$", f"{OBJECTIVE_SYMBOL.get(objective, objective)} error"))
    with style():
        fig = new_figure(figsize=(7.4, 4.6))
        axes = fig.subplots(1, 2, sharex=True)
        methods = list(dict.fromkeys(conv["method"]))
        handles, labels = [], []
        for m in methods:
            s = conv[conv["method"] == m]
            st = style_for(m, METHOD_STYLE, methods)
            parts, line = [], None
            for ax, (col, _, what) in zip(axes, cols):
                y = s[col].to_numpy(float)
                ok = np.isfinite(y) & (y > 0)
                if not ok.any():
                    continue
                slope = loglog_slope(s["N"], y)
                parts.append(f"{slope:.2f} ({what})" if math.isfinite(slope) else f"n/a ({what})")
                (line,) = ax.loglog(s["N"].to_numpy()[ok], y[ok], color=st["color"], linestyle=st["linestyle"],
                                    marker=st["marker"], markersize=4)
            if line is None:
                continue
            unsolved = ~s["success"].astype(bool)
            capped = s.loc[unsolved & (s["status"] == "not_attempted"), "N"].tolist()
            failed = s.loc[unsolved & (s["status"] != "not_attempted"), "N"].tolist()
            label = f"{method_label(m)}: slope {', '.join(parts)}"
            if failed:
                label += f"; no success at N = {', '.join(map(str, failed))}"
            if capped:
                label += f"; N = {', '.join(map(str, capped))} not attempted (node cap)"
            handles.append(line)
            labels.append(label)
        for ax, (_, title, _) in zip(axes, cols):
            ax.set_xlabel("nodes $N$")
            ax.set_title(title, loc="left")
        if handles:
            fig.legend(handles, labels, loc="outside lower center", ncol=1, frameon=False, fontsize=7)
        _n_ticks(axes[0], conv["N"])
        axes[0].set_ylabel("max dense defect (∞-norm)")
        axes[1].set_ylabel(f"{OBJECTIVE_SYMBOL.get(objective, objective)} error (NLP cost)")
        ns = sorted(conv["N"].unique()) if len(conv) else []
        fig.suptitle(f"Convergence with N: {OBJECTIVE_TITLE.get(objective, objective)}, {solver}, cable sign "
                     f"{cable_sign}, tolerances {tolerances}\nN = {', '.join(map(str, ns))}; slope: least-squares fit "
                     "of log y on log N over the successful runs;\n"
                     r"$J_{N_{finest}}$: the NLP cost at the method's own finest successful N", fontsize=9)
    return fig, conv


def fig_timing(runs: pd.DataFrame, cable_sign: str = "paper", tolerances: str = "tight",
               objectives: Sequence[str] | None = None):
    from .plotting import new_figure, style

    sub = select(runs, cable_sign=cable_sign, tolerances=tolerances)
    objectives = [o for o in (objectives or ("tension", "tension_rate", "tension_rate_reg"))
                  if len(sub) and (sub["objective"] == o).any()]
    solvers = [s for s in SOLVERS if len(sub) and (sub["solver"] == s).any()] + sorted(
        set(sub["solver"]) - set(SOLVERS) if len(sub) else set())
    methods = ordered_methods(sub["method"].unique() if len(sub) else [])
    ends = []  # (axes, N, t, text, colour) of the slope labels at the line ends
    with style():
        fig = new_figure(figsize=(7.6, 2.3 * max(1, len(objectives)) + 0.9))
        axes = fig.subplots(max(1, len(objectives)), max(1, len(solvers)), sharex=True, sharey=True, squeeze=False)
        for i, o in enumerate(objectives):
            for j, s in enumerate(solvers):
                ax = axes[i, j]
                for m in methods:
                    c = select(sub, objective=o, solver=s, method=m).sort_values("N")
                    if c.empty:
                        continue
                    st = style_for(m, METHOD_STYLE, methods)
                    good = c[c["success"].astype(bool) & np.isfinite(c["t_solve_s"].astype(float))]
                    if len(good):
                        slope = loglog_slope(good["N"], good["t_solve_s"])
                        ax.loglog(good["N"], good["t_solve_s"], color=st["color"], linestyle=st["linestyle"],
                                  marker=st["marker"], markersize=3.5, label=method_label(m))
                        if math.isfinite(slope):
                            ends.append((ax, float(good["N"].iloc[-1]), float(good["t_solve_s"].iloc[-1]),
                                         f"{slope:.1f}", st["color"]))
                    bad = c[~c["success"].astype(bool) & np.isfinite(c["t_solve_s"].astype(float))]
                    if len(bad):
                        ax.loglog(bad["N"], bad["t_solve_s"], linestyle="none", marker="x", color=st["color"],
                                  markersize=5)
                ax.set_title(f"({chr(97 + i * len(solvers) + j)}) {s}: {OBJECTIVE_SYMBOL.get(o, o)}", loc="left")
                if i == len(objectives) - 1:
                    ax.set_xlabel("nodes $N$")
                if j == 0:
                    ax.set_ylabel("median solve time (s)")
        if len(sub):
            _n_ticks(axes[0, 0], sub["N"])
            ns = sorted(sub["N"].unique())
            axes[0, 0].set_xlim(ns[0] / 1.25, ns[-1] * 1.6)  # room for the slope labels
        _label_ends(ends)
        handles, labels = [], []
        for ax in axes.ravel():
            for h, lab in zip(*ax.get_legend_handles_labels()):
                if lab not in labels:
                    handles.append(h)
                    labels.append(lab)
        if handles:
            fig.legend(handles, labels, loc="outside lower center", ncol=min(5, len(handles)), frameon=False,
                       fontsize=7)
        fig.suptitle(f"Solve time vs N per solver (median of the repeats; build time excluded), cable sign "
                     f"{cable_sign}, tolerances {tolerances}\nnumber at a line's end: fitted log-log slope; x: runs "
                     "that did not succeed; cells above a solver's node cap have no time", fontsize=9)
    return fig


def _label_ends(ends, min_sep: float = 0.045) -> None:
    """Text at line ends on log-y axes, pushed apart vertically so labels do not overlap
    (``min_sep``: the smallest gap as a fraction of the axis height, in log space)."""
    by_ax: dict = {}
    for e in ends:
        by_ax.setdefault(id(e[0]), []).append(e)
    for group in by_ax.values():
        ax = group[0][0]
        lo, hi = (math.log10(v) for v in ax.get_ylim())
        gap = min_sep * (hi - lo)
        group = sorted(group, key=lambda e: (e[1], e[2]))
        for x in sorted({e[1] for e in group}):
            col = sorted((e for e in group if e[1] == x), key=lambda e: e[2])
            ys = [math.log10(e[2]) for e in col]
            for k in range(1, len(ys)):
                ys[k] = max(ys[k], ys[k - 1] + gap)
            over = ys[-1] - (hi - 0.5 * gap) if ys else 0.0
            if over > 0:  # keep the column inside the axes: shift it down, then re-space from the top
                ys = [y - over for y in ys]
                for k in range(len(ys) - 2, -1, -1):
                    ys[k] = min(ys[k], ys[k + 1] - gap)
            for e, y in zip(col, ys):
                ax.annotate(e[3], (x, 10 ** y), xytext=(4, 0), textcoords="offset points", color=e[4], fontsize=6,
                            va="center", annotation_clip=False)


def performance_profile(runs: pd.DataFrame, competitor: str, problem_keys: Sequence[str],
                        value: str = "t_solve_s") -> tuple[pd.DataFrame, pd.DataFrame]:
    """Dolan-Moré profile. Each row of ``problem_keys`` values is a problem, each value of
    ``competitor`` a solver; a run that did not succeed (or has no time) counts as unsolved
    (ratio inf). Returns (ratios: problems x competitors, profile: competitor, tau, rho)."""
    t = runs[value].astype(float).where(runs["success"].astype(bool) & np.isfinite(runs[value].astype(float)))
    table = runs.assign(_t=t.fillna(np.inf)).pivot_table(index=list(problem_keys), columns=competitor,
                                                        values="_t", aggfunc="min")
    table = table.fillna(np.inf)  # a missing cell is unsolved too
    best = table.min(axis=1)
    ratios = table.div(best.replace(np.inf, np.nan), axis=0).fillna(np.inf)
    rows = []
    n = len(ratios)
    for comp in ratios.columns:
        r = np.sort(ratios[comp].to_numpy(float))
        finite = r[np.isfinite(r)]
        taus = np.unique(np.concatenate([[1.0], finite]))
        for tau in taus:
            rows.append(dict(competitor=comp, tau=float(tau), rho=float(np.sum(r <= tau)) / n if n else math.nan))
    return ratios, pd.DataFrame(rows, columns=["competitor", "tau", "rho"])


def fig_profile(runs: pd.DataFrame, cable_sign: str = "paper", tolerances: str = "tight"):
    from .plotting import new_figure, style

    sub = select(runs, cable_sign=cable_sign, tolerances=tolerances)
    panels = [("solver", ["objective", "method", "N"], SOLVER_STYLE, "(a) solvers; problem = objective × method × N"),
              ("method", ["objective", "solver", "N"], METHOD_STYLE, "(b) methods; problem = objective × solver × N")]
    with style():
        fig = new_figure(figsize=(7.6, 3.8))
        axes = fig.subplots(1, 2, sharey=True)
        for ax, (comp, keys, styles, title) in zip(axes, panels):
            if sub.empty:
                continue
            ratios, prof = performance_profile(sub, comp, keys)
            names = list(ratios.columns)
            names = ordered_methods(names) if comp == "method" else [s for s in SOLVERS if s in names] + [
                s for s in names if s not in SOLVERS]
            finite = ratios.to_numpy(float)
            finite = finite[np.isfinite(finite)]
            tmax = max(2.0, float(finite.max()) * 1.5) if finite.size else 2.0
            for name in names:
                p = prof[prof["competitor"] == name]
                st = style_for(name, styles, names)
                taus = np.append(p["tau"].to_numpy(), tmax)
                rho = np.append(p["rho"].to_numpy(), p["rho"].to_numpy()[-1])
                solved = np.isfinite(ratios[name].to_numpy(float)).sum()
                lab = method_label(name) if comp == "method" else name
                ax.step(taus, rho, where="post", color=st["color"], linestyle=st["linestyle"],
                        label=f"{lab} (solved {solved}/{len(ratios)})")
            ax.set_xscale("log", base=2)
            ax.set_xlim(1.0, tmax)
            ax.set_ylim(0.0, 1.02)
            ax.set_xlabel(r"$\tau$ (solve time / best solve time of the problem)")
            ax.set_title(title, loc="left")
            ax.legend(frameon=False, fontsize=6.5, loc="best")
        axes[0].set_ylabel(r"fraction of problems solved within $\tau$")
        fig.suptitle(f"Dolan-Moré performance profiles of the median solve time over the sweep (cable sign "
                     f"{cable_sign}, tolerances {tolerances})\nruns that did not succeed, timed out or were not "
                     "attempted (node caps) count as unsolved", fontsize=9)
    return fig


# --- small I/O helpers for the scripts -------------------------------------------------
@contextlib.contextmanager
def log_to(path: str | Path | None):
    """Send stdout and stderr to ``path`` (Snakemake's log) for the duration."""
    if not path:
        yield
        return
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as fh, contextlib.redirect_stdout(fh), contextlib.redirect_stderr(fh):
        yield


def write_text(path: str | Path, text: str) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def write_csv(path: str | Path, table: pd.DataFrame) -> Path:
    """CSV with a fixed float format, so two builds from the same records are identical."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    table.to_csv(path, index=False, float_format="%.10g", lineterminator="\n")
    return path


def print_summary(lines: Iterable[str], file=None) -> None:
    for ln in lines:
        print(ln, file=file or sys.stdout)


# --- the README's copy of Tables 3 and 4 ----------------------------------------------
#: the blocks of a comparison table the README shows (the paper's cable sign, both tolerances)
README_BLOCKS = ("A", "B")


def table_blocks(table_md: str, blocks: Sequence[str] = README_BLOCKS) -> str:
    """The named ``## Block X`` sections of a generated comparison table, headings demoted."""
    parts = re.split(r"(?m)^(?=## )", table_md)
    keep = [p for p in parts if (m := re.match(r"## Block (\w)\b", p)) and m.group(1) in blocks]
    if len(keep) != len(blocks):
        raise ValueError(f"table has no block(s) {', '.join(blocks)}")
    return "".join("##" + p.rstrip() + "\n\n" for p in keep).rstrip() + "\n"


def readme_marks(name: str) -> tuple[str, str]:
    return (f"<!-- {name}: generated from paper_figures/{name}.md by `snakemake readme_tables`; do not edit -->",
            f"<!-- end {name} -->")


def embed_in_readme(readme: str, tables: Mapping[str, str]) -> str:
    """``readme`` with the text between each table's marks replaced by its README blocks."""
    for name, md in tables.items():
        begin, end = readme_marks(name)
        i, j = readme.find(begin), readme.find(end)
        if i < 0 or j < i:
            raise ValueError(f"README has no '{begin}' ... '{end}' section")
        readme = readme[: i + len(begin)] + "\n" + table_blocks(md) + readme[j:]
    return readme
