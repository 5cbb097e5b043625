"""hauv from Python in twenty lines: the plant, a trim and its modes, a mission flown.

    python python/examples/quickstart.py
"""

from __future__ import annotations

import numpy as np

import hauv

# the plant (Eq. 6) with the real actuators: u = (stern, fore, aft thrust [N], ε rate commands)
plant = hauv.Plant(actuation="real")
x = hauv.state(eta=[0, 0, 10, 0, 0, 0], nu=[1.0, 0, 0, 0, 0, 0])
xdot = plant.derivative(x, [5.0, 0.0, 0.0, 0.0, 0.0])
print("surge acceleration with 5 N of stern thrust at 1 m/s:", round(float(xdot[6]), 4), "m/s²")

# a batch of states: one call, parallel, no GIL
batch = np.tile(x, (1000, 1))
batch[:, 6] = np.linspace(0.0, 2.0, 1000)
print("drag-limited speed for 5 N:",
      round(float(batch[np.argmin(np.abs(plant.derivative(batch, np.tile([5.0, 0, 0, 0, 0], (1000, 1)))[:, 6])), 6]), 2), "m/s")

# trim at 1 m/s and the modes of the linearisation there
lin = hauv.linearize(speed=1.0)
slowest = max(lin["modes"], key=lambda m: m["re"])
print("slowest mode at 1 m/s: Re λ =", round(slowest["re"], 4), "1/s, dominant", slowest["dominant"])

# the paper's water-sampling mission in closed loop
run = hauv.simulate()
print(run["mission"], "flown for", round(run["t_end"]), "s;", len(run["timeseries"]["t"]), "samples logged")
