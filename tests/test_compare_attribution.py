"""Issue 13: the variants that separate the contributions (`paper`, `rounding-only`, any set by
`--variants`), the attribution of each change to the stage that made it, and the rejection
reasons computed from a stage's own numbers. One small scenario, one module-scoped compare."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from typer.testing import CliRunner

import freefloat as ff
from freefloat.compare import attribution as ca
from freefloat.cli import app
from freefloat.compare.metrics import StageDecision

from test_compare import TWO_SOLVED

runner = CliRunner()
NAMES = ("unoptimized", "paper", "rounding-only")
#: test_compare's debris-only scenario with a 300-iteration tree: every variant of NAMES plans
#: it exactly in about 2.5 s of CPU together.
SMALL = TWO_SOLVED.replace("max_iterations = 1500", "max_iterations = 300").replace('"debris_only"', '"debris_small"')


@pytest.fixture(scope="module")
def written(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    """`freefloat compare --variants unoptimized,paper,rounding-only` on a debris-only scenario,
    without figures (the attribution figure is drawn on its own below)."""
    tmp = tmp_path_factory.mktemp("attribution")
    out = tmp / "out"
    scenario = tmp / "debris_small.toml"
    scenario.write_text(SMALL)
    r = runner.invoke(app, ["compare", str(scenario), "--variants", ",".join(NAMES), "--no-figures", "--no-gif",
                            "--candidate", "paper", "--out", str(out)])
    assert r.exit_code == 0, r.output
    return out, json.loads((out / "metrics.json").read_text())


def test_compare_with_variants_writes_the_attribution(written: tuple[Path, dict]) -> None:
    out, doc = written
    assert list(doc["variants"]) == list(NAMES)
    for n in NAMES:
        assert doc["variants"][n]["status"] == "exact", doc["variants"][n]["message"]
    att = doc["attribution"]["variants"]
    assert set(att) == {"paper", "rounding-only"}
    md = (out / "metrics.md").read_text()
    assert "Which stage produced how much of the change" in md
    html = (out / "report.html").read_text()
    assert 'id="attribution"' in html and "tree side" in html


def test_parts_add_up_to_the_total_and_rounding_only_keeps_the_tree(written: tuple[Path, dict]) -> None:
    """The tree side is measured against the baseline's plan and each stage from the core's stage
    reports; the parts must add up to the change between the two summaries (independent numbers)."""
    _, doc = written
    for name, a in doc["attribution"]["variants"].items():
        base, final = a["baseline"], a["final"]
        for key in base:
            total = final[key] - base[key]
            parts = sum(p["change"][key] for p in a["parts"])
            assert parts == pytest.approx(total, rel=1e-9, abs=1e-12), (name, key)
    # rounding-only plans the same tree as unoptimized (same seed, no hook): its tree side is 0.
    tree = doc["attribution"]["variants"]["rounding-only"]["parts"][0]
    assert tree["part"] == ca.TREE_PART
    assert all(v == 0.0 for v in tree["change"].values()), tree
    # The paper variant's tree is grown with the hooks; then the greedy policy on orientation and
    # on speed.
    paper = doc["stages"]["paper"]
    assert [s["stage"] for s in paper] == ["greedy_policy", "greedy_timing"]


def test_every_variant_has_its_stage_reports_and_a_computed_reason(written: tuple[Path, dict]) -> None:
    _, doc = written
    for name in ("paper", "rounding-only"):
        for s in doc["stages"][name]:
            assert s["reason"] and "finite-difference model" not in s["reason"]
            if math.isfinite(s["objective"] or math.nan):
                assert f"{s['objective_before']:.4g}" in s["reason"]


def test_rejection_reasons_come_from_the_numbers() -> None:
    myopic = StageDecision("torque_layer", "torque layer", 1.988, 3.04, False, "", model_before=1.988, model_after=2.235)
    assert "already worse than no change on its own model" in myopic.reason and "1.988 → 2.235" in myopic.reason
    disagree = StageDecision("torque_layer", "torque layer", 1.99, 3.04, False, "", model_before=2.0, model_after=1.5)
    assert "disagree" in disagree.reason and "-25.0 %" in disagree.reason and "+52.8 %" in disagree.reason
    no_model = StageDecision("corner_rounding", "corner rounding", 0.875, 1.22, False, "")
    assert "no model of its own" in no_model.reason
    # The torque layer of multi-layer on paper_capture (measured on main): its lattice model gives
    # the plan it started from +inf and its choice 3.133, executed 3.47 -> 4.878. It has a model.
    unscored = StageDecision("torque_layer", "torque layer", 3.47, 4.878, False, "", model_before=math.inf, model_after=3.133)
    assert "no model of its own" not in unscored.reason and "no finite objective (inf)" in unscored.reason
    ungated = StageDecision("greedy_policy", "greedy", 1.0, 1.2, True, "", 2.0, 1.9, gated=False)
    assert ungated.verdict == "kept (no gate; raised the objective)"


def test_unknown_variant_names_the_allowed_ones() -> None:
    with pytest.raises(ff.InvalidParameterError, match="paper-hook-eq12"):
        ff.compare("scenarios/paper_capture.toml", variants="unoptimized,nope")
