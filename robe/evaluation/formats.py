"""Table formats: GitHub Markdown, LaTeX (booktabs) and CSV, deterministic to the byte."""

from __future__ import annotations

import math
from collections.abc import Sequence

import pandas as pd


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


def tex_cell(mean: float, std: float) -> str:
    if mean is None or not math.isfinite(mean):
        return "---"
    if std is None or not math.isfinite(std):
        return f"${mean:.2f}$"
    return f"${mean:.2f} \\pm {std:.2f}$"


def to_csv(df: pd.DataFrame) -> str:
    return df.to_csv(index=False, lineterminator="\n", float_format="%.6f")
