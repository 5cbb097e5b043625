"""The package against the command line: the same numbers, bit for bit (two front ends over
the same library; the comparison catches a wrong field, order, unit or default in either)."""

from __future__ import annotations

import csv
import json
import subprocess

import numpy as np
import pytest

import hauv
from conftest import random_state

def run_cli(hauv_bin: str, *args: str) -> str:
    """`hauv ARGS…`'s stdout; a non-zero exit fails the test."""
    return subprocess.run([hauv_bin, *args], capture_output=True, text=True, check=True).stdout


TERMS = ["m", "r_g", "M_RB", "C_RB", "T", "M_A", "C_A", "D", "g", "J", "M", "tau", "nu_dot"]


@pytest.mark.parametrize("form", ["corrected", "printed"])
def test_model_terms_equal_hauv_model(hauv_bin, tmp_path, form):
    rng = np.random.default_rng(7 if form == "corrected" else 8)
    for k in range(12):
        x = random_state(rng)
        tau = rng.uniform(-10, 10, 6)
        parts = hauv.unpack(x)
        doc = {name: parts[name].tolist() for name in ("eta", "nu", "eps_p", "eps_p_dot")}
        doc["eps_b"] = float(parts["eps_b"][0])
        doc["eps_b_dot"] = float(parts["eps_b_dot"][0])
        doc["tau"] = tau.tolist()
        f = tmp_path / f"state{k}.json"
        f.write_text(json.dumps(doc))
        out = run_cli(hauv_bin, "model", "--state", str(f), "--form", form)
        cli = json.loads(out)
        py = hauv.model_terms(x, form=form, tau=tau)
        assert py["form"] == cli["form"] == form
        for name in TERMS:
            assert np.array_equal(np.asarray(py[name]), np.asarray(cli[name], float)), (k, name)
        assert hauv.Params.from_dict(cli["params"]) == hauv.Params.folaga()


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    cols = {h: np.array([float(r[i]) for r in body]) for i, h in enumerate(header)}
    return header, cols


@pytest.mark.parametrize("builtin", ["sampling", "sampling-real", "sampling-pitched"])
def test_simulate_equals_hauv_simulate(hauv_bin, tmp_path, builtin):
    out = tmp_path / "run"
    run_cli(hauv_bin, "simulate", "--builtin", builtin, "--no-compare", "--out", str(out))
    header, cols = read_csv(out / "timeseries.csv")
    r = hauv.simulate(builtin=builtin)
    assert list(r["timeseries"]) == header
    for h in header:
        # the CSV holds each number's shortest round-trip text, so float() gives it back
        # exactly: equality here is bit equality
        assert np.array_equal(r["timeseries"][h], cols[h]), h
    run = json.loads((out / "run.json").read_text())
    assert r["metrics"] == run["metrics"]
    assert r["failure"] is None and r["actuation"] == run["actuation"]


def test_trim_and_linearize_equal_the_cli(hauv_bin, tmp_path):
    f = tmp_path / "trim.json"
    run_cli(hauv_bin, "trim", "--speed", "1.2", "--turn-rate-deg", "2", "--json", str(f))
    cli = json.loads(f.read_text())
    py = hauv.trim(speed=1.2, turn_rate_deg=2.0)
    for k, v in cli.items():
        assert py[k] == v, k
    assert np.array_equal(py["input"], [i["value"] for i in cli["inputs"]])
    assert np.array_equal(py["state"][:6], cli["eta"])
    g = tmp_path / "lin.json"
    run_cli(hauv_bin, "linearize", "--glide", "--flight-path-deg", "-45", "--json", str(g))
    cli = json.loads(g.read_text())
    py = hauv.linearize(glide=True, flight_path_deg=-45.0)
    assert np.array_equal(py["A"], np.array(cli["A"])) and np.array_equal(py["B"], np.array(cli["B"]))
    assert py["controllable_rank"] == cli["controllable_rank"]
    assert py["states"] == cli["states"] and py["inputs"] == cli["inputs"]
    pm = [{k: v for k, v in m.items() if v is not None} for m in py["modes"]]
    assert pm == cli["modes"]


def test_verify_equals_hauv_verify(hauv_bin, tmp_path):
    f = tmp_path / "v.json"
    run_cli(hauv_bin, "verify", "--samples", "40", "--seed", "3", "--json", str(f))
    cli = json.loads(f.read_text())
    py = hauv.verify(samples=40, seed=3)
    assert py["claims"] == cli and len(cli) == 69
    # the table prints one line per claim, with its id
    assert all(c["id"] in py["table"] for c in cli)
