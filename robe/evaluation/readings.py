"""The planner's objective readings judged by their ceiling: one table, per distribution x
planner, on the scenes its upper bounds were measured on, of what the model-planned RoBE
reaches, what a perfect model would reach under the
same reading (the ceiling, ``robe.evaluation.ceiling``) and how far the model misleads the
planner, each set against the geometric baseline on the same scenes.

Columns (F1 means over the paired scenes; differences with bootstrap 95% intervals from
``robe.evaluation.bootstrap.paired_differences``): ``planned`` RoBE's simulated F1 under the
planner, ``bias`` its mean predicted minus simulated F1, ``ceiling`` the F1 of the ceiling's
best-objective action, ``best_seen`` the best F1 among the ceiling's candidates, ``headroom``
the best simulated of RoBE's own top candidates, ``geometric``; then ceiling - geometric,
planned - geometric and headroom - geometric. Where the ceiling was also executed under noise
(``evaluate.ceiling.noise``), per level ``<level>``: ``ceiling_<level>`` and ``rule_<level>``,
the mean F1 of the ceiling's action and of the rule's under that noise, and
``ceiling_minus_rule_<level>`` paired on the same offsets; ``rule`` is the rule's exact F1 as
the ceiling job simulated it.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pandas as pd

from robe.evaluation.bootstrap import paired_differences
from robe.evaluation.formats import to_csv, to_markdown
from robe.evaluation.methods import UPPER_BOUNDS
from robe.evaluation.records import (
    DISTRIBUTION_NAMES,
    NOISE_LEVEL,
    distribution_order,
    method_label,
    with_labels,
)
from robe.files import write_text


def _with_ci(column: str) -> tuple[str, str, str]:
    """A paired difference's columns: its mean and its interval's bounds."""
    return column, f"{column}_lo", f"{column}_hi"


_COLUMNS = [
    "distribution",
    "planner",
    "n",
    "planned",
    "bias",
    "ceiling",
    "best_seen",
    "headroom",
    "geometric",
    *(c for x in ("ceiling", "planned", "headroom") for c in _with_ci(f"{x}_minus_geometric")),
]


def _diff(df: pd.DataFrame, a: str, b: str, dist: str, n_boot: int, seed: int) -> tuple:
    labels = set(df["label"])
    if a not in labels or b not in labels:
        return (math.nan,) * 3
    d = paired_differences(df, a, b, n_boot, seed)
    d = d[d["distribution"] == dist]
    if d.empty:
        return (math.nan,) * 3
    row = d.iloc[0]
    return float(row["mean_diff"]), float(row["ci_low"]), float(row["ci_high"])


def _mean(df: pd.DataFrame, label: str, dist: str, column: str = "f1") -> float:
    x = df.loc[(df["label"] == label) & (df["distribution"] == dist), column].to_numpy(float)
    x = np.sort(x[np.isfinite(x)])  # sorted: the sum does not depend on row order
    return float(x.mean()) if len(x) else math.nan


def _levels(columns, prefix: str) -> list[str]:
    """The noise levels of the columns ``<prefix><level>``, in increasing order."""
    found = [m for c in columns if (m := re.fullmatch(prefix + NOISE_LEVEL, c))]
    return [m.group(0)[len(prefix) :] for m in sorted(found, key=lambda m: int(m.group(1)))]


def _mm(level: str) -> str:
    return re.fullmatch(NOISE_LEVEL, level).group(1)


def noise_levels(df: pd.DataFrame) -> list[str]:
    """The execution-noise levels the ceilings were run at (``noise10mm``, ...), in order."""
    return _levels(df.columns, "f1_")


def _noise_columns(rows: pd.DataFrame, levels: list[str], n_boot: int, seed: int) -> dict:
    """The ceiling rows' F1 under each noise level against the rule's on the same offsets."""
    dist = rows["distribution"].iloc[0]
    out = {"rule": _mean(rows.assign(label="rule"), "rule", dist, "rule_f1")}
    for level in levels:
        ceil, rule = (
            rows.assign(label=name, f1=rows[column])
            for name, column in (("ceiling", f"f1_{level}"), ("rule", f"rule_f1_{level}"))
        )
        pair = pd.concat([ceil, rule], ignore_index=True)
        out[f"ceiling_{level}"] = _mean(ceil, "ceiling", dist)
        out[f"rule_{level}"] = _mean(rule, "rule", dist)
        d = _diff(pair, "ceiling", "rule", dist, n_boot, seed)
        out.update(zip(_with_ci(f"ceiling_minus_rule_{level}"), d, strict=True))
    return out


def readings_long(
    df: pd.DataFrame,
    main_variant: str,
    main_planner: str,
    n_boot: int = 2000,
    seed: int = 0,
) -> pd.DataFrame:
    """One row per (distribution, planner) that has a ceiling or headroom row."""
    df = with_labels(df, main_variant, main_planner)
    bounds = df[df["method"].isin(UPPER_BOUNDS)]
    planners = sorted(set(bounds["planner"]), key=lambda p: (p != main_planner, p))
    best = df.copy()
    best["f1"] = best["f1_best_seen"]
    best["label"] = best["label"] + " best seen"
    both = pd.concat([df, best[best["method"] == "ceiling"]], ignore_index=True)
    levels = noise_levels(bounds)
    columns = (
        _COLUMNS
        + (["rule"] if levels else [])
        + [
            c
            for level in levels
            for c in (f"ceiling_{level}", f"rule_{level}", *_with_ci(f"ceiling_minus_rule_{level}"))
        ]
    )
    rows = []
    for dist in distribution_order(bounds["distribution"].unique()):
        if dist not in set(bounds["distribution"]):
            continue
        for planner in planners:
            robe = method_label("robe", main_variant, planner, main_variant, main_planner)
            ceil = method_label("ceiling", "", planner, main_variant, main_planner)
            head = method_label("headroom", main_variant, planner, main_variant, main_planner)
            mine = bounds[(bounds["distribution"] == dist) & (bounds["planner"] == planner)]
            if mine.empty:
                continue
            # Every column on the same scenes: those the upper bounds were measured on.
            scenes = set(mine["scene_seed"])
            df_s, best_s, both_s = (f[f["scene_seed"].isin(scenes)] for f in (df, best, both))
            row = {
                "distribution": dist,
                "planner": planner,
                "n": int(mine.groupby("method").size().max()),
                "planned": _mean(df_s, robe, dist),
                "bias": _mean(df_s.assign(f1=df_s["predicted_f1"] - df_s["f1"]), robe, dist),
                "ceiling": _mean(df_s, ceil, dist),
                "best_seen": _mean(best_s, f"{ceil} best seen", dist),
                "headroom": _mean(df_s, head, dist),
                "geometric": _mean(df_s, "Geometric", dist),
            }
            for name, label in (("ceiling", ceil), ("planned", robe), ("headroom", head)):
                d = _diff(both_s, label, "Geometric", dist, n_boot, seed)
                row.update(zip(_with_ci(f"{name}_minus_geometric"), d, strict=True))
            ceilings = mine[(mine["method"] == "ceiling") & mine["f1"].notna()]
            if levels and not ceilings.empty:
                row.update(_noise_columns(ceilings, levels, n_boot, seed))
            rows.append(row)
    return pd.DataFrame(rows, columns=columns).astype({"n": "int64"})


def _f(x: float, signed: bool = False) -> str:
    if not math.isfinite(x):
        return "—"
    return f"{x:+.3f}" if signed else f"{x:.3f}"


def _ci(row: pd.Series, column: str) -> str:
    m, lo, hi = (row[c] for c in _with_ci(column))
    if not math.isfinite(m):
        return "—"
    return f"{m:+.3f} [{lo:+.3f}, {hi:+.3f}]"


def readings_markdown(long: pd.DataFrame) -> str:
    header = [
        "Distribution",
        "Planner",
        "n",
        "RoBE planned",
        "bias",
        "Ceiling",
        "best seen",
        "Headroom",
        "Geometric",
        "Ceiling - Geometric",
        "Planned - Geometric",
        "Headroom - Geometric",
    ]
    rows = [
        [
            DISTRIBUTION_NAMES.get(r["distribution"], r["distribution"]),
            r["planner"],
            str(r["n"]),
            _f(r["planned"]),
            _f(r["bias"], signed=True),
            _f(r["ceiling"]),
            _f(r["best_seen"]),
            _f(r["headroom"]),
            _f(r["geometric"]),
            _ci(r, "ceiling_minus_geometric"),
            _ci(r, "planned_minus_geometric"),
            _ci(r, "headroom_minus_geometric"),
        ]
        for _, r in long.iterrows()
    ]
    table = to_markdown(header, rows, left=2)
    levels = _levels(long.columns, "ceiling_minus_rule_")
    return table + (_noise_markdown(long, levels) if levels else "")


def _noise_markdown(long: pd.DataFrame, levels: list[str]) -> str:
    """The ceilings under execution noise: per level, the ceiling's action and the rule's
    executed at the same offsets (the exact ceiling against the rule's exact F1 first)."""
    header = ["Distribution", "Planner", "noise (sd)", "Ceiling", "Rule", "Ceiling - Rule"]
    rows = []
    for _, r in long.iterrows():
        if not math.isfinite(r["rule"]):
            continue
        name = DISTRIBUTION_NAMES.get(r["distribution"], r["distribution"])
        exact = r["ceiling"] - r["rule"]
        rows.append([name, r["planner"], "none", _f(r["ceiling"]), _f(r["rule"]), _f(exact, True)])
        for level in levels:
            rows.append(
                [
                    name,
                    r["planner"],
                    _mm(level) + " mm",
                    _f(r[f"ceiling_{level}"]),
                    _f(r[f"rule_{level}"]),
                    _ci(r, f"ceiling_minus_rule_{level}"),
                ]
            )
    title = "\nThe ceilings executed with Gaussian noise on every action coordinate:\n\n"
    return title + to_markdown(header, rows, left=3)


def write_readings(
    df: pd.DataFrame,
    main_variant: str,
    out_md: str | Path,
    out_csv: str | Path,
    main_planner: str,
    seed: int = 0,
) -> pd.DataFrame:
    """Write the readings table as Markdown and CSV (atomically, byte-identical on reruns)."""
    long = readings_long(df, main_variant, main_planner, seed=seed)
    write_text(out_md, readings_markdown(long))
    write_text(out_csv, to_csv(long))
    return long
