"""Types of the compiled extension (python/src/*.rs). Units SI: m, rad, s, kg, N, N·m."""

from os import PathLike
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
Array = npt.NDArray[np.float64]

STATE_NAMES: List[str]
STATE_DIM: int
MAX_BATCH: int
__version__: str

class InputError(ValueError):
    """Bad input (shape, non-finite number, unknown or invalid field); ``field`` names it."""
    field: Optional[str]

class ParamError(InputError):
    """An invalid parameter set; ``field`` as spelled in the JSON (e.g. ``Lambda[2]``)."""

class StateError(InputError):
    """A state outside the admissible region; ``field`` names the component (``eta[2]``)."""

class MissionError(InputError):
    """An invalid mission or a mission beyond the resource limits."""

class ModelError(ArithmeticError):
    """The model cannot be evaluated (pitch singularity, M not positive definite)."""
    field: Optional[str]

class Params:
    """A validated parameter set (the built-in Fòlaga with ``changes`` applied)."""
    def __init__(self, changes: Optional[Mapping[str, Any]] = None) -> None: ...
    @staticmethod
    def folaga() -> Params: ...
    @staticmethod
    def from_file(path: Union[str, PathLike[str]]) -> Params: ...
    @staticmethod
    def from_dict(doc: Mapping[str, Any]) -> Params: ...
    def edited(self, changes: Mapping[str, Any]) -> Params: ...
    def to_dict(self) -> Dict[str, Any]: ...
    @property
    def source(self) -> str: ...

class Plant:
    """Eq. 6, the complete plant; ``actuation`` "ideal" (u = τ ∈ ℝ⁶, ε̇_p,x cmd [m/s],
    ε̇_b cmd [kg/s]: 8 inputs) or "real" (stern, fore, aft jet thrust [N], the two ε rate
    commands: 5 inputs). ``current``: None or {"kind": "relative_velocity", "v_n": [3]} or
    {"kind": "force", "f_w": [3], "angles_w": [3]}."""
    def __init__(
        self,
        params: Optional[Params] = None,
        current: Optional[Mapping[str, Any]] = None,
        form: str = "corrected",
        actuation: str = "ideal",
        neglected_dynamics: bool = True,
    ) -> None: ...
    def derivative(self, x: ArrayLike, u: Optional[ArrayLike] = None) -> Array:
        """ẋ for x of shape (20,) or (N, 20), u of shape (m,) or (N, m)."""
    def linearize(self, x: ArrayLike, u: Optional[ArrayLike] = None) -> Dict[str, Any]: ...
    def modes(self, x: ArrayLike, u: Optional[ArrayLike] = None) -> Dict[str, Any]: ...
    def sensitivity(
        self, x: ArrayLike, parameters: Sequence[str], u: Optional[ArrayLike] = None
    ) -> Array: ...
    def at_rest(self) -> Array: ...
    @property
    def actuation(self) -> str: ...
    @property
    def form(self) -> str: ...
    @property
    def input_names(self) -> List[str]: ...
    @property
    def params(self) -> Params: ...
    @property
    def configuration(self) -> Array: ...

def model_terms(
    x: ArrayLike,
    params: Optional[Params] = None,
    form: str = "corrected",
    tau: Optional[ArrayLike] = None,
) -> Dict[str, Any]: ...
def simulate(
    mission: Union[None, Mapping[str, Any], str, PathLike[str]] = None,
    builtin: str = "sampling",
    actuation: Optional[str] = None,
    params: Optional[Params] = None,
    progress: Optional[Callable[[float], Any]] = None,
) -> Dict[str, Any]: ...
def trim(
    speed: Optional[float] = None,
    glide: bool = False,
    flight_path_deg: float = 0.0,
    heading_deg: float = 0.0,
    turn_rate_deg: float = 0.0,
    depth: float = 10.0,
    thrusters: bool = True,
    actuation: str = "real",
    params: Optional[Params] = None,
) -> Dict[str, Any]: ...
def verify(
    samples: int = 2000, seed: int = 1, search_steps: int = 400, only: Optional[List[str]] = None
) -> Dict[str, Any]: ...
def world_ned_to_enu(v: ArrayLike) -> Array: ...
def body_frd_to_flu(v: ArrayLike) -> Array: ...
def twist_frd_to_flu(nu: ArrayLike) -> Array: ...
def eta_ned_to_enu(eta: ArrayLike) -> Array: ...
def eta_enu_to_ned(pose: ArrayLike) -> Array: ...
def attitude_ned_to_enu(eta: ArrayLike) -> Array: ...
def pose_covariance_ned_to_enu(c: ArrayLike) -> Array: ...
def twist_covariance_frd_to_flu(c: ArrayLike) -> Array: ...
