"""The tracked job of a search-and-choose variant: two trained models in one file, in MLflow.

The searcher and the chooser are ordinary model variants, each trained by its own job (for
example on different data, so that their errors are independent); this job only joins them
(``robe.model.pair``) with the variant's choice settings and logs the pairing as a run.
"""

from __future__ import annotations

import logging
from pathlib import Path

from robe.files import write_json
from robe.model.loading import load_model
from robe.model.network import ClothDynamics
from robe.model.pair import SearchChoose, save_pair
from robe.workflow.tracking import TrackingConfig, run, write_run

log = logging.getLogger(__name__)


def combine_pair(
    name: str,
    searcher_path: str | Path,
    chooser_path: str | Path,
    among: int,
    weight: float,
    tracking: TrackingConfig,
    out_model: str | Path,
    out_run: str | Path,
    out_metrics: str | Path,
) -> dict:
    """Join the two models into the variant ``name``'s file; write its metrics and run."""
    models = {}
    for role, path in (("searcher", searcher_path), ("chooser", chooser_path)):
        models[role] = load_model(path)
        if not isinstance(models[role], ClothDynamics):
            raise ValueError(f"{name}: the {role} {path} is not a single model")
    pair = SearchChoose(models["searcher"], models["chooser"], among, weight)
    roles = {"search_with": Path(searcher_path).parent.name}
    roles["choose_with"] = Path(chooser_path).parent.name
    metrics = {**roles, "among": pair.among, "weight": pair.weight}
    log.info(
        "%s: %s searches, %s chooses among %d (weight %.2f)",
        name,
        *roles.values(),
        pair.among,
        pair.weight,
    )
    tags = {"variant": name, "rule": "combine_pair", **roles}
    with run(tracking, f"train-{name}", tags=tags) as active:
        import mlflow

        mlflow.log_params({"variant": name, **metrics})
        save_pair(pair, out_model)
        mlflow.log_artifact(str(out_model))
        run_id = active.info.run_id
    write_json(out_metrics, metrics)
    write_run(out_run, run_id, name)
    return metrics
