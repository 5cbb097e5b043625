"""Marine frames (NED world, FRD body) ↔ ROS frames (ENU world, FLU body; REP-103/105).

Both maps are fixed 180° rotations, each its own inverse: a world vector maps by
``T_ne`` (swap x and y, negate z), a body vector by ``T_bf = diag(1, -1, -1)``, an attitude
R_b^n to ``T_ne R_b^n T_bf`` — in Euler angles (φ, −θ, π/2 − ψ), yaw in (−π, π].
Every function takes one vector, or an (N, k) array of them.

>>> from hauv import frames
>>> frames.world_ned_to_enu([1.0, 2.0, 3.0])   # north 1, east 2, down 3
array([ 2.,  1., -3.])
"""

from ._native import (
    attitude_ned_to_enu,
    body_frd_to_flu,
    eta_enu_to_ned,
    eta_ned_to_enu,
    pose_covariance_ned_to_enu,
    twist_covariance_frd_to_flu,
    twist_frd_to_flu,
    world_ned_to_enu,
)

__all__ = [
    "attitude_ned_to_enu",
    "body_frd_to_flu",
    "eta_enu_to_ned",
    "eta_ned_to_enu",
    "pose_covariance_ned_to_enu",
    "twist_covariance_frd_to_flu",
    "twist_frd_to_flu",
    "world_ned_to_enu",
]
