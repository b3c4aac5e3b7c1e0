"""The mainstream client generators the suite checks the OpenAPI document with."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
GENERATORS = ROOT / ".venv-generators" / "bin"
GENERATORS_PYTHON = GENERATORS / "python"
OPENAPI_TYPESCRIPT = ROOT / "frontend" / "node_modules" / ".bin" / "openapi-typescript"


def write_document(path: Path) -> Path:
    sys.path.insert(0, str(ROOT / "scripts"))
    from api_types import openapi_document

    path.write_text(json.dumps(openapi_document()), encoding="utf-8")
    return path


def generate_python_client(document: Path, out: Path) -> subprocess.CompletedProcess[str]:
    """openapi-python-client with docs/clients.md's configuration; the package lands in out/."""
    # Its post-generation hook formats the package with ruff, which its own venv holds.
    env = {**os.environ, "PATH": f"{GENERATORS}{os.pathsep}{os.environ['PATH']}"}
    return subprocess.run(
        [str(GENERATORS / "openapi-python-client"), "generate", "--path", str(document), "--output-path", str(out),
         "--config", str(ROOT / "scripts" / "openapi-python-client.yaml"), "--overwrite"],
        env=env, capture_output=True, text=True, timeout=300,
    )
