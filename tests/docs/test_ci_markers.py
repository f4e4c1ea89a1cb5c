"""A test that needs float-sim (``@pytest.mark.sim``) or another artefact of `make build`
(``@pytest.mark.built``) is skipped on a developer's machine where it is not built, and fails when the
``CI`` environment variable is set: a CI run that forgot `make build` cannot pass without them."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
# A test marked `sim`; the runs below point FLOAT_SIM at a path that does not exist.
SIM_TEST = "tests/docs/test_readme.py::test_the_command_table_matches_the_firmware_table"


def _pytest(*args: str, ci: bool, tmp_path: Path) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k != "CI"}
    env["FLOAT_SIM"] = str(tmp_path / "no-float-sim")
    if ci:
        env["CI"] = "true"
    cmd = [sys.executable, "-m", "pytest", "-q", "-rsE", "-p", "no:cacheprovider", *args]
    return subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("ci", [False, True])
def test_a_missing_float_sim_skips_locally_and_fails_under_ci(ci: bool, tmp_path: Path) -> None:
    run = _pytest(SIM_TEST, ci=ci, tmp_path=tmp_path)
    if ci:
        assert run.returncode == 1, run.stdout
        assert "no-float-sim not built, and CI is set" in run.stdout
    else:
        assert run.returncode == 0, run.stdout
        assert "1 skipped" in run.stdout and "no-float-sim not built: run `make build`" in run.stdout
