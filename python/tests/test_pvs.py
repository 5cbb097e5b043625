"""The PVS vehicle driven as PythonVehicleSimulator's main loop drives a vehicle: control,
record, `dynamics`, then Euler kinematics — the kinematics written here, not PVS's or hauv's.
Each step is checked against the plant's own derivative and the actuators' limits."""

from __future__ import annotations

import math

import numpy as np

import hauv
from hauv.pvs import Folaga


def rzyx(phi, theta, psi):
    cx, sx, cy, sy, cz, sz = (math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta),
                              math.cos(psi), math.sin(psi))
    return np.array([[cz * cy, -sz * cx + cz * sy * sx, sz * sx + cz * cx * sy],
                     [sz * cy, cz * cx + sx * sy * sz, -cz * sx + sy * sz * cx],
                     [-sy, cy * sx, cy * cx]])


def tzyx(phi, theta):
    cx, sx, cy, ty = math.cos(phi), math.sin(phi), math.cos(theta), math.tan(theta)
    return np.array([[1, sx * ty, cx * ty], [0, cx, -sx], [0, sx / cy, cx / cy]])


def attitude_euler(eta, nu, h):
    eta = eta.copy()
    eta[0:3] += h * rzyx(*eta[3:6]) @ nu[0:3]
    eta[3:6] += h * tzyx(eta[3], eta[4]) @ nu[3:6]
    return eta


def test_a_pvs_main_loop_flies_the_folaga():
    v = Folaga("stepInput", V_current=0.2, beta_current=90.0)
    assert v.dimU == len(v.controls) == 5 and v.controlMode == "stepInput"
    assert v.L == 2.0 and isinstance(v.name, str) and isinstance(v.controlDescription, str)
    p = v.params.to_dict()
    plant = hauv.Plant(current={"kind": "relative_velocity",
                                "v_n": [0.2 * math.cos(math.pi / 2), 0.2 * math.sin(math.pi / 2), 0.0]},
                       actuation="real")
    h, n = 0.02, 4000  # 80 s
    eta = np.zeros(6)  # PVS starts every vehicle at η = 0 (here: at the surface)
    nu, u_actual = v.nu, v.u_actual
    sim = np.empty((0, 12 + 2 * v.dimU))
    (lo, hi), travel = (v.thrust_min, v.thrust_max), p["eps_p_travel"]
    for i in range(n + 1):
        t = i * h
        u_control = v.stepInput(t)
        sim = np.vstack([sim, np.concatenate([eta, nu, u_control, u_actual])]) if i % 50 == 0 else sim
        eps, eps_dot = v.eps.copy(), v.eps_dot.copy()
        eps_dot[0], eps_dot[3] = u_actual[3], u_actual[4]
        x = np.concatenate([eta, nu, eps, eps_dot])
        nu_next, u_next = v.dynamics(eta, nu, u_actual, u_control, h)
        dx = plant.derivative(x, np.concatenate([u_actual[:3], u_control[3:5]]))
        # one forward Euler step of the plant's own derivative: bit for bit
        assert np.array_equal(nu_next, nu + h * dx[6:12])
        assert np.array_equal(v.eps, eps + h * dx[12:16])
        # the jets within their range, slewing at most slew_rate · h (one rounding of slack)
        assert np.all(u_next[:3] >= lo) and np.all(u_next[:3] <= hi)
        assert np.all(np.abs(u_next[:3] - u_actual[:3]) <= v.slew_rate * h * (1 + 1e-12))
        # the servo's stops: tank and travel (Euler at 20 ms on the 1–2 s servo keeps them
        # to within the step's own rounding)
        assert -1e-12 <= v.eps[3] <= p["eps_b_max"] + 1e-12
        assert abs(v.eps[0] - p["eps_p_mid"][0]) <= travel + 1e-12
        assert abs(u_next[3]) <= p["eps_p_rate_max"] * (1 + 1e-12)
        assert abs(u_next[4]) <= p["eps_b_rate_max"] * (1 + 1e-12)
        nu, u_actual = nu_next, u_next
        eta = attitude_euler(eta, nu, h)
    assert np.all(np.isfinite(sim)) and sim.shape[1] == 22
    # what the inputs do: 4 N of stern thrust drives it ahead near the speed where drag
    # balances it (0.6–0.8 m/s); the ballast taken in makes it heavier and it sinks; the
    # yaw couple of 20–30 s turns it
    assert 0.4 < nu[0] < 1.0
    assert eta[2] > 3.0
    assert abs(eta[5]) > 0.1
    # the dynamics did not touch its arguments
    before = eta.copy()
    v.dynamics(eta, nu, u_actual, v.stepInput(0.0), h)
    assert np.array_equal(eta, before)


def test_pvs_own_main_loop_when_installed():
    """With PVS importable (not a dependency: skipped without it), PVS's own simulate() flies
    the vehicle and records 12 + 2·dimU columns per step."""
    import pytest

    lib = pytest.importorskip("python_vehicle_simulator.lib")
    v = Folaga("stepInput")
    t, data = lib.simulate(500, 0.02, v)
    assert data.shape == (501, 12 + 2 * v.dimU) and np.all(np.isfinite(data))
    assert data[-1, 2] > 0.0  # it dived
