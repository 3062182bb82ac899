"""Per-rollout record files: loading, the checks on them, method labels and their order."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from helpers import record as make_record

from robe.evaluation.records import (
    RECORD_COLUMNS,
    STATUSES,
    label_order,
    load_records,
    method_label,
    with_labels,
)
from robe.evaluation.rollouts import write_records
from robe.geometry.body import TARGETS

MAIN = "gnn2d"
#: The records' main planner (the rows planned otherwise are labelled by what differs).
PLANNER = "reference"


def record(method: str, variant: str = "", planner: str = "", **over) -> dict:
    """One record with every column of ``RECORD_COLUMNS``."""
    seed = over.pop("scene_seed", 1000)
    return make_record(
        method=method,
        variant=variant,
        planner=planner,
        scene_seed=seed,
        target=TARGETS[seed % len(TARGETS)],
        predicted_f1=0.5 if method == "robe" else math.nan,
        **over,
    )


def records_of(method: str, variant: str = "", planner: str = "", n: int = 4, **over):
    return [
        record(method, variant, planner, scene_seed=1000 + k, rollout=k, **over) for k in range(n)
    ]


# --------------------------------------------------------------------------- loading


def test_round_trip_of_written_records(tmp_path):
    robe = records_of("robe", MAIN, "reference", n=5)
    robe[1]["status"] = "plan_failed"
    robe[1]["f1"] = 0.0
    robe[2]["status"] = "exploded"
    robe[2]["f1"] = 0.0
    ppo = records_of("ppo", "sim", f1=0.25)
    geo = records_of("geometric", f1=1.0)
    paths = [
        write_records(robe, tmp_path / "robe.parquet"),
        write_records(ppo, tmp_path / "ppo.parquet"),
        write_records(geo, tmp_path / "geometric.parquet"),
    ]
    loaded = load_records(paths)
    assert list(loaded.columns) == list(RECORD_COLUMNS)
    assert len(loaded) == len(robe) + len(ppo) + len(geo)
    expected = pd.DataFrame.from_records(robe + ppo + geo, columns=list(RECORD_COLUMNS))
    # Files are concatenated in the order given, rows in file order.
    assert loaded["method"].tolist() == expected["method"].tolist()
    assert loaded["scene_seed"].tolist() == expected["scene_seed"].tolist()
    assert loaded["status"].tolist() == expected["status"].tolist()
    assert loaded["target"].tolist() == expected["target"].tolist()
    np.testing.assert_allclose(loaded["f1"], expected["f1"])
    np.testing.assert_allclose(loaded["predicted_f1"], expected["predicted_f1"])
    assert loaded["grasp_valid"].all()
    assert set(loaded["status"]) <= set(STATUSES)


def test_the_ceilings_noise_columns_are_kept_where_a_file_has_them(tmp_path):
    ceiling = records_of("ceiling", planner="fscore-warm", n=2)
    for r in ceiling:
        r.update(rule_f1=0.5, f1_noise10mm=0.6, rule_f1_noise10mm=0.4, unknown_column=1.0)
    ceiling[1]["f1_noise10mm"] = None  # every one of its offsets exploded
    paths = [
        write_records(ceiling, tmp_path / "ceiling.parquet"),
        write_records(records_of("geometric", f1=1.0), tmp_path / "geometric.parquet"),
    ]
    loaded = load_records(paths)
    extra = ["rule_f1", "f1_noise10mm", "rule_f1_noise10mm"]
    assert list(loaded.columns) == [*RECORD_COLUMNS, *extra]  # unknown columns are not kept
    ceil = loaded[loaded["method"] == "ceiling"]
    assert ceil["f1_noise10mm"].tolist()[0] == pytest.approx(0.6)
    assert np.isnan(ceil["f1_noise10mm"].tolist()[1])
    assert loaded.loc[loaded["method"] == "geometric", extra].isna().all().all()


def test_single_path_is_accepted(tmp_path):
    path = write_records(records_of("geometric"), tmp_path / "one.parquet")
    assert len(load_records(path)) == 4
    assert len(load_records(str(path))) == 4


def test_no_files_is_an_error():
    with pytest.raises(ValueError, match="no files"):
        load_records([])


def test_baselines_variant_and_planner_are_empty_strings_never_null(tmp_path):
    geo = records_of("geometric", variant=None, planner=None)
    ppo = records_of("ppo", "model", planner=None)
    paths = [
        write_records(geo, tmp_path / "geo.parquet"),
        write_records(ppo, tmp_path / "ppo.parquet"),
    ]
    raw = pd.read_parquet(paths[0])
    assert raw["variant"].isna().all()  # the file does hold nulls
    loaded = load_records(paths)
    for col in ("variant", "planner"):
        assert loaded[col].notna().all()
        assert all(isinstance(v, str) for v in loaded[col])
    assert (loaded.loc[loaded["method"] == "geometric", "variant"] == "").all()
    assert (loaded["planner"] == "").all()
    assert (loaded.loc[loaded["method"] == "ppo", "variant"] == "model").all()


def _one_line(err: pytest.ExceptionInfo) -> str:
    msg = str(err.value)
    assert "\n" not in msg
    return msg


def test_missing_column_names_the_file(tmp_path):
    good = write_records(records_of("geometric"), tmp_path / "good.parquet")
    frame = pd.DataFrame.from_records(records_of("ppo", "sim"), columns=list(RECORD_COLUMNS))
    bad = tmp_path / "bad.parquet"
    frame.drop(columns=["status"]).to_parquet(bad, index=False)
    with pytest.raises(ValueError, match=r"bad\.parquet.*status") as err:
        load_records([good, bad])
    msg = _one_line(err)
    assert "good.parquet" not in msg


def test_unknown_method_names_the_file(tmp_path):
    good = write_records(records_of("geometric"), tmp_path / "good.parquet")
    bad = write_records(records_of("random"), tmp_path / "bad.parquet")
    with pytest.raises(ValueError, match=r"bad\.parquet.*unknown method.*random") as err:
        load_records([good, bad])
    _one_line(err)


def test_unknown_status_names_the_file(tmp_path):
    rows = records_of("geometric")
    rows[2]["status"] = "timeout"
    bad = write_records(rows, tmp_path / "bad.parquet")
    with pytest.raises(ValueError, match=r"bad\.parquet.*unknown status.*timeout") as err:
        load_records(bad)
    _one_line(err)


@pytest.mark.parametrize("f1", [-0.01, 1.01, math.nan])
def test_f1_outside_unit_interval_or_nan_names_the_file(tmp_path, f1):
    good = write_records(records_of("ppo", "sim"), tmp_path / "good.parquet")
    rows = records_of("geometric")
    rows[3]["f1"] = f1
    bad = write_records(rows, tmp_path / "bad.parquet")
    with pytest.raises(ValueError, match=r"bad\.parquet.*f1") as err:
        load_records([good, bad])
    msg = _one_line(err)
    assert "good.parquet" not in msg


def test_f1_bounds_are_allowed(tmp_path):
    rows = records_of("geometric", n=2)
    rows[0]["f1"], rows[1]["f1"] = 0.0, 1.0
    loaded = load_records(write_records(rows, tmp_path / "edge.parquet"))
    assert loaded["f1"].tolist() == [0.0, 1.0]


def test_duplicates_across_files_name_both_files(tmp_path):
    a = write_records(records_of("robe", MAIN, "reference"), tmp_path / "shard-a.parquet")
    b = write_records(records_of("robe", MAIN, "reference")[2:3], tmp_path / "shard-b.parquet")
    with pytest.raises(ValueError, match="share") as err:
        load_records([a, b])
    msg = _one_line(err)
    assert "shard-a.parquet" in msg
    assert "shard-b.parquet" in msg
    assert "1002" in msg  # the duplicated scene seed


def test_same_seed_in_different_cells_is_not_a_duplicate(tmp_path):
    paths = [
        write_records(records_of("robe", MAIN, "reference"), tmp_path / "a.parquet"),
        write_records(records_of("robe", MAIN, "paper"), tmp_path / "b.parquet"),
        write_records(records_of("robe", "gnn3d", "reference"), tmp_path / "c.parquet"),
        write_records(records_of("ppo", "sim"), tmp_path / "d.parquet"),
        write_records(records_of("ppo", "model"), tmp_path / "e.parquet"),
        write_records(records_of("geometric"), tmp_path / "f.parquet"),
        write_records(records_of("geometric", distribution="combo"), tmp_path / "g.parquet"),
    ]
    assert len(load_records(paths)) == 7 * 4


# --------------------------------------------------------------------------- labels


def test_method_label_readings():
    assert method_label("robe", MAIN, "reference", MAIN, PLANNER) == "RoBE"
    assert method_label("robe", MAIN, "", MAIN, PLANNER) == "RoBE"
    assert method_label("robe", MAIN, "paper", MAIN, PLANNER) == "RoBE (paper objective)"
    assert method_label("robe", MAIN, "paper", MAIN, main_planner="paper") == "RoBE"
    assert (
        method_label("robe", MAIN, "reference", MAIN, main_planner="paper")
        == "RoBE (reference objective)"
    )
    assert method_label("robe", "gnn3d", "reference", MAIN, PLANNER) == "RoBE (gnn3d)"
    assert method_label("robe", "gnn3d", "paper", MAIN, PLANNER) == "RoBE (gnn3d, paper objective)"
    assert method_label("ppo", "sim", "", MAIN, PLANNER) == "PPO (sim)"
    assert method_label("ppo", "model", "", MAIN, PLANNER) == "PPO (model)"
    assert method_label("geometric", "", "", MAIN, PLANNER) == "Geometric"


def test_method_label_rejects_bad_input():
    with pytest.raises(ValueError, match="variant"):
        method_label("robe", "", "reference", MAIN, PLANNER)
    with pytest.raises(ValueError, match="unknown method"):
        method_label("random", "", "", MAIN, PLANNER)


def test_with_labels_adds_a_label_per_row(tmp_path):
    rows = [
        *records_of("robe", MAIN, "reference"),
        *records_of("robe", MAIN, "paper"),
        *records_of("ppo", "sim"),
        *records_of("ppo", "model"),
        *records_of("geometric", variant=None, planner=None),
    ]
    df = load_records(write_records(rows, tmp_path / "all.parquet"))
    labelled = with_labels(df, MAIN, PLANNER)
    assert "label" not in df.columns  # a copy
    assert len(labelled) == len(df)
    counts = labelled["label"].value_counts().to_dict()
    assert counts == {
        "RoBE": 4,
        "RoBE (paper objective)": 4,
        "PPO (sim)": 4,
        "PPO (model)": 4,
        "Geometric": 4,
    }
    first = labelled.drop_duplicates("label").set_index("label")
    assert first.loc["RoBE", "planner"] == "reference"
    assert first.loc["RoBE (paper objective)", "planner"] == "paper"
    assert first.loc["Geometric", "variant"] == ""


def test_with_labels_normalises_null_baseline_columns():
    df = pd.DataFrame.from_records(
        [record("geometric", None, None), record("ppo", "sim", None, scene_seed=7)],
        columns=list(RECORD_COLUMNS),
    )
    labelled = with_labels(df, MAIN, PLANNER)
    assert labelled["label"].tolist() == ["Geometric", "PPO (sim)"]
    assert labelled["variant"].tolist() == ["", "sim"]
    assert labelled["planner"].tolist() == ["", ""]


def test_with_labels_needs_the_table_columns():
    df = pd.DataFrame({"method": ["geometric"], "variant": [""]})
    with pytest.raises(ValueError, match="missing columns"):
        with_labels(df, MAIN, PLANNER)


def test_label_order():
    labels = [
        "Geometric",
        "PPO (model)",
        "RoBE (paper objective)",
        "PPO (sim)",
        "RoBE",
        "RoBE (gnn3d)",
    ]
    order = label_order(labels)
    assert order == [
        "RoBE",
        "RoBE (gnn3d)",
        "RoBE (paper objective)",
        "PPO (sim)",
        "PPO (model)",
        "Geometric",
    ]
    assert label_order(reversed(labels)) == order
    assert label_order(["Geometric", "PPO (sim)"]) == ["PPO (sim)", "Geometric"]
    assert label_order(["Geometric", "RoBE"]) == ["RoBE", "Geometric"]
