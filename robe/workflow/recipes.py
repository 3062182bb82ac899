"""Named model recipes: one definition of a model variant's settings, referred to by name.

``config/recipes.yaml`` (beside the schema) defines them under ``recipes:``; a config may add
its own in the same section. A variant that says ``recipe: <name>`` gets that recipe's keys,
then its own keys on top (a key of both takes the variant's value, in the recipe's place), so
``{recipe: gnn2d_combo_bed, seed: 1}`` is ``gnn2d_combo_bed``'s settings with another seed.
Expansion happens before the config is checked, so the expanded variant is checked as if it
had been written out.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import yaml


class RecipeError(ValueError):
    """A variant that names a recipe no file or config defines."""


def load_recipes(path: str | Path) -> dict[str, dict[str, Any]]:
    """The ``recipes`` section of a recipes file; none if the file does not exist."""
    path = Path(path)
    if not path.exists():
        return {}
    return dict((yaml.safe_load(path.read_text()) or {}).get("recipes") or {})


def expand_recipes(config: dict, recipes_file: str | Path) -> dict:
    """Replace every ``models.<v>.recipe`` by the recipe's keys under the variant's own, in
    place. Recipes come from ``recipes_file`` and the config's own ``recipes`` section (which
    wins). Raises ``RecipeError`` naming the variant and the known recipes."""
    recipes = {**load_recipes(recipes_file), **(config.get("recipes") or {})}
    models = config.get("models")
    if not isinstance(models, dict):
        return config
    for variant, spec in models.items():
        if not isinstance(spec, dict) or "recipe" not in spec:
            continue
        name = spec["recipe"]
        if not isinstance(name, str) or name not in recipes:
            known = ", ".join(sorted(recipes)) or "none"
            raise RecipeError(f"models.{variant}.recipe: unknown recipe {name!r} (known: {known})")
        own = {k: v for k, v in spec.items() if k != "recipe"}
        models[variant] = {**copy.deepcopy(recipes[name]), **own}
    return config
