"""The OpenAPI document tells the truth: schemathesis, `--checks all`, a short seeded run against a real
`float-station serve` on a free port with its embedded float-sim at speed (bench/api_check.py; the
long run with 25 examples per operation is `make bench-api`). Every operation is tried, drills and
GO included; the 409 / 503 / 504 they cause must be in the document, and every body must fit it.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))

from api_check import SCHEMATHESIS, run  # noqa: E402

EXAMPLES = 3
SEED = 2026
MAX_TIME_S = 150.0


@pytest.mark.sim
@pytest.mark.long_pole(160)
@pytest.mark.timeout(900)
def test_a_short_schemathesis_run_finds_no_failure(tmp_path: Path) -> None:
    assert SCHEMATHESIS.is_file(), "schemathesis is a dev dependency: make venv"
    result = run(EXAMPLES, SEED, MAX_TIME_S, 20.0, tmp_path)
    assert result["operations"] and result["operations"] >= 50, result["output_tail"][-3000:]
    assert result["failures"] == 0, (
        json.dumps(result["failures_by_check"], indent=1) + "\n" + result["output_tail"][-8000:]
    )
    assert result["exit_code"] == 0, result["output_tail"][-3000:]
