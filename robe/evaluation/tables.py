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

import pandas as pd

from robe.evaluation.bootstrap import all_paired_differences
from robe.evaluation.formats import tex_cell, tex_escape, to_csv, to_latex, to_markdown
from robe.evaluation.records import (
    DISTRIBUTION_NAMES,
    OVERALL,
    TARGET_NAMES,
    distribution_order,
    label_order,
    with_labels,
)
from robe.files import write_text
from robe.geometry.body import TARGETS

#: Labels of the three methods in the paper, in its column order.
PAPER_LABELS: tuple[str, ...] = ("RoBE", "PPO", "Geometric")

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


def table1_long(df: pd.DataFrame, main_variant: str) -> pd.DataFrame:
    """Tidy Table I: one row per (distribution, label) with n, mean, std, paper_mean,
    paper_std and the formatted cell. Every paper distribution and paper method appears
    (n=0, NaN statistics where the data has none); other RoBE variants appear when present."""
    df = with_labels(df, main_variant)
    labels = label_order([*df["label"].unique(), *PAPER_LABELS])
    groups = {k: g["f1"] for k, g in df.groupby(["distribution", "label"], sort=True)}
    rows = []
    for dist in distribution_order(df["distribution"].unique()):
        for label in labels:
            f1 = groups.get((dist, label), pd.Series([], dtype=float))
            paper = PAPER_TABLE1.get(dist, {}).get(label, (math.nan, math.nan))
            rows.append(_table_row("distribution", dist, label, f1, paper))
    return pd.DataFrame(rows).astype({"n": "int64"})


def _table_row(key: str, value: str, label: str, f1: pd.Series, paper: tuple[float, float]) -> dict:
    """One row of a tidy table: our statistics of ``f1`` beside the paper's (mean, std)."""
    n, mean, std = _stats(f1)
    return {
        key: value,
        "label": label,
        "n": n,
        "mean": mean,
        "std": std,
        "paper_mean": paper[0],
        "paper_std": paper[1],
        "formatted": format_cell(mean, std, n) if n else _DASH,
    }


def _has_paper(long: pd.DataFrame, label: str) -> bool:
    return label in PAPER_LABELS and bool(
        long.loc[long["label"] == label, "paper_mean"].notna().any()
    )


def _wide(long: pd.DataFrame, row: str) -> pd.DataFrame:
    """Wide frame: index = ``row`` values; per label its formatted cells, and for the paper's
    methods a "<label> (paper)" column beside them."""
    out = {}
    for label in dict.fromkeys(long["label"]):
        part = long[long["label"] == label].set_index(row)
        out[label] = part["formatted"]
        if _has_paper(long, label):
            out[f"{label} (paper)"] = pd.Series(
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


def table1(df: pd.DataFrame, main_variant: str) -> pd.DataFrame:
    """Table I: index = distribution (paper order), columns "RoBE", "RoBE (paper)", other RoBE
    variants, "PPO", "PPO (paper)", "Geometric", "Geometric (paper)"; our cells read
    "mean ± std (n=N)". Numeric values: ``table1_long``."""
    return _wide(table1_long(df, main_variant), "distribution")


# --------------------------------------------------------------------------- Table II


def table2_long(df: pd.DataFrame, main_variant: str, distribution: str = "combo") -> pd.DataFrame:
    """Tidy Table II: main-variant RoBE F1 per target on ``distribution`` (n, mean, std,
    paper_mean, paper_std, formatted), rows in ``TABLE2_ROWS`` order ending with "overall"
    (all rollouts of that distribution). The paper's values are given for combo only."""
    df = with_labels(df, main_variant)
    sub = df[(df["label"] == "RoBE") & (df["distribution"] == distribution)]
    groups = {k: g["f1"] for k, g in sub.groupby("target", sort=True)}
    extra = sorted(set(groups) - set(TABLE2_ROWS))
    rows = []
    for target in [*TABLE2_ROWS[:-1], *extra, OVERALL]:
        f1 = sub["f1"] if target == OVERALL else groups.get(target, pd.Series([], dtype=float))
        paper = (math.nan, math.nan)
        if distribution == "combo":
            paper = PAPER_TABLE2_OVERALL if target == OVERALL else PAPER_TABLE2.get(target, paper)
        rows.append(_table_row("target", target, "RoBE", f1, paper))
    return pd.DataFrame(rows).astype({"n": "int64"})


def table2(df: pd.DataFrame, main_variant: str, distribution: str = "combo") -> pd.DataFrame:
    """Table II: index = target (paper's seven, the other three, "overall"), columns "RoBE"
    ("mean ± std (n=N)") and "RoBE (paper)" ("—" where the paper has no value)."""
    return _wide(table2_long(df, main_variant, distribution), "target")


def _display_tables(long: pd.DataFrame, row: str, names: Mapping[str, str]):
    """(header, markdown rows, latex rows) for a tidy table with ours + paper columns."""
    labels = list(dict.fromkeys(long["label"]))
    with_paper = [_has_paper(long, x) for x in labels]
    header = [row.capitalize()]
    for label, paper in zip(labels, with_paper, strict=True):
        header += [f"{label} (ours)", f"{label} (paper)"] if paper else [label]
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


def _differences_display(diffs: pd.DataFrame):
    header = ["Comparison", "Distribution", "n", "Mean a", "Mean b", "Mean diff", "95% CI"]
    md_rows, tex_rows = [], []
    for r in diffs.itertuples(index=False):
        comp = f"{r.a} - {r.b}"
        dist = DISTRIBUTION_NAMES.get(r.distribution, r.distribution)
        nums = [f"{r.mean_a:.3f}", f"{r.mean_b:.3f}", f"{r.mean_diff:+.3f}"]
        md_rows.append([comp, dist, str(r.n), *nums, f"[{r.ci_low:+.3f}, {r.ci_high:+.3f}]"])
        tex_rows.append(
            [
                f"{tex_escape(r.a)} $-$ {tex_escape(r.b)}",
                tex_escape(dist),
                str(r.n),
                *(f"${x}$" for x in nums),
                f"$[{r.ci_low:+.3f}, {r.ci_high:+.3f}]$",
            ]
        )
    return header, md_rows, tex_rows


def write_tables(
    df: pd.DataFrame,
    main_variant: str,
    out_dir: str | os.PathLike,
    n_boot: int = 2000,
    seed: int = 0,
) -> dict[str, Path]:
    """Write table1, table2 and differences (.csv tidy numbers, .md, .tex) into
    ``out_dir``; return {file name: path}. Same input -> byte-identical files."""
    out_dir = Path(out_dir)
    t1 = table1_long(df, main_variant)
    t2 = table2_long(df, main_variant)
    diffs = all_paired_differences(df, main_variant, n_boot=n_boot, seed=seed)
    sd_note = "F1 mean +- sample std (ddof=1) over rollouts"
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
    header, md_rows, tex_rows = _differences_display(diffs)
    put("differences.csv", to_csv(diffs))
    note = (
        "Paired F1 differences (a - b) over shared (distribution, scene_seed); "
        f"percentile bootstrap 95% CI, {n_boot} resamples, seed {seed}"
    )
    put("differences.md", f"{note}\n\n" + to_markdown(header, md_rows, left=2))
    put("differences.tex", to_latex([tex_escape(h) for h in header], tex_rows, note + "."))
    return written
