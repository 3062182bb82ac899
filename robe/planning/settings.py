"""Settings of the CMA-ES planner (numpy only: the workflow reads the defaults)."""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from robe.geometry.bed import action_space_bounds
from robe.geometry.objective import ALPHA, COVER_RADIUS, DEFAULT_READING, PHI
from robe.planning.spec import BUDGET, PARTS, parse

#: CMA-ES starting points (``PlanConfig.start``).
STARTS = ("reference", "geometric")
#: Grasps the planner searches (``PlanConfig.grasp``).
GRASPS = ("any", "cloth")


@dataclass(frozen=True)
class PlanConfig:
    """CMA-ES and objective settings (paper: 38 iterations x population 8, stop at 95)."""

    iterations: int = 38
    population: int = 8
    sigma0: float = 0.2
    stop_at: float = 95.0
    action_space: str = "sim"
    #: Explicit (low, high) 4-vectors; overrides ``action_space`` when given.
    bounds: tuple[tuple[float, ...], tuple[float, ...]] | None = None
    seed: int = 0
    reading: str = DEFAULT_READING
    alpha: float = ALPHA
    phi: float = PHI
    cover_radius: float = COVER_RADIUS
    #: Grasps closer than this (m) to the head disc or the neck are never tried.
    head_clearance: float = 0.05
    #: With an ensemble: candidates score the members' mean O minus ``risk`` times their
    #: standard deviation (0 = the mean; one model ignores it).
    risk: float = 0.0
    #: Where CMA-ES starts: "reference" (the reference's mean per target region) or
    #: "geometric" (the geometric baseline's action, scored first, so the plan keeps it
    #: unless a candidate predicts better: RoBE then refines the rule).
    start: str = "reference"
    #: Which grasps CMA-ES tries: "any" point of the action space (the reference's; a grasp
    #: off the blanket moves nothing), or "cloth": every candidate's grasp moved to the
    #: nearest observed cloth point.
    grasp: str = "any"
    #: With the geometric start: keep the rule's action unless the best candidate's objective
    #: beats the rule's by this much (0: any predicted gain). The planner's argmax is
    #: optimistic by construction (it selects the model's most flattering errors), so a
    #: predicted gain smaller than that optimism is not evidence of a real one.
    margin: float = 0.0
    #: With the geometric start: search only actions within this distance (m, on each of
    #: the four coordinates) of the rule's action (0: the whole action space). The model
    #: scores the rule's action without bias and over-rates the moves the search adds; a
    #: box lowers that bias but measured no gain in F1 (experiments/guards).
    trust: float = 0.0
    #: Score each candidate as the mean objective of itself and ``jitter_samples - 1``
    #: copies moved by Gaussian offsets of this standard deviation (m, each coordinate; the
    #: same offsets for every candidate of a plan), so the search prefers actions that stay
    #: good nearby over isolated peaks of the model's error (0: the candidate alone).
    #: Measured no better than the candidate alone, at 4 times the model calls.
    jitter: float = 0.0
    jitter_samples: int = 4
    #: Score candidates by their expected coverage: each predicted node's position off by a
    #: Gaussian error of this standard deviation (m, each coordinate), so a body point is
    #: covered with a probability and O is read from expected counts
    #: (``robe.geometry.expected``; 0: the hard 5 cm test on the predicted positions). The
    #: search then cannot gain from predictions that sit just inside the cover radius.
    expected: float = 0.0

    def __post_init__(self) -> None:
        if not self.expected >= 0:
            raise ValueError(f"plan expected must be >= 0 m, got {self.expected!r}")
        if self.jitter < 0 or self.jitter_samples < 1:
            raise ValueError(
                f"plan jitter must be >= 0 with jitter_samples >= 1, got {self.jitter!r} and "
                f"{self.jitter_samples!r}"
            )
        if self.trust < 0 or (self.trust > 0 and self.start != "geometric"):
            raise ValueError(f"plan trust needs start geometric and >= 0, got {self.trust!r}")
        if self.start not in STARTS:
            raise ValueError(f"plan start must be one of {', '.join(STARTS)}, got {self.start!r}")
        if self.grasp not in GRASPS:
            raise ValueError(f"plan grasp must be one of {', '.join(GRASPS)}, got {self.grasp!r}")

    def space(self) -> tuple[np.ndarray, np.ndarray]:
        if self.bounds is not None:
            low, high = (np.asarray(b, dtype=float) for b in self.bounds)
            if low.shape != (4,) or high.shape != (4,) or np.any(low >= high):
                raise ValueError(f"bounds must be two 4-vectors with low < high: {self.bounds}")
            return low, high
        return action_space_bounds(self.action_space)


#: The PlanConfig fields a planner name sets, at their defaults (what a name without their
#: part means): a named planner is planned exactly as named, whatever the base settings hold
#: (its budget, ``robe.planning.spec.BUDGET``, is the base settings' unless the name gives it).
NAMED = {
    f.name: f.default
    for f in fields(PlanConfig)
    if f.name in {p.field for p in PARTS if p.token != BUDGET}
}


def planner_settings(planner: str) -> dict:
    """PlanConfig overrides of a planner name (``robe.planning.spec.planner_name``'s
    inverse): the reading and every field of ``NAMED``, at its value without a part where
    the name has none, and ``iterations`` where the name sets it."""
    named = parse(planner).settings()
    return {"reading": named.pop("reading"), **NAMED, **named}
