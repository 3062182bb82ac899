"""Write the example inputs of ``robe plan`` from one simulated scene.

    .venv/bin/python docs/make_examples.py [--distribution training] [--seed 7]

examples/cloud.npy: the settled blanket as a depth camera sees it (the simulator's surface
points, N x 3, bed frame, metres); examples/person.json: the person's 28-D pose and 9 radii.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from robe.files import write_bytes, write_text
from robe.sim.distributions import make_scene

OUT = Path(__file__).resolve().parents[1] / "examples"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--distribution", default="training")
    parser.add_argument("--seed", type=int, default=7)
    args = parser.parse_args()
    with make_scene(args.distribution, args.seed) as scene:
        cloud = scene.surface.astype(np.float32)
        person = {
            "pose": np.round(scene.pose, 4).tolist(),
            "body": np.round(scene.body, 4).tolist(),
        }
    import io

    buf = io.BytesIO()
    np.save(buf, cloud)
    write_bytes(OUT / "cloud.npy", buf.getvalue())
    write_text(OUT / "person.json", json.dumps(person) + "\n")
    print(f"{OUT / 'cloud.npy'}: {len(cloud)} points; {OUT / 'person.json'}")


if __name__ == "__main__":
    main()
