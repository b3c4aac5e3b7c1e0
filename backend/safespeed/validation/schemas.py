"""The validation report's shape (GET /validation): published numbers against this engine's."""

from __future__ import annotations

from ..api_types import ResponseModel


class CaseOut(ResponseModel):
    case: str
    quantity: str
    printed: float
    expected: float
    computed: float | None
    relative_error: float | None
    note: str
    note_ja: str


class ChartCellComparisonOut(ResponseModel):
    vessel: str
    seat_row: str
    ss: float
    band_m: float
    published: str
    jci2014: str
    exact: str
    jci2014_kn: float | None
    exact_kn: float | None
    exact_edge: str
    exact_edge_kn: float | None
    worst_hs_m: float | None
    band_worst_lower_by_kn: float | None
    jci2014_matches: bool
    exact_within_tolerance: bool


class ImpactComparisonOut(ResponseModel):
    position: str
    accel_g: float
    published_mps: float | None
    computed_mps: float | None
    published_m: float | None
    computed_m: float | None


class ErratumOut(ResponseModel):
    where: str
    printed: str
    used: str
    where_ja: str
    used_ja: str


class ValidationSummaryOut(ResponseModel):
    chart_cells: int
    jci2014_matches: int
    exact_tolerance_kn: float
    exact_within_tolerance: int
    band_worst_differs: int
    case_values: int


class ValidationReportOut(ResponseModel):
    cases: list[CaseOut]
    charts: list[ChartCellComparisonOut]
    impact: list[ImpactComparisonOut]
    errata: list[ErratumOut]
    summary: ValidationSummaryOut
