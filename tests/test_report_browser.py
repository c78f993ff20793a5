"""The report as a person sees it: headless Chromium loads index.html, every figure decodes,
the gate table lists every gate of summary.json, and a screenshot is kept beside the report.

Skipped, with the reason, where no Chromium is installed (``make test`` installs Debian's
``chromium`` in CI when it can, see the Makefile's ``browser`` target).
"""
import json
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from verification.executor import LocalExecutor
from verification.report import write_report
from verification.store import RunStore
from verification.suite_file import load_suite
from verification.verify import run_suite

from .test_harness import _tiny

BROWSER = next((shutil.which(b) for b in ("chromium", "chromium-browser", "google-chrome") if shutil.which(b)), None)


def _chromium(*args, timeout=90):
    return subprocess.run([BROWSER, "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                           "--virtual-time-budget=5000", *args], capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("report")
    suite = load_suite(str(_tiny(tmp)))
    runs, gates = run_suite(suite, LocalExecutor(1), RunStore(tmp / "store"), log=lambda s: None)
    out = tmp / "out"
    write_report(out, suite, runs, gates, elapsed_s=0.0)
    return out


def test_report_files_and_embedded_figures(report):
    html = (report / "index.html").read_text()
    summary = json.loads((report / "summary.json").read_text())
    assert "<img" in html and 'src="http' not in html           # self-contained
    assert len(re.findall(r'src="data:image/png;base64,', html)) >= 2
    for g in summary["gates"]:
        assert f'data-gate="{g["name"]}"' in html
        assert g["reason"] and g["reference_source"]
        assert all(r["scene_hash"] and "level" in r for r in g["runs"])
    for name in ("report.md", "gates.csv", "runs.csv", "studies.csv", "cost.csv"):
        assert (report / name).stat().st_size > 0


@pytest.mark.skipif(BROWSER is None, reason="no chromium on PATH (Debian: apt-get install chromium)")
def test_headless_chromium_sees_every_figure_and_gate(report):
    url = (report / "index.html").resolve().as_uri()
    dom = _chromium("--dump-dom", url)
    assert dom.returncode == 0, dom.stderr[-2000:]
    body = re.search(r"<body([^>]*)>", dom.stdout).group(1)
    n_fig = int(re.search(r'data-figures="(\d+)"', body).group(1))
    decoded = int(re.search(r'data-figures-decoded="(\d+)"', body).group(1))
    assert n_fig >= 2 and decoded == n_fig
    summary = json.loads((report / "summary.json").read_text())
    shown = re.findall(r'<tr class="(?:pass|fail|pending)" data-gate="([^"]+)"', dom.stdout)
    assert shown == [g["name"] for g in summary["gates"]]
    shot = report / "screenshot.png"
    proc = _chromium(f"--screenshot={shot}", "--window-size=1280,2400", url)
    assert proc.returncode == 0 and shot.exists() and shot.stat().st_size > 10_000, proc.stderr[-2000:]
    assert Path(shot).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
