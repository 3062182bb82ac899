"""A grid of example rollouts, like the paper's Fig. 3, re-simulated from evaluation records.

The records keep each rollout's scene seed and action, and the evaluation's scenes are files
of settled blankets (``robe.evaluation.scenes``), so a rollout is drawn by restoring its scene
and applying the recorded action; nothing heavy is stored per rollout. (Without the files,
the scene is settled again from its seed, as evaluations without them did.) Rows are methods (the
main RoBE variant, PPO, geometric), columns are scenes that every row was evaluated on, so a
column compares methods on the same person and blanket. Each panel's F1 is recomputed and
checked against the record, which doubles as a reproducibility check of the whole rollout.
"""

from __future__ import annotations

import logging
import os
from dataclasses import dataclass

import numpy as np
import pandas as pd

from robe.evaluation.methods import METHODS
from robe.evaluation.records import TARGET_NAMES, label_order, with_labels
from robe.files import write_figure

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Panel:
    label: str
    record: pd.Series
    f1: float  # recomputed from the re-simulated rollout
    drawing: dict  # keyword arguments of robe.geometry.picture.draw_outcome


def pick_examples(
    df: pd.DataFrame,
    main_variant: str,
    distribution: str = "combo",
    columns: int = 4,
    *,
    main_planner: str,
) -> tuple[list[str], list[tuple[int, str]]]:
    """(row labels, [(scene seed, target)] columns): the first ``columns`` scenes of
    ``distribution`` in (shard, rollout) order that every row method was evaluated on, one per
    target while distinct targets last."""
    df = with_labels(df, main_variant, main_planner)
    df = df[
        (df["distribution"] == distribution)
        & (df["status"] == "ok")
        & (~df["method"].isin([m.name for m in METHODS if m.robe_row]) | (df["label"] == "RoBE"))
    ]
    labels = label_order(df["label"].unique())
    if not labels:
        raise ValueError(f"no records of distribution {distribution!r} to draw")
    counts = df.groupby(["scene_seed", "target"])["label"].nunique()
    shared = set(counts[counts == len(labels)].index)
    order = df.sort_values(["shard", "rollout"])[["scene_seed", "target"]].drop_duplicates()
    scenes = [(int(s), str(t)) for s, t in order.itertuples(index=False) if (s, t) in shared]
    first = {}
    for scene in scenes:  # one scene per target first, then fill up in order
        first.setdefault(scene[1], scene)
    chosen = list(first.values())[:columns]
    chosen += [s for s in scenes if s not in chosen][: columns - len(chosen)]
    return labels, chosen


def resimulate(
    record: pd.Series, sim: dict | None = None, scenes: dict[int, str] | None = None
) -> tuple[float, dict]:
    """Rebuild the record's scene (restored from its shard's settled-scenes file in
    ``scenes``, shard -> path, when given), apply its action: (recomputed F1, drawing
    arguments)."""
    from robe.evaluation.scenes import settled_cloth
    from robe.geometry.outcome import Scorer
    from robe.sim.distributions import make_scene

    action = record[["action_gx", "action_gy", "action_rx", "action_ry"]].to_numpy(float)
    target = str(record["target"])
    seed = int(record["scene_seed"])
    path = (scenes or {}).get(int(record["shard"]))
    cloth = None if path is None else settled_cloth(path, int(record["rollout"]), seed)
    with make_scene(record["distribution"], seed, sim or {}, cloth=cloth) as scene:
        scorer = Scorer(scene.surface, scene.pose, scene.body, target, reading="reference")
        outcome = scene.apply(action, fork=False)
        scores = scorer.score(scene.samples.points(outcome.cloth), action)
    drawing = {
        "points": scorer.points,
        "target": scorer.target_mask,
        "head": scorer.head_mask,
        "covered_after": scores.covered_after,
        "cloth_before": scorer.nodes_before,
        "cloth_after": scores.nodes_after,
        "action": action,
    }
    return scores.f1, drawing


def build_panels(
    df: pd.DataFrame,
    main_variant: str,
    distribution: str = "combo",
    columns: int = 4,
    sim: dict | None = None,
    *,
    main_planner: str,
    scene_files: dict[int, str] | None = None,
) -> list[list[Panel]]:
    """Re-simulate the chosen rollouts (``scene_files`` as ``resimulate``'s ``scenes``): rows
    of panels (see ``pick_examples``)."""
    labels, scenes = pick_examples(
        df, main_variant, distribution, columns, main_planner=main_planner
    )
    df = with_labels(df, main_variant, main_planner)
    df = df[df["distribution"] == distribution]
    grid = []
    for label in labels:
        row = []
        for seed, target in scenes:
            match = df[
                (df["label"] == label) & (df["scene_seed"] == seed) & (df["target"] == target)
            ]
            record = match.iloc[0]
            f1, drawing = resimulate(record, sim, scene_files)
            if not np.isclose(f1, record["f1"], atol=1e-6):
                log.warning(
                    "%s scene %d: re-simulated F1 %.4f differs from the record's %.4f",
                    label,
                    seed,
                    f1,
                    record["f1"],
                )
            log.info(
                "%s scene %d %s: F1 %.2f (recorded %.2f)", label, seed, target, f1, record["f1"]
            )
            row.append(Panel(label, record, f1, drawing))
        grid.append(row)
    return grid


def figure_examples(
    df: pd.DataFrame,
    main_variant: str,
    path: str | os.PathLike,
    distribution: str = "combo",
    columns: int = 4,
    sim: dict | None = None,
    *,
    main_planner: str,
    scenes: dict[int, str] | None = None,
) -> list[list[Panel]]:
    """Draw the grid of example rollouts to ``path`` (written atomically); return it."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from robe.geometry.picture import draw_outcome

    grid = build_panels(
        df, main_variant, distribution, columns, sim, main_planner=main_planner, scene_files=scenes
    )
    n_rows, n_cols = len(grid), len(grid[0])
    fig = Figure(figsize=(2.3 * n_cols, 3.6 * n_rows))
    FigureCanvasAgg(fig)
    axes = fig.subplots(n_rows, n_cols, squeeze=False)
    for r, row in enumerate(grid):
        for c, panel in enumerate(row):
            rec = panel.record
            title = (
                f"{panel.label}: {TARGET_NAMES.get(rec['target'], rec['target'])}\n"
                f"scene {rec['scene_seed']}, F1 {panel.f1:.2f}"
            )
            draw_outcome(None, title=title, ax=axes[r][c], **panel.drawing)
    fig.suptitle(
        f"Example rollouts, {distribution} distribution (green: uncovered target, "
        "orange: covered target, red: uncovered non-target)",
        fontsize=8,
    )
    fig.tight_layout()
    write_figure(path, fig, dpi=100)
    return grid
