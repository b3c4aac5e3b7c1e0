"""Recordings as evidence (issue 15): a phone or IMU recording of a crossing, read, reduced to one
extreme per wave encounter, and held against the method's prediction. Pure numerics like the method
package beside it: bytes or arrays in, numbers out; no web, no database."""

from .analyse import Conditions, analyse, analyse_file
from .parse import MAX_FILE_BYTES, Recording, RecordingError, parse_recording

__all__ = ["Conditions", "MAX_FILE_BYTES", "Recording", "RecordingError", "analyse", "analyse_file", "parse_recording"]
