from __future__ import annotations

from functools import lru_cache
from typing import Any

from fastapi import APIRouter

from ..routing import AuthorisedFirstRoute
from .compare import validation_report
from .schemas import ValidationReportOut

router = APIRouter(tags=["validation"], route_class=AuthorisedFirstRoute)


@lru_cache(maxsize=1)
def _report() -> dict[str, Any]:
    return validation_report()


@router.get("/validation", response_model=ValidationReportOut)
def validation() -> dict[str, Any]:
    """Public: every published number against what this engine computes, with the errata. No login:
    it holds no operator's data, and anyone relying on a chart should be able to check the engine."""
    return _report()
