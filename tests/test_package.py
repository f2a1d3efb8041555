"""The package imports, reports its version, and its error classes have the documented bases."""

from __future__ import annotations

import subprocess
import sys

import freefloat


def test_version_matches_cli() -> None:
    out = subprocess.run(
        [sys.executable, "-m", "freefloat", "--version"], capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == f"freefloat {freefloat.__version__}"


def test_input_errors_are_value_errors() -> None:
    for cls in (freefloat.InvalidParameterError, freefloat.NonFiniteError, freefloat.ScenarioError):
        assert issubclass(cls, freefloat.FreefloatError)
        assert issubclass(cls, ValueError)


def test_scenario_error_names_file_key_and_value() -> None:
    err = freefloat.ScenarioError("world.toml", "obstacles[2].radius", -1.0, "must be > 0")
    assert str(err) == "world.toml: `obstacles[2].radius` = -1.0: must be > 0"
