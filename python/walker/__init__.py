"""The Metamorphic Walker's controllers on Simbody, and their verification.

    import walker
    walker.model("arachnid")                      # name, kind, mass, joints, bodies
    run = walker.simulate("arachnid", "eq22", duration=1.0)
    run["columns"]["trunk_z"]                     # numpy arrays, the CSV's columns
    status, rows = walker.verify("ci", "out", laws=["eq22"], trials=1)
    walker.evaluate("pd", q, qdot, q_des, qdot_des, mass=1.2, v_c=[0, 0, 0])["tau"]
"""
import json
import os

from ._walker import InputError, ModelError, evaluate, laws, model, simulate, _verify

__all__ = ["InputError", "ModelError", "evaluate", "laws", "model", "simulate", "verify"]


def verify(suite="ci", out="verify-out", laws=(), trials=None, morphology="", threads=2,
           convergence=True):
    """Runs a suite as `walker verify` does (jobs on threads of this process); returns
    (status, rows): the exit status `walker verify` would give (0: every gating check
    passed) and the rows of OUT/trials.jsonl as dicts."""
    status = _verify(suite, out, list(laws), -1 if trials is None else int(trials), morphology,
                     int(threads), bool(convergence))
    rows = []
    path = os.path.join(out, "trials.jsonl")
    if os.path.exists(path):
        with open(path, encoding="utf-8") as f:
            rows = [json.loads(line) for line in f if line.strip()]
    return status, rows
