"""The animated GIF of a capture: the arm and the drifting base over time, base-frame obstacles
moving with the base; one panel per run, so that the plan before and after optimization play
side by side (``freefloat compare``'s report).

Only the moving artists are redrawn per frame (blitting onto a cached background of the static
obstacles, axes and start/goal markers), and all frames share one adaptive palette; both keep the
GIF of a run to a fraction of a second (docs/benchmarks.md).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from freefloat import figure_style as fs
from freefloat.capture.plots import BASE_OBSTACLE, _frame, _start_goal, body_outlines, draw_obstacles, draw_robot, obstacle_outline

if TYPE_CHECKING:
    from freefloat.capture.planner import CaptureResult

#: Frames and rate of the animation: 36 frames at 10 frames/s play a capture in 3.6 s.
FRAMES = 36
FPS = 10


class _Panel:
    """The moving artists of one run's panel and how to place them at a sample."""

    def __init__(self, ax: Any, label: str, result: CaptureResult, idx: np.ndarray) -> None:
        from matplotlib.patches import Circle, Polygon

        sc = result.scenario
        tr = result.trajectory
        self.q, self.ee, self.t, self.idx = tr.q, tr.ee, tr.t, idx
        self.outlines = body_outlines(sc.robot, tr.q[idx])
        _frame(ax, result, [tr.ee])
        draw_obstacles(ax, sc, tr.q[0], base=False)
        _start_goal(ax, result)
        ax.set_title(label)
        self.moving: list[tuple[Any, Any]] = []
        for o in sc.file.base_obstacles:
            kind, geo = obstacle_outline(o, tr.q[0])
            style = {**BASE_OBSTACLE, "animated": True}
            patch = Circle(geo[0], geo[1], **style) if kind == "circle" else Polygon(geo, closed=True, **style)
            self.moving.append((o, ax.add_patch(patch)))
        self.bodies = draw_robot(ax, self.outlines[0])
        (self.base_trace,) = ax.plot([], [], color=fs.BASE_TRACE, linewidth=1.2, zorder=6, animated=True)
        (self.ee_trace,) = ax.plot([], [], color=fs.PATH, linewidth=1.0, zorder=6, animated=True)
        self.clock = ax.text(0.02, 0.97, "", transform=ax.transAxes, va="top", fontsize=8, animated=True, zorder=8)
        for a in self.bodies:
            a.set_animated(True)
        self.ax = ax

    def artists(self) -> list[Any]:
        return [p for _, p in self.moving] + self.bodies + [self.base_trace, self.ee_trace, self.clock]

    def place(self, k: int) -> None:
        """Moves the artists to frame ``k``; a run shorter than another holds its last pose."""
        k = min(k, len(self.idx) - 1)
        i = int(self.idx[k])
        for o, patch in self.moving:
            kind, geo = obstacle_outline(o, self.q[i])
            if kind == "circle":
                patch.set_center(geo[0])
            else:
                patch.set_xy(geo)
        for artist, (kind, geo) in zip(self.bodies, self.outlines[k]):
            if kind == "box":
                artist.set_xy(geo)
            else:
                artist.set_data([geo[0][0], geo[1][0]], [geo[0][1], geo[1][1]])
        self.base_trace.set_data(self.q[: i + 1, 0], self.q[: i + 1, 1])
        self.ee_trace.set_data(self.ee[: i + 1, 0], self.ee[: i + 1, 1])
        self.clock.set_text(f"t = {self.t[i]:.2f} s")


@fs.styled
def write_gif(runs: Sequence[tuple[str, CaptureResult]], path: Path, frames: int = FRAMES, fps: int = FPS) -> Path:
    """An animated GIF of the solved ``runs`` (label, result), one panel each, all on the same
    clock (the same fraction of each run's duration per frame)."""
    from PIL import Image

    runs = [(label, r) for label, r in runs if len(r.trajectory.t)]
    if not runs:
        raise ValueError("no run with a trajectory to animate")
    plt = fs.pyplot()
    fig, axes = plt.subplots(1, len(runs), figsize=(4.2 * len(runs), 3.9), squeeze=False, dpi=100)
    panels = [_Panel(ax, label, r, np.unique(np.linspace(0, len(r.trajectory.q) - 1, frames).round().astype(int)))
              for ax, (label, r) in zip(axes[0], runs)]
    canvas = fig.canvas
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)
    frames_rgb = []
    for k in range(frames):
        canvas.restore_region(background)
        for panel in panels:
            panel.place(k)
            for artist in panel.artists():
                panel.ax.draw_artist(artist)
        frames_rgb.append(Image.fromarray(np.asarray(canvas.buffer_rgba())[..., :3].copy()))
    # One palette for every frame, from the last (it has every colour: the traces are complete):
    # quantizing each frame on its own is the slow part and makes colours flicker.
    palette = frames_rgb[-1].quantize(colors=128)
    images = [im.quantize(palette=palette, dither=Image.Dither.NONE) for im in frames_rgb]
    plt.close(fig)
    path.parent.mkdir(parents=True, exist_ok=True)
    images[0].save(path, save_all=True, append_images=images[1:], duration=int(1000 / fps), loop=0)
    return path
