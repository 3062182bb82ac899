"""Which planner the workflow's rows plan with (planner names: ``robe.planning.spec``)."""

from __future__ import annotations


def main_planner(config: dict) -> str:
    """The main planner, ``evaluate.readings``' first: it plans the main RoBE row, every
    other variant's row, the closed loop, the ranking measurement and, unless
    ``aggregation.planner`` names another, the aggregation rounds; the tables label each
    other planner by what it changes from this one."""
    return config["evaluate"]["readings"][0]


def round_planner(config: dict) -> str:
    """The planner that collects the aggregation rounds' data."""
    return config["aggregation"]["planner"] or main_planner(config)
