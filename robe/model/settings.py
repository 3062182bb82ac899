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
