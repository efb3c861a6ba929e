"""methods.report.run_cost: a run's time by rule (Snakemake's benchmark files) and by block (the records)."""

import json
import os
from pathlib import Path

from methods.report.run_cost import block_of, cell_cost, cell_costs, job_costs, main, report

HEADER = "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"


def bench(path: Path, s: float, cpu: float, rss: float, end: float) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(HEADER + f"{s}\t0:00:00\t{rss}\t0\t0\t0\t0\t0\t0\t{cpu}\n")
    os.utime(path, (end, end))


def test_job_costs_group_by_rule_and_span_from_the_files(tmp_path):
    bench(tmp_path / "benchmarks/solve_batch/0.tsv", 12.0, 10.0, 200.0, end=1000.0)
    bench(tmp_path / "benchmarks/solve_batch/1.tsv", 20.0, 18.5, 250.0, end=1010.0)
    bench(tmp_path / "benchmarks/solve_mesh_tol/tension/lgr_adaptive/tol1e-3.tsv", 120.0, 110.0, 300.0, end=1100.0)
    bench(tmp_path / "benchmarks/quiet_timing.tsv", 5.0, 4.0, 100.0, end=1050.0)
    bench(tmp_path / "logs/benchmarks/scaling.benchmark.tsv", 7.0, 6.0, 90.0, end=1090.0)
    jobs, span = job_costs(tmp_path)
    assert sorted(jobs) == ["quiet_timing", "scaling", "solve_batch", "solve_mesh_tol"]
    assert [j["s"] for j in jobs["solve_batch"]] == [12.0, 20.0]
    assert jobs["solve_mesh_tol"][0] == {"s": 120.0, "cpu_s": 110.0, "max_rss_mb": 300.0}
    assert span == 1100.0 - (1100.0 - 120.0)  # the earliest start (end - s: the mesh_tol job) to the latest end
    text = report(tmp_path)
    assert "| solve_mesh_tol | 1 | 120 | 110 | 120 | 300 |" in text
    assert "| solve_batch | 2 | 32 | 28 | 20 | 250 |" in text


def test_blocks_of_the_full_config():
    assert block_of("results/runs/cdpr/tension/lgr/casadi_ipopt/paper-tight/N80.json") == "main"
    assert block_of("results/runs/cdpr/tension/lgr/casadi_ipopt/physical-tight/N10.json") == "variants"
    assert block_of("results/runs/cdpr/tension/lgr_adaptive/casadi_ipopt/paper-tight/N10.json") == "variants"
    assert block_of("results/variants/real/runs/cdpr/tension/lgr/casadi_ipopt/physical-tight/N10.json") == "real"
    assert block_of("results/variants/sens-I-2/runs/cdpr/tension/lgr/casadi_ipopt/paper-tight/N80.json") == "sensitivity"
    assert block_of("results/adaptive/tension/reference/N641.json") == "equal_accuracy"


def test_cell_costs_read_the_records_own_clocks(tmp_path):
    rec = {"status": "Solve_Succeeded", "t_build_s": 0.5,
           "diagnostics": {"t_warmup_s": 0.25, "t_solve_all_s": [0.1, 0.2], "t_stages_s": {"check": 0.01, "replay": 0.3}}}
    assert cell_cost(rec) == {"build": 0.5, "warmup": 0.25, "timed": 0.1 + 0.2, "stage_check": 0.01, "stage_replay": 0.3}
    adaptive = {"status": "Solve_Succeeded", "t_total_s": 4.0, "diagnostics": {"t_solve_all_s": [1.0]}}
    assert cell_cost(adaptive)["timed"] == 5.0 and cell_cost(adaptive)["build"] == 0.0
    # the warm-up was the one measurement (warmup false): counted once, in the timed solves
    single = {**rec, "diagnostics": {**rec["diagnostics"], "t_warmup_s": 0.1, "t_solve_all_s": [0.1], "warmup": False}}
    assert cell_cost(single)["warmup"] == 0.0 and cell_cost(single)["timed"] == 0.1
    # an adaptive cell's warm-up is its loop's solve of the final mesh, inside t_total_s
    loop_warm = {**adaptive, "diagnostics": {"t_warmup_s": 0.7, "t_solve_all_s": [1.0], "warmup": True}}
    assert cell_cost(loop_warm)["timed"] == 5.0
    p = tmp_path / "runs/cdpr/tension/lgr/casadi_ipopt/paper-tight/N10.json"
    p.parent.mkdir(parents=True)
    p.write_text(json.dumps(rec))
    q = tmp_path / "variants/real/runs/cdpr/tension/lgr/casadi_ipopt/physical-tight/N20.json"
    q.parent.mkdir(parents=True)
    q.write_text(json.dumps({**rec, "t_build_s": 1.0}))
    (tmp_path / "runs/cdpr/broken.json").write_text("{not json")
    got = sorted((b, n, round(sum(c.values()), 6)) for b, n, c in cell_costs(tmp_path))
    assert got == [("main", 10, 1.36), ("real", 20, 1.86)]
    text = report(tmp_path)
    assert "| main | 10 | 1 | 0.5 |" in text and "Per block: real 2 s, main 1 s; all cells 3 s." in text


def test_main_refuses_a_missing_directory(tmp_path, capsys):
    assert main(["--results", str(tmp_path / "missing")]) == 2
    assert "is not a directory" in capsys.readouterr().err
    assert main(["--results", str(tmp_path)]) == 0
    assert "No benchmark files or run records" in capsys.readouterr().out
