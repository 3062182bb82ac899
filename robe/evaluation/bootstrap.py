"""Paired method comparisons: mean paired F1 difference with a bootstrap 95% interval and a
bootstrap p-value, and over a whole table of them the Holm-adjusted p-values.

The evaluation is a balanced design: in every (method, distribution) cell rollout k has
target k mod 10, so each target is held equally often, and targets differ a lot in F1. The
bootstrap therefore resamples within targets (a stratified bootstrap): each resample draws,
for every target, as many pairs as that target has, with replacement from its own pairs, so
the resampled means vary only as much as the within-target differences make them. Small
targets get the rescaled bootstrap's correction (``stratified_means``), and with fewer than
two pairs for some target the targets are ignored, since one pair says nothing of a
target's spread.

Each interval is at its own 95% level; a table shows many. ``all_paired_differences``
therefore adds a multiplicity-aware reading: each row's two-sided p-value of a zero
difference (``bootstrap_p_value``, from the same resamples' standard error), Holm-Bonferroni
adjusted over every row of the table (``holm``). Rows with adjusted p < 0.05 differ from
zero with a familywise error rate of at most 5% over the table."""

from __future__ import annotations

import math
import zlib

import numpy as np
import pandas as pd

from robe.evaluation.records import (
    distribution_order,
    label_order,
    labels_of,
    method_label,
    with_labels,
)
from robe.planning.spec import RISK, parse, without_risk

_KEY = ["distribution", "scene_seed"]
#: F1 differences lie in [-1, 1]: below this, a spread or a mean is rounding.
_TINY = 1e-12
#: Columns of ``paired_differences``; ``all_paired_differences`` adds ``p_holm``.
COLUMNS = [
    "a",
    "b",
    "distribution",
    "n",
    "mean_a",
    "mean_b",
    "mean_diff",
    "ci_low",
    "ci_high",
    "p_value",
]


def _bootstrap_rng(seed: int, distribution: str) -> np.random.Generator:
    # One stream per distribution, independent of which other distributions are present.
    return np.random.default_rng([seed, zlib.crc32(distribution.encode())])


def stratified_means(
    d: np.ndarray, strata: np.ndarray, n_boot: int, rng: np.random.Generator
) -> np.ndarray:
    """``n_boot`` bootstrap means of ``d`` (n,), each from a resample that keeps every
    stratum's count: for each stratum (in sorted order), as many values drawn with
    replacement from that stratum's values as it holds, their deviations from the stratum's
    mean scaled by sqrt(n_h / (n_h - 1)).

    The scaling is the rescaled bootstrap's small-stratum correction: a plain resample of
    n_h values has variance (n_h - 1) / n_h times the stratum's sample variance, half of it
    at two pairs per target, none at one, so unscaled intervals are too narrow. A stratum of
    one pair says nothing about its variance: when any stratum has fewer than two values the
    strata are ignored (the ordinary bootstrap, wider but not falsely exact). One stratum:
    the ordinary bootstrap."""
    d = np.asarray(d, dtype=float)
    strata = np.asarray(strata)
    names, counts = np.unique(strata, return_counts=True)
    if len(names) == 1 or counts.min() < 2:
        return d[rng.integers(0, len(d), size=(n_boot, len(d)))].mean(axis=1)
    total = np.zeros(n_boot)
    for stratum in names:
        x = d[strata == stratum]
        n_h, m_h = len(x), x.mean()
        drawn = x[rng.integers(0, n_h, size=(n_boot, n_h))].mean(axis=1)
        total += n_h * (m_h + math.sqrt(n_h / (n_h - 1)) * (drawn - m_h))
    return total / len(d)


def bootstrap_p_value(mean: float, boot: np.ndarray) -> float:
    """Two-sided p-value of a zero difference from the bootstrap: 2 Phi(-|mean| / SE*), with
    SE* the standard deviation of the resampled means (the bootstrap's normal approximation;
    p < 0.05 exactly when mean +- 1.96 SE* leaves out 0, and about when the percentile
    interval does). Not a count of the resamples beyond 0: that cannot go below
    2 / (B + 1), 0.001 for 2,000 resamples, and Holm multiplies the smallest p-value by the
    number of rows, so a table of more than 50 rows could never reach 0.05. 1 (or 0) when
    every resample equals the mean (a zero, or a non-zero, constant difference)."""
    se = float(np.std(boot, ddof=1)) if len(boot) > 1 else 0.0
    if se <= _TINY:
        return 1.0 if abs(mean) <= _TINY else 0.0
    return math.erfc(abs(mean) / se / math.sqrt(2.0))


def holm(p_values) -> np.ndarray:
    """Holm-Bonferroni adjusted p-values, in the input's order: with the m p-values sorted
    ascending, the i-th (from 1) becomes max over j <= i of (m - j + 1) p_(j), capped at 1.
    Calling every hypothesis with adjusted p < alpha holds the familywise error rate at alpha
    (any dependence between the tests)."""
    p = np.asarray(p_values, dtype=float)
    order = np.argsort(p, kind="stable")
    scaled = (len(p) - np.arange(len(p))) * p[order]
    adjusted = np.empty_like(p)
    adjusted[order] = np.minimum(1.0, np.maximum.accumulate(scaled))
    return adjusted


def paired_differences(
    df: pd.DataFrame,
    a_label: str,
    b_label: str,
    n_boot: int = 2000,
    seed: int = 0,
    *,
    main_variant: str | None = None,
    main_planner: str | None = None,
) -> pd.DataFrame:
    """Per distribution, the mean paired F1 difference a - b over the rollouts both methods ran
    (joined on distribution + scene_seed), with a percentile bootstrap 95% interval: pairs
    resampled with replacement within each target, keeping each target's count
    (``stratified_means``), ``n_boot`` times, from a seeded numpy Generator.

    Labels as in ``method_label``; ``df`` needs a ``label`` column (``with_labels``) unless
    ``main_variant`` and ``main_planner`` are given. Columns (``COLUMNS``): a, b,
    distribution, n (pairs), mean_a, mean_b, mean_diff, ci_low, ci_high, p_value
    (``bootstrap_p_value`` from the same resamples; not adjusted for multiplicity).
    Distributions without pairs are left out.
    """
    if n_boot < 1:
        raise ValueError("n_boot must be >= 1")
    df = labels_of(df, main_variant, main_planner)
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
                "p_value": bootstrap_p_value(float(d.mean()), boot),
            }
        )
    return pd.DataFrame(rows, columns=COLUMNS).astype({"n": "int64"})


def _risk_pairs(df: pd.DataFrame, main_variant: str, main_planner: str) -> list[tuple[str, str]]:
    """(risk-averse row, the same model's row under the plain reading), per risk planner."""
    keys = ["method", "variant", "planner"]
    planned = df.loc[df["planner"] != "", keys].drop_duplicates().itertuples(index=False)
    pairs = []
    for method, variant, planner in sorted(p for p in planned if _risky(p.planner)):
        plain = without_risk(planner)
        risk_row = method_label(method, variant, planner, main_variant, main_planner)
        mean_row = method_label(method, variant, plain, main_variant, main_planner)
        pairs.append((risk_row, mean_row))
    return pairs


def _risky(planner: str) -> bool:
    return parse(planner).get(RISK) is not None


def _planner_pairs(df: pd.DataFrame, main_variant: str, main_planner: str) -> list[tuple[str, str]]:
    """(row, the same model's row under the main planner), per other planner of a model
    other than the main one (the main variant's are set against "RoBE" already; an
    ensemble's risk planners against its mean by ``_risk_pairs``)."""
    keys = ["method", "variant", "planner"]
    robe = df.loc[(df["method"] == "robe") & (df["variant"] != main_variant), keys]
    planned = set(robe.drop_duplicates().itertuples(index=False))
    pairs = []
    for method, variant, planner in sorted(planned):
        if planner == main_planner or _risky(planner):
            continue
        if (method, variant, main_planner) in planned:
            row = method_label(method, variant, planner, main_variant, main_planner)
            base = method_label(method, variant, main_planner, main_variant, main_planner)
            pairs.append((row, base))
    return pairs


def all_paired_differences(
    df: pd.DataFrame,
    main_variant: str,
    n_boot: int = 2000,
    seed: int = 0,
    *,
    main_planner: str,
) -> pd.DataFrame:
    """RoBE against every other row present (the baselines first, then the other RoBE
    rows; a multi-step row is given as its gain over RoBE), then each other row of the
    main variant (another objective reading, the multi-step loop) against the baselines and
    each other model variant's row against geometric: whether a RoBE setting beats a
    baseline is asked of that setting, not only of the main row. Last, each baseline against
    the ones before it in the table (Geometric minus PPO), for the paper's ordering of the
    baselines. An ensemble's risk-averse planner (mean - k x spread) is also set against the
    same ensemble planned with the members' mean, and another model's other planners (say a
    shorter search) against the same model under the main planner.

    Columns: ``COLUMNS`` and p_holm, the p-values Holm-adjusted over every row returned."""
    df = with_labels(df, main_variant, main_planner)
    labels = label_order(df["label"].unique())
    columns = [*COLUMNS, "p_holm"]
    if "RoBE" not in labels:
        return pd.DataFrame(columns=columns)
    baselines = [x for x in labels if not x.startswith("RoBE")]
    multi = [x for x in labels if x.startswith("RoBE multi-step")]
    pairs = [("RoBE", b) for b in baselines + [x for x in labels if x.startswith("RoBE (")]]
    pairs += [(m, "RoBE") for m in multi]
    main_rows = set(df.loc[df["variant"] == main_variant, "label"]) - {"RoBE"}
    pairs += [(a, b) for a in labels if a in main_rows for b in baselines]
    # Another model variant is judged against the rule as well as against the main row.
    variants = set(df.loc[df["variant"] != main_variant, "label"]) & set(labels)
    others = [x for x in labels if x in variants and x.startswith("RoBE (")]
    pairs += [(a, "Geometric") for a in others if "Geometric" in baselines]
    pairs += [(b, earlier) for i, b in enumerate(baselines) for earlier in baselines[:i]]
    pairs += [p for p in _risk_pairs(df, main_variant, main_planner) if p[1] in labels]
    pairs += _planner_pairs(df, main_variant, main_planner)
    parts = [paired_differences(df, a, b, n_boot, seed) for a, b in pairs]
    parts = [p for p in parts if len(p)]
    if not parts:
        return pd.DataFrame(columns=columns)
    out = pd.concat(parts, ignore_index=True)
    return out.assign(p_holm=holm(out["p_value"]))


def distribution_shift(
    df: pd.DataFrame,
    main_variant: str,
    n_boot: int = 2000,
    seed: int = 0,
    *,
    main_planner: str,
    reference: str = "training",
) -> pd.DataFrame:
    """Per row of Table I and distribution, its mean F1 there minus on ``reference`` (the
    paper's claim that scores drop off the training distribution). The two cells hold
    different scenes, so nothing is paired: each side is resampled within its targets on
    its own (``stratified_means``), and the interval and p-value are those of the
    difference of the resampled means. Columns as ``COLUMNS`` (``a`` the distribution,
    ``b`` the reference, ``n`` the rollouts on the distribution), with ``label`` and
    ``p_holm`` adjusted over every row returned."""
    df = with_labels(df, main_variant, main_planner)
    rows = []
    for label in label_order(df["label"].unique()):
        # in scene order, so the resamples do not depend on the records' order
        cells = df[df["label"] == label].dropna(subset=["f1"]).sort_values(_KEY)
        base = cells[cells["distribution"] == reference]
        if base.empty:
            continue
        for dist in distribution_order(cells["distribution"].unique()):
            part = cells[cells["distribution"] == dist]
            if dist == reference or part.empty:
                continue
            rng = _bootstrap_rng(seed, f"{label}/{dist}")
            boot_a = stratified_means(part["f1"], part["target"], n_boot, rng)
            boot_b = stratified_means(base["f1"], base["target"], n_boot, rng)
            mean_a, mean_b = float(part["f1"].mean()), float(base["f1"].mean())
            boot = boot_a - boot_b
            lo, hi = np.percentile(boot, [2.5, 97.5])
            rows.append(
                {
                    "label": label,
                    "a": dist,
                    "b": reference,
                    "distribution": dist,
                    "n": len(part),
                    "mean_a": mean_a,
                    "mean_b": mean_b,
                    "mean_diff": mean_a - mean_b,
                    "ci_low": float(lo),
                    "ci_high": float(hi),
                    "p_value": bootstrap_p_value(mean_a - mean_b, boot),
                }
            )
    out = pd.DataFrame(rows, columns=["label", *COLUMNS])
    return out.assign(p_holm=holm(out["p_value"])) if len(out) else out.assign(p_holm=[])
