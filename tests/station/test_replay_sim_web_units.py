"""The dashboard's pure replay, simulator and truth-overlay modules under `node --test` (web/test/),
so `make test` runs them with the rest."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

WEB = Path(__file__).resolve().parents[2] / "web"
FILES = sorted(
    str(p.relative_to(WEB))
    for pattern in ("replay*.test.js", "simulator*.test.js")
    for p in (WEB / "test").glob(pattern)
)


@pytest.mark.skipif(shutil.which("node") is None, reason="node is not installed")
def test_pure_modules_pass_their_node_tests() -> None:
    assert FILES, "no web/test/replay*.test.js or simulator*.test.js found"
    r = subprocess.run(["node", "--test", *FILES], cwd=WEB, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout[-4000:] + r.stderr[-2000:]
    assert "# fail 0" in r.stdout
