"""No import cycle between safespeed's packages and modules (pyproject.toml, [tool.importlinter]); the
layers themselves are an allow-list in test_layers.py."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[2]


def lint_imports(cwd: Path = REPO_ROOT, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(Path(sys.executable).with_name("lint-imports")), "--no-cache"], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=300)


def test_the_import_contracts_are_kept() -> None:
    result = lint_imports()
    assert result.returncode == 0, result.stdout + result.stderr
    assert "1 kept, 0 broken" in result.stdout, result.stdout


def test_a_cycle_between_domains_breaks_the_contract(tmp_path: Path) -> None:
    """The check can fail: the same contract over a copy of the package with one import put back the
    way it used to go (vessels importing voyages, which imports vessels)."""
    package = tmp_path / "safespeed"
    subprocess.run(["cp", "-r", str(REPO_ROOT / "backend" / "safespeed"), str(package)], check=True)
    service = package / "vessels" / "service.py"
    service.write_text(service.read_text() + "\nfrom ..voyages import service as _voyages  # noqa\n")
    (tmp_path / "pyproject.toml").write_text((REPO_ROOT / "pyproject.toml").read_text())
    result = lint_imports(cwd=tmp_path, env={**os.environ, "PYTHONPATH": str(tmp_path)})
    assert result.returncode != 0, result.stdout
    assert "0 kept, 1 broken" in result.stdout, result.stdout
    assert "- .vessels -> .voyages" in result.stdout, result.stdout
