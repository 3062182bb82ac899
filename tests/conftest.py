"""Fixtures shared by the test modules."""

from __future__ import annotations

import pytest

#: ``pytester``: test_cluster runs pytest on a small test file to check how it ends.
pytest_plugins = ["pytester"]


@pytest.fixture
def isolated_mlflow(monkeypatch):
    """No telemetry, and ``run``'s global tracking URI does not leak into other tests."""
    import mlflow

    monkeypatch.setenv("MLFLOW_DISABLE_TELEMETRY", "true")
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    mlflow.set_tracking_uri(None)
    yield
    mlflow.set_tracking_uri(None)
