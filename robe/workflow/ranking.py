"""The ranking measurement's tracked steps: a model's ranks logged beside its agreement
figures (metrics of its training run), and the table of every ranked model."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from robe.evaluation.ranking import FIGURES, RankingParams, figures, rank_variant
from robe.files import write_text
from robe.workflow.tracking import TrackingConfig

#: Figures logged to a model's training run, as ranking.<distribution>.<figure>.
LOGGED = ("spearman", "order", "good_order", "regret", "pick_bias", "pick_gain", "fixed_regret")


def rank_tracked(
    params: RankingParams,
    model_path: str | Path,
    model_run: str | Path,
    scenes: str | Path,
    fixed: str | Path,
    out: str | Path,
    tracking: TrackingConfig,
    seed: int = 0,
) -> pd.DataFrame:
    """Rank one model on one distribution and log its figures to the model's training run."""
    import mlflow
    from mlflow.tracking import MlflowClient

    df = rank_variant(params, model_path, scenes, fixed, out)
    row = figures(df, seed).iloc[0]
    mlflow.set_tracking_uri(tracking.resolved().uri)
    run_id = json.loads(Path(model_run).read_text())["run_id"]
    client = MlflowClient()
    for key in LOGGED:
        if pd.notna(row[key]):
            client.log_metric(run_id, f"ranking.{params.distribution}.{key}", float(row[key]))
    return df


def ranking_table(files: dict[str, list[str]], md: str | Path, csv: str | Path, seed: int = 0):
    """The table of every ranked model (variant -> its per-distribution files): Markdown and
    CSV, one row per (variant, distribution)."""
    rows = []
    for variant, paths in files.items():
        df = pd.concat([pd.read_parquet(p) for p in paths], ignore_index=True)
        rows.append(figures(df, seed).assign(variant=variant))
    table = pd.concat(rows, ignore_index=True)[["variant", "distribution", *FIGURES]]
    write_text(csv, table.to_csv(index=False))
    write_text(md, _markdown(table))
    return table


def _markdown(table: pd.DataFrame) -> str:
    head = (
        "| variant | distribution | scenes | K | Spearman | order (pairs) | good order (pairs) "
        "| regret [95% CI] | pick bias | pick gain over rule [95% CI] "
        "| fixed set: regret / pick bias |\n"
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n"
    )
    lines = [
        f"| {r.variant} | {r.distribution} | {r.scenes} | {r.actions:.1f} | {r.spearman:.2f} "
        f"| {r.order:.2f} ({r.pairs}) | {r.good_order:.2f} ({r.good_pairs}) "
        f"| {r.regret:.3f} [{r.regret_low:.3f}, {r.regret_high:.3f}] | {r.pick_bias:+.3f} "
        f"| {r.pick_gain:+.3f} [{r.pick_gain_low:+.3f}, {r.pick_gain_high:+.3f}] "
        f"| {r.fixed_regret:.3f} / {r.fixed_pick_bias:+.3f} |"
        for r in table.itertuples()
    ]
    return head + "\n".join(lines) + "\n"
