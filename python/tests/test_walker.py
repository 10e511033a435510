"""Tests of the Python module (CTest: python_module; PYTHONPATH=build/python).

Identities, not stored numbers: the PD law is linear in e and q-dot with the gains it
reports, the energy ledger of a simulated run closes, a suite's rows are those its
trials.jsonl holds, and bad input raises ValueError naming the value.
"""
import json
import os

import numpy as np
import pytest

import walker


def test_model_of_a_preset():
    m = walker.model("arachnid")
    assert m["name"] == "arachnid" and m["kind"] == "walker"
    assert len(m["joints"]) == 14
    assert abs(m["mass"] - 1.2) < 0.05
    assert "eq22" in walker.laws() and "pd" in walker.laws()


def test_simulate_returns_the_csv_columns_and_the_ledger_closes():
    run = walker.simulate("arachnid", "eq22", duration=0.3)
    c = run["columns"]
    assert run["finished"], run["stop_reason"]
    t = c["t"]
    assert isinstance(t, np.ndarray) and t[0] == 0 and abs(t[-1] - 0.3) < 1e-9
    assert len(t) == 31  # every 10 ms
    assert all(len(v) == len(t) for v in c.values())
    # KE + PE_g - W_act - W_c stays at its start: the ledger explains every joule.
    assert np.max(np.abs(c["energy_residual"])) < 1e-4
    assert np.all(c["trunk_z"] > 0.05)  # it stands


def test_pd_is_linear_in_the_error_and_the_rate():
    n = 14
    z = np.zeros(n)
    e1 = np.eye(n)[3]
    kp = walker.evaluate("pd", z, z, e1, z, mass=1.2, v_c=[0, 0, 0])["tau"][3]
    kd = -walker.evaluate("pd", z, e1, z, z, mass=1.2, v_c=[0, 0, 0])["tau"][3]
    assert kp > 0 and kd > 0
    rng = np.random.default_rng(7)
    q, qd, qdes = rng.normal(size=n), rng.normal(size=n), rng.normal(size=n)
    tau = walker.evaluate("pd", q, qd, qdes, z, mass=1.2, v_c=[0, 0, 0])["tau"]
    assert np.allclose(tau, kp * (qdes - q) - kd * qd, rtol=1e-12, atol=1e-12)


def test_verify_runs_a_suite_and_returns_its_rows(tmp_path):
    suite = tmp_path / "tiny.json"
    suite.write_text(json.dumps({
        "name": "py-tiny", "master_seed": 7, "morphology": "arachnid", "laws": ["eq22"],
        "run": {"duration": 0.05, "output_interval": 0.01, "integrator": "rk-merson",
                "accuracy": 1e-6, "mode": "sampled", "rate_hz": 4000, "pss": "regularized",
                "eps": 0.01, "pss_budget": 0, "law36_budget": 1.5, "max_steps": 2000000,
                "max_wall_seconds": 60},
        "families": [{"name": "stance", "trials": 2, "joint_range": 0.05, "tilt_deg": 3,
                      "base_speed": 0.1, "base_rate": 0.3, "joint_rate": 1.0, "lift": [0, 0]}],
        "tracking": {"amplitude": 0.05, "frequency": [0.5, 1.5]},
        "gas": {"e_tol": 0.02, "u_tol": 0.05},
        "expect": {"literal": [], "gas": []},
        "convergence": {"laws": [], "trials": 1, "duration": 0.05, "eps": [],
                        "eps_integrator": "cpodes", "eps_accuracy": 1e-8, "rates": [],
                        "rate_pss": "paper", "rate_integrator": "rk-merson",
                        "rate_accuracy": 1e-6}}))
    out = tmp_path / "out"
    status, rows = walker.verify(str(suite), str(out), threads=1)
    assert status == 0
    assert [r["law"] for r in rows] == ["eq22", "eq22"]
    assert sorted(r["trial"] for r in rows) == [0, 1]
    with open(out / "summary.json", encoding="utf-8") as f:
        assert json.load(f)["gating_passed"] is True


def test_bad_input_raises_naming_the_value():
    with pytest.raises(ValueError, match="nonexistent"):
        walker.model("nonexistent")
    with pytest.raises(ValueError, match="duration"):
        walker.simulate("arachnid", "pd", duration=-1)
    with pytest.raises(ValueError, match="nolaw"):
        walker.simulate("arachnid", "nolaw", duration=0.1)
    with pytest.raises(ValueError, match="14 entries"):
        walker.evaluate("pd", np.zeros(14), np.zeros(3), np.zeros(14), np.zeros(14), 1.2,
                        [0, 0, 0])
