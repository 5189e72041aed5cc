"""Atomic file writes: a reader (Snakemake, the next GA step) never sees a half-written file.

The text goes to a temporary file in the target's own directory (same file system, so the final
``os.replace`` is atomic) and is flushed to disk before it takes the target's name.
"""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from pathlib import Path
from typing import Any


def write_bytes_atomic(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` atomically, creating the parent directory if needed."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        # mkstemp creates the file 0600; give it the usual permissions of a result file.
        os.chmod(tmp_name, 0o644)
        os.replace(tmp_name, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp_name)
        raise


def write_text_atomic(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` (UTF-8, newlines as written) to ``path`` atomically."""
    write_bytes_atomic(path, text.encode("utf-8"))


def dumps_json(obj: Any) -> str:
    """The project's one JSON style: indent 2, sorted keys, trailing newline, no NaN/inf.

    Sorted keys and a fixed float repr make the text a pure function of the data, so re-running a
    step gives byte-identical files. NaN and inf are refused (they are not JSON): write null.
    """
    return json.dumps(obj, indent=2, sort_keys=True, allow_nan=False) + "\n"


def write_json_atomic(path: str | os.PathLike[str], obj: Any) -> None:
    """Write ``obj`` as JSON in the style of :func:`dumps_json`, atomically."""
    write_text_atomic(path, dumps_json(obj))
