"""The README's table of the package ("## From Python") against the package: the keys it lists for a returned dict
are the keys returned, and the keywords it lists for a function are the function's."""

from __future__ import annotations

import inspect
import re
from typing import Dict, List

import pytest

import resilient
from conftest import REPOSITORY


def table_rows() -> Dict[str, List[str]]:
    """The rows of the table, by the text of their first cell: the cells, backticks kept."""
    text = (REPOSITORY / "README.md").read_text(encoding="utf-8")
    section = text.split("\n## From Python\n", 1)[1].split("\n## ", 1)[0]
    rows = {}
    for line in section.splitlines():
        if line.startswith("| `"):
            cells = [cell.strip() for cell in line.strip("|").split(" | ")]
            rows[cells[0]] = cells
    return rows


def row(start: str) -> List[str]:
    found = [cells for first, cells in table_rows().items() if first.startswith(start)]
    assert len(found) == 1, f"one row of the README's table starts with {start}"
    return found[0]


def documented_keys(cell: str) -> List[str]:
    """The names after "with keys" in a cell."""
    assert "with keys " in cell, cell
    return re.findall(r"`([A-Za-z_0-9]+)`", cell.split("with keys ", 1)[1])


def documented_keywords(cell: str) -> List[str]:
    """The keywords of a call in a cell, `run keywords` standing for simulate's from omega to max_memory."""
    inside = re.fullmatch(r"`[\w.]+\((.*)\)`", cell).group(1)
    names = []
    for part in inside.split(", "):
        name = part.split("=")[0].strip()
        if name == "run keywords":
            names.extend(RUN_KEYWORDS)
        elif name not in ("*", "scenario"):
            names.append(name)
    return names


def keywords_of(function) -> List[str]:
    return [name for name in inspect.signature(function).parameters if name != "scenario"]


RUN_KEYWORDS = keywords_of(resilient.simulate)[: keywords_of(resilient.simulate).index("max_memory") + 1]


@pytest.mark.parametrize(
    "start, returned",
    [
        ("`resilient.bounds(", lambda: resilient.bounds("paper:bounded-duration", samples=64)),
        ("`resilient.threshold(", lambda: resilient.threshold("paper:bounded-duration", tol=0.05, points=4)),
        ("`Run.summary`", lambda: resilient.simulate("paper:bounded-duration", horizon=4).diverged),
    ],
)
def test_the_documented_keys_are_the_returned_ones(start, returned):
    assert sorted(documented_keys(row(start)[1])) == sorted(returned())


@pytest.mark.parametrize(
    "start, function",
    [
        ("`resilient.simulate(", resilient.simulate),
        ("`resilient.bounds(", resilient._native.bounds),
        ("`resilient.threshold(", resilient._native.threshold),
    ],
)
def test_the_documented_keywords_are_the_functions(start, function):
    assert sorted(documented_keywords(row(start)[0])) == sorted(keywords_of(function))
