"""Safe output writing for the CLI and the ``write`` methods (docs/errors.md, "Outputs").

* A path given for one file (``--json FILE``, ``--plot FILE``) is checked before any work: not
  empty, not a directory, its parent a directory (or creatable), not under ``/proc`` or ``/sys``.
* A folder of results (``--out DIR``) is written into a fresh temporary sibling folder and moved
  into place only when complete, so an interrupted or failed run leaves no complete-looking
  output (only a ``.DIR.incomplete-*`` folder, removed on the way out when it can be).
* Every finished folder holds a marker, ``.freefloat-output.json``, naming the command. A
  previous output of the same command is replaced whole (no stale figures); writing into any
  other non-empty folder needs ``force=True`` (``--force``), which then adds the files to it,
  replacing the ones of the same name and leaving the others.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path

from freefloat.errors import OutputPathError

#: The marker file of a finished freefloat output folder.
MARKER = ".freefloat-output.json"

_SYSTEM_ROOTS = (Path("/proc"), Path("/sys"), Path("/dev"))


def _under_system_root(path: Path) -> bool:
    resolved = path.resolve(strict=False)
    return any(resolved == root or root in resolved.parents for root in _SYSTEM_ROOTS)


def check_file_path(path: Path | str | None, option: str) -> Path | None:
    """Validates a path that will receive one file; raises :class:`OutputPathError` naming the
    option, the path and what is allowed. ``None`` passes through."""
    if path is None:
        return None
    text = str(path)
    allowed = "a file path whose parent is a writable folder"
    if text.strip() == "":
        raise OutputPathError(option, text, f"an empty path; allowed: {allowed}")
    path = Path(text)
    if _under_system_root(path):
        raise OutputPathError(option, text, f"under a system folder (/proc, /sys, /dev); allowed: {allowed}")
    if path.is_dir():
        raise OutputPathError(option, text, f"is a folder; allowed: {allowed}")
    _check_parents(path, option, allowed)
    return path


def _check_parents(path: Path, option: str, allowed: str) -> None:
    """The nearest existing ancestor of ``path`` must be a writable folder (the rest is created)."""
    for parent in path.parents:
        if parent.exists():
            if not parent.is_dir():
                raise OutputPathError(option, str(path), f"`{parent}` is a file, not a folder; allowed: {allowed}")
            if not os.access(parent, os.W_OK | os.X_OK):
                raise OutputPathError(option, str(path), f"`{parent}` is not writable; allowed: {allowed}")
            return


def check_dir_path(path: Path | str, option: str, command: str, force: bool) -> Path:
    """Validates a folder that will receive a command's outputs (see the module doc)."""
    text = str(path)
    allowed = "a new or empty folder, a previous output of the same command, or --force"
    if text.strip() == "":
        raise OutputPathError(option, text, "an empty path; allowed: a folder path")
    path = Path(text)
    if _under_system_root(path):
        raise OutputPathError(option, text, "under a system folder (/proc, /sys, /dev); allowed: a folder path")
    if path.exists() and not path.is_dir():
        raise OutputPathError(option, text, "is an existing file; allowed: a folder path")
    # `--out ''` arrives as `.`; the current folder (or one above it) can be neither replaced
    # whole nor renamed into place.
    cwd = Path.cwd().resolve()
    if path.resolve(strict=False) in (cwd, *cwd.parents):
        raise OutputPathError(option, text, "is the current folder or one above it; allowed: a folder path below it")
    _check_parents(path, option, "a folder path")
    if path.is_dir() and any(path.iterdir()) and not force and previous_command(path) != command:
        what = previous_command(path)
        found = f"the output of `freefloat {what}`" if what else "a non-empty folder that is not a freefloat output"
        raise OutputPathError(option, text, f"{found}; allowed: {allowed}")
    return path


def previous_command(path: Path) -> str | None:
    """The command recorded in the marker of a finished output folder, or ``None``."""
    try:
        return json.loads((path / MARKER).read_text(encoding="utf-8")).get("command")
    except (OSError, ValueError, AttributeError):
        return None


@contextlib.contextmanager
def staged_dir(path: Path, command: str, force: bool = False) -> Iterator[Path]:
    """Yields a temporary folder beside ``path`` to write into; on success moves it into place
    (see the module doc), on any exception (or Ctrl-C) removes it and leaves ``path`` as it was."""
    path = check_dir_path(path, "--out", command, force)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.incomplete-", dir=path.parent))
    try:
        yield tmp
        (tmp / MARKER).write_text(json.dumps({"command": command}) + "\n", encoding="utf-8")
        _move_into_place(tmp, path, command)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _move_into_place(tmp: Path, path: Path, command: str) -> None:
    if not path.exists():
        os.rename(tmp, path)
        return
    if not any(path.iterdir()) or previous_command(path) == command:
        # Replace whole: rename the old folder aside first so the swap is two renames.
        old = Path(tempfile.mkdtemp(prefix=f".{path.name}.old-", dir=path.parent))
        try:
            os.rename(path, old / "previous")
            os.rename(tmp, path)
        except OSError:
            if (old / "previous").exists() and not path.exists():
                os.rename(old / "previous", path)  # put the previous output back
            raise
        finally:
            shutil.rmtree(old, ignore_errors=True)
        return
    # --force into someone else's folder: add our files, replacing those of the same name.
    for item in tmp.iterdir():
        target = path / item.name
        if target.is_dir() and not target.is_symlink():
            shutil.rmtree(target)
        os.replace(item, target)


def write_text_atomic(path: Path, text: str) -> None:
    """Writes ``text`` to ``path`` through a temporary file in the same folder, then renames it,
    so the file is either the old one or the whole new one."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
