"""JCI 2014 Table 4-2-7: B(Fn) and C(Fn) of A' = B·x·exp(−C·x) for the reference hulls.

Each entry is the quartic D·Fn⁴ + E·Fn³ + F·Fn² + G·Fn + H (highest power first, as numpy.polyval
wants). A printed "/" is 0. The source is shared/method/coefficients_table_4_2_7.csv; a test checks that
these constants equal that file, so the package itself does no I/O.
"""

from typing import Final

HULLS: Final = ("A", "B", "C", "LI")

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
