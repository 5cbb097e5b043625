"""The Fòlaga as a vehicle for Fossen's PythonVehicleSimulator (PVS).

``Folaga`` has what PVS's ``simulate(N, sampleTime, vehicle)`` main loop and plotting use —
``name``, ``L``, ``controls``, ``dimU``, ``controlMode``, ``controlDescription``, ``nu``,
``u_actual``, ``stepInput(t)`` and ``dynamics(eta, nu, u_actual, u_control, sampleTime)`` —
so that a PVS user flies the hybrid vehicle in their own loop and plots::

    from python_vehicle_simulator.lib import simulate, plotVehicleStates
    from hauv.pvs import Folaga
    vehicle = Folaga("stepInput")
    simTime, simData = simulate(N=6000, sampleTime=0.02, vehicle=vehicle)

The dynamics are hauv's complete plant (Eq. 6 with Eq. 18–20: time-varying mass and centre of
gravity, added mass, damping, restoring forces, the current) with the vehicle's real
actuators, not an ideal τ:

- ``u_control`` = (stern, fore and aft jet thrust commands [N], battery rate command [m/s],
  ballast rate command [kg/s]);
- ``u_actual`` = (the three jet thrusts [N], each within its range and slewing at most
  ``slew_rate`` N/s; the battery and ballast rates ε̇_p,x [m/s], ε̇_b [kg/s], the servo's
  first-order lag with the stops of its travel and tank).

PVS's loop passes only η, ν and ``u_actual`` to ``dynamics``; the battery position and ballast
mass ε (which change the mass, the centre of gravity and the buoyancy) are the vehicle's own
state, ``vehicle.eps`` (ε_p ∈ ℝ³ [m], ε_b [kg]), advanced by each ``dynamics`` call. Like PVS's
vehicles, one call is one forward-Euler step of ν (and here of ε, ε̇ and the thrusts); PVS's
``attitudeEuler`` advances η.
"""

from __future__ import annotations

import math
from typing import Optional, Tuple

import numpy as np
import numpy.typing as npt

from ._native import Params, Plant

#: the columns of u_control and u_actual
CONTROLS = [
    "Stern jet thrust (N)",
    "Fore lateral jet thrust (N)",
    "Aft lateral jet thrust (N)",
    "Battery rate (m/s)",
    "Ballast rate (kg/s)",
]


class Folaga:
    """The Fòlaga hybrid AUV for PVS's main loop (see the module's documentation).

    controlSystem: ``"stepInput"`` (the only control mode: PVS calls ``stepInput(t)``).
    V_current, beta_current: a current of V_current m/s towards beta_current degrees (from
    north, clockwise), constant in NED, as PVS's vehicles take it (hauv's relative-velocity
    current model).
    params: a ``hauv.Params`` (default: the built-in Fòlaga).
    """

    def __init__(
        self,
        controlSystem: str = "stepInput",
        V_current: float = 0.0,
        beta_current: float = 0.0,
        params: Optional[Params] = None,
    ) -> None:
        if controlSystem != "stepInput":
            raise ValueError(
                f"field `controlSystem`: expected 'stepInput', found {controlSystem!r}")
        self.params = params if params is not None else Params.folaga()
        beta = math.radians(beta_current)
        current = None
        if V_current != 0.0:
            current = {"kind": "relative_velocity",
                       "v_n": [V_current * math.cos(beta), V_current * math.sin(beta), 0.0]}
        self.plant = Plant(self.params, current=current, actuation="real")
        doc = self.params.to_dict()
        self.name = "Fòlaga hybrid AUV: jets, ballast and moving battery (hauv)"
        self.L = float(doc["length"])
        self.diam = float(doc["diameter"])
        self.controlMode = controlSystem
        self.controlDescription = (
            "Step inputs for the jets, the ballast and the battery (hauv.pvs.Folaga.stepInput)")
        self.controls = list(CONTROLS)
        self.dimU = len(self.controls)
        jets = doc["jets"]
        self.thrust_min = np.array([j["thrust_min"] for j in jets], float)
        self.thrust_max = np.array([j["thrust_max"] for j in jets], float)
        self.slew_rate = np.array([j["slew_rate"] for j in jets], float)
        self.V_c = V_current
        self.beta_c = beta
        rest = self.plant.at_rest()
        self.nu = np.zeros(6)
        self.u_actual = np.zeros(self.dimU)
        #: ε = (ε_p ∈ ℝ³ [m], ε_b [kg]): the battery position and the ballast mass
        self.eps = np.array(rest[12:16], float)
        self.eps_dot = np.zeros(4)

    def state(self, eta: npt.ArrayLike, nu: npt.ArrayLike) -> np.ndarray:
        """hauv's 20-vector x at (η, ν) with the vehicle's own ε and ε̇."""
        return np.concatenate([np.asarray(eta, float), np.asarray(nu, float),
                               self.eps, self.eps_dot])

    def dynamics(
        self,
        eta: npt.ArrayLike,
        nu: npt.ArrayLike,
        u_actual: npt.ArrayLike,
        u_control: npt.ArrayLike,
        sampleTime: float,
    ) -> Tuple[np.ndarray, np.ndarray]:
        """[nu, u_actual] = dynamics(eta, nu, u_actual, u_control, sampleTime): one forward
        Euler step of ν, of the vehicle's ε and ε̇, and of the jets' thrusts, as PVS's
        vehicles do. Returns new arrays (the arguments are not modified)."""
        h = float(sampleTime)
        if not (h > 0.0 and math.isfinite(h)):
            raise ValueError(f"field `sampleTime`: expected a positive number, found {sampleTime}")
        u_actual = np.asarray(u_actual, float)
        u_control = np.asarray(u_control, float)
        if u_actual.shape != (self.dimU,) or u_control.shape != (self.dimU,):
            raise ValueError(f"field `u_control`: expected {self.dimU} values")
        thrust = u_actual[:3]
        # the plant sees the thrust the jets have, and the ε rate commands
        self.eps_dot[0] = u_actual[3]
        self.eps_dot[3] = u_actual[4]
        x = self.state(eta, nu)
        u = np.concatenate([thrust, u_control[3:5]])
        dx = self.plant.derivative(x, u)
        nu_next = np.asarray(nu, float) + h * dx[6:12]
        self.eps = self.eps + h * dx[12:16]
        self.eps_dot = self.eps_dot + h * dx[16:20]
        # each jet moves towards its (saturated) command at no more than its slew rate
        target = np.clip(u_control[:3], self.thrust_min, self.thrust_max)
        step = np.clip(target - thrust, -self.slew_rate * h, self.slew_rate * h)
        thrust_next = thrust + step
        u_next = np.concatenate([thrust_next, [self.eps_dot[0], self.eps_dot[3]]])
        return nu_next, u_next

    def stepInput(self, t: float) -> np.ndarray:
        """u_control at time t [s]: 4 N of stern thrust (about 0.6–0.8 m/s); a yaw couple of the
        lateral jets (+0.5 N fore, −0.5 N aft) for 20 s < t ≤ 30 s; the ballast taking water at
        0.01 kg/s for t ≤ 30 s (0.3 kg heavier: a dive) and the battery moving forward at
        0.2 mm/s for t ≤ 20 s (4 mm: nose down). Open loop: the finless hull keeps turning after
        the couple (its Munk moment), as it would at sea without a heading controller."""
        yaw = 0.5 if 20.0 < t <= 30.0 else 0.0
        ballast = 0.01 if t <= 30.0 else 0.0
        battery = 2e-4 if t <= 20.0 else 0.0
        return np.array([4.0, yaw, -yaw, battery, ballast], float)
