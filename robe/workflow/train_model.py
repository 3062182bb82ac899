"""The tracked job of one model variant: data, model, training, quality metrics, MLflow.

Outputs (Snakemake owns them; MLflow indexes them): ``model.pt`` (the checkpoint of the
kept epoch), ``run.json`` (the MLflow run id, for evaluation runs to link to) and
``metrics.json`` (final metrics, including model quality beyond MSE). Every epoch logs
the validation split's F1 error and bias beside its loss; ``train.select`` says which of
the two picks the checkpoint.
"""

from __future__ import annotations

import logging
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import ClassVar

import numpy as np

from robe.data.dataset import ClothGraphDataset, normalisation_stats
from robe.data.graph import GraphSettings
from robe.files import write_json
from robe.model.files import save_model
from robe.model.network import ClothDynamics, ModelConfig
from robe.model.quality import f1_agreement, quality
from robe.model.settings import TrainConfig
from robe.model.training import seed_everything, train
from robe.workflow.tracking import TrackingConfig, run, write_run

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class VariantParams:
    """A model variant (config key ``models.<name>``) merged with the ``train`` defaults and
    the workflow's ``graph`` settings (voxel, radius). What the graphs hold (mode,
    observation, body, bed) lives in ``graph`` alone, so the data and the network read one
    copy."""

    name: str
    features: str = "absolute"
    train_samples: int | None = None
    hidden: int | None = None
    steps: int | None = None
    train: TrainConfig = field(default_factory=TrainConfig)
    graph: GraphSettings = field(default_factory=GraphSettings)

    GRAPH_KEYS: ClassVar[set[str]] = {"mode", "observation", "body", "bed", "radius"}
    KEYS: ClassVar[set[str]] = {"features", "train_samples", "hidden", "steps"} | GRAPH_KEYS

    @classmethod
    def from_config(
        cls, name: str, variant: dict, train_defaults: dict, graph: dict | None = None
    ) -> VariantParams:
        train_cfg = {**train_defaults, **{k: v for k, v in variant.items() if k not in cls.KEYS}}
        own = {k: v for k, v in variant.items() if k in cls.KEYS - cls.GRAPH_KEYS}
        # A variant's own graph keys (its edge radius among them) override the workflow's;
        # its voxels stay the workflow's: the F-score's cover radius is tied to them.
        settings = GraphSettings.from_dict(
            {**(graph or {}), **{k: v for k, v in variant.items() if k in cls.GRAPH_KEYS}}
        )
        return cls(name=name, train=TrainConfig(**train_cfg), graph=settings, **own)

    @property
    def mode(self) -> str:
        return self.graph.mode

    def model_config(self) -> ModelConfig:
        cfg = ModelConfig(graph=self.graph, features=self.features)
        over = {k: v for k, v in (("hidden", self.hidden), ("steps", self.steps)) if v}
        return ModelConfig.from_dict({**cfg.to_dict(), **over})


def initial_model(params: VariantParams) -> ClothDynamics:
    """The variant's untrained network, its weights drawn from the training seed.

    torch seeds its global generator differently in every process, so weights drawn without
    this would make two runs of one configuration train different models."""
    seed_everything(params.train.seed)
    return ClothDynamics(params.model_config())


def train_variant(
    params: VariantParams,
    manifest: str | Path,
    heldout: dict[str, str | Path],
    tracking: TrackingConfig,
    out_model: str | Path,
    out_run: str | Path,
    out_metrics: str | Path,
) -> dict:
    """Train one variant, log it to MLflow, write the three outputs."""
    t0 = time.perf_counter()
    graph = params.graph
    # The coverage losses need the body points (and the pair term each graph's scene).
    points = params.train.coverage_weight > 0 or params.train.pair_weight > 0
    train_set = ClothGraphDataset(
        manifest, "train", graph, limit=params.train_samples, points=points
    )
    val_set = ClothGraphDataset(manifest, "val", graph)
    test_set = ClothGraphDataset(manifest, "test", graph)
    log.info(
        "%s: %d train / %d val / %d test graphs (%s)",
        params.name,
        len(train_set),
        len(val_set),
        len(test_set),
        params.mode,
    )
    model = initial_model(params)
    # Normalisation statistics of this variant's own training graphs and node features.
    model.set_normalisation(normalisation_stats(list(train_set), model.feature_map))

    tags = {
        "variant": params.name,
        "rule": "train_model",
        "mode": params.mode,
        "observation": graph.observation,
        "features": params.features,
    }
    with run(tracking, f"train-{params.name}", tags=tags) as active:
        import mlflow

        mlflow.log_params(
            {
                "variant": params.name,
                "mode": params.mode,
                "observation": graph.observation,
                "train_graphs": len(train_set),
                **{k: v for k, v in params.model_config().to_dict().items() if k != "graph"},
                **{f"graph.{k}": v for k, v in graph.to_dict().items()},
                **{f"train.{k}": v for k, v in asdict(params.train).items()},
            }
        )

        def on_epoch(record: dict) -> None:
            logged = ("train_loss", "val_loss", "val_f1_error", "val_f1_bias")
            mlflow.log_metrics({k: record[k] for k in logged}, step=int(record["epoch"]))
            log.info(
                "epoch %d/%d train %.5f val %.5f, F1 error %.4f (%.1f s)",
                record["epoch"],
                params.train.epochs,
                record["train_loss"],
                record["val_loss"],
                record["val_f1_error"],
                record["seconds"],
            )

        result = train(
            model,
            train_set,
            val_set,
            params.train,
            on_epoch=on_epoch,
            val_f1=lambda m: f1_agreement(m, val_set),
        )  # leaves the model holding the kept epoch's weights
        model.cpu()
        save_model(model, out_model)
        metrics = {
            "best_epoch": result.best_epoch,
            "best_val_loss": result.best_val_loss,
            "selected_by": params.train.select,
            "val_f1_error": result.history[result.best_epoch - 1]["val_f1_error"],
            "train_seconds": round(time.perf_counter() - t0, 1),
            "test": quality(model, test_set),
        }
        for dist, path in heldout.items():
            if dist != "training":  # its test split is "test" above; the others: every sample
                metrics[dist] = quality(model, ClothGraphDataset(path, "all", graph))
        flat = {k: metrics[k] for k in ("best_val_loss", "best_epoch", "val_f1_error")}
        for section in [k for k in metrics if isinstance(metrics[k], dict)]:
            flat.update(
                {
                    f"{section}.{k}": v
                    for k, v in metrics[section].items()
                    if isinstance(v, float | int) and np.isfinite(v)
                }
            )
        mlflow.log_metrics(flat)
        mlflow.log_artifact(str(out_model))
        run_id = active.info.run_id
    write_json(out_metrics, metrics)
    write_run(out_run, run_id, params.name)
    log.info(
        "%s done: best epoch %d, val %.5f, run %s",
        params.name,
        result.best_epoch,
        result.best_val_loss,
        run_id,
    )
    return metrics
