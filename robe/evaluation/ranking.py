"""Whether a model orders actions as the simulator does: the offline figure of a model's
fitness to plan, on settled scenes of each distribution that the evaluation never uses.

Per scene (``settle_shard``'s ``ranking`` stream; rollout k has target ``TARGETS[k % 10]``),
K actions are each simulated and predicted:

* a fixed set, the same for every model and simulated once (``simulate_fixed``): the
  geometric rule's action, moves of ``radii`` metres from it in ``directions`` uniform
  directions of the 4-D action space, and ``random`` uniform actions whose grasp holds cloth;
* each model's own (``rank_variant``): its plan and the search's next-best distinct
  candidates (``candidates`` in all), simulated for that model only.

Each action's predicted F1 is the model's outcome scored as the planner scores a candidate;
its simulated F1 is the evaluation's score. ``figures`` reduces a model's rows to, per
distribution: the mean per-scene Spearman correlation; the order accuracy of pairs at least
``APART`` apart in simulated F1; the same over the good actions only (both within ``GOOD`` of
the scene's best, at least ``GOOD_APART`` apart), where the planner's choice is made; the
top-1 regret (the best simulated F1 among the K minus that of the action the model rates
highest); that pick's bias (predicted minus simulated F1) and its gain over the rule; and
the regret and pick bias among the fixed set alone, which the model's search never chose:
how far the pick's error is the model's own, and how far the search's, which seeks out
what the model over-rates.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pandas as pd

from robe.files import write_parquet
from robe.geometry.body import TARGETS
from robe.geometry.outcome import Scorer
from robe.planning.spec import DEFAULT_PLANNER
from robe.sim.distributions import DISTRIBUTIONS, make_scene
from robe.sim.scene import ClothExplodedError

log = logging.getLogger(__name__)

#: Pairs whose simulated F1 differ by at least this much count in the order accuracy.
APART = 0.1
#: The good actions: within this much of the scene's best simulated F1 ...
GOOD = 0.15
#: ... and pairs of them at least this far apart (nearer pairs are ties for planning).
GOOD_APART = 0.03
#: Draws of a random action before its grasp is given up on (the data collection's rule).
MAX_DRAWS = 200
ACTION = ["action_gx", "action_gy", "action_rx", "action_ry"]
#: Columns of the tables, in order.
FIGURES = (
    "scenes",
    "actions",
    "spearman",
    "order",
    "pairs",
    "good_order",
    "good_pairs",
    "regret",
    "regret_low",
    "regret_high",
    "pick_bias",
    "pick_gain",
    "pick_gain_low",
    "pick_gain_high",
    "fixed_regret",
    "fixed_pick_bias",
)
#: The actions every model is scored on alike (not searched for by the model).
FIXED_KINDS = ("rule", "move", "random")


class RankingError(ValueError):
    """A fixed-action file that does not belong to the scenes or settings asked for."""


@dataclass(frozen=True)
class RankingParams:
    """One distribution's measurement (config key ``ranking``)."""

    distribution: str
    scenes: int
    radii: tuple[float, ...] = (0.05, 0.10, 0.20)
    directions: int = 2
    random: int = 4
    candidates: int = 3
    planner: str = DEFAULT_PLANNER
    base_seed: int = 0
    plan: dict = field(default_factory=dict)
    sim: dict = field(default_factory=dict)

    def plan_config(self, seed: int):
        """The main planner's settings for a scene (seeded as the evaluation seeds it)."""
        from robe.planning.settings import PlanConfig, planner_settings

        cfg = replace(PlanConfig(**self.plan), **planner_settings(self.planner))
        return replace(cfg, seed=seed % 2**31)


def _scenes(params: RankingParams, scenes: str | Path):
    """(seeds, cloths) of the measurement's settled scenes, checked against the file."""
    from robe.evaluation.scenes import load_settled

    return load_settled(
        scenes, params.distribution, 0, params.base_seed, params.scenes, params.sim, "ranking"
    )


def _simulated(scene, scorer: Scorer, action: np.ndarray) -> tuple[float, bool]:
    """(simulated F1, grasp valid) of one action in a fork of the settled scene (NaN when
    the cloth explodes; such an action is left out of the figures)."""
    try:
        outcome = scene.apply(action)
    except ClothExplodedError:
        return float("nan"), False
    return scorer.score(scene.samples.points(outcome.cloth), action).f1, bool(outcome.grasp_valid)


def fixed_actions(scene, rule: np.ndarray, params: RankingParams, rng, low, high):
    """(actions (K, 4), kinds, radii) of the fixed set of one scene: the rule's action, its
    moves, and random actions with cloth under the grasp (clipped into [low, high])."""
    actions, kinds, radii = [rule], ["rule"], [0.0]
    for r in params.radii:
        u = rng.standard_normal((params.directions, 4))
        moved = np.clip(rule + r * u / np.linalg.norm(u, axis=1, keepdims=True), low, high)
        actions += list(moved)
        kinds += ["move"] * params.directions
        radii += [r] * params.directions
    for _ in range(params.random):
        for _ in range(MAX_DRAWS):
            a = rng.uniform(low, high)
            if scene.grasp_point(a[:2]) is not None:
                break
        actions.append(a)
        kinds.append("random")
        radii.append(np.nan)
    return np.array(actions), kinds, radii


def simulate_fixed(params: RankingParams, scenes: str | Path, out: str | Path) -> pd.DataFrame:
    """Simulate every scene's fixed set; write one row per action (Parquet)."""
    from robe.planning.cmaes import rule_action

    seeds, cloths = _scenes(params, scenes)
    rows, t0 = [], time.perf_counter()
    for k, (seed, cloth) in enumerate(zip(seeds, cloths, strict=True)):
        target = TARGETS[k % len(TARGETS)]
        low, high = params.plan_config(int(seed)).space()
        rng = np.random.default_rng([params.base_seed, DISTRIBUTIONS.index(params.distribution), k])
        with make_scene(params.distribution, int(seed), params.sim, cloth=cloth) as scene:
            rule = rule_action(scene.surface, scene.pose, target, low, high)
            actions, kinds, radii = fixed_actions(scene, rule, params, rng, low, high)
            scorer = Scorer(scene.surface, scene.pose, scene.body, target, reading="reference")
            for a, kind, radius in zip(actions, kinds, radii, strict=True):
                f1, valid = _simulated(scene, scorer, a)
                rows.append(_row(k, int(seed), target, kind, radius, a, f1, valid))
        _progress("fixed set", k, len(seeds), t0, rows[-len(actions) :])
    df = pd.DataFrame(rows)
    df.insert(0, "distribution", params.distribution)
    write_parquet(out, df)
    return df


def rank_variant(
    params: RankingParams,
    model_path: str | Path,
    scenes: str | Path,
    fixed: str | Path,
    out: str | Path,
) -> pd.DataFrame:
    """One model on every scene: the fixed set predicted, its plan and runners-up simulated
    and predicted; write one row per action with ``sim_f1`` and ``pred_f1`` (Parquet)."""
    import torch

    from robe.model.files import graph_settings
    from robe.model.loading import load_model
    from robe.planning.cmaes import plan
    from robe.planning.problem import Problem

    torch.set_num_threads(1)  # a forked rollout of a process whose thread pool ran can hang
    model = load_model(model_path)
    graph = graph_settings(model)
    seeds, cloths = _scenes(params, scenes)
    table = pd.read_parquet(fixed)
    if sorted(set(table["scene"])) != list(range(len(seeds))) or any(
        table.groupby("scene")["scene_seed"].first().to_numpy() != seeds
    ):
        raise RankingError(f"{fixed} was not simulated on the scenes of {scenes}: rebuild it")
    rows, t0 = [], time.perf_counter()
    for k, (seed, cloth) in enumerate(zip(seeds, cloths, strict=True)):
        target = TARGETS[k % len(TARGETS)]
        cfg = params.plan_config(int(seed))
        mine = table[table["scene"] == k]
        with make_scene(params.distribution, int(seed), params.sim, cloth=cloth) as scene:
            seen = scene.cloth if graph.observation == "vertices" else scene.surface
            res = plan(model, seen, scene.pose, scene.body, target, cfg, keep_search=True)
            found = res.search
            picked = found.actions[found.top(params.candidates)]
            problem = Problem(seen, scene.pose, scene.body, target, cfg, graph)
            scorer = Scorer(scene.surface, scene.pose, scene.body, target, reading="reference")
            own = []
            for j, a in enumerate(picked):
                f1, valid = _simulated(scene, scorer, a)
                kind = "plan" if j == 0 else "runner_up"
                own.append(_row(k, int(seed), target, kind, np.nan, a, f1, valid))
        own_rows = pd.DataFrame(own)
        own_rows.insert(0, "distribution", params.distribution)
        both = pd.concat([mine, own_rows], ignore_index=True)
        both["pred_f1"] = predicted_f1(model, problem, np.array(both[ACTION], dtype=float))
        rows.append(both)
        _progress("ranked", k, len(seeds), t0, own)
    df = pd.concat(rows, ignore_index=True)
    write_parquet(out, df)
    return df


def predicted_f1(model, problem, actions: np.ndarray) -> np.ndarray:
    """The model's predicted F1 of each action, as the planner reports a plan's: for an
    ensemble, the mean of its members' F1, each member's prediction scored on its own."""
    from robe.planning.problem import predict_population, predicted_coverage

    disp = predict_population(model, problem, actions)
    members = disp if disp.ndim == 4 else disp[None]  # (K, B, M, D)
    scored = [
        problem.score(actions, d, predicted_coverage(model, problem, actions, d)) for d in members
    ]
    f1 = [[problem.f1(a) for a in s[3]] for s in scored]
    return np.mean(f1, axis=0)


def _row(k, seed, target, kind, radius, action, f1, valid) -> dict:
    return {
        "scene": k,
        "scene_seed": seed,
        "target": target,
        "kind": kind,
        "radius": float(radius),
        **{c: float(v) for c, v in zip(ACTION, action, strict=True)},
        "sim_f1": float(f1),
        "grasp_valid": valid,
    }


def _progress(what: str, k: int, n: int, t0: float, rows: list[dict]) -> None:
    elapsed = time.perf_counter() - t0
    f1s = ", ".join(f"{r['kind']} {r['sim_f1']:.2f}" for r in rows)
    log.info(
        "%s: scene %d/%d (%s): %s; %.0f s elapsed, ~%.0f s left",
        what,
        k + 1,
        n,
        rows[0]["target"] if rows else "",
        f1s,
        elapsed,
        elapsed / (k + 1) * (n - k - 1),
    )


def scene_figures(g: pd.DataFrame) -> dict:
    """One scene's figures (``figures``' columns, before averaging)."""
    g = g[np.isfinite(g["sim_f1"])]
    sim, pred = g["sim_f1"].to_numpy(), g["pred_f1"].to_numpy()
    i, j = np.triu_indices(len(g), 1)
    ds, dp = sim[i] - sim[j], pred[i] - pred[j]
    right = np.sign(ds) == np.sign(dp)
    apart = np.abs(ds) >= APART
    good = (sim[i] >= sim.max() - GOOD) & (sim[j] >= sim.max() - GOOD) & (np.abs(ds) >= GOOD_APART)
    pick = int(np.argmax(pred))  # the first of equals, as the planner keeps it
    rule = sim[(g["kind"] == "rule").to_numpy()]
    spread = np.ptp(sim) > 0 and np.ptp(pred) > 0
    return {
        "actions": len(g),
        "spearman": float(pd.Series(pred).corr(pd.Series(sim), method="spearman"))
        if spread
        else np.nan,
        "right": int(right[apart].sum()),
        "pairs": int(apart.sum()),
        "good_right": int(right[good].sum()),
        "good_pairs": int(good.sum()),
        "regret": float(sim.max() - sim[pick]),
        "pick_bias": float(pred[pick] - sim[pick]),
        "pick_gain": float(sim[pick] - rule[0]) if len(rule) else np.nan,
    }


def figures(df: pd.DataFrame, seed: int = 0, resamples: int = 2000) -> pd.DataFrame:
    """Per distribution (rows in the paper's order) the figures of one model's rows; the
    regret's and the pick's gain's 95% intervals by resampling scenes (seeded)."""
    out = []
    for dist in [d for d in DISTRIBUTIONS if d in set(df["distribution"])]:
        per = pd.DataFrame(
            [scene_figures(g) for _, g in df[df["distribution"] == dist].groupby("scene")]
        )
        rng = np.random.default_rng([seed, DISTRIBUTIONS.index(dist)])
        idx = rng.integers(0, len(per), size=(resamples, len(per)))
        row = {
            "distribution": dist,
            "scenes": len(per),
            "actions": float(per["actions"].mean()),
            "spearman": float(per["spearman"].mean()),
            "order": _ratio(per["right"].sum(), per["pairs"].sum()),
            "pairs": int(per["pairs"].sum()),
            "good_order": _ratio(per["good_right"].sum(), per["good_pairs"].sum()),
            "good_pairs": int(per["good_pairs"].sum()),
            "pick_bias": float(per["pick_bias"].mean()),
        }
        fixed = df[(df["distribution"] == dist) & df["kind"].isin(FIXED_KINDS)]
        alone = pd.DataFrame([scene_figures(g) for _, g in fixed.groupby("scene")])
        row["fixed_regret"] = float(alone["regret"].mean())
        row["fixed_pick_bias"] = float(alone["pick_bias"].mean())
        for key in ("regret", "pick_gain"):
            values = per[key].to_numpy()
            boot = np.nanmean(values[idx], axis=1)
            row[key] = float(np.nanmean(values))
            row[f"{key}_low"], row[f"{key}_high"] = (
                float(v) for v in np.quantile(boot, [0.025, 0.975])
            )
        out.append(row)
    return pd.DataFrame(out, columns=["distribution", *FIGURES])


def _ratio(right: int, pairs: int) -> float:
    return float(right / pairs) if pairs else float("nan")
