from __future__ import annotations

import datetime as dt
import uuid
from typing import Annotated

from pydantic import BaseModel, Field, field_validator

from ..api_types import FiniteFloat, RequestModel


class BandPeriod(RequestModel):
    band_m: Annotated[FiniteFloat, Field(gt=0, le=20, description="band upper edge [m]")]
    t1_s: Annotated[FiniteFloat, Field(gt=0, le=30, description="typical mean wave period [s]")]


class RouteIn(RequestModel):
    name: Annotated[str, Field(min_length=1, max_length=200)]
    length_km: Annotated[FiniteFloat, Field(gt=0, le=2000)]
    band_periods: Annotated[list[BandPeriod], Field(max_length=20)] = []

    @field_validator("band_periods")
    @classmethod
    def _one_period_per_band(cls, value: list[BandPeriod]) -> list[BandPeriod]:
        bands = [p.band_m for p in value]
        if len(set(bands)) != len(bands):
            raise ValueError("one period per band")
        return sorted(value, key=lambda p: p.band_m)


class BandPeriodOut(BaseModel):
    band_m: float
    t1_s: float


class RouteOut(BaseModel):
    id: uuid.UUID
    vessel_id: uuid.UUID
    name: str
    length_km: float
    band_periods: list[BandPeriodOut]
    created_at: dt.datetime
