"""Coverage of body points, the planning objective O and the F-score (paper Sec. III-C/D, IV-A).

Covered: a body point is covered when some cloth point lies strictly within ``radius`` of it
in 2D (paper: C(x, V) = 0). The paper's lambda = 2.8 cm was tuned for the full-resolution mesh
(~2.7 cm vertex spacing); on the 5 cm-voxelised cloud that the model predicts, 2.8 cm leaves
holes between neighbouring voxel points under a flat blanket, so ``COVER_RADIUS`` = 5 cm, the
radius the reference code applies to that cloud. ``robe.geometry.bed.GRASP_RADIUS`` (the paper's
lambda) is for grasp validity on the blanket's surface.

Objective O = O_t + O_n + O_h + O_d (maximised; best value 100). Two readings:

``"paper"``: the printed formula, with its typos resolved so that O is 100
when the whole target and nothing else ends uncovered and the head ends uncovered. Every term
reads the final state only; ``covered_before`` is unused.

* O_t = alpha * rho_t / |chi_t|, rho_t = target points uncovered after. Printed as
  ``alpha O_t`` with ``O_t = -alpha rho_t / |chi_t|``: alpha is applied once and the sign
  dropped (it is a reward).
* O_n = -(phi / 100) * sum over non-target points uncovered after of Gamma_i * Xi, Gamma_i
  the 2D distance (m) to the nearest target point (the printed argmin is read as the min
  distance), Xi = |chi_t| / (0.05 (|chi_n| + |chi_h|)). chi_n excludes the head. Points
  already bare before the action count too, as printed. The printed ``phi O_n`` has neither a
  sign nor a normalisation: taken literally, one point 5 cm from a 72-point arm would cost 23
  of the 100 available, against the paper's intent that near points be cheap; phi is read
  as a percentage (phi = 100: unit weight), which puts a point at 5 cm at 0.23.
* O_h = -2 alpha * rho_h / |chi_h|, rho_h = head points covered after (printed without sign).
* O_d = -150 when ||a_r - a_g|| > 1.5 m (printed without sign), else 0.

``"reference"`` (``DEFAULT_READING``: the objective behind the paper's tables): the authors'
code. O_t as above; O_n = -(phi / (0.05 N_all)) * sum of Gamma_i
over non-target points (head excluded) covered before and uncovered after, N_all = |chi_n| +
|chi_h| (its Xi with |chi_t| cancelled by a division by |chi_t|); O_h = -2 alpha * (head points
covered after but not before) / |chi_h|; O_d = -150 when ||a_r - a_g|| >= 1.5 m.

``"fscore"``: plan on what the tables measure. O_t = alpha * F1, the reference evaluation's
F-score of the outcome (below), computed from the coverage exactly as the tables compute it;
O_n = 0 (F1 already charges every non-target point the action uncovers); O_h and O_d as in the
reference reading, so the planner still never covers the face or overreaches. Best value 100.
Measured by CMA-ES over the simulator itself (a perfect model), maximising the reference O does
not maximise F1 (``robe.evaluation.ceiling``); this reading does by construction.

F-score (Sec. IV-A): TP = target points uncovered after, FN = |chi_t| - TP, FP = gamma(rho_n)
= sum over i = 1..rho_n of min(w i, 1), F1 = TP / (TP + (FP + FN) / 2). Two readings:

``"reference"`` (``DEFAULT_F_READING``; the authors' evaluation code, which produced the
paper's tables): rho_n counts the non-target points (head excluded) covered before and
uncovered after, and w = T / (T + N), T = |chi_t|, N = the non-target points (head excluded)
covered before the action.
``"paper"`` (the paper's text): rho_n counts every non-target point (head excluded) uncovered
after, and w = |chi_t| / |chi|, |chi| all the body points (head included).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from scipy.spatial import cKDTree

from robe.geometry.body import head_mask as _head_mask
from robe.geometry.body import target_mask as _target_mask

#: Cover radius (m) for the 5 cm-voxelised cloud; see the module docstring.
COVER_RADIUS = 0.05

READINGS = ("paper", "reference", "fscore")
#: The planner follows the authors' code by default: its objective produced the paper's tables.
DEFAULT_READING = "reference"

ALPHA = 100.0
PHI = 100.0
#: O_h weight, in units of alpha (paper: 2 alpha).
HEAD_WEIGHT = 2.0
#: O_d: penalty and the action length (m) beyond which it applies.
LENGTH_PENALTY = 150.0
MAX_ACTION_LENGTH = 1.5
#: Distance scale (m) of the non-target penalty (0.05 in Xi).
XI_DISTANCE = 0.05


# --- coverage --------------------------------------------------------------------------------


def _as_numpy(x: Any) -> np.ndarray:
    if hasattr(x, "detach"):  # a torch tensor, possibly on a GPU
        x = x.detach().cpu().numpy()
    return np.asarray(x, dtype=float)


def _check_points(points: Any, name: str = "points") -> np.ndarray:
    points = _as_numpy(points)
    if points.ndim != 2 or points.shape[1] != 2:
        raise ValueError(f"{name} must have shape (P, 2), got {points.shape}")
    if not np.all(np.isfinite(points)):
        raise ValueError(f"{name} contains NaN or inf")
    return points


def _covered_one(points: np.ndarray, cloth: np.ndarray, radius: float) -> np.ndarray:
    if len(cloth) == 0:
        return np.zeros(len(points), dtype=bool)
    _, nearest = cKDTree(cloth).query(points, k=1)
    # The same float expression in both functions, so the strict boundary agrees exactly.
    d = np.sqrt(((points - cloth[nearest]) ** 2).sum(axis=1))
    return d < radius


def covered(points: Any, cloth_2d: Any, radius: float = COVER_RADIUS) -> np.ndarray:
    """(P,) bool: True where a cloth point lies strictly within ``radius`` of a body point.

    ``cloth_2d`` is (M, 2), or (M, 3) whose z is ignored.
    """
    points = _check_points(points)
    cloth = _as_numpy(cloth_2d)
    if cloth.ndim != 2 or cloth.shape[1] not in (2, 3):
        raise ValueError(f"cloth_2d must have shape (M, 2) or (M, 3), got {cloth.shape}")
    return _covered_one(points, cloth[:, :2], float(radius))


def covered_batch(points: Any, cloths: Any, radius: float = COVER_RADIUS) -> np.ndarray:
    """(B, P) bool: ``covered`` for each of B clouds ``cloths`` (B, M, 2) (or (B, M, 3)).

    Accepts numpy arrays or torch tensors (any device). One k-d tree per cloud: for the
    planner's B = 8, M ~ 1000, P = 384 this takes ~1 ms, well below a dense (B, P, M)
    distance tensor.
    """
    points = _check_points(points)
    cloths = _as_numpy(cloths)
    if cloths.ndim != 3 or cloths.shape[2] not in (2, 3):
        raise ValueError(f"cloths must have shape (B, M, 2) or (B, M, 3), got {cloths.shape}")
    out = np.empty((len(cloths), len(points)), dtype=bool)
    for b, cloth in enumerate(cloths):
        out[b] = _covered_one(points, cloth[:, :2], float(radius))
    return out


# --- objective -------------------------------------------------------------------------------


@dataclass(frozen=True)
class PointRoles:
    """What each body point is for one target, and its distance to the target.

    ``target``, ``head``, ``nontarget`` (P,) bool partition the points (non-target excludes
    the head); ``distance`` (P,) is each point's 2D distance (m) to the nearest target point.
    """

    name: str
    target: np.ndarray
    head: np.ndarray
    nontarget: np.ndarray
    distance: np.ndarray


def point_roles(points: Any, segments: Any, target: str) -> PointRoles:
    """Split body points by role for ``target``; compute once and reuse over a population."""
    points = _check_points(points)
    segments = np.asarray(segments)
    if segments.shape != (len(points),):
        raise ValueError(f"segments must have shape ({len(points)},), got {segments.shape}")
    t = _target_mask(target, segments)
    h = _head_mask(segments)
    if not t.any():
        raise ValueError(f"target {target!r} has no points")
    dist, _ = cKDTree(points[t]).query(points, k=1)
    return PointRoles(target, t, h, ~t & ~h, dist)


@dataclass(frozen=True)
class ObjectiveTerms:
    """O and its four terms (floats, or (B,) arrays from ``objective_terms_batch``)."""

    total: Any
    target: Any
    nontarget: Any
    head: Any
    distance: Any


def _roles(points: Any, segments_or_roles: Any, target: str) -> PointRoles:
    if isinstance(segments_or_roles, PointRoles):
        if segments_or_roles.name != target:
            raise ValueError(
                f"roles were made for target {segments_or_roles.name!r}, not {target!r}"
            )
        return segments_or_roles
    return point_roles(points, segments_or_roles, target)


def _bool_array(x: Any, shape: tuple[int | str, ...], name: str) -> np.ndarray:
    """``x`` as a bool array of ``shape`` (a str entry matches any size)."""
    x = np.asarray(x)
    if x.dtype != bool:
        raise ValueError(f"{name} must be a bool array, got dtype {x.dtype}")
    return _shaped(x, shape, name)


def _shaped(x: np.ndarray, shape: tuple[int | str, ...], name: str) -> np.ndarray:
    if x.ndim != len(shape) or any(
        not isinstance(want, str) and want != got for want, got in zip(shape, x.shape, strict=True)
    ):
        raise ValueError(f"{name} must have shape {tuple(shape)}, got {x.shape}")
    return x


def _coverage_after(x: Any, shape: tuple[int | str, ...], name: str) -> np.ndarray:
    """A population's coverage after the action as float: bool (the hard test), or each
    point's probability of being covered (``robe.geometry.expected``), which makes every
    count below an expected count. Where the input is bool the numbers are the hard ones."""
    x = np.asarray(x)
    if x.dtype == bool:
        return _shaped(x, shape, name).astype(float)
    if not np.issubdtype(x.dtype, np.floating):
        raise ValueError(f"{name} must be a bool or probability array, got dtype {x.dtype}")
    if np.any((x < 0) | (x > 1)):
        raise ValueError(f"{name} must hold probabilities in [0, 1]")
    return _shaped(x, shape, name)


def objective_terms_batch(
    points: Any,
    segments_or_roles: Any,
    target: str,
    covered_before: Any,
    covered_after: Any,
    actions: Any,
    *,
    alpha: float = ALPHA,
    phi: float = PHI,
    head_weight: float = HEAD_WEIGHT,
    length_penalty: float = LENGTH_PENALTY,
    max_length: float = MAX_ACTION_LENGTH,
    reading: str = DEFAULT_READING,
) -> ObjectiveTerms:
    """Terms of O for a population: ``covered_after`` (B, P), ``actions`` (B, 4) -> (B,) each.
    ``covered_after`` is bool, or each point's probability of being covered, which reads every
    count of O as an expected count (``robe.geometry.expected``).

    ``covered_before`` is (P,), shared by the population; the paper reading ignores it (it may
    be None). Actions are (grasp x, grasp y, release x, release y) in metres.
    """
    if reading not in READINGS:
        raise ValueError(f"unknown reading {reading!r}; valid readings: {', '.join(READINGS)}")
    roles = _roles(points, segments_or_roles, target)
    n = len(roles.target)
    after = _coverage_after(covered_after, ("B", n), "covered_after")
    actions = np.asarray(actions, dtype=float)
    if actions.shape != (len(after), 4):
        raise ValueError(f"actions must have shape ({len(after)}, 4), got {actions.shape}")
    if reading != "paper" or covered_before is not None:
        if covered_before is None:
            raise ValueError(f"the {reading} reading needs covered_before")
        before = _bool_array(covered_before, (n,), "covered_before")

    n_t, n_h = roles.target.sum(), roles.head.sum()
    n_other = n - n_t  # |chi_n| + |chi_h|
    bare = 1.0 - after
    o_t = alpha * (bare * roles.target).sum(axis=1) / n_t
    # (0.0 - x keeps a zero penalty at +0.0.)
    if reading == "fscore":
        o_t = alpha * f1_batch(roles.target, before, after, roles.head)
        penalised, scale = np.zeros_like(bare), 0.0
        head_count = (after * (~before & roles.head)).sum(axis=1)
    elif reading == "paper":
        xi = n_t / (XI_DISTANCE * n_other) if n_other else 0.0  # Xi
        penalised, scale = bare * roles.nontarget, phi / 100 * xi
        head_count = (after * roles.head).sum(axis=1)
    else:
        penalised = bare * (before & roles.nontarget)
        scale = phi / (XI_DISTANCE * n_other) if n_other else 0.0
        head_count = (after * (~before & roles.head)).sum(axis=1)
    o_n = 0.0 - scale * (penalised * roles.distance).sum(axis=1)
    o_h = 0.0 - head_weight * alpha * head_count / n_h if n_h else np.zeros(len(after))
    length = np.linalg.norm(actions[:, 2:] - actions[:, :2], axis=1)
    too_long = length > max_length if reading == "paper" else length >= max_length
    o_d = np.where(too_long, -length_penalty, 0.0)
    return ObjectiveTerms(o_t + o_n + o_h + o_d, o_t, o_n, o_h, o_d)


def objective_batch(
    points: Any,
    segments_or_roles: Any,
    target: str,
    covered_before: Any,
    covered_after: Any,
    actions: Any,
    **weights: Any,
) -> np.ndarray:
    """(B,) O for a population; keywords as ``objective_terms_batch``."""
    return objective_terms_batch(
        points, segments_or_roles, target, covered_before, covered_after, actions, **weights
    ).total


def objective(
    points: Any,
    segments_or_roles: Any,
    target: str,
    covered_before: Any,
    covered_after: Any,
    action: Any,
    **weights: Any,
) -> ObjectiveTerms:
    """O = O_t + O_n + O_h + O_d for one outcome (see the module docstring for the readings).

    ``points`` (P, 2) body points; ``segments_or_roles`` their segment labels or a
    ``PointRoles`` for ``target``; ``covered_before`` / ``covered_after`` (P,) bool from
    ``covered``; ``action`` (4,) in metres; keywords (weights, ``reading``) as
    ``objective_terms_batch``.
    """
    after = _bool_array(covered_after, ("P",), "covered_after")
    action = np.asarray(action, dtype=float)
    if action.shape != (4,):
        raise ValueError(f"action must have shape (4,), got {action.shape}")
    terms = objective_terms_batch(
        points, segments_or_roles, target, covered_before, after[None], action[None], **weights
    )
    return ObjectiveTerms(*(float(np.asarray(v)[0]) for v in vars(terms).values()))


# --- F-score ---------------------------------------------------------------------------------

F_READINGS = ("reference", "paper")
#: The evaluation's main F-score: the one behind the paper's tables.
DEFAULT_F_READING = "reference"


class FScore(NamedTuple):
    """TP, FN (point counts), FP (weighted count gamma(rho_n)) and F1 in [0, 1]."""

    tp: int
    fn: int
    fp: float
    f1: float


def gamma(rho: Any, w: float) -> Any:
    """sum_{i=1}^{rho} min(w i, 1), in closed form: w k (k + 1) / 2 + (rho - k), k = min(rho,
    floor(1 / w)). Vectorised over ``rho``; a real count (an expected one) reads the same
    closed form, continuous and exact at integers."""
    rho = np.asarray(rho)
    if np.any(rho < 0):
        raise ValueError(f"rho must be >= 0, got {rho}")
    if w <= 0:
        return np.zeros(rho.shape) if rho.ndim else 0.0
    k_max = np.floor(1.0 / w)
    # Guard floor(1 / w) against rounding: the largest k with w k <= 1.
    k_max += 1 if w * (k_max + 1) <= 1 else 0
    k_max -= 1 if w * k_max > 1 else 0
    k = np.minimum(rho, k_max)
    out = w * k * (k + 1) / 2 + (rho - k)
    return float(out) if out.ndim == 0 else out


def f1_batch(
    target_mask: Any, covered_before: Any, covered_after: Any, head_mask: Any
) -> np.ndarray:
    """(B,) F1 of the reference reading (``f_score``) for a population: masks (P,) bool,
    ``covered_after`` (B, P) bool, or probabilities for the F-score of expected counts (a
    ratio of expectations, not the expected F-score); the same numbers as ``f_score``
    outcome by outcome where it is bool."""
    t = _bool_array(target_mask, ("P",), "target_mask")
    n = len(t)
    before = _bool_array(covered_before, (n,), "covered_before")
    after = _coverage_after(covered_after, ("B", n), "covered_after")
    h = _bool_array(head_mask, (n,), "head_mask")
    nontarget = ~t & ~h
    n_t = int(t.sum())
    covered_nontarget = int((before & nontarget).sum())
    w = n_t / (n_t + covered_nontarget) if n_t + covered_nontarget else 0.0
    bare = 1.0 - after
    tp = (bare * t).sum(axis=1)
    fp = np.asarray(gamma((bare * (before & nontarget)).sum(axis=1), w), dtype=float)
    denom = tp + 0.5 * (fp + (n_t - tp))
    return np.divide(tp, denom, out=np.zeros(len(after)), where=denom > 0)


def f_score(
    target_mask: Any,
    covered_before: Any,
    covered_after: Any,
    head_mask: Any = None,
    *,
    reading: str = DEFAULT_F_READING,
) -> FScore:
    """The F-score of one outcome under ``reading`` (see the module docstring).

    Masks are (P,) bool over the body points; ``head_mask`` None means no head points. The
    head never counts as a non-target point. ``covered_before`` may be None for the paper
    reading only.
    """
    if reading not in F_READINGS:
        raise ValueError(f"unknown F-score reading {reading!r}; valid: {', '.join(F_READINGS)}")
    t = _bool_array(target_mask, ("P",), "target_mask")
    n = len(t)
    after = _bool_array(covered_after, (n,), "covered_after")
    h = np.zeros(n, bool) if head_mask is None else _bool_array(head_mask, (n,), "head_mask")
    if np.any(t & h):
        raise ValueError("target_mask and head_mask overlap")
    nontarget = ~t & ~h
    n_t = int(t.sum())
    if reading == "reference":
        if covered_before is None:
            raise ValueError('reading="reference" needs covered_before')
        before = _bool_array(covered_before, (n,), "covered_before")
        counted = int((~after & before & nontarget).sum())
        covered_nontarget = int((before & nontarget).sum())
        w = n_t / (n_t + covered_nontarget) if n_t + covered_nontarget else 0.0
    else:
        counted = int((~after & nontarget).sum())
        w = n_t / n if n else 0.0
    tp = int((~after & t).sum())
    fn = n_t - tp
    fp = gamma(counted, w)
    denom = tp + 0.5 * (fp + fn)
    return FScore(tp, fn, fp, tp / denom if denom > 0 else 0.0)
