"""The examples: `examples/python/quick.py` runs, and the notebook's code runs with this version of the package and
is committed with its outputs (Fig. 7 as an image, Table I as a table)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

from conftest import REPOSITORY

EXAMPLES = REPOSITORY / "examples" / "python"


def test_quick_runs():
    result = subprocess.run(
        [sys.executable, str(EXAMPLES / "quick.py")], capture_output=True, text=True, cwd=REPOSITORY
    )
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[0].startswith("paper:bounded-duration: 293 samples")
    assert lines[1].startswith("diverged at t = 2.921 s (x2_2); "), "times printed for people, to the millisecond"
    assert lines[2].startswith("Theorem 1: t_d* = 1.55e-06 s")
    assert len(lines) == 4 + 8  # a line per run of the 4 × 2 sweep


def test_the_notebooks_code_runs_and_its_outputs_are_committed():
    notebook = json.loads((EXAMPLES / "paper.ipynb").read_text())
    code = [cell for cell in notebook["cells"] if cell["cell_type"] == "code"]
    assert all(cell["outputs"] for cell in code), "every code cell is committed with its output"
    kinds = {kind for cell in code for output in cell["outputs"] for kind in output.get("data", {})}
    assert {"image/png", "text/html"} <= kinds, "Fig. 7 as an image, Table I as a table"
    source = "\n".join(
        line for cell in code for line in "".join(cell["source"]).splitlines() if not line.startswith("%")
    )
    environment = dict(os.environ, MPLBACKEND="Agg")
    result = subprocess.run([sys.executable, "-c", source], capture_output=True, text=True, env=environment)
    assert result.returncode == 0, result.stderr
    assert "empirical threshold" in result.stdout
