"""Grid convergence of the FV reference against the published benchmarks (issue #3's must-show list).

The cases and tolerances are the FiPy cases of ``verification/suites/full.toml`` (the quick
ones are judged in every ``make test`` by ``test_smoke_suite.py``, from committed records).
Cold, the full study takes hours; results are cached in the run store and committed under
``verification/records/full``. Marked ``slow``; runs only with ``SPHV_SLOW=1``:

    SPHV_SLOW=1 python -m pytest -m slow tests/test_reference_study.py
"""
import os

import pytest

from verification.executor import LocalExecutor
from verification.reference_study import fv_suite
from verification.store import RunStore
from verification.verify import run_suite

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(os.environ.get("SPHV_SLOW") != "1", reason="slow: set SPHV_SLOW=1")]


def test_full_fv_study_gates_pass():
    suite = fv_suite("full")
    runs, gates = run_suite(suite, LocalExecutor(1), RunStore(), log=print)
    failed = [f"{g['name']}: {g['value']} needs {g['tolerance']} ({g['note']})" for g in gates if g["status"] != "pass"]
    assert not failed, "\n".join(failed)
