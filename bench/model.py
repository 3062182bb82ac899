"""Speed and accuracy of the default dynamics model against the reference-sized one.

Run: .venv/bin/python bench/model.py [--epochs 12] [--train 160] [--lrs 2e-3,3e-3]
Everything on one thread (about 2.5 minutes on an idle core). Two synthetic tasks built with
`robe.data.graph.build_graph` at d = 0.06 m:

    timing    the whole blanket: a 1.25 x 1.7 m sheet on a jittered 4.5 cm grid centred
              at y = 0.2 (1,064 nodes, ~4,500 directed edges);
    accuracy  the same cloth and field on a 0.45 x 0.675 m patch (176 nodes, ~700 edges),
              so that the reference-sized model gets a few hundred Adam steps within the
              benchmark's budget.

The displacement field (`synthetic_sample`) depends on the action: the cloth near the grasp
is carried to the release, the cloth behind it dragged part of the way. For the default
config and the reference size (hidden 128, 3-layer MLPs, concatenated edge input; both with
our normalisation and LayerNorm) it reports

    forward_ms          `predict` on one whole-blanket graph, median
    forward8_ms         `predict_actions` with 8 actions on that graph, median (also timed
                        on the blanket at 5 cm spacing, 910 nodes and ~3,500 edges, the
                        size of the real 5 cm-voxel graphs: forward8_ms_5cm_grid)
    train_graphs_per_s  whole-blanket graphs per second of forward + backward + Adam step,
                        batch of 16
    val_loss            normalised validation MSE (best epoch) after the same budget: same
                        epochs, split, batch, seed and initial weights, each peak lr of
                        --lrs tried for both models and the better one kept (the two sizes
                        prefer different rates; the reference diverged at 5e-3)
    val_loss_longer     the default trained --longer (3) times as many epochs at its better
                        lr, which still takes less time than the reference's run
                        (train_seconds, train_seconds_reference, train_seconds_longer)

Prints human-readable lines, then as the last line one JSON object. Targets: training
throughput >= 5x the reference at equal or better validation loss; forward8_ms <= 25.
`--candidates` adds other sizes to the comparison (printed only, not in the JSON).
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import replace

import numpy as np
import torch
from torch_geometric.data import Batch, Data

from robe.data.dataset import normalisation_stats
from robe.data.graph import build_graph
from robe.model.network import ClothDynamics, ModelConfig
from robe.model.settings import TrainConfig
from robe.model.training import displacement_errors, seed_everything, train

FORWARD8_TARGET_MS = 25.0
SPEEDUP_TARGET = 5.0
BLANKET = (1.25, 1.7)  # metres, the simulated blanket
PATCH = (0.45, 0.675)  # metres, the accuracy task's cloth


def synthetic_sample(
    rng: np.random.Generator, size: tuple[float, float] = BLANKET, spacing: float = 0.045
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One (pos (M, 2), action (4,), displacement (M, 2)) sample.

    pos: a size[0] x size[1] m sheet on a `spacing` grid centred at (0, 0.2), turned by up
    to 5 degrees, shifted by up to 2 cm and jittered by 2 mm. action: grasp on a random node
    (plus 1 cm noise), release within 40 cm of it in x and y. displacement: with
    v = release - grasp, u = v / |v|, d the distance to the grasp and s, t the coordinates
    along and across u,
        y = v * (exp(-(d / 0.2)^2) + 0.4 b),
        b = exp(-(t / 0.12)^2) sigmoid(-s / 0.03) exp(min(s, 0) / 0.35):
    a Gaussian patch carried to the release plus a tail dragged behind it.
    """
    half_w, half_h = size[0] / 2, size[1] / 2
    gx, gy = np.meshgrid(
        np.arange(-half_w, half_w + 1e-4, spacing), np.arange(-half_h, half_h + 1e-4, spacing)
    )
    p = np.stack([gx.ravel(), gy.ravel()], axis=1)
    p += rng.normal(scale=0.002, size=p.shape)
    yaw = np.deg2rad(rng.uniform(-5, 5))
    rot = np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]])
    p = p @ rot.T + np.array([0.0, 0.2]) + rng.uniform(-0.02, 0.02, size=2)
    grasp = p[rng.integers(len(p))] + rng.normal(scale=0.01, size=2)
    release = grasp + rng.uniform(-0.4, 0.4, size=2)
    v = release - grasp
    u = v / max(np.linalg.norm(v), 1e-9)
    rel = p - grasp
    d = np.linalg.norm(rel, axis=1)
    s = rel @ u
    t = rel @ np.array([-u[1], u[0]])
    behind = np.exp(-((t / 0.12) ** 2)) / (1 + np.exp(s / 0.03)) * np.exp(np.minimum(s, 0) / 0.35)
    w = np.exp(-((d / 0.2) ** 2)) + 0.4 * behind
    return p, np.concatenate([grasp, release]), w[:, None] * v[None, :]


def synthetic_graphs(
    n: int, seed: int, size: tuple[float, float] = BLANKET, spacing: float = 0.045
) -> list[Data]:
    """`n` graphs (d = 0.06 m) of `synthetic_sample`s drawn from `seed`."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        pos, action, y = synthetic_sample(rng, size, spacing)
        out.append(build_graph(pos, action, radius=0.06, target=y))
    return out


def _median_ms(fn, repeats: int, warmup: int = 2) -> float:
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1e3 * float(np.median(times))


def train_once(
    cfg: ModelConfig, train_set: list[Data], val_set: list[Data], tcfg: TrainConfig
) -> dict[str, float]:
    """Train a fresh model (initial weights from tcfg.seed); its best validation loss, mean
    displacement errors and training seconds."""
    seed_everything(tcfg.seed)
    model = ClothDynamics(cfg)
    model.set_normalisation(normalisation_stats(train_set))
    t0 = time.perf_counter()
    result = train(model, train_set, val_set, tcfg)
    seconds = time.perf_counter() - t0
    errors = displacement_errors(model, val_set)
    return {
        "lr": tcfg.lr,
        "epochs": tcfg.epochs,
        "val_loss": result.best_val_loss,
        "moved_err_m": errors["moved"],
        "unmoved_err_m": errors["unmoved"],
        "seconds": seconds,
    }


def measure(
    cfg: ModelConfig,
    timing_set: list[Data],
    train_set: list[Data],
    val_set: list[Data],
    tcfgs: list[TrainConfig],
    repeats: int,
) -> dict:
    """Speed (on `timing_set`, whole-blanket graphs) and trained accuracy (on the patch
    task's `train_set` / `val_set`, once per training config) of one model config."""
    stats = normalisation_stats(train_set)
    seed_everything(0)
    model = ClothDynamics(cfg)
    model.set_normalisation(stats)
    graph = timing_set[0]
    actions = torch.stack([g.action[0] for g in timing_set[:8]])
    forward_ms = _median_ms(lambda: model.predict(graph), repeats)
    forward8_ms = _median_ms(lambda: model.predict_actions(graph, actions), repeats)
    small = timing_set[-1]  # a 5 cm grid, the size of the real 5 cm-voxel graphs
    forward8_small_ms = _median_ms(lambda: model.predict_actions(small, actions), repeats)

    batch = Batch.from_data_list(timing_set[:16])
    opt = torch.optim.Adam(model.parameters(), lr=1e-4)

    def step() -> None:
        opt.zero_grad()
        model.loss(batch).backward()
        opt.step()

    step_ms = _median_ms(step, repeats=2, warmup=1)

    runs = [train_once(cfg, train_set, val_set, tcfg) for tcfg in tcfgs]
    best = min(runs, key=lambda r: r["val_loss"])
    return {
        "params": sum(p.numel() for p in model.parameters()),
        "forward_ms": forward_ms,
        "forward8_ms": forward8_ms,
        "forward8_small_ms": forward8_small_ms,
        "train_graphs_per_s": 1e3 * batch.num_graphs / step_ms,
        "runs": runs,
        "best": best,
    }


def _lines(name: str, r: dict) -> list[str]:
    head = (
        f"{name}: {r['params']} parameters; forward {r['forward_ms']:.1f} ms, forward8 "
        f"{r['forward8_ms']:.1f} ms ({r['forward8_small_ms']:.1f} ms on the 5 cm grid), "
        f"training {r['train_graphs_per_s']:.1f} graphs/s"
    )
    out = [head]
    for run in r["runs"]:
        out.append(
            f"    lr {run['lr']:.0e}: val loss {run['val_loss']:.4f}, mean error moved "
            f"{100 * run['moved_err_m']:.2f} cm, unmoved {100 * run['unmoved_err_m']:.2f} cm "
            f"({run['seconds']:.0f} s training)"
        )
    return out


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--epochs", type=int, default=12)
    parser.add_argument("--train", type=int, default=160, help="training graphs (patch task)")
    parser.add_argument("--val", type=int, default=32, help="validation graphs (patch task)")
    parser.add_argument("--batch", type=int, default=4, help="training batch (patch task)")
    parser.add_argument(
        "--lrs", default="2e-3,3e-3", help="peak learning rates tried for every model (cosine)"
    )
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--longer", type=int, default=3, help="epoch factor of the default's equal-time run"
    )
    parser.add_argument("--repeats", type=int, default=10, help="timing repeats")
    parser.add_argument("--candidates", action="store_true", help="also compare other sizes")
    args = parser.parse_args(argv)

    torch.set_num_threads(1)
    timing_set = synthetic_graphs(16, seed=0, size=BLANKET)
    timing_set.append(synthetic_graphs(1, seed=3, size=BLANKET, spacing=0.05)[0])
    train_set = synthetic_graphs(args.train, seed=1, size=PATCH)
    val_set = synthetic_graphs(args.val, seed=2, size=PATCH)
    lrs = [float(x) for x in args.lrs.split(",")]
    tcfgs = [
        TrainConfig(
            epochs=args.epochs,
            batch_size=args.batch,
            lr=lr,
            schedule="cosine",
            seed=args.seed,
            device="cpu",
        )
        for lr in lrs
    ]
    g, p, q = timing_set[0], train_set[0], timing_set[-1]
    print(
        f"timing: whole-blanket graphs, {g.num_nodes} nodes, {g.num_edges} edges (5 cm grid: "
        f"{q.num_nodes} nodes, {q.num_edges} edges); accuracy: "
        f"{len(train_set)} train / {len(val_set)} val patch graphs, {p.num_nodes} nodes, "
        f"{p.num_edges} edges, {args.epochs} epochs, batch {args.batch}, lr {args.lrs} "
        "(cosine to lr / 10, best kept); one thread"
    )
    configs = {"default": ModelConfig(), "reference": ModelConfig.reference()}
    if args.candidates:
        configs |= {
            "reference size, factorised": ModelConfig(hidden=128, edge_hidden=None, mlp_layers=3),
            "hidden 64, edge 64": ModelConfig(hidden=64, edge_hidden=64),
            "hidden 64, edge 32": ModelConfig(hidden=64, edge_hidden=32),
            "hidden 48, edge 24": ModelConfig(hidden=48, edge_hidden=24),
            "hidden 32, edge 16": ModelConfig(hidden=32, edge_hidden=16),
        }
    results = {}
    for name, cfg in configs.items():
        results[name] = measure(cfg, timing_set, train_set, val_set, tcfgs, args.repeats)
        print("\n".join(_lines(name, results[name])), flush=True)

    d, r = results["default"], results["reference"]
    speedup = d["train_graphs_per_s"] / r["train_graphs_per_s"]
    best_cfg = tcfgs[[x["lr"] for x in d["runs"]].index(d["best"]["lr"])]
    longer = train_once(
        ModelConfig(),
        train_set,
        val_set,
        replace(best_cfg, epochs=best_cfg.epochs * args.longer),
    )
    print(
        f"default, {longer['epochs']} epochs at lr {longer['lr']:.0e}: val loss "
        f"{longer['val_loss']:.4f} in {longer['seconds']:.0f} s (the reference's "
        f"{r['best']['epochs']} epochs: {r['best']['val_loss']:.4f} in "
        f"{r['best']['seconds']:.0f} s)"
    )
    summary = {
        "train_graphs_per_s": round(d["train_graphs_per_s"], 2),
        "train_graphs_per_s_reference": round(r["train_graphs_per_s"], 2),
        "speedup": round(speedup, 2),
        "forward_ms": round(d["forward_ms"], 2),
        "forward_ms_reference": round(r["forward_ms"], 2),
        "forward8_ms": round(d["forward8_ms"], 2),
        "forward8_ms_reference": round(r["forward8_ms"], 2),
        "forward8_ms_5cm_grid": round(d["forward8_small_ms"], 2),
        "val_loss": round(d["best"]["val_loss"], 5),
        "val_loss_reference": round(r["best"]["val_loss"], 5),
        "val_loss_by_lr": {f"{x['lr']:g}": round(x["val_loss"], 5) for x in d["runs"]},
        "val_loss_by_lr_reference": {f"{x['lr']:g}": round(x["val_loss"], 5) for x in r["runs"]},
        "train_seconds": round(d["best"]["seconds"], 1),
        "train_seconds_reference": round(r["best"]["seconds"], 1),
        "val_loss_longer": round(longer["val_loss"], 5),
        "epochs_longer": longer["epochs"],
        "train_seconds_longer": round(longer["seconds"], 1),
        "moved_err_cm": round(100 * d["best"]["moved_err_m"], 3),
        "moved_err_cm_reference": round(100 * r["best"]["moved_err_m"], 3),
        "nodes": g.num_nodes,
        "edges": g.num_edges,
        "nodes_5cm_grid": timing_set[-1].num_nodes,
        "edges_5cm_grid": timing_set[-1].num_edges,
        "epochs": args.epochs,
        "config": ModelConfig().to_dict(),
    }
    ok_speed = speedup >= SPEEDUP_TARGET
    rel = summary["val_loss"] / summary["val_loss_reference"] - 1
    ok_acc = rel <= 0
    ok_f8 = d["forward8_ms"] <= FORWARD8_TARGET_MS
    print(
        f"training speedup {speedup:.1f}x (target >= {SPEEDUP_TARGET:.0f}x: "
        f"{'ok' if ok_speed else 'MISSED'}); best val loss {summary['val_loss']:.4f} vs "
        f"reference {summary['val_loss_reference']:.4f} ({100 * rel:+.1f}%: "
        f"{'ok' if ok_acc else 'WORSE'}); "
        f"forward8 {d['forward8_ms']:.1f} ms (target <= {FORWARD8_TARGET_MS:.0f}: "
        f"{'ok' if ok_f8 else 'MISSED'})"
    )
    print(json.dumps(summary))
    return summary


if __name__ == "__main__":
    main()
