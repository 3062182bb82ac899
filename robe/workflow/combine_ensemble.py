"""The tracked job of an ensemble variant: its members in one file, calibrated, in MLflow.

The members are ordinary model variants trained by their own jobs (one per seed). Their
interval is calibrated on the training distribution's validation split (the widening of the
members' 10-90% range that covers 80% of the simulated F1 there), then reported on the test
split and on every held-out distribution (``metrics.json``: how often the simulated F1 fell
inside, the interval's width, the mean predicted - simulated F1).
"""

from __future__ import annotations

import logging
from pathlib import Path

from robe.data.dataset import ClothGraphDataset
from robe.files import write_json
from robe.model.ensemble import Ensemble, fit_scale, save_ensemble
from robe.model.files import graph_settings
from robe.model.loading import load_model
from robe.model.quality import calibration, member_f1
from robe.workflow.tracking import TrackingConfig, run, write_run

log = logging.getLogger(__name__)


def combine_ensemble(
    name: str,
    member_paths: list[str | Path],
    manifest: str | Path,
    heldout: dict[str, str | Path],
    tracking: TrackingConfig,
    out_model: str | Path,
    out_run: str | Path,
    out_metrics: str | Path,
) -> dict:
    """Build, calibrate and save the ensemble ``name``; write its metrics and run."""
    members = [load_model(p) for p in member_paths]
    graph = graph_settings(members[0])
    val = ClothGraphDataset(manifest, "val", graph)
    scale = fit_scale(*member_f1(members, val))
    ensemble = Ensemble(members, scale)
    log.info(
        "%s: %d members, interval widened x%.2f to cover 80%% of validation",
        name,
        len(members),
        scale,
    )
    metrics = {
        "members": len(members),
        "scale": scale,
        "test": calibration(ensemble, ClothGraphDataset(manifest, "test", graph)),
    }
    for dist, path in heldout.items():
        if dist != "training":
            metrics[dist] = calibration(ensemble, ClothGraphDataset(path, "all", graph))
    tags = {"variant": name, "rule": "combine_ensemble", "members": str(len(members))}
    with run(tracking, f"train-{name}", tags=tags) as active:
        import mlflow

        mlflow.log_params({"variant": name, "members": ", ".join(map(str, member_paths))})
        mlflow.log_metrics(
            {
                "scale": scale,
                **{
                    f"{d}.{k}": v
                    for d, m in metrics.items()
                    if isinstance(m, dict)
                    for k, v in m.items()
                },
            }
        )
        save_ensemble(ensemble, out_model)
        mlflow.log_artifact(str(out_model))
        run_id = active.info.run_id
    write_json(out_metrics, metrics)
    write_run(out_run, run_id, name)
    return metrics
