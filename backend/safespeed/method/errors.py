"""Physically invalid input is an error that names the parameter and what is allowed (docs/method.md, "Envelope")."""

from __future__ import annotations

import math
from typing import Any

import numpy as np


class InvalidInput(ValueError):
    """An input the method cannot be evaluated for (not merely outside the tested envelope)."""

    def __init__(self, parameter: str, value: Any, allowed: str, bounds: dict[str, float] | None = None) -> None:
        self.parameter = parameter
        self.value = value
        self.allowed = allowed
        # The numeric range (gt/ge/lt/le) where there is one, so the API can give it as params and the
        # app can say it in the user's language.
        self.bounds = bounds
        super().__init__(f"{parameter}={value!r} is invalid: allowed {allowed}")


def _as_float_array(parameter: str, value: Any) -> np.ndarray:
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInput(parameter, value, "a number") from None
    if not np.all(np.isfinite(array)):
        raise InvalidInput(parameter, value, "a finite number")
    return array


def require(
    parameter: str,
    value: Any,
    *,
    gt: float | None = None,
    ge: float | None = None,
    lt: float | None = None,
    le: float | None = None,
) -> np.ndarray:
    """Return `value` as a float array, raising InvalidInput unless every element is in range."""
    if type(value) is float and (
        math.isfinite(value)
        and (gt is None or value > gt)
        and (ge is None or value >= ge)
        and (lt is None or value < lt)
        and (le is None or value <= le)
    ):
        return np.asarray(value)  # a plain float in range: what follows would say so, some 20 µs later
    array = _as_float_array(parameter, value)
    bad = np.zeros(array.shape, dtype=bool)
    if gt is not None:
        bad |= array <= gt
    if ge is not None:
        bad |= array < ge
    if lt is not None:
        bad |= array >= lt
    if le is not None:
        bad |= array > le
    if np.any(bad):
        offending = array[bad].flat[0] if array.ndim else float(array)
        bounds = {k: float(v) for k, v in (("gt", gt), ("ge", ge), ("lt", lt), ("le", le)) if v is not None}
        raise InvalidInput(parameter, float(offending), describe_range(gt=gt, ge=ge, lt=lt, le=le), bounds)
    return array


def describe_range(
    *, gt: float | None = None, ge: float | None = None, lt: float | None = None, le: float | None = None
) -> str:
    parts = []
    if gt is not None:
        parts.append(f"> {_fmt(gt)}")
    if ge is not None:
        parts.append(f">= {_fmt(ge)}")
    if lt is not None:
        parts.append(f"< {_fmt(lt)}")
    if le is not None:
        parts.append(f"<= {_fmt(le)}")
    return " and ".join(parts) if parts else "a finite number"


def _fmt(x: float) -> str:
    return str(int(x)) if math.isfinite(x) and float(x).is_integer() else repr(x)
