"""Campaign specifications (``freefloat campaign SPEC.toml``, format in docs/campaigns.md): a
grid of worlds × planners × option sets × seeds, expanded into runs, each with a key that is the
hash of its full description (the world file's content included), so a store knows which runs
are done whatever order they were run in.
"""

from __future__ import annotations

import hashlib
import itertools
import json
from pathlib import Path
from typing import Annotated, Any, Union

import pydantic

from freefloat._toml import StrictModel, load_model
from freefloat.errors import ScenarioError

#: The largest grid a campaign may expand to (every run is one row of the store).
MAX_RUNS = 1_000_000

#: Keys of an option set that are run limits rather than planner options.
LIMIT_KEYS = ("time_limit_s", "max_iterations", "first_solution", "cost_threshold")

OptionValue = Union[bool, int, float, str]


class WorldEntry(StrictModel):
    """A world of the grid: a scenario file (a 2D world, or a capture scenario naming a robot),
    or a generated problem (``generator`` = a family of :mod:`freefloat.planning.worlds`, its ``seed``
    and ``params``), written as a scenario file into the campaign's output directory."""

    scenario: str | None = None
    generator: str | None = None
    seed: Annotated[int, pydantic.Field(ge=0)] = 0
    params: dict[str, Union[int, float]] = {}
    #: Name in the results (default: the file's stem, or ``<family>_s<seed>``).
    name: str | None = None

    @pydantic.model_validator(mode="after")
    def _one_source(self) -> WorldEntry:
        if (self.scenario is None) == (self.generator is None):
            raise ValueError("give either `scenario` (a file) or `generator` (a world family)")
        if self.scenario is not None and (self.params or self.seed):
            raise ValueError("`seed` and `params` belong to a `generator` world")
        return self


class PlannerEntry(StrictModel):
    """A planner of the grid: a planner name or a benchmark variant (``freefloat.planning.bench.VARIANTS``)."""

    name: str
    #: Name in the results (default: ``name``).
    label: str | None = None
    #: Options of this planner in every run (merged under each option set of the grid).
    options: dict[str, OptionValue] = {}


class SeedRange(StrictModel):
    """Seeds ``start``, ``start + 1``, ..., ``start + count − 1``."""

    start: Annotated[int, pydantic.Field(ge=0)] = 0
    count: Annotated[int, pydantic.Field(ge=1, le=MAX_RUNS)]


class CampaignFile(StrictModel):
    """A campaign file."""

    name: str
    description: str = ""
    worlds: list[WorldEntry] = pydantic.Field(min_length=1)
    planners: list[PlannerEntry] = pydantic.Field(min_length=1)
    #: The option axis of the grid: each key lists its values; the grid takes every combination.
    #: Keys are planner options (``step``) or run limits (:data:`LIMIT_KEYS`).
    options: dict[str, list[OptionValue]] = {}
    seeds: list[Annotated[int, pydantic.Field(ge=0)]] | SeedRange


class Run(StrictModel):
    """One run of the grid, with everything that decides its result."""

    world: str
    world_kind: str  # "2d" or "capture"
    scenario_path: str
    scenario_sha256: str
    planner: str
    label: str
    options: dict[str, OptionValue]
    seed: int
    #: Results of another freefloat version are other results: the version is part of the key.
    freefloat_version: str

    @property
    def key(self) -> str:
        """The hash of the run's full description (the world by its content, not its path)."""
        desc = self.model_dump(exclude={"scenario_path"})
        return hashlib.sha256(json.dumps(desc, sort_keys=True).encode()).hexdigest()


def _seeds(spec: CampaignFile) -> list[int]:
    if isinstance(spec.seeds, SeedRange):
        return list(range(spec.seeds.start, spec.seeds.start + spec.seeds.count))
    return list(dict.fromkeys(spec.seeds))  # duplicates would be the same run twice


def _generated(source: str, i: int, w: WorldEntry, worlds_dir: Path | None) -> Path:
    """The scenario file of a generated world, written into ``worlds_dir``."""
    try:
        from freefloat.planning.worlds import generate_world
    except ImportError:
        raise ScenarioError(source, f"worlds[{i}].generator", w.generator, "this freefloat has no world generators (freefloat.planning.worlds)") from None
    if worlds_dir is None:
        raise ScenarioError(source, f"worlds[{i}].generator", w.generator, "generated worlds need an output directory to write their scenario files")
    try:
        g = generate_world(str(w.generator), w.seed, **w.params)
    except ValueError as err:
        raise ScenarioError(source, f"worlds[{i}]", {"generator": w.generator, "seed": w.seed, "params": w.params}, str(err)) from None
    worlds_dir.mkdir(parents=True, exist_ok=True)
    # The file is named by its content, so two entries with the same problem share it and a
    # changed generator writes a new file rather than changing the content of stored runs' file.
    digest = hashlib.sha256(g.toml.encode()).hexdigest()[:16]
    return g.write(worlds_dir / f"{g.name}_{digest}.toml").resolve()


def load_campaign(path: str | Path, worlds_dir: str | Path | None = None) -> tuple[CampaignFile, list[Run]]:
    """Reads a campaign file and expands its grid into runs (world files relative to the
    campaign file; generated worlds written into ``worlds_dir``). Errors name the file, the key
    and the value; nothing is planned here, but every world file is loaded and every planner
    and option key is checked against it."""
    from freefloat._core import __version__
    from freefloat.planning.bench import resolve
    from freefloat.capture.planner import is_capture_scenario, load_capture_scenario
    from freefloat.planning.planner import PLANNERS
    from freefloat.planning.scenario import load_scenario

    source = str(path)
    spec = load_model(CampaignFile, path)
    base = Path(path).resolve().parent
    seeds = _seeds(spec)
    option_sets = [dict(zip(spec.options, combo)) for combo in itertools.product(*spec.options.values())]
    for key, values in spec.options.items():
        if not values:
            raise ScenarioError(source, f"options.{key}", values, "an empty list of values (the grid would have no runs)")
    total = len(spec.worlds) * len(spec.planners) * len(option_sets) * len(seeds)
    if total > MAX_RUNS:
        raise ScenarioError(source, "options", total, f"the grid has {total} runs; allowed: at most {MAX_RUNS}")
    worlds: list[tuple[str, str, Path, str]] = []
    for i, w in enumerate(spec.worlds):
        if w.generator is not None:
            file = _generated(source, i, w, None if worlds_dir is None else Path(worlds_dir))
            default_name = f"{w.generator}_s{w.seed}"
        else:
            file = (base / str(w.scenario)).resolve()
            default_name = file.stem
            if not file.is_file():
                raise ScenarioError(source, f"worlds[{i}].scenario", w.scenario, f"no such file ({file})")
        kind = "capture" if is_capture_scenario(file) else "2d"
        (load_capture_scenario if kind == "capture" else load_scenario)(file)  # errors name the world file
        worlds.append((w.name or default_name, kind, file, hashlib.sha256(file.read_bytes()).hexdigest()))
    world_names = [wn for wn, _, _, _ in worlds]
    dup_worlds = sorted({wn for wn in world_names if world_names.count(wn) > 1})
    if dup_worlds:
        raise ScenarioError(source, "worlds", dup_worlds, "two worlds with the same name; give them distinct `name`s")
    planners: list[tuple[str, str, dict[str, OptionValue]]] = []
    for i, p in enumerate(spec.planners):
        try:
            name, variant_options = resolve(p.name)
        except ValueError as err:
            raise ScenarioError(source, f"planners[{i}].name", p.name, str(err)) from None
        planners.append((name, p.label or p.name, {**variant_options, **p.options}))
    labels = [label for _, label, _ in planners]
    dup = sorted({lab for lab in labels if labels.count(lab) > 1})
    if dup:
        raise ScenarioError(source, "planners", dup, "two planners with the same label; give them distinct `label`s")
    runs = []
    for (world, kind, file, digest), (name, label, base_options), options, seed in itertools.product(worlds, planners, option_sets, seeds):
        runs.append(Run(world=world, world_kind=kind, scenario_path=str(file), scenario_sha256=digest, planner=name,
                        label=label, options={**base_options, **options}, seed=seed, freefloat_version=__version__))
    _check_options(source, runs, PLANNERS)
    return spec, runs


def _check_options(source: str, runs: list[Run], planners: tuple[str, ...]) -> None:
    """Each distinct (world, planner, options) once through the core's option checks, so a bad
    key fails before the campaign starts rather than in every run."""
    from freefloat import _core
    from freefloat.errors import InvalidInputError
    from freefloat.planning.scenario import load_scenario

    seen: set[str] = set()
    for run in runs:
        sig = json.dumps([run.scenario_path, run.planner, run.options], sort_keys=True)
        if sig in seen:
            continue
        seen.add(sig)
        opts = {k: v for k, v in run.options.items() if k not in LIMIT_KEYS}
        try:
            if run.world_kind == "2d":
                if run.planner not in planners:
                    raise InvalidInputError(f"unknown planner `{run.planner}`; known: {', '.join(planners)}")
                sc = load_scenario(run.scenario_path)
                _core.check_planner_options(run.planner, opts, sc.bounds.min, sc.bounds.max)
            else:
                from freefloat.capture.planner import load_capture_scenario

                unused = [k for k in ("first_solution", "cost_threshold") if k in run.options]
                if unused:
                    raise InvalidInputError(f"`{unused[0]}` is a limit of 2D runs only; a capture scenario's planner takes time_limit_s and max_iterations")
                load_capture_scenario(run.scenario_path).with_overrides(planner=capture_planner_section(run))
        except InvalidInputError as err:
            raise ScenarioError(source, "planners / options", {"planner": run.planner, "options": run.options, "world": run.world}, str(err)) from None


def capture_planner_section(run: Run) -> dict[str, Any]:
    """The ``[planner]`` overrides of a capture scenario for this run: the limits at the top,
    the planner's options in ``options``."""
    limits = {k: v for k, v in run.options.items() if k in ("time_limit_s", "max_iterations")}
    options = {k: v for k, v in run.options.items() if k not in LIMIT_KEYS}
    section: dict[str, Any] = {"name": run.planner, **limits}
    if options:
        section["options"] = options
    return section
