"""The planner's name has one grammar (robe.planning.spec): the config's pattern, the CLI's
help, the PlanConfig settings and the tables' labels all come from it."""

from __future__ import annotations

import dataclasses
import inspect
import itertools
import re
from pathlib import Path

import pytest
import yaml

from robe.cli import build_parser
from robe.evaluation.ranking import RankingParams
from robe.evaluation.records import method_label
from robe.geometry.objective import READINGS
from robe.planning import spec
from robe.planning.settings import NAMED, PlanConfig, planner_settings
from robe.workflow.config import effective_config, load_schema
from robe.workflow.planners import main_planner, round_planner

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = ROOT / "config" / "schema.yaml"


def config_planners() -> dict[str, list[str]]:
    """Every planner name written in config/*.yaml, by file."""
    found: dict[str, list[str]] = {}
    for path in sorted((ROOT / "config").glob("*.yaml")):
        if path.name == "schema.yaml":
            continue
        data = yaml.safe_load(path.read_text()) or {}
        ev = data.get("evaluate", {})
        names = list(ev.get("readings", []))
        names += [p for ps in ev.get("variant_readings", {}).values() for p in ps]
        names += [p for key in ("ceiling", "headroom") for p in ev.get(key, {}).get("readings", [])]
        names += [p for p in [data.get("aggregation", {}).get("planner")] if p]
        if names:
            found[path.name] = names
    return found


def canonical_names() -> list[str]:
    """Names with every combination of parts, in the order ``planner_name`` writes them."""
    choices = [
        ("", "-risk1", "-risk0.5"),
        ("", "-warm"),
        ("", "-margin5", "-margin10"),
        ("", "-trust0.05", "-trust0.10"),
        ("", "-jitter0.03"),
        ("", "-expected0.03"),
        ("", "-iterations3", "-iterations12"),
        ("", "-cloth"),
    ]
    return [r + "".join(c) for r in spec.READING_NAMES for c in itertools.product(*choices)]


def test_the_schema_takes_its_planner_pattern_from_the_spec():
    schema = load_schema(SCHEMA)["properties"]
    ev = schema["evaluate"]["properties"]
    nodes = [
        ev["readings"]["items"],
        ev["variant_readings"]["additionalProperties"]["items"],
        ev["ceiling"]["properties"]["readings"]["items"],
        ev["headroom"]["properties"]["readings"]["items"],
        schema["aggregation"]["properties"]["planner"],
    ]
    assert [n["pattern"] for n in nodes] == [spec.PATTERN] * len(nodes)
    # No copy of the grammar is left in the file itself.
    assert not re.search(r'pattern: "[^"]*warm', SCHEMA.read_text())


def test_the_pattern_admits_what_a_config_may_write():
    for name in canonical_names():
        written = "-risk" not in name and ("-warm" in name or not re.search("margin|trust", name))
        assert bool(re.fullmatch(spec.PATTERN, name)) == written, name
    for bad in ("fscore-cloth-warm", "fscore-margin5-warm", "fscore-iterations0", "oracle"):
        assert not re.fullmatch(spec.PATTERN, bad)


@pytest.mark.parametrize(("path", "names"), sorted(config_planners().items()))
def test_every_planner_of_the_configs_round_trips(path, names):
    for name in names:
        assert re.fullmatch(spec.PATTERN, name), (path, name)
        parsed = spec.parse(name)
        assert str(parsed) == name
        settings = planner_settings(name)
        cfg = PlanConfig(**settings)
        assert cfg.reading == parsed.reading
        named = {k: settings[k] for k in (*NAMED, "iterations") if k in settings}
        assert spec.planner_name(parsed.reading, **named) == name


def test_names_round_trip_through_parse_settings_and_name():
    for name in canonical_names():
        parsed = spec.parse(name)
        assert str(parsed) == name
        settings = planner_settings(name)
        assert set(settings) - {"iterations"} == {"reading", *NAMED}
        named = {k: v for k, v in settings.items() if k != "reading"}
        # Numbers are written back as :g writes them ("0.10" reads as 0.1).
        assert spec.planner_name(parsed.reading, **named) == name.replace("0.10", "0.1")
    # Parts in any order: an ensemble's risk is appended to its planner's full name.
    assert spec.with_risk("fscore-warm", 1.0) == "fscore-warm-risk1"
    assert spec.without_risk("fscore-warm-risk1") == "fscore-warm"
    assert planner_settings("fscore-cloth-warm") == planner_settings("fscore-warm-cloth")


def test_the_parts_are_planconfig_fields_named_at_their_defaults():
    assert set(spec.READING_NAMES) == set(READINGS)
    fields = {f.name: f.default for f in dataclasses.fields(PlanConfig)}
    assert {p.field for p in spec.PARTS} <= set(fields)
    assert {p.field: fields[p.field] for p in spec.PARTS if p.token != spec.BUDGET} == NAMED
    written = inspect.signature(spec.planner_name).parameters  # a name's writer, likewise
    assert {k: written[k].default for k in NAMED} == NAMED
    flags = [p for p in spec.PARTS if not p.number]
    assert all(p.value != fields[p.field] for p in flags)  # a flag changes its field


@pytest.mark.parametrize(
    ("name", "message"),
    [
        ("oracle-warm", "unknown reading 'oracle'"),
        ("fscore-hot", "unknown part 'hot'"),
        ("fscore-warm-warm", "warm given twice"),
        ("fscore-margin", "'margin' needs a number"),
        ("fscore-warm-iterations0", "1 iteration"),
    ],
)
def test_a_bad_name_is_named_in_one_line(name, message):
    with pytest.raises(ValueError, match=message) as err:
        spec.parse(name)
    assert "\n" not in str(err.value)


def test_labels_name_what_differs_from_the_main_planner():
    assert spec.label("fscore-warm", "fscore-warm") == []
    assert spec.label("reference", "fscore-warm") == ["reference objective", "reference start"]
    assert spec.label("fscore-warm-risk1", "fscore-warm") == ["mean - 1 x spread"]
    assert spec.label("fscore-warm-trust0.10", "fscore-warm") == ["trust 0.10 m"]  # as written
    assert spec.label("fscore-warm", "fscore-warm-margin5-cloth") == [
        "no margin",
        "grasps anywhere",
    ]
    assert spec.label("", "fscore-warm") == []
    assert spec.bound_label("fscore-warm-jitter0.03") == [
        "F-score objective",
        "warm start",
        "jitter 0.03 m",
    ]
    assert method_label("headroom", "g", "paper-cloth", "g", "fscore-warm") == (
        "Headroom (g, paper objective, grasps on cloth)"
    )


def test_the_default_planner_is_the_configs_main_planner():
    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    assert config["evaluate"]["readings"][0] == spec.DEFAULT_PLANNER
    assert RankingParams("training", 1).planner == spec.DEFAULT_PLANNER
    plan = next(a for a in build_parser()._actions if a.dest == "command").choices["plan"]
    option = next(a for a in plan._actions if a.dest == "planner")
    assert option.default is None  # resolved in plan, with --iterations as its budget
    assert spec.DEFAULT_PLANNER in option.help
    for part in spec.PARTS:  # the help lists the grammar's every part
        assert part.argument() in option.help


def test_the_main_planner_is_the_first_reading(tmp_path):
    overlay = tmp_path / "o.yaml"
    overlay.write_text("evaluate: {readings: [paper-warm, reference]}\n")
    config = effective_config([ROOT / "config" / "config.yaml", overlay], SCHEMA)
    assert main_planner(config) == round_planner(config) == "paper-warm"
    config["aggregation"]["planner"] = "reference-cloth"
    assert round_planner(config) == "reference-cloth"
