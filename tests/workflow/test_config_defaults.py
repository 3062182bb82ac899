"""Each default in one file: ``config/config.yaml`` is loaded before every overlay, so it holds
the value of each key it sets, and ``config/schema.yaml`` gives a default only to a key it
leaves out. A schema default beside a config.yaml value would never act, only mislead.

The schema's ``default: {}`` on a section (an absent section is an empty one, so its keys'
defaults fill it) is a shape, not a value, and may stand beside config.yaml's section.
The sections that configure a dataclass (plan, ppo, train) take their defaults from it
(``robe.workflow.config.load_schema``), not from the schema file.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from robe.data.graph import GraphSettings

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_KEYS = ("default", "x-robe-default")


def doubled(schema: dict, config: Any, path: str = "") -> list[str]:
    """'key.path: schema <default> | config.yaml <value>' for each key config.yaml sets that
    the schema also gives a default, walking the schema's fixed properties."""
    out = []
    for key, sub in schema.get("properties", {}).items():
        if not isinstance(config, dict) or key not in config:
            continue
        where = f"{path}.{key}" if path else key
        shape = sub.get("type") == "object" and sub.get("default") == {}
        for name in DEFAULT_KEYS:
            if name in sub and not (shape and name == "default"):
                out.append(f"{where}: schema {sub[name]!r} | config.yaml {config[key]!r}")
        out += doubled(sub, config[key], where)
    return out


def test_the_walk_finds_a_key_with_a_default_in_both_files():
    schema = {
        "properties": {
            "a": {"type": "integer", "default": 1},
            "b": {"type": "object", "default": {}, "properties": {"c": {"default": 2}}},
            "d": {"type": "integer", "default": 3},
        }
    }
    assert doubled(schema, {"a": 1, "b": {"c": 5}}) == [
        "a: schema 1 | config.yaml 1",
        "b.c: schema 2 | config.yaml 5",
    ]
    assert doubled(schema, {"b": {}}) == []


def test_no_key_has_a_default_in_both_the_schema_and_config_yaml():
    schema = yaml.safe_load((ROOT / "config" / "schema.yaml").read_text())
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    assert doubled(schema, config) == []


def test_a_model_entrys_graph_defaults_are_the_graph_settings_defaults():
    """The schema fills these into every ``models.<name>`` entry; they must say what
    ``GraphSettings`` says when a key is left out."""
    schema = yaml.safe_load((ROOT / "config" / "schema.yaml").read_text())
    entry = schema["properties"]["models"]["additionalProperties"]["properties"]
    defaults = GraphSettings().to_dict()
    written = {k: entry[k]["default"] for k in defaults if "default" in entry.get(k, {})}
    assert written == {k: defaults[k] for k in written}
    assert set(written) == {"mode", "observation", "body", "bed"}
