"""Tables I and II, paired differences and the writers, on a small synthetic record set."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from helpers import record

from robe.evaluation import records as rec
from robe.evaluation import tables
from robe.evaluation.bootstrap import all_paired_differences, holm, paired_differences
from robe.evaluation.figures import figure_f1_by_method
from robe.evaluation.formats import to_markdown
from robe.evaluation.records import RECORD_COLUMNS, load_records, method_label, with_labels
from robe.evaluation.tables import (
    PAPER_TABLE1,
    PAPER_TABLE2,
    table1,
    table1_long,
    table2,
    table2_long,
    write_tables,
)
from robe.geometry.body import TARGETS
from robe.sim.distributions import DISTRIBUTIONS

MAIN = "gnn2d"
#: The records' main planner (the rows planned otherwise are labelled by what differs).
PLANNER = "reference"
DISTS = ("training", "combo")
N_SEEDS = 20
METHODS = (("robe", MAIN), ("robe", "gnn3d"), ("ppo", "sim"), ("geometric", ""))


def make_records(seed: int = 0) -> pd.DataFrame:
    """2 distributions x 4 methods x 20 paired seeds, every column of a record file.

    F1s are drawn at random, with RoBE higher than PPO by construction (known offsets)."""
    rng = np.random.default_rng(seed)
    offset = {MAIN: 0.3, "gnn3d": 0.2, "sim": 0.0, "geometric": 0.1}
    rows = []
    for dist in DISTS:
        for s in range(N_SEEDS):
            scene_seed = 1000 + s
            target = TARGETS[s % len(TARGETS)]
            for shard_method, (method, variant) in enumerate(METHODS):
                f1 = float(np.clip(rng.uniform(0.0, 0.6) + offset[variant or method], 0.0, 1.0))
                rows.append(
                    record(
                        method=method,
                        variant=variant,
                        planner="reference" if method == "robe" else "",
                        distribution=dist,
                        shard=shard_method,
                        rollout=s,
                        scene_seed=scene_seed,
                        target=target,
                        f1=f1,
                        f1_paper=f1 / 2,
                        objective=-f1,
                        predicted_f1=f1 if method == "robe" else math.nan,
                        f1_step1=f1,
                    )
                )
    return pd.DataFrame(rows, columns=list(RECORD_COLUMNS))


@pytest.fixture(scope="module")
def records() -> pd.DataFrame:
    return make_records()


def write_shards(df: pd.DataFrame, folder) -> list:
    paths = []
    for (method, variant, dist), part in df.groupby(["method", "variant", "distribution"]):
        path = folder / f"{method}-{variant or 'base'}-{dist}-0.parquet"
        part.to_parquet(path, index=False)
        paths.append(path)
    return paths


# --------------------------------------------------------------------------- loading, labels


def test_load_records_round_trip(tmp_path, records):
    paths = write_shards(records, tmp_path)
    loaded = load_records(paths)
    assert list(loaded.columns) == list(RECORD_COLUMNS)
    assert len(loaded) == len(records)
    key = ["method", "variant", "distribution", "scene_seed"]
    a = loaded.sort_values(key).reset_index(drop=True)
    b = records.sort_values(key).reset_index(drop=True)
    np.testing.assert_allclose(a["f1"], b["f1"])
    assert (a["variant"] == b["variant"]).all()


def test_load_records_missing_column_names_file(tmp_path, records):
    good, bad = tmp_path / "good.parquet", tmp_path / "bad.parquet"
    records.to_parquet(good, index=False)
    records.drop(columns=["f1", "scene_seed"]).to_parquet(bad, index=False)
    with pytest.raises(ValueError, match=r"bad\.parquet.*f1"):
        load_records([good, bad])


def test_load_records_rejects_duplicates_and_bad_f1(tmp_path, records):
    path = tmp_path / "all.parquet"
    records.to_parquet(path, index=False)
    with pytest.raises(ValueError, match="share"):
        load_records([path, path])
    broken = records.copy()
    broken.loc[0, "f1"] = math.nan
    broken.to_parquet(tmp_path / "nan.parquet", index=False)
    with pytest.raises(ValueError, match=r"nan\.parquet"):
        load_records(tmp_path / "nan.parquet")
    with pytest.raises(ValueError, match="no files"):
        load_records([])


def test_method_label():
    assert method_label("robe", MAIN, "reference", MAIN, PLANNER) == "RoBE"
    assert method_label("robe", "gnn3d", "reference", MAIN, PLANNER) == "RoBE (gnn3d)"
    assert method_label("robe", MAIN, "paper", MAIN, PLANNER) == "RoBE (paper objective)"
    assert method_label("robe", "gnn3d", "paper", MAIN, PLANNER) == "RoBE (gnn3d, paper objective)"
    assert method_label("ppo", "sim", "", MAIN, PLANNER) == "PPO (sim)"
    assert method_label("ppo", "model", "", MAIN, PLANNER) == "PPO (model)"
    assert method_label("geometric", "", "", MAIN, PLANNER) == "Geometric"
    with pytest.raises(ValueError, match="unknown method"):
        method_label("oracle", "", "", MAIN, PLANNER)


def test_paper_constants_match_spec():
    assert DISTRIBUTIONS == ("training", "body", "pose", "blanket", "combo")
    assert PAPER_TABLE1["training"]["RoBE"] == (0.77, 0.23)
    assert PAPER_TABLE1["combo"]["PPO"] == (0.33, 0.38)
    assert PAPER_TABLE1["pose"]["Geometric"] == (0.39, 0.26)
    means = {t: m for t, (m, _) in PAPER_TABLE2.items()}
    assert means == {
        "right_arm": 0.50,
        "right_lower_leg": 0.57,
        "upper_body": 0.87,
        "right_leg": 0.52,
        "both_lower_legs": 0.77,
        "lower_body": 0.84,
        "entire_body": 0.96,
    }
    assert tables.PAPER_TABLE2_OVERALL[0] == 0.65
    assert set(tables.TABLE2_ROWS) == {*TARGETS, "overall"}


# --------------------------------------------------------------------------- tables


def test_table1_matches_pandas(records):
    long = table1_long(records, MAIN, PLANNER)
    labelled = with_labels(records, MAIN, PLANNER)
    expected = labelled.groupby(["distribution", "label"])["f1"].agg(["mean", "std", "count"])
    have = long[long["n"] > 0].set_index(["distribution", "label"])
    assert len(have) == len(expected) == len(DISTS) * len(METHODS)
    for key, row in expected.iterrows():
        assert have.loc[key, "mean"] == pytest.approx(row["mean"], abs=1e-12)
        assert have.loc[key, "std"] == pytest.approx(row["std"], abs=1e-12)
        assert have.loc[key, "n"] == row["count"] == N_SEEDS
    assert have.loc[("training", "PPO (sim)"), "paper_mean"] == 0.25
    # every paper distribution is a row, in the paper's order; missing cells are empty
    assert list(dict.fromkeys(long["distribution"])) == list(DISTRIBUTIONS)
    assert (long.loc[long["distribution"] == "body", "n"] == 0).all()

    wide = table1(records, MAIN, PLANNER)
    assert list(wide.index) == list(DISTRIBUTIONS)
    assert list(wide.columns) == [
        "RoBE",
        "RoBE (paper's table)",
        "RoBE (gnn3d)",
        "PPO (sim)",
        "PPO (paper's table)",
        "Geometric",
        "Geometric (paper's table)",
    ]
    m, s = expected.loc[("combo", "RoBE"), ["mean", "std"]]
    assert wide.loc["combo", "RoBE"] == f"{m:.2f} ± {s:.2f} (n={N_SEEDS})"
    assert wide.loc["combo", "RoBE (paper's table)"] == "0.65 ± 0.30"
    assert wide.loc["body", "PPO (sim)"] == "—"


def test_table2_per_target(records):
    long = table2_long(records, MAIN, main_planner=PLANNER).set_index("target")
    robe = records[(records["variant"] == MAIN) & (records["distribution"] == "combo")]
    for target, f1 in robe.groupby("target")["f1"]:
        assert long.loc[target, "mean"] == pytest.approx(f1.mean(), abs=1e-12)
        assert long.loc[target, "n"] == len(f1)
    assert long.loc["overall", "mean"] == pytest.approx(robe["f1"].mean(), abs=1e-12)
    assert long.loc["overall", "n"] == N_SEEDS
    assert long.loc["upper_body", "paper_mean"] == 0.87
    assert math.isnan(long.loc["left_arm", "paper_mean"])
    wide = table2(records, MAIN, main_planner=PLANNER)
    assert list(wide.columns) == ["RoBE", "RoBE (paper's table)"]
    assert wide.index[-1] == "overall"
    assert wide.loc["entire_body", "RoBE (paper's table)"] == "0.96 ± 0.09"
    assert wide.loc["left_leg", "RoBE (paper's table)"] == "—"


def test_table_functions_require_columns(records):
    for fn in (table1, table2, table1_long, all_paired_differences):
        with pytest.raises(ValueError, match="missing columns f1"):
            fn(records.drop(columns="f1"), MAIN, main_planner=PLANNER)


# --------------------------------------------------------------------------- differences


def test_paired_differences_mean_and_interval(records):
    labelled = with_labels(records, MAIN, PLANNER)
    diffs = paired_differences(labelled, "RoBE", "PPO (sim)", n_boot=500, seed=3)
    assert list(diffs["distribution"]) == list(DISTS)
    for row in diffs.itertuples():
        a = records[(records["variant"] == MAIN) & (records["distribution"] == row.distribution)]
        b = records[(records["method"] == "ppo") & (records["distribution"] == row.distribution)]
        pairs = a.merge(b, on=["distribution", "scene_seed"])
        expected = (pairs["f1_x"] - pairs["f1_y"]).mean()
        assert row.n == N_SEEDS
        assert row.mean_diff == pytest.approx(expected, abs=1e-12)
        assert row.ci_low <= row.mean_diff <= row.ci_high
        assert row.ci_low > 0.0  # RoBE is 0.3 better by construction
    again = paired_differences(labelled, "RoBE", "PPO (sim)", n_boot=500, seed=3)
    pd.testing.assert_frame_equal(diffs, again)
    other = paired_differences(labelled, "RoBE", "PPO (sim)", n_boot=500, seed=4)
    assert not np.array_equal(other["ci_low"], diffs["ci_low"])
    np.testing.assert_array_equal(other["mean_diff"], diffs["mean_diff"])
    # main_variant instead of a label column gives the same
    same = paired_differences(
        records, "RoBE", "PPO (sim)", n_boot=500, seed=3, main_variant=MAIN, main_planner=PLANNER
    )
    pd.testing.assert_frame_equal(diffs, same)


def test_paired_differences_excludes_unpaired(records):
    # Drop PPO's first 5 combo seeds and add RoBE rows for seeds PPO never ran.
    ppo_gone = (records["method"] == "ppo") & (records["distribution"] == "combo")
    ppo_gone &= records["scene_seed"] < 1005
    extra = records[(records["variant"] == MAIN) & (records["distribution"] == "combo")].copy()
    extra["scene_seed"] += 5000
    extra["f1"] = 0.0
    df = pd.concat([records[~ppo_gone], extra], ignore_index=True)
    diffs = paired_differences(
        df, "RoBE", "PPO (sim)", n_boot=200, main_variant=MAIN, main_planner=PLANNER
    )
    combo = diffs.set_index("distribution").loc["combo"]
    assert combo["n"] == N_SEEDS - 5
    a = records[(records["variant"] == MAIN) & (records["distribution"] == "combo")]
    b = records[(records["method"] == "ppo") & (records["distribution"] == "combo")]
    a, b = a[a["scene_seed"] >= 1005], b[b["scene_seed"] >= 1005]
    expected = a["f1"].mean() - b["f1"].mean()  # same seeds on both sides
    assert combo["mean_diff"] == pytest.approx(expected, abs=1e-12)
    assert combo["mean_a"] == pytest.approx(a["f1"].mean(), abs=1e-12)


def test_paired_differences_errors(records):
    with pytest.raises(ValueError, match="label"):
        paired_differences(records, "RoBE", "PPO (sim)")
    with pytest.raises(ValueError, match="no records labelled 'Oracle'"):
        paired_differences(records, "RoBE", "Oracle", main_variant=MAIN, main_planner=PLANNER)
    clash = records.copy()
    ppo = clash["method"] == "ppo"
    clash.loc[ppo, "target"] = clash.loc[ppo, "target"].map(
        lambda t: "entire_body" if t != "entire_body" else "right_arm"
    )
    with pytest.raises(ValueError, match="not paired"):
        paired_differences(clash, "RoBE", "PPO (sim)", main_variant=MAIN, main_planner=PLANNER)


def test_all_paired_differences(records):
    diffs = all_paired_differences(records, MAIN, n_boot=100, main_planner=PLANNER)
    pairs = list(dict.fromkeys(zip(diffs["a"], diffs["b"], strict=True)))
    assert pairs == [
        ("RoBE", "PPO (sim)"),
        ("RoBE", "Geometric"),
        ("RoBE", "RoBE (gnn3d)"),
        ("RoBE (gnn3d)", "Geometric"),  # another variant is judged against the rule too
        ("Geometric", "PPO (sim)"),
    ]
    assert (diffs["n"] == N_SEEDS).all()


def test_all_paired_differences_holm_adjusts_over_every_row(records):
    diffs = all_paired_differences(records, MAIN, n_boot=100, main_planner=PLANNER)
    assert list(diffs.columns[-2:]) == ["p_value", "p_holm"]
    np.testing.assert_allclose(diffs["p_holm"], holm(diffs["p_value"]))
    assert (diffs["p_holm"] >= diffs["p_value"]).all()
    robe_ppo = diffs[(diffs["a"] == "RoBE") & (diffs["b"] == "PPO (sim)")]
    robe_ppo = robe_ppo.set_index("distribution")
    # RoBE is 0.3 better by construction; the training draws keep most of it (+0.28).
    assert robe_ppo.loc["training", "p_holm"] < 0.05
    assert robe_ppo.loc["combo", "p_holm"] > robe_ppo.loc["combo", "p_value"]


def test_other_readings_of_the_main_model_meet_the_baselines_too(records):
    paper = records[(records["method"] == "robe") & (records["variant"] == MAIN)].copy()
    paper["planner"] = "paper"
    diffs = all_paired_differences(
        pd.concat([records, paper]), MAIN, n_boot=100, main_planner=PLANNER
    )
    pairs = list(dict.fromkeys(zip(diffs["a"], diffs["b"], strict=True)))
    assert pairs == [
        ("RoBE", "PPO (sim)"),
        ("RoBE", "Geometric"),
        ("RoBE", "RoBE (gnn3d)"),
        ("RoBE", "RoBE (paper objective)"),
        ("RoBE (paper objective)", "PPO (sim)"),
        ("RoBE (paper objective)", "Geometric"),
        ("RoBE (gnn3d)", "Geometric"),
        ("Geometric", "PPO (sim)"),
    ]
    same = diffs[(diffs["a"] == "RoBE (paper objective)") & (diffs["b"] == "Geometric")]
    main = diffs[(diffs["a"] == "RoBE") & (diffs["b"] == "Geometric")]
    assert same["mean_diff"].tolist() == pytest.approx(main["mean_diff"].tolist())


def test_the_multi_step_row_is_given_as_its_gain_over_single_step_robe(records):
    multi = records[(records["method"] == "robe") & (records["variant"] == MAIN)].copy()
    multi["method"] = "robe_multi"
    multi["f1"] = np.clip(multi["f1"] + 0.1, 0.0, 1.0)
    diffs = all_paired_differences(
        pd.concat([records, multi]), MAIN, n_boot=100, main_planner=PLANNER
    )
    pairs = list(dict.fromkeys(zip(diffs["a"], diffs["b"], strict=True)))
    assert ("RoBE multi-step", "RoBE") in pairs
    assert ("RoBE", "RoBE multi-step") not in pairs
    gain = diffs[(diffs["a"] == "RoBE multi-step") & (diffs["b"] == "RoBE")]
    assert (gain["mean_diff"] > 0).all()
    assert (gain["n"] == N_SEEDS).all()
    assert ("RoBE multi-step", "Geometric") in pairs


def test_a_risk_averse_ensemble_row_is_set_against_the_same_ensemble_planned_with_the_mean(records):
    mean = records[(records["method"] == "robe") & (records["variant"] == "gnn3d")].copy()
    mean["variant"] = "gnn2d_ens"
    risky = mean.assign(planner="reference-risk1", f1=np.clip(mean["f1"] - 0.1, 0.0, 1.0))
    diffs = all_paired_differences(
        pd.concat([records, mean, risky]), MAIN, n_boot=100, main_planner=PLANNER
    )
    pair = ("RoBE (gnn2d_ens, mean - 1 x spread)", "RoBE (gnn2d_ens)")
    assert pair in set(zip(diffs["a"], diffs["b"], strict=True))
    gain = diffs[(diffs["a"] == pair[0]) & (diffs["b"] == pair[1])]
    assert (gain["mean_diff"] < 0).all()
    assert (gain["n"] == N_SEEDS).all()


def test_another_models_other_planner_is_set_against_the_same_model_under_the_main_one(records):
    base = records[(records["method"] == "robe") & (records["variant"] == "gnn3d")]
    short = base.assign(planner="reference-iterations6", f1=np.clip(base["f1"] - 0.1, 0, 1))
    diffs = all_paired_differences(
        pd.concat([records, short]), MAIN, n_boot=100, main_planner=PLANNER
    )
    pairs = list(dict.fromkeys(zip(diffs["a"], diffs["b"], strict=True)))
    pair = ("RoBE (gnn3d, iterations 6)", "RoBE (gnn3d)")
    assert pair in pairs
    gain = diffs[(diffs["a"] == pair[0]) & (diffs["b"] == pair[1])]
    assert (gain["mean_diff"] < 0).all()
    assert (gain["n"] == N_SEEDS).all()


def test_grasp_figures_count_the_actions_executed_and_nothing_else(tmp_path):
    """A failed plan made no grasp (it used to count as a missed one); a closed loop's every
    action counts once."""
    from robe.evaluation.rollouts import write_records

    nan = math.nan
    failed = {"f1": 0.0, "steps": 0, "grasp_valid": nan, "grasp_valid_step1": nan}
    multi = {"method": "robe_multi", "variant": MAIN, "planner": "reference"}
    rows = [
        record(scene_seed=1, grasp_valid=True, grasp_valid_step1=True),
        record(scene_seed=2, grasp_valid=False, grasp_valid_step1=False),
        record(scene_seed=3, status="plan_failed", **failed),
        record(
            scene_seed=1,
            **multi,
            steps=3,
            grasp_valid=1.0,
            grasp_valid_step1=1.0,
            grasp_valid_step2=0.0,
            grasp_valid_step3=1.0,
        ),
        record(scene_seed=2, **multi, status="plan_failed", **failed),
        record(scene_seed=3, **multi, status="exploded", **failed),
    ]
    df = load_records(write_records(rows, tmp_path / "r.parquet"))
    assert df["grasp_valid"].dtype == float
    long = table1_long(df, MAIN, PLANNER).set_index(["distribution", "label"])
    geo, loop = long.loc[("training", "Geometric")], long.loc[("training", "RoBE multi-step")]
    assert (geo["grasps"], geo["grasp_valid"]) == (2, 0.5)
    assert (loop["grasps"], loop["grasp_valid"]) == (3, pytest.approx(2 / 3))
    assert (geo["plan_failed"], loop["plan_failed"], loop["exploded"]) == (1, 1, 1)
    header, md_rows = tables._diagnostics_display(long.reset_index())
    cells = {r[1]: dict(zip(header, r, strict=True)) for r in md_rows}
    column = "Grasp on cloth (of actions executed)"
    assert (cells["Geometric"][column], cells["RoBE multi-step"][column]) == ("50%", "67%")


# --------------------------------------------------------------------------- writers, figure


def test_write_tables_deterministic(tmp_path, records):
    first = write_tables(records, MAIN, tmp_path / "a", n_boot=200, main_planner=PLANNER)
    second = write_tables(
        records.sample(frac=1.0, random_state=1),
        MAIN,
        tmp_path / "b",
        n_boot=200,
        main_planner=PLANNER,
    )
    names = {
        "table1.csv",
        "table1.md",
        "table1.tex",
        "table2.csv",
        "table2.md",
        "table2.tex",
        "differences.csv",
        "differences.md",
    }
    assert names <= set(first)
    assert set(first) == set(second)
    for name, path in first.items():
        assert path.is_file()
        assert path.read_bytes() == second[name].read_bytes(), name
    assert not list((tmp_path / "a").glob(".*tmp"))  # no temporary files left behind

    md1 = first["table1.md"].read_text(encoding="utf-8")
    for dist, cells in PAPER_TABLE1.items():
        assert rec.DISTRIBUTION_NAMES[dist] in md1
        for mean, std in cells.values():
            assert f"{mean:.2f} ± {std:.2f}" in md1
    md2 = first["table2.md"].read_text(encoding="utf-8")
    for mean, std in PAPER_TABLE2.values():
        assert f"{mean:.2f} ± {std:.2f}" in md2
    assert "Overall" in md2
    tex = first["table1.tex"].read_text(encoding="utf-8")
    assert r"\toprule" in tex
    assert r"$0.77 \pm 0.23$" in tex
    assert "RoBE (gnn3d)" in tex
    back = pd.read_csv(first["table1.csv"])
    assert {"distribution", "label", "n", "mean", "std", "paper_mean"} <= set(back.columns)
    diffs = pd.read_csv(first["differences.csv"])
    # RoBE - three rows, the other variant - Geometric, Geometric - PPO
    assert len(diffs) == 5 * len(DISTS)
    assert {"p_value", "p_holm"} <= set(diffs.columns)


def test_differences_say_how_many_intervals_they_show(tmp_path, records):
    """The Markdown heading and the LaTeX comment state the number of intervals (rows) and
    that the p (Holm) column adjusts over all of them."""
    one_dist = records[records["distribution"] == "combo"]
    for df, m, comparisons in ((records, 10, 5), (one_dist, 5, 5)):
        out = write_tables(df, MAIN, tmp_path / str(m), n_boot=50, main_planner=PLANNER)
        assert len(pd.read_csv(out["differences.csv"])) == m
        md = out["differences.md"].read_text(encoding="utf-8")
        heading = md.splitlines()[0]
        assert f"{m} intervals ({comparisons} comparisons" in heading
        assert f"Holm-Bonferroni adjusted over all {m} rows" in heading
        assert md.splitlines()[2].rstrip().endswith("p (Holm) |")
        assert len([x for x in md.splitlines() if x.startswith("| RoBE")]) == 4 * m // 5
        tex = out["differences.tex"].read_text(encoding="utf-8")
        assert "% Paired F1" in tex
        assert f"{m} intervals" in tex.splitlines()[0]


def test_write_tables_overwrites_atomically(tmp_path, records):
    out = tmp_path / "t"
    write_tables(records, MAIN, out, n_boot=50, main_planner=PLANNER)
    (out / "table1.md").write_text("stale")
    write_tables(records, MAIN, out, n_boot=50, main_planner=PLANNER)
    assert (out / "table1.md").read_text(encoding="utf-8").startswith("Table I")


def test_latex_escapes_variant_names(tmp_path, records):
    df = records.copy()
    df.loc[df["variant"] == "gnn3d", "variant"] = "gnn_3d&x"
    tex = write_tables(df, MAIN, tmp_path, n_boot=20, main_planner=PLANNER)["table1.tex"].read_text(
        encoding="utf-8"
    )
    assert r"RoBE (gnn\_3d\&x)" in tex
    md = (tmp_path / "table1.md").read_text(encoding="utf-8")
    assert "RoBE (gnn_3d&x)" in md


def test_markdown_writer_escapes_pipes():
    md = to_markdown(["a", "b"], [["x|y", "1"]])
    assert md.splitlines()[2] == r"| x\|y |   1 |"


def test_figure_f1_by_method(tmp_path, records):
    path = figure_f1_by_method(records, MAIN, tmp_path / "f1.png", PLANNER)
    assert path.is_file()
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert path.stat().st_mode & 0o044 == 0o044  # readable by others, not mkstemp's 0600
    again = figure_f1_by_method(records, MAIN, tmp_path / "f1b.png", PLANNER)
    assert again.read_bytes() == path.read_bytes()


def test_distribution_shift_is_the_unpaired_difference_to_training(records):
    from robe.evaluation.bootstrap import distribution_shift

    df = records.copy()
    # combo 0.2 lower for every row: a drop off the training distribution
    df.loc[df["distribution"] == "combo", "f1"] = (
        df.loc[df["distribution"] == "combo", "f1"] - 0.2
    ).clip(lower=0.0)
    shift = distribution_shift(df, MAIN, n_boot=400, main_planner=PLANNER)
    labelled = with_labels(df, MAIN, PLANNER)
    assert len(shift) == labelled["label"].nunique()  # one other distribution per row
    for row in shift.itertuples(index=False):
        cells = labelled[labelled["label"] == row.label]
        want = cells.loc[cells["distribution"] == "combo", "f1"].mean()
        want -= cells.loc[cells["distribution"] == "training", "f1"].mean()
        assert (row.a, row.b, row.n) == ("combo", "training", N_SEEDS)
        assert row.mean_diff == pytest.approx(want, abs=1e-12)
        assert row.ci_low < row.mean_diff < row.ci_high
    assert (shift["p_holm"] >= shift["p_value"]).all()
    assert (shift["mean_diff"] < -0.1).all()
    again = distribution_shift(df, MAIN, n_boot=400, main_planner=PLANNER)
    pd.testing.assert_frame_equal(shift, again)


def test_write_tables_writes_the_shift_table(tmp_path, records):
    out = write_tables(records, MAIN, tmp_path, n_boot=50, main_planner=PLANNER)
    text = out["shift.md"].read_text()
    assert "minus on the training distribution" in text
    assert "Combo. Dist." in text
