"""Figures of the evaluation: F1 by method and distribution."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pandas as pd

from robe.evaluation.records import DISTRIBUTION_NAMES, label_order
from robe.evaluation.tables import table1_long
from robe.files import write_figure


def figure_f1_by_method(
    df: pd.DataFrame, main_variant: str, path: str | os.PathLike, main_planner: str
) -> Path:
    """Grouped bars: mean F1 (error bar: std) per distribution x method, with the paper's
    Table I means marked; written atomically to ``path`` (format from its suffix)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    long = table1_long(df, main_variant, main_planner)
    labels = label_order(long.loc[long["n"] > 0, "label"].unique())
    dists = [
        d
        for d in dict.fromkeys(long["distribution"])
        if (long.loc[long["distribution"] == d, "n"] > 0).any()
    ]
    if not labels:
        raise ValueError("no records to plot")
    fig = Figure(figsize=(max(4.0, 1.6 + 1.3 * len(dists)), 4.0))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    width = 0.8 / len(labels)
    x = np.arange(len(dists))
    marked = False
    for i, label in enumerate(labels):
        part = long[long["label"] == label].set_index("distribution").loc[dists]
        pos = x - 0.4 + width * (i + 0.5)
        ax.bar(pos, part["mean"].fillna(0.0), width * 0.9, color=f"C{i}", label=label)
        ax.errorbar(
            pos,
            part["mean"],
            yerr=part["std"].fillna(0.0),
            fmt="none",
            ecolor="0.25",
            elinewidth=0.8,
            capsize=2,
        )
        if part["paper_mean"].notna().any():
            ax.scatter(
                pos,
                part["paper_mean"],
                marker="_",
                s=220,
                linewidths=2.2,
                color="k",
                zorder=3,
                label=None if marked else "paper mean",
            )
            marked = True
    ax.set_xticks(x, [DISTRIBUTION_NAMES.get(d, d) for d in dists])
    ax.set_ylim(0.0, 1.05)
    ax.set_ylabel("F1")
    ax.legend(
        fontsize="small",
        ncols=min(3, len(labels) + 1),
        loc="lower center",
        bbox_to_anchor=(0.5, 1.0),
        frameon=False,
    )
    fig.tight_layout()
    return write_figure(path, fig, dpi=150)


def figure_f1_by_steps(df: pd.DataFrame, path: str | os.PathLike) -> Path:
    """Mean F1 after 1, 2 and 3 actions of RoBE's closed loop per distribution (an episode
    that stopped earlier keeps its F1), with the mean number of actions taken; a note when
    there are no multi-step records."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from robe.evaluation.records import distribution_order

    fig = Figure(figsize=(5.0, 3.6))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    multi = df[df["method"] == "robe_multi"]
    if multi.empty:
        ax.text(0.5, 0.5, "no multi-step rollouts in this run", ha="center", va="center")
        ax.set_axis_off()
        return write_figure(path, fig, dpi=130)
    steps = np.arange(1, 4)
    for i, dist in enumerate(distribution_order(multi["distribution"].unique())):
        part = multi[multi["distribution"] == dist]
        if part.empty:
            continue
        f1 = pd.DataFrame(part[["f1_step1", "f1_step2", "f1_step3"]].to_numpy(float))
        f1 = f1.ffill(axis=1).to_numpy()  # an episode that stopped keeps its F1
        label = f"{DISTRIBUTION_NAMES.get(dist, dist)} ({part['steps'].mean():.1f} actions)"
        ax.plot(steps, np.nanmean(f1, axis=0), marker="o", color=f"C{i}", label=label)
    ax.set_xticks(steps)
    ax.set_xlabel("actions taken (at most)")
    ax.set_ylabel("mean F1")
    ax.set_ylim(0.0, 1.0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title("RoBE multi-step: F1 against the number of actions", fontsize=9)
    fig.tight_layout()
    return write_figure(path, fig, dpi=130)
