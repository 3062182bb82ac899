"""Execution-noise levels as record columns: one spelling for the ceiling that writes them
(``robe.evaluation.ceiling``) and the records that read them (``robe.evaluation.records``)."""

from __future__ import annotations

#: An execution-noise level's column suffix (``noise_field``), its millimetres captured.
NOISE_LEVEL = r"noise(\d+)mm"


def noise_field(sigma: float) -> str:
    """A noise level's column suffix, in whole millimetres: ``noise10mm`` for 0.01 m."""
    return f"noise{round(sigma * 1000)}mm"
