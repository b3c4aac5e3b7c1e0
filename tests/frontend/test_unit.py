"""The frontend's vitest suite (editor geometry and snapping, revision diff, i18n table), run from pytest so
`make test` covers it."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

FRONTEND = Path(__file__).resolve().parents[2] / "frontend"


def test_vitest_suite_passes() -> None:
    if not (FRONTEND / "node_modules").is_dir():
        pytest.fail("frontend/node_modules missing: run `make install` (npm ci) first")
    npm = shutil.which("npm")
    assert npm, "npm is needed for the frontend tests"
    result = subprocess.run([npm, "run", "test", "--", "--run"], cwd=FRONTEND, capture_output=True, text=True, timeout=300)
    output = result.stdout + result.stderr
    assert result.returncode == 0, output
    assert " passed" in output and " failed" not in output, output
