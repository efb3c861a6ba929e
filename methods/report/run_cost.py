"""What a Snakemake run spent its time on, from the files the run wrote (no log wording parsed).

    python -m methods.report.run_cost [--results results]

Two sources:

- Snakemake's ``benchmark:`` files: every solving rule writes one per job under
  ``<results>/benchmarks/<rule>/`` (workflow/rules/solve.smk, batches.smk, adaptive.smk,
  paper.smk, sensitivity.smk), the studies theirs as ``<results>/logs/**/<name>.benchmark.tsv``.
  Each holds the job's wall seconds (``s``), its CPU seconds (``cpu_time``) and its peak
  resident memory (``max_rss``, MB). Snakemake samples CPU and memory (every second for the
  first 30 s of a job, then every 30 s), so a short child process can be missed: ``cpu_time``
  is a lower bound, the wall time is exact. A job's end is its file's modification time, so
  the run's span is from the earliest start (end - s) to the latest end.
- The run records (``<results>/runs``, ``<results>/variants/*/runs``, ``<results>/adaptive``):
  what each cell's own clocks say it spent on the build (``t_build_s``), the warm-up solve
  (``diagnostics.t_warmup_s``, unless ``diagnostics.warmup`` says there was none of its own), the timed solves (``diagnostics.t_solve_all_s``; an adaptive
  cell: its whole refinement loop, ``t_total_s``) and the stages after them
  (``diagnostics.t_stages_s``: the KKT check, the dense metrics and re-simulation, the MuJoCo
  replay), by block of the full config and N. Blocks: ``main`` (the paper's sign, ``tight``,
  fixed-mesh methods), ``variants`` (the other signs and tolerance settings at N = 10, and the
  adaptive methods), ``real`` and ``sensitivity`` (records under ``variants/real`` and
  ``variants/sens-*``), ``equal_accuracy`` (``adaptive/``: its adaptive cells and references).

Prints Markdown. Job times are those of jobs that ran side by side, so their sum is up to
``--cores`` times the run's span.
"""

from __future__ import annotations

import argparse
import csv
import json
import re
import sys
from collections import defaultdict
from pathlib import Path

ADAPTIVE = ("lgr_adaptive", "hermite_simpson_adaptive")


def _rule_of(path: Path, results: Path) -> str:
    """The rule a benchmark file belongs to: the first folder under benchmarks/, or the study's name."""
    rel = path.relative_to(results)
    if rel.parts[0] == "benchmarks":
        return rel.parts[1] if len(rel.parts) > 2 else rel.stem
    name = path.name[: -len(".benchmark.tsv")]
    return "robustness_batch" if "robustness" in rel.parts[:-1] else name


def _float(v) -> float:
    try:
        return float(v)
    except (TypeError, ValueError):
        return float("nan")


def benchmark_files(results: Path) -> list[Path]:
    return sorted(list((results / "benchmarks").rglob("*.tsv")) + list((results / "logs").rglob("*.benchmark.tsv")))


def job_costs(results: Path) -> tuple[dict[str, list[dict]], float]:
    """Per rule, one {s, cpu_s, max_rss_mb} per job; and the run's span (s)."""
    out: dict[str, list[dict]] = defaultdict(list)
    starts, ends = [], []
    for path in benchmark_files(results):
        with open(path, newline="") as fh:
            rows = list(csv.DictReader(fh, delimiter="\t"))
        if not rows:
            continue
        # a rule with `repeat` writes one row per repeat: the job is their sum
        s = sum(_float(r.get("s")) for r in rows)
        cpu = sum(_float(r.get("cpu_time")) for r in rows)
        rss = max(_float(r.get("max_rss")) for r in rows)
        out[_rule_of(path, results)].append({"s": s, "cpu_s": cpu, "max_rss_mb": rss})
        end = path.stat().st_mtime
        starts.append(end - s)
        ends.append(end)
    span = (max(ends) - min(starts)) if ends else 0.0
    return dict(out), span


def block_of(record: str) -> str:
    """The config block a record path belongs to (see the module docstring)."""
    parts = Path(record).parts
    if "variants" in parts:
        name = parts[parts.index("variants") + 1]
        return "real" if name == "real" else ("sensitivity" if name.startswith("sens") else f"variant {name}")
    if "adaptive" in parts and "runs" not in parts:
        return "equal_accuracy"
    m = re.search(r"/cdpr/[^/]+/([^/]+)/[^/]+/(\w+)-(\w+)/N\d+\.json$", record)
    if m and m.group(1) not in ADAPTIVE and (m.group(2), m.group(3)) == ("paper", "tight"):
        return "main"
    return "variants"


def record_files(results: Path) -> list[Path]:
    pats = [results.glob("runs/**/*.json"), results.glob("variants/*/runs/**/*.json"), results.glob("adaptive/**/*.json")]
    return sorted({p for pat in pats for p in pat})


def cell_cost(rec: dict) -> dict:
    """What a record's own clocks say the cell spent: build, warm-up, timed solves, stages (s)."""
    d = rec.get("diagnostics") or {}
    stages = d.get("t_stages_s") or {}
    build = _float(rec.get("t_build_s"))
    warm = _float(d.get("t_warmup_s"))
    adaptive = rec.get("t_total_s") is not None
    if "warmup" in d and (not d["warmup"] or adaptive):
        # no solve of its own: the first timed solve was the one measurement (warmup false), or
        # an adaptive cell's warm-up was its loop's solve of the final mesh, inside t_total_s
        warm = 0.0
    timed = sum(_float(t) for t in (d.get("t_solve_all_s") or []))
    if adaptive:  # an adaptive cell: the refinement loop (its builds and solves)
        loop = _float(rec.get("t_total_s"))
        build, warm, timed = 0.0, 0.0, loop + timed + (warm if warm == warm else 0.0)
    vals = {"build": build, "warmup": warm, "timed": timed, **{f"stage_{k}": _float(v) for k, v in stages.items()}}
    return {k: (v if v == v else 0.0) for k, v in vals.items()}


def cell_costs(results: Path) -> list[tuple[str, int, dict]]:
    """(block, N, cost) of every record."""
    rows = []
    for path in record_files(results):
        try:
            rec = json.loads(path.read_text())
        except (OSError, ValueError):
            continue
        if not isinstance(rec, dict) or "status" not in rec:
            continue
        n = re.search(r"/N(\d+)\.json$", str(path))
        N = int(n.group(1)) if n else int(rec.get("N") or 0)
        rows.append((block_of(str(path)), N, cell_cost(rec)))
    return rows


def report(results: Path) -> str:
    jobs, span = job_costs(results)
    lines = []
    if jobs:
        total_s = sum(j["s"] for js in jobs.values() for j in js)
        total_cpu = sum(j["cpu_s"] for js in jobs.values() for j in js)
        lines += [f"Run span {span / 60:.1f} min ({span:.0f} s) from the benchmark files; summed job wall time "
                  f"{total_s:.0f} s, summed job CPU {total_cpu:.0f} s (sampled: a lower bound).", "",
                  "| rule | jobs | summed wall (s) | summed CPU (s) | longest job (s) | max RSS (MB) |",
                  "|---|--:|--:|--:|--:|--:|"]
        for rule, js in sorted(jobs.items(), key=lambda kv: -sum(j["s"] for j in kv[1])):
            lines.append(f"| {rule} | {len(js)} | {sum(j['s'] for j in js):.0f} | {sum(j['cpu_s'] for j in js):.0f} | "
                         f"{max(j['s'] for j in js):.0f} | {max(j['max_rss_mb'] for j in js):.0f} |")
    cells = cell_costs(results)
    if cells:
        keys = sorted({k for _, _, c in cells for k in c}, key=lambda k: (k.startswith("stage"), k))
        agg: dict[tuple[str, int], dict] = defaultdict(lambda: defaultdict(float))
        count: dict[tuple[str, int], int] = defaultdict(int)
        for block, n, c in cells:
            count[(block, n)] += 1
            for k, v in c.items():
                agg[(block, n)][k] += v
        lines += ["", "What the records' own clocks say (seconds summed over the cells):", "",
                  "| block | N | cells | " + " | ".join(keys) + " | sum |", "|---|--:|--:|" + "--:|" * (len(keys) + 1)]
        for (block, n) in sorted(agg):
            a = agg[(block, n)]
            lines.append(f"| {block} | {n} | {count[(block, n)]} | " + " | ".join(f"{a[k]:.1f}" for k in keys)
                         + f" | {sum(a.values()):.1f} |")
        per_block: dict[str, float] = defaultdict(float)
        for block, _, c in cells:
            per_block[block] += sum(c.values())
        lines += ["", "Per block: " + ", ".join(f"{b} {t:.0f} s" for b, t in sorted(per_block.items(), key=lambda kv: -kv[1]))
                  + f"; all cells {sum(per_block.values()):.0f} s."]
    if not lines:
        lines = [f"No benchmark files or run records under {results}."]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m methods.report.run_cost", description=__doc__.splitlines()[0])
    ap.add_argument("--results", default="results", help="the run's results directory")
    args = ap.parse_args(argv)
    results = Path(args.results)
    if not results.is_dir():
        print(f"{ap.prog}: error: '{results}' is not a directory", file=sys.stderr)
        return 2
    sys.stdout.write(report(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
