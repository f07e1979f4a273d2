"""Resilient distributed control of interconnected systems under network anomaly, from Python.

The reference implementation of Wang, Li, Parisini and Zhao's *Resilient distributed control for uncertain
nonlinear interconnected systems under network anomaly*, as a package for notebooks: run the paper's scenarios or
your own (a built-in name, a scenario file or its TOML text), get numpy arrays back, compute the bounds of
Theorems 1–2 and the empirical thresholds, and sweep schedules across the cores of one machine or the machines of a
cluster.

    >>> import resilient
    >>> run = resilient.simulate("paper:bounded-duration", horizon=3)
    >>> run.trajectory["x3_1"]            # numpy arrays, named like the columns of trajectory.csv
    >>> run.summary["diverged"]["time"]   # summary.json as a dict

Every function does what the command of the same name does, with the same defaults; its keywords are the command's
flags (``dt=`` for ``--dt``). Runs execute without the GIL, so threads run simulations in parallel, and Ctrl-C (or
the notebook's interrupt) stops a run or a sweep with ``KeyboardInterrupt``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native
from ._native import InternalError, Scenario, ScenarioError, ScenarioWarning, SimulationError

__version__: str = _native.__version__

__all__ = [
    "InternalError",
    "Run",
    "Scenario",
    "ScenarioError",
    "ScenarioWarning",
    "SimulationError",
    "Table",
    "bounds",
    "merge",
    "simulate",
    "sweep",
    "threshold",
]

#: What a function's ``scenario`` may be: a built-in name or a scenario file's path, or a :class:`Scenario`.
ScenarioLike = Union[str, "os.PathLike[str]", Scenario]


def _pandas():
    try:
        import pandas
    except ImportError as error:  # pragma: no cover - exercised by the test without pandas
        raise ImportError("to_pandas() needs pandas: pip install pandas") from error
    return pandas


class Run:
    """One run of a scenario: what ``resilient simulate`` prints and writes, as Python values.

    ``trajectory`` holds the columns of trajectory.csv (``t``, ``x1_1``, …, ``r1_1``, …, ``u1``, ``lambda1``,
    ``theta_norm1``, …, ``J``) as 1-D float64 arrays; ``summary`` is summary.json as a dict; ``save(dir)`` writes
    the run directory of ``resilient simulate --out dir``.
    """

    __slots__ = ("_native", "_trajectory", "_summary")

    def __init__(self, native: _native.Run) -> None:
        self._native = native
        self._trajectory: Optional[Dict[str, np.ndarray]] = None
        self._summary: Optional[Dict[str, Any]] = None

    @property
    def trajectory(self) -> Dict[str, np.ndarray]:
        """The sampled signals, column by column (1-D float64 arrays, one value per sample)."""
        if self._trajectory is None:
            self._trajectory = dict(self._native.columns())
        return self._trajectory

    @property
    def summary(self) -> Dict[str, Any]:
        """summary.json as a dict: MSE, convergence, divergence, counters and every setting."""
        if self._summary is None:
            self._summary = json.loads(self._native.summary_json())
        return self._summary

    @property
    def mse(self) -> np.ndarray:
        """MSE of x_i1 per subsystem (up to the divergence time if the run diverged)."""
        return self._native.mse()

    @property
    def converged(self) -> bool:
        """True when the run converged (docs/model.md §6)."""
        return self._native.converged

    @property
    def diverged(self) -> Optional[Dict[str, Any]]:
        """None, or where the run diverged: ``time``, ``state`` (``x3_1``), ``value``, ``largest_state``,
        ``largest_value``."""
        return self.summary["diverged"]

    @property
    def command(self) -> str:
        """The call that repeats the run (also in the summary and the manifest)."""
        return self._native.command

    def to_pandas(self):
        """The trajectory as a pandas DataFrame, one column per signal (needs pandas)."""
        return _pandas().DataFrame(self.trajectory)

    def save(self, dir: Union[str, "os.PathLike[str]"], force: bool = False) -> List[str]:
        """Writes trajectory.csv, summary.json and manifest.json into ``dir``, as ``resilient simulate --out dir``
        does; a directory that is not empty needs ``force=True``. Returns the files written."""
        return self._native.save(dir, force)

    def __repr__(self) -> str:
        outcome = "converged" if self.converged else "diverged" if self.diverged else "bounded, not converged"
        return f"<resilient.Run {self.summary['scenario']!r}: {outcome}>"


def simulate(
    scenario: ScenarioLike,
    *,
    omega: Optional[str] = None,
    replay: Optional[str] = None,
    robust: Optional[str] = None,
    integrator: Optional[str] = None,
    dt: Optional[float] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    horizon: Optional[float] = None,
    sample: Optional[float] = None,
    sigma: Optional[float] = None,
    max_memory: Optional[int] = None,
    record: Union[None, str, Sequence[int]] = None,
    weights: bool = False,
) -> Run:
    """Runs a scenario, as ``resilient simulate`` does.

    ``scenario`` is a built-in name (``"paper:bounded-duration"``, ``"network:ring:100"``), the path of a scenario
    file, or a :class:`Scenario`. The keywords are the flags of ``resilient simulate`` with the same meaning and
    defaults (``None`` keeps the scenario's own): ``omega`` (``"one"``, ``"norm"``, ``"norm1"``), ``replay``
    (``"measurements"``, ``"controller"``), ``robust`` (the robust law of eq. 13, 17: ``"literal"``, the default,
    ``"sign"``, ``"smooth"`` or ``"smooth:ε"``), ``integrator`` (``"rk4"``, ``"dp5"``), ``dt``, ``rtol``, ``atol``,
    ``horizon``, ``sample``, ``sigma``, ``max_memory`` (bytes), ``record`` (``"all"`` or 1-based subsystem
    numbers) and ``weights``. Raises ``TypeError`` for a value of the wrong type (``dt=True``, ``omega=1``),
    :class:`ScenarioError` for bad input (``dt=-1``, ``max_memory=-10``), :class:`SimulationError` when the run
    cannot be carried out (a diverging run is a result: see ``Run.diverged``), ``KeyboardInterrupt`` on Ctrl-C.
    """
    return Run(
        _native.simulate(
            scenario,
            omega=omega,
            replay=replay,
            robust=robust,
            integrator=integrator,
            dt=dt,
            rtol=rtol,
            atol=atol,
            horizon=horizon,
            sample=sample,
            sigma=sigma,
            max_memory=max_memory,
            record=record,
            weights=weights,
        )
    )


def bounds(scenario: ScenarioLike, **options: Any) -> Dict[str, Any]:
    """The bounds of Theorems 1–2 with every constant, as the dict of ``resilient bounds --json``.

    Options: ``theta_bar``, ``lambda_bar``, ``vartheta`` (one value or one per subsystem), ``lipschitz_alpha``,
    ``lipschitz_beta``, ``lipschitz_pi``, ``lipschitz_omega`` (given instead of estimated), ``box`` (a half-width
    ``H``, ``[(low, high), …]`` one range per state coordinate, or one such list per subsystem), ``samples``, and
    the run keywords of :func:`simulate` (``omega`` … ``max_memory``).
    """
    return json.loads(_native.bounds(scenario, **options))


def threshold(scenario: ScenarioLike, vary: str = "duration", **options: Any) -> Dict[str, Any]:
    """The empirical resilience threshold beside the theorem's bound, as the dict of ``resilient threshold --json``.

    ``vary``: ``"duration"``, ``"resting"``, ``"delay"``, ``"magnitude"`` or a kind's magnitude (``"bias"``,
    ``"ramp"``, ``"scale"``, ``"noise"``, ``"drop"``). Options: ``window`` (1-based), ``tol``, ``points``, ``min``,
    ``max``, ``bracket`` (``"dp5"``, the default: scan and bisection with DP5, both ends of the bracket
    confirmed with the scenario's integrator, as ``--bracket dp5``; or ``"direct"``: every run with the
    scenario's integrator, at 1.5–9 times the cost), ``bracket_rtol`` (DP5's relative tolerance there, default
    1e-6), ``threads``, and the run keywords of
    :func:`simulate` (``omega`` … ``max_memory``).
    """
    return json.loads(_native.threshold(scenario, vary, **options))


class Table(dict):
    """A sweep's results: column name → numpy array, one value per run in run order (the columns of results.csv:
    ``run``, the varied parameters, ``converged``, ``diverged_at``, ``diverged_state``, ``end_time``,
    ``max_abs_state``, ``tail_error``, ``mse1`` … ``mseM``, ``steps``). Integers are int64, reals float64 with NaN
    where results.csv has an empty cell, ``converged`` bool, text columns (``channels``, ``diverged_state``) object
    arrays of ``str`` or ``None``. ``metadata`` is sweep.json as a dict; ``to_csv()`` gives results.csv exactly.
    """

    def __init__(self, columns: Iterable[Tuple[str, Any]], csv: str, metadata: str) -> None:
        super().__init__(
            (name, values if isinstance(values, np.ndarray) else np.array(values, dtype=object))
            for name, values in columns
        )
        self._csv = csv
        self._metadata_json = metadata
        self.metadata: Dict[str, Any] = json.loads(metadata)

    @classmethod
    def _from_parts(cls, parts: Tuple[List[Tuple[str, Any]], str, str]) -> "Table":
        columns, csv, metadata = parts
        return cls(columns, csv, metadata)

    @classmethod
    def read(cls, directory: Union[str, "os.PathLike[str]"]) -> "Table":
        """The table a ``resilient sweep`` (or ``merge``) wrote into ``directory`` (results.csv and sweep.json)."""
        directory = Path(directory)
        csv = (directory / "results.csv").read_text(encoding="utf-8")
        metadata = (directory / "sweep.json").read_text(encoding="utf-8")
        return cls._from_parts(_native.table(csv, metadata, str(directory)))

    def to_csv(self) -> str:
        """The table as ``resilient sweep`` writes results.csv (every number in its shortest exact form)."""
        return self._csv

    def to_pandas(self):
        """The table as a pandas DataFrame, one row per run (needs pandas)."""
        return _pandas().DataFrame(dict(self))

    def __repr__(self) -> str:
        shard = self.metadata.get("shard")
        part = f", shard {shard['index']}/{shard['count']}" if shard else ""
        return f"<resilient.Table {self.metadata['runs']} runs of {self.metadata['sweep']!r}{part}: {list(self)}>"


def _sweep_source(sweep: Union[str, "os.PathLike[str]"]) -> Dict[str, str]:
    if isinstance(sweep, os.PathLike):
        return {"path": os.fspath(sweep)}
    if not isinstance(sweep, str):
        raise TypeError(f"a sweep is the path of a sweep file or its TOML text, not {type(sweep).__name__}")
    if sweep.endswith(".toml") or Path(sweep).is_file() or not ("\n" in sweep or "=" in sweep):
        return {"path": sweep}
    return {"text": sweep}


def sweep(
    sweep: Union[str, "os.PathLike[str]"],
    *,
    shard: Optional[Tuple[int, int]] = None,
    threads: Optional[int] = None,
) -> Table:
    """Runs a sweep file, as ``resilient sweep`` does, and returns its table.

    ``sweep`` is the path of a sweep file, or its TOML text (a string with a newline or ``=`` that is not a file;
    a relative base scenario file is then read from the working directory). ``shard=(k, n)`` runs only the runs
    ``r`` with ``r mod n = k - 1``; :func:`merge` joins the shards. ``threads`` defaults to one per core.
    ``KeyboardInterrupt`` on Ctrl-C (the runs in progress finish first).
    """
    return Table._from_parts(_native.sweep(**_sweep_source(sweep), shard=shard, threads=threads))


def merge(tables: Iterable[Table]) -> Table:
    """Joins the shards ``(1, n)`` … ``(n, n)`` of one sweep, in any order, into the table of the whole sweep
    (equal to the unsharded one; ``resilient merge`` for tables). Raises :class:`ScenarioError` when they are not
    shards of one sweep, or one is missing or given twice."""
    try:
        tables = list(tables)
    except TypeError:
        raise TypeError(f"tables must be a list of Tables, got {tables!r} ({type(tables).__name__})") from None
    for k, table in enumerate(tables):
        if not isinstance(table, Table):
            raise TypeError(
                f"tables[{k}] must be a Table (of resilient.sweep or Table.read), got {table!r} ({type(table).__name__})"
            )
    return Table._from_parts(_native.merge([(table._csv, table._metadata_json) for table in tables]))
