"""Properties of the model seen from Python (hypothesis): batching, structure of C(ν), the
energy balance, the jets' configuration, the frame maps."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import hauv
from conftest import random_state

seeds = st.integers(min_value=0, max_value=2**32 - 1)
PLANT = hauv.Plant()
REAL = hauv.Plant(actuation="real")


@settings(max_examples=25, deadline=None)
@given(seed=seeds, n=st.integers(min_value=1, max_value=64))
def test_batched_equals_one_by_one(seed, n):
    rng = np.random.default_rng(seed)
    x = np.array([random_state(rng) for _ in range(n)])
    u = rng.uniform(-5, 5, (n, 8))
    batch = PLANT.derivative(x, u)
    assert batch.shape == (n, 20)
    for i in range(n):
        # the same function on the same numbers, in another thread: bit equality
        assert np.array_equal(batch[i], PLANT.derivative(x[i], u[i]))


@settings(max_examples=40, deadline=None)
@given(seed=seeds)
def test_coriolis_matrices_are_skew_symmetric(seed):
    x = random_state(np.random.default_rng(seed))
    t = hauv.model_terms(x)
    for name in ("C_RB", "C_A"):
        c = t[name]
        # built from products of ν and M entries (≤ 60 · 1.5): a few ulp of that magnitude
        assert np.max(np.abs(c + c.T)) <= 1e-12 * max(1.0, np.max(np.abs(c))), name


@settings(max_examples=40, deadline=None)
@given(seed=seeds)
def test_kinetic_energy_rate_is_the_power_of_the_forces(seed):
    """With ε still (ε̇ = 0, no rate command: no T ε̇ and no F_m) and no current, Eq. 6 gives
    d/dt ½νᵀMν = νᵀMν̇ = νᵀτ − νᵀDν − νᵀg: the Coriolis terms do no work. ν̇ comes from the
    plant's f64 path, M, D and g from the term-by-term model: two code paths."""
    rng = np.random.default_rng(seed)
    x = random_state(rng)
    x[16:20] = 0.0
    tau = rng.uniform(-10, 10, 6)
    u = np.concatenate([tau, [0.0, 0.0]])
    nu = x[6:12]
    nu_dot = PLANT.derivative(x, u)[6:12]
    t = hauv.model_terms(x)
    lhs = nu @ t["M"] @ nu_dot
    rhs = nu @ tau - nu @ t["D"] @ nu - nu @ t["g"]
    scale = np.abs(nu) @ (np.abs(tau) + np.abs(t["D"] @ nu) + np.abs(t["g"])) + 1.0
    # a 6×6 solve and products of terms up to ~10³: 1e-12 relative to the largest power term
    assert abs(lhs - rhs) <= 1e-12 * scale


@settings(max_examples=40, deadline=None)
@given(seed=seeds)
def test_real_actuation_is_ideal_actuation_through_b(seed):
    rng = np.random.default_rng(seed)
    x = random_state(rng)
    f = rng.uniform(-4, 4, 3)
    cmd = rng.uniform(-1e-3, 1e-3, 2)
    tau = REAL.configuration @ f
    # the same plant on τ = B f: equal up to the rounding of B f (one product per row)
    assert np.allclose(REAL.derivative(x, np.concatenate([f, cmd])),
                       PLANT.derivative(x, np.concatenate([tau, cmd])), rtol=0, atol=1e-13)


vec3 = st.lists(st.floats(-1e3, 1e3), min_size=3, max_size=3).map(np.array)


def rzyx(phi, theta, psi):
    """R_z(ψ) R_y(θ) R_x(φ), written out here (a third construction)."""
    cx, sx, cy, sy, cz, sz = (math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta),
                              math.cos(psi), math.sin(psi))
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return rz @ ry @ rx


@given(a=vec3, b=vec3)
def test_frame_maps_are_involutions_preserving_norm_and_cross(a, b):
    for f in (hauv.frames.world_ned_to_enu, hauv.frames.body_frd_to_flu):
        assert np.array_equal(f(f(a)), a)
        # a signed permutation keeps the magnitudes, exactly (so the norm: comparing two
        # np.linalg.norm results instead would compare two summation orders' rounding)
        assert np.array_equal(np.sort(np.abs(f(a))), np.sort(np.abs(a)))
        # signed permutations: exact
        assert np.array_equal(f(np.cross(a, b)), np.cross(f(a), f(b)))
    nu = np.concatenate([a, b])
    assert np.array_equal(hauv.frames.twist_frd_to_flu(hauv.frames.twist_frd_to_flu(nu)), nu)
    batch = np.array([a, b])
    assert np.array_equal(hauv.frames.world_ned_to_enu(batch)[1], hauv.frames.world_ned_to_enu(b))


@given(angles=st.tuples(st.floats(-3.1, 3.1), st.floats(-1.5, 1.5), st.floats(-3.1, 3.1)),
       p=vec3)
def test_attitude_in_ros_frames(angles, p):
    eta = np.concatenate([p, angles])
    ros = hauv.frames.eta_ned_to_enu(eta)
    t_ne = np.array([[0, 1, 0], [1, 0, 0], [0, 0, -1]])
    t_bf = np.diag([1, -1, -1])
    want = t_ne @ rzyx(*angles) @ t_bf
    # ROS's roll–pitch–yaw is the same ZYX convention: 1e-14 for a dozen rounded trig products
    assert np.max(np.abs(rzyx(*ros[3:]) - want)) < 1e-14
    qx, qy, qz, qw = hauv.frames.attitude_ned_to_enu(eta)
    # unit up to the rounding of the quaternion's four components and of their squares here
    assert qw >= 0 and abs(qx * qx + qy * qy + qz * qz + qw * qw - 1) < 1e-14
    r_q = np.array([
        [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
        [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
        [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)],
    ])
    assert np.max(np.abs(r_q - want)) < 1e-14
    back = hauv.frames.eta_enu_to_ned(ros)
    assert np.allclose(back[:5], eta[:5], rtol=0, atol=1e-12)
    assert abs(math.remainder(back[5] - eta[5], 2 * math.pi)) < 1e-12


@settings(max_examples=30)
@given(seed=seeds)
def test_covariance_maps(seed):
    rng = np.random.default_rng(seed)
    l = rng.normal(size=(6, 6))
    c = l @ l.T
    for f in (hauv.frames.pose_covariance_ned_to_enu, hauv.frames.twist_covariance_frd_to_flu):
        d = f(c)
        assert np.array_equal(f(d), c) and np.array_equal(d, d.T)
        # a congruence by an orthogonal T keeps the spectrum; LAPACK's eigenvalues carry an
        # error of a few ε·‖C‖ each
        lam = np.linalg.eigvalsh(c)
        assert np.allclose(np.linalg.eigvalsh(d), lam, rtol=0, atol=1e-13 * lam[-1])
        # ROS's 36-vector layout gives the same numbers back in that layout
        assert np.array_equal(f(c.reshape(36)), d.reshape(36))
    # the variance of ENU's east is NED's east variance
    assert hauv.frames.pose_covariance_ned_to_enu(c)[0, 0] == c[1, 1]
