"""Writing outputs so that an interrupted job never leaves a half-written file under its name."""

import contextlib
import json
import os
import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any


def gib(n_bytes: float) -> str:
    return f"{n_bytes / 2**30:.1f} GiB"


def nearest_existing(path: Path | str) -> Path:
    """``path``, or its nearest parent that exists (where a new file's disk can be asked)."""
    path = Path(path).absolute()
    while not path.exists():
        path = path.parent
    return path


def free_space(path: Path | str) -> str:
    """The free space of the disk that holds ``path``."""
    return gib(shutil.disk_usage(nearest_existing(path)).free)


@contextlib.contextmanager
def replacing(path: Path | str, keep_extension: bool = False) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it to ``path`` if the block succeeds, delete
    it if the block fails. Nested blocks rename in reverse order of entry. ``keep_extension``
    ends the temporary name with ``path``'s, for a writer that picks the format by it (Pillow's,
    which matplotlib's animation writer calls without a format)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp{path.suffix if keep_extension else ''}")
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def read_json(path: Path | str) -> Any:
    """A JSON file's content; a file that is not JSON (cut short, overwritten) is named."""
    try:
        return json.loads(Path(path).read_text())
    except json.JSONDecodeError as err:
        raise ValueError(
            f"{path} is not valid JSON ({err}): it is damaged; delete it and run the workflow "
            "again to rebuild it"
        ) from err


def write_json(obj: object, path: Path | str) -> None:
    """``obj`` as JSON; a NaN or infinity, which JSON cannot hold, is refused naming the file."""
    try:
        text = json.dumps(obj, indent=2, allow_nan=False)
    except ValueError as err:
        raise ValueError(f"{path}: {err} (a metric that is not finite belongs as null)") from err
    with replacing(path) as tmp:
        tmp.write_text(text + "\n")
