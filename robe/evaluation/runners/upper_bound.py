"""The runner of the upper bounds measured in the simulator (``robe.evaluation.ceiling``):
the ceiling (CMA-ES on simulated outcomes) and the headroom (RoBE's best candidates
simulated), on the settled scene."""

from __future__ import annotations

import time
from dataclasses import replace

from robe.evaluation.runners.common import Rollout, failed


def run(job: Rollout) -> dict:
    """A ceiling or headroom row on the settled scene; one record."""
    from robe.evaluation import ceiling

    diag, cfg = job.params.diagnostics, job.planned
    t0 = time.perf_counter()
    try:
        if job.spec.method == "ceiling":
            budget = {
                "iterations": int(diag.get("iterations", ceiling.CEILING_ITERATIONS)),
                "population": int(diag.get("population", ceiling.CEILING_POPULATION)),
            }
            row = ceiling.ceiling_row(
                job.scene,
                job.scorer,
                job.target,
                replace(cfg, **budget),
                noise=tuple(float(s) for s in diag.get("noise", ())),
                noise_samples=int(diag.get("noise_samples", 4)),
            )
        else:
            k = int(diag.get("candidates", ceiling.HEADROOM_CANDIDATES))
            obs = job.observation()
            row = ceiling.headroom_row(job.artifact, job.scene, job.scorer, obs, job.target, cfg, k)
    except Exception as err:  # recorded and counted, never dropped
        return failed(job, "failed", err, t0)
    row = {**job.record, **row}
    # A grasp's validity where its outcome was scored, as for every method.
    row["grasp_valid"] = float(row["grasp_valid"]) if row["status"] == "ok" else float("nan")
    return {**row, "grasp_valid_step1": row["grasp_valid"]}
