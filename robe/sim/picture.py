"""Top-down pictures of a rollout: body capsules, cloth before and after, the action."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from robe.files import write_figure
from robe.geometry.picture import action_arrow, bed_outline
from robe.sim.human import Capsule


def _stadium(ax, cap: Capsule, **style) -> None:
    from matplotlib.patches import Circle, Polygon

    a, b, r = cap.a[:2], cap.b[:2], cap.radius
    d = b - a
    n = np.linalg.norm(d)
    if n < 1e-9:
        ax.add_patch(Circle(a, r, **style))
        return
    u = d / n
    t = np.arange(0, np.pi + 1e-9, np.pi / 12)
    perp = np.array([-u[1], u[0]])
    # Half circles around b then a, joined: the capsule's outline seen from above.
    arc_b = [b + r * (np.cos(s) * perp * -1 + np.sin(s) * u) for s in t]
    arc_a = [a + r * (np.cos(s) * perp - np.sin(s) * u) for s in t]
    ax.add_patch(Polygon(np.array(arc_b + arc_a), closed=True, **style))


def draw_rollout(
    path: str | Path,
    capsules: tuple[Capsule, ...],
    cloth_initial: np.ndarray,
    cloth_final: np.ndarray | None = None,
    action: np.ndarray | None = None,
    title: str = "",
) -> Path:
    """Write a PNG: cloth before (left) and after (right) over the body, action as an arrow."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = [("before", cloth_initial)]
    if cloth_final is not None:
        panels.append(("after", cloth_final))
    fig, axes = plt.subplots(1, len(panels), figsize=(3.2 * len(panels), 5.6), squeeze=False)
    for ax, (label, cloth) in zip(axes[0], panels, strict=True):
        bed_outline(ax, lw=1.2)
        for cap in capsules:
            _stadium(ax, cap, fc="#f2c9a0", ec="#a0704a", lw=0.6, zorder=1)
        if cloth is not None and len(cloth):
            ax.scatter(cloth[:, 0], cloth[:, 1], s=3, color="#1f5fa8", alpha=0.45, zorder=2, lw=0)
        if action is not None:
            action_arrow(ax, action, lw=2, ms=4, zorder=3)
        ax.set_title(label, fontsize=9)
        ax.tick_params(labelsize=7)
    if title:
        fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    path = write_figure(path, fig, dpi=110)
    plt.close(fig)
    return path
