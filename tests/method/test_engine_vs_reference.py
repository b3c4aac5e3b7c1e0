"""The vectorised engine against the engine it replaced (tests/method/reference_engine/, the method at
d934434): every chart of the published vessels and of random hulls, in every mode, criterion and sea
the chart takes, gives the same cells, the same shown speeds and flags, and exact speeds within 1e-6 kn
(lower only where a better search finds a lower band minimum: the safe side, listed here when found).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import safespeed.method as engine
from safespeed.method import ChartRequest, Hull, InvalidInput, SeatRow, build_charts
from tests.method import reference_engine as reference
from tests.validation_data import PUBLISHED_BANDS_M, particulars

SPEED_TOLERANCE_KN = 1e-6
HEIGHT_TOLERANCE_M = 1e-6
# (vessel index, row, band) where the new search finds a lower band minimum than the reference: none.
LOWER_BAND_MINIMA: set[tuple[int, int, int]] = set()

SEATS = [SeatRow(7.8 - 0.4 * i, str(i + 1)) for i in range(8)]


def published_requests() -> list[tuple[Hull, list[SeatRow], float, dict]]:
    out = []
    for p in particulars().values():
        hull = (p["lpp_m"], p["beam_m"], p["deadrise_deg"])
        out.append((hull, SEATS, p["service_speed_kn"], {"bands_m": PUBLISHED_BANDS_M}))
        out.append((hull, SEATS, p["service_speed_kn"], {"bands_m": (0.5, 1.0, 1.5, 2.0, 2.5)}))
    return out


def random_requests(n: int, seed: int, fn_max: float = 10.0) -> list[tuple[tuple, list[SeatRow], float, dict]]:
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n):
        lpp = float(rng.uniform(13, 25))
        seats = [SeatRow(float(s), str(k)) for k, s in enumerate(np.sort(rng.uniform(0, 10, 2 + i % 7))[::-1])]
        bands = [(0.5, 1.0, 1.5, 2.0), (0.75, 1.25, 2.5), (0.3, 0.6, 1.0, 1.4, 1.8, 2.2), (1.0, 3.0)][i % 4]
        extra: dict = {"bands_m": bands, "min_speed_kn": float(rng.uniform(0, 12))}
        if i % 5 == 0:
            extra["band_t1_s"] = [
                max(3.0 + 0.6 * j, 1.01 * math.sqrt(b / (1 / 7 * 9.807 / (2 * math.pi)))) for j, b in enumerate(bands)
            ]
        service = min(float(rng.uniform(15, 48)), fn_max * math.sqrt(9.807 * lpp) * 3600 / 1852)
        hull = (lpp, lpp / float(rng.uniform(3, 6)), float(rng.uniform(10, 30)))
        out.append((hull, seats, service, extra))
    return out


def build(engine, cases, **options) -> list[dict | str]:
    """Each case's chart as a dict, or the parameter of the error it raises (one by one: a batch would
    stop at the first vessel outside the method's domain). A criterion is given as its arguments, and
    built by each engine's own class."""
    if "criterion" in options:
        options = {**options, "criterion": engine.Criterion(*options["criterion"][0], **options["criterion"][1])}
    charts: list[dict | str] = []
    for hull, seats, service, extra in cases:
        try:
            request = engine.ChartRequest(engine.Hull(*hull), seats, service, **extra)
            charts.append(engine.build_charts([request], **options)[0].as_dict())
        except (InvalidInput, reference.InvalidInput) as err:
            charts.append(f"{type(err).__name__}:{err.parameter}:{err.value!r}:{err.allowed}")
    return charts


def differences(new: list, old: list) -> tuple[float, float, list[tuple[int, int, int]]]:
    """Largest speed and height differences, and the cells where the new engine is lower than the old
    by more than the tolerance."""
    worst_speed, worst_height, lower = 0.0, 0.0, []
    for n, (a, b) in enumerate(zip(new, old, strict=True)):
        if isinstance(b, str) or isinstance(a, str):
            assert a == b, n
            continue
        for key in a:
            if key not in ("rows", "limit_wave", "engine_version"):
                assert a[key] == b[key], (n, key)
        for i, (row_a, row_b) in enumerate(zip(a["rows"], b["rows"], strict=True)):
            for j, (ca, cb) in enumerate(zip(row_a["cells"], row_b["cells"], strict=True)):
                for key in ("status", "color", "flags", "band_m"):
                    assert ca[key] == cb[key], (n, i, j, key, ca[key], cb[key])
                sa, sb = ca["speed_exact_kn"], cb["speed_exact_kn"]
                assert (sa is None) == (sb is None), (n, i, j)
                if sa is None:
                    continue
                diff = sa - sb
                if diff < -SPEED_TOLERANCE_KN:
                    lower.append((n, i, j))
                else:
                    assert diff <= SPEED_TOLERANCE_KN, (n, i, j, sa, sb)
                    assert ca["speed_kn"] == cb["speed_kn"], (n, i, j, sa, sb)
                    assert abs(ca["worst_hs_m"] - cb["worst_hs_m"]) <= 1e-6 or abs(diff) <= 1e-9, (n, i, j)
                worst_speed = max(worst_speed, abs(diff))
                if ca["impact"] is not None:
                    ia, ib = ca["impact"], cb["impact"]
                    assert {k: v for k, v in ia.items() if isinstance(v, float)} == pytest.approx(
                        {k: v for k, v in ib.items() if isinstance(v, float)}, rel=1e-9, abs=1e-6
                    ), (n, i, j)
                    assert [(k, v) for k, v in ia.items() if not isinstance(v, float)] == [
                        (k, v) for k, v in ib.items() if not isinstance(v, float)
                    ], (n, i, j)
        la, lb = a["limit_wave"], b["limit_wave"]
        assert la["flags"] == lb["flags"], n
        ha = np.array(la["limit_hs_m"], dtype=float)
        hb = np.array(lb["limit_hs_m"], dtype=float)
        assert np.array_equal(np.isnan(ha), np.isnan(hb)), n
        if np.any(~np.isnan(ha)):
            worst_height = max(worst_height, float(np.nanmax(np.abs(ha - hb))))
    return worst_speed, worst_height, lower


OPTIONS = [
    pytest.param({"mode": "exact"}, id="exact"),
    pytest.param({"mode": "jci2014"}, id="jci2014"),
    pytest.param({"mode": "exact", "band_rule": "upper_edge", "seat_impact": False}, id="exact-upper-edge"),
    pytest.param({"mode": "exact", "mitigation": False}, id="exact-no-mitigation"),
    pytest.param({"criterion": (("upward", 4.0), {})}, id="upward-4g"),
    pytest.param({"criterion": (("hsc",), {"lcg_ss": 4.5}), "seat_impact": False}, id="hsc"),
    pytest.param({"criterion": ((), {"route_length_km": 30.0}), "seat_impact": False}, id="route"),
    pytest.param({"criterion": ((), {"threshold_g": 0.7})}, id="downward-0.7g"),
]


@pytest.mark.parametrize("options", OPTIONS)
def test_the_published_vessels_and_random_hulls_chart_as_before(options):
    fn_max = 1.3 if options.get("mode") == "jci2014" else 10.0
    cases = published_requests() + random_requests(60, seed=28, fn_max=fn_max)
    new, old = build(engine, cases, **options), build(reference, cases, **options)
    worst_speed, worst_height, lower = differences(new, old)
    assert set(lower) <= LOWER_BAND_MINIMA, lower
    assert worst_speed <= SPEED_TOLERANCE_KN and worst_height <= HEIGHT_TOLERANCE_M
    print(f"{options}: {len(cases)} charts, max |Δspeed| {worst_speed:.2e} kn, max |Δheight| {worst_height:.2e} m")


def test_a_fleet_batch_charts_as_the_reference_batch():
    cases = random_requests(200, seed=2026)
    new = [c.as_dict() for c in build_charts([ChartRequest(Hull(*h), s, v, **e) for h, s, v, e in cases])]
    old = [
        c.as_dict()
        for c in reference.build_charts([reference.ChartRequest(reference.Hull(*h), s, v, **e) for h, s, v, e in cases])
    ]
    worst_speed, worst_height, lower = differences(new, old)
    assert not lower and worst_speed <= SPEED_TOLERANCE_KN and worst_height <= HEIGHT_TOLERANCE_M
    print(f"fleet: {len(cases)} charts, max |Δspeed| {worst_speed:.2e} kn, max |Δheight| {worst_height:.2e} m")


def test_charts_outside_the_methods_domain_are_refused_naming_the_same_parameter():
    # JCI-2014 mode's raw quartics past Fn 1.36 (service_speed_kn), and hulls far outside Lpp/B 3–6.
    cases = random_requests(30, seed=5, fn_max=10.0)
    cases += [((lpp, lpp / lb, 20.0), SEATS, 40.0, {}) for lpp in (13.0, 25.0) for lb in (0.5, 12.0, 25.0)]
    for mode in ("jci2014", "exact"):
        new, old = build(engine, cases, mode=mode), build(reference, cases, mode=mode)
        assert [c for c in new if isinstance(c, str)] == [c for c in old if isinstance(c, str)]
        differences(new, old)
    refused = [c for c in build(engine, cases, mode="jci2014") if isinstance(c, str)]
    assert {"service_speed_kn", "beam_m"} <= {c.split(":")[1] for c in refused}, refused
