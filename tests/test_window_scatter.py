"""``python -m verification.window_scatter``: the means of successive windows of a record's nu_hot."""
import json

import numpy as np
import pytest

from verification.window_scatter import main, window_means


def _record(nu_of_t, t_from=40.0, t_to=80.0, every=0.05):
    t = np.round(np.arange(0.0, t_to + 1e-9, every), 10)
    cavity = {"hot": "left", "size": [1.0, 1.0], "k": 0.5, "volume_fraction": 0.8, "dtheta": 1.0,
              "average": {"from_t": t_from, "to_t": t_to}}
    scale = cavity["k"] * cavity["volume_fraction"] * cavity["dtheta"]
    return {"cavity": cavity, "history": {"t": list(t), "heat_left": list(nu_of_t(t) * scale)}}


def test_each_window_is_the_mean_of_its_own_samples():
    """nu = 4 + 0.1 per whole 5-unit window after t = 40 (a staircase): eight windows, each its own step
    (the sample at a window's start belongs to it; the one at t = 80 to the last)."""
    steps = lambda t: 4.0 + 0.1 * np.minimum(np.floor((t - 40.0) / 5.0 + 1e-9), 7)
    means, mean = window_means(_record(steps), 5.0)
    assert means.size == 8
    assert means == pytest.approx(4.0 + 0.1 * np.arange(8), abs=0.1 / 101 + 1e-12)
    assert mean == pytest.approx(np.mean(steps(np.round(np.arange(800, 1601) * 0.05, 10))))


def test_the_command_prints_the_scatter_of_the_window_means(tmp_path, capsys):
    rng = np.random.default_rng(3)
    noise = rng.standard_normal(1601)
    rec = _record(lambda t: 4.0 + 0.01 * noise[: t.size])
    path = tmp_path / "r.json"
    path.write_text(json.dumps({"record": rec}))
    assert main([str(path), "--window", "5"]) == 0
    out = capsys.readouterr().out
    assert "over 8 windows of 5" in out and "standard error of the mean" in out
    means, mean = window_means(rec, 5.0)
    sd = means.std(ddof=1) / mean
    assert f"standard deviation {sd:.2%}" in out


def test_a_missing_or_foreign_record_is_one_line_and_exit_2(tmp_path, capsys):
    from verification.probe_bias import main as probe_bias
    from verification.run_verdict import main as run_verdict
    (tmp_path / "x.json").write_text('{"record": {"status": "ok"}}')
    for call in (lambda: main([str(tmp_path / "none.json")]), lambda: main([str(tmp_path / "x.json")]),
                 lambda: run_verdict([str(tmp_path / "no-run")]),
                 lambda: probe_bias(["--reference", str(tmp_path / "none.json")])):
        assert call() == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "error:" in err and "Traceback" not in err
