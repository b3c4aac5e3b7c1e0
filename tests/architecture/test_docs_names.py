"""The docs name the code as it is: every `module.name` of safespeed and every `path.py` that README.md and
docs/*.md write in backticks exists (issue 27: docs/contract.md pointed at a function deleted long before)."""

from __future__ import annotations

import importlib
import pkgutil
import re
from pathlib import Path

import safespeed

REPO_ROOT = Path(__file__).resolve().parents[2]
DOCS = [REPO_ROOT / "README.md", *sorted((REPO_ROOT / "docs").glob("*.md"))]
# A dotted name in backticks, maybe called: `recordings.worker.LIMITS`, `safespeed.vessels.charts.f(db, …)`.
DOTTED = re.compile(r"`([A-Za-z_]\w*(?:\.[A-Za-z_]\w*)+)(?:\([^`]*\))?`")
PY_PATH = re.compile(r"`([\w./-]+\.py)`")
# Words of the API that look like module names: URLs' last parts and event types.
NOT_CODE = {"chart.pdf", "briefing.pdf", "departures.pdf", "chart.reissued", "chart.html"}


def _modules() -> list[str]:
    return ["safespeed", *(m.name for m in pkgutil.walk_packages(safespeed.__path__, "safespeed."))]


def _resolves(reference: str, modules: list[str]) -> bool | None:
    """True or False for a name that starts with one of safespeed's modules (written whole or by its
    last parts); None for any other dotted word."""
    parts = reference.split(".")
    for i in range(len(parts), 0, -1):
        prefix = ".".join(parts[:i])
        candidates = [m for m in modules if m == prefix or m.endswith("." + prefix)]
        if not candidates:
            continue
        for candidate in candidates:
            found: object = importlib.import_module(candidate)
            try:
                for attribute in parts[i:]:
                    found = getattr(found, attribute)
            except AttributeError:
                continue
            return True
        return False
    return None


def _path_exists(path: str) -> bool:
    if (REPO_ROOT / path).exists() or (REPO_ROOT / "backend" / path).exists():
        return True
    if (REPO_ROOT / "backend" / "safespeed" / path).exists():
        return True
    # A bare file name, as docs/method.md names the method's modules: somewhere in the code.
    return "/" not in path and any((REPO_ROOT / top).rglob(path) for top in ("backend", "scripts", "tests"))


def stale_names(texts: dict[str, str]) -> list[str]:
    modules = _modules()
    stale = []
    for name, text in texts.items():
        for reference in sorted(set(DOTTED.findall(text)) - NOT_CODE):
            if reference.endswith(".py"):
                continue
            if _resolves(reference, modules) is False:
                stale.append(f"{name}: `{reference}`")
        stale += [f"{name}: `{p}`" for p in sorted(set(PY_PATH.findall(text))) if not _path_exists(p)]
    return stale


def test_every_name_and_path_the_docs_give_exists() -> None:
    assert stale_names({doc.name: doc.read_text() for doc in DOCS}) == []


def test_a_deleted_name_or_file_is_found() -> None:
    """The check can fail: a function, a module and a file that do not exist, beside three that do."""
    text = (
        "`safespeed.vessels.charts.chart_view(db, principal, vessel_id)`, `recordings.worker.LIMITS`, "
        "`processes.Gone`, `vessels/charts.py`, `forward.py`, `vessels/gone.py`"
    )
    assert stale_names({"doc": text}) == [
        "doc: `processes.Gone`",
        "doc: `safespeed.vessels.charts.chart_view`",
        "doc: `vessels/gone.py`",
    ]
