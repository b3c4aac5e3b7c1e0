from __future__ import annotations

import datetime as dt
import uuid
from typing import Any

from pydantic import BaseModel

from ..api_types import RequestModel


class DownSummaryOut(BaseModel):
    mean_g: float | None
    significant_g: float | None
    tenth_g: float | None
    max_g: float | None
    max_1000_g: float | None
    max_1000_interval_g: list[float] | None
    """95 % interval of the Rayleigh-fitted 1/1000 value"""


class UpSummaryOut(BaseModel):
    significant_g: float | None
    max_g: float | None


class BeyondOneGOut(BaseModel):
    count: int
    per_minute: float


class PredictedOut(BaseModel):
    down_significant_g: float
    down_max_1000_g: float
    flags: list[str]


class RatioOut(BaseModel):
    max_1000: float
    max_1000_interval: list[float]


class LegOut(BaseModel):
    index: int
    start_s: float
    end_s: float
    speed_kn: float | None
    encounters: int
    encounter_period_s: float | None
    down: DownSummaryOut
    up: UpSummaryOut
    beyond_1g: BeyondOneGOut
    lift_offs: int
    max_impact_velocity_mps: float | None
    predicted: PredictedOut | None
    measured_over_predicted: RatioOut | None


class RecordingOut(BaseModel):
    id: uuid.UUID
    vessel_id: uuid.UUID
    revision_number: int
    filename: str
    size_bytes: int
    sha256: str
    format: str
    sample_rate_hz: float
    duration_s: float
    seat_row: str | None
    ss: float
    speed_kn: float | None
    hs_m: float | None
    t1_s: float | None
    heading_deg: float | None
    encounters: int
    beyond_1g_count: int
    legs: list[LegOut]
    submission_ids: list[uuid.UUID]
    created_at: dt.datetime
    created_by: str


class RecordingDetailOut(RecordingOut):
    results: dict[str, Any]
    """The whole analysis: recording (format, units, rate, time base), filters, per leg the statistics
    down/up, beyond_1g, seat_impact, prediction, histogram_down and verdict; series for drawing."""


class EvidenceLegOut(LegOut):
    recording_id: uuid.UUID
    filename: str
    hs_m: float | None


class EvidenceStationOut(BaseModel):
    ss: float
    seat_rows: list[str]
    encounters: int
    beyond_1g_count: int
    beyond_1g_per_minute: float | None
    ratio_max_1000_max: float | None
    ratio_max_1000_mean: float | None
    legs_above_prediction: int
    """legs whose measured 1/1000 value is above the prediction even at the low end of its interval"""
    legs: list[EvidenceLegOut]


class EvidenceSummaryOut(BaseModel):
    vessel_id: uuid.UUID
    recordings: int
    legs: int
    stations: list[EvidenceStationOut]


class AttachIn(RequestModel):
    recording_id: uuid.UUID
