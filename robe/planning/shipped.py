"""The trained model that ships with the package, so ``robe plan`` works right after install.

``robe/shipped/`` holds the default configuration's main model (the file the default run
trained, under 1 MB) as ``<variant>-<config hash>.pt`` with its ``metrics.json`` beside it;
the hash is of the configuration that made it (``docs/ship_model.py`` copies it there). A
newer model is used with ``robe plan --model results/models/<variant>/model.pt``.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path


def shipped_models() -> list[Path]:
    """The model files shipped with the package (one, as ``docs/ship_model.py`` leaves it),
    sorted by name."""
    folder = Path(str(resources.files("robe") / "shipped"))
    return sorted(folder.glob("*.pt")) if folder.is_dir() else []


def default_model() -> Path:
    """The shipped model ``robe plan`` uses without ``--model``; ``FileNotFoundError`` if
    this copy of the package has none."""
    models = shipped_models()
    if not models:
        raise FileNotFoundError("no model ships with this copy of robe: pass --model FILE")
    return models[-1]
