"""Node features of the dynamics model, as a linear map of [position, action].

A graph carries x = [position (D), action (4) = grasp xy, release xy] on every node
(``robe.data.graph.build_graph``). The network's node input is ``x @ feature_map(kind, D).T``:

``"absolute"`` (D + 4): x itself, the paper's features (positions in the bed frame).
``"relative"`` (D + 2): [position_xy - grasp, z (3D only), release - grasp]: every node seen
    from the grasp, so a pull is the same input wherever on the bed it happens (a shifted
    blanket gives the model nothing it has not seen). The physics is not quite translation
    invariant (bed edges, the body underneath), which the ablation measures (experiments/ablation).

Both are linear in (position, action), so the planner's batched prediction can still split
the first layer into a per-graph position term and a per-candidate action term. A
body-aware model's ``extra`` per-node columns (after the action) pass through unchanged and
join the per-graph term.
"""

from __future__ import annotations

import numpy as np

FEATURES = ("absolute", "relative")


def feature_map(kind: str, dim: int, extra: int = 0) -> np.ndarray:
    """(F, D + 4 + extra) matrix taking [position (D), grasp (2), release (2), extra] to the
    node input."""
    if kind not in FEATURES:
        raise ValueError(f"features must be one of {FEATURES}, got {kind!r}")
    n = dim + 4
    if extra:
        base = feature_map(kind, dim)
        out = np.zeros((base.shape[0] + extra, n + extra))
        out[: base.shape[0], :n] = base
        out[base.shape[0] :, n:] = np.eye(extra)
        return out
    if kind == "absolute":
        return np.eye(n)
    rows = []
    for k in range(2):  # position_xy - grasp
        r = np.zeros(n)
        r[k], r[dim + k] = 1.0, -1.0
        rows.append(r)
    if dim == 3:  # height
        rows.append(np.eye(n)[2])
    for k in range(2):  # release - grasp
        r = np.zeros(n)
        r[dim + 2 + k], r[dim + k] = 1.0, -1.0
        rows.append(r)
    return np.stack(rows)


def feature_size(kind: str, dim: int, extra: int = 0) -> int:
    """F, the node input width."""
    return dim + (4 if kind == "absolute" else 2) + extra
