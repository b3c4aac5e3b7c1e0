"""The engine's identity (rule R7): the package version plus a short hash of the method package's source
files, its coefficient tables included (they are source, coefficients.py). Any change to what the
engine computes changes ENGINE_VERSION, so stored charts of an older engine are known to be older and
`safespeed reissue-charts` issues them anew. Computed once at import; the same bytes give the same hash
on every machine (files in name order, line endings normalised)."""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Final

from . import __version__

METHOD_DIR: Final = Path(__file__).with_name("method")
HASH_CHARS: Final = 12


def method_source_hash(directory: Path = METHOD_DIR) -> str:
    digest = hashlib.sha256()
    for path in sorted(directory.glob("*.py")):
        digest.update(path.name.encode() + b"\0")
        digest.update(path.read_bytes().replace(b"\r\n", b"\n") + b"\0")
    return digest.hexdigest()[:HASH_CHARS]


METHOD_SOURCE_HASH: Final = method_source_hash()
ENGINE_VERSION: Final = f"{__version__}+{METHOD_SOURCE_HASH}"
