"""The states figure with matplotlib."""

from __future__ import annotations

import pytest

import resilient

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")

import resilient.plot  # noqa: E402


def test_the_states_of_a_diverging_run(tmp_path):
    run = resilient.simulate("paper:bounded-duration", horizon=4)
    figure = resilient.plot.states(run)
    axes = figure.get_axes()
    assert len(axes) == 4
    for i, axis in enumerate(axes, start=1):
        lines = [line for line in axis.get_lines() if line.get_label().startswith("$x")]
        assert [line.get_label() for line in lines] == [f"$x_{{{i},1}}$", f"$x_{{{i},2}}$"]
        assert list(lines[0].get_xdata()) == list(run.trajectory["t"])
        assert list(lines[0].get_ydata()) == list(run.trajectory[f"x{i}_1"])
    # Channels 1–3 are attacked: their panels are shaded, subsystem 4's is not (but for the stopped part).
    legend = [text.get_text() for text in axes[0].get_legend().get_texts()]
    assert legend[0] == "replay"
    assert f"diverged at t = 2.921 s ({run.diverged['state']})" in figure._suptitle.get_text()
    figure.savefig(tmp_path / "states.png")
    assert (tmp_path / "states.png").stat().st_size > 10_000


def test_a_choice_of_subsystems():
    run = resilient.simulate("network:ring:8", horizon=1, dt=0.01, record="all")
    figure = resilient.plot.states(run, subsystems=[2, 5])
    assert [axis.get_ylabel() for axis in figure.get_axes()] == ["subsystem 2", "subsystem 5"]
    with pytest.raises(ValueError, match=r"subsystems \[9\] are not in the trajectory"):
        resilient.plot.states(run, subsystems=[9])


def test_something_other_than_a_run_is_a_type_error():
    with pytest.raises(TypeError, match=r"^run must be a resilient.Run \(of resilient.simulate\), got 5 \(int\)$"):
        resilient.plot.states(5)
