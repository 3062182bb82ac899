"""The model ablation's table: agreement from metrics.json, planned F1 and its bias from the
records, and the paired difference to the baseline variant on the same scenes."""

from __future__ import annotations

import json

import pandas as pd
import pytest
from helpers import record

from robe.evaluation.ablation import ablation_long, write_ablation

DISTS = ("blanket", "combo")


def _records(shift: float) -> pd.DataFrame:
    rows = []
    for variant, extra in (("base", 0.0), ("other", shift)):
        for dist in DISTS:
            for k in range(4):
                f1 = 0.4 + 0.1 * k + extra
                rows.append(
                    record(
                        method="robe",
                        variant=variant,
                        planner="reference",
                        distribution=dist,
                        rollout=k,
                        scene_seed=100 + k,
                        f1=f1,
                        predicted_f1=f1 + 0.2,  # the model promises 0.2 more than it gets
                    )
                )
    return pd.DataFrame(rows)


def _metrics(err: float) -> dict:
    section = {"f1_abs_error": err, "f1_corr": 0.9, "f1_bias": 0.01}
    return {"test": section, "body": section, "blanket": {**section, "f1_abs_error": 2 * err}}


def _metrics_files(tmp_path) -> list:
    paths = []
    for variant, err in (("base", 0.04), ("other", 0.05)):
        path = tmp_path / variant / "metrics.json"
        path.parent.mkdir()
        path.write_text(json.dumps(_metrics(err)))
        paths.append(path)
    return paths


def test_planned_f1_bias_and_paired_difference():
    long = ablation_long({"base": _metrics(0.04), "other": _metrics(0.05)}, _records(0.1), "base")
    get = long.set_index(["variant", "measure", "distribution"])["value"]
    assert get["base", "planned_f1", "blanket"] == pytest.approx(0.55)
    assert get["other", "planned_f1", "combo"] == pytest.approx(0.65)
    assert get["base", "planned_bias", "combo"] == pytest.approx(0.2)
    assert get["other", "planned_f1_minus_baseline", "blanket"] == pytest.approx(0.1)
    assert get["other", "agreement_abs", "blanket"] == pytest.approx(0.1)
    assert ("base", "planned_f1_minus_baseline", "blanket") not in get.index


def test_table_shows_only_the_evaluated_distributions(tmp_path):
    metrics = _metrics_files(tmp_path)
    records = tmp_path / "records.parquet"
    _records(0.1).to_parquet(records)
    write_ablation(metrics, [records], "base", tmp_path / "a.md", tmp_path / "a.csv")
    md = (tmp_path / "a.md").read_text()
    header = next(line for line in md.splitlines() if line.startswith("| Variant"))
    assert "Blanket Dist.: planned F1" in header
    assert "Combo. Dist.: planned F1" in header
    assert "Pose Dist.: planned F1" not in header
    assert "Body Dist.: planned F1" not in header
    assert "0.55 ± 0.13 (n=4; +0.20)" in md
    assert "+0.100 [+0.100, +0.100]" in md
    assert len(pd.read_csv(tmp_path / "a.csv")) > 0


def test_every_variant_is_paired_against_geometric_when_its_records_are_given(tmp_path):
    records = _records(0.1)
    geo = records[records["variant"] == "base"].assign(method="geometric", variant="", planner="")
    geo["f1"] = geo["f1"] - 0.05
    both = pd.concat([records, geo], ignore_index=True)
    long = ablation_long({"base": _metrics(0.04), "other": _metrics(0.05)}, both, "base")
    get = long.set_index(["variant", "measure", "distribution"])["value"]
    assert get["base", "planned_f1_minus_geometric", "combo"] == pytest.approx(0.05)
    assert get["other", "planned_f1_minus_geometric", "blanket"] == pytest.approx(0.15)
    assert get["base", "planned_f1", "combo"] == pytest.approx(0.55)  # geometric is no variant

    metrics = _metrics_files(tmp_path)
    path = tmp_path / "records.parquet"
    both.to_parquet(path)
    write_ablation(metrics, [path], "base", tmp_path / "a.md", tmp_path / "a.csv")
    header = next(
        line for line in (tmp_path / "a.md").read_text().splitlines() if line.startswith("| Var")
    )
    assert "Combo. Dist.: minus geometric" in header
