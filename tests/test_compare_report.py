"""report.html of `freefloat compare`, rendered by headless Chromium (Debian's `chromium`,
installed by `make test`): the page loads from the file alone, every image is an inline data URI
that decodes to a real PNG/GIF, and Chromium decoded every one of them (naturalWidth > 0, read
by the page's small load hook into `<body data-loaded="n/N">`); a screenshot of the first screen
shows the scenario picture. Also: text is escaped, the page leads with the verdict, and names
what did not improve."""

from __future__ import annotations

import base64
import html.parser
import io
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from PIL import Image

import freefloat as ff

from test_compare import TWO_SOLVED


def _chromium() -> str:
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    pytest.fail("headless Chromium is needed to test report.html and was not found: `make test` installs it "
                "(`apt-get install chromium`); install it, or put `chromium` on PATH")


class _Images(html.parser.HTMLParser):
    """Every `<img src>` and every `src`/`href` of the page."""

    def __init__(self) -> None:
        super().__init__()
        self.imgs: list[str] = []
        self.refs: list[str] = []
        self.scripts = 0

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        if tag == "img":
            self.imgs.append(a.get("src") or "")
        if tag == "script":
            self.scripts += 1
        self.refs += [v for k, v in attrs if k in ("src", "href") and v]


@pytest.fixture(scope="module")
def report(tmp_path_factory: pytest.TempPathFactory) -> tuple[ff.Comparison, Path]:
    """Two solved variants, resolved rate judged against unoptimized (so the verdicts exist
    with the current core), figures and the GIF; the description holds HTML."""
    d = tmp_path_factory.mktemp("report")
    p = d / "debris_only.toml"
    p.write_text(TWO_SOLVED.replace('description = "paper_capture without the appendages <b>1</b> & 2"',
                                    'description = "<script>alert(1)</script> & <b>bold</b>"'))
    c = ff.compare(p, variants="unoptimized,resolved-rate", candidate="resolved-rate")
    c.write(d / "out")
    return c, d / "out" / "report.html"


def _render(page: Path, tmp_path: Path) -> str:
    cmd = [_chromium(), "--headless", "--disable-gpu", "--no-sandbox", "--no-first-run", f"--user-data-dir={tmp_path / 'profile'}",
           "--virtual-time-budget=10000", "--dump-dom", page.resolve().as_uri()]
    done = subprocess.run(cmd, check=False, capture_output=True, text=True, timeout=180)
    assert done.returncode == 0 and "<body" in done.stdout, f"chromium failed ({done.returncode}): {done.stderr[-2000:]}"
    return done.stdout


def test_report_renders_with_every_image(report: tuple[ff.Comparison, Path], tmp_path: Path) -> None:
    _, page = report
    source = _Images()
    source.feed(page.read_text(encoding="utf-8"))
    # The scenario picture, 5 figures (Figs. 19-22, bars) and the animation, all inline; nothing fetched from anywhere.
    assert len(source.imgs) == 7
    # Links within the page (the table of contents) aside.
    assert all(r.startswith(("data:", "#")) for r in source.refs), [r[:40] for r in source.refs if not r.startswith(("data:", "#"))]
    kinds = []
    for src in source.imgs:
        m = re.fullmatch(r"data:image/(png|gif);base64,([A-Za-z0-9+/=]+)", src)
        assert m, src[:60]
        raw = base64.b64decode(m.group(2), validate=True)
        with Image.open(io.BytesIO(raw)) as im:
            im.load()
            assert im.format.lower() == m.group(1) and im.width > 100 and im.height > 100
            kinds.append(im.format)
    assert kinds.count("GIF") == 1 and kinds.count("PNG") == 6
    dom = _render(page, tmp_path)
    loaded = re.search(r'<body[^>]*data-loaded="(\d+)/(\d+)"', dom)
    assert loaded, "the load hook did not run: Chromium did not finish loading the page"
    assert loaded.group(1) == loaded.group(2) == str(len(source.imgs)), f"Chromium decoded {loaded.group(1)} of {loaded.group(2)} images"
    rendered = _Images()
    rendered.feed(dom)
    assert rendered.imgs == source.imgs
    from freefloat.compare.report import SECTIONS

    for anchor, heading in SECTIONS:
        assert f'<h2 id="{anchor}">' in dom and f"{heading}</h2>" in html.unescape(dom), heading
        assert f'<a href="#{anchor}">' in dom, anchor  # in the table of contents


def test_report_content(report: tuple[ff.Comparison, Path]) -> None:
    c, page = report
    text = page.read_text(encoding="utf-8")
    # Text from the scenario is escaped: the only script is the image-count hook of the head.
    assert "&lt;script&gt;alert(1)&lt;/script&gt; &amp; &lt;b&gt;bold&lt;/b&gt;" in text
    parsed = _Images()
    parsed.feed(text)
    assert parsed.scripts == 1
    # The verdict of every metric that did not improve, in words.
    bad = c.not_improved()
    section = text[text.index('<h2 id="not-improved">'):text.index('<h2 id="stages">')]
    if bad:
        assert f"{len(bad)} metric(s) did <b>not</b> improve" in section
        for m, _ in bad:
            assert f"<b>{m.label}</b> did not improve" in section.replace("&#x27;", "'"), m.key
    else:
        assert "Every metric that has a better direction improved" in section
    assert section.count("did not improve:") == len(bad)
    # Every metric row, both statuses, the seed and the command that regenerates the page.
    for m in c.metrics:
        assert m.label.replace("&", "&amp;") in text, m.key
    assert text.count(">exact<") >= 2 and f"<td>seed</td><td class=\"text\">{c.seed}</td>" in text
    assert "freefloat compare" in text and "--variants unoptimized,resolved-rate --candidate resolved-rate" in text
    # The command names the output folder, not the temporary one the output was staged in.
    assert f"--out {page.parent}" in text and ".incomplete-" not in text
    # The animation: before (the baseline) and after (the candidate) side by side.
    assert "variant unoptimized (unoptimized) and resolved-rate (resolved rate), side by side" in text
    # The first screen: the scenario picture, then the verdict over the judged variants.
    lead = text[text.index('<div class="lead">'):text.index("<nav>")]
    assert 'alt="scenario.png"' in lead and "resolved rate:" in lead and "metrics improved" in lead
    # Timings in their own table with the machine; none in the metrics table.
    metrics = text[text.index('<h2 id="metrics">'):text.index('<h2 id="not-improved">')]
    assert "time:" not in metrics and "Executed objective" in metrics
    assert "cores, load" in text[text.index('<h2 id="timings">'):]


def _has_colour(path: Path, rgb: tuple[int, int, int], tol: int = 12) -> int:
    """How many pixels of the PNG are within ``tol`` of ``rgb``."""
    import numpy as np

    with Image.open(path) as im:
        a = np.asarray(im.convert("RGB"), dtype=int)
    return int(np.sum(np.all(np.abs(a - np.array(rgb)) <= tol, axis=2)))


TAB_BLUE, TAB_RED = (31, 119, 180), (214, 39, 40)


def test_figures_draw_the_baseline_blue(report: tuple[ff.Comparison, Path]) -> None:
    _, page = report
    for name in ("fig19_joint_velocities.png", "fig20_joint_accelerations.png", "fig21_joint_torques.png", "fig22_base_velocity.png"):
        assert _has_colour(page.parent / name, TAB_BLUE) > 300, name  # the unoptimized curves
        assert _has_colour(page.parent / name, TAB_RED) == 0, name  # no multi-layer run here
    # Figs. 16–17 need a variant the dynamic layers ran on: none here.
    assert not (page.parent / "fig16_energy_map.png").exists() and not (page.parent / "fig17_dynamic_path.png").exists()


def test_report_with_the_multi_layer_core(tmp_path: Path) -> None:
    c = ff.compare(Path(__file__).parent.parent / "scenarios" / "paper_capture.toml", variants="unoptimized,multi-layer")
    assert c.comparable() is None, c.comparable()
    c.write(tmp_path, gif=False)
    for name in ("fig19_joint_velocities.png", "fig21_joint_torques.png", "fig22_base_velocity.png"):
        assert _has_colour(tmp_path / name, TAB_BLUE) > 300 and _has_colour(tmp_path / name, TAB_RED) > 300, name
    text = (tmp_path / "report.html").read_text(encoding="utf-8")
    section = text[text.index('<h2 id="not-improved">'):text.index('<h2 id="stages">')]
    assert section.count("did not improve:") == len(c.not_improved())
    assert all(html.escape(e) in section for e in c.explanations()) and (not c.not_improved() or c.explanations())
    stages = text[text.index('<h2 id="stages">'):text.index('<h2 id="attribution">')]
    assert "<h3>multi-layer</h3>" in stages and stages.count("<tr>") == 1 + len(c.stages()["multi-layer"])
    assert "No animation: not written (--no-gif)" in text
    claims = text[text.index('<h2 id="claims">'):text.index('<h2 id="metrics">')]
    assert claims.count("<tr>") == 1 + 6 and any(w in claims for w in ("reproduced", "partly"))
    # Figs. 16–17 of the optimized candidate: the path before (blue) and after (red) the layers.
    for name in ("fig16_energy_map.png", "fig17_dynamic_path.png"):
        assert f'alt="{name}"' in text, name
        assert _has_colour(tmp_path / name, TAB_BLUE) > 100 and _has_colour(tmp_path / name, TAB_RED) > 100, name


def test_first_screen_shows_the_scenario_picture(report: tuple[ff.Comparison, Path], tmp_path: Path) -> None:
    """A 1280 × 800 screenshot of the page's top: the scenario picture (its blue unoptimized path
    and grey obstacles) is on it, not three screens down."""
    import numpy as np

    _, page = report
    shot = tmp_path / "first_screen.png"
    cmd = [_chromium(), "--headless", "--disable-gpu", "--no-sandbox", "--no-first-run", f"--user-data-dir={tmp_path / 'profile'}",
           "--hide-scrollbars", "--window-size=1280,800", "--virtual-time-budget=10000", f"--screenshot={shot}", page.resolve().as_uri()]
    done = subprocess.run(cmd, check=False, capture_output=True, text=True, timeout=180)
    assert done.returncode == 0 and shot.is_file(), f"chromium failed ({done.returncode}): {done.stderr[-2000:]}"
    with Image.open(shot) as im:
        assert im.size == (1280, 800)
    # The scenario picture alone: how much of its blue (the unoptimized path) a screen must show.
    blue_in_picture = _has_colour(page.parent / "scenario.png", TAB_BLUE)
    assert blue_in_picture > 200
    on_screen = _has_colour(shot, TAB_BLUE)
    # Scaled to fit the column, the picture keeps a good part of its blue pixels.
    assert on_screen > 0.1 * blue_in_picture, (on_screen, blue_in_picture)
    with Image.open(shot) as im:
        grey = np.all(np.abs(np.asarray(im.convert("RGB"), dtype=int) - 140) <= 6, axis=2).sum()
    assert grey > 500, "no obstacle (grey) on the first screen"


def test_a_pdf_only_report_still_shows_every_figure(report: tuple[ff.Comparison, Path], tmp_path: Path) -> None:
    # Issue 15: with --format pdf the report had no picture at all (browsers do not show PDFs
    # inline). The comparison's figures are then written as SVG too, and the page embeds those;
    # the regenerate command keeps the figure options.
    c, _ = report
    with ff.figure_options(formats=("pdf",), dpi=200, titles=False):
        c.write(tmp_path / "pdf", gif=False)
    out = tmp_path / "pdf"
    assert (out / "scenario.pdf").read_bytes().startswith(b"%PDF") and (out / "scenario.svg").is_file()
    page = (out / "report.html").read_text(encoding="utf-8")
    source = _Images()
    source.feed(page)
    assert len(source.imgs) == 6 and all(src.startswith("data:image/svg+xml;base64,") for src in source.imgs)
    assert "not shown" not in page
    assert "--format pdf --dpi 200 --no-titles" in page


def test_timings_name_the_variant_whose_tree_was_shared(report: tuple[ff.Comparison, Path]) -> None:
    # unoptimized and resolved-rate grow the same tree (only tracking differs): it is grown and
    # timed once, for unoptimized; the report says so instead of showing resolved-rate 0 ms.
    c, page = report
    assert c.tree_grown_by("resolved-rate", "tree") == "unoptimized" and c.tree_grown_by("unoptimized", "tree") is None
    assert c.tree_grown_by("resolved-rate", "tracking") is None
    timings = page.read_text(encoding="utf-8").split('<h2 id="timings">')[1].split("<h2")[0]
    assert timings.count("shared with unoptimized") == 3
