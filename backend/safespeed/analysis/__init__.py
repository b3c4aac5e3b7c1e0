"""Recordings as evidence (issue 15): a phone or IMU recording of a crossing, read, reduced to one
extreme per wave encounter, and held against the method's prediction. Pure numerics like the method
package beside it: bytes or arrays in, numbers out; no web, no database.

The analysis itself is `safespeed.analysis.analyse` (analyse, analyse_file); this package's top level
holds only what the web process needs to describe and refuse uploads, so that it does not import
scipy's signal and statistics modules at start-up (the analysis runs in a worker process)."""

from .conditions import Conditions, PredictionMissing
from .parse import (
    MAX_FILE_BYTES,
    RECORDING_ERROR_CODES,
    Recording,
    RecordingError,
    RecordingErrorCode,
    TimeBase,
    parse_recording,
    too_large,
)

__all__ = [
    "MAX_FILE_BYTES",
    "RECORDING_ERROR_CODES",
    "Conditions",
    "PredictionMissing",
    "Recording",
    "RecordingError",
    "RecordingErrorCode",
    "TimeBase",
    "parse_recording",
    "too_large",
]
