"""The report's captions (``report/*.rst``) are reStructuredText that ``snakemake --report``
renders with docutils: a stray ``|x|`` or ``*`` is a substitution or emphasis to it, and the
report then shows an error message in place of the caption."""

from __future__ import annotations

from pathlib import Path

import pytest
from docutils import nodes
from docutils.core import publish_doctree

CAPTIONS = sorted((Path(__file__).resolve().parents[2] / "report").glob("*.rst"))


def problems(text: str) -> list[str]:
    doctree = publish_doctree(text, settings_overrides={"report_level": 5, "halt_level": 5})
    # Messages above report_level stay off the tree, in the document's message lists.
    messages = [*doctree.findall(nodes.system_message), *doctree.parse_messages]
    messages += doctree.transform_messages
    return [m.astext() for m in messages if m["level"] >= 2]


def test_captions_are_found():
    assert len(CAPTIONS) >= 5


@pytest.mark.parametrize("path", CAPTIONS, ids=lambda p: p.name)
def test_caption_renders_without_docutils_errors(path):
    assert problems(path.read_text()) == []


def test_a_bare_substitution_is_caught():
    assert problems("w = |chi_t| / |chi|")
    assert not problems("w = ``|chi_t| / |chi|``")
