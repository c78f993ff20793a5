"""The experiments under experiments/ stay rerunnable: each has its note and a suite the harness
loads, and each patch still applies to the commit it names (checked against that commit's tree
in a scratch index, so no worktree is made)."""
from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

from verification.suite_file import load_suite

ROOT = Path(__file__).resolve().parents[1]
EXPERIMENTS = sorted(p for p in (ROOT / "experiments").iterdir() if p.is_dir())


def test_there_are_experiments():
    assert EXPERIMENTS, "experiments/ holds no experiment folder"


@pytest.mark.parametrize("folder", EXPERIMENTS, ids=lambda p: p.name)
def test_experiment_is_complete(folder):
    assert (folder / "README.md").is_file(), f"{folder.name}: no README.md"
    suite = load_suite(str(folder / "suite.toml"))
    assert suite.cases, f"{folder.name}: the suite lists no case"
    if (folder / "patch.diff").exists():
        assert (folder / "base").is_file(), f"{folder.name}: a patch without the commit it applies to"


PATCHED = [p for p in EXPERIMENTS if (p / "patch.diff").exists()]


@pytest.mark.skipif(shutil.which("git") is None or not (ROOT / ".git").exists(),
                    reason="needs git and this repository's history")
@pytest.mark.parametrize("folder", PATCHED, ids=lambda p: p.name)
def test_patch_applies_to_its_base(folder, tmp_path):
    base = (folder / "base").read_text().strip()
    env = {**os.environ, "GIT_INDEX_FILE": str(tmp_path / "index")}
    known = subprocess.run(["git", "-C", str(ROOT), "cat-file", "-e", f"{base}^{{commit}}"], env=env)
    if known.returncode != 0:
        pytest.skip(f"commit {base} is not in this clone's history (a shallow clone)")
    subprocess.run(["git", "-C", str(ROOT), "read-tree", base], env=env, check=True)
    done = subprocess.run(["git", "-C", str(ROOT), "apply", "--cached", "--check", str(folder / "patch.diff")],
                          env=env, capture_output=True, text=True)
    assert done.returncode == 0, f"{folder.name}: patch.diff does not apply to {base}: {done.stderr.strip()}"
