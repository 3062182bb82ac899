"""Training settings of the dynamics model (no torch import: the workflow reads the defaults)."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

DEVICES = ("cpu", "cuda", "auto")
SCHEDULES = ("constant", "cosine")
#: What picks the kept checkpoint: the validation loss (the paper's), or the validation
#: split's F1 error (mean |predicted - simulated| F1 over every target, what is planned on).
SELECTIONS = ("val_loss", "val_f1")


@dataclass(frozen=True)
class TrainConfig:
    """Optimisation settings; the defaults are the default configuration's (a workstation),
    ``config/paper.yaml`` has the paper's recipe (250 epochs, batch 100, lr 1e-4).

    epochs, batch_size (graphs per step), lr (Adam), seed (order of
    the graphs and anything else random in training; the caller seeds the initial weights),
    device ("cpu", "cuda" or "auto"), threads (torch CPU threads; 0 leaves torch's setting),
    schedule ("constant", or "cosine" from lr down to lr * lr_final_factor over the epochs),
    grad_clip (max global gradient norm; 0 = off), eval_batch_size (graphs per validation
    batch; speed only), workers (DataLoader worker processes collating batches; 0 = in the
    main process; the order is the seed's either way), coverage_weight (weight of the loss
    on the body points' coverage beside the displacement loss, ``robe.model.coverage``;
    0 = the paper's loss alone), pair_weight (weight of the loss on the change in that
    coverage between two pulls of one scene; batches then hold whole scenes), select
    (which epoch's weights are kept: "val_loss", the lowest validation loss, or "val_f1",
    the lowest F1 error on the validation split; ``SELECTIONS``).
    """

    epochs: int = 60
    batch_size: int = 16
    lr: float = 1e-3
    seed: int = 0
    device: str = "auto"
    threads: int = 0
    schedule: str = "constant"
    lr_final_factor: float = 0.1
    grad_clip: float = 0.0
    eval_batch_size: int = 100
    workers: int = 0
    coverage_weight: float = 0.0
    pair_weight: float = 0.0
    select: str = "val_loss"

    def __post_init__(self) -> None:
        if self.epochs < 1 or self.batch_size < 1 or self.eval_batch_size < 1:
            raise ValueError("epochs, batch_size and eval_batch_size must be positive")
        if not (self.lr > 0 and math.isfinite(self.lr)):
            raise ValueError(f"lr must be positive, got {self.lr}")
        if self.device not in DEVICES:
            raise ValueError(f"device must be one of {DEVICES}, got {self.device!r}")
        if self.schedule not in SCHEDULES:
            raise ValueError(f"schedule must be one of {SCHEDULES}, got {self.schedule!r}")
        if self.select not in SELECTIONS:
            raise ValueError(f"select must be one of {SELECTIONS}, got {self.select!r}")
        weights = (self.coverage_weight, self.pair_weight)
        if min(self.threads, self.grad_clip, self.workers, *weights) < 0:
            raise ValueError(
                "threads, grad_clip, workers, coverage_weight and pair_weight must be >= 0"
            )
        if not 0 < self.lr_final_factor <= 1:
            raise ValueError(f"lr_final_factor must lie in (0, 1], got {self.lr_final_factor}")

    def to_dict(self) -> dict:
        return asdict(self)

    def lr_at(self, epoch: int) -> float:
        """Learning rate of epoch `epoch` (1-based)."""
        if self.schedule == "constant" or self.epochs == 1:
            return self.lr
        frac = (epoch - 1) / (self.epochs - 1)
        low = self.lr * self.lr_final_factor
        return low + 0.5 * (self.lr - low) * (1 + math.cos(math.pi * frac))


@dataclass(frozen=True)
class HeadConfig:
    """neighbours: predicted nodes each body point reads (K); hidden: width of its MLPs;
    place: whether it sees the point's position on the bed (``features``' first two point
    inputs), which the training distribution's fixed blanket placement can make it lean on."""

    neighbours: int = 8
    hidden: int = 64
    place: bool = True

    def __post_init__(self) -> None:
        if self.neighbours < 1 or self.hidden < 1:
            raise ValueError("the coverage head's neighbours and hidden must be positive")


@dataclass(frozen=True)
class HeadTrainConfig:
    """epochs, batch_size (samples, each of every body point, per step), lr (Adam), seed
    (initial weights and the order of the samples), weight_decay (Adam's L2), rank_weight
    (weight of the ranking loss beside the cross-entropy: for every target and every two
    pulls of one settled scene whose simulated F1 differ by more than ``RANK_GAP``, a
    logistic loss on the difference of their expected F1 in the simulator's order; batches
    then hold whole scenes; 0 = cross-entropy alone), conservative (weight of a penalty in
    the manner of Conservative Objective Models: the head's expected F1 of the actions the
    planner would pick on each settled scene, minus that of the scene's own pulls, so that
    the search's finds are scored no higher than the data supports; 0 = none), finds (the
    candidate actions per target and scene it picks among: ``finds_sigma`` around the
    geometric rule's action in the normalised action space, the planner's first step)."""

    epochs: int = 60
    batch_size: int = 8
    lr: float = 1e-3
    seed: int = 0
    weight_decay: float = 0.0
    rank_weight: float = 0.0
    conservative: float = 0.0
    finds: int = 4
    finds_sigma: float = 0.2

    def __post_init__(self) -> None:
        if self.epochs < 1 or self.batch_size < 1 or not self.lr > 0:
            raise ValueError("the head's epochs, batch_size and lr must be positive")
        if self.weight_decay < 0 or self.rank_weight < 0 or self.conservative < 0:
            raise ValueError("the head's weight_decay, rank_weight and conservative must be >= 0")
        if self.finds < 1 or not self.finds_sigma > 0:
            raise ValueError("the head's finds and finds_sigma must be positive")

    @property
    def by_scene(self) -> bool:
        """Whether a batch holds whole settled scenes (the ranking and conservative terms
        compare the pulls of one scene)."""
        return bool(self.rank_weight or self.conservative)

    def to_dict(self) -> dict:
        return asdict(self)
