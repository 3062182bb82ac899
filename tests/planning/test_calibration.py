"""An honest predicted F1: split-conformal calibration of a plan's prediction."""

from __future__ import annotations

import json

import numpy as np
import pytest

from robe.planning.calibration import (
    Calibration,
    CalibrationError,
    beside,
    load_calibration,
    split_conformal,
)


def test_split_conformal_shifts_by_the_mean_and_widens_to_the_level():
    residuals = np.linspace(-0.2, 0.0, 21)  # plans 0.1 too high, spread 0.1
    shift, half = split_conformal(residuals, 0.8)
    assert shift == pytest.approx(-0.1)
    assert half == pytest.approx(0.09)  # the 18th of 21 sorted |r - shift|
    assert split_conformal(residuals[:3], 0.8)[1] == float("inf")
    with pytest.raises(CalibrationError, match="finite residuals"):
        split_conformal([])


def test_a_calibration_holds_its_level_on_new_plans_and_reads_back(tmp_path):
    rng = np.random.default_rng(0)
    predicted = rng.uniform(0.3, 0.9, 400)
    simulated = predicted - 0.12 + rng.normal(0, 0.05, 400)
    cal = Calibration.fit(predicted[:200], simulated[:200], "fscore-warm", source="test")
    assert cal.shift == pytest.approx(-0.12, abs=0.02)
    lo, hi = (
        np.array(x)
        for x in zip(*(cal.apply(p)["predicted_f1_interval"] for p in predicted[200:]), strict=True)
    )
    inside = np.mean((simulated[200:] >= lo) & (simulated[200:] <= hi))
    assert 0.72 <= inside <= 0.9
    path = cal.save(tmp_path / "m.calibration.json")
    assert load_calibration(path) == cal
    assert beside(tmp_path / "m.pt") == path


def test_the_calibrated_f1_stays_in_the_unit_interval():
    out = Calibration("fscore-warm", shift=0.3, half_width=0.2, plans=10).apply(0.9)
    assert out["predicted_f1_calibrated"] == 1.0
    assert out["predicted_f1_interval"] == [1.0, 1.0]


def test_a_file_that_is_not_a_calibration_is_named(tmp_path):
    bad = tmp_path / "x.calibration.json"
    bad.write_text(json.dumps({"format": "robe-calibration-v1", "planner": "fscore-warm"}))
    with pytest.raises(CalibrationError, match=r"x\.calibration\.json: missing calibration field"):
        load_calibration(bad)
    bad.write_text("{")
    with pytest.raises(CalibrationError, match="not a readable calibration file"):
        load_calibration(bad)
