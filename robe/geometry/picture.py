"""Pictures of a planned (or executed) manipulation: body points, cloth, action."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from robe.files import write_figure
from robe.geometry.bed import BED_X, BED_Y


def draw_outcome(
    path: str | Path,
    points: np.ndarray,
    target: np.ndarray,
    head: np.ndarray,
    covered_after: np.ndarray,
    cloth_before: np.ndarray,
    cloth_after: np.ndarray,
    action: np.ndarray,
    title: str = "",
    ax=None,
) -> Path | None:
    """Body points coloured by role and outcome (uncovered target: green, covered target:
    orange, uncovered non-target: red, covered non-target: grey, head: black), cloth before
    (light) and after (blue), and the action arrow. Draws into ``ax`` when given."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    own = ax is None
    if own:
        fig, ax = plt.subplots(figsize=(3.4, 5.6))
    ax.add_patch(
        plt.Rectangle((-BED_X, -BED_Y), 2 * BED_X, 2 * BED_Y, fill=False, lw=1.0, ec="0.3")
    )
    ax.scatter(cloth_before[:, 0], cloth_before[:, 1], s=2, color="0.75", lw=0, zorder=1)
    ax.scatter(
        cloth_after[:, 0], cloth_after[:, 1], s=3, color="#1f5fa8", alpha=0.35, lw=0, zorder=2
    )
    bare = ~covered_after
    colours = np.where(
        head,
        "black",
        np.where(target, np.where(bare, "#1a9850", "#f08c00"), np.where(bare, "#d7301f", "0.55")),
    )
    ax.scatter(points[:, 0], points[:, 1], s=5, c=colours, lw=0, zorder=3)
    a = np.asarray(action, dtype=float)
    ax.annotate(
        "",
        xy=a[2:],
        xytext=a[:2],
        zorder=4,
        arrowprops={"arrowstyle": "->", "color": "crimson", "lw": 1.8},
    )
    ax.plot(*a[:2], "o", color="crimson", ms=3.5, zorder=4)
    ax.set_xlim(-0.75, 0.75)
    ax.set_ylim(1.2, -1.2)
    ax.set_aspect("equal")
    ax.tick_params(labelsize=6)
    if title:
        ax.set_title(title, fontsize=8)
    if not own:
        return None
    fig.tight_layout()
    path = write_figure(path, fig, dpi=120)
    plt.close(fig)
    return path
