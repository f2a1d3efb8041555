"""The Python package mirrors the crate and has no import circles (issue 10, item 5).

Read from the source (every ``import`` statement, also those inside functions; imports under
``if TYPE_CHECKING:`` are annotations, not dependencies, and are left out): no module imports
itself through others, and each subpackage only uses the layers below it.
"""

from __future__ import annotations

import ast
from pathlib import Path

import freefloat

PACKAGE = Path(freefloat.__file__).parent

#: What each subpackage may import besides itself and the shared top-level modules
#: (errors, figure_style, _toml, ...). docs/capture-pipeline.md draws the same layers.
ALLOWED = {
    "robot": set(),
    "planning": set(),
    "capture": {"robot", "planning"},
    "compare": {"capture", "robot", "planning"},
    "campaign": {"capture", "compare", "robot", "planning"},
    "cli": {"campaign", "capture", "compare", "robot", "planning"},
}
#: The flat modules kept at the top: shared infrastructure, no capability of their own.
TOP_LEVEL = {"__init__", "__main__", "_args", "_outputs", "_parallel", "_progress", "_repr", "_toml", "errors",
             "figure_style", "json_output", "machine"}


def _modules() -> dict[str, Path]:
    out = {}
    for path in PACKAGE.rglob("*.py"):
        parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def _imports(path: Path, known: set[str]) -> set[str]:
    """The freefloat modules ``path`` imports at run time (the longest known prefix of each)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    typing_only = {id(n) for node in ast.walk(tree)
                   if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test)
                   for n in ast.walk(node)}
    names: set[str] = set()
    for node in ast.walk(tree):
        if id(node) in typing_only:
            continue
        if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module and node.module.startswith("freefloat"):
            # `from freefloat.capture import output` uses the submodule; `... import plan_capture`, the package
            names |= {f"{node.module}.{a.name}" if f"{node.module}.{a.name}" in known else node.module for a in node.names}
        elif isinstance(node, ast.Import):
            names |= {a.name for a in node.names if a.name.startswith("freefloat")}
    resolved = set()
    for name in names:
        if name == "freefloat._core" or name.startswith("freefloat._core."):
            continue  # the native module imports nothing of the package
        while name not in known and "." in name:
            name = name.rsplit(".", 1)[0]
        if name in known:
            resolved.add(name)
    return resolved


def _graph() -> dict[str, set[str]]:
    mods = _modules()
    return {m: _imports(p, set(mods)) - {m} for m, p in mods.items()}


def _layer(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 2 or (len(parts) == 2 and (PACKAGE / parts[1]).is_dir()) else "top"


def test_no_module_imports_itself_through_others() -> None:
    graph = _graph()
    graph.pop("freefloat", None)  # the package root re-exports the public API of every layer
    state: dict[str, int] = {}
    stack: list[str] = []
    cycles: list[list[str]] = []

    def visit(u: str) -> None:
        state[u] = 1
        stack.append(u)
        for v in sorted(graph.get(u, ())):
            if state.get(v) == 1:
                cycles.append(stack[stack.index(v):] + [v])
            elif v in graph and not state.get(v):
                visit(v)
        stack.pop()
        state[u] = 2

    for m in sorted(graph):
        if not state.get(m):
            visit(m)
    assert cycles == [], "import circles: " + "; ".join(" -> ".join(c) for c in cycles)


def test_subpackages_only_use_the_layers_below() -> None:
    wrong = []
    for module, deps in _graph().items():
        layer = _layer(module)
        if layer == "top":
            if module not in ("freefloat", "freefloat.__main__"):
                wrong += [f"{module} -> {d}" for d in deps if _layer(d) != "top"]
            continue
        wrong += [f"{module} -> {d}" for d in deps if _layer(d) not in ALLOWED[layer] | {layer, "top"}]
    assert wrong == [], "imports against the layering: " + ", ".join(sorted(wrong))


def test_the_top_level_holds_only_shared_modules() -> None:
    flat = {p.stem for p in PACKAGE.glob("*.py")}
    assert flat == TOP_LEVEL, f"unexpected flat modules: {sorted(flat - TOP_LEVEL)}; missing: {sorted(TOP_LEVEL - flat)}"
    assert {p.name for p in PACKAGE.iterdir() if (p / "__init__.py").exists()} == set(ALLOWED)


def test_the_checker_sees_a_circle(tmp_path: Path) -> None:
    """The circle test can fail: two modules importing each other (one inside a function) are found."""
    (tmp_path / "a.py").write_text("def f():\n    from freefloat.capture.b import g\n")
    (tmp_path / "b.py").write_text("from freefloat.capture.a import f\n")
    known = {"freefloat.capture.a", "freefloat.capture.b"}
    assert _imports(tmp_path / "a.py", known) == {"freefloat.capture.b"}
    assert _imports(tmp_path / "b.py", known) == {"freefloat.capture.a"}
