"""Reference copy of the engine before the vectorised rewrite (the bench's baseline, the comparison test's truth).

The JCI 2014 simplified estimation method: pure numerics (numpy/scipy in, numbers out).

No web, no database, no I/O. Knots, metres, degrees and G at the call; SI inside.
"""

from .chart import Chart, ChartRequest, SeatRow, build_chart, build_charts, limit_wave_table
from .criteria import Criterion
from .envelope import LIMITS, describe
from .errors import InvalidInput
from .forward import Acceleration, vertical_acceleration
from .hull import Hull
from .inverse import MODES, limit_speed, limit_wave_height

__all__ = [
    "LIMITS",
    "MODES",
    "Acceleration",
    "Chart",
    "ChartRequest",
    "Criterion",
    "Hull",
    "InvalidInput",
    "SeatRow",
    "build_chart",
    "build_charts",
    "describe",
    "limit_speed",
    "limit_wave_height",
    "limit_wave_table",
    "vertical_acceleration",
]
