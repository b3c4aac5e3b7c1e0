"""GRIB2 wave forecasts written with ecCodes itself, from the regular_ll sample it ships: known fields
on a known grid, land where the caller says."""

from __future__ import annotations

import datetime as dt
from typing import Callable

import numpy as np

MISSING = 9999.0


def grib2_forecast(
    reference: dt.datetime,
    steps_h: list[int],
    fields: dict[int, Callable[[np.ndarray, np.ndarray, int], np.ndarray]],
    *,
    lat_range: tuple[float, float] = (30.0, 32.0),
    lon_range: tuple[float, float] = (129.5, 131.5),
    step_deg: float = 0.05,
    land: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None,
) -> bytes:
    """fields: GRIB2 10/0/parameterNumber → f(lat grid, lon grid, step hours) → values. Rows are written
    north to south (the sample's and JMA's scanning), so the reader's flip is exercised."""
    import eccodes as ec

    lats = np.round(np.arange(lat_range[1], lat_range[0] - step_deg / 2, -step_deg), 6)
    lons = np.round(np.arange(lon_range[0], lon_range[1] + step_deg / 2, step_deg), 6)
    lat_grid, lon_grid = np.meshgrid(lats, lons, indexing="ij")
    mask = None if land is None else land(lat_grid, lon_grid)
    out = bytearray()
    for step in steps_h:
        for parameter, fn in fields.items():
            handle = ec.codes_grib_new_from_samples("regular_ll_sfc_grib2")
            try:
                for key, value in (
                    ("discipline", 10), ("parameterCategory", 0), ("parameterNumber", parameter),
                    ("dataDate", int(reference.strftime("%Y%m%d"))), ("dataTime", int(reference.strftime("%H%M"))),
                    ("stepUnits", 1), ("forecastTime", step),
                    ("Ni", len(lons)), ("Nj", len(lats)),
                    ("latitudeOfFirstGridPointInDegrees", float(lats[0])), ("latitudeOfLastGridPointInDegrees", float(lats[-1])),
                    ("longitudeOfFirstGridPointInDegrees", float(lons[0])), ("longitudeOfLastGridPointInDegrees", float(lons[-1])),
                    ("iDirectionIncrementInDegrees", step_deg), ("jDirectionIncrementInDegrees", step_deg),
                ):
                    ec.codes_set(handle, key, value)
                values = np.asarray(fn(lat_grid, lon_grid, step), dtype=float)
                if mask is not None:
                    ec.codes_set(handle, "bitmapPresent", 1)
                    ec.codes_set(handle, "missingValue", MISSING)
                    values = np.where(mask, MISSING, values)
                ec.codes_set(handle, "bitsPerValue", 16)
                ec.codes_set_values(handle, values.ravel())
                out += ec.codes_get_message(handle)
            finally:
                ec.codes_release(handle)
    return bytes(out)


def grid_bomb(message: bytes, ni: int, nj: int) -> bytes:
    """`message` (one GRIB2 message of a regular_ll grid, simple packing) rewritten to claim an ni × nj grid at
    0 bits per value: a message of the same few hundred bytes that decodes to ni × nj values."""
    out, at = bytearray(message), 16
    while out[at : at + 4] != b"7777":
        size = int.from_bytes(out[at : at + 4], "big")
        number = out[at + 4]
        if number == 3:
            out[at + 6 : at + 10] = (ni * nj).to_bytes(4, "big")
            out[at + 30 : at + 34] = ni.to_bytes(4, "big")
            out[at + 34 : at + 38] = nj.to_bytes(4, "big")
        elif number == 5:
            out[at + 5 : at + 9] = (ni * nj).to_bytes(4, "big")
            out[at + 19] = 0  # bits per value (template 5.0)
        at += size
    return bytes(out)
