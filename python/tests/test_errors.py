"""Bad input from Python raises the documented exception, naming the field; nothing panics
(a Rust panic would surface as pyo3's PanicException, a BaseException: these tests would fail
on it rather than catch it)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import hauv

P = hauv.Plant()
X = hauv.state()


def test_exception_hierarchy():
    for e in (hauv.ParamError, hauv.StateError, hauv.MissionError):
        assert issubclass(e, hauv.InputError) and issubclass(e, ValueError)
    assert issubclass(hauv.ModelError, ArithmeticError)


@pytest.mark.parametrize("x,field", [
    (np.zeros(19), "x"),
    (np.zeros((2, 19)), "x"),
    (np.zeros((2, 2, 20)), "x"),
    ("abc", "x"),
])
def test_wrong_shapes(x, field):
    with pytest.raises(hauv.InputError) as e:
        P.derivative(x)
    assert e.value.field == field


def test_wrong_input_shapes():
    with pytest.raises(hauv.InputError) as e:
        P.derivative(X, np.zeros(5))
    assert e.value.field == "u" and "ideal" in str(e.value)
    with pytest.raises(hauv.InputError) as e:
        P.derivative(np.array([X, X]), np.zeros((3, 8)))
    assert e.value.field == "u"
    with pytest.raises(hauv.InputError):
        hauv.Plant(actuation="real").derivative(X, np.zeros(8))


def test_non_finite_numbers_name_their_place():
    x = X.copy()
    x[3] = math.nan
    with pytest.raises(hauv.InputError) as e:
        P.derivative(x)
    assert e.value.field == "x[3]"
    b = np.array([X, X])
    b[1, 7] = math.inf
    with pytest.raises(hauv.InputError) as e:
        P.derivative(b)
    assert e.value.field == "x[1, 7]"
    with pytest.raises(hauv.InputError) as e:
        hauv.model_terms(X, tau=[0, 0, math.nan, 0, 0, 0])
    assert e.value.field == "tau[2]"


def test_non_admissible_states():
    x = hauv.state(eta=[0, 0, -5, 0, 0, 0])  # out of the water
    with pytest.raises(hauv.StateError) as e:
        P.derivative(x)
    assert e.value.field == "eta[2]"
    with pytest.raises(hauv.StateError) as e:
        P.derivative(np.array([X, x]))
    assert e.value.field == "eta[2]" and "x[1]" in str(e.value)
    with pytest.raises(hauv.StateError) as e:
        hauv.model_terms(hauv.state(eps_b=-0.5))
    assert e.value.field == "eps_b"


def test_a_batch_names_its_first_bad_row_whatever_the_threads():
    # rows are checked in parallel; the error must still name the first bad one, the same on
    # every call (the later bad row is in another thread's share of the batch)
    batch = np.tile(X, (50_000, 1))
    batch[40_000] = hauv.state(eta=[0, 0, -5, 0, 0, 0])
    batch[1234] = hauv.state(eta=[0, 0, -7, 0, 0, 0])
    for _ in range(3):
        with pytest.raises(hauv.StateError) as e:
            P.derivative(batch)
        assert e.value.field == "eta[2]" and "x[1234]" in str(e.value)


def test_parameters():
    with pytest.raises(hauv.ParamError) as e:
        hauv.Params({"m_p": -1.0})
    assert e.value.field == "m_p"
    with pytest.raises(hauv.ParamError) as e:
        hauv.Params({"no_such_field": 1.0})
    assert e.value.field == "no_such_field"
    with pytest.raises(hauv.InputError) as e:
        hauv.Params({"D_l": [1, 2, math.nan, 4, 5, 6]})
    assert e.value.field == "D_l[2]"
    with pytest.raises(hauv.ParamError) as e:
        hauv.Params.from_file("/no/such/params.json")
    assert "/no/such/params.json" in str(e.value)
    p = hauv.Params({"m_p": 9.5})
    assert p.to_dict()["m_p"] == 9.5 and p != hauv.Params.folaga()
    assert hauv.Params.from_dict(p.to_dict()) == p


def test_missions():
    with pytest.raises(hauv.MissionError) as e:
        hauv.simulate({"name": "x", "bogus": 1})
    assert e.value.field == "bogus"
    with pytest.raises(hauv.InputError) as e:
        hauv.simulate({"name": "x", "phases": [{"v_max": math.nan}]})
    assert e.value.field == "phases[0].v_max"
    with pytest.raises(hauv.InputError) as e:
        hauv.simulate(builtin="nope")
    assert e.value.field == "builtin"
    with pytest.raises(hauv.InputError) as e:
        hauv.simulate(actuation="magic")
    assert e.value.field == "actuation"
    with pytest.raises(hauv.MissionError):
        hauv.simulate("/no/such/mission.json")


def test_other_arguments():
    for kw, field in (({"form": "mine"}, "form"), ({"actuation": "both"}, "actuation"),
                      ({"current": {"kind": "storm"}}, "current")):
        with pytest.raises(hauv.InputError) as e:
            hauv.Plant(**kw)
        assert e.value.field == field
    with pytest.raises(hauv.InputError) as e:
        P.sensitivity(X, ["M_A[7][0]"])
    assert e.value.field == "parameters[0]"
    with pytest.raises(hauv.InputError) as e:
        P.sensitivity(X, [])
    assert e.value.field == "parameters"
    s = P.sensitivity(X, ["D_l[0]", "M_A[2][2]"])
    assert s.shape == (20, 2) and np.all(np.isfinite(s))
    with pytest.raises(hauv.InputError) as e:
        hauv.verify(samples=0)
    assert e.value.field == "samples"
    with pytest.raises(hauv.InputError) as e:
        hauv.verify(samples=5, only=["Eq. 99"])
    assert e.value.field == "only[0]"
    with pytest.raises(hauv.InputError) as e:
        hauv.trim(speed=math.nan)
    assert e.value.field == "speed"
    with pytest.raises(hauv.InputError) as e:
        hauv.trim(depth=-3.0)
    assert e.value.field == "depth"
    with pytest.raises(hauv.InputError) as e:
        hauv.frames.world_ned_to_enu([1.0, 2.0])
    assert e.value.field == "v"
    a = {}
    a["self"] = [a]
    with pytest.raises(hauv.InputError):
        hauv.Params(a)  # a self-referencing document is refused, not recursed into


@settings(max_examples=300, deadline=None)
@given(st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=20, max_size=20),
       st.lists(st.floats(-1e12, 1e12), min_size=8, max_size=8))
def test_any_numbers_give_a_result_or_a_documented_error(x, u):
    try:
        dx = P.derivative(np.array(x), np.array(u))
    except (hauv.InputError, hauv.ModelError):
        return
    assert dx.shape == (20,) and np.all(np.isfinite(dx))


def test_progress_is_reported_and_ctrl_c_stops_a_run():
    seen = []
    r = hauv.simulate(progress=seen.append)
    assert r["failure"] is None and seen and all(0.0 <= f <= 1.0 for f in seen)
    assert seen == sorted(seen)

    def stop(f):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        hauv.simulate(progress=stop)


def test_a_signal_interrupts_a_simulation():
    import os
    import signal
    import threading
    import time

    timer = threading.Timer(0.15, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        for _ in range(50):  # each run ~0.35 s: the signal lands inside one
            hauv.simulate(builtin="sampling-real")
    timer.join()
    # it stops within a poll (0.1 s) of the signal, not at the end of a run
    assert time.monotonic() - t0 < 2.0


def test_progress_true_prints_and_clears_a_line(capsys):
    hauv.simulate(progress=True)
    err = capsys.readouterr().err
    assert "simulating" in err and err.endswith("\r")


def test_modes_at_a_trim_are_linearize_without_matrices():
    m = hauv.modes(speed=1.0)
    lin = hauv.linearize(speed=1.0)
    assert m["modes"] == lin["modes"] and m["controllable_rank"] == lin["controllable_rank"]
    # the finless hull's yaw divergence at 1 m/s (docs/python.md quotes it)
    yaw = [md for md in m["modes"] if md["dominant"] == ["psi"]]
    assert yaw and 0.8 < yaw[0]["re"] < 1.1


def test_a_signal_interrupts_verify_and_the_next_run_is_whole():
    import os
    import signal
    import threading

    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        hauv.verify(samples=200000)
    timer.join()
    # the stop flag is lowered again: a later call runs to the end
    assert len(hauv.verify(samples=5)["claims"]) == 69
