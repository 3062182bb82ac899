"""Per-rollout evaluation records: the one schema, loading and checks, method labels.

The evaluation writes one Parquet file of per-rollout records per (method, distribution,
shard) with the columns ``RECORD_COLUMNS``. Scene seeds are fixed and shared across methods,
so two methods' rollouts are *paired* by (distribution, scene_seed); the target of a pair is
the same for both.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterable
from pathlib import Path

import numpy as np
import pandas as pd

from robe.evaluation.methods import BY_NAME, NAMES, UPPER_BOUNDS, method_of
from robe.geometry.body import TARGETS
from robe.planning.spec import bound_label
from robe.planning.spec import label as planner_label
from robe.sim.distributions import DISTRIBUTIONS

_NAN = float("nan")
#: The one record schema: every column of a record file, in order, with the value a rollout
#: starts from before anything is measured (a missing number is NaN, a count 0). Written by
#: the evaluation (each column with its default's type) and required by the tables;
#: ``RECORD_COLUMNS`` is its keys. ``grasp_valid`` is 1.0 where the (first) action's grasp
#: held cloth, 0.0 where it did not, NaN where no action was executed and scored (the plan
#: failed, the cloth exploded); ``grasp_valid_step<k>`` the same for action k of an episode,
#: beside its ``f1_step<k>``; ``steps`` counts those actions.
RECORD_DEFAULTS: dict[str, object] = {
    "method": "",
    "variant": "",
    "planner": "",
    "distribution": "",
    "shard": 0,
    "rollout": 0,
    "scene_seed": 0,
    "target": "",
    "status": "ok",
    "action_gx": _NAN,
    "action_gy": _NAN,
    "action_rx": _NAN,
    "action_ry": _NAN,
    "grasp_valid": _NAN,
    "tp": 0,
    "fn": 0,
    "fp": 0.0,
    "f1": 0.0,
    "f1_paper": 0.0,
    "objective": _NAN,
    "predicted_f1": _NAN,
    "predicted_f1_low": _NAN,
    "predicted_f1_high": _NAN,
    "steps": 0,
    "f1_step1": _NAN,
    "f1_step2": _NAN,
    "f1_step3": _NAN,
    "grasp_valid_step1": _NAN,
    "grasp_valid_step2": _NAN,
    "grasp_valid_step3": _NAN,
    "planning_s": _NAN,
    # Upper bounds (``robe.evaluation.ceiling``): the best F1 among the candidates
    # simulated, and how many were.
    "f1_best_seen": _NAN,
    "simulated": 0,
    # The geometric rule's fallbacks (``robe.baselines.geometric.GeometricPlan.fallback``):
    # "edge" (no cloth on the edge search's line: the bed's edge taken instead), "snapped"
    # (no cloth under the strategy's grasp: moved along the pull to the first cloth), joined
    # by "+"; "" for none and for every other method.
    "fallback": "",
}
RECORD_COLUMNS: tuple[str, ...] = tuple(RECORD_DEFAULTS)
#: An execution-noise level's column suffix (``noise_field``), its millimetres captured.
NOISE_LEVEL = r"noise(\d+)mm"
#: Optional float columns, kept where a file has them (NaN in the rows of files without):
#: the ceiling under execution noise (``robe.evaluation.ceiling``), the rule's exact F1 and,
#: per noise level, the mean F1 of the ceiling's action and of the rule's.
OPTIONAL_COLUMN = re.compile(rf"rule_f1|(rule_)?f1_{NOISE_LEVEL}")


def noise_field(sigma: float) -> str:
    """A noise level's column suffix, in whole millimetres: ``noise10mm`` for 0.01 m."""
    return f"noise{round(sigma * 1000)}mm"


def optional_columns(columns: Iterable[str]) -> list[str]:
    """The optional record columns among ``columns``, in their order, each once."""
    return list(dict.fromkeys(c for c in columns if OPTIONAL_COLUMN.fullmatch(c)))


#: What happened to a rollout: scored normally, the planner raised, the cloth exploded (the
#: last two count with F1 0, or in a closed loop with the F1 its earlier actions reached).
STATUSES: tuple[str, ...] = ("ok", "plan_failed", "exploded")

#: ``fallback``'s parts (``robe.baselines.geometric.FALLBACKS``; kept here so that the tables
#: need no baseline code).
FALLBACKS: tuple[str, ...] = ("edge", "snapped")

#: Columns the table functions need (a frame may omit the others).
TABLE_COLUMNS: tuple[str, ...] = ("method", "variant", "distribution", "scene_seed", "target", "f1")

DISTRIBUTION_NAMES: dict[str, str] = {
    "training": "Training Dist.",
    "body": "Body Dist.",
    "pose": "Pose Dist.",
    "blanket": "Blanket Dist.",
    "combo": "Combo. Dist.",
}

#: The methods' names (``robe.evaluation.methods``).
METHODS: tuple[str, ...] = NAMES
#: The display names of the upper bounds measured in the simulator
#: (``robe.evaluation.ceiling``): diagnostic rows, kept out of the method tables.
BOUND_LABELS: tuple[str, ...] = tuple(BY_NAME[b].label for b in UPPER_BOUNDS)

#: Display names of targets (and of Table II's overall row).
OVERALL = "overall"
TARGET_NAMES: dict[str, str] = {
    **{t: t.replace("_", " ").title() for t in TARGETS},
    OVERALL: "Overall",
}


# --------------------------------------------------------------------------- loading, labels


def _require(df: pd.DataFrame, columns: Iterable[str], source: str) -> None:
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise ValueError(f"{source}: missing columns {', '.join(missing)}")


def _normalise(df: pd.DataFrame) -> pd.DataFrame:
    df = df.copy()
    if "planner" not in df.columns:
        df["planner"] = ""
    for col in ("variant", "planner"):  # "" where they do not apply, never null
        df[col] = df[col].astype(object).where(df[col].notna(), "").astype(str)
    for col in ("method", "distribution", "target"):
        df[col] = df[col].astype(str)
    return df


def _check_unique(df: pd.DataFrame, source: str) -> None:
    key = ["method", "variant", "planner", "distribution", "scene_seed"]
    dup = df.duplicated(key, keep=False)
    if dup.any():
        rows = df.loc[dup]
        first = rows.iloc[0]
        where = ""
        if "_file" in df.columns:
            same = rows.loc[(rows[key] == first[key]).all(axis=1), "_file"]
            where = f" (in {', '.join(sorted(set(map(str, same))))})"
        first = tuple(first[key].tolist())
        raise ValueError(
            f"{source}: {int(dup.sum())} records share (method, variant, planner, "
            f"distribution, scene_seed) with another, e.g. {first}{where}"
        )


def load_records(paths: str | os.PathLike | Iterable[str | os.PathLike]) -> pd.DataFrame:
    """Concatenate per-rollout record Parquet files (in the order given) into one frame.

    Raises ``ValueError`` naming the file when one lacks a column of ``RECORD_COLUMNS``, holds
    an unknown method or status or an F1 outside [0, 1], or when two records share (method,
    variant, planner, distribution, scene_seed). ``variant`` and ``planner`` are "" (never
    null) where they do not apply.
    """
    if isinstance(paths, str | os.PathLike):
        paths = [paths]
    paths = [Path(p) for p in paths]
    if not paths:
        raise ValueError("load_records: no files given")
    frames = []
    for path in paths:
        df = pd.read_parquet(path)
        _require(df, RECORD_COLUMNS, str(path))
        df = _normalise(df[list(RECORD_COLUMNS) + optional_columns(df.columns)])
        bad = sorted(set(df["method"]) - set(METHODS))
        if bad:
            raise ValueError(f"{path}: unknown method(s) {', '.join(bad)}")
        bad = sorted(set(df["status"]) - set(STATUSES))
        if bad:
            raise ValueError(f"{path}: unknown status(es) {', '.join(map(str, bad))}")
        f1 = df["f1"].to_numpy(float)
        if not np.all((f1 >= 0.0) & (f1 <= 1.0)):  # also catches NaN
            raise ValueError(f"{path}: f1 must lie in [0, 1] (found NaN or out-of-range values)")
        df["_file"] = str(path)
        frames.append(df)
    nonempty = [f for f in frames if len(f)] or frames[:1]
    out = pd.concat(nonempty, ignore_index=True) if len(nonempty) > 1 else nonempty[0]
    _check_unique(out, "load_records")
    return out.drop(columns="_file").reset_index(drop=True)


#: Display names of the PPO policies' training environments.
PPO_ENVIRONMENTS = {env: f"{BY_NAME['ppo'].label} ({env})" for env in BY_NAME["ppo"].choices}


def method_label(
    method: str, variant: str, planner: str, main_variant: str, main_planner: str
) -> str:
    """Display label: "RoBE" (main variant, main planner), "RoBE (<variant>)", "RoBE (paper
    objective)" (what its planner changes, ``robe.planning.spec.label``), "RoBE multi-step",
    "PPO (sim)", "PPO (model)", "Geometric", or an upper bound's "Ceiling (simulator,
    <planner>)" / "Headroom (<variant>, <planner>)"."""
    m = method_of(method)
    if m.inputs == "model" and not m.bound:
        if not variant:
            raise ValueError("a RoBE record needs a variant name")
        parts = [] if variant == main_variant else [variant]
        parts += planner_label(planner, main_planner)
        return f"{m.label} ({', '.join(parts)})" if parts else m.label
    if m.inputs == "policies":
        return PPO_ENVIRONMENTS.get(variant, f"{m.label} ({variant})" if variant else m.label)
    if m.bound:
        on = variant if m.inputs == "model" else "simulator"
        return f"{m.label} ({on}, {', '.join(bound_label(planner))})"
    return m.label


def with_labels(df: pd.DataFrame, main_variant: str, main_planner: str):
    """A copy of ``df`` with a ``label`` column (see ``method_label``)."""
    _require(df, TABLE_COLUMNS, "records")
    df = _normalise(df)
    keys = ["method", "variant", "planner"]
    combos = df[keys].drop_duplicates().itertuples(index=False)
    names = {c: method_label(*c, main_variant, main_planner) for c in combos}
    df["label"] = [names[c] for c in zip(*(df[k] for k in keys), strict=True)]
    return df


def labels_of(df: pd.DataFrame, main_variant: str | None, main_planner: str | None):
    """``df`` with labels: made from the main variant and planner where given, else its own
    ``label`` column."""
    if main_variant is not None:
        if main_planner is None:
            raise ValueError("labelling records needs the main planner with the main variant")
        return with_labels(df, main_variant, main_planner)
    if "label" in df.columns:
        _require(df, TABLE_COLUMNS, "records")
        return _normalise(df)
    raise ValueError(
        "records have no 'label' column: pass main_variant and main_planner or use with_labels()"
    )


def label_order(labels: Iterable[str]) -> list[str]:
    """RoBE, RoBE multi-step, the other RoBE rows (sorted), the PPO rows, Geometric."""
    labels = set(labels)
    robe, ppo_label = BY_NAME["robe"].label, BY_NAME["ppo"].label
    multi = sorted(x for x in labels if x.startswith(BY_NAME["robe_multi"].label))
    variants = multi + sorted(x for x in labels if x.startswith(f"{robe} ("))
    ppo = [x for x in (*PPO_ENVIRONMENTS.values(), ppo_label) if x in labels]
    ppo += sorted(x for x in labels if x.startswith(f"{ppo_label} (") and x not in ppo)
    bounds = sorted(x for x in labels if x.startswith(tuple(f"{b} (" for b in BOUND_LABELS)))
    order = [robe, *variants, *ppo, BY_NAME["geometric"].label, *bounds]
    return [x for x in order if x in labels]


def distribution_order(present: Iterable[str]) -> list[str]:
    extra = sorted(set(present) - set(DISTRIBUTIONS))
    return [*DISTRIBUTIONS, *extra]
