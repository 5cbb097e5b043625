"""Timings of the Python package (medians of repeated runs; docs/python.md quotes them).

    python python/bench/bench.py [--pvs PATH]

PATH: a checkout of Fossen's PythonVehicleSimulator (its `src` folder), to time its REMUS 100
`dynamics()` in the same process for comparison. Nothing of PVS is part of this repository.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

import numpy as np

import hauv
from hauv.pvs import Folaga


def per_call(f, calls: int, repeats: int = 7) -> float:
    """Median over `repeats` of the mean time of one call of f, over `calls` calls [s]."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(calls):
            f()
        times.append((time.perf_counter() - t0) / calls)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--pvs", help="PythonVehicleSimulator's src folder")
    args = ap.parse_args()
    rows = []
    plant = hauv.Plant()
    x = hauv.state(nu=[1.0, 0.1, 0.05, 0.01, 0.02, 0.03], eta=[0, 0, 10, 0.1, 0.05, 0.3])
    u = np.array([5.0, 0, 1.0, 0, 0, 0.5, 1e-4, 1e-3])
    rows.append(("Plant.derivative, one state", per_call(lambda: plant.derivative(x, u), 20000)))
    n = 100_000
    rng = np.random.default_rng(1)
    xs = np.tile(x, (n, 1))
    xs[:, 6:12] += rng.uniform(-0.1, 0.1, (n, 6))
    us = np.tile(u, (n, 1))
    batch = per_call(lambda: plant.derivative(xs, us), 1, repeats=9)
    rows.append((f"Plant.derivative, batch of {n} (per state)", batch / n))
    v = Folaga()
    eta, nu, ua = np.zeros(6), np.zeros(6), np.zeros(5)
    uc = v.stepInput(0.0)
    rows.append(("hauv.pvs.Folaga.dynamics (one PVS step)",
                 per_call(lambda: v.dynamics(eta, nu, ua, uc, 0.02), 5000)))
    if args.pvs:
        sys.path.insert(0, args.pvs)
        from python_vehicle_simulator.vehicles import remus100  # type: ignore

        r = remus100("depthHeadingAutopilot", 30, 50, 1525, 0.5, 170)
        eta_r, nu_r, ua_r = np.zeros(6), r.nu.copy(), r.u_actual.copy()
        uc_r = np.array([0.1, -0.05, 1525.0])
        rows.append(("PVS remus100.dynamics (one PVS step)",
                     per_call(lambda: r.dynamics(eta_r, nu_r.copy(), ua_r.copy(), uc_r, 0.02), 5000)))
    width = max(len(r[0]) for r in rows)
    for name, t in rows:
        print(f"{name:<{width}}  {t * 1e6:9.3f} µs")


if __name__ == "__main__":
    main()
