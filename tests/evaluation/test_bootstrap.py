"""The paired bootstrap of ``robe.evaluation.bootstrap``: resampling within targets, and
its interval beside ``scipy.stats.bootstrap``'s on synthetic paired data."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from helpers import record
from scipy import stats

from robe.evaluation.bootstrap import (
    bootstrap_p_value,
    holm,
    paired_differences,
    stratified_means,
)
from robe.evaluation.records import RECORD_COLUMNS
from robe.geometry.body import TARGETS

MAIN = "gnn2d"


def paired_records(f1_robe, f1_geometric, targets, distribution: str = "combo") -> pd.DataFrame:
    """RoBE and geometric records on the same scenes: scene i has the given target and F1s."""
    rows = []
    for i, (fa, fb, target) in enumerate(zip(f1_robe, f1_geometric, targets, strict=True)):
        for method, variant, planner, f1 in (
            ("robe", MAIN, "reference", fa),
            ("geometric", "", "", fb),
        ):
            rows.append(
                record(
                    method=method,
                    variant=variant,
                    planner=planner,
                    distribution=distribution,
                    rollout=i,
                    scene_seed=1000 + i,
                    target=target,
                    f1=float(f1),
                )
            )
    return pd.DataFrame(rows, columns=list(RECORD_COLUMNS))


def balanced_targets(n: int) -> list[str]:
    """Rollout k has target k mod 10, as in the evaluation."""
    return [TARGETS[k % len(TARGETS)] for k in range(n)]


def diff(df: pd.DataFrame, n_boot: int = 2000, seed: int = 0) -> pd.Series:
    out = paired_differences(
        df, "RoBE", "Geometric", n_boot, seed, main_variant=MAIN, main_planner="reference"
    )
    assert len(out) == 1
    return out.iloc[0]


#: Per target, how much better RoBE is: targets differ a lot, as in the evaluation.
EFFECT = np.linspace(-0.3, 0.3, len(TARGETS))


def test_resamples_keep_each_targets_count():
    """A difference that is constant within each target has no sampling spread under the
    balanced design: every resample holds each target as often as the data, so every
    resampled mean is the mean. Resampling scenes regardless of target gives a wide
    interval here."""
    targets = balanced_targets(100)
    gain = EFFECT[[TARGETS.index(t) for t in targets]]
    row = diff(paired_records(0.5 + gain, np.full(100, 0.5), targets))
    assert row["n"] == 100
    assert row["mean_diff"] == pytest.approx(0.0, abs=1e-12)
    assert row["ci_low"] == pytest.approx(row["mean_diff"], abs=1e-12)
    assert row["ci_high"] == pytest.approx(row["mean_diff"], abs=1e-12)


def test_interval_width_is_the_stratified_standard_error():
    """With noise within targets, the percentile interval's half-width is about 1.96 times
    the stratified standard error sqrt(sum_t n_t s_t^2) / n (s_t: the within-target
    standard deviation, ddof=1), not the much larger unstratified one."""
    rng = np.random.default_rng(5)
    targets = balanced_targets(200)
    gain = EFFECT[[TARGETS.index(t) for t in targets]]
    a = np.clip(0.5 + gain + rng.normal(0, 0.05, 200), 0, 1)
    b = np.clip(0.5 + rng.normal(0, 0.05, 200), 0, 1)
    row = diff(paired_records(a, b, targets), n_boot=4000)
    d = pd.Series(a - b).groupby(np.array(targets))
    se = np.sqrt((d.count() * d.var(ddof=1)).sum()) / 200
    assert (row["ci_high"] - row["ci_low"]) / 2 == pytest.approx(1.96 * se, rel=0.1)
    assert np.std(a - b) / np.sqrt(200) > 3 * se  # what ignoring the targets would give


def test_stratified_means_draws_within_strata():
    rng = np.random.default_rng(0)
    d = np.array([0.0, 0.0, 1.0, 1.0, 1.0, 5.0, 5.0])
    strata = np.array(["x", "x", "y", "y", "y", "z", "z"])
    boot = stratified_means(d, strata, 50, rng)
    np.testing.assert_allclose(boot, d.mean())  # each stratum is constant
    one = stratified_means(np.arange(4.0), np.zeros(4), 1000, np.random.default_rng(1))
    assert set(np.unique(one * 4)) <= set(range(13))  # sums of four draws from 0..3
    assert one.std() > 0


def test_small_strata_are_not_falsely_exact():
    """Two pairs per target: a plain within-target resample has half the sampling variance;
    the rescaled one has the stratified standard error with the sample variance (ddof 1).
    One pair per target: nothing is known of a target's variance, so the strata are
    ignored (the ordinary bootstrap), never a zero-width interval."""
    rng = np.random.default_rng(3)
    strata = np.repeat(np.arange(10), 2)
    d = rng.normal(0, 1, 20) + strata  # targets differ, noise within
    boot = stratified_means(d, strata, 20_000, np.random.default_rng(4))
    se = np.sqrt(sum(2 * d[strata == h].var(ddof=1) for h in range(10))) / 20
    assert boot.std() == pytest.approx(se, rel=0.05)
    single = stratified_means(d[::2], strata[::2], 20_000, np.random.default_rng(4))
    assert single.std() == pytest.approx(d[::2].std() / np.sqrt(10), rel=0.05)


# --------------------------------------------------------------------------- against scipy

#: How far each end of our interval may lie from scipy's, as a share of our interval's
#: width. Both are Monte Carlo estimates (10,000 resamples each: about 1-2% of the width
#: apart from that alone), and ours is a percentile interval where scipy's is BCa, which
#: moves the ends by a few percent of the width on skewed data like these.
TOLERANCE = 0.08


def _mean_difference(a, b, axis=-1):
    return np.mean(a - b, axis=axis)


def test_one_target_agrees_with_scipy_bca_on_paired_data():
    """One stratum: our bootstrap is the ordinary paired bootstrap, scipy's paired=True."""
    rng = np.random.default_rng(0)
    a = rng.beta(2.0, 1.2, 100)  # F1-like: bounded, skewed
    b = np.clip(a - 0.05 + rng.normal(0, 0.15, 100), 0, 1)
    ours = diff(paired_records(a, b, ["right_arm"] * 100), n_boot=10_000)
    ref = stats.bootstrap(
        (a, b),
        _mean_difference,
        paired=True,
        vectorized=True,
        method="BCa",
        n_resamples=10_000,
        rng=np.random.default_rng(1),
    ).confidence_interval
    width = ours["ci_high"] - ours["ci_low"]
    assert ours["mean_diff"] == pytest.approx(np.mean(a - b), abs=1e-12)
    assert abs(ours["ci_low"] - ref.low) < TOLERANCE * width
    assert abs(ours["ci_high"] - ref.high) < TOLERANCE * width


def test_ten_targets_agree_with_scipy_resampling_each_target_as_its_own_sample():
    """Stratified: scipy has no strata, but with paired=False it resamples each of several
    samples on its own, keeping its size. Each target's paired differences a - b as one
    sample (resampling pairs = resampling their differences, for a mean difference), and
    the statistic sum over targets of their sums / n, is our stratified bootstrap; we
    compare with scipy's BCa and percentile intervals. Pooling the targets into one sample
    gives a far wider interval, which is what ignoring the design did."""
    rng = np.random.default_rng(2)
    targets = balanced_targets(100)
    gain = EFFECT[[TARGETS.index(t) for t in targets]]
    a = np.clip(0.5 + gain + rng.normal(0, 0.1, 100), 0, 1)
    b = np.clip(0.5 + rng.normal(0, 0.1, 100), 0, 1)
    ours = diff(paired_records(a, b, targets), n_boot=10_000)
    width = ours["ci_high"] - ours["ci_low"]
    d, strata = a - b, np.array(targets)
    samples = [d[strata == t] for t in sorted(set(targets))]

    def stratified_mean(*samples, axis=-1):
        return sum(x.sum(axis=axis) for x in samples) / len(d)

    for method in ("BCa", "percentile"):
        ref = stats.bootstrap(
            samples,
            stratified_mean,
            paired=False,
            vectorized=True,
            method=method,
            n_resamples=10_000,
            rng=np.random.default_rng(3),
        ).confidence_interval
        assert abs(ours["ci_low"] - ref.low) < TOLERANCE * width, method
        assert abs(ours["ci_high"] - ref.high) < TOLERANCE * width, method
    pooled = stats.bootstrap(
        (d,), np.mean, method="BCa", n_resamples=10_000, rng=np.random.default_rng(3)
    ).confidence_interval
    assert pooled.high - pooled.low > 1.3 * width


# --------------------------------------------------------------------------- p-values, Holm


def test_holm_on_a_known_example():
    # sorted: 0.005 x 4 = 0.02, 0.01 x 3 = 0.03, 0.03 x 2 = 0.06, 0.04 x 1 = 0.04 -> 0.06
    np.testing.assert_allclose(holm([0.01, 0.04, 0.03, 0.005]), [0.03, 0.06, 0.06, 0.02])
    np.testing.assert_allclose(holm([0.5, 0.2, 0.5]), [1.0, 0.6, 1.0])  # capped at 1
    np.testing.assert_allclose(holm([0.02]), [0.02])
    assert holm([]).shape == (0,)


def test_holm_is_its_definition():
    """Adjusted p_i = max over the p_j <= p_i (in sorted order) of min(1, (m - rank_j) p_j)."""
    p = np.random.default_rng(0).uniform(0, 0.1, 30) ** 2
    ranked = np.sort(p)
    m = len(p)
    expected = [
        max(min(1.0, (m - j) * ranked[j]) for j in range(int(np.searchsorted(ranked, x)) + 1))
        for x in p
    ]
    np.testing.assert_allclose(holm(p), expected)


def test_bootstrap_p_value():
    boot = np.array([0.0, 2.0])  # standard deviation sqrt(2)
    assert bootstrap_p_value(1.959964 * np.sqrt(2), boot) == pytest.approx(0.05, abs=1e-6)
    assert bootstrap_p_value(0.0, boot) == 1.0
    assert bootstrap_p_value(0.0, np.full(10, 1e-17)) == 1.0  # no spread, no difference
    assert bootstrap_p_value(0.2, np.full(10, 0.2)) == 0.0  # no spread, a difference


def test_p_value_reads_like_the_interval():
    """A clear difference has a tiny p-value and an interval above 0; none has p near 1."""
    rng = np.random.default_rng(4)
    targets = balanced_targets(100)
    a = rng.uniform(0.3, 0.9, 100)
    clear = diff(paired_records(a, np.clip(a - 0.2 + rng.normal(0, 0.1, 100), 0, 1), targets))
    assert clear["ci_low"] > 0
    assert clear["p_value"] < 1e-6
    none = diff(paired_records(a, a, targets))
    assert none["ci_low"] == none["ci_high"] == 0.0
    assert none["p_value"] == 1.0
