"""Request and response shapes of docs/contract.md. Upper bounds here are sanity limits on what a
small craft can be (not the method's envelope, which is flagged, not refused)."""

from __future__ import annotations

import datetime as dt
import uuid
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, StrictBool
from pydantic.json_schema import JsonDict, JsonValue

from ..api_types import FiniteFloat, Flags, RequestModel, ResponseModel, WarningOut, WholeNumber
from ..method.domain import DEADRISE_DOMAIN_DEG

LppM = Annotated[FiniteFloat, Field(gt=0, le=500)]
BeamM = Annotated[FiniteFloat, Field(gt=0, le=100)]
# The method's domain (R5): outside it the deadrise correction gives a negative G for some sea and speed
# of the envelope. It contains the envelope 10–30° (flagged, not refused) and any real planing hull.
DeadriseDeg = Annotated[FiniteFloat, Field(ge=DEADRISE_DOMAIN_DEG[0], le=DEADRISE_DOMAIN_DEG[1])]
SpeedKn = Annotated[FiniteFloat, Field(gt=0, le=100)]
MinSpeedKn = Annotated[FiniteFloat, Field(ge=0, le=100)]
Station = Annotated[FiniteFloat, Field(ge=0, le=10)]
WAVE_HEIGHT_MIN_M = 0.01
"""Below a centimetre there is no sea to speak of, and far below it the method's terms underflow."""
WaveHeightM = Annotated[FiniteFloat, Field(ge=WAVE_HEIGHT_MIN_M, le=20)]
PeriodS = Annotated[FiniteFloat, Field(gt=0, le=60)]
Label = Annotated[str, Field(max_length=40)]
PositionRef = Literal["ss", "from_fp_m", "from_ap_m"]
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
    route: Annotated[
        uuid.UUID | None, Field(description="a route of this vessel: voyage exposure over its encounters")
    ] = None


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
    ref: PositionRef = "ss"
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


# Model-valued defaults come from factories (a model instance default is deep-copied on every
# validation), with the default written into the schema by hand (a factory's is not).
class CriterionIn(RequestModel):
    kind: Literal["downward", "upward", "hsc"] = "downward"
    threshold_g: Annotated[FiniteFloat, Field(gt=0, le=20)] | None = None
    route_length_km: Annotated[FiniteFloat, Field(gt=0, le=2000)] | None = None
    """Downward only: the expected maximum over the waves met on a route this long, not the 1/1000."""


class ChartOptions(RequestModel):
    mode: Literal["exact", "jci2014"] = "exact"
    criterion: CriterionIn = Field(
        default_factory=CriterionIn, json_schema_extra=lambda s: s.update(default={"kind": "downward"})
    )
    bands_m: Annotated[list[WaveHeightM], Field(min_length=1, max_length=MAX_BANDS)] = [0.5, 1.0, 1.5, 2.0]
    min_speed_kn: MinSpeedKn | None = None
    """None: the vessel's minimum speed."""
    mitigation: StrictBool = True
    over_top_band: Literal["suspend", "min_speed"] = "suspend"
    seat_impact: StrictBool = True
    """Per cell, the lift-off and impact of a passenger at service speed (a regular-wave estimate)."""


# A real craft (the validation vessel exship1), as the document's examples: a client's first request,
# and the schemathesis run's explicit cases, get a real chart back.
EXAMPLE_PARTICULARS: JsonDict = {
    "lpp_m": 20.0,
    "beam_m": 4.0,
    "deadrise_deg": 12.5,
    "service_speed_kn": 34.5,
    "min_speed_kn": 5.0,
}
EXAMPLE_SEAT_ROWS: list[JsonValue] = [
    {"label": "row 1", "seats": 6, "position": {"ref": "ss", "value": 7.6}},
    {"label": "row 2", "seats": 6, "position": {"ref": "from_fp_m", "value": 6.0}},
]


class EstimateChartRequest(RequestModel):
    model_config = ConfigDict(
        json_schema_extra={
            "examples": [
                {"particulars": EXAMPLE_PARTICULARS, "seat_rows": EXAMPLE_SEAT_ROWS},
                {
                    "particulars": EXAMPLE_PARTICULARS,
                    "seat_rows": EXAMPLE_SEAT_ROWS,
                    "options": {"mode": "jci2014", "bands_m": [0.5, 1.0, 1.5, 2.0, 2.5], "seat_impact": False},
                },
            ]
        }
    )

    particulars: Particulars
    seat_rows: Annotated[list[SeatRowIn], Field(min_length=1, max_length=MAX_SEAT_ROWS)]
    options: ChartOptions = Field(
        default_factory=ChartOptions,
        json_schema_extra=lambda s: s.update(default=ChartOptions().model_dump(mode="json", exclude_none=True)),
    )


class HullParticulars(RequestModel):
    """The acceleration needs the hull only; the rest of a vessel's particulars may come along."""

    lpp_m: LppM
    beam_m: BeamM
    deadrise_deg: DeadriseDeg
    service_speed_kn: SpeedKn | None = None
    min_speed_kn: MinSpeedKn | None = None
    lcg_ss: Station | None = None


class EstimateAccelerationRequest(RequestModel):
    model_config = ConfigDict(
        json_schema_extra={
            "examples": [
                {"particulars": EXAMPLE_PARTICULARS, "ss": [5.0, 7.6], "speed_kn": 30.0, "hs_m": 1.0},
            ]
        }
    )

    particulars: HullParticulars
    ss: Station | Annotated[list[Station], Field(min_length=1, max_length=200)]
    speed_kn: Annotated[FiniteFloat, Field(ge=0, le=100)]
    hs_m: WaveHeightM
    t1_s: PeriodS | None = None
    mitigation: StrictBool = True


class EstimateLimitSpeedRequest(RequestModel):
    model_config = ConfigDict(
        json_schema_extra={
            "examples": [
                {"particulars": EXAMPLE_PARTICULARS, "ss": [5.6, 7.6], "hs_m": [0.5, 1.0, 1.5, 2.5]},
            ]
        }
    )

    particulars: Particulars
    ss: Annotated[list[Station], Field(min_length=1, max_length=100)]
    hs_m: Annotated[list[WaveHeightM], Field(min_length=1, max_length=50)]
    t1_s: PeriodS | None = None
    mode: Literal["exact", "jci2014"] = "exact"
    criterion: CriterionIn = Field(
        default_factory=CriterionIn, json_schema_extra=lambda s: s.update(default={"kind": "downward"})
    )
    mitigation: StrictBool = True


class PositionOut(BaseModel):
    ref: PositionRef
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


# --- engine outputs (the chart, the estimates): the engine's own field names, units in the names -------

CellStatus = Literal["service", "limit", "below_min"]
Mode = Literal["exact", "jci2014"]
CriterionKind = Literal["downward", "upward", "hsc"]
OverTopBandAdvice = Literal["suspend", "min_speed"]


class CriterionOut(ResponseModel):
    kind: CriterionKind
    threshold_g: float
    statistic: Literal["max_1000", "voyage_max"]
    """max_1000: the 1/1000 highest; voyage_max: the expected maximum over the waves met on route_length_km."""
    route_length_km: float | None
    station: Literal["seat", "lcg"]
    lcg_ss: float | None


class HullOut(ResponseModel):
    lpp_m: float
    beam_m: float
    deadrise_deg: float
    lpp_over_b: float


class OverTopBandOut(ResponseModel):
    """Above the chart's top band: no speed is given (advice suspend) or the minimum speed."""

    above_m: float
    status: Literal["below_min"]
    color: Literal["yellow"]
    advice: OverTopBandAdvice


class CellImpactOut(ResponseModel):
    """A passenger in this row at the service speed in this band (a regular-wave estimate)."""

    accel_g: float
    lift_off: bool
    impact_velocity_mps: float | None
    """None without lift-off, and beyond the model's range (flag impact_model_range)."""
    max_separation_m: float | None
    risk: Literal["danger", "caution", "none"]
    flags: Flags


class ChartCellOut(ResponseModel):
    band_m: float
    worst_hs_m: float | None
    """The wave height in the band at which the limit is reached (exact mode)."""
    status: CellStatus
    speed_kn: float | None
    """The printed limit speed (0.1 kn); None for service."""
    speed_exact_kn: float | None
    color: Literal["green", "orange", "yellow"]
    flags: Flags
    impact: CellImpactOut | None
    """None when the chart was built without seat impact."""
    encounters: float | None
    """With a route: the waves met on it at the cell's speed."""


class ChartRowOut(ResponseModel):
    label: str
    ss: float
    cells: list[ChartCellOut]


class LimitWaveOut(ResponseModel):
    """The second table: per speed (rows) and station (columns) the limit H1/3."""

    speeds_kn: list[float]
    ss: list[float]
    limit_hs_m: list[list[float | None]]
    """None where no limit up to the search maximum."""
    flags: list[list[Flags]]


class ResolvedCriterionOut(ResponseModel):
    kind: CriterionKind
    threshold_g: float | None
    """None: the criterion's own threshold."""
    route_length_km: float | None = None
    """Present with a route criterion only."""


class RouteRefOut(ResponseModel):
    id: uuid.UUID
    name: str


class ResolvedOptionsOut(ResponseModel):
    """The options the chart was computed with, every default filled in (they are digested)."""

    mode: Mode
    criterion: ResolvedCriterionOut
    bands_m: list[float]
    min_speed_kn: float
    mitigation: bool
    over_top_band: OverTopBandAdvice
    seat_impact: bool
    band_t1_s: list[float] | None = None
    """Present with a route that gives a mean period per band."""
    route: RouteRefOut | None = None
    """Present for a chart of a route's exposure."""


class EngineChartOut(ResponseModel):
    """The engine's chart, as `safespeed chart --json` prints it."""

    engine_version: str
    mode: Mode
    band_rule: Literal["band_worst", "upper_edge"]
    criterion: CriterionOut
    mitigation: bool
    hull: HullOut
    service_speed_kn: float
    min_speed_kn: float
    bands_m: list[float]
    over_top_band: OverTopBandOut
    rows: list[ChartRowOut]
    limit_wave: LimitWaveOut
    flags: Flags
    options: ResolvedOptionsOut
    warnings: list[WarningOut]


class ChartVesselOut(ResponseModel):
    id: uuid.UUID
    name: str
    registration_number: str | None
    revision: int


class ChartParticularsOut(ResponseModel):
    lpp_m: float
    beam_m: float
    deadrise_deg: float
    service_speed_kn: float
    min_speed_kn: float
    lcg_ss: float | None


class ChartPositionOut(ResponseModel):
    ref: PositionRef
    value: float


class ChartSeatRowOut(ResponseModel):
    label: str
    seats: int
    position: ChartPositionOut
    ss: float


class ChartInputsOut(ResponseModel):
    vessel: ChartVesselOut
    particulars: ChartParticularsOut
    seat_rows: list[ChartSeatRowOut]


class ChartOut(EngineChartOut):
    """GET /vessels/{id}/chart: the engine's chart of a revision with what it was made of."""

    digest: str
    """SHA-256 of the canonical JSON of inputs, options and outputs; also the ETag."""
    inputs: ChartInputsOut


class EstimateChartOut(EngineChartOut):
    """POST /estimate/chart: the engine's chart of the body's particulars and seat rows."""

    seat_rows: list[ChartSeatRowOut]


class AccelerationStatsOut(ResponseModel):
    """Per station, as the request lists them."""

    mean_g: list[float]
    significant_g: list[float]
    max_1000_g: list[float]


class AccelerationOut(ResponseModel):
    ss: list[float]
    speed_kn: float
    hs_m: float
    down: AccelerationStatsOut
    up: AccelerationStatsOut
    froude: float
    flags: list[Flags]
    """Per station."""
    warnings: list[WarningOut]


class BoundingChartRefOut(ResponseModel):
    """The chart an answer may never exceed, and what identifies it."""

    source: Literal["approved", "default", "computed"]
    approved: bool
    approval_number: str | None
    digest: str | None
    revision: int | None
    mode: Mode
    bands_m: list[float]
    over_top_band: OverTopBandAdvice


class LimitSpeedOut(ResponseModel):
    """Rows per station, columns per wave height, in the order the request lists them."""

    ss: list[float]
    hs_m: list[float]
    service_speed_kn: float
    min_speed_kn: float
    mode: Mode
    criterion: CriterionOut
    speed_kn: list[list[float | None]]
    """As printed (0.1 kn; exact mode rounds down). None: the service speed holds; 0: suspended, no speed
    is allowed at that sea."""
    speed_exact_kn: list[list[float | None]]
    status: list[list[Literal["service", "limit", "below_min", "suspend"]]]
    computed_speed_kn: list[list[float | None]]
    cell_flags: list[list[Flags]]
    bounding_chart: BoundingChartRefOut
    flags: Flags
    warnings: list[WarningOut]
