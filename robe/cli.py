"""The ``robe`` command line. Errors a user can cause print one line and exit 2."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Sequence


class UsageError(Exception):
    """A problem with what the user asked for, reported as one line."""


def cmd_simulate(args: argparse.Namespace) -> int:
    from robe.sim.io import RolloutRequest, simulate_to_file

    print(f"simulating {args.distribution}/{args.seed} ...", file=sys.stderr)
    request = RolloutRequest(args.distribution, args.seed, tuple(args.action))
    outcome = simulate_to_file(request, args.out, args.png)
    print(
        json.dumps(
            {
                "out": args.out,
                "png": args.png,
                "grasp_valid": outcome.grasp_valid,
                "steps": outcome.steps,
            }
        )
    )
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="robe", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    sim = sub.add_parser("simulate", help="simulate one pick-and-place on a settled scene")
    sim.add_argument("--distribution", required=True, help="training, body, pose, blanket or combo")
    sim.add_argument("--seed", type=int, required=True, help="scene seed (non-negative)")
    sim.add_argument(
        "--action",
        type=float,
        nargs=4,
        required=True,
        metavar=("GX", "GY", "RX", "RY"),
        help="grasp and release, metres",
    )
    sim.add_argument("--out", required=True, help="output .npz")
    sim.add_argument("--png", help="optional top-down picture of the rollout")
    sim.set_defaults(func=cmd_simulate)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    func: Callable[[argparse.Namespace], int] = args.func
    try:
        return func(args)
    except (UsageError, ValueError, OSError) as err:
        print(f"robe {args.command}: error: {err}", file=sys.stderr)
        return 2
    except RuntimeError as err:  # SimulationError and kin: the run failed, not the input
        print(f"robe {args.command}: failed: {err}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
