"""The workflow's configuration: schema, defaults and checks, reported as short lines.

``config/schema.yaml`` documents every key (type, description). Two kinds of facts are not
written there but taken from the code, so that each has one home:

* names: a schema node ``{x-robe-names: distributions}`` becomes ``enum: [...]`` of the
  simulator's distributions (likewise targets, methods, readings, devices, selections), and
  ``x-robe-pattern: planners`` the ``pattern`` of a planner's name (``PATTERNS``);
* defaults of the sections that configure a dataclass (``plan``: ``PlanConfig``, ``ppo``:
  ``PPOConfig``, ``train``: ``TrainConfig``): each property's default is the dataclass
  field's default.

``prepare`` validates a config against that schema, fills in the defaults (in place, as
Snakemake's ``validate`` does) and checks what a schema cannot say (cross-key rules).
"""

from __future__ import annotations

import copy
import dataclasses
from pathlib import Path
from typing import Any

import jsonschema
import yaml

from robe.baselines.ppo.config import PPOConfig
from robe.geometry.body import TARGETS
from robe.geometry.objective import READINGS
from robe.model.settings import DEVICES, SELECTIONS, HeadConfig, HeadTrainConfig, TrainConfig
from robe.planning.methods import METHODS
from robe.planning.settings import NAMED, PlanConfig
from robe.planning.spec import PATTERN, parse
from robe.sim.distributions import DISTRIBUTIONS
from robe.workflow.grid import (
    EVAL_METHODS,
    expand_ensembles,
    expand_rounds,
    extra_variants,
    variant_readings,
)
from robe.workflow.recipes import expand_recipes
from robe.workflow.variants import (
    PAIR_KEYS,
    TRAINED,
    control_variant,
    kind_of,
    kind_problem,
    round_variants,
)

NAMES: dict[str, tuple[str, ...]] = {
    "distributions": DISTRIBUTIONS,
    "targets": TARGETS,
    "methods": METHODS,
    "eval_methods": EVAL_METHODS,
    "readings": READINGS,
    "devices": DEVICES,
    "selections": SELECTIONS,
}
PATTERNS: dict[str, str] = {"planners": PATTERN}
SECTIONS: dict[str, type] = {
    "plan": PlanConfig,
    "ppo": PPOConfig,
    "ppo_model": PPOConfig,
    "train": TrainConfig,
}


class ConfigError(ValueError):
    """A configuration that does not match the schema or the cross-key rules."""


def _json_value(value: Any) -> Any:
    return list(value) if isinstance(value, tuple) else value


def _resolve_names(node: Any) -> Any:
    if isinstance(node, dict):
        node = {k: _resolve_names(v) for k, v in node.items()}
        name = node.pop("x-robe-names", None)
        if name is not None:
            node["enum"] = list(NAMES[name])
        name = node.pop("x-robe-pattern", None)
        if name is not None:
            node["pattern"] = PATTERNS[name]
        return node
    if isinstance(node, list):
        return [_resolve_names(v) for v in node]
    return node


def dataclass_defaults(cls: type) -> dict[str, Any]:
    """Field name -> default of a dataclass (fields without a plain default are left out)."""
    return {
        f.name: _json_value(f.default)
        for f in dataclasses.fields(cls)
        if f.default is not dataclasses.MISSING
    }


def load_schema(path: str | Path) -> dict:
    """The schema with names and dataclass defaults filled in from the code."""
    schema = _resolve_names(yaml.safe_load(Path(path).read_text()))
    for section, cls in SECTIONS.items():
        props = schema["properties"][section]["properties"]
        for key, default in dataclass_defaults(cls).items():
            if key in props and "default" not in props[key]:
                props[key]["default"] = default
    return schema


def _fill_defaults(schema: dict, value: Any) -> Any:
    """Insert the defaults of missing properties, recursively (objects only)."""
    if not isinstance(value, dict) or schema.get("type") != "object":
        return value
    for key, sub in schema.get("properties", {}).items():
        if key not in value and "default" in sub:
            value[key] = copy.deepcopy(sub["default"])
        if key in value:
            _fill_defaults(sub, value[key])
    extra = schema.get("additionalProperties")
    if isinstance(extra, dict):
        for key in set(value) - set(schema.get("properties", {})):
            _fill_defaults(extra, value[key])
    return value


def schema_problems(config: dict, schema: dict) -> list[str]:
    """Every schema violation of ``config``, one line each, as ``key.path: message``."""
    validator = jsonschema.Draft202012Validator(schema)
    problems = []
    for err in sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.path))):
        where = ".".join(str(p) for p in err.absolute_path) or "(top level)"
        problems.append(f"{where}: {err.message}")
    return problems


def cross_key_problems(config: dict) -> list[str]:
    """Rules between keys that a JSON schema cannot express."""
    problems = [p for name, spec in config["models"].items() if (p := kind_problem(name, spec))]
    if problems:  # every other rule reads a variant's kind
        return problems
    ev, models = config["evaluate"], config["models"]
    kinds = {name: kind_of(name, spec) for name, spec in models.items()}
    agg = config["aggregation"]
    rounds = round_variants(config) + control_variant(config)
    unknown = [v for v in ev["variants"] if v not in models and v not in rounds]
    stray = [v for v in ev["variant_readings"] if v not in ev["variants"]]
    if stray:
        problems.append(f"evaluate.variant_readings: {stray} are not in evaluate.variants")
    if unknown:
        problems.append(f"evaluate.variants: unknown model variants {unknown} (see models)")
    if "robe" in ev["methods"] and ev["main_variant"] not in ev["variants"]:
        problems.append(
            f"evaluate.main_variant: {ev['main_variant']!r} is not in evaluate.variants"
        )
    for name, spec in models.items():
        if kinds[name] != "ensemble":
            continue
        base = spec["ensemble_of"]
        if base not in models or kinds[base] in ("ensemble", "coverage"):
            problems.append(f"models.{name}.ensemble_of: {base!r} is not a trained model variant")
        if "members" not in spec:
            problems.append(f"models.{name}: an ensemble needs members (K >= 1)")
    if agg["rounds"] > 0:
        base = models.get(agg["base"])
        if kinds.get(agg["base"]) != TRAINED:
            problems.append(f"aggregation.base: {agg['base']!r} is not a trained model variant")
        elif "data_of" in base:
            problems.append(
                f"aggregation.base: {agg['base']!r} trains on another variant's data "
                "(data_of); name that variant as the base"
            )
        clash = [v for v in rounds if v in models]
        if clash:
            problems.append(f"models: {clash} are names of aggregation rounds' variants")
    datasets = rounds + extra_variants(config)
    for name, spec in models.items():
        own = [k for k in ("extra_shards", "shards_of") if k in spec]
        if "data_of" in spec and (spec["data_of"] not in datasets or own):
            problems.append(
                f"models.{name}.data_of: {spec['data_of']!r} is not an aggregation round's "
                "variant nor a variant with extra_shards or shards_of (and a variant has one "
                "dataset)"
            )
        if len(own) > 1:
            problems.append(f"models.{name}: extra_shards or shards_of (a variant has one dataset)")
        if "shards_of" in spec and not any(spec["shards_of"].values()):
            problems.append(f"models.{name}.shards_of: no shards (at least one distribution > 0)")
        if ("near_rule" in spec or "near_sigma" in spec) and "shards_of" not in spec:
            problems.append(f"models.{name}: near_rule and near_sigma need shards_of")
        if "near_sigma" in spec and "near_rule" not in spec:
            problems.append(f"models.{name}.near_sigma: only with near_rule")
        problems += pair_problems(models, name, spec)
        problems += coverage_problems(models, name, spec)
    problems += protocol_problems(config)
    unknown = [v for v in config["ranking"]["variants"] if v not in models and v not in rounds]
    if unknown:
        problems.append(f"ranking.variants: {unknown} are not model variants (keys of models)")
    defaults = dataclass_defaults(PlanConfig)
    for key in ("reading", *NAMED):
        if config["plan"].get(key, defaults[key]) != defaults[key]:
            problems.append(
                f"plan.{key}: set by the planner's name (evaluate.readings, for example "
                "'fscore-warm-cloth'; aggregation.planner), not in plan"
            )
    budgeted = [p for p in ev["ceiling"]["readings"] if parse(p).iterations is not None]
    if budgeted:  # the ceiling's search is sized by evaluate.ceiling.iterations alone
        problems.append(
            f"evaluate.ceiling.readings: {budgeted}: the ceiling's budget is "
            "evaluate.ceiling.iterations, not the planner's name"
        )
    levels = [round(s * 1000) for s in ev["ceiling"]["noise"]]
    if len(set(levels)) < len(levels):  # each level names its columns in whole millimetres
        problems.append(f"evaluate.ceiling.noise: {levels} mm: levels must differ by whole mm")
    per = ev["rollouts_per_shard"]
    missing = [d for d in ev["distributions"] if isinstance(per, dict) and d not in per]
    if missing:
        problems.append(f"evaluate.rollouts_per_shard: no number for the grid's {missing}")
    if config["data"]["shards"].get("training", 0) < 1:
        problems.append("data.shards.training: the model needs at least one training shard")
    ppo_model = config["ppo_model"]["model"]
    if "ppo_model" in ev["methods"]:
        if ppo_model not in models:
            problems.append(f"ppo_model.model: unknown model variant {ppo_model!r} (see models)")
        elif models[ppo_model]["mode"] != "2d":  # the schema's default filled in
            problems.append(f"ppo_model.model: {ppo_model!r} is not a 2D model")
    return problems


def pair_problems(models: dict, name: str, spec: dict) -> list[str]:
    """What is wrong with a search-and-choose variant's keys (nothing for other variants)."""
    if kind_of(name, spec) != "pair":
        return []
    chosen = sorted(k for k in PAIR_KEYS if k in spec)
    if "search_with" not in spec or "choose_with" not in spec:
        return [f"models.{name}: {chosen} need both search_with and choose_with"]
    out = []
    for role in ("search_with", "choose_with"):
        other = models.get(spec[role])
        if other is None or kind_of(spec[role], other) in ("pair", "ensemble", "coverage"):
            out.append(f"models.{name}.{role}: {spec[role]!r} is not a single model variant")
    clash = [k for k in ("shards_of", "extra_shards", "data_of") if k in spec]
    if clash:
        out.append(f"models.{name}: a search-and-choose variant trains nothing ({clash})")
    return out


def protocol_problems(config: dict) -> list[str]:
    """What is wrong with ``evaluate.protocol``: its recipes' variants must be evaluated,
    and its reference must be one of them."""
    ev = config["evaluate"]
    recipes = ev["protocol"].get("recipes", {})
    if not recipes:
        return []
    out = []
    reference = ev["protocol"].get("reference")
    if reference not in recipes:
        out.append(f"evaluate.protocol.reference: {reference!r} is not one of its recipes")
    if "robe" not in ev["methods"] or "geometric" not in ev["methods"]:
        out.append("evaluate.protocol: needs robe and geometric in evaluate.methods")
    for name, members in recipes.items():
        stray = [v for v in members if v not in ev["variants"]]
        if stray:
            out.append(f"evaluate.protocol.recipes.{name}: {stray} are not in evaluate.variants")
    for name, planner in ev["protocol"].get("planners", {}).items():
        if name not in recipes:
            out.append(f"evaluate.protocol.planners: {name!r} is not one of its recipes")
            continue
        unplanned = [v for v in recipes[name] if planner not in variant_readings(config, v)]
        if unplanned:
            out.append(
                f"evaluate.protocol.planners.{name}: {unplanned} do not plan with {planner}"
                " (add it to evaluate.variant_readings)"
            )
    return out


#: A coverage variant's keys besides those the schema fills in for every variant.
COVERAGE_KEYS = frozenset(
    {"coverage_of", "coverage_shards"}
    | set(HeadConfig.__dataclass_fields__)
    | set(HeadTrainConfig.__dataclass_fields__)
)
#: A coverage variant's keys that no trained variant takes.
HEAD_ONLY_KEYS = COVERAGE_KEYS - set(TrainConfig.__dataclass_fields__) - {"coverage_of", "hidden"}
#: Keys the schema fills in for every variant, whatever its kind.
FILLED_KEYS = frozenset({"mode", "observation", "features", "body", "bed", "train_samples"})


def coverage_problems(models: dict, name: str, spec: dict) -> list[str]:
    """What is wrong with a coverage variant's keys (nothing for other variants)."""
    if kind_of(name, spec) != "coverage":
        stray = sorted(HEAD_ONLY_KEYS & set(spec))
        if stray:
            return [f"models.{name}: {', '.join(stray)} need coverage_of"]
        return []
    out = []
    trunk = models.get(spec["coverage_of"])
    if trunk is None or kind_of(spec["coverage_of"], trunk) not in (TRAINED, "imported"):
        out.append(
            f"models.{name}.coverage_of: {spec['coverage_of']!r} is not a trained or imported "
            "model variant"
        )
    elif trunk.get("mode", "2d") != "2d":
        out.append(f"models.{name}.coverage_of: {spec['coverage_of']!r} is not a 2D model")
    own = spec.get("coverage_shards", {})
    if isinstance(own, dict) and "coverage_shards" in spec and not any(own.values()):
        out.append(f"models.{name}.coverage_shards: no shards (at least one distribution > 0)")
    stray = sorted(set(spec) - COVERAGE_KEYS - FILLED_KEYS)
    if stray:
        out.append(f"models.{name}: a coverage variant does not take {', '.join(stray)}")
    return out


def prepare(config: dict, schema_path: str | Path) -> dict:
    """Validate ``config``, fill in the defaults in place, check the cross-key rules; raise
    ``ConfigError`` listing every problem."""
    expand_recipes(config, Path(schema_path).with_name("recipes.yaml"))
    schema = load_schema(schema_path)
    problems = schema_problems(config, schema)
    if not problems:
        _fill_defaults(schema, config)
        problems = schema_problems(config, schema) or cross_key_problems(config)
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))
    expand_rounds(config)
    expand_ensembles(config)
    return config


def effective_config(config_files: list[str | Path], schema_path: str | Path) -> dict:
    """The configuration the workflow runs with: the files merged in order (later keys win,
    mappings merged recursively, as Snakemake merges ``--configfile``), defaults filled in."""
    merged: dict = {}
    for path in config_files:
        _merge(merged, yaml.safe_load(Path(path).read_text()) or {})
    return prepare(merged, schema_path)


def _merge(into: dict, new: dict) -> None:
    for key, value in new.items():
        if isinstance(value, dict) and isinstance(into.get(key), dict):
            _merge(into[key], value)
        else:
            into[key] = copy.deepcopy(value)
