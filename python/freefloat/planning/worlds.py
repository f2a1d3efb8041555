"""Seeded generators of 2D planning problems in five families of worlds, for tuning and
benchmarking planners on many problems of a kind (docs/world-families.md).

>>> import freefloat as ff
>>> g = ff.generate_world("slalom", seed=3, walls=5)
>>> result = ff.plan_scenario(g.scenario, max_iterations=2000, time_limit_s=None)
>>> g.write("slalom_s3.toml")  # doctest: +SKIP  (then: freefloat plan slalom_s3.toml)

Every world is 100 m × 100 m; the same family, seed and parameters give the same problem on
every machine (the generator is in the Rust core, seeded ChaCha8).
"""

from __future__ import annotations

import dataclasses
import tomllib
from pathlib import Path

from freefloat import _core
from freefloat.planning.planner import World, _count
from freefloat.planning.scenario import Scenario, scenario_from_dict

#: The family names: slalom, bug_trap, narrow_passage, clutter, open_field.
FAMILIES: tuple[str, ...] = tuple(_core.world_families())


@dataclasses.dataclass(frozen=True)
class FamilyParam:
    """One parameter of a family: its key, default, allowed range, whether it is a count, and
    what it sets (with its unit)."""

    key: str
    default: float
    min: float
    max: float
    count: bool
    doc: str


def family_params(family: str) -> list[FamilyParam]:
    """The parameters of ``family``; an unknown family raises ``InvalidParameterError``."""
    return [FamilyParam(*row) for row in _core.world_family_params(str(family))]


@dataclasses.dataclass(frozen=True)
class GeneratedWorld:
    """A generated problem: ``scenario`` (world, start, goal, planner defaults) and ``toml``,
    the same as a scenario file's text; ``params`` holds every parameter's value."""

    family: str
    seed: int
    params: dict[str, float | int]
    scenario: Scenario
    toml: str

    @property
    def name(self) -> str:
        """``<family>_s<seed>``."""
        return self.scenario.name

    def world(self) -> World:
        """The world (bounds and obstacles)."""
        return self.scenario.world()

    def write(self, path: str | Path) -> Path:
        """Writes the scenario file (replayed with ``freefloat plan PATH``); returns the path."""
        p = Path(path)
        p.write_text(self.toml, encoding="utf-8")
        return p


def generate_world(family: str, seed: int = 0, **params: int | float) -> GeneratedWorld:
    """The problem of ``family`` generated from ``seed`` with ``params`` (see
    :func:`family_params`); unknown keys and values out of range raise an
    ``InvalidInputError`` naming the key, the value and what is allowed."""
    seed = _count("seed", seed, 0)
    text = _core.generate_world_toml(str(family), seed, dict(params))
    scenario = scenario_from_dict(tomllib.loads(text), f"<generated {family} seed {seed}>")
    values: dict[str, float | int] = {}
    for p in family_params(family):
        v = params.get(p.key, p.default)
        values[p.key] = int(v) if p.count else float(v)
    return GeneratedWorld(family=str(family), seed=seed, params=values, scenario=scenario, toml=text)
