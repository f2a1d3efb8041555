"""`freefloat compare` (issue 5): metrics against independent computations, the table files,
the verdicts, failed variants, bad input, and the CLI end to end."""

from __future__ import annotations

import csv
import dataclasses
import io
import json
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import freefloat as ff
from freefloat.cli import app
from freefloat.compare.run import VARIANTS
from freefloat.compare.metrics import Metric, change, variant_metrics

from capture_helpers import BASE, write_scenario

ROOT = Path(__file__).parent.parent
PAPER = ROOT / "scenarios" / "paper_capture.toml"
runner = CliRunner()


#: paper_capture with only the debris body and a 1 mm tracking tolerance: a small scenario on
#: which both the unoptimized and the resolved-rate variant plan exactly (fast fixture).
TWO_SOLVED = f"""
name = "debris_only"
description = "paper_capture without the appendages <b>1</b> & 2"
robot = "{ROOT / 'robots' / 'paper_3link.toml'}"
[start]
joints_rad = [-0.713, -0.3968, 1.0597]
[grasp]
point_m = [1.75, 0.2]
tolerance_m = 0.001
[bounds]
min_m = [0.4, -1.2]
max_m = [2.3, 1.0]
[[obstacles]]
kind = "rect"
min = [1.88, 0.05]
max = [2.2, 0.45]
[clearance]
d_safe_m = 0.05
[planner]
seed = 2
max_iterations = 1500
[tracking]
tolerance_m = 0.001
"""


def two_solved_scenario(tmp_path: Path) -> Path:
    p = tmp_path / "debris_only.toml"
    p.write_text(TWO_SOLVED)
    return p


@pytest.fixture(scope="module")
def two(tmp_path_factory: pytest.TempPathFactory) -> ff.Comparison:
    """Unoptimized and resolved rate, both exact (the variants the current core plans)."""
    return ff.compare(two_solved_scenario(tmp_path_factory.mktemp("two")), variants=("unoptimized", "resolved-rate"))


# ---- metrics against closed forms ----


def test_metrics_are_the_core_summary_one_row_per_joint(two: ff.Comparison) -> None:
    res = two.runs["unoptimized"].result
    n = len(res.trajectory.t)
    # A made-up summary and an end effector on a half circle of radius 0.5 m (n − 1 equal chords).
    summary = dict(res.summary, peak_joint_rate_rad_s=[1.0, 2.0, 3.0], rms_joint_rate_rad_s=[0.1, 0.2, 0.3],
                   peak_joint_acc_rad_s2=[4.0, 5.0, 6.0], rms_joint_acc_rad_s2=[0.4, 0.5, 0.6],
                   peak_tau_nm=[7.0, 8.0, 9.0], rms_tau_nm=[0.7, 0.8, 0.9], torque_squared_integral_n2m2s=13.5,
                   base_attitude_change_rad=-0.25)
    ang = np.linspace(0, np.pi, n)
    trajectory = dataclasses.replace(res.trajectory, ee=0.5 * np.column_stack([np.cos(ang), np.sin(ang)]))
    m = variant_metrics(dataclasses.replace(res, summary=summary, trajectory=trajectory))
    assert [m[f"peak_dq{j}_rad_s"] for j in (1, 2, 3)] == [1.0, 2.0, 3.0]
    assert [m[f"rms_ddq{j}_rad_s2"] for j in (1, 2, 3)] == [0.4, 0.5, 0.6]
    assert [m[f"peak_tau{j}_nm"] for j in (1, 2, 3)] == [7.0, 8.0, 9.0] and m["rms_tau3_nm"] == 0.9
    assert m["tau_sq_integral_n2m2s"] == 13.5 and m["base_attitude_change_rad"] == 0.25
    assert m["ee_path_length_m"] == pytest.approx((n - 1) * 2 * 0.5 * math.sin(np.pi / (2 * (n - 1))), rel=1e-12)
    assert m["planned_path_length_m"] == res.summary["path_length_m"]
    assert m["time_total_s"] == res.timings_s["total"]
    # A failed plan has no motion to judge: NaN motion metrics, the measured times kept.
    failed = variant_metrics(dataclasses.replace(res, status="no_solution"))
    assert math.isnan(failed.get("peak_tau1_nm", math.nan)) and "peak_tau1_nm" not in failed
    assert failed["time_total_s"] == res.timings_s["total"]


@pytest.mark.parametrize("name", ["unoptimized", "resolved-rate"])
def test_metrics_agree_with_the_trajectory_arrays(two: ff.Comparison, name: str) -> None:
    """The core's summary numbers against an independent numpy computation on the samples."""
    run = two.runs[name]
    assert run.status == "exact", run.message
    m, tr = run.metrics, run.result.trajectory
    T = tr.t[-1] - tr.t[0]
    for sym, suffix, x in (("dq", "rad_s", tr.v[:, 3:]), ("ddq", "rad_s2", tr.a[:, 3:]), ("tau", "nm", tr.tau)):
        rms = np.sqrt(np.trapezoid(x**2, tr.t, axis=0) / T)
        for j in range(3):
            assert m[f"peak_{sym}{j + 1}_{suffix}"] == pytest.approx(np.abs(x[:, j]).max(), rel=1e-9)
            assert m[f"rms_{sym}{j + 1}_{suffix}"] == pytest.approx(rms[j], rel=1e-9)
    assert m["tau_sq_integral_n2m2s"] == pytest.approx(np.trapezoid(np.sum(tr.tau**2, axis=1), tr.t), rel=1e-9)
    assert m["peak_base_omega_rad_s"] == pytest.approx(np.abs(tr.v[:, 2]).max(), rel=1e-9)
    assert m["peak_base_speed_m_s"] == pytest.approx(np.linalg.norm(tr.v[:, :2], axis=1).max(), rel=1e-9)
    assert m["base_attitude_change_rad"] == pytest.approx(abs(tr.q[-1, 2] - tr.q[0, 2]), rel=1e-9)
    assert m["base_displacement_m"] == pytest.approx(np.linalg.norm(tr.q[-1, :2] - tr.q[0, :2]), rel=1e-9)
    assert m["min_clearance_m"] == pytest.approx(tr.min_clearance.min(), rel=1e-9)
    grasp = two.scenario.grasp_point
    assert m["goal_error_m"] == pytest.approx(np.linalg.norm(tr.ee[-1] - grasp), rel=1e-6, abs=1e-12)
    sim = run.result.simulation.ee
    assert m["sim_goal_error_m"] == pytest.approx(np.linalg.norm(sim[-1] - grasp), rel=1e-6, abs=1e-12)
    assert m["duration_s"] == pytest.approx(T, rel=1e-9)


def test_variants_share_scenario_seed_and_goal(two: ff.Comparison) -> None:
    a, b = (two.runs[n].result for n in ("unoptimized", "resolved-rate"))
    assert a.seed == b.seed == two.seed == 2  # the scenario's
    # Same tree (same seed, same layers), a different tracking.
    np.testing.assert_array_equal(a.tree.nodes, b.tree.nodes)
    assert not np.array_equal(a.trajectory.q, b.trajectory.q)
    seeded = ff.compare(two.scenario, variants="unoptimized", seed=3)
    assert seeded.seed == 3 and seeded.runs["unoptimized"].result.seed == 3


# ---- verdicts ----


def test_change_verdicts() -> None:
    lower, higher, info = Metric("x", "x", "m", "lower"), Metric("c", "c", "m", "higher"), Metric("t", "t", "s", None)
    assert change(lower, 2.0, 1.0).improved is True and change(lower, 2.0, 1.0).change_pct == pytest.approx(-50.0)
    assert change(lower, 2.0, 3.0).verdict == "NOT improved"
    assert change(lower, 2.0, 2.0).improved is False and change(lower, 2.0, 2.0).verdict == "unchanged"  # equal is not an improvement
    # Within the noise band (1 % of the larger value) a change is neither improved nor worse.
    assert change(lower, 1.0, 0.995).verdict == "unchanged" and change(lower, 1.0, 0.995).improved is False
    assert change(lower, 1.0, 1.005).unchanged and not change(lower, 1.0, 1.005).worse
    assert change(lower, 1.0, 0.98).improved is True and change(lower, 1.0, 1.02).worse
    assert change(lower, 1.0, 0.995, band_pct=0.0).improved is True
    assert change(higher, 0.05, 0.07).improved is True and change(higher, 0.05, 0.04).improved is False
    assert change(info, 1.0, 0.5).improved is None and change(info, 1.0, 0.5).verdict == "n/a"
    assert change(lower, math.nan, 1.0).improved is None
    assert math.isnan(change(lower, 0.0, 1.0).change_pct) and change(lower, 0.0, 1.0).improved is False


def test_candidate_against_baseline_lists_what_did_not_improve(two: ff.Comparison) -> None:
    c = dataclasses.replace(two, candidate="resolved-rate")
    assert c.comparable() is None
    ch = c.changes()
    for m in c.metrics:
        base, cand = c.value("unoptimized", m.key), c.value("resolved-rate", m.key)
        if math.isnan(base) or math.isnan(cand):
            # e.g. the torque layer's objective, which neither variant has: no verdict.
            assert ch[m.key].improved is None
        elif m.direction is None:
            assert ch[m.key].improved is None
        elif abs(cand - base) <= c.noise_band_pct / 100 * max(abs(base), abs(cand)):
            assert ch[m.key].unchanged and ch[m.key].improved is False
        elif m.direction == "lower":
            assert ch[m.key].improved is (cand < base) and not ch[m.key].unchanged
        else:
            assert ch[m.key].improved is (cand > base) and not ch[m.key].unchanged
    bad = [m.key for m, _ in c.not_improved()]
    assert bad == [m.key for m in c.metrics if ch[m.key].improved is False]
    md = c.to_markdown()
    assert ("NOT improved" in md) == bool(bad)
    assert json.loads(c.to_json())["not_improved"] == bad


def test_without_the_candidate_there_is_no_verdict(two: ff.Comparison) -> None:
    # The default candidate `multi-layer` was not run in `two`.
    assert two.candidate == "multi-layer"
    assert "multi-layer" in two.comparable() and "not run" in two.comparable()
    assert two.changes() == {} and two.not_improved() == []
    assert "NOT improved" not in two.to_markdown()


# ---- table files ----


def test_csv_and_json_round_trip_to_the_same_numbers(two: ff.Comparison) -> None:
    rows = list(csv.DictReader(io.StringIO(two.to_csv())))
    assert [r["metric"] for r in rows] == [m.key for m in two.metrics]
    data = json.loads(two.to_json())
    assert data["seed"] == two.seed and set(data["variants"]) == {"unoptimized", "resolved-rate"}
    for row in rows:
        for name in ("unoptimized", "resolved-rate"):
            value = two.value(name, row["metric"])
            from_json = data["variants"][name]["metrics"][row["metric"]]
            if math.isnan(value):
                assert row[name] == "" and from_json is None
            else:
                assert float(row[name]) == value and from_json == value  # exact: repr round-trips
    assert data["variants"]["unoptimized"]["status"] == "exact"
    assert data["variants"]["resolved-rate"]["overrides"]["tracking"] == {"method": "resolved_rate"}


def test_markdown_table_has_every_metric_and_status(two: ff.Comparison) -> None:
    md = two.to_markdown().splitlines()
    assert md[0].startswith("| metric | unit | unoptimized | resolved-rate |")
    assert md[2] == "| status | – | exact | exact | – |"
    assert len(md) == 3 + len(two.metrics)
    assert any(line.startswith("| ∫‖τ‖² dt | N² m² s |") for line in md)


# ---- failed variants, bad input ----


def test_a_failed_plan_stays_in_the_table(tmp_path: Path) -> None:
    p = write_scenario(tmp_path, BASE.replace("[1.55, 0.9]", "[3.5, 0.0]"))  # out of reach
    c = ff.compare(p, variants="unoptimized,resolved-rate")
    assert {r.status for r in c.runs.values()} == {"unreachable_goal"}
    assert math.isnan(c.value("unoptimized", "peak_tau1_nm"))
    assert "| status | – | unreachable_goal | unreachable_goal | – |" in c.to_markdown()
    written = c.write(tmp_path / "out", gif=False)
    html = (tmp_path / "out" / "report.html").read_text()
    assert "unreachable_goal" in html and "without a solved plan" in html and "No verdict" in html
    assert (tmp_path / "out" / "metrics.json") in written


def test_unknown_variant_is_a_clear_error() -> None:
    with pytest.raises(ff.InvalidParameterError, match=r"`variants`.*'fast'.*allowed: unoptimized, resolved-rate, multi-layer, multi-layer-dp"):
        ff.compare(PAPER, variants="unoptimized,fast")
    with pytest.raises(ff.InvalidParameterError, match="`candidate`"):
        ff.compare(PAPER, candidate="best")
    res = runner.invoke(app, ["compare", str(PAPER), "--variants", "fast"])
    assert res.exit_code == 2 and "error:" in res.output and "'fast'" in res.output and "multi-layer-dp" in res.output
    res = runner.invoke(app, ["compare", str(PAPER), "--candidate", "best"])
    assert res.exit_code == 2 and "`candidate`" in res.output and "'best'" in res.output


def test_bad_scenario_is_a_scenario_error(tmp_path: Path) -> None:
    p = write_scenario(tmp_path, BASE + "[planner]\nmax_iteration = 5\n")
    with pytest.raises(ff.ScenarioError, match="max_iteration"):
        ff.compare(p)
    res = runner.invoke(app, ["compare", str(p)])
    assert res.exit_code == 2 and "max_iteration" in res.output


def test_variant_table_is_one_structure() -> None:
    from freefloat.compare.run import ALL

    # The default set stays issue 5's four; issue 13's variants and ladder rungs follow them.
    assert list(ALL) == ["unoptimized", "resolved-rate", "multi-layer", "multi-layer-dp"]
    assert list(VARIANTS) == [*ALL, "paper", "rounding-only", "paper-hook", "paper-hook-eq12", "paper-tree", "rounding-energy"]
    # The paper's greedy policy on orientation and on speed, each kept only when it lowers J.
    assert VARIANTS["paper"].overrides["optimization"]["stages"] == ["greedy_policy", "greedy_timing"]
    assert VARIANTS["paper"].overrides["optimization"]["keep_if_better"] is True
    assert VARIANTS["rounding-only"].overrides["optimization"]["stages"] == ["corner_rounding"]
    assert VARIANTS["resolved-rate"].overrides["tracking"] == {"method": "resolved_rate"}
    assert VARIANTS["multi-layer"].overrides == {"optimization": {"policy": "greedy"}}
    assert VARIANTS["multi-layer-dp"].overrides == {"optimization": {"policy": "dp"}}
    assert VARIANTS["unoptimized"].color == "tab:blue" and VARIANTS["multi-layer"].color == "tab:red"


# ---- CLI ----


def test_cli_end_to_end(tmp_path: Path) -> None:
    out = tmp_path / "cmp"
    res = runner.invoke(app, ["compare", str(two_solved_scenario(tmp_path)), "--out", str(out), "--variants", "unoptimized,resolved-rate", "--no-gif"])
    assert res.exit_code == 0, res.output
    for name in ("metrics.md", "metrics.csv", "metrics.json", "report.html", "fig19_joint_velocities.png",
                 "fig20_joint_accelerations.png", "fig21_joint_torques.png", "fig22_base_velocity.png", "metrics_bars.png",
                 "unoptimized/trajectory.csv", "unoptimized/summary.json", "resolved-rate/trajectory.csv"):
        assert (out / name).is_file(), name
    assert not (out / "unoptimized" / "capture.gif").exists() and not (out / "before_after.gif").exists()
    for name in ("scenario.png", "scenario.txt", "fig19_joint_velocities.txt"):  # the first picture, captions
        assert (out / name).is_file(), name
    assert f"report: {out / 'report.html'}" in res.output
    assert "∫‖τ‖² dt" in res.output and "peak |τ| joint 1" in res.output
    assert "no verdict of multi-layer against unoptimized" in res.output
    verdict = runner.invoke(app, ["compare", str(two_solved_scenario(tmp_path)), "--out", str(tmp_path / "v"), "--variants",
                                  "unoptimized,resolved-rate", "--candidate", "resolved-rate", "--no-gif", "--no-figures"])
    assert verdict.exit_code == 0, verdict.output
    data = json.loads((tmp_path / "v" / "metrics.json").read_text())
    assert data["comparable"] and data["candidate"] == "resolved-rate"
    # The terminal names the metrics by their labels (metrics.json's), not their keys.
    label = {m["key"]: m["label"] for m in data["metrics"]}
    worse = [label[k] for k in data["not_improved"] if not data["changes"][k]["unchanged"]]
    same = [label[k] for k in data["not_improved"] if data["changes"][k]["unchanged"]]
    assert "resolved-rate vs unoptimized: " in verdict.output
    assert all(label[k] in verdict.output for k in data["not_improved"])
    if worse:
        assert f"worse {', '.join(worse)}" in verdict.output
    if same:
        assert f"unchanged (±1 %) {', '.join(same)}" in verdict.output
    assert "Against unoptimized (changes within ±1 % count as unchanged): resolved rate:" in verdict.output
    summary = json.loads((out / "unoptimized" / "summary.json").read_text())
    assert summary["status"] == "exact"
    html = (out / "report.html").read_text()
    assert "--variants unoptimized,resolved-rate --no-gif" in html


def test_cli_on_paper_capture_reports_each_status(tmp_path: Path) -> None:
    """On the shipped scenario (0.1 mm tracking tolerance) the resolved-rate tracking currently
    fails; whatever a variant's status, it is its row of the table and the CLI still writes
    everything (exit 0); a variant without a solved plan has empty metrics and is named."""
    out = tmp_path / "cmp"
    res = runner.invoke(app, ["compare", str(PAPER), "--out", str(out), "--variants", "unoptimized,resolved-rate", "--no-gif", "--no-figures"])
    assert res.exit_code == 0, res.output
    data = json.loads((out / "metrics.json").read_text())
    for name in ("unoptimized", "resolved-rate"):
        v = data["variants"][name]
        direct = ff.plan_capture(PAPER, **VARIANTS[name].overrides)
        assert v["status"] == direct.status
        assert (v["metrics"]["peak_tau1_nm"] is None) == (direct.status != "exact")
        assert (f"{name}: {direct.status}" in res.output) == (direct.status != "exact")
    assert data["variants"]["unoptimized"]["status"] == "exact"


def test_cli_default_out_is_under_out_compare(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    res = runner.invoke(app, ["compare", str(PAPER), "--variants", "unoptimized", "--no-figures", "--no-gif"])
    assert res.exit_code == 0, res.output
    assert (tmp_path / "out" / "compare" / "paper_capture" / "report.html").is_file()


# ---- with the multi-layer core ----


@pytest.fixture(scope="module")
def paper() -> ff.Comparison:
    return ff.compare(PAPER)


def test_multi_layer_variants_plan_and_get_a_verdict(paper: ff.Comparison) -> None:
    c = paper
    assert c.runs["multi-layer"].status == "exact", c.runs["multi-layer"].message
    assert c.comparable() is None and c.changes()
    res = c.runs["multi-layer"].result
    n = c.scenario.robot.n_joints
    np.testing.assert_allclose([c.value("multi-layer", f"peak_tau{j}_nm") for j in range(1, n + 1)], res.summary["peak_tau_nm"], rtol=1e-9)
    assert c.value("multi-layer", "torque_objective") == pytest.approx(float(res.summary["torque_objective"]))
    # The greedy run has no separate greedy objective (NaN, like the summary's).
    assert math.isnan(c.value("multi-layer", "greedy_objective")) and math.isnan(res.summary["greedy_objective"])
    for layer in ("energy", "torque"):
        if layer in res.timings_s:
            assert c.value("multi-layer", f"time_{layer}_s") == res.timings_s[layer]


def test_stage_decisions_follow_the_summary_and_explain_what_did_not_improve(paper: ff.Comparison) -> None:
    stages = paper.stages()
    assert set(stages) == {"multi-layer", "multi-layer-dp"}  # policy none runs no stage
    for name, ds in stages.items():
        reports = paper.runs[name].result.stages
        assert [d.stage for d in ds] == ["corner_rounding", "energy_layer", "torque_layer"]
        before = reports[0]["objective_before"]
        for d, r in zip(ds, reports, strict=True):
            assert d.objective_before == before and d.kept == r["kept"]
            assert (d.verdict == "kept") if d.kept else d.verdict.startswith(("not kept", "no candidate"))
            before = d.objective if d.kept else before
        assert paper.value(name, "executed_objective") == pytest.approx(before, rel=1e-12)
    data = json.loads(paper.to_json())
    assert [x["stage"] for x in data["stages"]["multi-layer"]] == ["corner_rounding", "energy_layer", "torque_layer"]
    assert data["explanations"] == paper.explanations()
    assert ("**multi-layer**" in paper.stages_markdown()) and ("**multi-layer-dp**" in paper.stages_markdown())
    # A candidate that kept no stage is the baseline's plan (equal metrics): the explanation says so.
    ml, base = paper.runs["multi-layer"], paper.runs["unoptimized"]
    unkept = [dict(r, kept=False) for r in ml.result.stages]
    stuck_run = dataclasses.replace(ml, result=dataclasses.replace(ml.result, stages=unkept), metrics=base.metrics)
    stuck = dataclasses.replace(paper, runs={"unoptimized": base, "multi-layer": stuck_run})
    assert stuck.not_improved() and "kept none of its dynamic stages" in stuck.explanations()[0]


def test_cli_rejects_a_2d_scenario_and_a_missing_file(tmp_path: Path) -> None:
    res = runner.invoke(app, ["compare", str(ROOT / "scenarios" / "paper_2d.toml")])
    assert res.exit_code == 2 and "not a capture scenario" in res.output
    res = runner.invoke(app, ["compare", str(tmp_path / "nope.toml")])
    assert res.exit_code == 2 and "nope.toml" in res.output and "cannot be read" in res.output
