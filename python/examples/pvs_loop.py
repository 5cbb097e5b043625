"""The Fòlaga in a PythonVehicleSimulator-style main loop (Fossen's PVS): with PVS installed
(`pip install` it, or put its `src` folder on PYTHONPATH) PVS's own `simulate()` flies it;
without, the same loop written here does.

    python python/examples/pvs_loop.py
"""

from __future__ import annotations

import math

import numpy as np

from hauv.pvs import Folaga


def attitude_euler(eta: np.ndarray, nu: np.ndarray, h: float) -> np.ndarray:
    """PVS's forward-Euler kinematics η̇ = J(η)ν (ZYX Euler angles)."""
    phi, theta, psi = eta[3:6]
    cx, sx, cy, sy = math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta)
    cz, sz = math.cos(psi), math.sin(psi)
    r = np.array([[cz * cy, -sz * cx + cz * sy * sx, sz * sx + cz * cx * sy],
                  [sz * cy, cz * cx + sx * sy * sz, -cz * sx + sy * sz * cx],
                  [-sy, cy * sx, cy * cx]])
    t = np.array([[1, sx * sy / cy, cx * sy / cy], [0, cx, -sx], [0, sx / cy, cx / cy]])
    out = eta.copy()
    out[0:3] += h * r @ nu[0:3]
    out[3:6] += h * t @ nu[3:6]
    return out


def main() -> None:
    vehicle = Folaga("stepInput")
    h, n = 0.02, 3000
    try:
        from python_vehicle_simulator.lib import simulate  # type: ignore

        sim_time, sim_data = simulate(n, h, vehicle)
        loop = "PVS's simulate()"
    except ImportError:
        loop = "this file's loop"
        eta, nu, u_actual = np.zeros(6), vehicle.nu, vehicle.u_actual
        rows = []
        for i in range(n + 1):
            u_control = vehicle.stepInput(i * h)
            rows.append(np.concatenate([eta, nu, u_control, u_actual]))
            nu, u_actual = vehicle.dynamics(eta, nu, u_actual, u_control, h)
            eta = attitude_euler(eta, nu, h)
        sim_time, sim_data = np.arange(n + 1)[:, None] * h, np.array(rows)
    last = sim_data[-1]
    print(f"{vehicle.name}: {float(sim_time[-1, 0]):.0f} s, depth {last[2]:.2f} m, "
          f"surge {last[6]:.2f} m/s, ballast rate {last[12 + 2 * vehicle.dimU - 1]:.4f} kg/s ({loop})")


if __name__ == "__main__":
    main()
