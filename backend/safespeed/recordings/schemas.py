from __future__ import annotations

import datetime as dt
import uuid
from typing import Annotated, Literal

from pydantic import BaseModel, Field

from ..analysis import PredictionMissing, TimeBase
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


# --- the results of the analysis (safespeed.analysis.analyse), as kept and answered -----------------

Interval = Annotated[list[float], Field(min_length=2, max_length=2)]
"""[low, high] of a 95 % interval"""


class GapOut(BaseModel):
    after_s: float
    gap_s: float


class RepairsOut(BaseModel):
    """What was done to the time stamps before the analysis."""

    duplicate_times_removed: int
    """samples whose time stamp repeated the one before (the first was kept)"""
    gaps_filled: int
    """holes of up to 0.1 s, bridged by linear interpolation"""
    longest_gap_filled_s: float | None
    gaps_split: list[GapOut]
    """gaps longer than 0.1 s: the stretches either side are analysed apart, no leg spans one"""
    stretches_s: list[Interval]
    """[start, end] of each stretch analysed [s]"""
    left_out_s: list[Interval]
    """stretches between long gaps shorter than 60 s: not analysed"""


class RecordingDescriptionOut(BaseModel):
    format: Literal[
        "phyphox-zip",
        "phyphox-csv",
        "sensor-logger-zip",
        "sensor-logger-csv",
        "androsensor",
        "physics-toolbox",
        "generic",
    ]
    accel_unit: Literal["m/s^2", "G"]
    """the acceleration unit in the file (the results are in G)"""
    axes: Literal["xyz", "vertical"]
    """three phone axes, or the vertical only"""
    time_base: TimeBase
    """experiment_time_s: phyphox's experiment clock in s; time_of_day: HH:MM:SS:mmm; date_time: YYYY-MM-DD
    HH:MM:SS.ffff; epoch_ns: Sensor Logger's UNIX time in ns;
    elapsed_ms: AndroSensor's time since the start in ms; seconds"""
    sample_rate_hz: float
    samples: int
    duration_s: float
    columns: dict[str, str]
    """role (t, x, y, z, speed) → the column as named in the file"""
    speed_samples: int
    gravity_g: float | None = None
    """the magnitude of the mean specific force [G]: about 1, or the file is refused (file_no_gravity);
    null in results of analysis_version < 3"""
    repairs: RepairsOut | None = None
    """null in results of analysis_version < 3"""
    notes: list[str]


class RecordingHullOut(BaseModel):
    lpp_m: float
    beam_m: float
    deadrise_deg: float


class ConditionsOut(BaseModel):
    ss: float
    speed_kn: float | None
    hs_m: float | None
    t1_s: float | None
    heading_deg: float | None
    hull: RecordingHullOut | None


class FiltersOut(BaseModel):
    gravity: str
    extremes: str
    crossings: str
    """the filters and why, in words"""
    resampled_hz: float


class AmplitudeStatisticsOut(BaseModel):
    """One amplitude per wave encounter (zero-down-crossing); None where there are too few for a value."""

    n: int
    mean_g: float | None
    significant_g: float | None
    tenth_g: float | None
    max_g: float | None
    rayleigh_sigma_g: float | None
    rayleigh_sigma_interval_g: Interval | None
    max_1000_g: float | None
    """the expected largest of 1000 amplitudes of the fitted Rayleigh distribution (the method's 1/1000 value)"""
    max_1000_interval_g: Interval | None
    significant_over_rayleigh: float | None
    """the significant value measured over the fitted one: 1 for Rayleigh amplitudes"""


class SeatImpactOut(BaseModel):
    lift_offs: int
    max_impact_velocity_mps: float | None
    """null when there is no lift-off, or when any impact is beyond the model's range"""
    max_separation_m: float | None
    dangerous: int
    """impacts faster than the method's danger line (2 m/s), and every impact beyond the model's range"""
    beyond_model_range: int = 0
    """lift-offs beyond the impact model's range (R3): dangerous, with no velocity"""
    flags: list[Literal["impact_model_range"]] = []


class SlamsOut(BaseModel):
    """Upward pulses standing more than 0.3 G above the wave-scale motion, each with its hull ringing."""

    count: int
    per_minute: float
    max_peak_g: float | None
    """the largest upward vertical acceleration of a slam [G]"""
    mean_peak_g: float | None


class PredictedStatisticsOut(BaseModel):
    mean_g: float
    significant_g: float
    max_1000_g: float


class MeasuredOverPredictedOut(BaseModel):
    max_1000: float
    max_1000_interval: Interval
    significant: float | None


class PredictionOut(BaseModel):
    """The method's prediction for the same hull, station, speed and sea."""

    down: PredictedStatisticsOut
    up: PredictedStatisticsOut
    t1_s: float
    tied_sea: bool
    """no T1 given: the method's tied sea period for H1/3"""
    flags: list[str]
    """envelope codes (as on the chart) and heading_not_head_seas"""
    measured_over_predicted: MeasuredOverPredictedOut | None


class HistogramOut(BaseModel):
    edges_g: list[float]
    counts: list[int]
    rayleigh_counts: list[float]


class LegResultOut(BaseModel):
    index: int
    start_s: float
    end_s: float
    duration_s: float
    speed_kn: float | None
    speed_spread_kn: float | None
    speed_source: Literal["file", "given"] | None
    encounters: int
    encounter_period_s: float | None
    down: AmplitudeStatisticsOut
    up: AmplitudeStatisticsOut
    beyond_1g: BeyondOneGOut
    """downward excursions beyond 1 G: the passenger floats"""
    seat_impact: SeatImpactOut
    slams: SlamsOut | None = None
    """null in results of analysis_version < 3"""
    prediction: PredictionOut | None
    prediction_missing: PredictionMissing | None
    """why there is no prediction"""
    histogram_down: HistogramOut | None
    warnings: list[Literal["fewer_than_200_encounters"]]
    verdict: str | None
    """the one-line verdict in English (clients compose their own from the numbers)"""


class SeriesOut(BaseModel):
    t_s: list[float]
    a_g: list[float]
    """vertical acceleration, up positive, decimated for drawing: min and max per bucket"""


class SpeedSeriesOut(BaseModel):
    t_s: list[float]
    speed_kn: list[float]


class RecordingResultsOut(BaseModel):
    """The whole analysis, as `safespeed recording analyse --json` prints it."""

    analysis_version: int
    recording: RecordingDescriptionOut
    conditions: ConditionsOut
    filters: FiltersOut
    gravity_magnitude_g: float | None
    orientation_change_deg: float
    encounters: int
    beyond_1g_total: int
    slams_total: int | None = None
    """null in results of analysis_version < 3"""
    legs: list[LegResultOut]
    notes: list[str]
    series: SeriesOut
    speed_series: SpeedSeriesOut | None


class RecordingDetailOut(RecordingOut):
    results: RecordingResultsOut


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
