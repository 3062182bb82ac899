"""Workflow configuration checks that report problems as short, readable lines."""

from __future__ import annotations

from pathlib import Path

import jsonschema
import yaml


class ConfigError(ValueError):
    """A configuration that does not match config/schema.yaml."""


def config_problems(config: dict, schema_path: str | Path) -> list[str]:
    """Every schema violation of ``config``, one line each, as ``key.path: message``."""
    schema = yaml.safe_load(Path(schema_path).read_text())
    validator = jsonschema.Draft202012Validator(schema)
    problems = []
    for err in sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.path))):
        where = ".".join(str(p) for p in err.absolute_path) or "(top level)"
        problems.append(f"{where}: {err.message}")
    return problems


def check_config(config: dict, schema_path: str | Path) -> None:
    """Raise ``ConfigError`` listing every problem, or return quietly."""
    problems = config_problems(config, schema_path)
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))
