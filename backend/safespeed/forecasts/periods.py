"""Which wave period a forecast gives, and the method's T1 (the mean period m0/m1) from it.

A forecast's period is one of the spectral periods below. It is turned into T1 with the ratios of the
JONSWAP spectrum (DNV-RP-C205, §3.5.5) computed here from the spectrum itself, over the peak enhancement
γ = 1 (Pierson–Moskowitz) to 3.3 (mean JONSWAP): the true spectrum is not known, so both ends of the T1
range are briefed and the more severe per seat row taken (docs/method.md, "Forecasts"). Where a source
does not say which period it gives, the ends of every reading it may have are briefed."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from scipy.integrate import quad

Quantity = Literal["tm01", "tm02", "tm10", "tp", "t13"]
GAMMAS: tuple[float, float] = (1.0, 3.3)
SIGNIFICANT_OVER_PEAK = 0.95
"""T1/3 ≈ 0.95·Tp for wind seas (empirical; ../shared/reference/wave_periods.md)."""


def _jonswap(omega: float, gamma: float) -> float:
    """JONSWAP shape at peak frequency 1 (the scale drops out of every period ratio)."""
    sigma = 0.07 if omega <= 1.0 else 0.09
    return omega**-5 * math.exp(-1.25 * omega**-4) * gamma ** math.exp(-((omega - 1.0) ** 2) / (2 * sigma**2))


def _moment(n: int, gamma: float) -> float:
    f = lambda w: w**n * _jonswap(w, gamma)  # noqa: E731
    return quad(f, 0.0, 1.0, limit=200)[0] + quad(f, 1.0, math.inf, limit=200)[0]


def spectral_ratios(gamma: float) -> dict[Quantity, float]:
    """Each period over the peak period Tp for a JONSWAP spectrum of peak enhancement gamma."""
    m = {n: _moment(n, gamma) for n in (-1, 0, 1, 2)}
    tm01 = m[0] / m[1]
    return {
        "tp": 1.0,
        "tm01": tm01,
        "tm02": math.sqrt(m[0] / m[2]),
        "tm10": m[-1] / m[0],
        "t13": SIGNIFICANT_OVER_PEAK,
    }


RATIOS: dict[float, dict[Quantity, float]] = {g: spectral_ratios(g) for g in GAMMAS}


def t1_factor(quantity: Quantity, gamma: float) -> float:
    """T1 = factor × the period `quantity`, for the JONSWAP spectrum of this gamma."""
    r = RATIOS[gamma]
    return r["tm01"] / r[quantity]


NAMES: dict[Quantity, dict[str, str]] = {
    "tm01": {"ja": "平均周期 T1（m0/m1）", "en": "mean period T1 (m0/m1)", "symbol": "T1"},
    "tm02": {"ja": "ゼロクロス周期", "en": "zero-crossing period", "symbol": "Tz"},
    "tm10": {"ja": "エネルギー周期", "en": "energy period", "symbol": "Tm−1,0"},
    "tp": {"ja": "ピーク周期", "en": "peak period", "symbol": "Tp"},
    "t13": {"ja": "有義波周期", "en": "significant wave period", "symbol": "T1/3"},
}


@dataclass(frozen=True, slots=True)
class Reading:
    """One way to read a forecast's period: as `quantity`, T1 = factor × the value (one γ end)."""

    quantity: Quantity
    factor: float
    gamma: float | None
    """The spectrum's γ behind the factor; None when the value is T1 itself."""

    def text(self, lang: str) -> str:
        """What the sheet and the screen print: "T1 from Tp × 0.77 (peak period)"."""
        name = NAMES[self.quantity]
        if self.quantity == "tm01":
            return "T1 = 平均周期（m0/m1）" if lang == "ja" else "T1 = the forecast's mean period (m0/m1)"
        if lang == "ja":
            return f"T1 = {name['symbol']} × {self.factor:.2f}（{name['ja']}）"
        return f"T1 from {name['symbol']} × {self.factor:.2f} ({name['en']})"


TIED_TEXT = {
    "ja": "周期の予報なし：H1/3 に対応する周期（3.86√H1/3）",
    "en": "no forecast period: the tied sea's T1 (3.86·√H1/3)",
}
"""What the sheet and the screen print where the forecast gives no period (the briefing's tied sea)."""


def _ends(quantity: Quantity) -> tuple[Reading, ...]:
    if quantity == "tm01":
        return (Reading("tm01", 1.0, None),)
    return tuple(Reading(quantity, t1_factor(quantity, g), g) for g in GAMMAS)


@dataclass(frozen=True, slots=True)
class PeriodKind:
    """What a source's period field is: its name there, and the T1 readings to brief (the ends)."""

    key: str
    field: str
    """The field as the source names it (GRIB2 10/0/11 perpw, Open-Meteo wave_period, CSV column)."""
    readings: tuple[Reading, ...]


def _kind(key: str, field: str, *quantities: Quantity) -> PeriodKind:
    readings = [r for q in quantities for r in _ends(q)]
    if len(quantities) > 1:
        # A period of unstated definition: the lowest and highest T1 of every reading it may have.
        readings = [min(readings, key=lambda r: r.factor), max(readings, key=lambda r: r.factor)]
    return PeriodKind(key, field, tuple(readings))


PERIOD_KINDS: dict[str, PeriodKind] = {
    k.key: k
    for k in (
        # GRIB2 code table 4.2, discipline 10, category 0 (WMO; ecCodes' tables 4.2.10.0).
        _kind("grib2_mp1", "GRIB2 10/0/25 mp1", "tm01"),
        _kind("grib2_mp2", "GRIB2 10/0/28 mp2", "tm02"),
        # ECMWF's mwp (paramId 140232) is the mean period from the inverse moment, m−1/m0.
        _kind("grib2_mwp", "GRIB2 10/0/15 mwp", "tm10"),
        _kind("grib2_pp1d", "GRIB2 10/0/34 pp1d", "tp"),
        # "Primary wave mean period" by WMO's name; NCEP WAVEWATCH III writes its peak period here and
        # JMA's wave GPV the period of the dominant waves: read as a peak period.
        _kind("grib2_perpw", "GRIB2 10/0/11 perpw", "tp"),
        # Open-Meteo Marine's wave_period is each model's own period of the total sea, not said per point:
        # ECMWF WAM's mwp (m−1/m0), NCEP GFS Wave's PERPW (a peak period), others' mean periods.
        _kind("open_meteo_wave_period", "Open-Meteo wave_period", "tm10", "tm02", "tp"),
        _kind("csv_t1", "CSV T1", "tm01"),
        _kind("csv_tz", "CSV Tz", "tm02"),
        _kind("csv_te", "CSV Tm−1,0", "tm10"),
        _kind("csv_tp", "CSV Tp", "tp"),
        _kind("csv_t13", "CSV T1/3", "t13"),
        _kind("csv_mean", "CSV wave_period", "tm10", "tm02", "tp"),
        # A forecast stored before its period's kind was kept: a mean period of unstated definition.
        _kind("stored_mean", "wave_period", "tm10", "tm02", "tp"),
    )
}
