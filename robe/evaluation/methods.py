"""The evaluated methods, one row each: the one list that the records, the tables, the
workflow's grid and its group wildcard read.

A method is evaluated in *groups*, one job per group x distribution x shard
(``robe.evaluation.rollouts``). A group is named ``<method>-<key>``, or ``<method>`` for a
method without a key; the key is the model variant it plans on, the PPO policies'
environment or the ceiling's planner name (which holds "-" itself: a method's name never
does, so a group name splits at its first "-").

A method's runner is named here and found by the shard's loop (``robe.evaluation.rollouts``)
rather than imported, so that the records and the tables, which read this table, need no
planner code.
"""

from __future__ import annotations

from dataclasses import dataclass

#: What a group's key is, and the pattern of its wildcard (the workflow's names): none; each
#: evaluated model variant; the main variant; one of the method's ``choices``; each planner
#: of the method's own config section (``evaluate.<method>.readings``).
KEYS: dict[str, str] = {
    "": "",
    "variants": "[A-Za-z0-9_]+",
    "main_variant": "[A-Za-z0-9_]+",
    "choices": "",
    "readings": "[a-z0-9.-]+",
}
#: What an evaluation job reads besides its scenes: nothing, the group's dynamics model and
#: its training run, or the ten PPO policies of its environment.
INPUTS = ("", "model", "policies")


@dataclass(frozen=True)
class Method:
    """One evaluated method."""

    #: The records' ``method``.
    name: str
    #: The display label's name (``robe.evaluation.records.method_label``).
    label: str
    #: Its runner, one rollout on a settled scene -> its record: a module of
    #: ``robe.evaluation.runners`` by its name.
    runner: str
    #: What its job reads (``INPUTS``).
    inputs: str = ""
    #: What its group name's key is (``KEYS``).
    key: str = ""
    #: The keys it takes, where they are a fixed few (PPO's environments); each is its own
    #: name in ``evaluate.methods`` (``config_names``).
    choices: tuple[str, ...] = ()
    #: An upper bound measured in the simulator: a diagnostic row, kept out of the method
    #: tables and never counted as a method.
    bound: bool = False

    def __post_init__(self) -> None:
        if "-" in self.name or self.key not in KEYS or self.inputs not in INPUTS:
            raise ValueError(f"method {self.name!r}: bad name, key or inputs")

    @property
    def robe_row(self) -> bool:
        """Whether it is a row of RoBE: it plans on the learned model, and is no bound."""
        return self.inputs == "model" and not self.bound


METHODS: tuple[Method, ...] = (
    Method("robe", "RoBE", "one_action", inputs="model", key="variants"),
    # RoBE with up to three actions, on the main variant.
    Method("robe_multi", "RoBE multi-step", "closed_loop", inputs="model", key="main_variant"),
    Method("geometric", "Geometric", "one_action"),
    # PPO trained in the simulator (sim) or on the learned model (model).
    Method("ppo", "PPO", "one_action", inputs="policies", key="choices", choices=("sim", "model")),
    # One group per planner: shorter jobs, resumed apart.
    Method("ceiling", "Ceiling", "upper_bound", key="readings", bound=True),
    Method("headroom", "Headroom", "upper_bound", inputs="model", key="main_variant", bound=True),
)
BY_NAME: dict[str, Method] = {m.name: m for m in METHODS}
#: The records' method names.
NAMES: tuple[str, ...] = tuple(BY_NAME)
#: The upper bounds' names.
UPPER_BOUNDS: tuple[str, ...] = tuple(m.name for m in METHODS if m.bound)


def method_of(name: str) -> Method:
    """The method of this name; a one-line error for an unknown one."""
    if name not in BY_NAME:
        raise ValueError(f"unknown method {name!r}; choose one of {', '.join(NAMES)}")
    return BY_NAME[name]


def config_names() -> tuple[str, ...]:
    """The names of ``evaluate.methods``: a method's, or ``<method>_<choice>`` per choice
    (ppo_sim, ppo_model)."""
    return tuple(n for m in METHODS for n in ([f"{m.name}_{c}" for c in m.choices] or [m.name]))


def group_name(name: str, key: str = "") -> str:
    """A group's name: ``<method>-<key>``, or the method's own without a key."""
    return f"{method_of(name).name}-{key}" if key else method_of(name).name


def parse_group(group: str) -> tuple[Method, str]:
    """(method, key) of a group's name (``group_name``)."""
    name, _, key = group.partition("-")
    return method_of(name), key


def group_pattern() -> str:
    """The regular expression of every group name (the workflow's ``group`` wildcard)."""
    forms = []
    for m in METHODS:
        if m.choices:
            forms += [group_name(m.name, c) for c in m.choices]
        else:
            forms.append(f"{m.name}-{KEYS[m.key]}" if m.key else m.name)
    return "|".join(forms)
