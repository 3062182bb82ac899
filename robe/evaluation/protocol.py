"""The comparison protocol: recipes judged by the mean of several trainings, on paired scenes.

Two trainings of one recipe differ on combo by about as much as recipes do, so a recipe is
a set of model variants (its seeds), all planned with the main planner on the same scenes.
Per scene, the recipe's F1 is its seeds' mean; the recipe is compared, paired by scene,
with geometric and with a reference recipe (the main row), each by the stratified bootstrap
of ``robe.evaluation.bootstrap`` (resampled within targets). Each seed's own difference
from geometric is listed beside the mean, and the plans' over-rating (predicted minus
simulated F1, the seeds' mean), and how a split-conformal calibration of the plans'
predicted F1 does on held-out shards (``cross_conformal``): the bias left and the share of
simulated F1 inside the calibrated interval.

A recipe is adopted when, on every distribution, its mean is not below geometric's, and on
combo its interval against the reference lies above 0.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace

import numpy as np
import pandas as pd

from robe.evaluation.bootstrap import paired_differences
from robe.evaluation.formats import to_csv
from robe.evaluation.methods import BY_NAME
from robe.evaluation.records import distribution_order, method_label, with_labels
from robe.files import write_text
from robe.planning.calibration import LEVEL, Calibration, split_conformal

KEY = ["distribution", "scene_seed"]
#: Where the reference must be beaten for a recipe to be adopted.
DECIDING = "combo"
COLUMNS = [
    "recipe",
    "distribution",
    "seeds",
    "n",
    "f1",
    "vs_geometric",
    "vs_geometric_low",
    "vs_geometric_high",
    "vs_reference",
    "vs_reference_low",
    "vs_reference_high",
    "bias",
    "each_seed_vs_geometric",
    "calibrated_bias",
    "interval_coverage",
    "interval_half_width",
]


def recipe_label(name: str) -> str:
    return f"recipe {name}"


def seeds_mean(df: pd.DataFrame, labels: Sequence[str], name: str) -> pd.DataFrame:
    """One record per scene that every one of ``labels`` planned: the first label's record
    with its F1 and predicted F1 replaced by their mean over the labels, labelled ``name``."""
    part = df[df["label"].isin(labels)].dropna(subset=["f1"])
    counts = part.groupby(KEY)["label"].nunique()
    full = counts[counts == len(labels)].index
    part = part.set_index(KEY).loc[full].reset_index()
    means = part.groupby(KEY)[["f1", "predicted_f1"]].mean()
    first = part[part["label"] == labels[0]].set_index(KEY)
    first = first.assign(f1=means["f1"], predicted_f1=means["predicted_f1"], label=name)
    return first.reset_index()


def protocol_table(
    df: pd.DataFrame,
    recipes: Mapping[str, Sequence[str]],
    reference: str,
    main_variant: str,
    main_planner: str,
    n_boot: int = 2000,
    seed: int = 0,
    planners: Mapping[str, str] | None = None,
) -> pd.DataFrame:
    """One row per recipe and distribution (``COLUMNS``); ``recipes`` maps a name to its
    variants, planned with ``planners[name]`` where given (a shorter search of the same
    trainings, say) and else with ``main_planner``; ``reference`` names the recipe the
    others are compared with."""
    if reference not in recipes:
        raise ValueError(f"the reference recipe {reference!r} is not one of {sorted(recipes)}")
    df = with_labels(df, main_variant, main_planner)
    geometric = BY_NAME["geometric"].label
    planners = dict(planners or {})
    stray = sorted(set(planners) - set(recipes))
    if stray:
        raise ValueError(f"planners for {', '.join(stray)}, which are not recipes")
    labels = {
        name: [
            method_label("robe", v, planners.get(name, main_planner), main_variant, main_planner)
            for v in vs
        ]
        for name, vs in recipes.items()
    }
    missing = sorted({x for ls in labels.values() for x in ls} - set(df["label"]))
    if missing:
        raise ValueError(f"no records for {', '.join(missing)}: evaluate these variants")
    means = [seeds_mean(df, ls, recipe_label(name)) for name, ls in labels.items()]
    pooled = pd.concat([df[df["label"] == geometric], *means], ignore_index=True)
    ref = recipe_label(reference)
    rows = []
    for name, ls in labels.items():
        me = recipe_label(name)
        vs_g = _by_distribution(paired_differences(pooled, me, geometric, n_boot, seed))
        # A recipe holding some of the reference's plans (a seed's, with the same planner)
        # is not compared with it: the difference would be partly of a plan with itself.
        shares = bool(set(ls) & set(labels[reference]))
        vs_r = {} if shares else _by_distribution(paired_differences(pooled, me, ref, n_boot, seed))
        each = [_by_distribution(paired_differences(df, x, geometric, n_boot, seed)) for x in ls]
        mine = pooled[pooled["label"] == me]
        for dist in [d for d in distribution_order(vs_g) if d in vs_g]:
            g, r = vs_g[dist], vs_r.get(dist)
            cell = mine[mine["distribution"] == dist]
            rows.append(
                {
                    "recipe": name,
                    "distribution": dist,
                    "seeds": len(ls),
                    "n": int(g["n"]),
                    "f1": float(g["mean_a"]),
                    "vs_geometric": float(g["mean_diff"]),
                    "vs_geometric_low": float(g["ci_low"]),
                    "vs_geometric_high": float(g["ci_high"]),
                    "vs_reference": float(r["mean_diff"]) if r is not None else np.nan,
                    "vs_reference_low": float(r["ci_low"]) if r is not None else np.nan,
                    "vs_reference_high": float(r["ci_high"]) if r is not None else np.nan,
                    "bias": float((cell["predicted_f1"] - cell["f1"]).mean()),
                    "each_seed_vs_geometric": " ".join(
                        f"{e[dist]['mean_diff']:+.3f}" if dist in e else "-" for e in each
                    ),
                    **cross_conformal(df[df["label"].isin(ls) & (df["distribution"] == dist)]),
                }
            )
    return pd.DataFrame(rows, columns=COLUMNS)


def cross_conformal(records: pd.DataFrame, level: float = LEVEL) -> dict[str, float]:
    """Split conformal checked on held-out scenes: for each evaluation shard, the shift and
    width are fitted on the other shards' plans and applied to its own. Returns the
    calibrated plans' bias on a held-out shard in absolute value, averaged over the shards
    (their signed mean is 0 by construction with two equal shards), the share of simulated
    F1 inside their intervals and the mean half width over every plan. NaN with fewer than
    two shards (nothing to hold out)."""
    r = records.dropna(subset=["predicted_f1"])
    shards = sorted(r["shard"].unique())
    if len(shards) < 2:
        nan = float("nan")
        return {"calibrated_bias": nan, "interval_coverage": nan, "interval_half_width": nan}
    bias, inside, width = [], [], []
    for k in shards:
        fit, held = r[r["shard"] != k], r[r["shard"] == k]
        shift, half = split_conformal(fit["f1"] - fit["predicted_f1"], level)
        error = held["predicted_f1"] + shift - held["f1"]
        bias.append(abs(float(error.mean())))
        inside += list(np.abs(error) <= half)
        width += [half] * len(held)
    return {
        "calibrated_bias": float(np.mean(bias)),
        "interval_coverage": float(np.mean(inside)),
        "interval_half_width": float(np.mean(width)),
    }


def _by_distribution(diffs: pd.DataFrame) -> dict[str, pd.Series]:
    return {row["distribution"]: row for _, row in diffs.iterrows()}


def adopted(table: pd.DataFrame, reference: str) -> dict[str, bool]:
    """Per recipe compared with the reference (not the reference, nor one sharing its seeds):
    whether it meets the adoption rule (module docstring)."""
    out = {}
    for name, part in table.groupby("recipe", sort=False):
        if name == reference or part["vs_reference"].isna().all():
            continue
        deciding = part[part["distribution"] == DECIDING]
        beats = bool(len(deciding)) and bool((deciding["vs_reference_low"] > 0).all())
        out[name] = beats and bool((part["vs_geometric"] >= 0).all())
    return out


def _calibrated(row) -> str:
    if np.isnan(row["interval_coverage"]):
        return "-"
    return (
        f"{row['calibrated_bias']:.3f}, {row['interval_coverage']:.0%} "
        f"(+-{row['interval_half_width']:.3f})"
    )


def protocol_markdown(table: pd.DataFrame, reference: str, n_boot: int, seed: int) -> str:
    """The table as Markdown, with the rule and each recipe's verdict."""
    verdict = adopted(table, reference)

    def interval(row, key):
        if np.isnan(row[key]):
            return "-"
        return f"{row[key]:+.3f} [{row[f'{key}_low']:+.3f}, {row[f'{key}_high']:+.3f}]"

    header = [
        "recipe",
        "distribution",
        "seeds",
        "pairs",
        "F1 (seeds' mean)",
        "- Geometric",
        f"- {reference}",
        "plan bias",
        "each seed - Geometric",
        "calibrated: abs. bias, coverage (+- width)",
    ]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for _, row in table.iterrows():
        cells = [
            row["recipe"],
            row["distribution"],
            str(row["seeds"]),
            str(row["n"]),
            f"{row['f1']:.3f}",
            interval(row, "vs_geometric"),
            interval(row, "vs_reference"),
            f"{row['bias']:+.3f}",
            row["each_seed_vs_geometric"],
            _calibrated(row),
        ]
        lines.append("| " + " | ".join(cells) + " |")
    verdicts = ", ".join(f"{k}: {'adopted' if v else 'not adopted'}" for k, v in verdict.items())
    apart = [r for r in dict.fromkeys(table["recipe"]) if r != reference and r not in verdict]
    if apart:
        verdicts += (", " if verdicts else "") + ", ".join(
            f"{r}: shares seeds with {reference}, not compared" for r in apart
        )
    note = (
        "Each recipe's F1 per scene is its seeds' mean; differences paired by scene, 95% "
        f"percentile intervals of a bootstrap resampled within targets ({n_boot} resamples, "
        f"seed {seed}); plan bias = predicted minus simulated F1. A recipe is adopted when "
        f"no distribution's mean is below geometric and its interval against {reference} "
        f"on {DECIDING} lies above 0. {verdicts or 'No recipe besides the reference'}. "
        f"Calibrated: split conformal at {LEVEL:.0%} fitted on the other evaluation shards' "
        "plans of the recipe's seeds, applied to each shard's own (the calibrated plans' "
        "bias on a held-out shard in absolute value, the share of simulated F1 inside the "
        "interval, its mean half width)."
    )
    return note + "\n\n" + "\n".join(lines) + "\n"


def write_protocol(
    df: pd.DataFrame,
    recipes: Mapping[str, Sequence[str]],
    reference: str,
    main_variant: str,
    main_planner: str,
    out_md,
    out_csv,
    n_boot: int = 2000,
    seed: int = 0,
    planners: Mapping[str, str] | None = None,
) -> pd.DataFrame:
    """Write the protocol's table as Markdown and CSV; same input, byte-identical files."""
    table = protocol_table(
        df, recipes, reference, main_variant, main_planner, n_boot, seed, planners
    )
    write_text(out_md, protocol_markdown(table, reference, n_boot, seed))
    write_text(out_csv, to_csv(table))
    return table


def calibrate(df: pd.DataFrame, variant: str, planner: str, level: float = LEVEL) -> Calibration:
    """The calibration (``robe.planning.calibration``) of one variant's plans with one
    planner, fitted on every planned-and-simulated record of it in ``df`` (all
    distributions pooled: at run time the distribution is unknown)."""
    mine = df[(df["method"] == "robe") & (df["variant"] == variant) & (df["planner"] == planner)]
    mine = mine.dropna(subset=["predicted_f1", "f1"])
    if mine.empty:
        raise ValueError(f"no planned records of {variant} with {planner} to calibrate on")
    counts = mine.groupby("distribution").size()
    source = ", ".join(f"{n} {d}" for d, n in counts.items()) + " plans"
    cal = Calibration.fit(mine["predicted_f1"], mine["f1"], planner, level, source)
    return replace(cal, held_out=pooled_held_out(mine, level))


def pooled_held_out(records: pd.DataFrame, level: float = LEVEL) -> dict[str, dict]:
    """How a pooled calibration does on plans it was not fitted on: for each evaluation
    shard, fitted on the other shards' plans of every distribution and applied to its own;
    per distribution the calibrated bias and the share of simulated F1 inside the interval
    (nothing with fewer than two shards)."""
    shards = sorted(records["shard"].unique())
    if len(shards) < 2:
        return {}
    parts = []
    for k in shards:
        fit, held = records[records["shard"] != k], records[records["shard"] == k]
        shift, half = split_conformal(fit["f1"] - fit["predicted_f1"], level)
        error = held["predicted_f1"] + shift - held["f1"]
        parts.append(held.assign(error=error, inside=error.abs() <= half))
    both = pd.concat(parts)
    return {
        d: {
            "bias": round(float(g["error"].mean()), 4),
            "coverage": round(float(g["inside"].mean()), 4),
        }
        for d, g in both.groupby("distribution")
    }
