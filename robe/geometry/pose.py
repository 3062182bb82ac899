"""The person as the planner observes them: the 28-D pose and the 9 body measurements.

Bed frame, metres: x across the bed (the person's right side at +x when supine), y along it
(head toward -y). ``pose[2k:2k + 2]`` is the (x, y) of joint ``JOINTS[k]``; ``body`` holds the
radii of ``MEASUREMENTS``. Numpy only: the simulator, the planner and the baselines share it.
"""

from __future__ import annotations

import numpy as np

#: Order of the 14 joints whose 2D positions make up the 28-D pose.
JOINTS = (
    "right_wrist",
    "right_elbow",
    "right_shoulder",
    "right_ankle",
    "right_knee",
    "right_hip",
    "left_wrist",
    "left_elbow",
    "left_shoulder",
    "left_ankle",
    "left_knee",
    "left_hip",
    "upper_chest",
    "head",
)

#: Order of the 9 body measurements (radii, metres).
MEASUREMENTS = (
    "hand",
    "forearm",
    "upper_arm",
    "foot",
    "shin",
    "thigh",
    "upper_chest",
    "waist",
    "head",
)

#: Reference radii in ``MEASUREMENTS`` order (head as in ``robe.sim.human.BodyShape``).
DEFAULT_BODY = np.array([0.040, 0.031, 0.050, 0.048, 0.058, 0.085, 0.123, 0.133, 0.090])
DEFAULT_BODY.setflags(write=False)

#: A typical supine pose (28,), joints in ``JOINTS`` order.
DEFAULT_POSE = np.array(
    [
        [0.28, -0.11],
        [0.25, -0.34],
        [0.19, -0.60],
        [0.12, 0.71],
        [0.11, 0.33],
        [0.10, -0.05],
        [-0.28, -0.11],
        [-0.25, -0.34],
        [-0.19, -0.60],
        [-0.12, 0.71],
        [-0.11, 0.33],
        [-0.10, -0.05],
        [0.00, -0.55],
        [0.00, -0.80],
    ]
).ravel()
DEFAULT_POSE.setflags(write=False)
