"""The PPO learning-curve figure, read from the policy files alone (no evaluation records),
so that a change to the tables does not redraw it."""

from __future__ import annotations

import os
from pathlib import Path

from robe.files import write_figure


def figure_learning_curves(
    policies: dict[tuple[str, str], str | os.PathLike], path: str | os.PathLike
) -> Path:
    """Mean episode reward per PPO update against timesteps, one panel per training
    environment, one line per target; ``policies`` maps (env, target) to a policy file,
    whose saved history holds the curve."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from robe.baselines.ppo.policy import load_policy
    from robe.geometry.body import TARGETS

    if not policies:
        raise ValueError("no policies to draw")
    envs = sorted({env for env, _ in policies}, key=("sim", "model").index)
    titles = {"sim": "PPO in the simulator", "model": "PPO on the learned model"}
    fig = Figure(figsize=(5.2 * len(envs), 3.8))
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, len(envs), squeeze=False)[0]
    for ax, env in zip(axes, envs, strict=True):
        for i, target in enumerate(TARGETS):
            if (env, target) not in policies:
                continue
            history = load_policy(policies[(env, target)]).meta["history"]
            steps = [h["timesteps"] for h in history]
            ax.plot(
                steps,
                [h["mean_reward"] for h in history],
                color=f"C{i}",
                lw=1.2,
                marker="o" if len(history) < 4 else None,
                ms=3,
                label=target.replace("_", " "),
            )
        ax.set_title(titles.get(env, env), fontsize=9)
        ax.set_xlabel("timesteps")
        ax.set_ylabel("mean episode reward (objective O)")
        ax.grid(alpha=0.3)
    axes[-1].legend(fontsize=6, loc="lower right", ncols=2)
    fig.tight_layout()
    return write_figure(path, fig, dpi=130)
