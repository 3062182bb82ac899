"""Draw one planned rollout for the README: the model's prediction beside the simulation.

    .venv/bin/python docs/plan_figure.py MODEL.pt [--target both_lower_legs] [--seed 424242]
        [--out docs/img/plan.png]
"""

from __future__ import annotations

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from robe.body import body_points, head_mask, target_mask
from robe.cloth import process_cloud
from robe.evaluate import score_outcome
from robe.model import load_model
from robe.objective import covered
from robe.plan import PlanConfig, plan
from robe.render import draw_outcome
from robe.sim import make_scene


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
        outcome = scene.apply(res.action)
        scores = score_outcome(scene.cloth, outcome.cloth, scene.pose, scene.body,
                               args.target, res.action)
        proc = process_cloud(scene.cloth, outcome.cloth)
        bp = body_points(scene.pose, scene.body)
        t, h = target_mask(args.target, bp.segments), head_mask(bp.segments)
    fig, axes = plt.subplots(1, 2, figsize=(6.4, 5.6))
    draw_outcome(None, bp.points, t, h, covered(bp.points, res.predicted_cloth), proc.initial,
                 res.predicted_cloth, res.action,
                 f"predicted (F1 {res.predicted_f1:.2f})", ax=axes[0])
    draw_outcome(None, bp.points, t, h, covered(bp.points, proc.final), proc.initial,
                 proc.final, res.action, f"simulated (F1 {scores['f1']:.2f})", ax=axes[1])
    fig.suptitle(f"RoBE: {args.target}, {args.distribution} scene {args.seed}, "
                 f"{res.evaluations} evaluations in {res.seconds:.1f} s", fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print({"predicted_f1": round(res.predicted_f1, 3), "f1": round(scores["f1"], 3),
           "action": res.action.round(3).tolist(), "seconds": round(res.seconds, 2)})


if __name__ == "__main__":
    main()
