"""pybullet, imported without its stdout banner (it would corrupt the CLI's JSON output)."""

from __future__ import annotations

import contextlib
import os
import sys


@contextlib.contextmanager
def quiet_stdout():
    """Silence C-level prints on file descriptor 1 for the duration of the block."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 1)
        os.close(null)
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


with quiet_stdout():
    import pybullet as pb
    from pybullet_utils.bullet_client import BulletClient

__all__ = ["BulletClient", "pb", "quiet_stdout"]
