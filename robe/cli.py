"""The ``robe`` command line. Errors a user can cause print one line and exit 2."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable, Sequence
from pathlib import Path


class UsageError(Exception):
    """A problem with what the user asked for, reported as one line."""


def cmd_simulate(args: argparse.Namespace) -> int:
    from robe.sim.rollout import RolloutRequest, simulate_to_file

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


def cmd_plan(args: argparse.Namespace) -> int:
    from robe.geometry.body import TARGETS
    from robe.planning.inputs import check_on_bed, load_cloud, load_person

    if args.target not in TARGETS:
        raise UsageError(f"unknown target {args.target!r}; choose one of {', '.join(TARGETS)}")
    if args.method == "ppo" and not args.model:
        raise UsageError("--method ppo needs --model FILE (a policy.pt)")
    if args.method == "robe" and not args.model:
        from robe.planning.shipped import default_model

        try:
            args.model = str(default_model())
        except FileNotFoundError as err:
            raise UsageError(str(err)) from err
    cloud = check_on_bed(load_cloud(args.cloud), args.cloud)
    pose, body = load_person(args.pose)
    from robe.planning.methods import load_method, plan_with

    try:
        model = load_method(args.method, args.model)
    except FileNotFoundError as err:
        raise UsageError(f"{args.model}: no such file") from err

    from robe.planning.settings import PlanConfig, planner_settings
    from robe.planning.spec import DEFAULT_PLANNER, parse, with_iterations

    if args.planner is None:  # the default planner, with --iterations as its budget if given
        given = args.iterations
        args.planner = DEFAULT_PLANNER if given is None else with_iterations(DEFAULT_PLANNER, given)
    try:
        planner = PlanConfig(**planner_settings(args.planner))
    except (ValueError, TypeError) as err:
        raise UsageError(f"--planner {args.planner}: {err}") from err
    named = parse(args.planner).iterations
    if named is not None and args.iterations is not None and args.iterations != named:
        raise UsageError(
            f"--iterations {args.iterations} and --planner {args.planner} ({named} iterations) "
            "disagree; give the budget once"
        )
    result = plan_with(
        args.method,
        model,
        cloud,
        pose,
        body,
        args.target,
        action_space=args.action_space,
        seed=args.seed,
        iterations=args.iterations,
        plan_config=planner,
    )
    if args.png:
        result.draw(args.png)
    out = result.to_json()
    if args.model:
        out["model"] = str(args.model)
    if args.method == "robe" and "predicted_f1" in out:
        out.update(_calibrated(args, out["predicted_f1"]))
    print(json.dumps(out))
    return 0


def _calibrated(args: argparse.Namespace, predicted_f1: float) -> dict:
    """The calibrated F1 and interval (``robe.planning.calibration``) from ``--calibration``
    or the model's calibration file beside it, where one fits the planner; else nothing."""
    from robe.planning.calibration import CalibrationError, beside, load_calibration

    path = Path(args.calibration) if args.calibration else beside(args.model)
    if not path.is_file():
        if args.calibration:
            raise UsageError(f"--calibration {args.calibration}: no such file")
        return {}
    try:
        cal = load_calibration(path)
    except CalibrationError as err:
        raise UsageError(str(err)) from err
    if cal.planner != args.planner:
        if args.calibration:
            raise UsageError(
                f"--calibration {path} was fitted for planner {cal.planner}, not {args.planner}"
            )
        return {}
    return {**cal.apply(predicted_f1), "calibration": str(path)}


def cmd_config(args: argparse.Namespace) -> int:
    import yaml

    from robe.workflow.config import effective_config

    root = Path(__file__).resolve().parents[1]
    schema = root / "config" / "schema.yaml"
    if not schema.is_file():
        raise UsageError(f"{schema} not found: run from a checkout of the repository")
    files = [root / "config" / "config.yaml", *args.configfile]
    for path in files:
        if not Path(path).is_file():
            raise UsageError(f"{path}: no such file")
    print(yaml.safe_dump(effective_config(files, schema), sort_keys=False), end="")
    return 0


def build_parser() -> argparse.ArgumentParser:
    from robe.geometry.objective import DEFAULT_READING
    from robe.planning import spec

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

    pl = sub.add_parser(
        "plan",
        help="plan a pick-and-place that uncovers a target",
        description="Plan the action for a blanket cloud and a person; prints "
        "a JSON result (action in metres, predicted objective and F1, time).",
    )
    pl.add_argument(
        "--cloud",
        required=True,
        help="blanket point cloud, N x 3 in the bed frame (.npy, .npz or .ply)",
    )
    pl.add_argument(
        "--pose",
        required=True,
        help='JSON file {"pose": [28 numbers], "body": [9 radii]} (see docs/planning.md)',
    )
    pl.add_argument("--target", required=True, help="body part to uncover, e.g. right_arm")
    pl.add_argument(
        "--model",
        help="trained model.pt (RoBE; default: the model shipped with "
        "the package) or policy.pt (PPO)",
    )
    from robe.planning.methods import METHODS

    pl.add_argument(
        "--method",
        choices=METHODS,
        default="robe",
        help="planner (default: robe)",
    )
    pl.add_argument(
        "--action-space",
        choices=["sim", "robot"],
        default="sim",
        help="search bounds: the whole bed (sim) or the robot's reach (robot)",
    )
    pl.add_argument(
        "--planner",
        default=None,
        help=f"RoBE's planner (default {spec.DEFAULT_PLANNER}, which measured best; "
        f"{DEFAULT_READING} is the paper's objective): {spec.grammar()}",
    )
    pl.add_argument("--seed", type=int, default=0, help="CMA-ES seed (default 0)")
    pl.add_argument(
        "--iterations",
        type=int,
        default=None,
        help="CMA-ES iterations (default the planner's -iterations<n>, else 38; without "
        "--planner, the default planner with this budget)",
    )
    pl.add_argument(
        "--calibration",
        help="calibration of the predicted F1 on planned-and-simulated scenes (default: the "
        "model's <stem>.calibration.json where there is one for this planner): adds the "
        "calibrated F1 and an interval that holds its level of simulated F1",
    )
    pl.add_argument("--png", help="optional picture of the predicted outcome")
    pl.set_defaults(func=cmd_plan)

    cf = sub.add_parser(
        "config",
        help="print the workflow configuration in effect",
        description="Print config/config.yaml merged with the given files and "
        "every default filled in (what `snakemake --configfile ...` runs with).",
    )
    cf.add_argument(
        "--configfile",
        nargs="*",
        default=[],
        metavar="FILE",
        help="files merged on top of config/config.yaml, in order",
    )
    cf.set_defaults(func=cmd_config)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    func: Callable[[argparse.Namespace], int] = args.func
    from robe.workflow.config import ConfigError

    try:
        return func(args)
    except ConfigError as err:  # every problem, one per line
        print(f"robe {args.command}: error: {err}", file=sys.stderr)
        return 2
    except (UsageError, ValueError, OSError) as err:
        print(f"robe {args.command}: error: {_one_line(err)}", file=sys.stderr)
        return 2
    except RuntimeError as err:  # SimulationError and kin: the run failed, not the input
        print(f"robe {args.command}: failed: {_one_line(err)}", file=sys.stderr)
        return 1


def _one_line(err: BaseException) -> str:
    """The first line of an error's message (library messages can run to paragraphs)."""
    text = str(err).strip() or type(err).__name__
    return text.splitlines()[0]


if __name__ == "__main__":
    sys.exit(main())
