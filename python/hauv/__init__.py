"""hauv — the reference model of a hybrid AUV (Caiti & Calabrò, *Control-oriented modelling of
a hybrid AUV*), the Fòlaga class as the worked example, in Python.

The numbers come from the Rust crates of the same repository (``hauv-model``, ``hauv-sim``,
``hauv-verify``) through a compiled extension: what this package returns is what the ``hauv``
command line prints, bit for bit.

Units are SI throughout: m, rad, s, kg, N, N·m. The state ``x`` is the 20-vector of
``STATE_NAMES``: η (NED position, ZYX Euler angles), ν (body FRD velocities), ε (battery
position ε_p ∈ ℝ³ in m, ballast mass ε_b in kg) and ε̇.

>>> import hauv
>>> plant = hauv.Plant()                      # the corrected model, ideal τ (8 inputs)
>>> x = hauv.state(nu=[1.0, 0, 0, 0, 0, 0])   # 1 m/s surge, trimmed ε
>>> round(float(plant.derivative(x)[6]), 4)   # surge deceleration from drag [m/s²]
-0.1733
"""

import os
import sys
from typing import Any, Callable, Dict, Mapping, Optional, Union

from ._native import (
    MAX_BATCH,
    STATE_DIM,
    STATE_NAMES,
    InputError,
    MissionError,
    ModelError,
    ParamError,
    Params,
    Plant,
    StateError,
    __version__,
    model_terms,
    trim,
    verify,
)
from ._native import simulate as _simulate
from . import frames
from .state import state, unpack


def simulate(
    mission: Union[None, Mapping[str, Any], str, "os.PathLike[str]"] = None,
    builtin: str = "sampling",
    actuation: Optional[str] = None,
    params: Optional[Params] = None,
    progress: Union[None, bool, Callable[[float], Any]] = None,
) -> Dict[str, Any]:
    """Flies a mission in closed loop (the paper's controller against the complete plant).

    mission: None (the built-in mission named by ``builtin``: ``sampling``, ``sampling-real``,
    ``sampling-pitched``), a dict (the JSON of a mission file) or a path to a mission file.
    actuation: ``paper`` (ideal 6-DOF τ and the PI ε-loops), ``allocation`` (the real jets,
    ballast and battery) or ``ideal`` (τ only, ε frozen); default: the mission's own.
    progress: True prints a progress line on stderr; a callable gets the fraction done.
    Ctrl-C raises KeyboardInterrupt within 0.1 s.

    Returns ``timeseries`` (numpy columns named as in timeseries.csv), ``metrics`` (as in
    run.json), ``failure`` (None, or why and when the run stopped: what was simulated is kept),
    ``t_end`` [s], ``steps``, ``actuation``, ``mission`` and the allocation's sample counts.
    """
    cb: Optional[Callable[[float], Any]]
    if progress is True:
        def cb(f: float) -> None:
            sys.stderr.write(f"\rsimulating {100.0 * f:5.1f} %")
            sys.stderr.flush()
    elif progress is False or progress is None:
        cb = None
    else:
        cb = progress
    try:
        return _simulate(mission, builtin, actuation, params, cb)
    finally:
        if progress is True:
            sys.stderr.write("\r" + " " * 20 + "\r")


def linearize(**trim_arguments: Any) -> Dict[str, Any]:
    """``hauv linearize``: the trim of ``trim(**trim_arguments)``, the exact A and B there
    (dual numbers), the state and input names, and the modes — the document of
    ``hauv linearize --json``, from the same code."""
    t = trim(**trim_arguments)
    plant = Plant(trim_arguments.get("params"), actuation=t["actuation"])
    d = plant.linearize(t["state"], t["input"])
    d.pop("f")
    d.update(plant.modes(t["state"], t["input"]))
    d["trim"] = t
    return d


def modes(**trim_arguments: Any) -> Dict[str, Any]:
    """The modes at a trim (the arguments of ``trim``): ``trim``, ``controllable_rank`` and
    ``modes`` (eigenvalue, multiplicity, natural frequency [rad/s], damping ratio, time
    constant [s], dominant states, uncontrollable count) — ``linearize`` without A and B."""
    d = linearize(**trim_arguments)
    return {k: d[k] for k in ("trim", "controllable_rank", "modes")}

__all__ = [
    "MAX_BATCH",
    "STATE_DIM",
    "STATE_NAMES",
    "InputError",
    "MissionError",
    "ModelError",
    "ParamError",
    "Params",
    "Plant",
    "StateError",
    "__version__",
    "frames",
    "linearize",
    "model_terms",
    "modes",
    "simulate",
    "state",
    "trim",
    "unpack",
    "verify",
]
