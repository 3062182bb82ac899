"""The paper's Table I and Table II beside ours, from per-rollout records, and their files.

* ``table1`` / ``table1_long``: F1 mean +- std (and n) per distribution x method, beside the
  paper's Table I (``PAPER_TABLE1``).
* ``table2`` / ``table2_long``: RoBE's F1 per target on the combo distribution, beside the
  paper's Table II (``PAPER_TABLE2``), plus an overall row.
* ``write_tables`` writes them and the paired differences (``robe.evaluation.bootstrap``) as
  CSV, Markdown and LaTeX, atomically and deterministically.

Standard deviations are sample standard deviations (ddof=1, pandas' default).
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd

from robe.evaluation.bootstrap import all_paired_differences, distribution_shift
from robe.evaluation.formats import tex_cell, tex_escape, to_csv, to_latex, to_markdown
from robe.evaluation.records import (
    DISTRIBUTION_NAMES,
    FALLBACKS,
    OVERALL,
    TARGET_NAMES,
    distribution_order,
    label_order,
    with_labels,
)
from robe.files import write_text
from robe.geometry.body import TARGETS

#: Our rows that the paper's three methods correspond to, and the paper's names for them.
PAPER_NAMES: dict[str, str] = {"RoBE": "RoBE", "PPO (sim)": "PPO", "Geometric": "Geometric"}
#: Labels of the three methods in the paper, in its column order.
PAPER_LABELS: tuple[str, ...] = tuple(PAPER_NAMES)

#: Paper Table I, simulation rows: distribution -> label -> (F1 mean, F1 std).
PAPER_TABLE1: dict[str, dict[str, tuple[float, float]]] = {
    "training": {"RoBE": (0.77, 0.23), "PPO": (0.25, 0.40), "Geometric": (0.41, 0.23)},
    "body": {"RoBE": (0.72, 0.25), "PPO": (0.31, 0.40), "Geometric": (0.43, 0.23)},
    "pose": {"RoBE": (0.67, 0.29), "PPO": (0.26, 0.38), "Geometric": (0.39, 0.26)},
    "blanket": {"RoBE": (0.72, 0.25), "PPO": (0.27, 0.39), "Geometric": (0.39, 0.25)},
    "combo": {"RoBE": (0.65, 0.30), "PPO": (0.33, 0.38), "Geometric": (0.41, 0.31)},
}

#: Paper Table II, "Simulation, Combo Dist." column: target -> (RoBE F1 mean, std), in the
#: paper's row order. The paper lists only these seven targets (those the real robot can reach);
#: its "Overall (Mean)" row is over all ten targets.
PAPER_TABLE2: dict[str, tuple[float, float]] = {
    "right_arm": (0.50, 0.32),
    "right_lower_leg": (0.57, 0.29),
    "upper_body": (0.87, 0.12),
    "right_leg": (0.52, 0.22),
    "both_lower_legs": (0.77, 0.18),
    "lower_body": (0.84, 0.10),
    "entire_body": (0.96, 0.09),
}
PAPER_TABLE2_OVERALL: tuple[float, float] = (0.65, 0.30)

#: Table II row order: the paper's seven targets, then the other three, then overall.
TABLE2_ROWS: tuple[str, ...] = (
    *PAPER_TABLE2,
    *(t for t in TARGETS if t not in PAPER_TABLE2),
    OVERALL,
)


_DASH = "—"


# --------------------------------------------------------------------------- formatting


def _fmt(x: float, digits: int = 2) -> str:
    return _DASH if x is None or not math.isfinite(x) else f"{x:.{digits}f}"


def format_cell(mean: float, std: float, n: int | None = None, pm: str = "±") -> str:
    """ "0.77 ± 0.23", with " (n=500)" when n is given; "—" when there is no mean."""
    if mean is None or not math.isfinite(mean):
        return _DASH
    text = _fmt(mean) if std is None or not math.isfinite(std) else f"{mean:.2f} {pm} {std:.2f}"
    return text if n is None else f"{text} (n={n})"


def _stats(f1: pd.Series) -> tuple[int, float, float]:
    # Sorted first, so that the sums (hence the files written) do not depend on row order.
    f1 = f1.dropna().sort_values(ignore_index=True)
    n = len(f1)
    return n, (float(f1.mean()) if n else math.nan), (float(f1.std()) if n > 1 else math.nan)


# --------------------------------------------------------------------------- Table I


#: A record's per-action grasp validity (``robe.evaluation.records.RECORD_DEFAULTS``).
GRASP_STEPS = ("grasp_valid_step1", "grasp_valid_step2", "grasp_valid_step3")


def _grasps(cell: pd.DataFrame) -> np.ndarray:
    """The grasp validity (1.0 / 0.0) of every action the cell's rollouts executed, each
    once: a closed loop's every step, a one-action rollout's one; nothing for a rollout
    whose plan failed or whose cloth exploded (no grasp was made and scored)."""
    steps = [c for c in GRASP_STEPS if c in cell]
    held = cell[steps].apply(pd.to_numeric, errors="coerce").to_numpy(float)
    held = held.reshape(len(cell), len(steps))
    if "grasp_valid" in cell:  # a record without per-step columns filled: its one action
        one = pd.to_numeric(cell["grasp_valid"], errors="coerce").to_numpy(float)
        none = ~np.isfinite(held).any(axis=1)
        held = np.column_stack([held, np.where(none, one, np.nan)])
    return held[np.isfinite(held)]


def _cell_stats(cell: pd.DataFrame) -> dict:
    """Numbers of one table cell: F1 (reference) and paper-text F1 mean/std, how often an
    executed action's grasp held cloth, how many plans failed or exploded, and the mean
    predicted-minus-simulated F1 where the method predicts (RoBE)."""
    n, mean, std = _stats(cell["f1"]) if len(cell) else (0, math.nan, math.nan)
    out = {"n": n, "mean": mean, "std": std}
    if "f1_paper" in cell:
        _, out["paper_f1_mean"], out["paper_f1_std"] = _stats(cell["f1_paper"])
    if "grasp_valid" in cell or GRASP_STEPS[0] in cell:
        held = _grasps(cell)
        out["grasps"] = int(held.size)
        out["grasp_valid"] = float(np.sort(held).mean()) if held.size else math.nan
    if "status" in cell:
        for status in ("plan_failed", "exploded"):
            out[status] = int((cell["status"] == status).sum())
    if "fallback" in cell:
        taken = cell["fallback"].fillna("").astype(str).str.split("+")
        for name in FALLBACKS:
            out[f"fallback_{name}"] = int(taken.map(lambda parts, n=name: n in parts).sum())
    if "steps" in cell:
        out["actions"] = float(cell["steps"].mean()) if n else math.nan
    if "predicted_f1_low" in cell:
        lo, hi = cell["predicted_f1_low"].to_numpy(float), cell["predicted_f1_high"].to_numpy(float)
        ok = np.isfinite(lo) & np.isfinite(hi)
        f1 = cell["f1"].to_numpy(float)
        out["calibration"] = (
            float(np.mean((f1[ok] >= lo[ok]) & (f1[ok] <= hi[ok]))) if ok.any() else math.nan
        )
    if "predicted_f1" in cell:
        pred = cell["predicted_f1"].to_numpy(float)
        ok = np.isfinite(pred)
        out["bias"] = (
            float(np.sort(pred[ok] - cell["f1"].to_numpy(float)[ok]).mean())
            if ok.any()
            else math.nan
        )
    return out


def table1_long(df: pd.DataFrame, main_variant: str, main_planner: str):
    """Tidy Table I: one row per (distribution, label) with n, F1 mean and std, the paper's
    mean and std, the formatted cell, and the diagnostics of ``_cell_stats``. Every paper
    distribution and paper method appears (n = 0, NaN where the data has none); the other
    rows appear when present."""
    df = with_labels(df, main_variant, main_planner)
    labels = label_order([*df["label"].unique(), *PAPER_LABELS])
    cells = dict(tuple(df.groupby(["distribution", "label"], sort=True)))
    rows = []
    for dist in distribution_order(df["distribution"].unique()):
        for label in labels:
            cell = cells.get((dist, label), df.iloc[:0])
            paper_name = PAPER_NAMES.get(label)
            paper = PAPER_TABLE1.get(dist, {}).get(paper_name, (math.nan, math.nan))
            rows.append(_table_row("distribution", dist, label, cell, paper))
    return pd.DataFrame(rows).astype({"n": "int64"})


def _table_row(
    key: str, value: str, label: str, cell: pd.DataFrame, paper: tuple[float, float]
) -> dict:
    """One row of a tidy table: our statistics of ``cell`` beside the paper's (mean, std)."""
    stats = _cell_stats(cell)
    return {
        key: value,
        "label": label,
        "n": stats.pop("n"),
        "mean": stats["mean"],
        "std": stats["std"],
        "paper_mean": paper[0],
        "paper_std": paper[1],
        "formatted": format_cell(stats["mean"], stats["std"], len(cell)) if len(cell) else _DASH,
        **{k: v for k, v in stats.items() if k not in ("mean", "std")},
    }


def _has_paper(long: pd.DataFrame, label: str) -> bool:
    return label in PAPER_LABELS and bool(
        long.loc[long["label"] == label, "paper_mean"].notna().any()
    )


def _wide(long: pd.DataFrame, row: str) -> pd.DataFrame:
    """Wide frame: index = ``row`` values; per label its formatted cells, and for the paper's
    methods a "<label> (paper's table)" column beside them."""
    out = {}
    for label in dict.fromkeys(long["label"]):
        part = long[long["label"] == label].set_index(row)
        out[label] = part["formatted"]
        if _has_paper(long, label):
            out[f"{PAPER_NAMES[label]} (paper's table)"] = pd.Series(
                [
                    format_cell(m, s)
                    for m, s in zip(part["paper_mean"], part["paper_std"], strict=True)
                ],
                index=part.index,
            )
    wide = pd.DataFrame(out)
    wide.index.name = row
    wide.columns.name = None
    return wide


def table1(df: pd.DataFrame, main_variant: str, main_planner: str) -> pd.DataFrame:
    """Table I: index = distribution (paper order), columns "RoBE", "RoBE (paper's table)",
    other RoBE variants, "PPO", "PPO (paper's table)", "Geometric", "Geometric (paper's
    table)"; our cells read "mean ± std (n=N)". Numeric values: ``table1_long``."""
    return _wide(table1_long(df, main_variant, main_planner), "distribution")


# --------------------------------------------------------------------------- Table II


def table2_long(
    df: pd.DataFrame,
    main_variant: str,
    distribution: str = "combo",
    *,
    main_planner: str,
) -> pd.DataFrame:
    """Tidy Table II: main-variant RoBE F1 per target on ``distribution`` (n, mean, std,
    paper_mean, paper_std, formatted), rows in ``TABLE2_ROWS`` order ending with "overall"
    (all rollouts of that distribution). The paper's values are given for combo only."""
    df = with_labels(df, main_variant, main_planner)
    sub = df[(df["label"] == "RoBE") & (df["distribution"] == distribution)]
    groups = dict(tuple(sub.groupby("target", sort=True)))
    extra = sorted(set(groups) - set(TABLE2_ROWS))
    rows = []
    for target in [*TABLE2_ROWS[:-1], *extra, OVERALL]:
        cell = sub if target == OVERALL else groups.get(target, sub.iloc[:0])
        paper = (math.nan, math.nan)
        if distribution == "combo":
            paper = PAPER_TABLE2_OVERALL if target == OVERALL else PAPER_TABLE2.get(target, paper)
        rows.append(_table_row("target", target, "RoBE", cell, paper))
    return pd.DataFrame(rows).astype({"n": "int64"})


def table2(
    df: pd.DataFrame, main_variant: str, distribution: str = "combo", *, main_planner: str
) -> pd.DataFrame:
    """Table II: index = target (paper's seven, the other three, "overall"), columns "RoBE"
    ("mean ± std (n=N)") and "RoBE (paper's table)" ("—" where the paper has no value)."""
    return _wide(table2_long(df, main_variant, distribution, main_planner=main_planner), "target")


def _display_tables(long: pd.DataFrame, row: str, names: Mapping[str, str]):
    """(header, markdown rows, latex rows) for a tidy table with ours + paper columns."""
    labels = list(dict.fromkeys(long["label"]))
    with_paper = [_has_paper(long, x) for x in labels]
    header = [row.capitalize()]
    for label, paper in zip(labels, with_paper, strict=True):
        header += [f"{label} (ours)", f"{PAPER_NAMES[label]} (paper's table)"] if paper else [label]
    md_rows, tex_rows = [], []
    for key in dict.fromkeys(long[row]):
        part = long[long[row] == key].set_index("label")
        md, tex = [names.get(key, key)], [tex_escape(names.get(key, key))]
        for label, paper in zip(labels, with_paper, strict=True):
            r = part.loc[label]
            md.append(r["formatted"])
            tex.append(tex_cell(r["mean"], r["std"]))
            if paper:
                md.append(format_cell(r["paper_mean"], r["paper_std"]))
                tex.append(tex_cell(r["paper_mean"], r["paper_std"]))
        md_rows.append(md)
        tex_rows.append(tex)
    return header, md_rows, tex_rows


def _p(p: float) -> str:
    return "<0.001" if p < 0.001 else f"{p:.3f}"


def _differences_display(diffs: pd.DataFrame):
    header = ["Comparison", "Distribution", "n", "Mean a", "Mean b", "Mean diff", "95% CI"]
    header += ["p (Holm)"]
    md_rows, tex_rows = [], []
    for r in diffs.itertuples(index=False):
        comp = f"{r.a} - {r.b}"
        dist = DISTRIBUTION_NAMES.get(r.distribution, r.distribution)
        nums = [f"{r.mean_a:.3f}", f"{r.mean_b:.3f}", f"{r.mean_diff:+.3f}"]
        ci = f"[{r.ci_low:+.3f}, {r.ci_high:+.3f}]"
        md_rows.append([comp, dist, str(r.n), *nums, ci, _p(r.p_holm)])
        tex_rows.append(
            [
                f"{tex_escape(r.a)} $-$ {tex_escape(r.b)}",
                tex_escape(dist),
                str(r.n),
                *(f"${x}$" for x in nums),
                f"${ci}$",
                f"${_p(r.p_holm)}$",
            ]
        )
    return header, md_rows, tex_rows


def _differences_note(diffs: pd.DataFrame, n_boot: int, seed: int) -> str:
    """The differences table's heading: what it shows, how many intervals, how to read them."""
    m = len(diffs)
    comparisons = len(diffs[["a", "b"]].drop_duplicates())
    return (
        "Paired F1 differences (a - b) over shared (distribution, scene_seed); "
        f"percentile bootstrap 95% CI, {n_boot} resamples within targets, seed {seed}. "
        f"{m} intervals ({comparisons} comparisons over their distributions), each at its own "
        "95% level; p (Holm): the two-sided p-value of a zero difference from the resamples' "
        f"standard error (normal approximation), Holm-Bonferroni adjusted over all {m} rows, "
        "so that the rows with p (Holm) < 0.05 differ from zero at a familywise error rate "
        "of at most 5%"
    )


def _diagnostics_display(long: pd.DataFrame):
    """Per cell: rollouts, the share of executed actions whose grasp held cloth, failed plans,
    explosions, the geometric rule's fallbacks (edge search, snapped grasp), actions per
    rollout, the mean predicted-minus-simulated F1 (RoBE) and how often an ensemble's interval
    held the simulated F1, from ``table1_long``."""
    header = [
        "Distribution",
        "Method",
        "n",
        "Grasp on cloth (of actions executed)",
        "Plan failed",
        "Exploded",
        "Geometric fallbacks (edge / grasp snapped)",
        "Actions",
        "Predicted - simulated F1",
        "Inside predicted 80% interval",
    ]

    def num(x: float, fmt: str) -> str:
        return "—" if not math.isfinite(x) else format(x, fmt)

    md_rows = []
    for r in long[long["n"] > 0].itertuples(index=False):
        md_rows.append(
            [
                DISTRIBUTION_NAMES.get(r.distribution, r.distribution),
                r.label,
                str(r.n),
                "—" if not math.isfinite(r.grasp_valid) else f"{100 * r.grasp_valid:.0f}%",
                str(r.plan_failed),
                str(r.exploded),
                f"{r.fallback_edge} / {r.fallback_snapped}" if r.label == "Geometric" else "—",
                num(r.actions, ".2f"),
                num(r.bias, "+.3f"),
                "—" if not math.isfinite(r.calibration) else f"{100 * r.calibration:.0f}%",
            ]
        )
    return header, md_rows


def write_tables(
    df: pd.DataFrame,
    main_variant: str,
    out_dir: str | os.PathLike,
    n_boot: int = 2000,
    seed: int = 0,
    *,
    main_planner: str,
) -> dict[str, Path]:
    """Write into ``out_dir``: table1 and table2 (.csv tidy numbers with every diagnostic,
    .md, .tex), table1_paper_f1.md (the paper-text F-score), diagnostics.md, differences
    (.csv, .md, .tex) and shift (.csv, .md: off the training distribution); return {file
    name: path}. Same input -> byte-identical files."""
    out_dir = Path(out_dir)
    t1 = table1_long(df, main_variant, main_planner)
    t2 = table2_long(df, main_variant, main_planner=main_planner)
    diffs = all_paired_differences(
        df, main_variant, n_boot=n_boot, seed=seed, main_planner=main_planner
    )
    sd_note = "F1 mean +- sample std (ddof=1) over rollouts; the reference's F-score"
    written: dict[str, Path] = {}

    def put(name: str, text: str) -> None:
        written[name] = write_text(out_dir / name, text)

    for stem, long, row, names, title in (
        ("table1", t1, "distribution", DISTRIBUTION_NAMES, "Table I: F1 by distribution"),
        ("table2", t2, "target", TARGET_NAMES, "Table II: RoBE F1 per target (Combo. Dist.)"),
    ):
        header, md_rows, tex_rows = _display_tables(long, row, names)
        put(f"{stem}.csv", to_csv(long))
        put(f"{stem}.md", f"{title} ({sd_note}; n = rollouts)\n\n" + to_markdown(header, md_rows))
        tex_header = [tex_escape(h) for h in header]
        put(f"{stem}.tex", to_latex(tex_header, tex_rows, f"{title}. {sd_note}."))
    paper_f1 = t1.assign(
        mean=t1["paper_f1_mean"],
        std=t1["paper_f1_std"],
        formatted=[
            format_cell(m, sd, n) if n else _DASH
            for m, sd, n in zip(t1["paper_f1_mean"], t1["paper_f1_std"], t1["n"], strict=True)
        ],
    )
    header, md_rows, _ = _display_tables(paper_f1, "distribution", DISTRIBUTION_NAMES)
    put(
        "table1_paper_f1.md",
        "Table I with the paper text's F-score (w = |chi_t| / |chi|, every bare non-target "
        "point), ours beside the paper's values\n\n" + to_markdown(header, md_rows),
    )
    header, md_rows = _diagnostics_display(t1)
    put(
        "diagnostics.md",
        "Per cell: how often an executed action's grasp held cloth (every action of a "
        "closed loop; none where the plan failed or the cloth exploded), failed plans and "
        "cloth explosions (counted with F1 0; a closed loop keeps the F1 its earlier actions "
        "reached), how often the geometric rule fell back (its edge search to the bed's edge, "
        "its grasp snapped to the cloth), actions per rollout, RoBE's mean predicted minus "
        "simulated F1, "
        "and how often an ensemble's predicted interval held the simulated F1\n\n"
        + to_markdown(header, md_rows, left=2),
    )
    header, md_rows, tex_rows = _differences_display(diffs)
    put("differences.csv", to_csv(diffs))
    note = _differences_note(diffs, n_boot, seed)
    put("differences.md", f"{note}\n\n" + to_markdown(header, md_rows, left=2))
    put("differences.tex", to_latex([tex_escape(h) for h in header], tex_rows, note + "."))
    shift = distribution_shift(df, main_variant, n_boot, seed, main_planner=main_planner)
    header, md_rows, _ = _differences_display(shift.assign(a=shift["label"], b="Training Dist."))
    put("shift.csv", to_csv(shift))
    put(
        "shift.md",
        "Each row's F1 on a distribution (Mean a) minus on the training distribution (Mean b): "
        "different scenes, so unpaired; each side resampled within its targets, "
        f"{n_boot} resamples, seed {seed}; p (Holm) over the {len(shift)} rows\n\n"
        + to_markdown(header, md_rows, left=2),
    )
    return written
