"""Generated worlds from Python and the CLI: the same problem for the same seed, scenario files
that replay with `freefloat plan`, clear errors for bad parameters."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from typer.testing import CliRunner

import freefloat as ff
from freefloat.cli import app
from freefloat.errors import InvalidInputError

runner = CliRunner()


@pytest.mark.parametrize("family", ff.FAMILIES)
def test_every_family_generates_a_solvable_problem_that_round_trips_through_a_file(family: str, tmp_path: Path) -> None:
    g = ff.generate_world(family, seed=3)
    assert g.name == f"{family}_s3" and g.family == family
    world = g.world()
    sc = g.scenario
    assert world.is_point_valid(sc.problem.start) and world.is_point_valid(sc.problem.goal)
    # The exact shortest path (an oracle independent of the generator) reaches the goal.
    sp = ff.shortest_path(world, sc.problem.start, sc.problem.goal)
    assert sp is not None and sp.length >= math.dist(sc.problem.start, sc.problem.goal) - 1e-9
    # The file holds the same problem, bit for bit.
    loaded = ff.load_scenario(g.write(tmp_path / "w.toml"))
    assert loaded == sc
    assert ff.generate_world(family, seed=3) == g
    assert ff.generate_world(family, seed=4).scenario != sc


def test_parameters_are_applied_and_listed() -> None:
    g = ff.generate_world("slalom", seed=1, walls=6, gap=8.0)
    assert len(g.scenario.obstacles) == 6 and g.params == {"walls": 6, "gap": 8.0, "thickness": 3.0}
    keys = [p.key for p in ff.family_params("clutter")]
    assert keys == ["count", "max_size", "clearance"]
    kinds = {o.kind for o in ff.generate_world("clutter", seed=0).scenario.obstacles}
    assert kinds == {"circle", "rect", "rotated_rect", "polygon"}


@pytest.mark.parametrize(
    ("family", "params", "words"),
    [
        ("clutter", {"count": 10**9}, ["count", "≤ 400"]),
        ("slalom", {"walls": 2.5}, ["walls", "integer"]),
        ("slalom", {"wals": 3}, ["wals", "walls, gap, thickness"]),
        ("maze", {}, ["family", "slalom, bug_trap"]),
        ("open_field", {"count": "7"}, ["count", "integer", "\"7\""]),
    ],
)
def test_bad_parameters_are_clear_errors(family: str, params: dict, words: list[str]) -> None:
    with pytest.raises(InvalidInputError) as err:
        ff.generate_world(family, seed=0, **params)
    assert all(w in str(err.value) for w in words), str(err.value)


def test_the_cli_writes_a_file_that_freefloat_plan_replays(tmp_path: Path) -> None:
    out = tmp_path / "trap.toml"
    res = runner.invoke(app, ["generate", "bug_trap", "--seed", "2", "--param", "mouth=6", "--out", str(out)])
    assert res.exit_code == 0, res.output
    assert ff.load_scenario(out) == ff.generate_world("bug_trap", seed=2, mouth=6).scenario
    res = runner.invoke(app, ["plan", str(out), "--planner", "rrt_connect", "--max-iterations", "20000", "--time-limit", "5"])
    assert res.exit_code == 0 and "exact" in res.output, res.output
    # An existing file is not overwritten without --force; bad --param is one line, exit 2.
    res = runner.invoke(app, ["generate", "bug_trap", "--out", str(out)])
    assert res.exit_code == 2 and "--force" in res.output
    res = runner.invoke(app, ["generate", "slalom", "--param", "walls"])
    assert res.exit_code == 2 and "KEY=NUMBER" in res.output
