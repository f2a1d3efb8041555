"""Shared by the capture tests: a minimal capture scenario file on the paper robot."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).parent.parent

#: A capture scenario body (after the `robot` line) that loads and plans.
BASE = """
name = "t"
[start]
joints_rad = [-1.4, 0.6, 0.6]
[grasp]
point_m = [1.55, 0.9]
"""


def write_scenario(tmp_path: Path, text: str) -> Path:
    """Writes ``text`` as a capture scenario on robots/paper_3link.toml; returns its path."""
    p = tmp_path / "s.toml"
    p.write_text(f'robot = "{ROOT / "robots" / "paper_3link.toml"}"\n' + text)
    return p
