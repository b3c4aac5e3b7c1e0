"""The refusal codes of forecasts (safespeed.forecasts): what is wrong with a forecast file, its issue time,
the route or the provider, stable for clients to say in their own language; `params` carry the line,
column, value, response, GRIB2 message or route point (docs/contract.md lists each code's params).

A module of its own beside safespeed.problems, which types the API's field errors with these codes: the
problems module cannot import safespeed.forecasts (the forecasts import the problems; no cycles between
packages), so the codes sit below both. `safespeed.forecasts.series` re-exports them with ForecastError.

The names begin `forecast_` (the forecast itself) or `provider_` (the organisation's provider), never
`file_`: those are a recording's (safespeed.analysis.parse), with other params."""

from __future__ import annotations

from typing import Literal, get_args

ForecastErrorCode = Literal[
    # the file (field `file`)
    "forecast_file_empty",
    "forecast_file_too_large",
    "forecast_csv_not_utf8",
    "forecast_csv_missing_column",
    "forecast_csv_short_line",
    "forecast_not_a_number",
    "forecast_not_a_time",
    "forecast_time_no_offset",
    "forecast_time_out_of_range",
    "forecast_no_times",
    "forecast_one_time",
    "forecast_time_not_increasing",
    "forecast_wave_height_out_of_range",
    "forecast_wave_period_out_of_range",
    "forecast_json_invalid",
    "forecast_json_empty_list",
    "forecast_json_no_hourly",
    "forecast_json_provider_error",
    "forecast_json_wrong_unit",
    "forecast_json_no_position",
    "forecast_json_bad_utc_offset",
    "forecast_json_no_time_list",
    "forecast_json_not_parallel",
    "forecast_json_missing_variable",
    "forecast_json_not_a_number",
    "forecast_json_points_without_waypoints",
    "forecast_json_off_route",
    "forecast_grib_cut_short",
    "forecast_grib_damaged",
    "forecast_grib_edition",
    "forecast_grib_no_message",
    "forecast_grib_undecodable",
    "forecast_grib_grid_type",
    "forecast_grib_scanning_mode",
    "forecast_grib_grid_too_small",
    "forecast_grib_duplicate_field",
    "forecast_grib_no_wave_height",
    "forecast_grib_several_runs",
    "forecast_grib_several_grids",
    "forecast_grib_no_mean_period",
    "forecast_grib_too_many_messages",
    "forecast_grib_grid_too_large",
    "forecast_grib_too_many_values",
    "forecast_grib_too_many_steps",
    "forecast_grib_one_step",
    "forecast_archive_unreadable",
    "forecast_too_many_files",
    "forecast_files_not_grib2",
    "forecast_file_too_costly",
    # the format (field `format`)
    "forecast_format_unknown",
    # the issue time (field `issued_at`; a stored forecast's at `forecast.issued_at`)
    "forecast_issued_at_missing",
    "forecast_issued_at_differs",
    "forecast_stale",
    "forecast_issued_in_future",
    # the route (field `waypoints`; `forecast` when the route has no forecast yet)
    "forecast_grib_needs_waypoints",
    "forecast_point_outside_grid",
    "forecast_point_on_land",
    "forecast_none",
    # the organisation's provider (fields `file`, `waypoints`, `kind`, `provider`)
    "provider_file_too_large",
    "provider_needs_waypoints",
    "provider_no_file",
    "provider_unreachable",
    "provider_answer_too_large",
    "provider_answer_not_json",
    "provider_not_configured",
    "provider_upload_only",
]
"""What is wrong with a forecast, stable for clients to say in their own language; `params` carry the
line, column, value, response, message or route point (docs/contract.md lists each code's params)."""
FORECAST_ERROR_CODES: tuple[str, ...] = get_args(ForecastErrorCode)
