"""The plant state as named parts: ``state(...)`` packs them, ``unpack(x)`` names them."""

from __future__ import annotations

from typing import Dict, Optional

import numpy as np
import numpy.typing as npt

from ._native import STATE_DIM, Params, Plant

_PARTS = (("eta", 0, 6), ("nu", 6, 12), ("eps_p", 12, 15), ("eps_b", 15, 16),
          ("eps_p_dot", 16, 19), ("eps_b_dot", 19, 20))


def state(
    eta: Optional[npt.ArrayLike] = None,
    nu: Optional[npt.ArrayLike] = None,
    eps_p: Optional[npt.ArrayLike] = None,
    eps_b: Optional[float] = None,
    eps_p_dot: Optional[npt.ArrayLike] = None,
    eps_b_dot: Optional[float] = None,
    params: Optional[Params] = None,
) -> np.ndarray:
    """The 20-vector x from its parts; a part not given is the vehicle at rest and neutral
    (η = 0, ν = 0, the battery mid-travel, the ballast at neutral buoyancy, ε̇ = 0).

    eta: (x, y, z, φ, θ, ψ) [m, rad], NED; nu: (u, v, w, p, q, r) [m/s, rad/s], body FRD;
    eps_p: battery position [m] (body); eps_b: ballast mass [kg]; their rates [m/s, kg/s].
    """
    x = np.array(Plant(params).at_rest(), dtype=float)
    given = {"eta": eta, "nu": nu, "eps_p": eps_p, "eps_b": eps_b,
             "eps_p_dot": eps_p_dot, "eps_b_dot": eps_b_dot}
    for name, a, b in _PARTS:
        v = given[name]
        if v is None:
            continue
        v = np.atleast_1d(np.asarray(v, dtype=float))
        if v.shape != (b - a,):
            raise ValueError(f"field `{name}`: expected {b - a} values, found shape {v.shape}")
        x[a:b] = v
    assert x.shape == (STATE_DIM,)
    return x


def unpack(x: npt.ArrayLike) -> Dict[str, np.ndarray]:
    """The parts of a state x (shape (20,), or (N, 20) for a batch) by name."""
    x = np.asarray(x, dtype=float)
    if x.shape[-1:] != (STATE_DIM,):
        raise ValueError(f"field `x`: expected {STATE_DIM} values per state, found shape {x.shape}")
    return {name: x[..., a:b] for name, a, b in _PARTS}
