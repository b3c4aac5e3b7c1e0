"""The browser app's API types are the OpenAPI document's: the committed frontend/src/api.gen.ts is
exactly what openapi-typescript (pinned in frontend/package.json) makes of the document the app
serves today. A schema changed without `make api-types` fails here, and so in CI."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_the_committed_api_types_are_generated_from_the_current_openapi_document() -> None:
    result = subprocess.run([sys.executable, str(ROOT / "scripts" / "api_types.py"), "--check"], cwd=ROOT,
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout[-6000:] + result.stderr[-3000:]


def test_the_app_takes_its_api_shapes_from_the_generated_types() -> None:
    types = (ROOT / "frontend" / "src" / "types.ts").read_text()
    assert 'from "./api.gen"' in types
    assert "interface " not in types, "types.ts names the generated types; it declares no shapes of its own"
