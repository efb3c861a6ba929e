"""methods.report.run_cost: a run's time by rule and by block, from its own logs."""

from pathlib import Path

from methods.report.run_cost import block_of, cell_times, job_times, main, report

LOG = """\
[Wed Dec 16 23:24:24 2026]
localrule solve_batch_103:
    output: results/runs/cdpr/tension/trapezoid/pyomo_ipopt/paper-tight/N320.json
    jobid: 86
    reason: Missing output files
[Wed Dec 16 23:24:24 2026]
rule solve_mesh_tol:
    jobid: 7
[Wed Dec 16 23:24:36 2026]
Finished jobid: 86 (Rule: solve_batch_103)
1 of 3 steps (33%) done
[Wed Dec 16 23:24:40 2026]
localrule solve_batch_7:
    jobid: 90
[Wed Dec 16 23:25:00 2026]
Finished jobid: 90 (Rule: solve_batch_7)
[Wed Dec 16 23:26:24 2026]
Finished jobid: 7 (Rule: solve_mesh_tol)
"""


def test_job_times_pair_starts_and_finishes_by_jobid():
    jobs, wall = job_times(LOG)
    assert jobs == {"solve_batch": [12.0, 20.0], "solve_mesh_tol": [120.0]}
    assert wall == 120.0


def test_blocks_of_the_full_config():
    assert block_of("results/runs/cdpr/tension/lgr/casadi_ipopt/paper-tight/N80.json") == "main"
    assert block_of("results/runs/cdpr/tension/lgr/casadi_ipopt/physical-tight/N10.json") == "variants"
    assert block_of("results/runs/cdpr/tension/lgr_adaptive/casadi_ipopt/paper-tight/N10.json") == "variants"
    assert block_of("results/variants/real/runs/cdpr/tension/lgr/casadi_ipopt/physical-tight/N10.json") == "real"
    assert block_of("results/variants/sens-I-2/runs/cdpr/tension/lgr/casadi_ipopt/paper-tight/N80.json") == "sensitivity"


def test_report_sums_cells_by_block_and_n(tmp_path, capsys):
    batches = tmp_path / "results" / "logs" / "batches"
    batches.mkdir(parents=True)
    (batches / "solve_batch_0.log").write_text(
        "[1/2] ok in 1.5 s: results/runs/cdpr/tension/lgr/casadi_ipopt/paper-tight/N10.json\n"
        "[2/2] exit 1 in 0.5 s: results/variants/real/runs/cdpr/tension/lgr/casadi_ipopt/physical-tight/N10.json\n")
    assert cell_times(sorted(batches.glob("*.log"))) == [("main", 10, 1.5), ("real", 10, 0.5)]
    text = report(LOG, sorted(batches.glob("*.log")))
    assert "Run wall time: 2.0 min (120 s)." in text
    assert "| solve_mesh_tol | 1 | 120 | 120 |" in text and "| solve_batch | 2 | 32 | 20 |" in text
    assert "| main | 10 | 1 | 2 |" in text and "all batched cells 2 s" in text
    log = tmp_path / "run.log"
    log.write_text(LOG)
    assert main([str(log), "--results", str(tmp_path / "results")]) == 0
    assert "solve_mesh_tol" in capsys.readouterr().out
    assert main([str(tmp_path / "missing.log")]) == 2
