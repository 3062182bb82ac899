"""Pictures of a planned (or executed) manipulation: body points, cloth, action."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from robe.files import write_figure
from robe.geometry.bed import BED_X, BED_Y


def bed_outline(ax, lw: float = 1.0) -> None:
    """The mattress top as a rectangle, the head (-y) at the top of the picture."""
    from matplotlib.patches import Rectangle

    ax.add_patch(Rectangle((-BED_X, -BED_Y), 2 * BED_X, 2 * BED_Y, fill=False, lw=lw, ec="0.3"))
    ax.set_xlim(-0.75, 0.75)
    ax.set_ylim(1.2, -1.2)
    ax.set_aspect("equal")


def action_arrow(ax, action, lw: float = 1.8, ms: float = 3.5, zorder: int = 4) -> None:
    """The pick-and-place as an arrow from the grasp (a dot) to the release."""
    a = np.asarray(action, dtype=float)
    ax.annotate(
        "",
        xy=a[2:],
        xytext=a[:2],
        zorder=zorder,
        arrowprops={"arrowstyle": "->", "color": "crimson", "lw": lw},
    )
    ax.plot(*a[:2], "o", color="crimson", ms=ms, zorder=zorder)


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
    bed_outline(ax)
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
    action_arrow(ax, action)
    ax.tick_params(labelsize=6)
    if title:
        ax.set_title(title, fontsize=8)
    if not own:
        return None
    fig.tight_layout()
    path = write_figure(path, fig, dpi=120)
    plt.close(fig)
    return path
