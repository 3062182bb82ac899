"""Time `graph_from_sample` on a synthetic blanket draped over a bed and a person.

Run: .venv/bin/python bench/graph.py
Prints human-readable lines, then as the last line one JSON object with `graph_ms` (median
milliseconds per graph, one thread), `nodes`, `edges` and `raw_points`. Target: <= 20 ms.
"""

from __future__ import annotations

import json
import time

import numpy as np
import torch

from robe.data.graph import GraphSettings, graph_from_sample
from robe.geometry.cloud import BED_X, BED_Y, BED_Z

TARGET_MS = 20.0
#: The graphs this bench has always timed: nodes at the mesh vertices.
VERTICES = GraphSettings(observation="vertices")


def draped_blanket(nx: int = 39, ny: int = 53, centre_y: float = 0.2) -> np.ndarray:
    """(nx * ny, 3) vertices of a 1.25 x 1.7 m blanket over a bed with a body-like bump.

    The flat sheet (u, v) lies at z = BED_Z plus a smooth bump over the body (up to 0.2 m,
    centred on the bed); beyond |u| > BED_X and v > BED_Y the cloth hangs straight down the
    mattress edge, keeping its length. Default 39 x 53 = 2067 points, about the reference
    mesh's 2089 (grid spacing about 3.3 cm).
    """
    u, v = np.meshgrid(np.linspace(-0.625, 0.625, nx), centre_y + np.linspace(-0.85, 0.85, ny))
    u, v = u.ravel(), v.ravel()
    bump = 0.2 * np.exp(-((u / 0.18) ** 2) - ((v - 0.1) / 0.6) ** 2)
    x = np.clip(u, -BED_X, BED_X)
    y = np.minimum(v, BED_Y)
    hang = np.hypot(np.abs(u) - np.abs(x), v - y)  # length of cloth past the edge
    z = np.where(hang > 0, BED_Z - hang, BED_Z + bump)
    return np.stack([x, y, z], axis=1)


def main(repeats: int = 50, warmup: int = 5) -> dict[str, float | int]:
    torch.set_num_threads(1)
    rng = np.random.default_rng(0)
    initial = draped_blanket()
    final = initial + rng.normal(scale=0.01, size=initial.shape)
    action = np.array([0.3, 0.4, -0.1, -0.2])

    for _ in range(warmup):
        graph = graph_from_sample(initial, final, action, VERTICES)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        graph = graph_from_sample(initial, final, action, VERTICES)
        times.append(time.perf_counter() - t0)
    graph_ms = 1e3 * float(np.median(times))

    result = {
        "graph_ms": round(graph_ms, 3),
        "nodes": int(graph.num_nodes),
        "edges": int(graph.num_edges),
        "raw_points": int(initial.shape[0]),
    }
    print(f"raw points: {result['raw_points']}")
    print(f"graph: {result['nodes']} nodes, {result['edges']} directed edges")
    print(
        f"graph_from_sample: median {graph_ms:.2f} ms over {repeats} repeats "
        f"(target <= {TARGET_MS:.0f} ms, {'ok' if graph_ms <= TARGET_MS else 'SLOW'})"
    )
    print(json.dumps(result))
    return result


if __name__ == "__main__":
    main()
