"""A training's checkpoint: everything the next epoch depends on, in one file, written atomically.

A killed run that is started again with the same options continues from its last checkpoint and
ends with the same progress.csv, run.json (wall-clock fields aside) and weights as a run that was
never interrupted (tests/test_checkpoint.py kills one with SIGKILL to check it).

The file is a NumPy ``.npz`` archive (a zip: each member carries a CRC, so a truncated or
corrupted file fails to load instead of loading wrong numbers), read with ``allow_pickle=False``:
the arrays (networks, Adam moments, normaliser sums, the filled part of the replay buffer) and one
JSON member, ``meta``, with the rest (options, versions, counters, the rows written so far and the
state of every random stream). Nothing in it is executable, unlike a pickle.

A checkpoint is taken only if it was written by the same checkpoint format, under the same
training options, env version and library versions (gaher, torch, numpy, MuJoCo, ...), since any
of these can change the numbers; otherwise it is refused with one line naming what differs. A
changed git commit alone is accepted: the commit is recorded for provenance, not compared, so a
fix of the docs does not cost a study its hours; the run keeps the commit it started under, and
the resume is logged.
"""

from __future__ import annotations

import io
import json
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from gaher.atomic import write_bytes_atomic

FORMAT = "gaher.checkpoint/1"
CHECKPOINT_NAME = "checkpoint.npz"
"""The default checkpoint file inside a run directory (`gaher train --checkpoint` puts it elsewhere)."""
_META = "meta"


class CheckpointError(ValueError):
    """A checkpoint cannot be used for this run; the message names the file and what is wrong."""


@dataclass
class Checkpoint:
    """What a checkpoint file holds: JSON-able ``meta`` and named arrays."""

    meta: dict[str, Any]
    arrays: dict[str, np.ndarray]


def save(path: str | Path, meta: Mapping[str, Any], arrays: Mapping[str, np.ndarray]) -> int:
    """Write the checkpoint atomically (a reader sees the old file or the new one); returns its size in bytes."""
    if _META in arrays:
        raise ValueError(f"an array may not be called {_META!r}")
    # Insertion order kept: the rows' keys are their CSV columns, in order.
    text = json.dumps({"format": FORMAT, **meta})
    buffer = io.BytesIO()
    np.savez(buffer, **{_META: np.frombuffer(text.encode("utf-8"), dtype=np.uint8)}, **arrays)
    data = buffer.getvalue()
    write_bytes_atomic(path, data)
    return len(data)


def load(path: str | Path) -> Checkpoint:
    """The checkpoint in ``path``; CheckpointError (naming the file) if it is unreadable or not one."""
    arrays = _read(path, members=None)
    return Checkpoint(meta=_meta(path, arrays.pop(_META, None)), arrays=arrays)


def read_meta(path: str | Path) -> dict[str, Any]:
    """Only the ``meta`` of the checkpoint in ``path`` (the arrays stay on disk): what `gaher status`
    reads to say where a stopped training resumes. CheckpointError as for load()."""
    return _meta(path, _read(path, members=(_META,)).get(_META))


def _read(path: str | Path, members: tuple[str, ...] | None) -> dict[str, np.ndarray]:
    """The archive's members (all of them, or those of ``members`` it has)."""
    try:
        with np.load(path, allow_pickle=False) as archive:
            return {name: archive[name] for name in archive.files if members is None or name in members}
    except FileNotFoundError:
        raise CheckpointError(f"{path} does not exist") from None
    except (OSError, ValueError, EOFError, zipfile.BadZipFile) as err:
        raise CheckpointError(f"{path} is unreadable (a truncated or damaged file?): {err}") from None


def _meta(path: str | Path, member: np.ndarray | None) -> dict[str, Any]:
    """The decoded ``meta`` member, refused unless it is this format's."""
    if member is None:
        raise CheckpointError(f"{path} is not a gaher checkpoint: it has no {_META!r}")
    try:
        meta = json.loads(member.tobytes().decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as err:
        raise CheckpointError(f"{path} is not a gaher checkpoint: no readable {_META!r} ({err})") from None
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        found = meta.get("format") if isinstance(meta, dict) else None
        raise CheckpointError(f"{path} has checkpoint format {found!r}; this gaher reads {FORMAT!r}")
    return meta


def check_matches(path: str | Path, checkpoint: Checkpoint, expected: Mapping[str, Any]) -> None:
    """Refuse a checkpoint whose ``meta`` differs from ``expected`` in any key; the line names the first.

    ``expected`` maps meta keys (``config``, ``versions``) to this run's values; mappings are
    compared field by field so that the message names the option or library that differs.
    """
    for key, want in expected.items():
        have = checkpoint.meta.get(key)
        if isinstance(want, Mapping) and isinstance(have, Mapping):
            for field in sorted(set(want) | set(have)):
                if have.get(field) != want.get(field):
                    raise CheckpointError(
                        f"{path} was written under {key}.{field} = {have.get(field)!r}, this run has "
                        f"{want.get(field)!r}: delete it to start again, or rerun with the options it was written under"
                    )
        elif have != want:
            raise CheckpointError(f"{path} was written under {key} = {have!r}, this run has {want!r}")


def generator_state(rng: np.random.Generator) -> dict[str, Any]:
    """A Generator's bit-generator state as JSON values (PCG64's 128-bit integers are Python ints)."""
    return rng.bit_generator.state


def set_generator_state(rng: np.random.Generator, state: dict[str, Any]) -> None:
    """Restore in place: other objects holding the same Generator (robosuite's samplers) see it too."""
    rng.bit_generator.state = state
