"""Every figure says what it claims: axis labels with units, a tree drawn from its root, legends
in words, the paths in frame, every variant's curve visible, captions beside the figure (not in
it), and the formats and dpi asked for. The figures are caught as they are saved (the module's
``save`` wrapped), so the tests read the matplotlib objects, not pixels."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import freefloat as ff
from freefloat import figure_style
from freefloat.capture import plots as capture_plots
from freefloat.compare import plots as compare_plots
from freefloat.planning import plots as plotting
from freefloat.capture.planner import CaptureTree

ROOT = Path(__file__).resolve().parent.parent
PAPER = ROOT / "scenarios" / "paper_capture.toml"


class Caught:
    """The figures saved through the wrapped modules: file stem → (figure, caption)."""

    def __init__(self) -> None:
        self.figures: dict[str, tuple[Any, str]] = {}

    def wrap(self, monkeypatch: pytest.MonkeyPatch, *modules: Any) -> None:
        for module in modules:
            original = module.save

            def save(fig: Any, path: Any, caption: str, _original: Any = original) -> Path:
                self.figures[Path(path).stem] = (fig, caption)
                return _original(fig, path, caption)

            monkeypatch.setattr(module, "save", save)


def _data_axes(fig: Any) -> list[Any]:
    """The axes that plot data (not colorbars, not switched off)."""
    return [ax for ax in fig.axes if ax.axison and ax.get_label() != "<colorbar>"]


def _legend_texts(fig: Any) -> list[str]:
    """The entries of the axes legends and of the figure's own (the maps put theirs below)."""
    legends = [ax.get_legend() for ax in fig.axes if ax.get_legend()] + list(fig.legends)
    return [t.get_text() for leg in legends for t in leg.get_texts()]


def _assert_labelled(fig: Any, name: str) -> None:
    """Every data axes has an x and a y label with a unit (in parentheses), where it is not an
    inner panel of a shared grid (label_outer) — then its row/column neighbour carries it."""
    axes = _data_axes(fig)
    assert axes, name
    xl = [ax.get_xlabel() for ax in axes if ax.get_xlabel()]
    yl = [ax.get_ylabel() for ax in axes if ax.get_ylabel()]
    assert xl and yl, f"{name}: no axis labels"
    for label in xl + yl:
        assert "(" in label and ")" in label, f"{name}: label without a unit: {label!r}"
    for ax in axes:
        shared_x = len(ax.get_shared_x_axes().get_siblings(ax)) > 1
        shared_y = len(ax.get_shared_y_axes().get_siblings(ax)) > 1
        assert ax.get_xlabel() or shared_x, f"{name}: an axes without an x label"
        assert ax.get_ylabel() or shared_y, f"{name}: an axes without a y label"


# ---- options and files ----


def test_options_are_validated_with_the_field_named() -> None:
    with pytest.raises(ff.InvalidParameterError, match=r"`format`: gif; allowed: one or more of png, svg, pdf"):
        ff.FigureOptions(formats=("png", "gif"))
    with pytest.raises(ff.InvalidParameterError, match=r"`dpi`: 10; allowed: an integer from 50 to 1200"):
        ff.FigureOptions(dpi=10)
    with pytest.raises(ff.InvalidParameterError, match="`dpi`"):
        ff.FigureOptions(dpi=True)  # a bool is not a resolution
    assert figure_style.parse_formats(["png,SVG", "pdf", "png"]) == ("png", "svg", "pdf")


@pytest.fixture(scope="module")
def planned() -> ff.CaptureResult:
    res = ff.plan_capture(PAPER)
    assert res.status == "exact", res.message
    return res


def test_every_format_and_a_caption_per_figure(planned: ff.CaptureResult, tmp_path: Path) -> None:
    with ff.figure_options(formats=("png", "svg", "pdf"), dpi=60, titles=False):
        path = capture_plots.plot_path(planned, tmp_path / "fig15_path.png")
    assert path == tmp_path / "fig15_path.png"
    assert (tmp_path / "fig15_path.svg").read_text().lstrip().startswith(("<?xml", "<svg"))
    assert (tmp_path / "fig15_path.pdf").read_bytes().startswith(b"%PDF")
    from PIL import Image

    with Image.open(path) as im:
        dpi = im.info.get("dpi", (0, 0))[0]
    assert round(dpi) == 60
    caption = figure_style.read_caption(path)
    assert caption and caption.startswith("Fig. 15. paper_capture") and "goal error" in caption
    # The caption is not in the image: its text stays text in the SVG, so look there.
    svg = (tmp_path / "fig15_path.svg").read_text()
    assert "goal error" not in svg and "Planned path" not in svg  # --no-titles: no title either
    assert "x (m, inertial)" in svg


# ---- capture figures ----


@pytest.fixture(scope="module")
def capture_figures(planned: ff.CaptureResult, tmp_path_factory: pytest.TempPathFactory) -> dict[str, tuple[Any, str]]:
    caught = Caught()
    with pytest.MonkeyPatch.context() as mp:
        caught.wrap(mp, capture_plots)
        maps = capture_plots.default_maps(planned.scenario, n=20)
        d = tmp_path_factory.mktemp("capture_figures")
        capture_plots.plot_tree_expansion(planned, d / "fig11_tree_expansion.png")
        capture_plots.plot_flexibility(planned, maps, d / "fig12_flexibility.png")
        capture_plots.plot_pruned(planned, d / "fig13_pruned.png")
        capture_plots.plot_manipulability(planned, maps, d / "fig14_manipulability.png")
        capture_plots.plot_path(planned, d / "fig15_path.png")
        capture_plots.plot_snapshots(planned, d / "fig23a_snapshots.png")
    return caught.figures


@pytest.mark.parametrize("name", ["fig11_tree_expansion", "fig12_flexibility", "fig13_pruned", "fig14_manipulability",
                                  "fig15_path", "fig23a_snapshots"])
def test_capture_figure_axes_have_units_and_a_numbered_caption(capture_figures: dict[str, tuple[Any, str]], name: str) -> None:
    fig, caption = capture_figures[name]
    _assert_labelled(fig, name)
    paper = re.match(r"fig(\d+[ab]?)_", name).group(1)
    assert caption.startswith(f"Fig. {paper}. paper_capture"), caption
    suptitle = fig._suptitle.get_text() if fig._suptitle is not None else ""
    titles = [ax.get_title() for ax in fig.axes] + [suptitle]
    assert all("_" not in t and len(t) <= 45 for t in titles), titles  # short, no file-style names


def test_fig14_left_panel_is_a_labelled_map(capture_figures: dict[str, tuple[Any, str]]) -> None:
    fig, _ = capture_figures["fig14_manipulability"]
    left = _data_axes(fig)[0]
    assert left.get_xlabel() == "x (m, inertial)" and left.get_ylabel() == "y (m, inertial)"


def test_fig13_legend_names_the_reasons_in_words(capture_figures: dict[str, tuple[Any, str]]) -> None:
    fig, _ = capture_figures["fig13_pruned"]
    texts = _legend_texts(fig)
    assert any(t.startswith("kept (") for t in texts)
    for t in texts:
        assert "_" not in t, t  # no internal names such as low_flexibility, no_ik
    pruned = [t for t in texts if t.startswith("pruned: ")]
    assert pruned and all(t.split(": ", 1)[1].rsplit(" (", 1)[0] in capture_plots.PRUNE_REASONS.values() for t in pruned)


def _reaches_root(segments: np.ndarray, root: np.ndarray) -> bool:
    """Every segment's parent end is the root or the child end of another segment, and
    following parents from any child ends at the root."""
    parent_of = {tuple(child): tuple(parent) for parent, child in segments}
    root_t = tuple(root)
    for child in parent_of:
        seen, node = set(), child
        while node != root_t:
            if node in seen or node not in parent_of:
                return False
            seen.add(node)
            node = parent_of[node]
    return True


def test_fig11_every_snapshot_is_one_tree_from_the_root(capture_figures: dict[str, tuple[Any, str]], planned: ff.CaptureResult) -> None:
    from matplotlib.collections import LineCollection

    fig, caption = capture_figures["fig11_tree_expansion"]
    root = planned.tree.nodes[planned.tree.parents < 0][0]
    panels = [ax for ax in _data_axes(fig)]
    assert len(panels) == 4
    counts = []
    for ax in panels:
        (tree,) = [c for c in ax.collections if isinstance(c, LineCollection)]
        segments = np.asarray(tree.get_segments())
        assert len(segments) and _reaches_root(segments, root), ax.get_title()
        counts.append(len(segments))
    assert counts == sorted(counts) and counts[-1] == int(np.sum(planned.tree.parents >= 0))


def test_snapshot_edges_join_nodes_to_the_ancestor_that_existed() -> None:
    """A hand-made rewired tree: node 3 (added at iteration 3) was rewired at the end onto node 4
    (added at 4). At iteration 3 the tree had nodes 0-3, and 3 hangs on 4's parent 1."""
    nodes = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [1.5, 1.0], [1.2, 0.6]])
    parents = np.array([-1, 0, 1, 4, 1])
    tree = CaptureTree(nodes=nodes, parents=parents, iteration=np.arange(5))
    at3 = capture_plots.snapshot_edges(tree, 3)
    assert {(tuple(p), tuple(c)) for p, c in at3} == {((0.0, 0.0), (1.0, 0.0)), ((1.0, 0.0), (2.0, 0.0)), ((1.0, 0.0), (1.5, 1.0))}
    assert _reaches_root(at3, nodes[0])
    assert len(capture_plots.snapshot_edges(tree, 4)) == 4
    # The final tree's own edges (the old drawing) leave node 3 floating at iteration 3.
    assert not _reaches_root(tree.edges(3), nodes[0])


# ---- compare figures ----


@pytest.fixture(scope="module")
def compare_figures(tmp_path_factory: pytest.TempPathFactory) -> tuple[ff.Comparison, dict[str, tuple[Any, str]]]:
    c = ff.compare(PAPER, variants="unoptimized,resolved-rate,multi-layer")
    caught = Caught()
    with pytest.MonkeyPatch.context() as mp:
        caught.wrap(mp, compare_plots, capture_plots)
        c.write(tmp_path_factory.mktemp("compare_figures"), gif=False)
    return c, caught.figures


@pytest.mark.parametrize("name", ["fig19_joint_velocities", "fig20_joint_accelerations", "fig21_joint_torques", "fig22_base_velocity"])
def test_time_series_show_every_variant_on_top_of_the_baseline(compare_figures: tuple[ff.Comparison, dict[str, tuple[Any, str]]], name: str) -> None:
    c, figures = compare_figures
    fig, caption = figures[name]
    _assert_labelled(fig, name)
    assert all(ax.get_xlabel() == "time (s)" for ax in fig.axes if ax.get_xlabel())
    assert caption.startswith(f"Fig. {name[3:5]}. ") and "unoptimized (blue) vs multi-layer (greedy) (red)" in caption
    assert "also resolved rate" in caption
    assert len(fig._suptitle.get_text()) <= 40  # short: the figure is not clipped by a caption-long title
    for ax in _data_axes(fig):
        lines = {ln.get_label(): ln for ln in ax.get_lines()}
        assert {"unoptimized", "resolved rate", "multi-layer (greedy)"} <= set(lines), list(lines)
        base, other = lines["unoptimized"], lines["resolved rate"]
        # The resolved-rate curve (close to the unoptimized one) is drawn above it, dashed.
        assert other.get_zorder() > base.get_zorder() and other.get_linestyle() == "--"
    assert set(_legend_texts(fig)) == {"unoptimized", "resolved rate", "multi-layer (greedy)"}


def test_fig17_is_framed_on_the_paths(compare_figures: tuple[ff.Comparison, dict[str, tuple[Any, str]]], planned: ff.CaptureResult) -> None:
    c, figures = compare_figures
    fig, caption = figures["fig17_dynamic_path"]
    ax = _data_axes(fig)[0]
    run = c.runs["multi-layer"].result
    pts = np.vstack([run.ee_path_kinematic, run.ee_path, run.trajectory.ee, run.scenario.grasp_point[None, :]])
    span = max(np.ptp(pts[:, 0]), np.ptp(pts[:, 1]))
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    # At most the paths' extent plus the 25 % pad each side (and the equal-aspect stretch), not the workspace.
    assert max(x1 - x0, y1 - y0) <= 1.6 * span + 1e-9, (x1 - x0, y1 - y0, span)
    assert "executed objective J" in caption and "Stages kept" in caption


def test_scenario_picture_has_the_paths_before_and_after(compare_figures: tuple[ff.Comparison, dict[str, tuple[Any, str]]]) -> None:
    c, figures = compare_figures
    fig, caption = figures["scenario"]
    _assert_labelled(fig, "scenario")
    assert {"unoptimized", "multi-layer (greedy)", "grasp point"} <= set(_legend_texts(fig))
    assert "executed end-effector path" in caption


# ---- 2D planner figures ----


def test_plan_figure_labels_and_title(tmp_path: Path) -> None:
    sc = ff.load_scenario(ROOT / "scenarios" / "paper_2d.toml")
    res = ff.plan_scenario(sc, planner="improved_rrt_star", seed=1, time_limit_s=None, max_iterations=300)
    caught = Caught()
    with pytest.MonkeyPatch.context() as mp:
        caught.wrap(mp, plotting)
        plotting.plot_plan(tmp_path / "plan.png", sc.world(), res, sc.problem.start, sc.problem.goal)
    fig, caption = caught.figures["plan"]
    ax = fig.axes[0]
    assert ax.get_xlabel() == "x (m)" and ax.get_ylabel() == "y (m)"
    assert ax.get_title().startswith("improved RRT*: ") and "_" not in ax.get_title()
    assert f"after {res.stats['iterations']} iterations" in caption


def test_best_cost_quantiles_only_fall() -> None:
    """Three runs: A solves at 1 s with 10 m and improves to 8 m at 3 s; B solves at 2 s with 20 m
    (a long first path); C never solves. Over all runs (unsolved = inf), the median is inf until
    2 of 3 have solved (2 s), then the larger of A and B, and never rises: the median over the
    solved runs only would have gone 10 → 15 at 2 s."""
    a = np.array([[1.0, 10, 10.0], [3.0, 30, 8.0]])
    b = np.array([[2.0, 20, 20.0]])
    c = np.zeros((0, 3))
    grid = np.array([0.5, 1.5, 2.5, 3.5])
    q1, med, q3 = plotting.best_cost_quantiles([a, b, c], grid)
    # "lower" percentile of 3 sorted values: the 50th is the 2nd smallest.
    assert list(med) == [np.inf, np.inf, 20.0, 20.0]
    assert list(q1) == [np.inf, 10.0, 10.0, 8.0]
    assert list(q3) == [np.inf, np.inf, 20.0, 20.0]
    for quantile in (q1, med, q3):
        assert all(later <= earlier for earlier, later in zip(quantile, quantile[1:]))


# ---- the figures without a test of their own before (issue 15 review) ----


def test_fig23b_is_labelled_and_its_caption_has_the_one_violation_count(planned: ff.CaptureResult, tmp_path: Path) -> None:
    from freefloat.capture.planner import plan_ablation

    ablation = plan_ablation(planned)
    caught = Caught()
    with pytest.MonkeyPatch.context() as mp:
        caught.wrap(mp, capture_plots)
        capture_plots.plot_ablation(ablation, tmp_path / "fig23b_no_whole_arm.png")
    fig, caption = caught.figures["fig23b_no_whole_arm"]
    _assert_labelled(fig, "fig23b")
    assert caption.startswith("Fig. 23b. paper_capture")
    assert f"{ablation.summary['n_violations']} of {len(ablation.trajectory.t)} samples" in caption


@pytest.mark.parametrize("name", ["fig16_energy_map", "metrics_bars", "attribution"])
def test_compare_figures_are_labelled_in_words(compare_figures: tuple[ff.Comparison, dict[str, tuple[Any, str]]], name: str) -> None:
    _, figures = compare_figures
    fig, caption = figures[name]
    axes = _data_axes(fig)
    assert axes and caption
    if name == "fig16_energy_map":
        _assert_labelled(fig, name)
    else:  # bars: every panel says what it measures; the legend and ticks are names, not keys
        assert all(ax.get_title() and ax.get_ylabel() for ax in axes), name
        words = _legend_texts(fig) + [t.get_text() for ax in axes for t in ax.get_xticklabels()]
        assert words and not [w for w in words if re.fullmatch(r"[a-z0-9]+(_[a-z0-9]+)+", w)], words
    if name == "attribution":
        assert "energy layer" in _legend_texts(fig)  # multi-layer's kept stage, by its label


@pytest.fixture(scope="module")
def bench_figures(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict[str, Any], dict[str, tuple[Any, str]], float]:
    """`bench planners` on paper_2d, 3 iteration-limited runs of two planners (a few seconds)."""
    from freefloat.planning import bench

    sc = ff.load_scenario(ROOT / "scenarios" / "paper_2d.toml")
    shortest = ff.shortest_to_goal_region(sc.world(), sc.problem.start, sc.problem.goal, sc.problem.goal_tolerance)
    caught = Caught()
    with pytest.MonkeyPatch.context() as mp:
        caught.wrap(mp, plotting)
        summary = bench.run_benchmark(sc, 3, planners=("rrt_connect", "improved_rrt_star"), time_limit_s=0.05,
                                      out_dir=tmp_path_factory.mktemp("bench"))
    return summary, caught.figures, shortest


def test_trees_figure_says_when_each_tree_was_taken(bench_figures: tuple[dict[str, Any], dict[str, tuple[Any, str]], float]) -> None:
    _, figures, _ = bench_figures
    fig, caption = figures["trees"]
    _assert_labelled(fig, "trees")
    titles = [ax.get_title() for ax in _data_axes(fig)]
    assert len(titles) == 2 and all(re.search(r"\d+ states", t) for t in titles), titles
    assert "not the benchmark's timed runs" in caption


def test_box_plots_and_best_cost_are_labelled(bench_figures: tuple[dict[str, Any], dict[str, tuple[Any, str]], float]) -> None:
    _, figures, shortest = bench_figures
    fig, _ = figures["boxplots"]
    axes = _data_axes(fig)
    assert len(axes) == 5 and all(ax.get_ylabel() for ax in axes)
    assert {t.get_text() for t in axes[0].get_xticklabels()} == {"RRT-Connect", "improved RRT*"}
    fig, _ = figures["best_cost"]
    ax = _data_axes(fig)[0]
    assert ax.get_xlabel() == "time (s)" and ax.get_ylabel() == "best path length (m)"
    # The exact shortest path (computed by the visibility graph, not by the planners) is inside
    # the y-limits, not on the frame.
    lo, hi = ax.get_ylim()
    assert lo < shortest < hi and (shortest - lo) > 0.01 * (hi - lo)
