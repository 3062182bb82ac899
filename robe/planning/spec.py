"""A planner's name: the one grammar that the config, the CLI, the records and the tables read.

A name is an objective reading (``robe.geometry.objective.READINGS``) and optional parts
(``PARTS``), each ``-<token>`` or ``-<token><number>`` and each setting one
``robe.planning.settings.PlanConfig`` field::

    <reading>[-risk<k>][-warm][-margin<m>][-trust<r>][-jitter<s>][-expected<s>]
             [-iterations<n>][-cloth]

``parse`` reads the parts in any order and keeps them as written, so ``str(parse(name))``
is ``name``; ``planner_name`` writes them in the order above. A config writes that order
without the risk (``PATTERN``, filled into config/schema.yaml): the workflow appends an
ensemble's risk weight to its planner's full name (``with_risk``). ``label`` and
``bound_label`` are the words the tables use. Numbers are shown as written, so the tables
quote the config.
"""

from __future__ import annotations

from dataclasses import dataclass

from robe.geometry.objective import READINGS

#: The planner that ``robe plan`` and the ranking measurement use unless told otherwise:
#: the workflow's main planner in config/config.yaml (``evaluate.readings``' first). Six
#: generations plan the coverage model as well as 38 (experiments/coverage_model).
DEFAULT_PLANNER = "fscore-warm-iterations6"
#: Display names of the readings, in the tables' labels.
READING_NAMES = {
    "paper": "paper objective",
    "reference": "reference objective",
    "fscore": "F-score objective",
}


@dataclass(frozen=True)
class Part:
    """One optional part of a planner name."""

    token: str
    #: The PlanConfig field it sets.
    field: str
    #: What it means (the CLI's help).
    help: str
    #: The placeholder of the part's number in the grammar ("k" of "-risk<k>"); "" for a
    #: flag, which sets its field to ``value`` ("-warm": start "geometric").
    number: str = ""
    value: str = ""
    #: A number that counts (an int >= 1) rather than measures (a float).
    count: bool = False
    #: The token of the part it refines (a config writes it only right after that one).
    after: str | None = None
    #: The tables' words with the part and without it (where the main planner has it); a
    #: number's words are its token and value ("margin 5").
    on: str = ""
    off: str = ""
    unit: str = ""

    def argument(self) -> str:
        """The part as the grammar writes it: ``-warm``, ``-margin<m>``."""
        return f"-{self.token}<{self.number}>" if self.number else f"-{self.token}"


#: The parts in the order ``planner_name`` writes them (the tables list them in it too).
PARTS: tuple[Part, ...] = (
    Part("risk", "risk", "an ensemble scores its members' mean objective minus k spreads", "k"),
    Part(
        "warm",
        "start",
        "start CMA-ES from the geometric action, scored first",
        value="geometric",
        on="warm start",
        off="reference start",
    ),
    Part(
        "margin",
        "margin",
        "keep the rule's action unless a candidate's objective beats it by m",
        "m",
        after="warm",
        off="no margin",
    ),
    Part(
        "trust",
        "trust",
        "search only within r m of the rule's action, per coordinate",
        "r",
        after="warm",
        off="no trust",
        unit=" m",
    ),
    Part(
        "jitter",
        "jitter",
        "score each candidate as its mean over copies jittered by s m",
        "s",
        off="no jitter",
        unit=" m",
    ),
    Part(
        "expected",
        "expected",
        "score expected coverage, each predicted node off by s m (sd, per coordinate)",
        "s",
        off="hard coverage",
        unit=" m",
    ),
    # Without it a search keeps the base settings' budget (plan.iterations).
    Part(
        "iterations",
        "iterations",
        "search n CMA-ES generations instead of the base settings'",
        "n",
        count=True,
        off="base iterations",
    ),
    Part(
        "cloth",
        "grasp",
        "move every grasp to the nearest observed cloth point",
        value="cloth",
        on="grasps on cloth",
        off="grasps anywhere",
    ),
)
_BY_TOKEN = {p.token: p for p in PARTS}
#: The part a config never writes: the workflow adds an ensemble's risk weights.
RISK = "risk"
#: The part that sizes the search (a name without it keeps the base settings' budget).
BUDGET = "iterations"


def _regex(part: Part) -> str:
    number = "" if not part.number else "[1-9][0-9]*" if part.count else "[0-9.]+"
    refined = "".join(f"({_regex(p)})?" for p in PARTS if p.after == part.token)
    return f"-{part.token}{number}{refined}"


#: The planner names a config may write (config/schema.yaml's planners): the parts in
#: ``PARTS``' order, a refinement only after the part it refines, no risk.
PATTERN = (
    f"^({'|'.join(READINGS)})"
    + "".join(f"({_regex(p)})?" for p in PARTS if p.token != RISK and p.after is None)
    + "$"
)


@dataclass(frozen=True)
class Planner:
    """A parsed planner name: the reading and its parts as written, in the name's order."""

    reading: str
    #: (token, number as written, "" for a flag), one per part.
    parts: tuple[tuple[str, str], ...] = ()

    def __str__(self) -> str:
        return self.reading + "".join(f"-{token}{number}" for token, number in self.parts)

    def get(self, token: str) -> str | None:
        """A part's number as written ("" for a flag), None where the name lacks it."""
        return dict(self.parts).get(token)

    @property
    def iterations(self) -> int | None:
        """The search's budget where the name gives it."""
        number = self.get(BUDGET)
        return None if number is None else int(number)

    def settings(self) -> dict:
        """PlanConfig overrides of what the name writes: the reading and each part's field."""
        out: dict = {"reading": self.reading}
        for token, number in self.parts:
            part = _BY_TOKEN[token]
            out[part.field] = part.value or (int(number) if part.count else float(number))
        return out

    def without(self, token: str) -> Planner:
        """The same planner without one part (the others as written)."""
        return Planner(self.reading, tuple(p for p in self.parts if p[0] != token))


def _part(name: str, token: str) -> tuple[str, str]:
    """(token, number as written) of one part of ``name``, checked."""
    part = next((p for p in PARTS if token.startswith(p.token)), None)
    number = token.removeprefix(part.token) if part else ""
    if part is None or (number and not part.number):  # "warm5" is no part
        raise ValueError(f"planner {name!r}: unknown part {token!r}")
    if part.count:
        if not number.isdecimal():
            raise ValueError(f"planner {name!r}: unknown part {token!r}")
        if int(number) < 1:
            raise ValueError(f"planner {name!r}: a search needs 1 iteration or more")
    elif part.number:
        try:
            float(number)
        except ValueError:
            raise ValueError(f"planner {name!r}: {token!r} needs a number") from None
    return part.token, number


def parse(name: str) -> Planner:
    """The planner a name writes; ``ValueError`` naming what is wrong (an unknown reading or
    part, a part given twice, a part without its number)."""
    reading, *tokens = name.split("-")
    if reading not in READINGS:
        raise ValueError(
            f"planner {name!r}: unknown reading {reading!r}; choose one of {', '.join(READINGS)}"
        )
    parts = tuple(_part(name, t) for t in tokens)
    twice = sorted({t for t, _ in parts if [p for p, _ in parts].count(t) > 1})
    if twice:
        raise ValueError(f"planner {name!r}: {', '.join(twice)} given twice")
    return Planner(reading, parts)


def planner_name(
    reading: str,
    risk: float = 0.0,
    start: str = "reference",
    grasp: str = "any",
    margin: float = 0.0,
    trust: float = 0.0,
    jitter: float = 0.0,
    expected: float = 0.0,
    iterations: int | None = None,
) -> str:
    """The name of a planner with these PlanConfig settings, its parts in ``PARTS``' order
    (a number part only where it is set, a flag where its field has the flag's value)."""
    given = {
        "risk": risk,
        "start": start,
        "grasp": grasp,
        "margin": margin,
        "trust": trust,
        "jitter": jitter,
        "expected": expected,
        "iterations": iterations,
    }
    parts = []
    for part in PARTS:
        value = given[part.field]
        if not part.number:
            parts += [(part.token, "")] if value == part.value else []
        elif part.count:
            parts += [(part.token, str(value))] if value is not None else []
        elif value:
            parts.append((part.token, f"{value:g}"))
    return str(Planner(reading, tuple(parts)))


def with_iterations(planner: str, iterations: int) -> str:
    """The same planner with a search of ``iterations`` generations (its other parts kept)."""
    p = parse(planner).without(BUDGET)
    return str(Planner(p.reading, (*p.parts, (BUDGET, str(int(iterations))))))


def with_risk(planner: str, risk: float) -> str:
    """An ensemble's planner scoring ``risk`` spreads below the members' mean: ``planner``
    with "-risk<k>" appended."""
    return f"{planner}-{RISK}{risk:g}"


def without_risk(planner: str) -> str:
    """The planner with its risk weight taken out: the same planner scoring the members' mean."""
    return str(parse(planner).without(RISK))


def label(planner: str, main_planner: str) -> list[str]:
    """The table label's parts of a RoBE row's planner (``READING_NAMES``, "mean - 1 x
    spread", "warm start", "margin 5", ...): what differs from the main planner, in
    ``PARTS``' order (none for "", a row without a planner); a risk weight always."""
    if not planner:
        return []
    mine, main = parse(planner), parse(main_planner) if main_planner else Planner("")
    out = [READING_NAMES.get(mine.reading, mine.reading)] if mine.reading != main.reading else []
    for part in PARTS:
        number = mine.get(part.token)
        if part.token == RISK:
            out += [f"mean - {number} x spread"] if number else []
        elif number != main.get(part.token):
            out.append(_words(part, number))
    return out


def bound_label(planner: str) -> list[str]:
    """The label's parts of an upper bound's planner: the reading and every part written
    (none for "")."""
    if not planner:
        return []
    mine = parse(planner)
    parts = [p for p in PARTS if p.token != RISK and mine.get(p.token) is not None]
    return [READING_NAMES.get(mine.reading, mine.reading)] + [
        _words(p, mine.get(p.token)) for p in parts
    ]


def _words(part: Part, number: str | None) -> str:
    if number is None:
        return part.off
    return f"{part.token} {number}{part.unit}" if part.number else part.on


def grammar() -> str:
    """The grammar in words, for help texts: the readings and what each part means."""
    parts = ", ".join(f"{p.argument()} ({p.help})" for p in PARTS)
    readings = ", ".join(READINGS)
    return f"an objective reading ({readings}) with optional parts, in any order: {parts}"
