"""The documentation holds together: the README stays a front page (at most 120 lines) that
links every page under docs/; each reference page under docs/ is at most 300 lines; every
experiment under experiments/ has a findings page listed in the index, and its overlays carry
no measured figure in their comments (nor do config/'s); and every relative link or image in
those files points at a file that exists and, for a ``#anchor`` into a Markdown file, at one
of its headings."""

from __future__ import annotations

import re
from pathlib import Path
from urllib.parse import unquote

import pytest
from helpers import load_docs_script, load_script

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
PAGES = sorted((ROOT / "docs").glob("*.md"))
EXPERIMENTS = ROOT / "experiments"
FINDINGS = sorted(EXPERIMENTS.glob("*/README.md"))
OVERLAYS = sorted(EXPERIMENTS.glob("*/*.yaml"))
CONFIGS = sorted((ROOT / "config").glob("*.yaml"))
MAX_README_LINES = 120
MAX_PAGE_LINES = 300

_FENCE = re.compile(r"^(```|~~~).*?^\1", re.MULTILINE | re.DOTALL)
_CODE_SPAN = re.compile(r"(`+).+?\1", re.DOTALL)
#: [text](target) and ![alt](target), with an optional "title" after the target.
_LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
_HEADING = re.compile(r"^#{1,6}\s+(.+?)\s*#*\s*$", re.MULTILINE)


def _prose(text: str) -> str:
    """The text without fenced code blocks and code spans (links there are not links)."""
    return _CODE_SPAN.sub("", _FENCE.sub("", text))


def links(path: Path) -> list[str]:
    """The link and image targets of a Markdown file, in order."""
    return _LINK.findall(_prose(path.read_text(encoding="utf-8")))


def slug(heading: str) -> str:
    """GitHub's anchor for a heading: lower case, punctuation but hyphens dropped, spaces to
    hyphens (code spans keep their text)."""
    text = heading.replace("`", "").strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path: Path) -> set[str]:
    """Every heading anchor of a Markdown file, repeated headings numbered as GitHub does."""
    seen: dict[str, int] = {}
    out = set()
    for heading in _HEADING.findall(_FENCE.sub("", path.read_text(encoding="utf-8"))):
        base = slug(heading)
        n = seen.get(base, 0)
        seen[base] = n + 1
        out.add(base if n == 0 else f"{base}-{n}")
    return out


def _relative(target: str) -> bool:
    return not re.match(r"^[a-z][a-z0-9+.-]*:", target, re.IGNORECASE)


DOCUMENTS = [README, *PAGES, EXPERIMENTS / "README.md", *FINDINGS]


def test_slug_follows_github() -> None:
    assert slug("Planning: `robe plan` and the planner") == "planning-robe-plan-and-the-planner"
    assert slug('PPO converges to "do nothing"') == "ppo-converges-to-do-nothing"
    assert slug("What `beyond.yaml` adds") == "what-beyondyaml-adds"


def test_links_ignore_code() -> None:
    text = "see [a](x.md) and `[b](y.md)`\n\n```\n[c](z.md)\n```\n![d](img/e.png)\n"
    assert _LINK.findall(_prose(text)) == ["x.md", "img/e.png"]


@pytest.mark.parametrize("doc", DOCUMENTS, ids=lambda p: str(p.relative_to(ROOT)))
def test_relative_links_resolve(doc: Path) -> None:
    broken = []
    for target in filter(_relative, links(doc)):
        file_part, _, anchor = target.partition("#")
        dest = (doc.parent / unquote(file_part)).resolve() if file_part else doc
        if not dest.exists():
            broken.append(f"{target}: no such file")
        elif anchor and dest.suffix == ".md" and anchor not in anchors(dest):
            broken.append(f"{target}: no heading #{anchor} in {dest.relative_to(ROOT)}")
    assert not broken, f"{doc.relative_to(ROOT)}: " + "; ".join(broken)


def test_readme_is_a_front_page() -> None:
    lines = len(README.read_text(encoding="utf-8").splitlines())
    assert lines <= MAX_README_LINES, f"README.md has {lines} lines (at most {MAX_README_LINES})"


def test_readme_links_every_page() -> None:
    assert PAGES, "no pages under docs/"
    linked = {
        (README.parent / t.partition("#")[0]).resolve()
        for t in filter(_relative, links(README))
        if t.partition("#")[0]
    }
    missing = [str(p.relative_to(ROOT)) for p in PAGES if p.resolve() not in linked]
    assert not missing, f"pages not linked from README.md: {', '.join(missing)}"


def test_readme_tables_check_and_write(tmp_path: Path, capsys) -> None:
    rt = load_docs_script("readme_tables")
    tables = tmp_path / "tables"
    tables.mkdir()
    (tables / "table1.md").write_text("Table I\n\n| a |\n| 1 |\n", encoding="utf-8")
    readme = tmp_path / "README.md"
    head, tail = "# Title\n\nbefore\n\n", "\nafter\n"
    stale = "<!-- results/tables/table1.md -->\n| a |\n| 0 |\n<!-- /results/tables/table1.md -->"
    readme.write_text(head + stale + tail, encoding="utf-8")
    args = ["--tables", str(tables), "--readme", str(readme)]
    assert rt.main(args) == 1
    assert "table1.md differs" in capsys.readouterr().out
    assert rt.main([*args, "--write"]) == 0
    text = readme.read_text(encoding="utf-8")
    assert text.startswith(head)
    assert text.endswith(tail)
    assert rt.quoted(text) == {"table1.md": "Table I\n\n| a |\n| 1 |\n"}
    assert rt.main(args) == 0
    # A table the run did not make fails the check and the rewrite, leaving the README as it was.
    (tables / "table1.md").unlink()
    assert rt.main(args) == 1
    assert rt.main([*args, "--write"]) == 1
    assert readme.read_text(encoding="utf-8") == text


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_reference_pages_are_short(page: Path) -> None:
    lines = len(page.read_text(encoding="utf-8").splitlines())
    assert lines <= MAX_PAGE_LINES, f"docs/{page.name} has {lines} lines (at most {MAX_PAGE_LINES})"


def test_the_index_lists_every_experiment_and_each_page_its_overlays() -> None:
    index = set(links(EXPERIMENTS / "README.md"))
    missing = [p.parent.name for p in FINDINGS if f"{p.parent.name}/README.md" not in index]
    assert not missing, f"experiments not in experiments/README.md: {', '.join(missing)}"
    unlisted = [
        str(o.relative_to(ROOT)) for o in OVERLAYS if o.name not in links(o.parent / "README.md")
    ]
    assert not unlisted, f"overlays their findings page does not link: {', '.join(unlisted)}"


def test_overlay_names_are_unique() -> None:
    names = [o.name for o in OVERLAYS] + [c.name for c in CONFIGS]
    twice = sorted({n for n in names if names.count(n) > 1})
    assert not twice, f"overlay names used twice: {', '.join(twice)}"


def header_command(path: Path) -> list[str]:
    """The snakemake command an overlay's header comment gives (continuation lines joined)."""
    words, on = [], False
    for line in path.read_text(encoding="utf-8").splitlines():
        if not line.startswith("#"):
            break
        text = line.lstrip("#").strip()
        on = on or text.startswith("snakemake")
        if on:
            words += text.rstrip("\\").split()
            if not text.endswith("\\"):
                break
    return words


@pytest.mark.parametrize("path", OVERLAYS, ids=lambda p: p.name)
def test_an_overlays_command_names_files_that_exist(path: Path) -> None:
    words = header_command(path)
    assert words, f"{path.relative_to(ROOT)}: no snakemake command in its header"
    files = [w for w in words if w.endswith(".yaml")]
    assert str(path.relative_to(ROOT)) in files, f"{path.name}: its command does not run it"
    missing = [f for f in files if not (ROOT / f).is_file()]
    assert not missing, f"{path.relative_to(ROOT)}: its command names {', '.join(missing)}"


#: What a measured result looks like in a comment: a signed decimal (+0.036, -0.04), a mean
#: with its spread (0.73 ±), an interval ([+0.02, ...), a cost (core-hours, min wall), a share.
_MEASURED = re.compile(
    r"(?<![\w.])[+-]\d*\.\d+|±|\[[+-]?\d*\.\d|core-(hours|minutes)|\bmin(utes)? (of )?wall"
    r"|\d+(\.\d+)?\s*(h|min|s) of wall|\d%"
)


def comments(path: Path) -> list[tuple[int, str]]:
    """(line number, comment text) of a YAML file: whole-line comments and trailing ones."""
    out = []
    for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        stripped = line.lstrip()
        if stripped.startswith("#"):
            out.append((n, stripped))
        elif " #" in line and not re.search(r"[\"'][^\"']* #", line):
            out.append((n, line.split(" #", 1)[1]))
    return out


def test_the_measured_figure_pattern() -> None:
    for text in ("+0.036 on training", "0.73 ± 0.2", "[+0.02, +0.05]", "3.1 core-hours"):
        assert _MEASURED.search(text), text
    for text in ("radius 0.075 m", "6 iterations x 8", "mean - 1 x spread", "seeds 1-4"):
        assert not _MEASURED.search(text), text


@pytest.mark.parametrize("path", CONFIGS + OVERLAYS, ids=lambda p: p.name)
def test_no_measured_figure_in_yaml_comments(path: Path) -> None:
    found = [f"line {n}: {c.strip()}" for n, c in comments(path) if _MEASURED.search(c)]
    assert not found, f"{path.relative_to(ROOT)} quotes results: " + "; ".join(found)


def test_write_tables_fills_an_experiments_page(tmp_path: Path, capsys) -> None:
    wt = load_script(EXPERIMENTS / "write_tables.py")
    tables, pages = tmp_path / "results" / "tables", tmp_path / "experiments"
    tables.mkdir(parents=True)
    (pages / "x").mkdir(parents=True)
    (tables / "differences.md").write_text("| a |\n| 1 |\n", encoding="utf-8")
    page = pages / "x" / "README.md"
    page.write_text("# X\n\n**Question.** q\n", encoding="utf-8")
    args = ["x", "--tables", str(tables), "--experiments", str(pages)]
    assert wt.main([*args, "--check"]) == 1  # nothing quoted yet
    assert wt.main([*args, "--add", "differences.md"]) == 0
    text = page.read_text(encoding="utf-8")
    assert text.startswith("# X\n\n**Question.** q\n\n## The run's tables\n\nRun: code of commit")
    assert wt.rt.quoted(text) == {"differences.md": "| a |\n| 1 |\n"}
    assert wt.main([*args, "--check"]) == 0
    # a new run's table: --check names it, a write takes it in, nothing else changes
    (tables / "differences.md").write_text("| a |\n| 2 |\n", encoding="utf-8")
    assert wt.main([*args, "--check"]) == 1
    assert "differences.md differs" in capsys.readouterr().out
    assert wt.main(args) == 0
    assert page.read_text(encoding="utf-8") == text.replace("| 1 |", "| 2 |")
    # a quoted table the run did not make: an error, the page left as it was
    (tables / "differences.md").unlink()
    before = page.read_text(encoding="utf-8")
    assert wt.main(args) == 1
    assert page.read_text(encoding="utf-8") == before


def test_readme_tables_say_how_much_a_rerun_differs(tmp_path: Path, capsys) -> None:
    rt = load_docs_script("readme_tables")
    readme = tmp_path / "README.md"
    readme.write_text(
        "<!-- results/tables/t.md -->\n| a |\n| 1.01 ± 0.2 |\n<!-- /results/tables/t.md -->\n",
        encoding="utf-8",
    )
    (tmp_path / "t.md").write_text("| a |\n| 1.02 ± 0.2 |\n", encoding="utf-8")
    args = ["--tables", str(tmp_path), "--readme", str(readme)]
    assert rt.main(args) == 1
    assert "t.md differs" in capsys.readouterr().out
    assert rt.main([*args, "--tolerance", "0.01"]) == 0
    assert "1 cells, by 0.01 (within tolerance 0.01)" in capsys.readouterr().out
    assert rt.difference("| a | 1 |\n", "| b | 1 |\n") == (1, float("inf"))
    assert rt.difference("| 0.73 ± 0.18 |\n", "| 0.74 ± 0.17 |\n") == (1, 0.01)
