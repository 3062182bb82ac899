"""Model variants (``config["models"]``), each of one ``kind``, read from the config in one
place.

A variant's kind says how its model file comes to be, and so which rule makes it:

* ``trained``: trained by the workflow on a dataset (``train_model``); its ensemble members,
  aggregation rounds and the rounds' random control are trained variants too;
* ``ensemble``: K trained members combined (``ensemble_of``, ``members``);
* ``imported``: a model file read in (``file``);
* ``pair``: search with one variant, choose with another (``search_with``, ``choose_with``);
* ``coverage``: a head that predicts each body point's coverage, trained on the predictions
  of a trunk variant (``coverage_of``; ``robe.model.point_coverage``).

A kind is marked by its keys (``KINDS``); a variant without any kind's key is trained. A new
kind is one more ``Kind`` here, with its rule. What a trained variant trains on (the random
training shards, a dataset of its own, an aggregation round's) is apart from its kind.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

#: The kind of a variant that no other kind's keys mark.
TRAINED = "trained"
#: The keys of a search-and-choose variant (``robe.model.pair``) besides what defaults fill in.
PAIR_KEYS = frozenset({"search_with", "choose_with", "choose_among", "choose_weight"})
#: A model variant's keys that say where its data comes from (the workflow's, not training's).
DATA_KEYS = (
    "extra_shards",
    "shards_of",
    "data_of",
    "near_rule",
    "near_sigma",
    "coverage_shards",
)


@dataclass(frozen=True)
class Kind:
    """A kind of model variant other than trained: its name and the keys that mark it (any
    one of them)."""

    name: str
    marks: frozenset[str]


KINDS: tuple[Kind, ...] = (
    Kind("ensemble", frozenset({"ensemble_of"})),
    Kind("imported", frozenset({"file"})),
    Kind("pair", PAIR_KEYS),
    Kind("coverage", frozenset({"coverage_of"})),
)
#: Every kind's name, trained first.
KIND_NAMES: tuple[str, ...] = (TRAINED, *(k.name for k in KINDS))


@dataclass(frozen=True)
class Variant:
    """One model variant: its name, kind and config entry (``spec``)."""

    name: str
    kind: str
    spec: dict[str, Any]
    #: Its aggregation round (1, 2, ...), 0 for a variant that is none.
    round: int = 0

    @property
    def own_data(self) -> bool:
        """Whether it trains on a random dataset of its own: the random training shards and
        ``extra_shards`` more, or ``shards_of`` other distributions."""
        return bool(self.spec.get("extra_shards") or self.spec.get("shards_of"))

    @property
    def near(self) -> bool:
        """Whether its own data draws a share of its pulls near the geometric rule's action
        (``near_rule``), so that it collects shards of its own."""
        return bool(self.spec.get("shards_of") and self.spec.get("near_rule"))

    @property
    def training(self) -> dict[str, Any]:
        """Its config without the keys that say where its data comes from (the workflow's,
        not the training's)."""
        return {k: v for k, v in self.spec.items() if k not in DATA_KEYS}


def kind_problem(name: str, spec: dict) -> str | None:
    """The one-line error of a variant whose keys mark more than one kind (None if fine)."""
    found = [(k, sorted(k.marks & set(spec))) for k in KINDS if k.marks & set(spec)]
    if len(found) < 2:
        return None
    marked = ", ".join(f"{k.name} ({', '.join(keys)})" for k, keys in found)
    return f"models.{name}: a variant is of one kind, not {marked}"


def kind_of(name: str, spec: dict) -> str:
    """A variant's kind, from the keys that mark it; ``ValueError`` if they disagree."""
    problem = kind_problem(name, spec)
    if problem:
        raise ValueError(problem)
    return next((k.name for k in KINDS if k.marks & set(spec)), TRAINED)


def round_variants(config: dict) -> list[str]:
    """The aggregation rounds' model variants, in order: <base>_r1 .. <base>_rR."""
    agg = config["aggregation"]
    return [f"{agg['base']}_r{r}" for r in range(1, int(agg["rounds"]) + 1)]


def control_variant(config: dict) -> list[str]:
    """The equal-budget random control of the aggregation ([<base>_random] or [])."""
    agg = config["aggregation"]
    return [f"{agg['base']}_random"] if agg["rounds"] and agg["control_shards"] else []


def variants(config: dict) -> dict[str, Variant]:
    """Every model variant of ``config["models"]``, by name, in its order."""
    rounds = {v: r for r, v in enumerate(round_variants(config), start=1)}
    return {
        name: Variant(name, kind_of(name, spec), spec, rounds.get(name, 0))
        for name, spec in config["models"].items()
    }


def of_kind(config: dict, kind: str) -> list[str]:
    """The names of the variants of one kind (``KIND_NAMES``), in the config's order."""
    if kind not in KIND_NAMES:
        raise ValueError(f"unknown variant kind {kind!r}; choose one of {', '.join(KIND_NAMES)}")
    return [v.name for v in variants(config).values() if v.kind == kind]
