"""Paired method comparisons: mean paired F1 difference with a bootstrap 95% interval.

The evaluation is a balanced design: in every (method, distribution) cell rollout k has
target k mod 10, so each target is held equally often, and targets differ a lot in F1. The
bootstrap therefore resamples within targets (a stratified bootstrap): each resample draws,
for every target, as many pairs as that target has, with replacement from its own pairs, so
the resampled means vary only as much as the within-target differences make them."""

from __future__ import annotations

import zlib

import numpy as np
import pandas as pd

from robe.evaluation.records import (
    distribution_order,
    label_order,
    labels_of,
    method_label,
    with_labels,
    without_risk,
)

_KEY = ["distribution", "scene_seed"]


def _bootstrap_rng(seed: int, distribution: str) -> np.random.Generator:
    # One stream per distribution, independent of which other distributions are present.
    return np.random.default_rng([seed, zlib.crc32(distribution.encode())])


def stratified_means(
    d: np.ndarray, strata: np.ndarray, n_boot: int, rng: np.random.Generator
) -> np.ndarray:
    """``n_boot`` bootstrap means of ``d`` (n,), each from a resample that keeps every
    stratum's count: for each stratum (in sorted order), as many values drawn with
    replacement from that stratum's values as it holds. One stratum: the ordinary bootstrap."""
    d = np.asarray(d, dtype=float)
    strata = np.asarray(strata)
    total = np.zeros(n_boot)
    for stratum in np.unique(strata):
        x = d[strata == stratum]
        total += x[rng.integers(0, len(x), size=(n_boot, len(x)))].sum(axis=1)
    return total / len(d)


def paired_differences(
    df: pd.DataFrame,
    a_label: str,
    b_label: str,
    n_boot: int = 2000,
    seed: int = 0,
    *,
    main_variant: str | None = None,
) -> pd.DataFrame:
    """Per distribution, the mean paired F1 difference a - b over the rollouts both methods ran
    (joined on distribution + scene_seed), with a percentile bootstrap 95% interval: pairs
    resampled with replacement within each target, keeping each target's count
    (``stratified_means``), ``n_boot`` times, from a seeded numpy Generator.

    Labels as in ``method_label``; ``df`` needs a ``label`` column (``with_labels``) unless
    ``main_variant`` is given. Columns: a, b, distribution, n (pairs), mean_a, mean_b,
    mean_diff, ci_low, ci_high. Distributions without pairs are left out.
    """
    if n_boot < 1:
        raise ValueError("n_boot must be >= 1")
    df = labels_of(df, main_variant)
    sides = []
    for label in (a_label, b_label):
        part = df.loc[df["label"] == label, [*_KEY, "target", "f1"]].dropna(subset=["f1"])
        if part.empty:
            have = ", ".join(label_order(df["label"].unique())) or "none"
            raise ValueError(f"no records labelled {label!r} (labels present: {have})")
        if part.duplicated(_KEY).any():
            raise ValueError(f"{label}: several records share a (distribution, scene_seed)")
        sides.append(part)
    pairs = sides[0].merge(sides[1], on=_KEY, suffixes=("_a", "_b"), validate="one_to_one")
    clash = pairs["target_a"] != pairs["target_b"]
    if clash.any():
        d, s = pairs.loc[clash, _KEY].iloc[0]
        raise ValueError(
            f"{a_label} and {b_label} have different targets for paired scene "
            f"(distribution={d}, scene_seed={s}): the records are not paired"
        )
    rows = []
    for dist in distribution_order(pairs["distribution"].unique()):
        part = pairs[pairs["distribution"] == dist].sort_values("scene_seed")
        if part.empty:
            continue
        a = part["f1_a"].to_numpy(float)
        b = part["f1_b"].to_numpy(float)
        d = a - b
        strata = part["target_a"].to_numpy()
        boot = stratified_means(d, strata, n_boot, _bootstrap_rng(seed, dist))
        lo, hi = np.percentile(boot, [2.5, 97.5])
        rows.append(
            {
                "a": a_label,
                "b": b_label,
                "distribution": dist,
                "n": len(d),
                "mean_a": float(a.mean()),
                "mean_b": float(b.mean()),
                "mean_diff": float(d.mean()),
                "ci_low": float(lo),
                "ci_high": float(hi),
            }
        )
    columns = ["a", "b", "distribution", "n", "mean_a", "mean_b", "mean_diff", "ci_low", "ci_high"]
    return pd.DataFrame(rows, columns=columns).astype({"n": "int64"})


def _risk_pairs(df: pd.DataFrame, main_variant: str, main_planner: str) -> list[tuple[str, str]]:
    """(risk-averse row, the same model's row under the plain reading), per risk planner."""
    keys = ["method", "variant", "planner"]
    risky = df.loc[df["planner"].str.contains("-risk", regex=False), keys].drop_duplicates()
    pairs = []
    for method, variant, planner in sorted(risky.itertuples(index=False)):
        plain = without_risk(planner)
        risk_row = method_label(method, variant, planner, main_variant, main_planner)
        mean_row = method_label(method, variant, plain, main_variant, main_planner)
        pairs.append((risk_row, mean_row))
    return pairs


def all_paired_differences(
    df: pd.DataFrame,
    main_variant: str,
    n_boot: int = 2000,
    seed: int = 0,
    main_planner: str = "reference",
) -> pd.DataFrame:
    """RoBE against every other row present (the baselines first, then the other RoBE
    rows; a multi-step row is given as its gain over RoBE), then each other row of the
    main variant (another objective reading, the multi-step loop) against the baselines:
    whether a RoBE setting beats a baseline is asked of that setting, not only of the main
    row. Last, each baseline against the ones before it in the table (Geometric minus PPO),
    for the paper's ordering of the baselines. An ensemble's risk-averse planner (mean - k x
    spread) is also set against the same ensemble planned with the members' mean."""
    df = with_labels(df, main_variant, main_planner)
    labels = label_order(df["label"].unique())
    columns = ["a", "b", "distribution", "n", "mean_a", "mean_b", "mean_diff", "ci_low", "ci_high"]
    if "RoBE" not in labels:
        return pd.DataFrame(columns=columns)
    baselines = [x for x in labels if not x.startswith("RoBE")]
    multi = [x for x in labels if x.startswith("RoBE multi-step")]
    pairs = [("RoBE", b) for b in baselines + [x for x in labels if x.startswith("RoBE (")]]
    pairs += [(m, "RoBE") for m in multi]
    main_rows = set(df.loc[df["variant"] == main_variant, "label"]) - {"RoBE"}
    pairs += [(a, b) for a in labels if a in main_rows for b in baselines]
    pairs += [(b, earlier) for i, b in enumerate(baselines) for earlier in baselines[:i]]
    pairs += [p for p in _risk_pairs(df, main_variant, main_planner) if p[1] in labels]
    parts = [paired_differences(df, a, b, n_boot, seed) for a, b in pairs]
    parts = [p for p in parts if len(p)]
    if not parts:
        return pd.DataFrame(columns=columns)
    return pd.concat(parts, ignore_index=True)
