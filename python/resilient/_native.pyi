"""Type stubs of the extension module ``resilient._native`` (use the package ``resilient`` instead)."""

import os
from typing import Any, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

class ScenarioError(ValueError):
    """Bad input; the message is the command line's (``file:line:col: …`` for files). Nothing ran."""

class SimulationError(RuntimeError):
    """A run that could not be carried out."""

class InternalError(RuntimeError):
    """A bug: the library panicked."""

class ScenarioWarning(UserWarning):
    """A valid scenario outside what Theorems 1–2 cover, or a horizon that cuts its schedule."""

class Scenario:
    @staticmethod
    def builtin(name: str) -> Scenario: ...
    @staticmethod
    def from_file(path: Union[str, os.PathLike[str]]) -> Scenario: ...
    @staticmethod
    def from_toml(text: str, name: str = "<string>") -> Scenario: ...
    def check(self, *, all: bool = False) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def warnings(self) -> List[str]: ...
    @property
    def subsystems(self) -> int: ...

_ScenarioLike = Union[str, os.PathLike[str], Scenario]

class Run:
    def columns(self) -> List[Tuple[str, npt.NDArray[np.float64]]]: ...
    def summary_json(self) -> str: ...
    def mse(self) -> npt.NDArray[np.float64]: ...
    @property
    def converged(self) -> bool: ...
    @property
    def command(self) -> str: ...
    def save(self, dir: Union[str, os.PathLike[str]], force: bool = False) -> List[str]: ...

def simulate(
    scenario: _ScenarioLike,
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
) -> Run: ...
def bounds(scenario: _ScenarioLike, **options: Any) -> str: ...
def threshold(scenario: _ScenarioLike, vary: str = "duration", **options: Any) -> str: ...

_TableParts = Tuple[List[Tuple[str, Any]], str, str]

def sweep(
    *,
    path: Optional[Union[str, os.PathLike[str]]] = None,
    text: Optional[str] = None,
    shard: Optional[Tuple[int, int]] = None,
    threads: Optional[int] = None,
) -> _TableParts: ...
def merge(shards: List[Tuple[str, str]]) -> _TableParts: ...
def table(csv: str, metadata: str, name: str) -> _TableParts: ...
def _runs_in_progress() -> int: ...
def _panic(message: str) -> None: ...
