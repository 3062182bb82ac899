"""Named model recipes: a variant's ``recipe`` expands to the recipe's keys under its own."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from robe.workflow.config import effective_config
from robe.workflow.recipes import RecipeError, expand_recipes, load_recipes

ROOT = Path(__file__).resolve().parents[2]
RECIPES = ROOT / "config" / "recipes.yaml"


def test_a_recipe_expands_under_the_variants_own_keys() -> None:
    config = {"models": {"a": {"recipe": "gnn2d_combo_bed", "seed": 1, "bed": False}}}
    expand_recipes(config, RECIPES)
    assert config["models"]["a"] == {
        "mode": "2d",
        "features": "relative",
        "bed": False,
        "shards_of": {"combo": 10},
        "seed": 1,
    }
    # the recipe itself is not changed by a variant that overrides it
    assert load_recipes(RECIPES)["gnn2d_combo_bed"]["bed"] is True


def test_a_configs_own_recipes_join_the_files() -> None:
    config = {"recipes": {"mine": {"mode": "3d"}}, "models": {"a": {"recipe": "mine"}}}
    assert expand_recipes(config, RECIPES)["models"]["a"] == {"mode": "3d"}


def test_an_unknown_recipe_names_the_variant_and_the_known_ones() -> None:
    with pytest.raises(RecipeError, match=r"models\.a\.recipe: unknown recipe 'nope'") as err:
        expand_recipes({"models": {"a": {"recipe": "nope"}}}, RECIPES)
    assert "gnn2d_combo_bed" in str(err.value)
    assert "\n" not in str(err.value)


def test_the_workflow_config_expands_recipes_before_checking(tmp_path: Path) -> None:
    overlay = tmp_path / "o.yaml"
    overlay.write_text(yaml.safe_dump({"models": {"x": {"recipe": "gnn2d_bed", "steps": 3}}}))
    config = effective_config(
        [ROOT / "config" / "config.yaml", overlay], ROOT / "config" / "schema.yaml"
    )
    spec = config["models"]["x"]
    assert "recipe" not in spec
    assert (spec["features"], spec["bed"], spec["steps"]) == ("relative", True, 3)
