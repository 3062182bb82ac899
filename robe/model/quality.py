"""How well a trained model predicts outcomes: loss, displacement errors, and agreement of
the F-score of its predicted outcome with the simulated one (what the planner relies on)."""

from __future__ import annotations

import numpy as np
import torch

from robe.data.dataset import ClothGraphDataset
from robe.geometry.body import TARGETS, body_points, head_mask, target_mask
from robe.geometry.objective import COVER_RADIUS, covered, f_score
from robe.model.network import ClothDynamics
from robe.model.training import displacement_errors, evaluate_loss


def f1_agreement(
    model: ClothDynamics, dataset: ClothGraphDataset, radius: float = COVER_RADIUS
) -> dict[str, float]:
    """Predicted vs simulated F1 over every sample x every target.

    For each held-out sample the F-score of the model's predicted final cloud is compared
    with the F-score of the simulated final cloud (same voxel nodes, same body points): the
    mean absolute difference and their correlation say how far the planner can trust the
    model's view of an outcome, the mean difference (predicted - simulated, ``f1_bias``)
    whether it is optimistic.
    """
    pairs = []
    model.eval()
    with torch.no_grad():
        for g, pose, body in zip(dataset, dataset.raw["pose"], dataset.raw["body"], strict=True):
            pairs += sample_f1(model, g, pose, body, TARGETS, radius)
    p, s = np.asarray(pairs).T
    corr = float(np.corrcoef(p, s)[0, 1]) if p.std() > 0 and s.std() > 0 else float("nan")
    return {
        "f1_abs_error": float(np.mean(np.abs(p - s))),
        "f1_bias": float(np.mean(p - s)),
        "f1_corr": corr,
        "f1_predicted_mean": float(p.mean()),
        "f1_simulated_mean": float(s.mean()),
    }


def sample_f1(
    model: ClothDynamics, g, pose, body, targets, radius: float = COVER_RADIUS
) -> list[tuple[float, float]]:
    """(predicted, simulated) F1 of one sample's graph for each of ``targets``: the F-scores
    of the model's predicted and of the simulated final node positions (call under
    ``torch.no_grad()`` with the model in eval mode)."""
    bp = body_points(pose, body)
    pos = g.pos.numpy()[:, :2]
    before = covered(bp.points, pos, radius)
    after_pred = covered(bp.points, pos + _predict_cpu(model, g)[:, :2], radius)
    after_sim = covered(bp.points, pos + g.y.numpy()[:, :2], radius)
    head = head_mask(bp.segments)
    out = []
    for target in targets:
        t = target_mask(target, bp.segments)
        out.append(
            (f_score(t, before, after_pred, head).f1, f_score(t, before, after_sim, head).f1)
        )
    return out


def _predict_cpu(model: ClothDynamics, g) -> np.ndarray:
    """The model's predicted displacement of a CPU graph, wherever the model is (a model in
    training may be on a GPU)."""
    device = model.x_mean.device
    if device.type != "cpu":
        g = g.clone().to(device)
    return model.predict(g).cpu().numpy()


def quality(model: ClothDynamics, dataset: ClothGraphDataset) -> dict[str, float]:
    """Loss, displacement errors (moved / unmoved nodes) and F1 agreement on one set."""
    out = {"mse": evaluate_loss(model, dataset), "samples": len(dataset)}
    out.update({f"disp_{k}": v for k, v in displacement_errors(model, dataset).items()})
    out.update(f1_agreement(model, dataset))
    return out


def member_f1(
    members: list[ClothDynamics], dataset: ClothGraphDataset, radius: float = COVER_RADIUS
) -> tuple[np.ndarray, np.ndarray]:
    """(predicted F1 (K, n), simulated F1 (n,)) of K models over every sample x target."""
    pred, sim = [], []
    with torch.no_grad():
        for g, pose, body in zip(dataset, dataset.raw["pose"], dataset.raw["body"], strict=True):
            bp = body_points(pose, body)
            pos = g.pos.numpy()[:, :2]
            before = covered(bp.points, pos, radius)
            after_sim = covered(bp.points, pos + g.y.numpy()[:, :2], radius)
            after = [covered(bp.points, pos + _predict_cpu(m, g)[:, :2], radius) for m in members]
            head = head_mask(bp.segments)
            for target in TARGETS:
                t = target_mask(target, bp.segments)
                sim.append(f_score(t, before, after_sim, head).f1)
                pred.append([f_score(t, before, a, head).f1 for a in after])
    return np.asarray(pred).T, np.asarray(sim)


def calibration(ensemble, dataset: ClothGraphDataset) -> dict[str, float]:
    """How an ensemble's calibrated interval and mean did on one set: the share of simulated
    F1 inside the interval, the mean predicted - simulated F1 and the mean absolute error."""
    pred, sim = member_f1(ensemble.members, dataset)
    lo, hi = ensemble.interval(pred, axis=0)
    mean = pred.mean(axis=0)
    return {
        "interval_coverage": float(np.mean((sim >= lo) & (sim <= hi))),
        "interval_width": float(np.mean(hi - lo)),
        "f1_bias": float(np.mean(mean - sim)),
        "f1_abs_error": float(np.mean(np.abs(mean - sim))),
        "samples": len(dataset),
    }
