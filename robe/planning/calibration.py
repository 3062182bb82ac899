"""An honest predicted F1: the plan's own prediction calibrated on planned-and-simulated
scenes (split conformal).

CMA-ES keeps the candidates its model over-rates, so a plan's predicted F1 runs high by
about 0.1-0.2 (the default run's diagnostics), however well the model does on random
actions. A calibration file holds, for one model and planner, the mean of simulated minus
predicted F1 over a calibration set of its plans (the shift, which removes that bias) and
the half width that holds ``level`` of them: the ceil((n + 1) level)-th smallest
|residual - shift|. For a new plan exchangeable with the calibration set, the simulated F1
then lies within predicted + shift +- half width with probability at least ``level``
(Vovk et al., split conformal prediction). ``robe plan`` prints both beside the model's own
number where the model file has a calibration beside it (``<stem>.calibration.json``).
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from robe.files import write_json

FORMAT = "robe-calibration-v1"
#: The share of simulated F1 the interval is meant to hold.
LEVEL = 0.8


class CalibrationError(ValueError):
    """A calibration file that is missing its fields or does not fit the plan."""


def split_conformal(residuals, level: float = LEVEL) -> tuple[float, float]:
    """(shift, half width) from calibration residuals (simulated minus predicted F1): their
    mean (the plans' bias, removed; a few plans over-rated by far make the residuals skewed,
    so their median would leave a mean bias), and the ceil((n + 1) level)-th smallest
    |residual - shift| (inf when n is too small for that level)."""
    r = np.asarray(residuals, dtype=float)
    if r.size == 0 or not np.isfinite(r).all():
        raise CalibrationError("calibration needs finite residuals of at least one plan")
    shift = float(np.mean(r))
    scores = np.sort(np.abs(r - shift))
    rank = math.ceil((len(r) + 1) * level)
    return shift, float(scores[rank - 1]) if rank <= len(r) else float("inf")


@dataclass(frozen=True)
class Calibration:
    """One model's and planner's calibration (module docstring); ``plans`` its size,
    ``source`` where its plans came from, in words."""

    planner: str
    shift: float
    half_width: float
    plans: int
    level: float = LEVEL
    source: str = ""
    #: How the same fit did on plans it was not fitted on (per distribution: the bias left
    #: and the share of simulated F1 inside), where measured.
    held_out: dict = field(default_factory=dict)

    @classmethod
    def fit(cls, predicted, simulated, planner: str, level: float = LEVEL, source: str = ""):
        residuals = np.asarray(simulated, dtype=float) - np.asarray(predicted, dtype=float)
        shift, half = split_conformal(residuals, level)
        return cls(planner, shift, half, int(residuals.size), level, source)

    def apply(self, predicted_f1: float) -> dict[str, object]:
        """The calibrated F1 and its interval, clipped to [0, 1]."""
        mid = float(predicted_f1) + self.shift
        low, high = mid - self.half_width, mid + self.half_width
        return {
            "predicted_f1_calibrated": round(min(1.0, max(0.0, mid)), 4),
            "predicted_f1_interval": [round(max(0.0, low), 4), round(min(1.0, high), 4)],
            "calibration_level": self.level,
        }

    def save(self, path: str | Path) -> Path:
        return write_json(path, {"format": FORMAT, **asdict(self)})


def load_calibration(path: str | Path) -> Calibration:
    """Read a calibration file; ``CalibrationError`` naming the file if it is not one."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as err:
        raise CalibrationError(f"{path}: not a readable calibration file ({err})") from err
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise CalibrationError(f"{path}: not a {FORMAT} file")
    try:
        fields = {k: data[k] for k in ("planner", "shift", "half_width", "plans")}
        extra = {k: data[k] for k in ("level", "source", "held_out") if k in data}
        return Calibration(**fields, **extra)
    except (KeyError, TypeError) as err:
        raise CalibrationError(f"{path}: missing calibration field {err}") from err


def beside(model_path: str | Path) -> Path:
    """Where a model file's calibration lies: ``<stem>.calibration.json`` beside it."""
    model_path = Path(model_path)
    return model_path.with_name(f"{model_path.stem}.calibration.json")
