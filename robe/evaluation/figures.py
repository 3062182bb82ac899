"""Figures of the evaluation: F1 by method and distribution."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pandas as pd

from robe.evaluation.records import DISTRIBUTION_NAMES, label_order
from robe.evaluation.tables import table1_long
from robe.files import write_figure


def figure_f1_by_method(df: pd.DataFrame, main_variant: str, path: str | os.PathLike) -> Path:
    """Grouped bars: mean F1 (error bar: std) per distribution x method, with the paper's
    Table I means marked; written atomically to ``path`` (format from its suffix)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    long = table1_long(df, main_variant)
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
