"""The model ablation: each trained variant's held-out agreement and planned-rollout F1.

One row per model variant: how well its predicted outcomes agree with the simulator on each
held-out distribution (``metrics.json``: mean |predicted - simulated F1|, their correlation,
the mean predicted - simulated F1), and how RoBE plans with it on the evaluated distributions
(F1 of the simulated outcome, the mean predicted - simulated F1 of the planned actions, and
the paired differences to the baseline variant and, where its records are given, to the
geometric baseline on the same scenes, with bootstrap 95% intervals).
``experiments/ablation/ablation.yaml`` runs it:
``snakemake results/ablation/ablation.md --configfile experiments/ablation/ablation.yaml``.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import numpy as np
import pandas as pd

from robe.evaluation.bootstrap import paired_differences
from robe.evaluation.formats import to_csv, to_markdown
from robe.evaluation.records import DISTRIBUTION_NAMES, distribution_order, with_labels
from robe.files import write_text

#: metrics.json sections and their column names: the training distribution's test split,
#: then each held-out distribution (all its samples).
AGREEMENT = ("test", "body", "pose", "blanket", "combo")


def ablation_long(
    metrics: dict[str, dict],
    records: pd.DataFrame,
    baseline: str,
    n_boot: int = 2000,
    seed: int = 0,
    planner: str | None = None,
) -> pd.DataFrame:
    """Tidy ablation: one row per (variant, measure, distribution) with ``value`` and, for
    the paired differences, ``ci_low`` / ``ci_high``. Every variant is compared under one
    planner (``planner``; default the first in the records): the main variant's other
    readings are not ablation rows."""
    rows = []
    for variant, m in metrics.items():
        for section in AGREEMENT:
            if section not in m:
                continue
            for key, name in (
                ("f1_abs_error", "agreement_abs"),
                ("f1_corr", "agreement_corr"),
                ("f1_bias", "agreement_bias"),
            ):
                rows.append(
                    {
                        "variant": variant,
                        "measure": name,
                        "distribution": section,
                        "value": m[section].get(key, math.nan),
                    }
                )
    robe = records[records["method"] == "robe"]
    if planner is None:
        planner = robe["planner"].iloc[0] if len(robe) else ""
    robe = robe[robe["planner"] == planner]
    geometric = records[records["method"] == "geometric"]
    labelled = with_labels(pd.concat([robe, geometric], ignore_index=True), baseline, planner)
    for (variant, dist), cell in robe.groupby(["variant", "distribution"], sort=True):
        f1 = np.sort(cell["f1"].to_numpy(float))
        pred = cell["predicted_f1"].to_numpy(float)
        ok = np.isfinite(pred)
        bias = (
            float(np.sort(pred[ok] - cell["f1"].to_numpy(float)[ok]).mean())
            if ok.any()
            else math.nan
        )
        rows += [
            {
                "variant": variant,
                "measure": "planned_f1",
                "distribution": dist,
                "value": float(f1.mean()),
                "std": float(f1.std(ddof=1)) if len(f1) > 1 else math.nan,
                "n": len(f1),
            },
            {"variant": variant, "measure": "planned_bias", "distribution": dist, "value": bias},
        ]
    labels = dict(zip(labelled["variant"], labelled["label"], strict=True))
    variants = sorted(set(robe["variant"]))
    against = [
        ("planned_f1_minus_baseline", v, labels[baseline]) for v in variants if v != baseline
    ]
    if len(geometric):  # does the model make RoBE beat the rule? (same scenes, paired)
        against += [("planned_f1_minus_geometric", v, "Geometric") for v in variants]
    for measure, variant, other in against:
        diff = paired_differences(labelled, labels[variant], other, n_boot, seed)
        rows += [
            {
                "variant": variant,
                "measure": measure,
                "distribution": r.distribution,
                "value": r.mean_diff,
                "ci_low": r.ci_low,
                "ci_high": r.ci_high,
                "n": r.n,
            }
            for r in diff.itertuples(index=False)
        ]
    cols = ["variant", "measure", "distribution", "value", "std", "n", "ci_low", "ci_high"]
    return pd.DataFrame(rows).reindex(columns=cols)


def _display(long: pd.DataFrame, variants: list[str], baseline: str):
    get = {(r.variant, r.measure, r.distribution): r for r in long.itertuples(index=False)}
    planned = set(long.loc[long["measure"] == "planned_f1", "distribution"])
    paired_geo = set(long.loc[long["measure"] == "planned_f1_minus_geometric", "distribution"])
    dists = [d for d in distribution_order(planned) if d in planned]  # the evaluated ones
    header = ["Variant"]
    header += [
        f"{s}: |pred - sim| / corr / bias" for s in AGREEMENT if s in set(long["distribution"])
    ]
    header += [f"{DISTRIBUTION_NAMES.get(d, d)}: planned F1 (bias)" for d in dists]
    header += [f"{DISTRIBUTION_NAMES.get(d, d)}: minus {baseline}" for d in dists]
    geo = [d for d in dists if d in paired_geo]
    header += [f"{DISTRIBUTION_NAMES.get(d, d)}: minus geometric" for d in geo]
    rows = []

    def val(v, m, d):
        r = get.get((v, m, d))
        return math.nan if r is None else r.value

    for v in variants:
        row = [v]
        for s in AGREEMENT:
            if s in set(long["distribution"]):
                row.append(
                    "—"  # not measured (a model read from a file has no test split here)
                    if math.isnan(val(v, "agreement_abs", s))
                    else f"{val(v, 'agreement_abs', s):.3f} / {val(v, 'agreement_corr', s):.3f}"
                    f" / {val(v, 'agreement_bias', s):+.3f}"
                )
        for d in dists:
            r = get.get((v, "planned_f1", d))
            row.append(
                "—"
                if r is None
                else f"{r.value:.2f} ± {r.std:.2f} (n={int(r.n)}; {val(v, 'planned_bias', d):+.2f})"
            )
        for measure, ds in (
            ("planned_f1_minus_baseline", dists),
            ("planned_f1_minus_geometric", geo),
        ):
            for d in ds:
                r = get.get((v, measure, d))
                row.append(
                    "—" if r is None else f"{r.value:+.3f} [{r.ci_low:+.3f}, {r.ci_high:+.3f}]"
                )
        rows.append(row)
    return header, rows


def write_ablation(
    metrics_paths: list[str | os.PathLike],
    record_paths: list[str | os.PathLike],
    baseline: str,
    out_md: str | os.PathLike,
    out_csv: str | os.PathLike,
    seed: int = 0,
    planner: str | None = None,
) -> pd.DataFrame:
    """Read the variants' metrics.json (results/models/{variant}/metrics.json) and RoBE's
    evaluation records; write the ablation as Markdown and a tidy CSV."""
    from robe.evaluation.records import load_records

    metrics = {Path(p).parent.name: json.loads(Path(p).read_text()) for p in metrics_paths}
    records = load_records(record_paths)
    long = ablation_long(metrics, records, baseline, seed=seed, planner=planner)
    header, rows = _display(long, list(metrics), baseline)
    note = (
        "Model ablation. Agreement on held-out data (test = the training distribution's "
        "test split): mean |predicted - simulated F1| / correlation / mean predicted - "
        "simulated F1, over every sample x target. Planned F1: RoBE's simulated F1 "
        "(mean ± std, n rollouts; in brackets the mean predicted - simulated F1 of the "
        "planned actions); the paired differences to the baseline and to the geometric "
        "baseline (where evaluated) on the same scenes with bootstrap 95% intervals."
    )
    write_text(out_md, note + "\n\n" + to_markdown(header, rows))
    write_text(out_csv, to_csv(long))
    return long
