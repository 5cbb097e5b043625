"""Shared fixtures: the `hauv` command line (the reference the package is compared with) and
random admissible states."""

from __future__ import annotations

import os
import pathlib
import subprocess

import numpy as np
import pytest
from hypothesis import settings

import hauv

# the same examples on every run (CI's verdict does not depend on a random seed); a failure
# prints the example, and HYPOTHESIS_PROFILE=explore draws fresh ones
settings.register_profile("hauv", derandomize=True, print_blob=True)
settings.register_profile("explore", derandomize=False, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "hauv"))

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def hauv_bin() -> str:
    """The CLI binary: $HAUV_BIN, else target/{release,debug}/hauv, else built by cargo."""
    env = os.environ.get("HAUV_BIN")
    if env:
        return env
    for profile in ("release", "debug"):
        p = ROOT / "target" / profile / "hauv"
        if p.exists():
            return str(p)
    subprocess.run(["cargo", "build", "-q", "-p", "hauv-cli"], cwd=ROOT, check=True)
    return str(ROOT / "target" / "debug" / "hauv")


def random_state(rng: np.random.Generator, params: hauv.Params | None = None) -> np.ndarray:
    """An admissible state: 1–50 m deep, attitudes within ±0.5 rad (pitch ±0.4), speeds up to
    1.5 m/s and 0.3 rad/s, the battery anywhere on its travel, the ballast anywhere in its tank,
    rates within their limits."""
    p = (params or hauv.Params.folaga()).to_dict()
    mid = np.array(p["eps_p_mid"], float)
    eta = np.concatenate([rng.uniform(-20, 20, 2), rng.uniform(1, 50, 1),
                          rng.uniform(-0.5, 0.5, 1), rng.uniform(-0.4, 0.4, 1),
                          rng.uniform(-3, 3, 1)])
    nu = np.concatenate([rng.uniform(-1.5, 1.5, 3), rng.uniform(-0.3, 0.3, 3)])
    eps_p = mid + np.array([rng.uniform(-1, 1) * p["eps_p_travel"], 0.0, 0.0])
    eps_b = rng.uniform(0, p["eps_b_max"])
    eps_p_dot = [rng.uniform(-1, 1) * p["eps_p_rate_max"], 0.0, 0.0]
    eps_b_dot = rng.uniform(-1, 1) * p["eps_b_rate_max"]
    return hauv.state(eta, nu, eps_p, eps_b, eps_p_dot, eps_b_dot)
