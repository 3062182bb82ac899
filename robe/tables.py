"""The paper's Table I and Table II, and paired method comparisons, from per-rollout records.

The evaluation writes one Parquet file of per-rollout records per (method, distribution, shard)
(columns: ``RECORD_COLUMNS``). Scene seeds are fixed and shared across methods, so two methods'
rollouts are *paired* by (distribution, scene_seed); the target of a pair is the same for both.

* ``load_records`` reads and checks the files.
* ``table1`` / ``table1_long``: F1 mean +- std (and n) per distribution x method, beside the
  paper's Table I (``PAPER_TABLE1``).
* ``table2`` / ``table2_long``: RoBE's F1 per target on the combo distribution, beside the
  paper's Table II (``PAPER_TABLE2``), plus an overall row.
* ``paired_differences`` / ``all_paired_differences``: mean paired F1 difference per distribution
  with a percentile bootstrap 95% interval over pairs.
* ``write_tables`` writes all of them as CSV, Markdown and LaTeX, atomically and
  deterministically; ``figure_f1_by_method`` draws F1 by method and distribution.

Standard deviations are sample standard deviations (ddof=1, pandas' default).
"""

from __future__ import annotations

import math
import os
import tempfile
import zlib
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from robe.body import TARGETS

#: Columns every record file must have.
RECORD_COLUMNS: tuple[str, ...] = (
    "method",
    "variant",
    "distribution",
    "shard",
    "rollout",
    "scene_seed",
    "target",
    "action_gx",
    "action_gy",
    "action_rx",
    "action_ry",
    "grasp_valid",
    "tp",
    "fn",
    "fp",
    "f1",
    "objective",
    "predicted_f1",
    "planning_s",
)

#: Columns the table functions need (a frame may omit the others).
TABLE_COLUMNS: tuple[str, ...] = ("method", "variant", "distribution", "scene_seed", "target", "f1")

#: The evaluation distributions in the paper's order (same as ``robe.sim.DISTRIBUTIONS``;
#: repeated here so that this module does not import the simulator).
DISTRIBUTIONS: tuple[str, ...] = ("training", "body", "pose", "blanket", "combo")

DISTRIBUTION_NAMES: dict[str, str] = {
    "training": "Training Dist.",
    "body": "Body Dist.",
    "pose": "Pose Dist.",
    "blanket": "Blanket Dist.",
    "combo": "Combo. Dist.",
}

METHODS: tuple[str, ...] = ("robe", "ppo", "geometric")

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

OVERALL = "overall"

#: Table II row order: the paper's seven targets, then the other three, then overall.
TABLE2_ROWS: tuple[str, ...] = (
    *PAPER_TABLE2,
    *(t for t in TARGETS if t not in PAPER_TABLE2),
    OVERALL,
)

TARGET_NAMES: dict[str, str] = {
    **{t: t.replace("_", " ").title() for t in TARGETS},
    OVERALL: "Overall",
}

_DASH = "—"
_KEY = ["distribution", "scene_seed"]


# --------------------------------------------------------------------------- loading, labels


def _require(df: pd.DataFrame, columns: Iterable[str], source: str) -> None:
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise ValueError(f"{source}: missing columns {', '.join(missing)}")


def _normalise(df: pd.DataFrame) -> pd.DataFrame:
    df = df.copy()
    df["variant"] = df["variant"].fillna("").astype(str)
    for col in ("method", "distribution", "target"):
        df[col] = df[col].astype(str)
    return df


def _check_unique(df: pd.DataFrame, source: str) -> None:
    key = ["method", "variant", "distribution", "scene_seed"]
    dup = df.duplicated(key, keep=False)
    if dup.any():
        rows = df.loc[dup]
        first = rows.iloc[0]
        where = ""
        if "_file" in df.columns:
            same = rows.loc[(rows[key] == first[key]).all(axis=1), "_file"]
            where = f" (in {', '.join(sorted(set(map(str, same))))})"
        first = tuple(first[key].tolist())
        raise ValueError(
            f"{source}: {int(dup.sum())} records share (method, variant, distribution, "
            f"scene_seed) with another, e.g. {first}{where}"
        )


def load_records(paths: str | os.PathLike | Iterable[str | os.PathLike]) -> pd.DataFrame:
    """Concatenate per-rollout record Parquet files (in the order given) into one frame.

    Raises ``ValueError`` naming the file when one lacks a column of ``RECORD_COLUMNS``, holds
    an unknown method or an F1 outside [0, 1], or when two records share (method, variant,
    distribution, scene_seed). ``variant`` is "" (never null) for the baselines.
    """
    if isinstance(paths, str | os.PathLike):
        paths = [paths]
    paths = [Path(p) for p in paths]
    if not paths:
        raise ValueError("load_records: no files given")
    frames = []
    for path in paths:
        df = pd.read_parquet(path)
        _require(df, RECORD_COLUMNS, str(path))
        df = _normalise(df[list(RECORD_COLUMNS)])
        bad = sorted(set(df["method"]) - set(METHODS))
        if bad:
            raise ValueError(f"{path}: unknown method(s) {', '.join(bad)}")
        f1 = df["f1"].to_numpy(float)
        if not np.all((f1 >= 0.0) & (f1 <= 1.0)):  # also catches NaN
            raise ValueError(f"{path}: f1 must lie in [0, 1] (found NaN or out-of-range values)")
        df["_file"] = str(path)
        frames.append(df)
    nonempty = [f for f in frames if len(f)] or frames[:1]
    out = pd.concat(nonempty, ignore_index=True) if len(nonempty) > 1 else nonempty[0]
    _check_unique(out, "load_records")
    return out.drop(columns="_file").reset_index(drop=True)


def method_label(method: str, variant: str, main_variant: str) -> str:
    """Display label: "RoBE" (main variant), "RoBE (<variant>)", "PPO" or "Geometric"."""
    if method == "robe":
        if not variant:
            raise ValueError("a RoBE record needs a variant name")
        return "RoBE" if variant == main_variant else f"RoBE ({variant})"
    if method == "ppo":
        return "PPO"
    if method == "geometric":
        return "Geometric"
    raise ValueError(f"unknown method {method!r}; choose one of {', '.join(METHODS)}")


def with_labels(df: pd.DataFrame, main_variant: str) -> pd.DataFrame:
    """A copy of ``df`` with a ``label`` column (see ``method_label``)."""
    _require(df, TABLE_COLUMNS, "records")
    df = _normalise(df)
    pairs = df[["method", "variant"]].drop_duplicates()
    names = {
        (m, v): method_label(m, v, main_variant)
        for m, v in zip(pairs["method"], pairs["variant"], strict=True)
    }
    df["label"] = [names[mv] for mv in zip(df["method"], df["variant"], strict=True)]
    return df


def _labels_of(df: pd.DataFrame, main_variant: str | None) -> pd.DataFrame:
    if main_variant is not None:
        return with_labels(df, main_variant)
    if "label" in df.columns:
        _require(df, TABLE_COLUMNS, "records")
        return _normalise(df)
    raise ValueError("records have no 'label' column: pass main_variant or use with_labels()")


def label_order(labels: Iterable[str]) -> list[str]:
    """RoBE, the other RoBE variants (sorted), PPO, Geometric."""
    labels = set(labels)
    variants = sorted(x for x in labels if x.startswith("RoBE ("))
    order = ["RoBE", *variants, "PPO", "Geometric"]
    return [x for x in order if x in labels]


def _distribution_order(present: Iterable[str]) -> list[str]:
    extra = sorted(set(present) - set(DISTRIBUTIONS))
    return [*DISTRIBUTIONS, *extra]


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
    for dist in _distribution_order(df["distribution"].unique()):
        for label in labels:
            f1 = groups.get((dist, label), pd.Series([], dtype=float))
            paper = PAPER_TABLE1.get(dist, {}).get(label, (math.nan, math.nan))
            rows.append(_table_row("distribution", dist, label, f1, paper))
    return pd.DataFrame(rows).astype({"n": "int64"})


def _table_row(key: str, value: str, label: str, f1: pd.Series,
               paper: tuple[float, float]) -> dict:
    """One row of a tidy table: our statistics of ``f1`` beside the paper's (mean, std)."""
    n, mean, std = _stats(f1)
    return {key: value, "label": label, "n": n, "mean": mean, "std": std,
            "paper_mean": paper[0], "paper_std": paper[1],
            "formatted": format_cell(mean, std, n) if n else _DASH}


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


# --------------------------------------------------------------------------- paired differences


def _bootstrap_rng(seed: int, distribution: str) -> np.random.Generator:
    # One stream per distribution, independent of which other distributions are present.
    return np.random.default_rng([seed, zlib.crc32(distribution.encode())])


def paired_differences(
    df: pd.DataFrame,
    a_label: str,
    b_label: str,
    n_boot: int = 2000,
    seed: int = 0,
    *,
    main_variant: str | None = None,
) -> pd.DataFrame:
    """Per distribution, the mean paired F1 difference a - b over the rollouts both methods ran
    (joined on distribution + scene_seed), with a percentile bootstrap 95% interval (pairs
    resampled with replacement, ``n_boot`` times, seeded numpy Generator).

    Labels as in ``method_label``; ``df`` needs a ``label`` column (``with_labels``) unless
    ``main_variant`` is given. Columns: a, b, distribution, n (pairs), mean_a, mean_b,
    mean_diff, ci_low, ci_high. Distributions without pairs are left out.
    """
    if n_boot < 1:
        raise ValueError("n_boot must be >= 1")
    df = _labels_of(df, main_variant)
    sides = []
    for label in (a_label, b_label):
        part = df.loc[df["label"] == label, [*_KEY, "target", "f1"]].dropna(subset=["f1"])
        if part.empty:
            have = ", ".join(label_order(df["label"].unique())) or "none"
            raise ValueError(f"no records labelled {label!r} (labels present: {have})")
        if part.duplicated(_KEY).any():
            raise ValueError(f"{label}: several records share a (distribution, scene_seed)")
        sides.append(part)
    pairs = sides[0].merge(sides[1], on=_KEY, suffixes=("_a", "_b"), validate="one_to_one")
    clash = pairs["target_a"] != pairs["target_b"]
    if clash.any():
        d, s = pairs.loc[clash, _KEY].iloc[0]
        raise ValueError(
            f"{a_label} and {b_label} have different targets for paired scene "
            f"(distribution={d}, scene_seed={s}): the records are not paired"
        )
    rows = []
    for dist in _distribution_order(pairs["distribution"].unique()):
        part = pairs[pairs["distribution"] == dist].sort_values("scene_seed")
        if part.empty:
            continue
        a = part["f1_a"].to_numpy(float)
        b = part["f1_b"].to_numpy(float)
        d = a - b
        idx = _bootstrap_rng(seed, dist).integers(0, len(d), size=(n_boot, len(d)))
        boot = d[idx].mean(axis=1)
        lo, hi = np.percentile(boot, [2.5, 97.5])
        rows.append(
            {
                "a": a_label,
                "b": b_label,
                "distribution": dist,
                "n": len(d),
                "mean_a": float(a.mean()),
                "mean_b": float(b.mean()),
                "mean_diff": float(d.mean()),
                "ci_low": float(lo),
                "ci_high": float(hi),
            }
        )
    columns = ["a", "b", "distribution", "n", "mean_a", "mean_b", "mean_diff", "ci_low", "ci_high"]
    return pd.DataFrame(rows, columns=columns).astype({"n": "int64"})


def all_paired_differences(
    df: pd.DataFrame, main_variant: str, n_boot: int = 2000, seed: int = 0
) -> pd.DataFrame:
    """RoBE vs PPO, RoBE vs Geometric and RoBE vs each other RoBE variant (those present)."""
    df = with_labels(df, main_variant)
    labels = label_order(df["label"].unique())
    columns = ["a", "b", "distribution", "n", "mean_a", "mean_b", "mean_diff", "ci_low", "ci_high"]
    if "RoBE" not in labels:
        return pd.DataFrame(columns=columns)
    others = [x for x in ("PPO", "Geometric") if x in labels]
    others += [x for x in labels if x.startswith("RoBE (")]
    parts = [paired_differences(df, "RoBE", b, n_boot, seed) for b in others]
    parts = [p for p in parts if len(p)]
    if not parts:
        return pd.DataFrame(columns=columns)
    return pd.concat(parts, ignore_index=True)


# --------------------------------------------------------------------------- writers


def _md_escape(text: str) -> str:
    return str(text).replace("|", "\\|")


def to_markdown(header: Sequence[str], rows: Sequence[Sequence[str]], left: int = 1) -> str:
    """A GitHub pipe table; the first ``left`` columns left-aligned, the others right-aligned."""
    cells = [[_md_escape(c) for c in header], *[[_md_escape(c) for c in r] for r in rows]]
    widths = [max(3, *(len(r[i]) for r in cells)) for i in range(len(header))]

    def line(r: Sequence[str]) -> str:
        body = [
            c.ljust(w) if i < left else c.rjust(w)
            for i, (c, w) in enumerate(zip(r, widths, strict=True))
        ]
        return "| " + " | ".join(body) + " |"

    rule = ["-" * w if i < left else "-" * (w - 1) + ":" for i, w in enumerate(widths)]
    return "\n".join([line(cells[0]), "| " + " | ".join(rule) + " |", *map(line, cells[1:])]) + "\n"


_TEX_SPECIAL = {
    "\\": r"\textbackslash{}",
    "&": r"\&",
    "%": r"\%",
    "$": r"\$",
    "#": r"\#",
    "_": r"\_",
    "{": r"\{",
    "}": r"\}",
    "~": r"\textasciitilde{}",
    "^": r"\textasciicircum{}",
}


def tex_escape(text: str) -> str:
    return "".join(_TEX_SPECIAL.get(ch, ch) for ch in str(text))


def to_latex(header: Sequence[str], rows: Sequence[Sequence[str]], comment: str = "") -> str:
    """A booktabs ``tabular`` (cells are inserted verbatim: escape text with ``tex_escape``)."""
    lines = [f"% {line}" for line in comment.splitlines()]
    lines += [
        r"\begin{tabular}{l" + "c" * (len(header) - 1) + "}",
        r"\toprule",
        " & ".join(header) + r" \\",
        r"\midrule",
        *(" & ".join(r) + r" \\" for r in rows),
        r"\bottomrule",
        r"\end{tabular}",
    ]
    return "\n".join(lines) + "\n"


def _tex_cell(mean: float, std: float) -> str:
    if mean is None or not math.isfinite(mean):
        return "---"
    if std is None or not math.isfinite(std):
        return f"${mean:.2f}$"
    return f"${mean:.2f} \\pm {std:.2f}$"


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
            tex.append(_tex_cell(r["mean"], r["std"]))
            if paper:
                md.append(format_cell(r["paper_mean"], r["paper_std"]))
                tex.append(_tex_cell(r["paper_mean"], r["paper_std"]))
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


def _write_atomic(path: Path, write: Callable[[Path], None]) -> Path:
    """Call ``write(tmp)`` on a temporary file next to ``path``, then rename it onto ``path``."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        write(tmp)
        tmp.chmod(0o644)  # mkstemp makes it private; tables and figures are for sharing
        tmp.replace(path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


def _write_text(path: Path, text: str) -> Path:
    def write(tmp: Path) -> None:
        with tmp.open("w", encoding="utf-8", newline="\n") as f:
            f.write(text)

    return _write_atomic(path, write)


def _csv(df: pd.DataFrame) -> str:
    return df.to_csv(index=False, lineterminator="\n", float_format="%.6f")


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
        written[name] = _write_text(out_dir / name, text)

    for stem, long, row, names, title in (
        ("table1", t1, "distribution", DISTRIBUTION_NAMES, "Table I: F1 by distribution"),
        ("table2", t2, "target", TARGET_NAMES, "Table II: RoBE F1 per target (Combo. Dist.)"),
    ):
        header, md_rows, tex_rows = _display_tables(long, row, names)
        put(f"{stem}.csv", _csv(long))
        put(f"{stem}.md", f"{title} ({sd_note}; n = rollouts)\n\n" + to_markdown(header, md_rows))
        tex_header = [tex_escape(h) for h in header]
        put(f"{stem}.tex", to_latex(tex_header, tex_rows, f"{title}. {sd_note}."))
    header, md_rows, tex_rows = _differences_display(diffs)
    put("differences.csv", _csv(diffs))
    note = (
        "Paired F1 differences (a - b) over shared (distribution, scene_seed); "
        f"percentile bootstrap 95% CI, {n_boot} resamples, seed {seed}"
    )
    put("differences.md", f"{note}\n\n" + to_markdown(header, md_rows, left=2))
    put("differences.tex", to_latex([tex_escape(h) for h in header], tex_rows, note + "."))
    return written


# --------------------------------------------------------------------------- figure


def figure_f1_by_method(df: pd.DataFrame, main_variant: str, path: str | os.PathLike) -> Path:
    """Grouped bars: mean F1 (error bar: std) per distribution x method, with the paper's
    Table I means marked; written atomically to ``path`` (format from its suffix)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    long = table1_long(df, main_variant)
    labels = label_order(long.loc[long["n"] > 0, "label"].unique())
    dists = [
        d
        for d in dict.fromkeys(long["distribution"])
        if (long.loc[long["distribution"] == d, "n"] > 0).any()
    ]
    if not labels:
        raise ValueError("no records to plot")
    fig = Figure(figsize=(max(4.0, 1.6 + 1.3 * len(dists)), 4.0))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    width = 0.8 / len(labels)
    x = np.arange(len(dists))
    marked = False
    for i, label in enumerate(labels):
        part = long[long["label"] == label].set_index("distribution").loc[dists]
        pos = x - 0.4 + width * (i + 0.5)
        ax.bar(pos, part["mean"].fillna(0.0), width * 0.9, color=f"C{i}", label=label)
        ax.errorbar(
            pos,
            part["mean"],
            yerr=part["std"].fillna(0.0),
            fmt="none",
            ecolor="0.25",
            elinewidth=0.8,
            capsize=2,
        )
        if part["paper_mean"].notna().any():
            ax.scatter(
                pos,
                part["paper_mean"],
                marker="_",
                s=220,
                linewidths=2.2,
                color="k",
                zorder=3,
                label=None if marked else "paper mean",
            )
            marked = True
    ax.set_xticks(x, [DISTRIBUTION_NAMES.get(d, d) for d in dists])
    ax.set_ylim(0.0, 1.05)
    ax.set_ylabel("F1")
    ax.legend(
        fontsize="small",
        ncols=min(3, len(labels) + 1),
        loc="lower center",
        bbox_to_anchor=(0.5, 1.0),
        frameon=False,
    )
    fig.tight_layout()
    path = Path(path)
    fmt = path.suffix.lstrip(".").lower() or "png"
    # Drop the version/date stamps so that the same input gives the same file.
    metadata = {
        "png": {"Software": None},
        "pdf": {"Creator": None, "Producer": None, "CreationDate": None},
        "svg": {"Creator": None, "Date": None},
    }.get(fmt)
    return _write_atomic(path, lambda tmp: fig.savefig(tmp, format=fmt, dpi=150, metadata=metadata))
