"""The robe command line: clear one-line errors with exit 2, files on success."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROBE = [sys.executable, "-m", "robe.cli"]


def robe(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([*ROBE, *args], capture_output=True, text=True, timeout=600)


def _one_line_error(proc: subprocess.CompletedProcess) -> str:
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    lines = [ln for ln in proc.stderr.splitlines() if ln.startswith("robe")]
    assert len(lines) == 1, proc.stderr
    return lines[0]


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--distribution", "moon"], "unknown distribution"),
        (["--action", "0", "0", "0", "9"], "outside the bed"),
        (["--action", "0", "0", "0", "nan"], "NaN"),
        (["--seed", "-3"], "seed"),
        (["--out", "x.txt"], ".npz"),
    ],
)
def test_simulate_bad_input_exits_2(tmp_path, args, needle):
    base = {
        "--distribution": ["training"],
        "--seed": ["0"],
        "--action": ["0", "0.9", "0", "0"],
        "--out": [str(tmp_path / "o.npz")],
    }
    base[args[0]] = args[1:]
    argv = [a for k, v in base.items() for a in (k, *v)]
    line = _one_line_error(robe("simulate", *argv))
    assert needle in line
    assert not (tmp_path / "o.npz").exists()


@pytest.mark.slow
def test_simulate_writes_arrays_and_picture(tmp_path):
    out, png = tmp_path / "r.npz", tmp_path / "r.png"
    proc = robe(
        "simulate",
        "--distribution",
        "training",
        "--seed",
        "0",
        "--action",
        "0",
        "0.95",
        "0",
        "0.05",
        "--out",
        str(out),
        "--png",
        str(png),
    )
    assert proc.returncode == 0, proc.stderr
    assert '"grasp_valid": true' in proc.stdout
    with np.load(out, allow_pickle=False) as data:
        assert set(data.files) == {
            "cloth_initial",
            "cloth_final",
            "pose",
            "body",
            "action",
            "grasp_valid",
        }
        assert data["cloth_initial"].shape == data["cloth_final"].shape
        assert data["pose"].shape == (28,)
        assert data["body"].shape == (9,)
        assert bool(data["grasp_valid"])
    assert Path(png).stat().st_size > 10_000
