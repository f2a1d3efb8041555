"""File models report the file, the key path and the value of the first problem."""

from __future__ import annotations

from pathlib import Path

import pydantic
import pytest

from freefloat import ScenarioError
from freefloat._toml import StrictModel, load_model


class Circle(StrictModel):
    center: tuple[float, float]
    radius: float = pydantic.Field(gt=0)


class World(StrictModel):
    name: str
    obstacles: list[Circle] = []


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "world.toml"
    path.write_text(text)
    return path


def test_valid_file_loads(tmp_path: Path) -> None:
    world = load_model(World, write(tmp_path, 'name = "a"\n[[obstacles]]\ncenter = [1, 2]\nradius = 3\n'))
    assert world.obstacles[0].radius == 3.0


def test_bad_value_names_key_path_and_value(tmp_path: Path) -> None:
    path = write(tmp_path, 'name = "a"\n[[obstacles]]\ncenter = [1, 2]\nradius = 1\n[[obstacles]]\ncenter = [1, 2]\nradius = -1.5\n')
    with pytest.raises(ScenarioError) as info:
        load_model(World, path)
    assert info.value.key_path == "obstacles[1].radius"
    assert info.value.value == -1.5
    assert str(path) in str(info.value)


def test_misspelled_key_is_an_error(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError) as info:
        load_model(World, write(tmp_path, 'name = "a"\n[[obstacles]]\ncenter = [1, 2]\nradiu = 1\n'))
    assert info.value.key_path == "obstacles[0].radiu"
    assert "allowed keys here: center, radius" in str(info.value)


def test_malformed_toml_names_the_file(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError, match="not valid TOML"):
        load_model(World, write(tmp_path, "name = \n"))
