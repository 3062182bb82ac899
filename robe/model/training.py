"""Training and evaluation of the cloth dynamics model (paper Sec. III-B).

Adam on the MSE between normalised prediction and normalised target (paper: batch 100,
lr 1e-4, 250 epochs; with ``coverage_weight`` also a term on the body points' coverage,
and with ``pair_weight`` one on its change between pulls of a scene, ``robe.model.coverage``),
graphs shuffled by a seeded generator so that a seed fixes the order (with ``pair_weight``
whole scenes are shuffled, so that a batch holds every pull of its scenes);
the kept weights are those of the epoch with the lowest validation loss, or with
``select="val_f1"`` the lowest F1 error on the validation split (a caller's ``val_f1``
scorer, ``robe.model.quality.f1_agreement``: what the planner ranks actions by).
"""

from __future__ import annotations

import math
import random
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import torch
from torch import Tensor
from torch.utils.data import RandomSampler, Sampler
from torch_geometric.data import Data
from torch_geometric.loader import DataLoader

from robe.model.coverage import training_loss
from robe.model.network import ClothDynamics
from robe.model.settings import DEVICES, TrainConfig


def seed_everything(seed: int) -> None:
    """Seed Python's `random`, numpy's global generator and torch (CPU and CUDA)."""
    random.seed(seed)
    np.random.seed(seed)  # noqa: NPY002 - the legacy global generator is what we seed here
    torch.manual_seed(seed)


def resolve_device(device: str) -> torch.device:
    """The torch device of a `TrainConfig.device`: "auto" means CUDA when available, else
    the CPU; "cuda" without CUDA raises."""
    if device not in DEVICES:
        raise ValueError(f"device must be one of {DEVICES}, got {device!r}")
    if device == "auto":
        device = "cuda" if torch.cuda.is_available() else "cpu"
    if device == "cuda" and not torch.cuda.is_available():
        raise RuntimeError("device 'cuda' requested but torch sees no CUDA device")
    return torch.device(device)


@dataclass
class TrainResult:
    """best_state: state dict (CPU tensors) of the kept epoch (the lowest validation loss,
    or F1 error with ``select="val_f1"``); history: one record per epoch {epoch (1-based),
    train_loss, val_loss, lr, seconds, and with a scorer val_f1_error, val_f1_bias};
    best_epoch, best_val_loss: the kept epoch and its validation loss (normalised MSE)."""

    best_state: dict[str, Tensor]
    history: list[dict[str, float]] = field(default_factory=list)
    best_epoch: int = 0
    best_val_loss: float = math.inf


class SceneBatches(Sampler[list[int]]):
    """Batches of whole scenes: the scenes (graphs sharing a ``scene`` id) in an order drawn
    by ``generator``, packed into batches of at most ``batch_size`` graphs (a scene with
    more pulls than that fills a batch of its own)."""

    def __init__(self, scenes: Sequence[int], batch_size: int, generator: torch.Generator):
        groups: dict[int, list[int]] = {}
        for index, scene in enumerate(scenes):
            groups.setdefault(int(scene), []).append(index)
        self.groups = list(groups.values())
        self.batch_size = batch_size
        self.generator = generator

    def __iter__(self):
        batch: list[int] = []
        for g in torch.randperm(len(self.groups), generator=self.generator).tolist():
            group = self.groups[g]
            if batch and len(batch) + len(group) > self.batch_size:
                yield batch
                batch = []
            batch.extend(group)
        if batch:
            yield batch


def _loader(
    dataset: Sequence[Data],
    batch_size: int,
    generator: torch.Generator | None = None,
    workers: int = 0,
    by_scene: bool = False,
) -> DataLoader:
    """Batches of `dataset` in order, or shuffled by `generator` alone (the sampler owns
    it, so the order does not depend on the number of workers); `by_scene`: shuffled
    scene by scene (`SceneBatches`, from each graph's ``scene``)."""
    workers_kw = {"num_workers": workers, "persistent_workers": workers > 0}
    if by_scene:
        missing = [i for i, g in enumerate(dataset) if getattr(g, "scene", None) is None]
        if missing:
            raise ValueError(
                f"batches by scene need each graph's scene; graph {missing[0]} has none "
                "(ClothGraphDataset(..., points=True) adds it)"
            )
        batches = SceneBatches([int(g.scene) for g in dataset], batch_size, generator)
        return DataLoader(dataset, batch_sampler=batches, **workers_kw)
    sampler = None if generator is None else RandomSampler(dataset, generator=generator)
    return DataLoader(dataset, batch_size=batch_size, sampler=sampler, **workers_kw)


def _model_device(model: ClothDynamics) -> torch.device:
    return model.x_mean.device


def train(
    model: ClothDynamics,
    train_set: Sequence[Data],
    val_set: Sequence[Data],
    cfg: TrainConfig | None = None,
    on_epoch: Callable[[dict[str, float]], None] | None = None,
    val_f1: Callable[[ClothDynamics], dict[str, float]] | None = None,
) -> TrainResult:
    """Train `model` in place and leave it holding the kept weights (by ``cfg.select``).

    `train_set` / `val_set`: sequences of graphs with `y` (a `ClothGraphDataset` or a list);
    the model's normalisation must already be set (`set_normalisation`). Every epoch the
    training graphs are shuffled by a generator seeded from cfg.seed, one Adam step is made
    per batch, then the validation loss is computed; `on_epoch(record)` gets the epoch's
    record. `val_f1(model)`, if given, scores the validation split's F1 agreement every
    epoch ({f1_abs_error, f1_bias, ...}); ``select="val_f1"`` needs it. Given the same
    initial weights, data, seed and thread count, two CPU runs give the same history (CUDA's
    scatter is not deterministic).
    """
    cfg = cfg or TrainConfig()
    if len(train_set) == 0 or len(val_set) == 0:
        raise ValueError("train_set and val_set must both hold at least one graph")
    if cfg.select == "val_f1" and val_f1 is None:
        raise ValueError('select="val_f1" needs a val_f1 scorer of the validation split')
    key = "val_f1_error" if cfg.select == "val_f1" else "val_loss"
    best = math.inf
    seed_everything(cfg.seed)
    if cfg.threads:
        torch.set_num_threads(cfg.threads)
    device = resolve_device(cfg.device)
    model.to(device)
    optimiser = torch.optim.Adam(model.parameters(), lr=cfg.lr)
    generator = torch.Generator().manual_seed(cfg.seed)
    loader = _loader(train_set, cfg.batch_size, generator, cfg.workers, cfg.pair_weight > 0)
    result = TrainResult(best_state=_cpu_state(model))
    for epoch in range(1, cfg.epochs + 1):
        t0 = time.perf_counter()
        lr = cfg.lr_at(epoch)
        for group in optimiser.param_groups:
            group["lr"] = lr
        model.train()
        total, count = 0.0, 0
        for batch in loader:
            batch = batch.to(device)
            optimiser.zero_grad(set_to_none=True)
            loss = training_loss(model, batch, cfg.coverage_weight, cfg.pair_weight)
            loss.backward()
            if cfg.grad_clip:
                torch.nn.utils.clip_grad_norm_(model.parameters(), cfg.grad_clip)
            optimiser.step()
            n = batch.y.numel()
            total += loss.item() * n
            count += n
        val_loss = evaluate_loss(model, val_set, cfg.eval_batch_size)
        record = {
            "epoch": epoch,
            "train_loss": total / count,
            "val_loss": val_loss,
            "lr": lr,
        }
        if val_f1 is not None:
            agreement = val_f1(model)
            record["val_f1_error"] = agreement["f1_abs_error"]
            record["val_f1_bias"] = agreement["f1_bias"]
        record["seconds"] = time.perf_counter() - t0
        result.history.append(record)
        if record[key] < best:
            best, result.best_val_loss, result.best_epoch = record[key], val_loss, epoch
            result.best_state = _cpu_state(model)
        if on_epoch is not None:
            on_epoch(record)
    model.load_state_dict(result.best_state)
    return result


def _cpu_state(model: ClothDynamics) -> dict[str, Tensor]:
    return {k: v.detach().to("cpu", copy=True) for k, v in model.state_dict().items()}


def evaluate_loss(model: ClothDynamics, dataset: Sequence[Data], batch_size: int = 100) -> float:
    """Mean squared error between normalised prediction and normalised target over every
    node coordinate of `dataset` (the training loss, without autograd)."""
    device = _model_device(model)
    model.eval()
    total, count = 0.0, 0
    with torch.inference_mode():
        for batch in _loader(dataset, batch_size):
            batch = batch.to(device)
            err = model(batch) - model.normalise_target(batch.y)
            total += float(err.square().sum())
            count += err.numel()
    if count == 0:
        raise ValueError("evaluate_loss needs a non-empty dataset")
    return total / count


def displacement_errors(
    model: ClothDynamics,
    dataset: Sequence[Data],
    moved_threshold: float = 0.02,
    batch_size: int = 100,
) -> dict[str, float]:
    """Mean Euclidean displacement error in metres, |predicted - true| per node.

    Nodes whose true displacement |y| exceeds `moved_threshold` (metres) count as moved.
    Returns {"moved", "unmoved", "all"} (NaN where a group is empty) and the node counts
    {"moved_nodes", "unmoved_nodes"}.
    """
    device = _model_device(model)
    model.eval()
    sums = {"moved": 0.0, "unmoved": 0.0}
    counts = {"moved": 0, "unmoved": 0}
    with torch.inference_mode():
        for batch in _loader(dataset, batch_size):
            batch = batch.to(device)
            err = (model.denormalise(model(batch)) - batch.y).norm(dim=1)
            moved = batch.y.norm(dim=1) > moved_threshold
            for name, mask in (("moved", moved), ("unmoved", ~moved)):
                sums[name] += float(err[mask].sum())
                counts[name] += int(mask.sum())
    total = counts["moved"] + counts["unmoved"]
    out = {k: sums[k] / counts[k] if counts[k] else math.nan for k in sums}
    out["all"] = (sums["moved"] + sums["unmoved"]) / total if total else math.nan
    out["moved_nodes"] = counts["moved"]
    out["unmoved_nodes"] = counts["unmoved"]
    return out
