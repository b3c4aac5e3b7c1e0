"""JCI 2014 Table 4-2-7: B(Fn) and C(Fn) of A' = B·x·exp(−C·x) for the reference hulls.

Each entry is the quartic D·Fn⁴ + E·Fn³ + F·Fn² + G·Fn + H (highest power first, as numpy.polyval
wants). A printed "/" is 0. A test checks these constants against the published table (tests/method/test_coefficients.py), so
the package itself does no I/O. `coefficients` evaluates them (here
rather than in forward.py so that the hull's domain check can use them without an import cycle).
"""

from typing import Final, Literal

import numpy as np

from . import constants as k

HULLS: Final = ("A", "B", "C", "LI")

SpeedRange = Literal["extended", "raw"]
"""extended: secant past Fn 1.36 (default); raw: the quartics as printed (JCI 2014 compatibility)."""

# (direction, hull, coefficient) -> (D, E, F, G, H)
TABLE_4_2_7: Final[dict[tuple[str, str, str], tuple[float, float, float, float, float]]] = {
    ("up", "A", "B"): (0.0, 12.31, -31.557, 35.062, 9.7237),
    ("up", "A", "C"): (0.4067, -1.5941, 2.3784, -1.8242, 0.9002),
    ("up", "B", "B"): (7.2836, -36.15, 52.748, -13.973, 7.4966),
    ("up", "B", "C"): (0.2889, -0.9441, 0.9593, -0.5335, 0.5701),
    ("up", "C", "B"): (15.295, -27.743, 15.904, 3.0397, 8.0012),
    ("up", "C", "C"): (-0.2382, 0.4226, 0.1933, -0.8506, 0.7502),
    ("up", "LI", "B"): (0.0, -11.333, 21.878, 1.9699, 8.6422),
    ("up", "LI", "C"): (-0.637, 1.4547, -0.6886, -0.5245, 0.7053),
    ("down", "A", "B"): (-2.3872, 9.9769, -12.579, 12.025, 14.001),
    ("down", "A", "C"): (0.8216, -2.6196, 2.8737, -1.5855, 1.0499),
    ("down", "B", "B"): (-1.2829, 5.2966, -3.8032, 2.499, 11.002),
    ("down", "B", "C"): (-0.0083, -0.1019, 0.2935, -0.387, 0.8001),
    ("down", "C", "B"): (-12.438, 40.856, -38.476, 17.262, 7.4959),
    ("down", "C", "C"): (0.005, -0.2951, 0.6864, -0.6434, 0.8001),
    ("down", "LI", "B"): (2.1495, -6.7224, 7.2837, 2.6454, 11.5),
    ("down", "LI", "C"): (0.2053, -0.7677, 0.9203, -0.6132, 0.84),
}


_POWERS = np.arange(4, -1, -1)


def _coefficient_matrix(direction: str) -> np.ndarray:
    """Quartic coefficients, one column per (hull, B|C): shape (5, 2·len(HULLS))."""
    return np.array([TABLE_4_2_7[(direction, hull, name)] for hull in HULLS for name in ("B", "C")]).T


_MATRIX = {direction: _coefficient_matrix(direction) for direction in ("down", "up")}
_IS_C = np.array([name == "C" for _ in HULLS for name in ("B", "C")])


def _secant_lines(matrix: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    at_from = (k.FN_SECANT_FROM**_POWERS) @ matrix
    at_max = (k.FN_DATA_MAX**_POWERS) @ matrix
    return at_max, (at_max - at_from) / (k.FN_DATA_MAX - k.FN_SECANT_FROM)


_SECANTS = {direction: _secant_lines(matrix) for direction, matrix in _MATRIX.items()}


def coefficients(direction: str, fn: np.ndarray, speed_range: SpeedRange = "extended") -> np.ndarray:
    """B and C of every reference hull at Froude number fn: shape fn.shape + (8,), ordered
    (A.B, A.C, B.B, B.C, C.B, C.C, LI.B, LI.C). All sixteen quartics at once by Horner's rule,
    because this is the inner loop of every inverse problem."""
    fn = np.asarray(fn, dtype=float)[..., None]
    matrix = _MATRIX[direction]
    values = matrix[0] * fn + matrix[1]
    for row in matrix[2:]:
        values = values * fn + row
    if speed_range == "raw":
        return values
    beyond_range = fn > k.FN_DATA_MAX
    if not np.any(beyond_range):
        return values
    at_max, slope = _SECANTS[direction]
    beyond = at_max + slope * (fn - k.FN_DATA_MAX)
    beyond = np.where(_IS_C, np.maximum(beyond, k.C_FLOOR), beyond)
    return np.where(beyond_range, beyond, values)
