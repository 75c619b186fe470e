"""MS-HGNN from Python: a trained run folder's predictions on NumPy arrays, the robots and their
symmetry groups, and train / eval / the equivariance check as the `mshgnn` command runs them
(docs/bindings.md)."""

from os import PathLike
from typing import Any, Sequence, TypedDict

import numpy as np
import numpy.typing as npt

__version__: str

class Error(RuntimeError):
    """A failed train, eval, robot or equivariance check: the command line's message."""

class OutputColumn(TypedDict):
    name: str
    unit: str
    frame: str | None

class Predictor:
    """A trained run folder's network between physical windows and physical predictions.

    Raises OSError when the folder is missing, changed since training or damaged."""

    def __init__(self, path: str | PathLike[str]) -> None: ...
    @property
    def history(self) -> int: ...
    @property
    def width(self) -> int: ...
    @property
    def window_len(self) -> int: ...
    @property
    def n_out(self) -> int: ...
    @property
    def input_shape(self) -> tuple[int, int]: ...
    @property
    def input_columns(self) -> list[str]: ...
    @property
    def input_names(self) -> list[str]: ...
    @property
    def output_names(self) -> list[str]: ...
    @property
    def output_units(self) -> list[str]: ...
    @property
    def columns(self) -> list[OutputColumn]: ...
    def predict(self, windows: npt.NDArray[np.float32]) -> npt.NDArray[np.float32]:
        """`[batch, history, width]` or `[history, width]` float32 in, `[batch, n_out]` float32
        out, physical units. ValueError on a wrong shape or dtype (naming the expected shape) or a
        non-finite input. The GIL is released while the network runs."""

def load(path: str | PathLike[str]) -> Predictor:
    """The same as `Predictor(path)`."""

class Robot:
    """A robot under configs/robots/ by name, or a symmetry.toml by path; `urdf` replaces its
    own description. Raises mshgnn.Error when it does not load."""

    def __init__(self, robot: str, urdf: str | PathLike[str] | None = None) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def joints(self) -> list[str]: ...
    @property
    def feet(self) -> list[str]: ...
    @property
    def groups(self) -> list[str]: ...
    def describe(self, group: str | None = None) -> dict[str, Any]:
        """`mshgnn robot --json`'s object."""
    def group(self, key: str) -> dict[str, Any]:
        """`key`, `name`, `order`, `elements`, `generators`, `cayley`, `branch_orbits`."""

def robots() -> list[str]:
    """The robots shipped under configs/robots/."""

def train(
    config: str | PathLike[str],
    *,
    out: str | PathLike[str] | None = None,
    epochs: int | None = None,
    seed: int | None = None,
    train_fraction: float | None = None,
    resume: bool = False,
    force: bool = False,
    quiet: bool = False,
    threads: int | None = None,
    patience: int | None = None,
) -> str:
    """Trains an experiment file as `mshgnn train --config` does; returns the run folder."""

def eval(
    checkpoint: str | PathLike[str],
    *,
    weights: str = "best",
    data: Sequence[str | PathLike[str]] | None = None,
    force: bool = False,
) -> dict[str, Any]:
    """`mshgnn eval --json`'s object: the run's test metrics."""

def check_equivariance(
    *,
    config: str | PathLike[str] | None = None,
    checkpoint: str | PathLike[str] | None = None,
    samples: int = 8,
    seed: int = 0,
    force: bool = False,
) -> dict[str, Any]:
    """`mshgnn check-equivariance --json`'s object; a failed check is `ok: False`."""
