"""Dtypes and shapes of what the package returns, and the values they must hold by construction."""

from __future__ import annotations

import numpy as np
import pytest

import resilient
from conftest import SCENARIOS


def test_a_runs_arrays():
    run = resilient.simulate("paper:bounded-duration", horizon=4, sample=0.02)
    trajectory = run.trajectory
    samples = len(trajectory["t"])
    # The states, received states, u, λ̂, ‖θ̂‖ of 4 second-order subsystems, t and J.
    assert len(trajectory) == 2 + 4 * (2 + 2 + 3)
    assert list(trajectory)[:3] == ["t", "x1_1", "x1_2"] and list(trajectory)[-1] == "J"
    for name, values in trajectory.items():
        assert isinstance(values, np.ndarray) and values.dtype == np.float64 and values.shape == (samples,), name
    # The run diverges at about 2.9 s: the samples stop there, on the grid k · 0.02.
    diverged = run.diverged
    assert set(diverged) == {"time", "state", "value", "largest_state", "largest_value"}
    assert isinstance(diverged["time"], float) and isinstance(diverged["state"], str)
    assert trajectory["t"][-1] <= diverged["time"] < trajectory["t"][-1] + 0.02
    assert np.allclose(trajectory["t"], 0.02 * np.arange(samples), rtol=0, atol=1e-12)
    assert set(np.unique(trajectory["J"])) == {0.0, 1.0}
    assert run.mse.dtype == np.float64 and run.mse.shape == (4,)
    assert run.converged is False
    assert run.summary["end_time"] == diverged["time"]


def test_a_converging_run():
    run = resilient.simulate("paper:baseline")
    assert run.converged is True and run.diverged is None
    assert len(run.trajectory["t"]) == 1501  # 15 s sampled every 0.01 s, ends included
    assert np.all(run.trajectory["J"] == 0.0)
    # The received states equal the true states when nothing is attacked.
    assert np.array_equal(run.trajectory["r3_2"], run.trajectory["x3_2"])
    assert "resilient.Run 'paper:baseline': converged" in repr(run)


def test_recorded_subsystems_and_weights():
    run = resilient.simulate("network:ring:12", horizon=1, dt=0.01, record=[2, 7], weights=True)
    names = list(run.trajectory)
    assert [n for n in names if n.startswith("x")] == ["x2_1", "x2_2", "x7_1", "x7_2"]
    assert sum(n.startswith("theta2_") for n in names) == 10  # 10 Gaussian basis weights
    # The metrics cover every subsystem, whatever the trajectory records.
    assert run.mse.shape == (12,)


def test_scenarios():
    scenario = resilient.Scenario.builtin("paper:bounded-duration")
    assert scenario.name == "paper:bounded-duration" and scenario.subsystems == 4
    assert scenario.warnings == [] and "0.63" in scenario.description
    arm = resilient.Scenario.from_file(SCENARIOS / "examples" / "third-order-arm.toml")
    assert arm.name.endswith("third-order-arm.toml")
    assert arm.check().endswith(" is valid\n")
    # A Scenario and its name run the same.
    a = resilient.simulate(scenario, horizon=2)
    b = resilient.simulate("paper:bounded-duration", horizon=2)
    assert all(np.array_equal(a.trajectory[k], b.trajectory[k]) for k in a.trajectory)


def test_a_tables_columns():
    table = resilient.sweep(SCENARIOS / "sweeps" / "duration-delay-grid.toml", threads=2)
    runs = table.metadata["total_runs"]
    assert runs == 33 and table.metadata["shard"] is None
    assert list(table) == ["run", "duration", "delay", "converged", "diverged_at", "diverged_state", "end_time",
                           "max_abs_state", "tail_error", "mse1", "mse2", "mse3", "mse4", "steps"]
    for name, values in table.items():
        assert values.shape == (runs,), name
    assert table["run"].dtype == np.int64 and np.array_equal(table["run"], np.arange(runs))
    assert table["steps"].dtype == np.int64
    assert table["converged"].dtype == np.bool_
    assert table["duration"].dtype == np.float64 and table["diverged_at"].dtype == np.float64
    assert table["diverged_state"].dtype == object
    diverged = ~np.isnan(table["diverged_at"])
    # A run diverged exactly when it names a state, ended at its divergence, and did not converge.
    assert all((s is not None) == d for s, d in zip(table["diverged_state"], diverged))
    assert np.array_equal(table["end_time"][diverged], table["diverged_at"][diverged])
    assert not np.any(table["converged"] & diverged)
    assert table.metadata["diverged"] == int(diverged.sum())
    assert table.metadata["converged"] == int(table["converged"].sum())
    # The grid: 11 durations × 3 delays, the last parameter fastest.
    assert np.allclose(table["delay"][:3], [0.1, 0.18, 0.3])
    assert np.allclose(table["duration"][::3], np.arange(11) * 0.05 + 0.1)
    assert "33 runs" in repr(table)


def test_channel_sets_are_text():
    text = """
base = "paper:sufficient-resting"
[settings]
horizon = 3
[grid]
channels = [[1], [2, 3]]
"""
    table = resilient.sweep(text)
    assert list(table["channels"]) == ["1", "2;3"]


@pytest.mark.parametrize("threads", [1, 2])
def test_tables_do_not_depend_on_the_thread_count(threads):
    table = resilient.sweep(SCENARIOS.parent / "tests" / "bad-inputs" / "files" / "sweep-ok.toml", threads=threads)
    assert table.metadata["threads"] == threads
    reference = resilient.sweep(SCENARIOS.parent / "tests" / "bad-inputs" / "files" / "sweep-ok.toml", threads=1)
    assert table.to_csv() == reference.to_csv()
