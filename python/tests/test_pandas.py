"""pandas when it is installed, and the package without it (pandas is optional)."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import resilient
from conftest import BAD_INPUTS


def test_a_run_as_a_data_frame():
    pandas = pytest.importorskip("pandas")
    run = resilient.simulate("paper:bounded-duration", horizon=2)
    frame = run.to_pandas()
    assert isinstance(frame, pandas.DataFrame)
    assert list(frame.columns) == list(run.trajectory)
    assert len(frame) == len(run.trajectory["t"]) == 201
    assert all(frame[c].dtype == np.float64 for c in frame.columns)
    assert np.array_equal(frame["x3_1"].to_numpy(), run.trajectory["x3_1"])


def test_a_table_as_a_data_frame():
    pandas = pytest.importorskip("pandas")
    table = resilient.sweep(BAD_INPUTS / "files" / "sweep-ok.toml")
    frame = table.to_pandas()
    assert isinstance(frame, pandas.DataFrame) and len(frame) == 3
    assert list(frame.columns) == list(table)
    assert frame["run"].dtype == np.int64 and frame["converged"].dtype == bool
    assert frame["delay"].tolist() == [0.01, 0.02, 0.03]
    # Empty cells are missing values.
    assert frame["diverged_at"].isna().all() and frame["diverged_state"].isna().all()


def test_without_pandas(monkeypatch):
    # `import pandas` fails as it does where pandas is not installed.
    monkeypatch.setitem(sys.modules, "pandas", None)
    run = resilient.simulate("paper:baseline", horizon=0.5)
    assert run.trajectory["t"].shape == (51,)
    with pytest.raises(ImportError, match="to_pandas\\(\\) needs pandas: pip install pandas"):
        run.to_pandas()
    table = resilient.sweep(BAD_INPUTS / "files" / "sweep-ok.toml")
    with pytest.raises(ImportError, match="needs pandas"):
        table.to_pandas()


def test_the_package_imports_without_pandas_and_matplotlib():
    code = (
        "import sys; sys.modules['pandas'] = None; sys.modules['matplotlib'] = None\n"
        "import resilient, resilient.plot\n"
        "run = resilient.simulate('paper:baseline', horizon=0.2)\n"
        "print(len(run.trajectory['t']))\n"
        "try:\n"
        "    resilient.plot.states(run)\n"
        "except ImportError as error:\n"
        "    print(error)\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert result.stdout.splitlines() == ["21", "resilient.plot needs matplotlib: pip install matplotlib"]
