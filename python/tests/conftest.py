"""Fixtures: the repository's files and the real `resilient` binary, whose outputs the package must equal.

The binary is ``$RESILIENT_CLI`` when set (CI sets it), else the first of ``target/release/resilient`` and
``target/debug/resilient`` under ``$CARGO_TARGET_DIR`` or the repository; the tests that compare with it are
skipped when there is none and ``$RESILIENT_CLI`` is not set.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path
from typing import Dict, List, Optional

import pytest

REPOSITORY = Path(__file__).resolve().parents[2]
SCENARIOS = REPOSITORY / "scenarios"
BAD_INPUTS = REPOSITORY / "tests" / "bad-inputs"


def _find_cli() -> Optional[Path]:
    given = os.environ.get("RESILIENT_CLI")
    if given:
        path = Path(given)
        if not path.is_file():
            raise RuntimeError(f"RESILIENT_CLI={given} is not a file")
        return path
    roots = [Path(os.environ["CARGO_TARGET_DIR"])] if os.environ.get("CARGO_TARGET_DIR") else []
    roots.append(REPOSITORY / "target")
    for root in roots:
        for profile in ("release", "debug"):
            candidate = root / profile / "resilient"
            if candidate.is_file():
                return candidate
    return None


class Cli:
    """The `resilient` binary."""

    def __init__(self, path: Path) -> None:
        self.path = path

    def run(self, *args: str, cwd: Optional[Path] = None, check: bool = True) -> subprocess.CompletedProcess:
        result = subprocess.run(
            [str(self.path), *args], cwd=cwd, capture_output=True, text=True, encoding="utf-8"
        )
        if check and result.returncode != 0:
            raise AssertionError(f"resilient {' '.join(args)} exited {result.returncode}: {result.stderr}")
        return result

    def json(self, *args: str, cwd: Optional[Path] = None) -> Dict:
        return json.loads(self.run(*args, cwd=cwd).stdout)

    def error(self, *args: str, cwd: Optional[Path] = None) -> str:
        """The message of a command that fails with bad input: from its `error: ` (without it) to the end of
        standard error, which for a file's mistake goes on with the lines of the file it points at."""
        result = self.run(*args, cwd=cwd, check=False)
        assert result.returncode == 2, (result.returncode, result.stderr)
        lines: List[str] = result.stderr.splitlines()
        starts = [k for k, line in enumerate(lines) if line.startswith("error: ")]
        assert len(starts) == 1, result.stderr
        return "\n".join(lines[starts[0] :])[len("error: ") :]


@pytest.fixture(scope="session")
def cli() -> Cli:
    path = _find_cli()
    if path is None:
        pytest.skip("no resilient binary: build it (cargo build --release) or set RESILIENT_CLI")
    return Cli(path)


def read_csv(path: Path) -> Dict[str, List[float]]:
    """A trajectory.csv, column by column, every number read exactly (the shortest text that reads back)."""
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    columns: Dict[str, List[float]] = {name: [] for name in header}
    for line in lines[1:]:
        for name, cell in zip(header, line.split(",")):
            columns[name].append(float(cell))
    return columns
