"""The tracked job of a model variant read from a file (``models.<name>.file``) instead of
trained: the shipped model, or one trained elsewhere, evaluated like any variant.

The file is checked by loading it (``robe.model.loading.load_model``: ours, or a one-line
error), copied in byte for byte and logged as its own MLflow run, so evaluation runs link to
it as to a trained variant. Its metrics are those of the ``<stem>.metrics.json`` beside it
(``robe/shipped/`` keeps one per model), or empty.
"""

from __future__ import annotations

import hashlib
import json
import logging
from pathlib import Path

from robe.files import write_bytes, write_json
from robe.model.loading import load_model
from robe.workflow.tracking import TrackingConfig, run, write_run

log = logging.getLogger(__name__)


def _measure(model, dataset) -> dict:
    """A model's figures on held-out samples: a displacement model's (``quality``), or a
    coverage model's head beside its trunk's hard coverage (``agreement``)."""
    if hasattr(model, "head"):
        from robe.model.coverage_training import agreement, examples

        k = model.head.config.neighbours
        return agreement(model.head, examples(model.trunk, dataset, k))
    from robe.model.quality import quality

    return quality(model, dataset)


def import_model(
    name: str,
    source: str | Path,
    tracking: TrackingConfig,
    out_model: str | Path,
    out_run: str | Path,
    out_metrics: str | Path,
    heldout: dict[str, str | Path] | None = None,
) -> dict:
    """Check, copy and log the model file ``source`` as variant ``name``; its metrics
    (``heldout``: distribution -> manifest of held-out samples to measure it on)."""
    source = Path(source)
    model = load_model(source)  # raises naming the file when it is not a model of ours
    data = source.read_bytes()
    sidecar = source.with_name(f"{source.stem}.metrics.json")
    metrics = {"file_metrics": json.loads(sidecar.read_text())} if sidecar.is_file() else {}
    if heldout:
        from robe.data.dataset import ClothGraphDataset
        from robe.model.files import graph_settings

        graph = graph_settings(model)
        for dist, path in heldout.items():
            if dist != "training":  # the file's own training data is unknown: no test split
                metrics[dist] = _measure(model, ClothGraphDataset(path, "all", graph))
    digest = hashlib.sha256(data).hexdigest()
    log.info("%s: %s (%d bytes, sha256 %s)", name, source, len(data), digest[:12])
    tags = {"variant": name, "rule": "import_model"}
    with run(tracking, f"train-{name}", tags=tags) as active:
        import mlflow

        mlflow.log_params({"variant": name, "file": str(source), "sha256": digest})
        mlflow.log_metrics(
            {
                f"{d}.{k}": v
                for d, m in metrics.items()
                if d != "file_metrics"
                for k, v in m.items()
                if isinstance(v, float | int)
            }
        )
        write_bytes(out_model, data)
        mlflow.log_artifact(str(out_model))
        run_id = active.info.run_id
    write_json(out_metrics, metrics)
    write_run(out_run, run_id, name)
    return metrics
