"""``make test``'s accuracy gates: the smoke suite (the quick suite at its coarsest levels).

The SPH analytic cases are recomputed (a fresh store); the FiPy quick study comes from the
committed records in ``verification/records/smoke`` and is recomputed only when the
reference's code digest has changed (about 2 minutes). Every gate must pass: a
regression past a tolerance fails the build, naming the gate.
"""
from verification.executor import LocalExecutor
from verification.store import RunStore
from verification.suite_file import load_suite
from verification.verify import run_suite


def test_smoke_suite_gates_pass(tmp_path):
    suite = load_suite("smoke")
    runs, gates = run_suite(suite, LocalExecutor(1), RunStore(tmp_path / "store"), log=print)
    assert {r.source for r in runs if r.solver == "sph"} == {"computed"}
    failed = [f"{g['name']}: value {g['value']}, needs {g['tolerance']} ({g['note']})"
              for g in gates if g["status"] != "pass"]
    assert not failed, "\n".join(failed)
    assert len(gates) >= 15
