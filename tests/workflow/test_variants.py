"""Model variants and their kinds, read from the config in one place."""

from __future__ import annotations

import pytest

from robe.workflow.variants import KIND_NAMES, kind_of, of_kind, variants


def test_each_variant_has_the_kind_its_keys_mark():
    config = {
        "aggregation": {"base": "a", "rounds": 1, "control_shards": 0},
        "models": {
            "a": {"mode": "2d"},
            "a_r1": {"mode": "2d"},
            "e": {"ensemble_of": "a", "members": 3},
            "f": {"file": "m.pt"},
            "p": {"search_with": "a", "choose_with": "f"},
            "own": {"shards_of": {"combo": 2}, "near_rule": 0.5},
            "c": {"coverage_of": "f", "coverage_shards": 2, "neighbours": 4},
        },
    }
    found = variants(config)
    assert {n: v.kind for n, v in found.items()} == {
        "a": "trained",
        "a_r1": "trained",
        "e": "ensemble",
        "f": "imported",
        "p": "pair",
        "own": "trained",
        "c": "coverage",
    }
    assert [found[v].round for v in ("a", "a_r1")] == [0, 1]
    assert [(found[v].own_data, found[v].near) for v in ("a", "own")] == [(0, 0), (1, 1)]
    assert found["own"].training == {}
    assert found["c"].training == {"coverage_of": "f", "neighbours": 4}
    assert of_kind(config, "trained") == ["a", "a_r1", "own"]
    assert KIND_NAMES == ("trained", "ensemble", "imported", "pair", "coverage")
    with pytest.raises(ValueError, match="unknown variant kind 'x'"):
        of_kind(config, "x")


def test_a_variant_marked_as_two_kinds_is_one_line_naming_it():
    with pytest.raises(ValueError, match=r"^models.x: a variant is of one kind, not ensemble "):
        kind_of("x", {"ensemble_of": "a", "members": 2, "file": "m.pt"})
