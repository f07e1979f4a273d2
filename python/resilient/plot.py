"""The states figure of a run with matplotlib (an optional dependency: ``pip install matplotlib``).

``states(run)`` draws what ``resilient plot`` draws as ``states.svg``: one panel per recorded subsystem with its
states x_i1 … x_in over time, the anomaly windows shaded by kind (the same colour-blind-safe palette), and for a
diverging run a red line at the divergence, the time after it greyed and the y axes scaled to the run before
0.8 · t_div, so that the final escape does not flatten the rest.
"""

from __future__ import annotations

import re
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

__all__ = ["KIND_COLOURS", "states"]

#: The shading colour of each anomaly kind (Okabe–Ito), as ``resilient plot`` shades them.
KIND_COLOURS: Dict[str, str] = {
    "replay": "#e69f00",
    "hold": "#56b4e9",
    "drop": "#cc79a7",
    "bias": "#009e73",
    "ramp": "#f0e442",
    "scale": "#0072b2",
    "noise": "#d55e00",
}
_DIVERGENCE = "#b41414"
_STOPPED = "#e4e4e4"
_STATE = re.compile(r"^x(\d+)_(\d+)$")


def _pyplot():
    try:
        import matplotlib.pyplot as plt
    except ImportError as error:  # pragma: no cover - exercised by the test without matplotlib
        raise ImportError("resilient.plot needs matplotlib: pip install matplotlib") from error
    return plt


def _subsystems(columns: Sequence[str]) -> Dict[int, List[str]]:
    """Recorded subsystem (1-based) → its state columns in order."""
    found: Dict[int, List[tuple]] = {}
    for name in columns:
        match = _STATE.match(name)
        if match:
            found.setdefault(int(match.group(1)), []).append((int(match.group(2)), name))
    return {i: [name for _, name in sorted(states)] for i, states in sorted(found.items())}


def states(run: Any, *, subsystems: Optional[Sequence[int]] = None, figsize: Optional[tuple] = None):
    """Draws the states of ``run`` (a :class:`resilient.Run`), one panel per recorded subsystem (``subsystems``:
    1-based numbers to draw, default all recorded), and returns the matplotlib Figure."""
    from . import Run

    if not isinstance(run, Run):
        raise TypeError(f"run must be a resilient.Run (of resilient.simulate), got {run!r} ({type(run).__name__})")
    plt = _pyplot()
    trajectory = run.trajectory
    summary = run.summary
    panels = _subsystems(list(trajectory))
    if subsystems is not None:
        missing = [i for i in subsystems if i not in panels]
        if missing:
            raise ValueError(f"subsystems {missing} are not in the trajectory (recorded: {list(panels)})")
        panels = {i: panels[i] for i in subsystems}
    if not panels:
        raise ValueError("the trajectory records no subsystem")
    t = trajectory["t"]
    diverged = summary["diverged"]
    horizon = summary["horizon"]
    figure, axes = plt.subplots(
        len(panels), 1, sharex=True, squeeze=False, figsize=figsize or (6.4, 1.6 + 1.5 * len(panels))
    )
    shown_kinds: List[str] = []
    for axis, (i, columns) in zip(axes[:, 0], panels.items()):
        for window in summary["schedule"]:
            if i in window["channels"]:
                kind = window["kind"]
                label = kind if kind not in shown_kinds else None
                if label:
                    shown_kinds.append(kind)
                axis.axvspan(
                    window["start"], min(window["end"], horizon), color=KIND_COLOURS.get(kind, "#969696"),
                    alpha=0.32, lw=0, label=label,
                )
        for column in columns:
            k = _STATE.match(column).group(2)
            axis.plot(t, trajectory[column], lw=1.0, label=f"$x_{{{i},{k}}}$")
        if diverged is not None:
            axis.axvline(diverged["time"], color=_DIVERGENCE, lw=1.2)
            axis.axvspan(diverged["time"], horizon, color=_STOPPED, lw=0)
            before = t < 0.8 * diverged["time"]
            if before.any():
                values = np.concatenate([trajectory[c][before] for c in columns])
                low, high = float(values.min()), float(values.max())
                margin = 0.1 * (high - low) or 1.0
                axis.set_ylim(low - margin, high + margin)
        axis.set_xlim(0, horizon)
        axis.set_ylabel(f"subsystem {i}")
        axis.legend(loc="upper right", fontsize="small", ncol=len(columns) + 1, frameon=False)
    axes[-1, 0].set_xlabel("t (s)")
    outcome = (
        f"diverged at t = {diverged['time']:.4g} s ({diverged['state']})"
        if diverged is not None
        else "converged" if summary["converged"] else "bounded, not converged"
    )
    figure.suptitle(f"States: {summary['scenario']} — {outcome}", fontsize="medium")
    figure.tight_layout()
    return figure
