"""The hospital bed: mattress-top geometry and the action spaces over it (metres).

Numpy only, so the planner, baselines and cloud processing can use it without loading the
simulator.
"""

from __future__ import annotations

import numpy as np

#: Mattress top: x in [-BED_X, BED_X], y in [-BED_Y, BED_Y], at height BED_Z.
BED_X = 0.44
BED_Y = 1.05
BED_Z = 0.58
#: Mattress thickness below the top surface (its box reaches the floor's height).
BED_THICKNESS = 0.20

#: The simulation action space A: (grasp x, grasp y, release x, release y) bounds.
ACTION_LOW = np.array([-BED_X, -BED_Y, -BED_X, -BED_Y])
ACTION_HIGH = -ACTION_LOW

#: Named action spaces as (low, high) 4-vectors, open bounds: "sim" is the paper's A (the
#: whole mattress top); "robot" is A_RW, the real robot's reach from the person's right side
#: (grasps away from the head and neck).
ACTION_SPACES: dict[str, tuple[np.ndarray, np.ndarray]] = {
    "sim": (ACTION_LOW.copy(), ACTION_HIGH.copy()),
    "robot": (np.array([0.0, -BED_Y / 2, 0.0, -BED_Y]), np.array([BED_X, BED_Y, BED_X, BED_Y])),
}
for _low, _high in ACTION_SPACES.values():
    _low.setflags(write=False)
    _high.setflags(write=False)

#: A grasp is valid when the cloth's surface lies within this 2D distance of it (paper:
#: lambda; the test itself is ``robe.geometry.blanket.on_cloth``).
GRASP_RADIUS = 0.028

#: How far a node sees the mattress's edges (m): farther from an edge says nothing more.
BED_REACH = 0.3
#: Columns of ``bed_features``.
BED_FEATURES = 4


def bed_features(nodes_xy: np.ndarray) -> np.ndarray:
    """(M, 4) the mattress's edges as each node sees them: its signed distance to the +x, -x,
    +y and -y edge (positive on the mattress, negative where a 2D graph's unfolded overhang
    lies beyond it), clipped to +-``BED_REACH``. Node features of a bed-aware dynamics model
    (``robe.data.graph.node_context``): a grasp-relative model otherwise cannot tell where
    the cloth drops over an edge once the blanket is shifted or turned."""
    xy = np.asarray(nodes_xy, dtype=float)[:, :2]
    d = np.stack([BED_X - xy[:, 0], BED_X + xy[:, 0], BED_Y - xy[:, 1], BED_Y + xy[:, 1]], axis=1)
    return np.clip(d, -BED_REACH, BED_REACH)


def action_space_bounds(name: str) -> tuple[np.ndarray, np.ndarray]:
    """The (low, high) bounds of a named action space, or ``ValueError`` listing the names."""
    try:
        return ACTION_SPACES[name]
    except KeyError:
        raise ValueError(
            f"unknown action space {name!r}; choose one of {', '.join(ACTION_SPACES)}"
        ) from None


def scale_action(normalized, space: str | tuple[np.ndarray, np.ndarray] = "sim") -> np.ndarray:
    """Map actions in [-1, 1]^4 (shape (4,) or (B, 4)) linearly onto an action space, metres.

    ``space`` is a name of ``ACTION_SPACES`` or explicit (low, high). Values outside [-1, 1]
    are clipped first (as a Gaussian policy's samples are), so -1 is the low bound and +1
    the high bound, coordinate by coordinate. The planner's CMA-ES and the PPO policies use
    the same map.
    """
    low, high = action_space_bounds(space) if isinstance(space, str) else space
    u = np.asarray(normalized, dtype=np.float64)
    if u.shape[-1:] != (4,) or u.ndim > 2:
        raise ValueError(f"a normalised action has 4 values, got shape {u.shape}")
    if not np.all(np.isfinite(u)):
        raise ValueError(f"normalised action has NaN or infinite values: {u.tolist()}")
    return low + (np.clip(u, -1.0, 1.0) + 1.0) / 2.0 * (high - low)


def unscale_action(action, space: str | tuple[np.ndarray, np.ndarray] = "sim") -> np.ndarray:
    """Inverse of ``scale_action``: metric actions to [-1, 1]^4 (not clipped)."""
    low, high = action_space_bounds(space) if isinstance(space, str) else space
    a = np.asarray(action, dtype=np.float64)
    return 2.0 * (a - low) / (high - low) - 1.0


class InvalidActionError(ValueError):
    """An action that is malformed or outside the bed's action bounds."""


def check_action(action) -> np.ndarray:
    """Return ``action`` as a float array of 4, or raise ``InvalidActionError``."""
    try:
        a = np.asarray(action, dtype=float).reshape(-1)
    except (TypeError, ValueError) as err:
        raise InvalidActionError(f"action must be 4 numbers, got {action!r}") from err
    if a.shape != (4,):
        raise InvalidActionError(
            f"action must be (grasp x, grasp y, release x, release y), got {a.size} values"
        )
    if not np.all(np.isfinite(a)):
        raise InvalidActionError(f"action has NaN or infinite values: {a.tolist()}")
    tol = 1e-9
    if np.any(a < ACTION_LOW - tol) or np.any(a > ACTION_HIGH + tol):
        raise InvalidActionError(
            f"action {a.round(4).tolist()} is outside the bed: x must lie in "
            f"[-{BED_X}, {BED_X}] and y in [-{BED_Y}, {BED_Y}]"
        )
    return a
