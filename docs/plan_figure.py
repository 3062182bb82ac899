"""Draw one planned rollout for docs/planning.md: the model's prediction beside the simulation.

.venv/bin/python docs/plan_figure.py MODEL.pt [--target both_lower_legs] [--seed 424242]
    [--out docs/img/plan.png]
"""

from __future__ import annotations

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from robe.files import write_figure
from robe.geometry.objective import covered
from robe.geometry.outcome import Scorer
from robe.geometry.picture import draw_outcome
from robe.model.loading import load_model
from robe.planning.cmaes import plan
from robe.planning.settings import PlanConfig
from robe.sim.distributions import make_scene


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("model")
    parser.add_argument("--target", default="both_lower_legs")
    parser.add_argument("--distribution", default="training")
    parser.add_argument("--seed", type=int, default=424242)
    parser.add_argument("--out", default="docs/img/plan.png")
    args = parser.parse_args()

    model = load_model(args.model)
    with make_scene(args.distribution, args.seed) as scene:
        res = plan(model, scene.cloth, scene.pose, scene.body, args.target, PlanConfig())
        scorer = Scorer(scene.cloth, scene.pose, scene.body, args.target)
        scores = scorer.score(scene.apply(res.action).cloth, res.action)
    pts, t, h = scorer.points, scorer.target_mask, scorer.head_mask
    fig, axes = plt.subplots(1, 2, figsize=(6.4, 5.6))
    draw_outcome(
        None,
        pts,
        t,
        h,
        covered(pts, res.predicted_cloth),
        scorer.nodes_before,
        res.predicted_cloth,
        res.action,
        f"predicted (F1 {res.predicted_f1:.2f})",
        ax=axes[0],
    )
    draw_outcome(
        None,
        pts,
        t,
        h,
        scores.covered_after,
        scorer.nodes_before,
        scores.nodes_after,
        res.action,
        f"simulated (F1 {scores.f1:.2f})",
        ax=axes[1],
    )
    fig.suptitle(
        f"RoBE: {args.target}, {args.distribution} scene {args.seed}, "
        f"{res.evaluations} evaluations in {res.seconds:.1f} s",
        fontsize=8,
    )
    fig.tight_layout()
    write_figure(args.out, fig, dpi=110)
    print(
        {
            "predicted_f1": round(res.predicted_f1, 3),
            "f1": round(scores.f1, 3),
            "action": res.action.round(3).tolist(),
            "seconds": round(res.seconds, 2),
        }
    )


if __name__ == "__main__":
    main()
