"""Training the coverage head (``robe.model.point_coverage``) on a frozen trunk.

Each sample of a merged dataset gives one example per body point: the head's inputs from
the trunk's predicted displacement of the sample's graph, and the label, whether the point
is covered under the simulated final nodes (the evaluation's scorer: the same voxel nodes
read off the final cloud, a node within ``COVER_RADIUS``). The trunk is frozen, so the
inputs are computed once and each epoch only runs the head. The kept epoch is the one of
the lowest validation cross-entropy.

Conservative training (``HeadTrainConfig.conservative``, after Trabucco et al., Conservative
Objective Models, ICML 2021): the planner picks, per scene and target, the action the model
scores highest, so the model's errors upward are what it finds. Beside the cross-entropy, the
head is penalised by its expected F1 of the candidates it would pick (``Finds``: actions
around the geometric rule's, where the warm-started search looks, with no simulation and so
no labels) minus its expected F1 of the scene's own simulated pulls.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import torch
import torch.nn.functional as F
from torch import Tensor

from robe.data.dataset import ClothGraphDataset
from robe.geometry.bed import ACTION_HIGH, ACTION_LOW, scale_action, unscale_action
from robe.geometry.body import TARGETS, body_points, head_mask, target_mask
from robe.geometry.objective import COVER_RADIUS, covered
from robe.model.network import ClothDynamics
from robe.model.point_coverage import CoverageHead, CoverageModel, HeadConfig, features
from robe.model.settings import HeadTrainConfig
from robe.model.training import seed_everything

log = logging.getLogger(__name__)


#: Pulls whose simulated F1 differ by less than this are not ordered by the ranking loss.
RANK_GAP = 0.02
#: Scale of the ranking loss's logistic: an F1 difference of 1 / RANK_SCALE is one logit.
RANK_SCALE = 20.0
#: Targets of each batch's conservative term, drawn anew per batch: an unbiased share of
#: the mean over all ten at a fifth of the cost (the candidates outnumber the pulls 10:1).
PICK_TARGETS = 2
#: Temperature (in F1) of the soft pick among a scene's candidates: those within about this
#: much of the head's best share the penalty, as a search ends among near-equals.
PICK_TEMPERATURE = 0.02


@dataclass
class Examples:
    """The head's inputs and labels of n samples: edge (n, P, K, EDGE_IN), point
    (n, P, POINT_IN), label (n, P) simulated coverage, trunk (n, P) the trunk's hard
    coverage, before (n, P) coverage before, and each sample's masks for the F-scores."""

    edge: Tensor
    point: Tensor
    label: Tensor
    trunk: np.ndarray
    before: np.ndarray
    targets: np.ndarray  # (n, T, P) bool
    head: np.ndarray  # (n, P) bool
    scene: np.ndarray  # (n,) the settled scene each pull was made on

    def __len__(self) -> int:
        return len(self.label)

    def sim_f1(self) -> Tensor:
        """(n, T) the simulated F1 of every sample for every target."""
        return expected_f1(self, self.label, slice(None))


def expected_f1(ex: Examples, covered: Tensor, rows) -> Tensor:
    """(len(rows), T) the F-score of expected counts (``robe.geometry.objective.f1_batch``
    in torch, so that it carries gradients) of ``covered`` (len(rows), P) probabilities,
    for every target, with the samples' own masks."""
    t = torch.as_tensor(ex.targets[rows], dtype=covered.dtype)  # (n, T, P)
    before = torch.as_tensor(ex.before[rows])[:, None, :]
    head = torch.as_tensor(ex.head[rows])[:, None, :]
    counted = (before & ~t.bool() & ~head).to(covered.dtype)  # covered non-target points
    n_t = t.sum(-1)
    w = n_t / (n_t + counted.sum(-1)).clamp_min(1.0)
    bare = 1.0 - covered[:, None, :]
    tp = (bare * t).sum(-1)
    rho = (bare * counted).sum(-1)
    # gamma's closed form (robe.geometry.objective.gamma), its floor(1 / w) guarded alike.
    k_max = torch.floor(1.0 / w.clamp_min(1e-9))
    k_max = k_max + (w * (k_max + 1) <= 1).to(w.dtype) - (w * k_max > 1).to(w.dtype)
    k = torch.minimum(rho, k_max)
    fp = w * k * (k + 1) / 2 + (rho - k)
    denom = tp + 0.5 * (fp + n_t - tp)
    return torch.where(denom > 0, tp / denom.clamp_min(1e-9), torch.zeros_like(tp))


def ranking_loss(ex: Examples, rows: Tensor, logits: Tensor, sim: Tensor) -> Tensor:
    """The logistic ranking loss over every two pulls of one scene among ``rows`` and every
    target whose simulated F1 (``sim`` (n, T)) differ by more than ``RANK_GAP``; 0 where
    none do."""
    pred = expected_f1(ex, torch.sigmoid(logits), rows.numpy())
    s = sim[rows]
    a, b = torch.triu_indices(len(rows), len(rows), offset=1)
    same = torch.as_tensor(ex.scene[rows.numpy()][a] == ex.scene[rows.numpy()][b])
    a, b = a[same], b[same]
    gap = s[a] - s[b]  # (pairs, T)
    apart = gap.abs() > RANK_GAP
    if not bool(apart.any()):
        return logits.sum() * 0.0
    margin = torch.sign(gap) * (pred[a] - pred[b]) * RANK_SCALE
    return F.softplus(-margin)[apart].mean()


@dataclass
class Finds:
    """Candidate actions of S settled scenes, C per target: the head's inputs edge
    (S, T, C, P, K, EDGE_IN) and point (S, T, C, P, POINT_IN) under the trunk's prediction,
    each scene's first example row (``row``, whose masks score them) and its scene id."""

    edge: Tensor
    point: Tensor
    row: np.ndarray
    scene: np.ndarray

    def __len__(self) -> int:
        return len(self.row)


def finds(
    trunk: ClothDynamics,
    dataset: ClothGraphDataset,
    ex: Examples,
    k: int,
    per_target: int,
    sigma: float,
    seed: int,
    rule: Callable[[np.ndarray, np.ndarray, str], np.ndarray],
) -> Finds:
    """Per settled scene of ``dataset`` (``ex`` its examples) and target, ``per_target``
    actions drawn by a Gaussian of ``sigma`` around ``rule``'s action (pose, 2D cloud,
    target -> metric action: the geometric rule's, where the warm-started planner starts) in
    the normalised action space (clipped into it), each grasp moved to the nearest cloth node
    inside the action space, as the planner moves its candidates."""
    rng = np.random.default_rng(seed)
    _, first = np.unique(ex.scene, return_index=True)
    first = np.sort(first)
    edges, points = [], []
    trunk.eval()
    with torch.inference_mode():
        for i in first:
            g = dataset[int(i)]
            pose, body = dataset.raw["pose"][i], dataset.raw["body"][i]
            nodes = g.pos[:, :2]
            cloud = nodes.double().numpy()
            inside = np.all((cloud >= ACTION_LOW[:2]) & (cloud <= ACTION_HIGH[:2]), axis=1)
            grasps = cloud[inside] if inside.any() else cloud
            centres = np.stack(
                [
                    unscale_action(np.clip(rule(pose, cloud, t), ACTION_LOW, ACTION_HIGH))
                    for t in TARGETS
                ]
            )
            z = centres[:, None, :] + sigma * rng.standard_normal((len(TARGETS), per_target, 4))
            actions = scale_action(np.clip(z, -1.0, 1.0).reshape(-1, 4))
            nearest = np.argmin(((grasps[None, :, :] - actions[:, None, :2]) ** 2).sum(-1), axis=1)
            actions[:, :2] = grasps[nearest]
            acts = torch.as_tensor(actions, dtype=torch.float32)
            disp = trunk.predict_actions(g, acts)[..., :2]
            pts = torch.as_tensor(body_points(pose, body).points, dtype=torch.float32)
            edge, point = features(pts, nodes, disp, acts, k)
            shape = (len(TARGETS), per_target)
            edges.append(edge.reshape(*shape, *edge.shape[1:]))
            points.append(point.reshape(*shape, *point.shape[1:]))
    return Finds(torch.stack(edges), torch.stack(points), first, ex.scene[first])


def pick_gap(
    head: CoverageHead,
    ex: Examples,
    rows: Tensor,
    logits: Tensor,
    found: Finds,
    targets: Tensor | None = None,
) -> Tensor:
    """The mean over the scenes among ``rows`` (whole scenes) and ``targets`` (indices into
    ``TARGETS``; None: all) of the head's expected F1 of the candidates it would pick (a
    soft maximum over ``found``'s, at ``PICK_TEMPERATURE``) minus its mean expected F1 of
    the scene's own pulls (``logits`` the head's on ``rows``)."""
    r = rows.numpy()
    scenes = np.unique(ex.scene[r])
    at = np.flatnonzero(np.isin(found.scene, scenes))
    if not len(at):
        return logits.sum() * 0.0
    if targets is None:
        targets = torch.arange(len(TARGETS))
    edge, point = found.edge[at][:, targets], found.point[at][:, targets]
    s, t, c = edge.shape[:3]
    p = torch.sigmoid(head(edge.flatten(0, 2), point.flatten(0, 2)))
    f1 = expected_f1(ex, p, np.repeat(found.row[at], t * c))  # (s * t * c, T)
    own = targets.repeat_interleave(c).repeat(s)
    f1 = f1[torch.arange(len(f1)), own].view(s, t, c)
    weights = torch.softmax(f1.detach() / PICK_TEMPERATURE, dim=-1)
    picked = (weights * f1).sum(-1)  # (s, t)
    data = expected_f1(ex, torch.sigmoid(logits), r)[:, targets]  # (n, t)
    per_scene = torch.stack(
        [data[torch.as_tensor(ex.scene[r] == sc)].mean(0) for sc in found.scene[at]]
    )
    return (picked - per_scene).mean()


def finds_gap(head: CoverageHead, ex: Examples, found: Finds, scenes: int = 8) -> float:
    """``pick_gap`` over every scene of ``found``, ``scenes`` at a time: how much higher the
    head rates the candidates it would pick than the scenes' own pulls."""
    gaps, weights = [], []
    with torch.inference_mode():
        for s in range(0, len(found), scenes):
            chunk = found.scene[s : s + scenes]
            rows = torch.as_tensor(np.flatnonzero(np.isin(ex.scene, chunk)))
            logits = head(ex.edge[rows], ex.point[rows])
            gaps.append(float(pick_gap(head, ex, rows, logits, found)))
            weights.append(len(chunk))
    return float(np.average(gaps, weights=weights))


def _batches(ex: Examples, cfg: HeadTrainConfig, gen: torch.Generator) -> list[Tensor]:
    """One epoch's batches of sample rows: shuffled samples, or with the ranking or the
    conservative term shuffled whole scenes (about ``batch_size`` samples a batch)."""
    if not cfg.by_scene:
        order = torch.randperm(len(ex), generator=gen)
        return [order[s : s + cfg.batch_size] for s in range(0, len(order), cfg.batch_size)]
    scenes = np.unique(ex.scene)
    per = {sc: np.flatnonzero(ex.scene == sc) for sc in scenes}
    order = torch.randperm(len(scenes), generator=gen).numpy()
    out, batch = [], []
    for j in order:
        batch.extend(per[scenes[j]])
        if len(batch) >= cfg.batch_size:
            out.append(torch.as_tensor(batch))
            batch = []
    if batch:
        out.append(torch.as_tensor(batch))
    return out


def examples(trunk: ClothDynamics, dataset: ClothGraphDataset, k: int) -> Examples:
    """Every sample of ``dataset`` as the head's examples under ``trunk``'s predictions."""
    rows = {name: [] for name in ("edge", "point", "label", "trunk", "before", "targets", "head")}
    scenes = dataset.raw.get("scene_seed", np.arange(len(dataset)))
    trunk.eval()
    with torch.inference_mode():
        for g, pose, body in zip(dataset, dataset.raw["pose"], dataset.raw["body"], strict=True):
            bp = body_points(pose, body)
            pts = torch.as_tensor(bp.points, dtype=torch.float32)
            nodes = g.pos[:, :2]
            disp = trunk.predict(g)[:, :2]
            edge, point = features(pts, nodes, disp[None], g.action.view(1, 4), k)
            rows["edge"].append(edge[0])
            rows["point"].append(point[0])
            pos = nodes.numpy()
            rows["label"].append(covered(bp.points, pos + g.y.numpy()[:, :2], COVER_RADIUS))
            rows["trunk"].append(covered(bp.points, pos + disp.numpy(), COVER_RADIUS))
            rows["before"].append(covered(bp.points, pos, COVER_RADIUS))
            rows["targets"].append(np.stack([target_mask(t, bp.segments) for t in TARGETS]))
            rows["head"].append(head_mask(bp.segments))
    return Examples(
        edge=torch.stack(rows["edge"]),
        point=torch.stack(rows["point"]),
        label=torch.as_tensor(np.stack(rows["label"]), dtype=torch.float32),
        trunk=np.stack(rows["trunk"]),
        before=np.stack(rows["before"]),
        targets=np.stack(rows["targets"]),
        head=np.stack(rows["head"]),
        scene=np.asarray(scenes),
    )


def train_head(
    trunk: ClothDynamics,
    train_set: Examples,
    val_set: Examples,
    head_config: HeadConfig,
    cfg: HeadTrainConfig,
    on_epoch: Callable[[dict], None] | None = None,
    found: Finds | None = None,
) -> tuple[CoverageModel, list[dict]]:
    """Train a head on ``train_set``; the kept weights are the epoch's of the lowest
    validation cross-entropy. With ``cfg.conservative``, ``found`` holds the candidates of
    ``train_set``'s scenes (``finds``). Returns the model and one record per epoch."""
    if cfg.conservative and found is None:
        raise ValueError("conservative training needs the scenes' candidates (finds)")
    seed_everything(cfg.seed)
    head = CoverageHead(head_config)
    opt = torch.optim.Adam(head.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    gen = torch.Generator().manual_seed(cfg.seed)
    best, best_state, history = float("inf"), None, []
    sim = train_set.sim_f1() if cfg.rank_weight else None
    for epoch in range(1, cfg.epochs + 1):
        t0 = time.perf_counter()
        head.train()
        total = 0.0
        for i in _batches(train_set, cfg, gen):
            logits = head(train_set.edge[i], train_set.point[i])
            loss = F.binary_cross_entropy_with_logits(logits, train_set.label[i])
            if cfg.rank_weight:
                loss = loss + cfg.rank_weight * ranking_loss(train_set, i, logits, sim)
            if cfg.conservative:
                some = torch.randperm(len(TARGETS), generator=gen)[:PICK_TARGETS]
                gap = pick_gap(head, train_set, i, logits, found, some)
                loss = loss + cfg.conservative * gap
            opt.zero_grad()
            loss.backward()
            opt.step()
            total += float(loss.detach()) * len(i)
        val = cross_entropy(head, val_set)
        record = {
            "epoch": epoch,
            "train_loss": total / len(train_set),
            "val_loss": val,
            "seconds": time.perf_counter() - t0,
        }
        history.append(record)
        if on_epoch is not None:
            on_epoch(record)
        if val < best:
            best = val
            best_state = {k: v.detach().clone() for k, v in head.state_dict().items()}
    head.load_state_dict(best_state)
    return CoverageModel(trunk, head).eval(), history


def probabilities(head: CoverageHead, ex: Examples, batch: int = 32) -> Tensor:
    """(n, P) the head's probability of each example point being covered."""
    head.eval()
    with torch.inference_mode():
        return torch.cat(
            [
                torch.sigmoid(head(ex.edge[s : s + batch], ex.point[s : s + batch]))
                for s in range(0, len(ex), batch)
            ]
        )


def cross_entropy(head: CoverageHead, ex: Examples) -> float:
    """Mean binary cross-entropy of the head over every example point."""
    p = probabilities(head, ex).clamp(1e-6, 1 - 1e-6)
    return float(F.binary_cross_entropy(p, ex.label))


def agreement(head: CoverageHead, ex: Examples) -> dict[str, float]:
    """How the head's expected F1 and the trunk's hard F1 agree with the simulated F1 over
    every sample x target, and the head's cross-entropy and Brier score against the trunk's
    hard coverage's."""
    p = probabilities(head, ex).double()
    label = ex.label.numpy().astype(bool)

    def f1(covered: Tensor) -> np.ndarray:  # every target's F1, target by target
        return expected_f1(ex, covered.double(), slice(None)).T.reshape(-1).numpy()

    head_f1, sim = f1(p), f1(ex.label)
    trunk_f1 = f1(torch.from_numpy(ex.trunk))
    p = p.numpy()
    scene = np.tile(ex.scene, len(TARGETS)) * len(TARGETS) + np.repeat(
        np.arange(len(TARGETS)), len(ex)
    )
    return {
        "samples": len(ex),
        "cross_entropy": cross_entropy(head, ex),
        "brier": float(np.mean((p - label) ** 2)),
        "trunk_brier": float(np.mean((ex.trunk.astype(float) - label) ** 2)),
        "f1_abs_error": float(np.mean(np.abs(head_f1 - sim))),
        "f1_bias": float(np.mean(head_f1 - sim)),
        "trunk_f1_abs_error": float(np.mean(np.abs(trunk_f1 - sim))),
        "trunk_f1_bias": float(np.mean(trunk_f1 - sim)),
        "f1_simulated_mean": float(sim.mean()),
        **{f"{k}": v for k, v in pull_order(head_f1, sim, scene).items()},
        **{f"trunk_{k}": v for k, v in pull_order(trunk_f1, sim, scene).items()},
    }


def pull_order(pred: np.ndarray, sim: np.ndarray, group: np.ndarray) -> dict[str, float]:
    """How a prediction orders the pulls of one settled scene for one target (``group``),
    which is all the planner asks of it: the share of pairs of pulls whose simulated F1
    differ by more than 0.02 that it puts in the simulator's order (``order``), and the mean
    simulated F1 lost by taking its best pull of each group instead of the simulator's
    (``regret``); NaN without groups of two pulls."""
    good, pairs, regret = 0, 0, []
    for g in np.unique(group):
        i = np.flatnonzero(group == g)
        if len(i) < 2:
            continue
        p, s = pred[i], sim[i]
        regret.append(s.max() - s[np.argmax(p)])
        a, b = np.triu_indices(len(i), 1)
        apart = np.abs(s[a] - s[b]) > 0.02
        pairs += int(apart.sum())
        good += int((np.sign(p[a] - p[b]) == np.sign(s[a] - s[b]))[apart].sum())
    return {
        "order": good / pairs if pairs else float("nan"),
        "regret": float(np.mean(regret)) if regret else float("nan"),
    }
