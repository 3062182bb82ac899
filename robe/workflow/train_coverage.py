"""The tracked job of a coverage-model variant: a coverage head trained on a trunk's
predictions (``robe.model.point_coverage``), logged to MLflow.

The variant names its trunk (``coverage_of``, a variant of displacement models) and the
dataset the head learns from: by default the trunk's own training data (its train split to
fit, its validation split to keep an epoch); with ``coverage_shards`` random training shards
of its own, which the trunk never saw (numbered after the trunk's). Metrics: the head's
cross-entropy and expected-F1 error beside the trunk's hard F1 error, on the head's
validation split, the trunk's test split and every held-out distribution.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field
from pathlib import Path

from robe.data.dataset import ClothGraphDataset
from robe.files import write_json
from robe.model.coverage_training import agreement, examples, finds, finds_gap, train_head
from robe.model.files import graph_settings
from robe.model.loading import load_model
from robe.model.network import ClothDynamics
from robe.model.point_coverage import save_coverage
from robe.model.settings import HeadConfig, HeadTrainConfig
from robe.workflow.tracking import TrackingConfig, run, write_run

log = logging.getLogger(__name__)

#: A coverage variant's keys (besides ``coverage_of``, its kind's mark).
HEAD_KEYS = frozenset(HeadConfig.__dataclass_fields__)
TRAIN_KEYS = frozenset(HeadTrainConfig.__dataclass_fields__)


@dataclass(frozen=True)
class CoverageParams:
    """A coverage variant's head and training settings (config ``models.<name>``)."""

    name: str
    head: HeadConfig = field(default_factory=HeadConfig)
    train: HeadTrainConfig = field(default_factory=HeadTrainConfig)

    @classmethod
    def from_spec(cls, name: str, spec: dict) -> CoverageParams:
        """From the variant's config entry; keys of neither settings are the workflow's (the
        config check refuses any a coverage variant does not take)."""
        head = HeadConfig(**{k: spec[k] for k in HEAD_KEYS & set(spec)})
        train = HeadTrainConfig(**{k: spec[k] for k in TRAIN_KEYS & set(spec)})
        return cls(name, head, train)


def _rule(pose, cloud, target: str):
    """The geometric rule's metric action, where the warm-started planner starts."""
    from robe.baselines.geometric import geometric_action

    return geometric_action(pose, cloud, target).action


def train_coverage(
    params: CoverageParams,
    trunk_path: str | Path,
    manifest: str | Path,
    heldout: dict[str, str | Path],
    tracking: TrackingConfig,
    out_model: str | Path,
    out_run: str | Path,
    out_metrics: str | Path,
) -> dict:
    """Train the head on ``manifest``'s train split (the kept epoch by its val split) on the
    trunk's predictions; measure it on ``heldout`` (distribution -> manifest; training's
    test split, every sample of the others); write the three outputs."""
    t0 = time.perf_counter()
    trunk = load_model(trunk_path)
    if not isinstance(trunk, ClothDynamics):
        raise ValueError(f"{params.name}: the trunk {trunk_path} is not a single model")
    graph = graph_settings(trunk)
    if graph.mode != "2d":
        raise ValueError(f"{params.name}: a coverage head reads a 2D trunk's nodes")
    k, cfg = params.head.neighbours, params.train
    fit_set = ClothGraphDataset(manifest, "train", graph)
    fit = examples(trunk, fit_set, k)
    val = examples(trunk, ClothGraphDataset(manifest, "val", graph), k)
    log.info("%s: %d train / %d val samples of %s", params.name, len(fit), len(val), manifest)
    found = None
    if cfg.conservative:
        found = finds(trunk, fit_set, fit, k, cfg.finds, cfg.finds_sigma, cfg.seed, _rule)
        log.info(
            "%s: %d candidates on %d scenes", params.name, found.edge.shape[:3].numel(), len(found)
        )
    tags = {"variant": params.name, "rule": "train_coverage", "trunk": Path(trunk_path).parent.name}
    with run(tracking, f"train-{params.name}", tags=tags) as active:
        import mlflow

        mlflow.log_params(
            {
                "variant": params.name,
                "trunk": tags["trunk"],
                "train_samples": len(fit),
                **{f"head.{k}": v for k, v in params.head.__dict__.items()},
                **{f"train.{k}": v for k, v in params.train.to_dict().items()},
            }
        )

        def on_epoch(record: dict) -> None:
            mlflow.log_metrics(
                {k: record[k] for k in ("train_loss", "val_loss")}, step=record["epoch"]
            )
            log.info(
                "epoch %d/%d train %.4f val %.4f (%.1f s)",
                record["epoch"],
                params.train.epochs,
                record["train_loss"],
                record["val_loss"],
                record["seconds"],
            )

        model, history = train_head(trunk, fit, val, params.head, cfg, on_epoch, found)
        best = min(history, key=lambda r: r["val_loss"])
        metrics = {
            "trunk": tags["trunk"],
            "best_epoch": best["epoch"],
            "best_val_loss": best["val_loss"],
            "fit": agreement(model.head, fit),  # the trunk's error on what it trained on
            "val": agreement(model.head, val),
        }
        if found is not None:
            # How much higher than the data the head rates what the planner would pick.
            metrics["fit"]["pick_gap"] = finds_gap(model.head, fit, found)
        for dist, path in heldout.items():
            split = "test" if dist == "training" else "all"
            ex = examples(trunk, ClothGraphDataset(path, split, graph), k)
            metrics["test" if dist == "training" else dist] = agreement(model.head, ex)
        metrics["train_seconds"] = round(time.perf_counter() - t0, 1)
        flat = {
            f"{section}.{key}": value
            for section, values in metrics.items()
            if isinstance(values, dict)
            for key, value in values.items()
        }
        mlflow.log_metrics({"best_val_loss": best["val_loss"], **flat})
        save_coverage(model, out_model)
        mlflow.log_artifact(str(out_model))
        run_id = active.info.run_id
    write_json(out_metrics, metrics)
    write_run(out_run, run_id, params.name)
    log.info("%s done: best epoch %d, val %.4f", params.name, best["epoch"], best["val_loss"])
    return metrics
