"""Writing result files: whole or not at all.

Every file the workflow produces goes through ``write_atomic``: the content is written to a
temporary file in the same directory, flushed to disk, given mode 0644 (readable by others:
results are for sharing) and renamed onto the target, so a killed job never leaves a file that
looks complete, and a failed write removes its temporary file. The wrappers below cover each
format we write; none of them uses pickle.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any

MODE = 0o644


def write_atomic(path: str | os.PathLike, write: Callable[[IO[bytes]], Any]) -> Path:
    """Call ``write(f)`` on a binary file object, then move the file onto ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        Path(tmp).chmod(MODE)
        Path(tmp).replace(path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def write_bytes(path: str | os.PathLike, data: bytes) -> Path:
    return write_atomic(path, lambda f: f.write(data))


def write_text(path: str | os.PathLike, text: str) -> Path:
    """UTF-8 with "\\n" line ends on every platform (tables must be byte-identical)."""
    return write_bytes(path, text.encode("utf-8"))


def write_json(path: str | os.PathLike, obj: Any) -> Path:
    """Indented JSON with a final newline."""
    return write_text(path, json.dumps(obj, indent=1) + "\n")


def write_npz(path: str | os.PathLike, **arrays: Any) -> Path:
    """An uncompressed ``.npz`` of plain arrays (read it with ``allow_pickle=False``)."""
    import numpy as np

    return write_atomic(path, lambda f: np.savez(f, **arrays))


def write_torch(path: str | os.PathLike, obj: Any) -> Path:
    """``torch.save`` of tensors and plain containers (loadable with ``weights_only=True``)."""
    import torch

    return write_atomic(path, lambda f: torch.save(obj, f))


def write_parquet(path: str | os.PathLike, frame: Any) -> Path:
    """A pandas DataFrame as Parquet, without its index."""
    return write_atomic(path, lambda f: frame.to_parquet(f, index=False))


def write_figure(path: str | os.PathLike, fig: Any, **savefig: Any) -> Path:
    """A matplotlib figure; the format follows the suffix (default PNG). Version and date
    stamps are left out, so the same figure gives the same bytes."""
    path = Path(path)
    fmt = path.suffix.lstrip(".").lower() or "png"
    metadata = {
        "png": {"Software": None},
        "pdf": {"Creator": None, "Producer": None, "CreationDate": None},
        "svg": {"Creator": None, "Date": None},
    }.get(fmt)
    return write_atomic(path, lambda f: fig.savefig(f, format=fmt, metadata=metadata, **savefig))


def sha256(path: str | os.PathLike) -> str:
    """Hex SHA-256 of a file, read in 1 MiB blocks."""
    digest = hashlib.sha256()
    with Path(path).open("rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()
