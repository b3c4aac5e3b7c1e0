"""Request and response shapes of docs/contract.md. Upper bounds here are sanity limits on what a
small craft can be (not the method's envelope, which is flagged, not refused)."""

from __future__ import annotations

import datetime as dt
import uuid
from typing import Annotated, Literal

from pydantic import BaseModel, Field, StrictBool

from ..api_types import FiniteFloat, RequestModel, WholeNumber
from ..method.domain import DEADRISE_DOMAIN_DEG

LppM = Annotated[FiniteFloat, Field(gt=0, le=500)]
BeamM = Annotated[FiniteFloat, Field(gt=0, le=100)]
# The method's domain (R5): outside it the deadrise correction gives a negative G for some sea and speed
# of the envelope. It contains the envelope 10–30° (flagged, not refused) and any real planing hull.
DeadriseDeg = Annotated[FiniteFloat, Field(ge=DEADRISE_DOMAIN_DEG[0], le=DEADRISE_DOMAIN_DEG[1])]
SpeedKn = Annotated[FiniteFloat, Field(gt=0, le=100)]
MinSpeedKn = Annotated[FiniteFloat, Field(ge=0, le=100)]
Station = Annotated[FiniteFloat, Field(ge=0, le=10)]
WaveHeightM = Annotated[FiniteFloat, Field(gt=0, le=20)]
PeriodS = Annotated[FiniteFloat, Field(gt=0, le=60)]
Label = Annotated[str, Field(max_length=40)]
MAX_SEAT_ROWS = 100


class ChartQuery(BaseModel):
    """The optional query of GET /vessels/{id}/chart (query strings are text: numbers and booleans are parsed)."""

    revision: Annotated[int | None, Field(ge=1, le=1_000_000)] = None
    mode: Literal["exact", "jci2014"] | None = None
    criterion: Literal["downward", "upward", "hsc"] | None = None
    threshold_g: Annotated[float | None, Field(gt=0, le=20, allow_inf_nan=False)] = None
    route_length_km: Annotated[float | None, Field(gt=0, le=2000, allow_inf_nan=False)] = None
    bands: Annotated[str | None, Field(max_length=200, description="comma-separated band upper edges [m]")] = None
    min_speed: Annotated[float | None, Field(ge=0, le=100, allow_inf_nan=False)] = None
    mitigation: bool | None = None
    seat_impact: bool | None = None
    route: Annotated[uuid.UUID | None, Field(description="a route of this vessel: voyage exposure over its encounters")] = None
MAX_BANDS = 12


class Particulars(RequestModel):
    lpp_m: LppM
    beam_m: BeamM
    deadrise_deg: DeadriseDeg
    service_speed_kn: SpeedKn
    min_speed_kn: MinSpeedKn = 5.0
    lcg_ss: Station | None = None


class ParticularsPatch(RequestModel):
    lpp_m: LppM | None = None
    beam_m: BeamM | None = None
    deadrise_deg: DeadriseDeg | None = None
    service_speed_kn: SpeedKn | None = None
    min_speed_kn: MinSpeedKn | None = None
    lcg_ss: Station | None = None


class Position(RequestModel):
    ref: Literal["ss", "from_fp_m", "from_ap_m"] = "ss"
    value: Annotated[FiniteFloat, Field(ge=-500, le=500)]


class SeatRowIn(RequestModel):
    label: Label = ""
    seats: Annotated[WholeNumber, Field(ge=1, le=500)] = 1
    position: Position


class VesselCreate(RequestModel):
    name: Annotated[str, Field(min_length=1, max_length=200)]
    registration_number: Annotated[str, Field(max_length=40)] | None = None
    gross_tonnage: Annotated[FiniteFloat, Field(ge=0, le=100_000)] | None = None
    hull_type_note: Annotated[str, Field(max_length=500)] | None = None
    particulars: Particulars
    seat_rows: Annotated[list[SeatRowIn], Field(min_length=1, max_length=MAX_SEAT_ROWS)]


class VesselPatch(RequestModel):
    name: Annotated[str, Field(min_length=1, max_length=200)] | None = None
    registration_number: Annotated[str, Field(max_length=40)] | None = None
    gross_tonnage: Annotated[FiniteFloat, Field(ge=0, le=100_000)] | None = None
    hull_type_note: Annotated[str, Field(max_length=500)] | None = None
    particulars: ParticularsPatch | None = None
    seat_rows: Annotated[list[SeatRowIn], Field(min_length=1, max_length=MAX_SEAT_ROWS)] | None = None


class CriterionIn(RequestModel):
    kind: Literal["downward", "upward", "hsc"] = "downward"
    threshold_g: Annotated[FiniteFloat, Field(gt=0, le=20)] | None = None
    route_length_km: Annotated[FiniteFloat, Field(gt=0, le=2000)] | None = None
    """Downward only: the expected maximum over the waves met on a route this long, not the 1/1000."""


class ChartOptions(RequestModel):
    mode: Literal["exact", "jci2014"] = "exact"
    criterion: CriterionIn = Field(default_factory=CriterionIn)  # a factory: a model default is deep-copied per request
    bands_m: Annotated[list[WaveHeightM], Field(min_length=1, max_length=MAX_BANDS)] = [0.5, 1.0, 1.5, 2.0]
    min_speed_kn: MinSpeedKn | None = None
    """None: the vessel's minimum speed."""
    mitigation: StrictBool = True
    over_top_band: Literal["suspend", "min_speed"] = "suspend"
    seat_impact: StrictBool = True
    """Per cell, the lift-off and impact of a passenger at service speed (a regular-wave estimate)."""


class EstimateChartRequest(RequestModel):
    particulars: Particulars
    seat_rows: Annotated[list[SeatRowIn], Field(min_length=1, max_length=MAX_SEAT_ROWS)]
    options: ChartOptions = Field(default_factory=ChartOptions)


class HullParticulars(RequestModel):
    """The acceleration needs the hull only; the rest of a vessel's particulars may come along."""

    lpp_m: LppM
    beam_m: BeamM
    deadrise_deg: DeadriseDeg
    service_speed_kn: SpeedKn | None = None
    min_speed_kn: MinSpeedKn | None = None
    lcg_ss: Station | None = None


class EstimateAccelerationRequest(RequestModel):
    particulars: HullParticulars
    ss: Station | Annotated[list[Station], Field(min_length=1, max_length=200)]
    speed_kn: Annotated[FiniteFloat, Field(ge=0, le=100)]
    hs_m: WaveHeightM
    t1_s: PeriodS | None = None
    mitigation: StrictBool = True


class EstimateLimitSpeedRequest(RequestModel):
    particulars: Particulars
    ss: Annotated[list[Station], Field(min_length=1, max_length=100)]
    hs_m: Annotated[list[WaveHeightM], Field(min_length=1, max_length=50)]
    t1_s: PeriodS | None = None
    mode: Literal["exact", "jci2014"] = "exact"
    criterion: CriterionIn = Field(default_factory=CriterionIn)  # a factory: a model default is deep-copied per request
    mitigation: StrictBool = True


class PositionOut(BaseModel):
    ref: str
    value: float


class SeatRowOut(BaseModel):
    label: str
    seats: int
    position: PositionOut
    ss: float


class ParticularsOut(BaseModel):
    lpp_m: float
    beam_m: float
    deadrise_deg: float
    service_speed_kn: float
    min_speed_kn: float
    lcg_ss: float | None


class RevisionOut(BaseModel):
    number: int
    name: str
    registration_number: str | None
    gross_tonnage: float | None
    hull_type_note: str | None
    particulars: ParticularsOut
    seat_rows: list[SeatRowOut]
    locked: bool
    created_at: dt.datetime
    created_by: str


class ApprovalSummary(BaseModel):
    number: str
    approved_at: dt.datetime
    status: Literal["valid", "superseded", "revoked"]
    revision: int


class VesselOut(BaseModel):
    id: uuid.UUID
    organisation_id: uuid.UUID
    name: str
    registration_number: str | None
    gross_tonnage: float | None
    hull_type_note: str | None
    archived: bool
    status: Literal["draft", "submitted", "approved", "rejected", "superseded", "revoked"]
    current_revision: RevisionOut
    approval: ApprovalSummary | None
    created_at: dt.datetime
    updated_at: dt.datetime


class RevisionSummary(BaseModel):
    number: int
    name: str
    locked: bool
    created_at: dt.datetime
    created_by: str
    particulars: ParticularsOut | None = None
    """With ?include=inputs only (the app's revision history shows what changed in one request)."""
    seat_rows: list[SeatRowOut] | None = None
